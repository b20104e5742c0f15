// The real server, in-process on an ephemeral loopback port, spoken to over HTTP.
#include <arpa/inet.h>
#include <netinet/in.h>
#include <sys/socket.h>
#include <unistd.h>

#include <atomic>
#include <chrono>
#include <filesystem>
#include <fstream>
#include <future>
#include <set>
#include <sstream>
#include <thread>

#include <httplib.h>
#include <spdlog/spdlog.h>
#include <nlohmann/json.hpp>

#include "server/config.hpp"
#include "server/handlers.hpp"
#include "server/http_server.hpp"
#include "server/qe_child.hpp"
#include "tests/server_support.hpp"

namespace cbt::test {
namespace {

using nlohmann::json;

TEST(Server, RequirementsOfThePaperExample) {
  Running s;
  auto r = s.client().Post("/requirements", paper(), "application/json");
  ASSERT_TRUE(r);
  EXPECT_EQ(r->status, 200);
  EXPECT_EQ(r->get_header_value("Content-Type"), "application/json");
  EXPECT_EQ(json::parse(r->body)["requirements"]["formula"], "ObjectFunctioning");
}

// The execution semantics over HTTP, with both engines (qe runs in its child process), and the
// comparison of the two semantics; the cache keeps the three answers apart.
TEST(Server, ExecutionSemanticsAndCompareOverHttp) {
  server::ServeConfig config;
  config.cache_bytes = 1 << 20;
  Running s(config);
  std::ifstream in(std::string(CBTREQ_SOURCE_DIR) + "/examples/exec_fallback_effects.json");
  json doc = json::parse(in);
  auto c = s.client();
  for (const char* engine : {"allsat", "qe"}) {
    doc["options"] = {{"semantics", "execution"}, {"engine", engine}};
    auto r = c.Post("/requirements", doc.dump(), "application/json");
    ASSERT_TRUE(r);
    ASSERT_EQ(r->status, 200) << r->body;
    EXPECT_EQ(json::parse(r->body)["requirements"]["formula"], "!p & r | p & q") << engine;
    doc["options"]["semantics"] = "compare";
    r = c.Post("/requirements", doc.dump(), "application/json");
    ASSERT_TRUE(r);
    ASSERT_EQ(r->status, 200) << r->body;
    json j = json::parse(r->body);
    EXPECT_EQ(j["semantics"], "compare");
    EXPECT_EQ(j["plans"]["formula"], "r | p & q") << engine;
    EXPECT_EQ(j["execution"]["formula"], "!p & r | p & q") << engine;
    EXPECT_EQ(j["only_plans"]["formula"], "p & !q & r") << engine;
    EXPECT_EQ(j["only_plans"]["example"], (json{{"p", true}, {"q", false}, {"r", true}}));
    EXPECT_EQ(j["only_execution"]["dnf"], json::array());
    EXPECT_TRUE(j["only_execution"]["example"].is_null());
    EXPECT_EQ(j["horizon"], (json{{"plans", 2}, {"execution", 3}}));
  }
  doc["options"] = {{"semantics", "execution"}};
  auto e = c.Post("/encode", doc.dump(), "application/json");
  ASSERT_TRUE(e);
  EXPECT_EQ(e->status, 200);
  EXPECT_NE(e->body.find("execution semantics"), std::string::npos);
  doc["tree"] = {{"type", "inverter"}, {"child", {{"type", "action"}, {"action", "A"}}}};
  doc["options"] = {{"semantics", "compare"}};  // compare solves plans too: no decorators
  auto bad = c.Post("/requirements", doc.dump(), "application/json");
  ASSERT_TRUE(bad);
  EXPECT_EQ(bad->status, 422);
  EXPECT_EQ(problem_of(bad, 422)["errors"][0]["pointer"], "/tree");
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
  json doc = json::parse(paper());
  doc["initial_state"] = {{"ObjectFunctioning", false}};
  doc["options"] = {{"semantics", "execution"}};
  auto k = c.Post("/check", doc.dump(), "application/json");
  ASSERT_TRUE(k);
  EXPECT_EQ(k->status, 200) << k->body;
  EXPECT_EQ(json::parse(k->body)["check"]["holds"], false) << k->body;
  EXPECT_EQ(json::parse(k->body)["stats"]["method"], "runs") << k->body;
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
  // the work on a solver slot: /encode, /check and the writing of /validate's tree
  EXPECT_NE(m->body.find("cbtreq_solve_duration_seconds_count 3"), std::string::npos) << m->body;
  EXPECT_NE(m->body.find("cbtreq_in_flight_requests 0"), std::string::npos);
  EXPECT_NE(m->body.find("\ncbtreq_solves_running 0\n"), std::string::npos) << m->body;
  EXPECT_NE(m->body.find("\ncbtreq_solves_waiting 0\n"), std::string::npos) << m->body;
}

// BehaviorTree.CPP XML bodies, with the options as query parameters (any body takes them).
TEST(Server, XmlBodiesAndQueryParameterOptions) {
  Running s;
  auto c = s.client();
  std::ifstream in(std::string(CBTREQ_SOURCE_DIR) + "/examples/paper.xml");
  const std::string xml((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
  for (const char* type : {"application/xml", "text/xml; charset=utf-8"}) {
    auto r = c.Post("/requirements", xml, type);
    ASSERT_TRUE(r);
    ASSERT_EQ(r->status, 200) << r->body;
    EXPECT_EQ(json::parse(r->body)["semantics"], "execution");  // XML's default
    EXPECT_EQ(json::parse(r->body)["requirements"]["formula"], "ObjectFunctioning");
  }
  auto plans = c.Post("/requirements?semantics=plans&explain=true&timeout_ms=5000", xml, "application/xml");
  ASSERT_EQ(plans->status, 200) << plans->body;
  const json answer = json::parse(plans->body);
  EXPECT_EQ(answer["semantics"], "plans");
  EXPECT_GT(answer["witnesses"][0][0]["plan"][0]["nodes"][0]["line"].get<int>(), 0) << plans->body;
  auto json_too = c.Post("/requirements?semantics=execution", paper(), "application/json");
  EXPECT_EQ(json::parse(json_too->body)["semantics"], "execution");
  EXPECT_EQ(problem_of(c.Post("/requirements?engine=fast", xml, "application/xml"), 400)["detail"],
            "query parameter engine: engine must be \"allsat\" or \"qe\"");
  EXPECT_NE(
      problem_of(c.Post("/requirements?color=red", xml, "application/xml"), 400)["detail"].get<std::string>().find(
          "unknown query parameter 'color'"),
      std::string::npos);
  auto v = c.Post("/validate", xml, "application/xml");
  EXPECT_EQ(v->status, 200) << v->body;
  EXPECT_EQ(c.Post("/encode?semantics=plans", xml, "application/xml")->status, 200);
  auto bad = problem_of(
      c.Post("/requirements", "<root><BehaviorTree>\n<Nope/></BehaviorTree></root>", "application/xml"), 422);
  EXPECT_EQ(bad["errors"][0]["pointer"], "/btcpp_xml");
  EXPECT_EQ(bad["errors"][0]["line"], 2);
  EXPECT_EQ(bad["errors"][0]["element"], "Nope");
  auto include = problem_of(
      c.Post("/requirements", R"(<root><include path="/etc/passwd"/><BehaviorTree><A/></BehaviorTree></root>)",
             "application/xml"),
      422);
  EXPECT_NE(include["errors"][0]["detail"].get<std::string>().find("reads no files"), std::string::npos);
  EXPECT_EQ(problem_of(c.Post("/requirements", "<root", "application/xml"), 400)["type"],
            "urn:cbtreq:problem:malformed-xml");
  // POST /model: the skeleton of the model, as XML; no options
  auto skeleton = c.Post("/model", "<root><BehaviorTree>\n<Go/></BehaviorTree></root>", "application/xml");
  ASSERT_EQ(skeleton->status, 200) << skeleton->body;
  EXPECT_EQ(skeleton->get_header_value("Content-Type"), "application/xml");
  EXPECT_NE(skeleton->body.find("<!-- Go: used once, at line 2;"), std::string::npos) << skeleton->body;
  EXPECT_NE(skeleton->body.find(R"(<Action ID="Go" pre="" post="" />)"), std::string::npos) << skeleton->body;
  EXPECT_EQ(problem_of(c.Post("/model?semantics=plans", xml, "application/xml"), 400)["detail"],
            "POST /model takes no options: it solves nothing");
  EXPECT_EQ(problem_of(c.Post("/model", "<root>", "application/xml"), 400)["type"], "urn:cbtreq:problem:malformed-xml");
  // POST /export: the document as BT.CPP XML, which reads back to the same answer; no options
  auto exported = c.Post("/export", paper(), "application/json");
  ASSERT_EQ(exported->status, 200) << exported->body;
  EXPECT_EQ(exported->get_header_value("Content-Type"), "application/xml");
  EXPECT_NE(exported->body.find("<BehaviorTree"), std::string::npos) << exported->body;
  auto again = c.Post("/requirements?semantics=plans", exported->body, "application/xml");
  ASSERT_EQ(again->status, 200) << again->body;
  EXPECT_EQ(json::parse(again->body)["requirements"]["formula"], "ObjectFunctioning");
  EXPECT_EQ(c.Post("/export", exported->body, "application/xml")->status, 200);
  EXPECT_EQ(problem_of(c.Post("/export?semantics=plans", paper(), "application/json"), 400)["detail"],
            "POST /export takes no options: it solves nothing");
  // ?format=json: an XML body as the JSON document it stands for, which answers the same
  auto as_json = c.Post("/export?format=json", exported->body, "application/xml");
  ASSERT_EQ(as_json->status, 200) << as_json->body;
  EXPECT_EQ(as_json->get_header_value("Content-Type"), "application/json");
  const json doc = json::parse(as_json->body);
  EXPECT_EQ(doc["tree"]["type"], "sequence");
  EXPECT_EQ(doc["options"], json::parse(R"({"semantics": "execution"})"));  // an XML document's default
  auto from_json = c.Post("/requirements?semantics=plans", as_json->body, "application/json");
  ASSERT_EQ(from_json->status, 200) << from_json->body;
  EXPECT_EQ(json::parse(from_json->body)["requirements"]["formula"], "ObjectFunctioning");
  EXPECT_EQ(c.Post("/export?format=btcpp", paper(), "application/json")->body, exported->body);
  EXPECT_EQ(problem_of(c.Post("/export?format=yaml", paper(), "application/json"), 400)["detail"],
            "query parameter format: \"btcpp\" or \"json\", not 'yaml'");
  EXPECT_EQ(problem_of(c.Post("/requirements?format=json", paper(), "application/json"), 400)["detail"],
            "unknown query parameter 'format': the parameters are the document's options");
  // ?main_tree= picks an XML body's <BehaviorTree>; a JSON body names it in its own field
  const std::string two = R"(<root><BehaviorTree ID="A"><AlwaysSuccess/></BehaviorTree>
<BehaviorTree ID="B"><AlwaysFailure/></BehaviorTree></root>)";
  EXPECT_NE(problem_of(c.Post("/requirements", two, "application/xml"), 400)["detail"].get<std::string>().find(
                "several <BehaviorTree>s (A, B)"),
            std::string::npos);
  auto b = c.Post("/requirements?main_tree=B", two, "application/xml");
  ASSERT_EQ(b->status, 200) << b->body;
  EXPECT_EQ(json::parse(b->body)["requirements"]["formula"], "false");
  EXPECT_NE(problem_of(c.Post("/requirements?main_tree=B", paper(), "application/json"), 400)["detail"]
                .get<std::string>()
                .find("names it in its \"main_tree\" field"),
            std::string::npos);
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
  EXPECT_EQ(problem_of(c.Post("/requirements", "{", "application/json"), 400)["type"],
            "urn:cbtreq:problem:malformed-json");
  EXPECT_EQ(problem_of(c.Post("/requirements", R"({"tree": 1})", "application/json"), 400)["errors"][0]["pointer"],
            "/tree");
  EXPECT_EQ(problem_of(c.Get("/nowhere"), 404)["type"], "urn:cbtreq:problem:not-found");
  auto wrong = c.Get("/requirements");
  problem_of(wrong, 405);
  EXPECT_EQ(wrong->get_header_value("Allow"), "POST");
  EXPECT_EQ(c.Post("/livez", "", "application/json")->get_header_value("Allow"), "GET");
  std::string big(5000, ' ');
  big = "{\"tree\": {\"type\": \"condition\", \"condition\": \"x\"}}" + big;
  problem_of(c.Post("/requirements", big, "application/json"), 413);
  // Chunked: no Content-Length, so httplib's own limit does not apply; ours does.
  auto chunked = s.client().Post(
      "/validate",
      [&](std::size_t, httplib::DataSink& sink) {
        sink.write(big.data(), big.size());
        sink.done();
        return true;
      },
      "application/json");
  EXPECT_EQ(problem_of(chunked, 413)["type"], "urn:cbtreq:problem:payload-too-large");
  EXPECT_EQ(problem_of(s.client().Post("/requirements", "tree", "text/plain"), 415)["type"],
            "urn:cbtreq:problem:unsupported-media-type");
  auto unknown =
      problem_of(c.Post("/requirements", R"({"tree": {"type": "action", "action": "Pas"}})", "application/json"), 422);
  EXPECT_EQ(unknown["errors"][0]["pointer"], "/tree/action");
  EXPECT_EQ(problem_of(c.Post("/requirements", fallback_chain_document(8, R"({"max_cubes": 3})"), "application/json"),
                       422)["type"],
            "urn:cbtreq:problem:result-too-large");
  EXPECT_EQ(problem_of(c.Post("/requirements", chain(14, 50), "application/json"), 504)["type"],
            "urn:cbtreq:problem:timeout");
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
  s.wait_for_solves(1);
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

// The gauge of the solves in flight names each one's engine and the path its Progress says;
// every solved answer adds its solve time per cube to the histogram.
TEST(Server, MetricsShowTheSolvesInFlightAndTheTimePerCube) {
  Running s;
  const auto in_flight = [&](const std::string& engine, const std::string& path) {
    const std::string m = s.client().Get("/metrics")->body,
                      key = "cbtreq_solves_in_flight{engine=\"" + engine + "\",path=\"" + path + "\"} ";
    const std::size_t at = m.find(key);
    EXPECT_NE(at, std::string::npos) << m;
    return at == std::string::npos ? -1 : std::stoi(m.substr(at + key.size()));
  };
  for (const char* engine : {"allsat", "qe"}) {
    json doc = json::parse(chain(16, 1500));
    doc["options"]["engine"] = engine;
    auto slow = std::async(std::launch::async,
                           [&] { return s.client().Post("/requirements", doc.dump(), "application/json")->status; });
    s.wait_for_solves(1);
    // allsat: the path it is on (the summaries first, then the enumeration); qe runs in a child
    bool seen = false;
    for (int i = 0; i < 300 && !seen; ++i) {
      seen = std::string(engine) == "qe" ? in_flight("qe", "none") == 1
                                         : in_flight("allsat", "summaries") + in_flight("allsat", "enumeration") == 1;
      if (!seen) std::this_thread::sleep_for(std::chrono::milliseconds(10));
    }
    EXPECT_TRUE(seen) << engine;
    EXPECT_EQ(in_flight("allsat", "none") + in_flight("allsat", "runs") + in_flight("allsat", "elimination"), 0);
    slow.get();
  }
  for (const char* path : {"none", "summaries", "enumeration", "elimination", "runs"}) {
    EXPECT_EQ(in_flight("allsat", path), 0) << path;
    EXPECT_EQ(in_flight("qe", path), 0) << path;
  }
  const std::string before = s.client().Get("/metrics")->body;
  EXPECT_NE(before.find("\ncbtreq_solve_seconds_per_cube_count 0\n"), std::string::npos) << before;
  ASSERT_EQ(s.client().Post("/requirements", paper(), "application/json")->status, 200);
  const std::string after = s.client().Get("/metrics")->body;
  EXPECT_NE(after.find("\ncbtreq_solve_seconds_per_cube_count 1\n"), std::string::npos) << after;
  EXPECT_NE(after.find("cbtreq_solve_seconds_per_cube_bucket{le=\"1\"} 1\n"), std::string::npos) << after;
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
  s.wait_for_solves(1);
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
  // (seen once under ASan; docs/limits.md, "Known limits").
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

// The qe children of this process still running (their command line is "cbtreq qe-child PID").
int live_qe_children() {
  int n = 0;
  const std::string me = std::to_string(::getpid());
  for (const auto& entry : std::filesystem::directory_iterator("/proc")) {
    std::ifstream in(entry.path() / "cmdline");
    std::string cmd((std::istreambuf_iterator<char>(in)), {});
    if (cmd == std::string("cbtreq\0qe-child\0", 16) + me + '\0') ++n;
  }
  return n;
}

api::Overrides qe_for(std::uint64_t timeout_ms) {
  api::Overrides o;
  o.set("engine", "qe");
  o.set("timeout_ms", std::to_string(timeout_ms));
  return o;
}

TEST(Server, QeChildIsSpawnedAndKilledWhenItsBudgetIsSpent) {
  server::set_child_executable(CBTREQ_BIN);
  api::Limits limits;
  auto started = std::chrono::steady_clock::now();
  // The child is told it has ten minutes for a solve that needs minutes (qe on a chain of 14
  // fallbacks): it must be killed at the caller's budget plus 1 s.
  server::Reply r = server::solve_in_child(chain(14, 600'000), limits, qe_for(600'000), 200, "too slow");
  EXPECT_EQ(r.status, 504) << r.body;
  EXPECT_NE(r.body.find("too slow"), std::string::npos);
  EXPECT_LT(std::chrono::steady_clock::now() - started, std::chrono::seconds(5));
  EXPECT_EQ(live_qe_children(), 0);
  server::Reply ok = server::solve_in_child(paper(), limits, qe_for(10'000), 10'000, "");
  EXPECT_EQ(ok.status, 200) << ok.body;
  EXPECT_EQ(json::parse(ok.body)["requirements"]["formula"], "ObjectFunctioning");
  EXPECT_EQ(json::parse(ok.body)["engine"], "qe");
  EXPECT_EQ(ok.cubes, 1);
}

TEST(Server, GracefulShutdownCompletesTheInFlightRequest) {
  const int k = chain_taking(std::chrono::milliseconds(600));  // still running at the drain below
  auto s = std::make_unique<Running>();
  auto inflight = std::async(std::launch::async, [&] {
    auto r = s->client().Post("/requirements", chain(k, 600'000), "application/json");
    return r ? r->status : -1;
  });
  s->wait_for_solves(1);
  s->server().drain();
  EXPECT_EQ(s->client().Get("/readyz")->status, 503);
  s->server().stop();  // stops accepting; run() returns after the in-flight request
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
  ASSERT_TRUE(server::parse_serve_config({"--queue", "5", "--max-nodes=77", "--log-format", "json"}, c, out, help))
      << out;
  EXPECT_EQ(c.port, 9000);  // from the environment
  EXPECT_EQ(c.queue, 5u);   // the flag wins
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
