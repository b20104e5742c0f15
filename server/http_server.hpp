// The HTTP service on cpp-httplib: routes, limits, admission, request ids, access logs,
// metrics and graceful shutdown. Handlers only move bytes to server/handlers.hpp and back.
//
// Threads. httplib gives every connection a worker for its whole keep-alive life, so the
// connection pool (--http-threads, 128) is sized well above the idle keep-alive connections
// one expects (a health probe is answered with 64 idle ones open; tested), and idle ones are
// closed after --keep-alive-timeout-s. Solves are admitted separately: at most --threads run
// at once, at most --queue wait, and the rest get 503 at once instead of an unbounded queue.
// With --cache-bytes, repeated /requirements documents are answered from the result cache
// (server/cache.hpp), marked by an X-Cache header.
#pragma once

#include <atomic>
#include <memory>
#include <string>
#include <utility>
#include <vector>

#include "server/config.hpp"
#include "server/metrics.hpp"

namespace httplib {
class Server;
}

namespace cbt::server {

class Admission;
class ResultCache;

class HttpServer {
 public:
  explicit HttpServer(ServeConfig config);
  ~HttpServer();

  int bind();            // binds host:port (port 0: any); returns the port, or -1
  bool run();            // serves until stop(); false if it could not
  void stop();           // stops accepting; run() returns once in-flight requests are done
  void drain();          // /readyz answers 503 from now on (first step of a graceful stop)
  const Metrics& metrics() const { return metrics_; }

 private:
  void register_routes();
  void register_hooks();

  ServeConfig config_;
  std::unique_ptr<httplib::Server> http_;
  std::unique_ptr<Admission> admission_;
  std::unique_ptr<ResultCache> cache_;  // null when --cache-bytes is 0
  Metrics metrics_;
  std::atomic<bool> draining_{false};
};

// Sets spdlog's level and format (text or json) from the configuration.
void configure_logging(const ServeConfig& config);

// Every (path, method) the server answers; the OpenAPI document must list exactly these.
std::vector<std::pair<std::string, std::string>> served_routes();

// Runs `cbtreq serve`: logs the start-up line, serves, and on SIGTERM/SIGINT drains, waits up to
// --shutdown-grace-ms for in-flight requests, and returns the exit code (0).
int serve(const ServeConfig& config);

}  // namespace cbt::server
