// The real server, in-process on an ephemeral loopback port, spoken to over HTTP.
#include <sys/socket.h>
#include <netinet/in.h>
#include <arpa/inet.h>
#include <unistd.h>

#include <atomic>
#include <chrono>
#include <fstream>
#include <future>
#include <set>
#include <sstream>
#include <thread>

#include <httplib.h>
#include <nlohmann/json.hpp>
#include <spdlog/spdlog.h>

#include "server/config.hpp"
#include "server/handlers.hpp"
#include "server/http_server.hpp"
#include "tests/support.hpp"

namespace cbt::test {
namespace {

using nlohmann::json;

std::string paper() {
  std::ifstream in(std::string(CBTREQ_SOURCE_DIR) + "/examples/paper.json");
  std::stringstream ss;
  ss << in.rdbuf();
  return ss.str();
}

// A chain of k fallbacks: R has 2^k prime cubes, so its cost is set by k (on the project's
// machine k = 14 took ~1.7 s, k = 16 ~28 s): slow solves that need no sleeping handler.
std::string chain(int k, std::uint64_t timeout_ms) {
  return fallback_chain_document(k, R"({"timeout_ms": )" + std::to_string(timeout_ms) + R"(, "max_cubes": 100000})");
}

// The shortest chain whose solve takes at least `at_least` in this build: a sanitizer build is
// tens of times slower than a release build, so a fixed k is either instant or endless in one.
int chain_taking(std::chrono::milliseconds at_least) {
  for (int k = 6;; ++k) {
    api::Request req = parse_ok(chain(k, 600'000));
    auto started = std::chrono::steady_clock::now();
    solve(req.model, req.options);
    if (k == 16 || std::chrono::steady_clock::now() - started >= at_least) return k;
  }
}

// Starts the server on a free port, waits until it answers, and stops and joins it at the end.
class Running {
 public:
  explicit Running(server::ServeConfig config = {}) {
    config.port = 0;
    if (config.solver_threads == 0) config.solver_threads = 2;
    spdlog::set_level(spdlog::level::warn);
    server_ = std::make_unique<server::HttpServer>(config);
    port_ = server_->bind();
    EXPECT_GT(port_, 0);
    thread_ = std::thread([this] { server_->run(); });
    for (int i = 0; i < 200; ++i) {
      if (auto r = client().Get("/livez"); r && r->status == 200) return;
      std::this_thread::sleep_for(std::chrono::milliseconds(10));
    }
    ADD_FAILURE() << "server did not come up";
  }
  ~Running() {
    server_->stop();
    if (thread_.joinable()) thread_.join();
  }
  httplib::Client client() const {
    httplib::Client c("127.0.0.1", port_);
    c.set_read_timeout(60, 0);
    return c;
  }
  int port() const { return port_; }
  server::HttpServer& server() { return *server_; }
  std::thread& thread() { return thread_; }

 private:
  std::unique_ptr<server::HttpServer> server_;
  int port_ = -1;
  std::thread thread_;
};

json problem_of(const httplib::Result& r, int status) {
  EXPECT_TRUE(r) << httplib::to_string(r.error());
  if (!r) return {};
  EXPECT_EQ(r->status, status) << r->body;
  EXPECT_EQ(r->get_header_value("Content-Type"), "application/problem+json") << status;
  EXPECT_TRUE(r->has_header("X-Request-Id"));
  auto j = json::parse(r->body);
  EXPECT_EQ(j["status"], status);
  return j;
}

TEST(Server, RequirementsOfThePaperExample) {
  Running s;
  auto r = s.client().Post("/requirements", paper(), "application/json");
  ASSERT_TRUE(r);
  EXPECT_EQ(r->status, 200);
  EXPECT_EQ(r->get_header_value("Content-Type"), "application/json");
  EXPECT_EQ(json::parse(r->body)["requirements"]["formula"], "ObjectFunctioning");
}

TEST(Server, ValidateEncodeAndTheGetRoutes) {
  Running s;
  auto c = s.client();
  auto v = c.Post("/validate", paper(), "application/json");
  ASSERT_TRUE(v);
  EXPECT_EQ(v->status, 200);
  auto vj = json::parse(v->body);
  EXPECT_EQ(vj["valid"], true);
  EXPECT_EQ(vj["horizon"], 2);
  EXPECT_EQ(vj["nodes"], 5);
  EXPECT_EQ(vj["actions"], json::array({"PassObject", "UseObject"}));
  auto e = c.Post("/encode", paper(), "application/json");
  ASSERT_TRUE(e);
  EXPECT_EQ(e->status, 200);
  EXPECT_EQ(e->get_header_value("Content-Type").rfind("text/plain", 0), 0u);
  EXPECT_NE(e->body.find("(check-sat)"), std::string::npos);
  for (const char* path : {"/livez", "/readyz", "/healthz", "/version", "/openapi.json"}) {
    auto g = c.Get(path);
    ASSERT_TRUE(g) << path;
    EXPECT_EQ(g->status, 200) << path;
    EXPECT_TRUE(json::accept(g->body)) << path;
  }
  EXPECT_NE(json::parse(c.Get("/version")->body)["z3"].get<std::string>().find("4."), std::string::npos);
  auto m = c.Get("/metrics");
  ASSERT_TRUE(m);
  EXPECT_EQ(m->get_header_value("Content-Type").rfind("text/plain; version=0.0.4", 0), 0u);
  EXPECT_NE(m->body.find("cbtreq_requests_total{route=\"/validate\",status=\"200\"} 1"), std::string::npos) << m->body;
  EXPECT_NE(m->body.find("cbtreq_solve_duration_seconds_count 1"), std::string::npos) << m->body;
  EXPECT_NE(m->body.find("cbtreq_in_flight_requests 0"), std::string::npos);
}

TEST(Server, OpenApiListsExactlyTheServedRoutes) {
  Running s;
  auto doc = json::parse(s.client().Get("/openapi.json")->body);
  EXPECT_EQ(doc["openapi"], "3.1.0");
  std::set<std::pair<std::string, std::string>> documented, served;
  for (const auto& [path, ops] : doc["paths"].items())
    for (const auto& [method, op] : ops.items()) {
      std::string m = method;
      std::transform(m.begin(), m.end(), m.begin(), ::toupper);
      documented.insert({path, m});
    }
  for (const auto& r : server::served_routes()) served.insert(r);
  EXPECT_EQ(documented, served);
}

TEST(Server, EveryErrorStatusWithItsProblemBody) {
  server::ServeConfig config;
  config.limits.max_body_bytes = 4096;
  Running s(config);
  auto c = s.client();
  EXPECT_EQ(problem_of(c.Post("/requirements", "{", "application/json"), 400)["type"], "urn:cbtreq:problem:malformed-json");
  EXPECT_EQ(problem_of(c.Post("/requirements", R"({"tree": 1})", "application/json"), 400)["errors"][0]["pointer"], "/tree");
  EXPECT_EQ(problem_of(c.Get("/nowhere"), 404)["type"], "urn:cbtreq:problem:not-found");
  auto wrong = c.Get("/requirements");
  problem_of(wrong, 405);
  EXPECT_EQ(wrong->get_header_value("Allow"), "POST");
  EXPECT_EQ(c.Post("/livez", "", "application/json")->get_header_value("Allow"), "GET");
  std::string big(5000, ' ');
  big = "{\"tree\": {\"type\": \"condition\", \"condition\": \"x\"}}" + big;
  problem_of(c.Post("/requirements", big, "application/json"), 413);
  // Chunked: no Content-Length, so httplib's own limit does not apply; ours does.
  auto chunked = s.client().Post("/validate", [&](std::size_t, httplib::DataSink& sink) {
    sink.write(big.data(), big.size());
    sink.done();
    return true;
  }, "application/json");
  EXPECT_EQ(problem_of(chunked, 413)["type"], "urn:cbtreq:problem:payload-too-large");
  EXPECT_EQ(problem_of(s.client().Post("/requirements", "tree", "text/plain"), 415)["type"],
            "urn:cbtreq:problem:unsupported-media-type");
  auto unknown = problem_of(c.Post("/requirements", R"({"tree": {"type": "action", "action": "Pas"}})", "application/json"), 422);
  EXPECT_EQ(unknown["errors"][0]["pointer"], "/tree/action");
  EXPECT_EQ(problem_of(c.Post("/requirements", fallback_chain_document(8, R"({"max_cubes": 3})"), "application/json"), 422)["type"],
            "urn:cbtreq:problem:result-too-large");
  EXPECT_EQ(problem_of(c.Post("/requirements", chain(14, 50), "application/json"), 504)["type"], "urn:cbtreq:problem:timeout");
  auto m = c.Get("/metrics")->body;
  EXPECT_NE(m.find("cbtreq_timeouts_total 1"), std::string::npos) << m;
}

TEST(Server, RequestIdIsEchoedOrGenerated) {
  Running s;
  auto c = s.client();
  auto echoed = c.Get("/livez", {{"X-Request-Id", "trace-42"}});
  EXPECT_EQ(echoed->get_header_value("X-Request-Id"), "trace-42");
  auto a = c.Get("/livez"), b = c.Get("/nowhere");
  EXPECT_EQ(a->get_header_value("X-Request-Id").size(), 16u);
  EXPECT_EQ(b->get_header_value("X-Request-Id").size(), 16u);
  EXPECT_NE(a->get_header_value("X-Request-Id"), b->get_header_value("X-Request-Id"));
  auto bad = c.Get("/livez", {{"X-Request-Id", "has space"}});
  EXPECT_NE(bad->get_header_value("X-Request-Id"), "has space");
}

TEST(Server, EightClientsTimesHundredRequests) {
  Running s;
  const std::string body = paper();
  std::atomic<int> ok{0};
  std::vector<std::thread> clients;
  for (int t = 0; t < 8; ++t)
    clients.emplace_back([&] {
      auto c = s.client();
      for (int i = 0; i < 100; ++i) {
        auto r = c.Post("/requirements", body, "application/json");
        if (r && r->status == 200 && json::parse(r->body)["requirements"]["formula"] == "ObjectFunctioning") ++ok;
      }
    });
  for (auto& t : clients) t.join();
  EXPECT_EQ(ok, 800);
}

TEST(Server, SlowRequestTimesOutWhileAQuickOneIsAnswered) {
  Running s;
  auto slow = std::async(std::launch::async, [&] {
    auto started = std::chrono::steady_clock::now();
    auto r = s.client().Post("/requirements", chain(16, 1500), "application/json");
    return std::make_pair(r ? r->status : -1, std::chrono::steady_clock::now() - started);
  });
  std::this_thread::sleep_for(std::chrono::milliseconds(200));
  auto started = std::chrono::steady_clock::now();
  auto quick = s.client().Post("/requirements", paper(), "application/json");
  auto quick_took = std::chrono::steady_clock::now() - started;
  ASSERT_TRUE(quick);
  EXPECT_EQ(quick->status, 200);
  auto [status, slow_took] = slow.get();
  EXPECT_EQ(status, 504);
  EXPECT_LT(quick_took, slow_took);
  EXPECT_LT(slow_took, std::chrono::seconds(10));  // the budget, not the whole enumeration
}

TEST(Server, AdmissionRefusesWhenSolversAndQueueAreFull) {
  server::ServeConfig config;
  config.solver_threads = 1;
  config.queue = 0;
  Running s(config);
  auto slow = std::async(std::launch::async, [&] {
    auto r = s.client().Post("/requirements", chain(16, 1500), "application/json");
    return r ? r->status : -1;
  });
  std::this_thread::sleep_for(std::chrono::milliseconds(300));
  auto refused = s.client().Post("/requirements", paper(), "application/json");
  EXPECT_EQ(problem_of(refused, 503)["type"], "urn:cbtreq:problem:overloaded");
  EXPECT_EQ(refused->get_header_value("Retry-After"), "1");
  auto health = s.client().Get("/readyz");  // health checks are not solves
  EXPECT_EQ(health->status, 200);
  EXPECT_EQ(slow.get(), 504);
  EXPECT_NE(s.client().Get("/metrics")->body.find("cbtreq_rejections_total 1"), std::string::npos);
}

TEST(Server, ResultCacheServesRepeatsAndSaysSo) {
  {
    Running off;  // the default: no cache, no header, no cache metrics
    auto r = off.client().Post("/requirements", paper(), "application/json");
    ASSERT_TRUE(r);
    EXPECT_FALSE(r->has_header("X-Cache"));
    EXPECT_EQ(off.client().Get("/metrics")->body.find("cbtreq_cache"), std::string::npos);
  }
  server::ServeConfig config;
  config.cache_bytes = 1 << 20;
  Running s(config);
  // One connection throughout: the qe request below forks, and a fork while another thread
  // tears down a closed connection can leave that thread's allocator lock held in the child
  // (seen once under ASan; README, "Known limits").
  auto c = s.client();
  auto first = c.Post("/requirements", paper(), "application/json");
  auto again = c.Post("/requirements", paper(), "application/json");
  ASSERT_TRUE(first && again);
  EXPECT_EQ(first->get_header_value("X-Cache"), "miss");
  EXPECT_EQ(again->get_header_value("X-Cache"), "hit");
  EXPECT_EQ(again->status, 200);
  EXPECT_EQ(again->body, first->body);
  json reordered = json::parse(paper());  // same document, other layout: the same key
  reordered["options"]["timeout_ms"] = 1234;
  auto third = c.Post("/requirements", reordered.dump(), "application/json");
  EXPECT_EQ(third->get_header_value("X-Cache"), "hit");
  json qe = json::parse(paper());
  qe["options"]["engine"] = "qe";
  auto other = c.Post("/requirements", qe.dump(), "application/json");
  EXPECT_EQ(other->get_header_value("X-Cache"), "miss");
  EXPECT_EQ(json::parse(other->body)["engine"], "qe");
  for (int i = 0; i < 2; ++i) {  // a timeout is not kept: it may not repeat with another budget
    auto slow = c.Post("/requirements", chain(14, 50), "application/json");
    EXPECT_EQ(slow->status, 504);
    EXPECT_EQ(slow->get_header_value("X-Cache"), "miss");
  }
  std::string m = c.Get("/metrics")->body;
  EXPECT_NE(m.find("cbtreq_cache_hits_total 2\n"), std::string::npos) << m;
  EXPECT_NE(m.find("cbtreq_cache_misses_total 4\n"), std::string::npos) << m;
  EXPECT_NE(m.find("cbtreq_cache_entries 2\n"), std::string::npos) << m;
}

TEST(Server, HealthProbeAnsweredWith64IdleKeepAliveConnections) {
  Running s;
  std::vector<int> sockets;
  for (int i = 0; i < 64; ++i) {
    int fd = ::socket(AF_INET, SOCK_STREAM, 0);
    sockaddr_in addr{};
    addr.sin_family = AF_INET;
    addr.sin_port = htons(static_cast<std::uint16_t>(s.port()));
    ::inet_pton(AF_INET, "127.0.0.1", &addr.sin_addr);
    ASSERT_EQ(::connect(fd, reinterpret_cast<sockaddr*>(&addr), sizeof addr), 0);
    const char req[] = "GET /livez HTTP/1.1\r\nHost: x\r\nConnection: keep-alive\r\n\r\n";
    ASSERT_EQ(::send(fd, req, sizeof req - 1, 0), static_cast<ssize_t>(sizeof req - 1));
    char buf[512];
    ASSERT_GT(::recv(fd, buf, sizeof buf, 0), 0);  // answered; the connection stays open, idle
    sockets.push_back(fd);
  }
  auto started = std::chrono::steady_clock::now();
  auto c = s.client();
  c.set_read_timeout(2, 0);
  auto probe = c.Get("/readyz");
  ASSERT_TRUE(probe) << httplib::to_string(probe.error());
  EXPECT_EQ(probe->status, 200);
  EXPECT_LT(std::chrono::steady_clock::now() - started, std::chrono::seconds(2));
  for (int fd : sockets) ::close(fd);
}

TEST(Server, ChildProcessIsKilledWhenItsBudgetIsSpent) {
  auto started = std::chrono::steady_clock::now();
  server::Reply r = server::run_in_child([] {
    std::this_thread::sleep_for(std::chrono::seconds(30));  // a tactic that ignores its interrupt
    return server::Reply{};
  }, 200, "too slow");
  EXPECT_EQ(r.status, 504);
  EXPECT_NE(r.body.find("too slow"), std::string::npos);
  EXPECT_LT(std::chrono::steady_clock::now() - started, std::chrono::seconds(3));
  server::Reply ok = server::run_in_child([] { return server::Reply{200, "application/json", "{}", "qe", 3, {}, {}}; }, 200, "");
  EXPECT_EQ(ok.status, 200);
  EXPECT_EQ(ok.body, "{}");
  EXPECT_EQ(ok.cubes, 3);
}

TEST(Server, GracefulShutdownCompletesTheInFlightRequest) {
  const int k = chain_taking(std::chrono::milliseconds(600));  // still running at the drain below
  auto s = std::make_unique<Running>();
  auto inflight = std::async(std::launch::async, [&] {
    auto r = s->client().Post("/requirements", chain(k, 600'000), "application/json");
    return r ? r->status : -1;
  });
  std::this_thread::sleep_for(std::chrono::milliseconds(150));
  s->server().drain();
  EXPECT_EQ(s->client().Get("/readyz")->status, 503);
  s->server().stop();          // stops accepting; run() returns after the in-flight request
  s->thread().join();
  EXPECT_EQ(inflight.get(), 200);
  EXPECT_FALSE(s->client().Get("/livez"));  // no longer accepting
}

}  // namespace
}  // namespace cbt::test

namespace cbt::test {
namespace {

TEST(ServeConfig, FlagsEnvironmentAndHelp) {
  server::ServeConfig c;
  std::string out;
  bool help = false;
  ::setenv("CBTREQ_PORT", "9000", 1);
  ::setenv("CBTREQ_QUEUE", "3", 1);
  ASSERT_TRUE(server::parse_serve_config({"--queue", "5", "--max-nodes=77", "--log-format", "json"}, c, out, help)) << out;
  EXPECT_EQ(c.port, 9000);         // from the environment
  EXPECT_EQ(c.queue, 5u);          // the flag wins
  EXPECT_EQ(c.limits.max_nodes, 77u);
  EXPECT_EQ(c.log_format, "json");
  EXPECT_GE(c.solver_threads, 1u);  // 0 means one per core
  ::unsetenv("CBTREQ_QUEUE");

  server::ServeConfig bad;
  EXPECT_FALSE(server::parse_serve_config({"--port", "99999"}, bad, out, help));
  EXPECT_NE(out.find("--port"), std::string::npos);
  EXPECT_FALSE(server::parse_serve_config({"--log-format", "xml"}, bad, out, help));
  EXPECT_FALSE(server::parse_serve_config({"--frobnicate"}, bad, out, help));
  ::setenv("CBTREQ_PORT", "eighty", 1);
  EXPECT_FALSE(server::parse_serve_config({}, bad, out, help));
  EXPECT_NE(out.find("CBTREQ_PORT"), std::string::npos);
  ::unsetenv("CBTREQ_PORT");

  EXPECT_FALSE(server::parse_serve_config({"--help"}, bad, out, help));
  EXPECT_TRUE(help);
  for (const char* name : {"--max-body-bytes", "CBTREQ_MAX_TIMEOUT_MS", "(default 1048576", "--shutdown-grace-ms"})
    EXPECT_NE(out.find(name), std::string::npos) << name;
}

}  // namespace
}  // namespace cbt::test
