// The real server for tests: in-process on an ephemeral loopback port, with the documents the
// server tests send. Shared by server_test.cpp and hostile_test.cpp.
#pragma once

#include <algorithm>
#include <chrono>
#include <fstream>
#include <memory>
#include <sstream>
#include <string>
#include <thread>

#include <httplib.h>
#include <spdlog/spdlog.h>
#include <nlohmann/json.hpp>

#include "server/config.hpp"
#include "server/http_server.hpp"
#include "server/qe_child.hpp"
#include "tests/support.hpp"

namespace cbt::test {

using nlohmann::json;

inline std::string paper() {
  std::ifstream in(std::string(CBTREQ_SOURCE_DIR) + "/examples/paper.json");
  std::stringstream ss;
  ss << in.rdbuf();
  return ss.str();
}

// A chain of k fallbacks: R has 2^k prime cubes, so its cost is set by k (on the project's
// machine k = 14 took ~1.7 s, k = 16 ~28 s): slow solves that need no sleeping handler.
inline std::string chain(int k, std::uint64_t timeout_ms) {
  return fallback_chain_document(k, R"({"timeout_ms": )" + std::to_string(timeout_ms) + R"(, "max_cubes": 100000})");
}

// The shortest chain whose solve takes at least `at_least` in this build: a sanitizer build is
// tens of times slower than a release build, so a fixed k is either instant or endless in one.
// Each k is timed twice and the faster run counts, after one warm-up solve, so that neither a
// process's first solve (Z3's pages faulted in) nor a burst of load makes a small k look slow.
inline int chain_taking(std::chrono::milliseconds at_least) {
  auto time_of = [](const api::Request& req) {
    auto started = std::chrono::steady_clock::now();
    solve(req.model, req.options);
    return std::chrono::steady_clock::now() - started;
  };
  time_of(parse_ok(chain(2, 600'000)));
  for (int k = 6;; ++k) {
    api::Request req = parse_ok(chain(k, 600'000));
    if (k == 16 || std::min(time_of(req), time_of(req)) >= at_least) return k;
  }
}

// Starts the server on a free port, waits until it answers, and stops and joins it at the end.
class Running {
 public:
  explicit Running(server::ServeConfig config = {}) {
    server::set_child_executable(CBTREQ_BIN);  // qe solves spawn the real binary, not this test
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
  // Polls /metrics until `n` solves hold a solver thread: what orders a test's requests, not
  // a sleep.
  void wait_for_solves(std::uint64_t n) const {
    for (int i = 0; i < 3000; ++i) {
      auto r = client().Get("/metrics");
      const std::string key = "\ncbtreq_solves_running ";
      if (r && r->body.find(key) != std::string::npos &&
          std::stoull(r->body.substr(r->body.find(key) + key.size())) >= n)
        return;
      std::this_thread::sleep_for(std::chrono::milliseconds(10));
    }
    ADD_FAILURE() << "no " << n << " solves running within 30 s";
  }
  // Waits until every open connection is an idle one: the worker of a connection whose client
  // just closed (the fixture's own /livez) is neither idle nor free until it has seen the close,
  // and a test that takes every worker would have its last connection refused meanwhile.
  void wait_until_connections_idle() const {
    for (int i = 0; i < 1000 && server_->connections()[0] != server_->connections()[1]; ++i)
      std::this_thread::sleep_for(std::chrono::milliseconds(10));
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

inline json problem_of(const httplib::Result& r, int status) {
  EXPECT_TRUE(r) << httplib::to_string(r.error());
  if (!r) return {};
  EXPECT_EQ(r->status, status) << r->body;
  EXPECT_EQ(r->get_header_value("Content-Type"), "application/problem+json") << status;
  EXPECT_TRUE(r->has_header("X-Request-Id"));
  auto j = json::parse(r->body);
  EXPECT_EQ(j["status"], status);
  return j;
}

}  // namespace cbt::test
