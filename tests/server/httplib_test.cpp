// The internals of cpp-httplib that server/connection.hpp relies on, by the numbers of its
// list: each test fails when cpp-httplib stops behaving so, and names the assumption.
#include <gtest/gtest.h>
#include <zlib.h>

#include <atomic>
#include <chrono>
#include <future>
#include <string>
#include <thread>

#include <httplib.h>

#include "server/config.hpp"
#include "server/connection.hpp"
#include "server/http_server.hpp"
#include "tests/raw_client.hpp"

namespace cbt::test {
namespace {

using std::chrono::milliseconds;

// A server (ours or a plain httplib one) on a free loopback port, listening until destroyed.
template <class Server>
class Listening {
 public:
  template <class... Args>
  explicit Listening(Args&&... args) : server(std::forward<Args>(args)...) {}
  void start() {
    port = server.bind_to_any_port("127.0.0.1");
    thread = std::thread([this] { server.listen_after_bind(); });
    while (!server.is_running()) std::this_thread::sleep_for(milliseconds(5));
  }
  ~Listening() {
    server.stop();
    if (thread.joinable()) thread.join();
  }
  Server server;
  int port = -1;
  std::thread thread;
};

std::string get(const std::string& path, const std::string& headers = "") {
  return "GET " + path + " HTTP/1.1\r\nHost: t\r\n" + headers + "\r\n";
}

// The body of the last reply in `bytes`.
std::string last_body(const std::string& bytes) { return bytes.substr(bytes.rfind("\r\n\r\n") + 4); }

// 1 and 2: every accepted socket reaches the override, and our workers are the task queue:
// they hold the connections (counted, idle while they wait for a next request), and the
// override makes room for one past them by closing an idle one (the 503 when none is idle:
// Hostile.ConnectionsBeyondTheWorkersAreAnsweredAtOnce).
TEST(Httplib, AcceptedSocketsReachTheOverrideWhoseWorkersAreTheTaskQueue) {
  server::ConnectionLimits limits;
  limits.max_connections = 2;
  Listening<server::ConnectionServer> s(limits);
  s.server.Get("/n", [](const httplib::Request&, httplib::Response& res) { res.set_content("n\n", "text/plain"); });
  s.start();
  Raw a(s.port), b(s.port);
  for (Raw* r : {&a, &b}) {
    ASSERT_TRUE(r->send(get("/n")));
    ASSERT_EQ(statuses(r->replies(1)), std::vector<int>{200});
  }
  for (int i = 0; i < 1000 && (s.server.counts().open != 2 || s.server.counts().idle != 2); ++i)
    std::this_thread::sleep_for(milliseconds(10));
  ASSERT_EQ(s.server.counts().open, 2u) << "the accepted sockets did not reach ConnectionServer's workers";
  ASSERT_EQ(s.server.counts().idle, 2u);
  Raw c(s.port);
  ASSERT_TRUE(c.send(get("/n", "Connection: close\r\n")));
  EXPECT_EQ(statuses(c.read()), std::vector<int>{200}) << "the override did not make room";
  EXPECT_EQ(s.server.counts().evicted, 1u);
  EXPECT_EQ(s.server.counts().refused, 0u);
}

// A connection that has not yet sent its first request is not idle: closing it could drop a
// request already on its way, which its client would not know to send again. A newcomer is
// then refused (HttpServer's 503; a bare ConnectionServer closes it), and the waiting
// connections are served.
TEST(Httplib, ANewConnectionIsNotIdleBeforeItsFirstRequest) {
  server::ConnectionLimits limits;
  limits.max_connections = 2;
  Listening<server::ConnectionServer> s(limits);
  s.server.Get("/n", [](const httplib::Request&, httplib::Response& res) { res.set_content("n\n", "text/plain"); });
  s.start();
  Raw a(s.port), b(s.port);
  for (int i = 0; i < 1000 && s.server.counts().open != 2; ++i) std::this_thread::sleep_for(milliseconds(10));
  ASSERT_EQ(s.server.counts().open, 2u);
  EXPECT_EQ(s.server.counts().idle, 0u);
  Raw c(s.port);
  EXPECT_EQ(c.read(milliseconds(1000)), "");
  EXPECT_TRUE(c.closed());
  EXPECT_EQ(s.server.counts().refused, 1u);
  EXPECT_EQ(s.server.counts().evicted, 0u);
  for (Raw* r : {&a, &b}) {
    ASSERT_TRUE(r->send(get("/n")));
    EXPECT_EQ(statuses(r->replies(1)), std::vector<int>{200});
  }
}

// 3: process_request() reads one request from our stream and writes its reply to it: three
// pipelined requests in one write get three replies, in order.
TEST(Httplib, ProcessRequestReadsOneRequestOfTheStream) {
  Listening<server::ConnectionServer> s(server::ConnectionLimits{});
  std::atomic<int> hits{0};
  s.server.Get("/n", [&](const httplib::Request&, httplib::Response& res) {
    res.set_content(std::to_string(++hits) + "\n", "text/plain");
  });
  s.start();
  Raw r(s.port);
  ASSERT_TRUE(r.send(get("/n") + get("/n") + get("/n")));
  const std::string replies = r.replies(3);
  EXPECT_EQ(statuses(replies), (std::vector<int>{200, 200, 200}));
  const std::size_t one = replies.find("\r\n\r\n1\n"), two = replies.find("\r\n\r\n2\n"),
                    three = replies.find("\r\n\r\n3\n");
  EXPECT_TRUE(one < two && two < three && three != std::string::npos) << replies;
}

// 4: svr_sock_ is INVALID_SOCKET once stop() has run (stopping() reads it).
TEST(Httplib, TheListeningSocketIsInvalidOnceStopped) {
  auto s = std::make_unique<Listening<server::ConnectionServer>>(server::ConnectionLimits{});
  s->start();
  EXPECT_FALSE(s->server.stopping());
  s->server.stop();
  s->thread.join();
  EXPECT_TRUE(s->server.stopping());
}

// 5: httplib percent-decodes header values, so framing must be read from the raw head.
TEST(Httplib, HeaderValuesArePercentDecoded) {
  Listening<httplib::Server> s;
  s.server.Get("/h", [](const httplib::Request& req, httplib::Response& res) {
    res.set_content(req.get_header_value("X-Probe"), "text/plain");
  });
  s.start();
  Raw r(s.port);
  ASSERT_TRUE(r.send(get("/h", "X-Probe: %41%42\r\nConnection: close\r\n")));
  EXPECT_EQ(last_body(r.read()), "AB");
}

// 6: httplib's default socket options let a second server bind a taken port (SO_REUSEPORT);
// cbtreq's server, with its own options, does not bind it.
TEST(Httplib, DefaultSocketOptionsShareATakenPort) {
  httplib::Server first, second;
  const int port = first.bind_to_any_port("127.0.0.1");
  ASSERT_GT(port, 0);
  EXPECT_TRUE(second.bind_to_port("127.0.0.1", port)) << "httplib no longer shares ports by default";
  server::ServeConfig config;
  config.host = "127.0.0.1";
  config.port = port;
  server::HttpServer ours(config);
  EXPECT_EQ(ours.bind(), -1) << "cbtreq bound a port another server holds";
}

// 7: httplib decodes a body by the Content-Encoding it finds when the body is read; a handler
// that removed it first reads the bytes as sent.
TEST(Httplib, AHandlerThatForgetsTheContentEncodingReadsTheBodyAsSent) {
  std::string plain(10'000, 'a');
  uLongf size = compressBound(static_cast<uLong>(plain.size()));
  std::string deflated(size, '\0');
  ASSERT_EQ(compress(reinterpret_cast<Bytef*>(deflated.data()), &size, reinterpret_cast<const Bytef*>(plain.data()),
                     static_cast<uLong>(plain.size())),
            Z_OK);
  deflated.resize(size);
  Listening<httplib::Server> s;
  for (const bool forget : {false, true})
    s.server.Post(forget ? "/forget" : "/keep",
                  [forget](const httplib::Request& req, httplib::Response& res, const httplib::ContentReader& reader) {
                    if (forget) server::forget_content_encoding(req);
                    std::string body;
                    reader([&](const char* data, std::size_t n) {
                      body.append(data, n);
                      return true;
                    });
                    res.set_content(std::to_string(body.size()), "text/plain");
                  });
  s.start();
  auto post = [&](const std::string& path) {
    Raw r(s.port);
    r.send("POST " + path +
           " HTTP/1.1\r\nHost: t\r\nContent-Encoding: deflate\r\nConnection: close\r\nContent-Length: " +
           std::to_string(deflated.size()) + "\r\n\r\n" + deflated);
    return r.read();
  };
  EXPECT_EQ(last_body(post("/forget")), std::to_string(deflated.size()));
  const std::string kept = post("/keep");  // decoded (10000), or refused where httplib has no zlib
  EXPECT_NE(last_body(kept), std::to_string(deflated.size())) << kept;
}

// 8: a stop() before listening has begun is lost; HttpServer::stop_within() repeats it, so a
// signal right after the start still stops the service (it once waited out the 30 s grace).
TEST(Httplib, AStopBeforeListeningIsLostAndStopWithinRepeatsIt) {
  {
    httplib::Server plain;
    ASSERT_GT(plain.bind_to_any_port("127.0.0.1"), 0);
    plain.stop();
    std::thread listener([&] { plain.listen_after_bind(); });
    for (int i = 0; i < 500 && !plain.is_running(); ++i) std::this_thread::sleep_for(milliseconds(5));
    std::this_thread::sleep_for(milliseconds(100));
    EXPECT_TRUE(plain.is_running()) << "httplib's stop() before listening is no longer lost";
    plain.stop();
    listener.join();
  }
  server::ServeConfig config;
  config.host = "127.0.0.1";
  config.port = 0;
  server::HttpServer ours(config);
  ASSERT_GT(ours.bind(), 0);
  std::promise<void> returned;
  std::future<void> listening = returned.get_future();
  std::thread listener([&] {
    std::this_thread::sleep_for(milliseconds(300));  // the stop below comes first
    ours.run();
    returned.set_value();
  });
  EXPECT_TRUE(ours.stop_within(listening, std::chrono::seconds(20)));
  listener.join();
}

}  // namespace
}  // namespace cbt::test
