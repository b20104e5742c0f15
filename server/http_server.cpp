#include "server/http_server.hpp"

#include <malloc.h>
#include <pthread.h>
#include <signal.h>
#include <z3.h>

#include <chrono>
#include <cstdlib>
#include <cmath>
#include <future>
#include <random>
#include <thread>

#include <httplib.h>
#include <nlohmann/json.hpp>
#include <spdlog/spdlog.h>

#include "api/openapi.hpp"
#include "server/admission.hpp"
#include "server/cache.hpp"
#include "server/handlers.hpp"

namespace cbt::server {
namespace {

using Clock = std::chrono::steady_clock;

// What the access log needs about the request a worker thread is handling. httplib runs
// pre-routing, the handler and the logger of one request on one thread, one request at a time.
struct RequestContext {
  Clock::time_point start;
  std::string id;
  std::string route;
  std::string engine;
  std::int64_t cubes = -1;
  std::size_t bytes_in = 0;
};
thread_local RequestContext current;
bool json_logs = false;

// One log event: `key=value` pairs after the message in text, one JSON object per line in json.
void log_event(spdlog::level::level_enum level, const std::string& msg, const nlohmann::ordered_json& fields) {
  if (json_logs) {
    nlohmann::ordered_json line = {{"msg", msg}};
    for (const auto& [k, v] : fields.items()) line[k] = v;
    spdlog::log(level, "{}", line.dump().substr(1));  // the pattern opened the object
    return;
  }
  std::string text = msg;
  for (const auto& [k, v] : fields.items()) text += " " + k + "=" + (v.is_string() ? v.get<std::string>() : v.dump());
  spdlog::log(level, "{}", text);
}

// The routes and their methods: the 404/405 decision and the OpenAPI test both use this.
struct Route { const char* path; const char* method; };
constexpr Route kRoutes[] = {
    {"/requirements", "POST"}, {"/validate", "POST"}, {"/encode", "POST"},
    {"/livez", "GET"},         {"/readyz", "GET"},    {"/healthz", "GET"},
    {"/version", "GET"},       {"/metrics", "GET"},   {"/openapi.json", "GET"},
};

const Route* find_route(const std::string& path) {
  for (const Route& r : kRoutes)
    if (path == r.path) return &r;
  return nullptr;
}

std::string new_request_id() {
  thread_local std::mt19937_64 rng{std::random_device{}()};
  char buf[17];
  std::snprintf(buf, sizeof buf, "%016llx", static_cast<unsigned long long>(rng()));
  return buf;
}

// A client's id is echoed if it is short printable ASCII without spaces; otherwise a new one.
std::string request_id(const httplib::Request& req) {
  std::string id = req.get_header_value("X-Request-Id");
  bool ok = !id.empty() && id.size() <= 128;
  for (char c : id) ok = ok && c > 32 && c < 127;
  return ok ? id : new_request_id();
}

void send_problem(httplib::Response& res, const api::Problem& p) {
  res.status = p.status;
  res.set_content(api::to_body(p), "application/problem+json");
}

api::Problem http_problem(int status) {
  switch (status) {
    case 400: return {"bad-request", "Bad request", 400, "the HTTP request could not be read", {}};
    case 404: return {"not-found", "Not found", 404, "no such route; see GET /openapi.json", {}};
    case 408: return {"request-timeout", "Request timeout", 408, "the request did not arrive in time", {}};
    case 413: return api::payload_too_large("the body is larger than the limit");
    case 414: return {"uri-too-long", "URI too long", 414, "the request line is too long", {}};
    default: return {"http-error", "HTTP error", status, "the request failed with HTTP status " + std::to_string(status), {}};
  }
}

bool is_json(const httplib::Request& req) {
  if (!req.has_header("Content-Type")) return true;  // curl -d without -H, and friends
  std::string type = req.get_header_value("Content-Type");
  type = type.substr(0, type.find(';'));
  while (!type.empty() && type.back() == ' ') type.pop_back();
  return type == "application/json" || (type.size() > 5 && type.compare(type.size() - 5, 5, "+json") == 0);
}

}  // namespace

HttpServer::HttpServer(ServeConfig config)
    : config_(std::move(config)),
      http_(std::make_unique<httplib::Server>()),
      admission_(std::make_unique<Admission>(config_.solver_threads, config_.queue)),
      cache_(config_.cache_bytes ? std::make_unique<ResultCache>(config_.cache_bytes) : nullptr) {
  const unsigned threads = config_.http_threads;
  http_->new_task_queue = [threads] { return new httplib::ThreadPool(threads); };
  http_->set_tcp_nodelay(true);  // without it: 75 requests/s per connection (Nagle + delayed ACK)
  http_->set_keep_alive_timeout(config_.keep_alive_timeout_s);
  http_->set_keep_alive_max_count(config_.keep_alive_max);
  http_->set_read_timeout(config_.read_timeout_s, 0);
  http_->set_write_timeout(config_.read_timeout_s, 0);
  // Enforced by httplib for bodies with Content-Length only; chunked bodies are capped while
  // read (read_body below).
  http_->set_payload_max_length(config_.limits.max_body_bytes);
  register_hooks();
  register_routes();
}

HttpServer::~HttpServer() = default;

int HttpServer::bind() {
  if (config_.port == 0) return http_->bind_to_any_port(config_.host);
  return http_->bind_to_port(config_.host, config_.port) ? config_.port : -1;
}

bool HttpServer::run() { return http_->listen_after_bind(); }
void HttpServer::stop() { http_->stop(); }
void HttpServer::drain() { draining_ = true; }

void HttpServer::register_hooks() {
  http_->set_pre_routing_handler([](const httplib::Request& req, httplib::Response& res) {
    current = {Clock::now(), request_id(req), find_route(req.path) ? req.path : "other", {}, -1, 0};
    res.set_header("X-Request-Id", current.id);
    return httplib::Server::HandlerResponse::Unhandled;
  });
  // httplib calls this for every status >= 400, ours included: leave problem bodies alone.
  http_->set_error_handler(httplib::Server::HandlerWithResponse([](const httplib::Request& req, httplib::Response& res) {
    if (!res.body.empty()) return httplib::Server::HandlerResponse::Unhandled;
    if (!res.has_header("X-Request-Id")) res.set_header("X-Request-Id", current.id.empty() ? new_request_id() : current.id);
    const Route* route = find_route(req.path);
    if (res.status == 404 && route) {
      res.status = 405;
      res.set_header("Allow", route->method);
      send_problem(res, {"method-not-allowed", "Method not allowed", 405,
                         std::string(req.path) + " answers " + route->method + " only", {}});
    } else {
      send_problem(res, http_problem(res.status));
    }
    return httplib::Server::HandlerResponse::Handled;
  }));
  http_->set_exception_handler([](const httplib::Request&, httplib::Response& res, std::exception_ptr ep) {
    std::string what = "unknown exception";
    try {
      std::rethrow_exception(ep);
    } catch (const std::exception& e) {
      what = e.what();
    } catch (...) {
    }
    log_event(spdlog::level::err, "internal error", {{"id", current.id}, {"error", what}});
    send_problem(res, api::internal_error(what));
  });
  http_->set_logger([this](const httplib::Request& req, const httplib::Response& res) {
    double seconds = std::chrono::duration<double>(Clock::now() - current.start).count();
    metrics_.request_done(current.route, res.status, seconds);
    if (!spdlog::should_log(spdlog::level::info)) return;  // spare building the line
    nlohmann::ordered_json f = {{"id", current.id},          {"method", req.method},
                                {"path", req.path},          {"status", res.status},
                                {"bytes_in", current.bytes_in}, {"bytes_out", res.body.size()},
                                {"duration_ms", std::round(seconds * 1e6) / 1e3}};
    if (!current.engine.empty()) f["engine"] = current.engine;
    if (current.cubes >= 0) f["cubes"] = current.cubes;
    log_event(spdlog::level::info, "access", f);
  });
}

void HttpServer::register_routes() {
  const api::Limits limits = config_.limits;
  // Reads the body, capping it at the limit whether or not it came chunked. False: answered.
  auto read_body = [limits](const httplib::Request& req, httplib::Response& res, const httplib::ContentReader& reader,
                            std::string& body) {
    if (!is_json(req)) {
      res.set_header("Connection", "close");  // the body is left unread
      send_problem(res, {"unsupported-media-type", "Unsupported media type", 415,
                         "the body must be application/json, not " + req.get_header_value("Content-Type"), {}});
      return false;
    }
    // With a Content-Length over the limit httplib hands the reader nothing; answer from the header.
    bool over = req.has_header("Content-Length") &&
                std::strtoull(req.get_header_value("Content-Length").c_str(), nullptr, 10) > limits.max_body_bytes;
    if (!over) reader([&](const char* data, std::size_t n) {
      if (body.size() + n > limits.max_body_bytes) {
        over = true;
        return false;
      }
      body.append(data, n);
      return true;
    });
    current.bytes_in = body.size();
    if (over) {
      res.set_header("Connection", "close");
      send_problem(res, api::payload_too_large("the body is larger than " + std::to_string(limits.max_body_bytes) +
                                               " bytes (the limit)"));
      return false;
    }
    return true;
  };
  auto send = [](httplib::Response& res, const Reply& r) {
    res.status = r.status;
    if (!r.cache.empty()) res.set_header("X-Cache", r.cache);
    res.set_content(r.body, r.content_type.c_str());
  };
  // A solve-like route: admission, then the handler; 503 with Retry-After when full.
  auto admitted = [this, read_body, send](auto handler) {
    return [this, read_body, send, handler](const httplib::Request& req, httplib::Response& res,
                                            const httplib::ContentReader& reader) {
      std::string body;
      if (!read_body(req, res, reader, body)) return;
      if (!admission_->enter()) {
        metrics_.rejection();
        res.set_header("Retry-After", "1");
        send_problem(res, {"overloaded", "Service overloaded", 503,
                           "every solver thread is busy and the wait queue is full; retry shortly", {}});
        return;
      }
      metrics_.in_flight(1);
      auto start = Clock::now();
      Reply r;
      try {
        r = handler(body);
      } catch (...) {
        metrics_.in_flight(-1);
        admission_->leave();
        throw;
      }
      metrics_.in_flight(-1);
      admission_->leave();
      metrics_.solve_done(std::chrono::duration<double>(Clock::now() - start).count());
      if (r.status == 504) metrics_.timeout();
      current.engine = r.engine;
      current.cubes = r.cubes;
      send(res, r);
    };
  };
  http_->Post("/requirements", admitted([this, limits](const std::string& b) {
    return handle_requirements(b, limits, {}, cache_.get());
  }));
  http_->Post("/encode", admitted([limits](const std::string& b) { return handle_encode(b, limits); }));
  http_->Post("/validate", [read_body, send, limits](const httplib::Request& req, httplib::Response& res,
                                                     const httplib::ContentReader& reader) {
    std::string body;
    if (read_body(req, res, reader, body)) send(res, handle_validate(body, limits));
  });
  http_->Get("/livez", [](const httplib::Request&, httplib::Response& res) {
    res.set_content("{\"status\": \"alive\"}\n", "application/json");
  });
  auto ready = [this](const httplib::Request&, httplib::Response& res) {
    if (draining_) {
      res.status = 503;
      res.set_header("Retry-After", "1");
      send_problem(res, {"shutting-down", "Shutting down", 503, "the server is draining and takes no new work", {}});
      return;
    }
    res.set_content("{\"status\": \"ready\"}\n", "application/json");
  };
  http_->Get("/readyz", ready);
  http_->Get("/healthz", ready);
  http_->Get("/version", [](const httplib::Request&, httplib::Response& res) {
    nlohmann::ordered_json v = {{"version", CBTREQ_VERSION}, {"commit", CBTREQ_GIT_COMMIT}, {"z3", Z3_get_full_version()}};
    res.set_content(v.dump(2) + "\n", "application/json");
  });
  http_->Get("/metrics", [this](const httplib::Request&, httplib::Response& res) {
    res.set_content(metrics_.render(cache_ ? std::optional(cache_->counts()) : std::nullopt),
                    "text/plain; version=0.0.4; charset=utf-8");
  });
  http_->Get("/openapi.json", [](const httplib::Request&, httplib::Response& res) {
    res.set_content(api::openapi_document(), "application/json");
  });
}

void configure_logging(const ServeConfig& config) {
  json_logs = config.log_format == "json";
  spdlog::set_level(spdlog::level::from_str(config.log_level));
  if (json_logs) spdlog::set_pattern(R"({"time":"%Y-%m-%dT%H:%M:%S.%e%z","level":"%l",%v)");
  else spdlog::set_pattern("%Y-%m-%dT%H:%M:%S.%e%z %l %v");
}

std::vector<std::pair<std::string, std::string>> served_routes() {
  std::vector<std::pair<std::string, std::string>> out;
  for (const Route& r : kRoutes) out.emplace_back(r.path, r.method);
  return out;
}

int serve(const ServeConfig& config) {
  // A fresh Z3 context per request costs ~46 ms in page faults with glibc's default malloc
  // tunables; keeping freed memory mapped brings it to ~1 ms (measured; see README).
  mallopt(M_MMAP_THRESHOLD, 256 << 20);
  mallopt(M_TRIM_THRESHOLD, 512 << 20);
  // Each of the 128 connection workers would otherwise fault in a malloc arena of its own.
  mallopt(M_ARENA_MAX, static_cast<int>(std::max(2u, 2 * std::thread::hardware_concurrency())));

  // SIGTERM/SIGINT are taken by one thread with sigwait; every other thread blocks them.
  sigset_t signals;
  sigemptyset(&signals);
  sigaddset(&signals, SIGTERM);
  sigaddset(&signals, SIGINT);
  pthread_sigmask(SIG_BLOCK, &signals, nullptr);

  configure_logging(config);
  HttpServer server(config);
  int port = server.bind();
  if (port < 0) {
    log_event(spdlog::level::err, "cannot bind", {{"host", config.host}, {"port", config.port}});
    return 1;
  }
  const api::Limits& l = config.limits;
  log_event(spdlog::level::info, "started",
            {{"version", CBTREQ_VERSION}, {"commit", CBTREQ_GIT_COMMIT}, {"z3", Z3_get_full_version()},
             {"address", config.host + ":" + std::to_string(port)}, {"solver_threads", config.solver_threads},
             {"queue", config.queue}, {"http_threads", config.http_threads},
             {"max_body_bytes", l.max_body_bytes}, {"max_nodes", l.max_nodes}, {"max_depth", l.max_depth},
             {"max_conditions", l.max_conditions}, {"max_horizon", l.max_horizon}, {"max_cubes", l.max_cubes},
             {"max_timeout_ms", l.max_timeout_ms}});

  std::promise<void> finished;
  std::future<void> done = finished.get_future();
  std::thread listener([&] {
    server.run();
    finished.set_value();
  });
  int sig = 0;
  sigwait(&signals, &sig);
  log_event(spdlog::level::info, "draining", {{"signal", sig}, {"grace_ms", config.shutdown_grace_ms}});
  server.drain();
  server.stop();
  if (done.wait_for(std::chrono::milliseconds(config.shutdown_grace_ms)) != std::future_status::ready) {
    log_event(spdlog::level::warn, "grace period over with requests in flight; exiting", {});
    spdlog::shutdown();
    std::_Exit(0);
  }
  listener.join();
  log_event(spdlog::level::info, "stopped", {});
  return 0;
}

}  // namespace cbt::server
