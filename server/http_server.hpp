// The HTTP service: routes, admission, request ids, access logs, metrics and graceful
// shutdown, over the connection layer of server/connection.hpp. Routes only move bytes to
// server/handlers.hpp and back.
//
// A request is read and parsed (and looked up in the result cache) by its connection's worker
// without a solver slot; only a solve or an encoding waits for one of the --threads slots (at
// most --queue wait, the rest get 503 at once). Each slot keeps its own Z3 workspace.
#pragma once

#include <array>
#include <atomic>
#include <chrono>
#include <cstdint>
#include <functional>
#include <future>
#include <memory>
#include <string>
#include <utility>
#include <vector>

#include "server/config.hpp"
#include "server/metrics.hpp"

namespace httplib {
struct Request;
struct Response;
class ContentReader;
}  // namespace httplib

namespace cbt {
class Workspace;
}

namespace cbt::server {

class Admission;
class ConnectionServer;
class ResultCache;
struct Reply;

class HttpServer {
 public:
  explicit HttpServer(ServeConfig config);
  ~HttpServer();

  int bind();   // binds host:port (port 0: any); returns the port, or -1
  bool run();   // serves until stop(); false if it could not
  void stop();  // stops accepting; run() returns once in-flight requests are done
  // stop(), then waits at most `grace` until `listening` (set when run() returned on its
  // thread) is ready: true when it was. stop() is repeated while waiting, since one made before
  // run() has begun to listen is lost (cpp-httplib's stop() does nothing then).
  bool stop_within(std::future<void>& listening, std::chrono::milliseconds grace);
  void drain();  // /readyz answers 503 and replies say Connection: close from now on
  const Metrics& metrics() const { return metrics_; }
  // Connections open, idle, refused and evicted (server/connection.hpp).
  std::array<std::uint64_t, 4> connections() const;

 private:
  void register_hooks();
  void register_head_hooks();  // pre-routing and Expect: 100-continue: the head read
  void answer_error(const httplib::Request& req, httplib::Response& res) const;
  void register_routes();
  // The routes, one function each.
  void post_requirements(const httplib::Request& req, httplib::Response& res, const httplib::ContentReader& reader);
  void post_check(const httplib::Request& req, httplib::Response& res, const httplib::ContentReader& reader);
  void post_encode(const httplib::Request& req, httplib::Response& res, const httplib::ContentReader& reader);
  void post_validate(const httplib::Request& req, httplib::Response& res, const httplib::ContentReader& reader);
  void post_artifact(const httplib::Request& req, httplib::Response& res, const httplib::ContentReader& reader,
                     const std::function<Reply(std::string_view, const api::Limits&)>& handle);
  void post_export(const httplib::Request& req, httplib::Response& res, const httplib::ContentReader& reader);
  void get_ready(const httplib::Request& req, httplib::Response& res);
  void get_metrics(const httplib::Request& req, httplib::Response& res);
  // Reads a POST body within the limits, and the query parameters as options over the
  // document's (`o`); an XML body becomes the JSON document {"btcpp_xml": body}. False when it
  // answered instead: a problem with the body (then left unread, and the connection closes) or
  // a parameter, or 503 while draining.
  bool read_body(const httplib::Request& req, httplib::Response& res, const httplib::ContentReader& reader,
                 std::string& body, api::Overrides& o);
  bool receive_body(const httplib::Request& req, httplib::Response& res, const httplib::ContentReader& reader,
                    std::string& body);
  // One access line and the request metrics, from the thread's request context.
  void log_access(const std::string& method, const std::string& path, int status, std::size_t bytes_out);
  // The reply to a request httplib cannot answer (connection layer, set_unanswered_reply).
  std::string unanswered_reply(int status);
  // Runs `work` on a solver slot and its workspace, or answers 503 when none is to be had;
  // `engine`: the solve's, for the metrics (none for the work of /encode, /validate, ...).
  template <class Work>
  bool with_solver(httplib::Response& res, std::optional<Engine> engine, Work&& work);

  Metrics::Solvers solvers() const;  // admission's counts and the solves on the slots now

  // A solver thread's workspace, and the engine of the solve on it now (-1: none), which
  // /metrics reads with the workspace's Progress.
  struct SolverSlot {
    Workspace workspace;
    std::atomic<int> engine{-1};
  };

  ServeConfig config_;
  std::unique_ptr<ConnectionServer> http_;
  std::unique_ptr<Admission> admission_;
  std::vector<std::unique_ptr<SolverSlot>> slots_;  // one per solver thread
  std::unique_ptr<ResultCache> cache_;              // null when --cache-bytes is 0
  Metrics metrics_;
};

// Sets spdlog's level and format (text or json) from the configuration.
void configure_logging(const ServeConfig& config);

// Every (path, method) the server answers; the OpenAPI document must list exactly these.
std::vector<std::pair<std::string, std::string>> served_routes();

// Runs `cbtreq serve`: logs the start-up line, serves, and on SIGTERM/SIGINT/SIGHUP drains, waits up to
// --shutdown-grace-ms for in-flight requests, and returns the exit code (0).
int serve(const ServeConfig& config);

}  // namespace cbt::server
