#include "server/http_server.hpp"

#include <malloc.h>
#include <pthread.h>
#include <signal.h>
#include <z3.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <condition_variable>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <future>
#include <mutex>
#include <random>
#include <thread>

#include <httplib.h>
#include <nlohmann/json.hpp>

#include "api/openapi.hpp"
#include "api/option_table.hpp"
#include "api/version.hpp"
#include "server/admission.hpp"
#include "server/cache.hpp"
#include "server/connection.hpp"
#include "server/content_coding.hpp"
#include "server/framing.hpp"
#include "server/handlers.hpp"
#include "server/log.hpp"
#include "server/port_file.hpp"
#include "server/qe_child.hpp"
#include "server/subprocess.hpp"
#include "server/web_assets.hpp"

namespace cbt::server {
namespace {

using Clock = std::chrono::steady_clock;

// What the access log needs about the request a worker thread is handling. It is reset when
// the request's first byte arrives (so an error httplib raises before routing is logged as
// itself), refined by pre-routing, and read by the logger, all on the connection's thread.
struct RequestContext {
  Clock::time_point start;
  RawHead head;  // the head as sent (server/framing.hpp), read in pre-routing
  std::string id;
  std::string route = "other";
  bool routed = false;  // pre-routing saw it: the request line and headers were read
  std::string engine;
  std::int64_t cubes = -1;
  std::size_t bytes_in = 0;
};
thread_local RequestContext current;

// The routes and their methods: the 404/405 decision and the OpenAPI test both use this.
struct Route {
  const char* path;
  const char* method;
  bool work;
};  // work: may need a solver
constexpr Route kRoutes[] = {
    {"/requirements", "POST", true}, {"/check", "POST", true},        {"/validate", "POST", true},
    {"/encode", "POST", true},       {"/model", "POST", true},        {"/livez", "GET", false},
    {"/readyz", "GET", false},       {"/healthz", "GET", false},      {"/version", "GET", false},
    {"/metrics", "GET", false},      {"/openapi.json", "GET", false}, {"/", "GET", false},
    {"/app.js", "GET", false},       {"/app.css", "GET", false},      {"/export", "POST", true},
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

// The reply, once its body is counted toward the replies held for clients
// (--max-reply-memory-bytes); past that, a 503: slow readers cannot pin unbounded memory.
void send(httplib::Response& res, const Reply& r) {
  if (Connection* c = Connection::current(); c && !c->hold_reply(r.body.size())) {
    res.status = 503;
    res.set_header("Retry-After", "1");
    res.set_content(api::to_body(api::replies_held()), "application/problem+json");
    return;
  }
  res.status = r.status;
  if (!r.cache.empty()) res.set_header("X-Cache", r.cache);
  res.set_content(r.body, r.content_type.c_str());
}

// Closes the connection after this reply: the body is left unread, or the framing is in doubt.
void close_after(httplib::Response& res) {
  if (Connection* c = Connection::current()) c->close_after_reply();
  res.set_header("Connection", "close");
}

std::string lowercase(std::string s) {
  std::transform(s.begin(), s.end(), s.begin(), [](unsigned char c) { return static_cast<char>(std::tolower(c)); });
  return s;
}

enum class Media { json, xml, other };

// The Content-Encoding fields as sent, joined as one list.
std::string content_encodings() {
  std::string out;
  for (std::string_view v : current.head.values("Content-Encoding")) out += (out.empty() ? "" : ",") + std::string(v);
  return out;
}

// The first value of a field as sent, not decoded; empty when it is absent.
std::string as_sent(std::string_view name) {
  const std::vector<std::string_view> v = current.head.values(name);
  return v.empty() ? std::string() : std::string(v[0]);
}

// application/json or any +json type, application/xml or text/xml, case-insensitive (RFC 9110
// media types); a body without Content-Type is taken as JSON (curl -d without -H, and friends).
Media media_of() {
  if (current.head.values("Content-Type").empty()) return Media::json;
  std::string type = lowercase(as_sent("Content-Type"));
  type = type.substr(0, type.find(';'));
  while (!type.empty() && (type.back() == ' ' || type.back() == '\t')) type.pop_back();
  if (type == "application/json" || (type.size() > 5 && type.compare(type.size() - 5, 5, "+json") == 0))
    return Media::json;
  return type == "application/xml" || type == "text/xml" ? Media::xml : Media::other;
}

// The query parameters as options (?semantics=execution&timeout_ms=500), checked as the
// command line's flags are, and ?main_tree=ID, which picks an XML body's <BehaviorTree>; a
// problem naming the first bad one.
std::optional<api::Problem> query_options(const httplib::Request& req, const api::Limits& limits, Overrides& o,
                                          std::optional<std::string>& main_tree) {
  for (const auto& [name, value] : req.params) {
    if (name == "main_tree") {
      if (media_of() != Media::xml)
        return api::bad_request(
            "the query parameter main_tree picks a <BehaviorTree> of an XML body; a JSON document with \"btcpp_xml\" "
            "names it in its \"main_tree\" field");
      main_tree = value;
      continue;
    }
    if (name == "format" && req.path == "/export") continue;  // the output's (post_export)
    const api::OptionSpec* spec = api::find_option(name);
    if (!spec)
      return api::bad_request("unknown query parameter '" + name + "': the parameters are the document's options");
    Options scratch;
    if (std::string error = api::set_option(*spec, scratch, value, limits); !error.empty())
      return api::bad_request("query parameter " + name + ": " + error);
    o.set(name, value);
  }
  return std::nullopt;
}

// Framing that two parsers could read two ways (RFC 9112 section 6.3) is refused, so that no
// proxy in front and this server ever disagree about where a request ends. The head is read as
// sent (httplib's view of it percent-decodes values and forgives a space before a colon).
std::optional<api::Problem> framing_problem(const RawHead& head) {
  if (!head.problem.empty()) return api::bad_request(head.problem);
  const std::vector<std::string_view> lengths = head.values("Content-Length");
  const std::vector<std::string_view> encodings = head.values("Transfer-Encoding");
  if (!encodings.empty() && !lengths.empty()) return api::bad_request("both Content-Length and Transfer-Encoding");
  if (lengths.size() > 1) return api::bad_request("more than one Content-Length");
  if (encodings.size() > 1) return api::bad_request("more than one Transfer-Encoding");
  if (encodings.size() == 1 && lowercase(std::string(encodings[0])) != "chunked")
    return api::not_implemented("the only Transfer-Encoding accepted is chunked");
  if (lengths.size() == 1) {
    const std::string_view v = lengths[0];
    if (v.empty() || v.size() > 18 || v.find_first_not_of("0123456789") != std::string_view::npos)
      return api::bad_request("Content-Length is not a number of bytes");
  }
  const std::vector<std::string_view> expect = head.values("Expect");
  if (expect.size() > 1 || (expect.size() == 1 && lowercase(std::string(expect[0])) != "100-continue"))
    return api::expectation_failed();
  return std::nullopt;
}

api::Problem body_too_large(std::size_t limit) {
  return api::payload_too_large("the body is larger than " + std::to_string(limit) + " bytes (the limit)");
}

// What refuses a POST body before a byte of it is read: a media type or a coding not taken
// (415), no length (411), a Content-Length over the limit (413). The route answers it, or the
// Expect: 100-continue handler does instead of the 100.
std::optional<api::Problem> body_problem(const httplib::Request& req, std::size_t limit) {
  if (media_of() == Media::other) return api::unsupported_media_type(as_sent("Content-Type"));
  std::string refused;
  if (!coding_of(content_encodings(), refused)) return api::unsupported_encoding(refused);
  if (req.has_header("Transfer-Encoding")) return std::nullopt;  // framing_problem() allowed chunked only
  if (!req.has_header("Content-Length")) return api::length_required();
  if (std::strtoull(as_sent("Content-Length").c_str(), nullptr, 10) > limit) return body_too_large(limit);
  return std::nullopt;
}

// Whether Accept-Encoding takes gzip: a "gzip" (or "*") coding whose weight is not 0 (RFC 9110 12.5.3).
bool accepts_gzip(const std::string& header) {
  std::string text = lowercase(header);
  text.erase(std::remove_if(text.begin(), text.end(), [](char c) { return c == ' ' || c == '\t'; }), text.end());
  std::size_t start = 0;
  while (start < text.size()) {
    std::size_t end = text.find(',', start);
    if (end == std::string::npos) end = text.size();
    const std::string item = text.substr(start, end - start);
    const std::string coding = item.substr(0, item.find(';'));
    const std::size_t q = item.find(";q=");
    const bool weighted_zero = q != std::string::npos && std::strtod(item.c_str() + q + 3, nullptr) == 0.0;
    if ((coding == "gzip" || coding == "*") && !weighted_zero) return true;
    start = end + 1;
  }
  return false;
}

// The embedded page (server/web_assets.hpp), compressed when the client takes gzip. A build
// without the playground has "/" only: its other files are 404s that say why.
void send_asset(const httplib::Request& req, httplib::Response& res) {
  for (const WebAsset& a : web_assets()) {
    if (a.route != req.path) continue;
    const bool gzip = accepts_gzip(req.get_header_value("Accept-Encoding"));
    const std::string_view body = gzip ? a.gzip : a.body;
    if (gzip) res.set_header("Content-Encoding", "gzip");
    res.set_header("Vary", "Accept-Encoding");
    res.set_header("Cache-Control", "no-cache");
    res.set_header("X-Content-Type-Options", "nosniff");
    res.set_header("Accept-Ranges", "none");  // Range is ignored (server/connection.cpp); httplib would say bytes
    // Everything the page loads or asks is this server's: no third party sees the document.
    res.set_header("Content-Security-Policy",
                   "default-src 'self'; style-src 'self' 'unsafe-inline'; img-src 'self' data:; "
                   "frame-ancestors 'none'; base-uri 'none'; form-action 'none'");
    // A content provider of known length: httplib compresses set_content bodies by itself, and
    // would compress these compressed bytes again.
    res.set_content_provider(body.size(), std::string(a.type) + "; charset=utf-8",
                             [body](std::size_t offset, std::size_t length, httplib::DataSink& sink) {
                               return sink.write(body.data() + offset, length);
                             });
    return;
  }
  send_problem(res, api::not_found("this cbtreq was built without the playground (no Node.js): only / is served"));
}

}  // namespace

HttpServer::HttpServer(ServeConfig config)
    : config_(std::move(config)),
      admission_(std::make_unique<Admission>(config_.solver_threads, config_.queue)),
      cache_(config_.cache_bytes ? std::make_unique<ResultCache>(config_.cache_bytes) : nullptr) {
  ConnectionLimits limits;
  limits.max_connections = config_.http_threads;
  limits.keep_alive_timeout_s = config_.keep_alive_timeout_s;
  limits.keep_alive_max = config_.keep_alive_max;
  limits.header_timeout_s = config_.header_timeout_s;
  limits.read_timeout_s = config_.read_timeout_s;
  limits.write_timeout_s = config_.read_timeout_s;
  limits.reply_timeout_s = config_.reply_timeout_s;
  limits.max_reply_memory = config_.max_reply_memory_bytes;
  limits.max_header_bytes = config_.max_header_bytes;
  http_ = std::make_unique<ConnectionServer>(limits);
  http_->set_unanswered_reply([this](int status) { return unanswered_reply(status); });
  http_->on_request_start([] {
    current = RequestContext{};
    current.start = Clock::now();
    current.id = new_request_id();
  });
  // SO_REUSEADDR alone: httplib's default adds SO_REUSEPORT, with which a second process binds
  // a port already taken and the kernel splits the connections between the two, silently.
  http_->set_socket_options([](socket_t sock) {
    int yes = 1;
    ::setsockopt(sock, SOL_SOCKET, SO_REUSEADDR, &yes, sizeof yes);
  });
  http_->set_tcp_nodelay(true);  // without it: 75 requests/s per connection (Nagle + delayed ACK)
  // Enforced by httplib for bodies with Content-Length only; chunked bodies are capped while
  // read (read_body below).
  http_->set_payload_max_length(config_.limits.max_body_bytes);
  for (unsigned s = 0; s < config_.solver_threads; ++s) slots_.push_back(std::make_unique<SolverSlot>());
  register_hooks();
  register_routes();
}

HttpServer::~HttpServer() = default;

int HttpServer::bind() {
  if (config_.port == 0) return http_->bind_to_any_port(config_.host);
  for (unsigned k = 0; k < config_.port_tries && config_.port + k <= 65535; ++k)
    if (http_->bind_to_port(config_.host, static_cast<int>(config_.port + k)))
      return static_cast<int>(config_.port + k);
  return -1;
}

std::array<std::uint64_t, 4> HttpServer::connections() const {
  const ConnectionServer::Counts c = http_->counts();
  return {c.open, c.idle, c.refused, c.evicted};
}

bool HttpServer::run() { return http_->listen_after_bind(); }
void HttpServer::stop() { http_->stop(); }

bool HttpServer::stop_within(std::future<void>& listening, std::chrono::milliseconds grace) {
  const auto end = Clock::now() + grace;
  do {
    http_->stop();
    if (listening.wait_for(std::chrono::milliseconds(10)) == std::future_status::ready) return true;
  } while (Clock::now() < end);
  return false;
}
void HttpServer::drain() { http_->drain(); }

// httplib calls the error handler for every status >= 400, ours included: problem bodies are
// left alone; what httplib found wrong becomes a problem document.
void HttpServer::answer_error(const httplib::Request& req, httplib::Response& res) const {
  if (!res.has_header("X-Request-Id")) res.set_header("X-Request-Id", current.id);
  Connection* conn = Connection::current();
  const Route* route = find_route(req.path);
  if (!current.routed) close_after(res);  // the request could not be read: its end is unknown
  if (conn && conn->timed_out())
    send_problem(res, api::request_timeout());
  else if (conn && conn->headers_too_large())
    send_problem(res, api::headers_too_large(config_.max_header_bytes));
  else if (res.status == 404 && route) {
    res.set_header("Allow", route->method);
    send_problem(res, api::method_not_allowed(req.path, route->method));
  } else if (res.status == 404)
    send_problem(res, api::not_found());
  else if (res.status == 414)
    send_problem(res, api::uri_too_long());
  else if (res.status == 400)
    send_problem(res, api::bad_request("the HTTP request could not be read"));
  else
    send_problem(res, api::http_error(res.status));
}

void HttpServer::register_hooks() {
  register_head_hooks();
  http_->set_error_handler(
      httplib::Server::HandlerWithResponse([this](const httplib::Request& req, httplib::Response& res) {
        if (!res.body.empty()) return httplib::Server::HandlerResponse::Unhandled;
        answer_error(req, res);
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
  // Runs after httplib chose between Connection: close and Keep-Alive, before the reply is
  // written: the last word on both.
  http_->set_post_routing_handler([this](const httplib::Request&, httplib::Response& res) {
    Connection* conn = Connection::current();
    if ((conn && conn->closing()) || http_->stopping()) {
      res.headers.erase("Keep-Alive");
      res.headers.erase("Connection");
      res.set_header("Connection", "close");
    }
    if (conn) conn->check_client();
  });
  http_->set_logger([this](const httplib::Request& req, const httplib::Response& res) {
    // 499 (nginx's "client closed request"): the client left before the reply was written.
    Connection* conn = Connection::current();
    log_access(req.method, req.path, conn && conn->client_gone() ? 499 : res.status, res.body.size());
  });
}

void HttpServer::register_head_hooks() {
  // The head was read: the request's context, and the framing the head decides. Called by the
  // Expect handler (before routing) and again by pre-routing; both see the same head.
  auto routed = [](const httplib::Request& req, httplib::Response& res) {
    const Route* route = find_route(req.path);
    current.id = request_id(req);
    current.route = route ? req.path : "other";
    current.routed = true;
    res.set_header("X-Request-Id", current.id);
    const Connection* conn = Connection::current();
    current.head = read_head(conn ? conn->head() : std::string_view());
    std::optional<api::Problem> p = framing_problem(current.head);
    if (p) close_after(res);
    return p;
  };
  http_->set_pre_routing_handler([routed](const httplib::Request& req, httplib::Response& res) {
    if (std::optional<api::Problem> p = routed(req, res)) {
      send_problem(res, *p);
      return httplib::Server::HandlerResponse::Handled;
    }
    return httplib::Server::HandlerResponse::Unhandled;
  });
  // Expect: 100-continue. The 100 is sent only when the body will be read: a framing problem,
  // or a body refused from its head alone (media type, coding, length), is answered instead,
  // and the connection closes (the client may send the body anyway).
  http_->set_expect_100_continue_handler([this, routed](const httplib::Request& req, httplib::Response& res) {
    std::optional<api::Problem> p = routed(req, res);
    const Route* route = find_route(req.path);
    if (!p && route && req.method == "POST" && std::string_view(route->method) == "POST")
      p = body_problem(req, config_.limits.max_body_bytes);
    if (!p) return 100;
    close_after(res);
    send_problem(res, *p);
    return p->status;
  });
}

void HttpServer::log_access(const std::string& method, const std::string& path, int status, std::size_t bytes_out) {
  double seconds = std::chrono::duration<double>(Clock::now() - current.start).count();
  metrics_.request_done(current.route, status, seconds);
  if (!spdlog::should_log(spdlog::level::info)) return;  // spare building the line
  nlohmann::ordered_json f = {{"id", current.id},
                              {"method", method},
                              {"path", path},
                              {"status", status},
                              {"bytes_in", current.bytes_in},
                              {"bytes_out", bytes_out},
                              {"duration_ms", std::round(seconds * 1e6) / 1e3}};
  if (!current.engine.empty()) f["engine"] = current.engine;
  if (current.cubes >= 0) f["cubes"] = current.cubes;
  log_event(spdlog::level::info, "access", f);
}

std::string HttpServer::unanswered_reply(int status) {
  if (!Connection::current()) {  // the accept thread: no request was read
    current = RequestContext{};
    current.start = Clock::now();
    current.id = new_request_id();
  }
  const api::Problem p = status == 408 ? api::request_timeout() : api::too_many_connections();
  const std::string body = api::to_body(p);
  log_access("", "", status, body.size());
  return "HTTP/1.1 " + std::to_string(status) + (status == 408 ? " Request Timeout" : " Service Unavailable") +
         "\r\nContent-Type: application/problem+json\r\nX-Request-Id: " + current.id +
         (status == 503 ? "\r\nRetry-After: 1" : "") +
         "\r\nConnection: close\r\nContent-Length: " + std::to_string(body.size()) + "\r\n\r\n" + body;
}

bool HttpServer::read_body(const httplib::Request& req, httplib::Response& res, const httplib::ContentReader& reader,
                           std::string& body, Overrides& o) {
  if (!receive_body(req, res, reader, body)) return false;
  if (http_->draining()) {  // the body was read, so the connection can answer what follows
    res.set_header("Retry-After", "1");
    send_problem(res, api::shutting_down());
    return false;
  }
  std::optional<std::string> main_tree;
  if (std::optional<api::Problem> bad = query_options(req, config_.limits, o, main_tree)) {
    send_problem(res, *bad);
    return false;
  }
  if (media_of() == Media::xml) {
    nlohmann::json wrapper{{"btcpp_xml", body}};
    if (main_tree) wrapper["main_tree"] = *main_tree;
    body = wrapper.dump(-1, ' ', false, nlohmann::json::error_handler_t::replace);
  }
  return true;
}

bool HttpServer::receive_body(const httplib::Request& req, httplib::Response& res, const httplib::ContentReader& reader,
                              std::string& body) {
  const std::size_t limit = config_.limits.max_body_bytes;
  if (std::optional<api::Problem> p = body_problem(req, limit)) {
    close_after(res);  // the body is left unread
    send_problem(res, *p);
    return false;
  }
  std::string unused;
  const Coding coding = *coding_of(content_encodings(), unused);  // body_problem() allowed it
  // The body is decoded here, not by httplib (which decodes only the exact lower-case names and
  // reads any other coding as identity): it must see none.
  forget_content_encoding(req);
  std::optional<BodyDecoder> decoder;
  if (coding != Coding::identity) decoder.emplace(coding, limit);
  bool over = false, corrupt = false;
  std::size_t received = 0;  // the bytes sent, before decoding: held to the limit too
  bool complete = reader([&](const char* data, std::size_t n) {
    received += n;
    if (received > limit || (!decoder && body.size() + n > limit)) {
      over = true;
      return false;
    }
    if (!decoder) {
      body.append(data, n);
      return true;
    }
    const BodyDecoder::State state = decoder->feed({data, n}, body);
    over = state == BodyDecoder::State::too_large;
    corrupt = state == BodyDecoder::State::corrupt;
    return !over && !corrupt;
  });
  current.bytes_in = received;
  const bool truncated = complete && !over && !corrupt && decoder && !decoder->ended();
  if (corrupt || truncated) {
    close_after(res);
    send_problem(res, api::bad_request("the " + std::string(coding == Coding::gzip ? "gzip" : "deflate") +
                                       " body cannot be decoded: " +
                                       (truncated ? "it ends before its compressed stream does" : decoder->error())));
    return false;
  }
  if (over) {
    close_after(res);
    send_problem(res, body_too_large(limit));
    return false;
  }
  if (!complete) {
    close_after(res);
    Connection* conn = Connection::current();
    if (conn && conn->timed_out())
      send_problem(res, api::request_timeout());
    else if (conn && !conn->framing_error().empty())
      send_problem(res, api::bad_request("the chunked body is not framed as RFC 9112 says: " + conn->framing_error()));
    else
      send_problem(res, api::bad_request("the body ended before its announced length (" + std::to_string(body.size()) +
                                         " bytes arrived)"));
    return false;
  }
  return true;
}

template <class Work>
bool HttpServer::with_solver(httplib::Response& res, std::optional<Engine> engine, Work&& work) {
  auto slot = admission_->enter();
  if (!slot) {
    metrics_.rejection();
    res.set_header("Retry-After", "1");
    send_problem(res, api::overloaded());
    return false;
  }
  metrics_.in_flight(1);
  auto start = Clock::now();
  SolverSlot& s = *slots_[*slot];
  s.workspace.progress().reset();  // a qe solve, in a child, does not reset it
  s.engine = engine ? static_cast<int>(*engine) : -1;
  const auto leave = [&] {
    s.engine = -1;
    metrics_.in_flight(-1);
    admission_->leave(*slot);
  };
  Reply r;
  try {
    r = work(s.workspace);
  } catch (...) {
    leave();
    throw;
  }
  leave();
  const double seconds = std::chrono::duration<double>(Clock::now() - start).count();
  metrics_.solve_done(seconds);
  if (r.status == 504) metrics_.timeout();
  current.engine = r.engine;
  current.cubes = r.cubes;
  send(res, r);
  return true;
}

void HttpServer::post_requirements(const httplib::Request& req, httplib::Response& res,
                                   const httplib::ContentReader& reader) {
  std::string body;
  Overrides o;
  if (!read_body(req, res, reader, body, o)) return;
  Prepared p = prepare_requirements(body, config_.limits, o, cache_.get(), current.start);
  if (p.answer) {
    current.engine = p.answer->engine;
    current.cubes = p.answer->cubes;
    return send(res, *p.answer);
  }
  with_solver(res, p.request.options.engine, [&](Workspace& ws) {
    const auto start = Clock::now();
    Reply r = solve_requirements(p, config_.limits, ws, cache_.get());
    if (r.status == 200 && r.cubes > 0)
      metrics_.answered(std::chrono::duration<double>(Clock::now() - start).count(),
                        static_cast<std::uint64_t>(r.cubes));
    return r;
  });
}

void HttpServer::post_check(const httplib::Request& req, httplib::Response& res, const httplib::ContentReader& reader) {
  std::string body;
  Overrides o;
  if (!read_body(req, res, reader, body, o)) return;
  Prepared p = prepare_check(body, config_.limits, o, current.start);
  if (p.answer) return send(res, *p.answer);
  with_solver(res, Engine::allsat, [&](Workspace& ws) { return check(p, ws); });  // a check's solves: allsat
}

void HttpServer::post_encode(const httplib::Request& req, httplib::Response& res,
                             const httplib::ContentReader& reader) {
  std::string body;
  Overrides o;
  if (!read_body(req, res, reader, body, o)) return;
  Prepared p = prepare_encode(body, config_.limits, o, current.start);
  if (p.answer) return send(res, *p.answer);
  with_solver(res, std::nullopt, [&](Workspace&) { return encode(p); });
}

void HttpServer::post_validate(const httplib::Request& req, httplib::Response& res,
                               const httplib::ContentReader& reader) {
  std::string body;
  Overrides o;
  if (!read_body(req, res, reader, body, o)) return;
  Prepared p = prepare_validate(body, config_.limits, o, current.start);
  if (p.answer) return send(res, *p.answer);
  with_solver(res, std::nullopt, [&](Workspace&) { return validate(p); });
}

// POST /model and /export: a document in, an artifact out, no options (it solves nothing).
void HttpServer::post_artifact(const httplib::Request& req, httplib::Response& res,
                               const httplib::ContentReader& reader,
                               const std::function<Reply(std::string_view, const api::Limits&)>& handle) {
  std::string body;
  Overrides o;
  if (!read_body(req, res, reader, body, o)) return;
  if (!o.values.empty())
    return send_problem(res, api::bad_request("POST " + req.path + " takes no options: it solves nothing"));
  with_solver(res, std::nullopt, [&](Workspace&) { return handle(body, config_.limits); });
}

// POST /export?format=btcpp|json: the output's format is the one query parameter it takes.
void HttpServer::post_export(const httplib::Request& req, httplib::Response& res,
                             const httplib::ContentReader& reader) {
  const std::string name = req.has_param("format") ? req.get_param_value("format") : "btcpp";
  const std::optional<ExportFormat> format = export_format(name);
  post_artifact(req, res, reader, [&](std::string_view body, const api::Limits& limits) {
    if (!format)
      return problem_reply(api::bad_request("query parameter format: \"btcpp\" or \"json\", not '" + name + "'"));
    return handle_export(body, limits, *format);
  });
}

void HttpServer::get_ready(const httplib::Request&, httplib::Response& res) {
  if (http_->draining()) {
    res.set_header("Retry-After", "1");
    return send_problem(res, api::shutting_down());
  }
  res.set_content("{\"status\": \"ready\"}\n", "application/json");
}

Metrics::Solvers HttpServer::solvers() const {
  Metrics::Solvers out{admission_->running(), admission_->waiting(), {}};
  for (const auto& s : slots_)
    if (const int engine = s->engine; engine >= 0)
      out.solving.push_back(
          {static_cast<Engine>(engine), s->workspace.progress().path.load(std::memory_order_relaxed)});
  return out;
}

void HttpServer::get_metrics(const httplib::Request&, httplib::Response& res) {
  const ConnectionServer::Counts c = http_->counts();
  res.set_content(metrics_.render(cache_ ? std::optional(cache_->counts()) : std::nullopt,
                                  {c.open, c.idle, c.refused, c.evicted}, solvers()),
                  "text/plain; version=0.0.4; charset=utf-8");
}

void HttpServer::register_routes() {
  using namespace std::placeholders;
  http_->Post("/requirements", std::bind(&HttpServer::post_requirements, this, _1, _2, _3));
  http_->Post("/check", std::bind(&HttpServer::post_check, this, _1, _2, _3));
  http_->Post("/encode", std::bind(&HttpServer::post_encode, this, _1, _2, _3));
  http_->Post("/validate", std::bind(&HttpServer::post_validate, this, _1, _2, _3));
  http_->Post("/model", std::bind(&HttpServer::post_artifact, this, _1, _2, _3, &handle_model));
  http_->Post("/export", std::bind(&HttpServer::post_export, this, _1, _2, _3));
  http_->Get("/readyz", std::bind(&HttpServer::get_ready, this, _1, _2));
  http_->Get("/healthz", std::bind(&HttpServer::get_ready, this, _1, _2));
  http_->Get("/metrics", std::bind(&HttpServer::get_metrics, this, _1, _2));
  http_->Get("/livez", [](const httplib::Request&, httplib::Response& res) {
    res.set_content("{\"status\": \"alive\"}\n", "application/json");
  });
  http_->Get("/version", [](const httplib::Request&, httplib::Response& res) {
    nlohmann::ordered_json v = {
        {"version", api::version()}, {"commit", api::git_commit()}, {"z3", Z3_get_full_version()}};
    res.set_content(v.dump(2) + "\n", "application/json");
  });
  http_->Get("/openapi.json", [](const httplib::Request&, httplib::Response& res) {
    res.set_content(api::openapi_document(), "application/json");
  });
  for (const char* page : {"/", "/app.js", "/app.css"}) http_->Get(page, send_asset);
}

void configure_logging(const ServeConfig& config) {
  set_json_logs(config.log_format == "json");
  spdlog::set_level(spdlog::level::from_str(config.log_level));
  if (json_logs())
    spdlog::set_pattern(R"({"time":"%Y-%m-%dT%H:%M:%S.%e%z","level":"%l",%v)");
  else
    spdlog::set_pattern("%Y-%m-%dT%H:%M:%S.%e%z %l %v");
}

std::vector<std::pair<std::string, std::string>> served_routes() {
  std::vector<std::pair<std::string, std::string>> out;
  for (const Route& r : kRoutes) out.emplace_back(r.path, r.method);
  return out;
}

namespace {

// Gives freed memory back to the system once the service has been idle for a moment: the
// malloc tunables below keep freed memory mapped for speed under load, and without a trim the
// peak of a burst would stay resident for good.
class MemoryTrimmer {
 public:
  explicit MemoryTrimmer(const Metrics& metrics) : metrics_(metrics), thread_([this] { run(); }) {}
  ~MemoryTrimmer() {
    {
      std::lock_guard<std::mutex> lock(mutex_);
      stop_ = true;
    }
    cv_.notify_all();
    thread_.join();
  }

 private:
  void run() {
    std::uint64_t trimmed_at = metrics_.requests_total();
    std::uint64_t last_seen = trimmed_at;
    std::unique_lock<std::mutex> lock(mutex_);
    while (!cv_.wait_for(lock, std::chrono::seconds(1), [&] { return stop_; })) {
      const std::uint64_t now = metrics_.requests_total();
      const bool quiet = now == last_seen;  // no request finished in the last second
      last_seen = now;
      if (quiet && now != trimmed_at && metrics_.in_flight_requests() == 0) {
        malloc_trim(0);
        trimmed_at = now;
      }
    }
  }
  const Metrics& metrics_;
  std::mutex mutex_;
  std::condition_variable cv_;
  bool stop_ = false;
  std::thread thread_;
};

}  // namespace

namespace {

// How the service's memory is kept: with glibc's default malloc tunables a fresh Z3 context
// pays its memory in page faults again and again; keeping freed memory mapped avoids that
// (bench/RESULTS.md, "Decisions measured along the way": glibc malloc tunables). The
// MemoryTrimmer gives it back when the load is over.
void tune_malloc() {
  mallopt(M_MMAP_THRESHOLD, 256 << 20);
  mallopt(M_TRIM_THRESHOLD, 512 << 20);
  // Each of the 128 connection workers would otherwise fault in a malloc arena of its own.
  mallopt(M_ARENA_MAX, static_cast<int>(std::max(2u, 2 * std::thread::hardware_concurrency())));
}

// SIGTERM, SIGINT and SIGHUP are taken by one thread with sigwait; every other thread blocks
// them. SIGHUP drains too: a closed terminal or session ends the service as a stop does,
// never with requests reset (there is no configuration file to read again).
sigset_t block_stop_signals() {
  sigset_t signals;
  sigemptyset(&signals);
  sigaddset(&signals, SIGTERM);
  sigaddset(&signals, SIGINT);
  sigaddset(&signals, SIGHUP);
  pthread_sigmask(SIG_BLOCK, &signals, nullptr);
  return signals;
}

void log_started(const ServeConfig& config, int port) {
  const api::Limits& l = config.limits;
  log_event(spdlog::level::info, "started",
            {{"version", api::version()},
             {"commit", api::git_commit()},
             {"z3", Z3_get_full_version()},
             {"address", config.host + ":" + std::to_string(port)},
             {"solver_threads", config.solver_threads},
             {"queue", config.queue},
             {"http_threads", config.http_threads},
             {"max_body_bytes", l.max_body_bytes},
             {"max_nodes", l.max_nodes},
             {"max_depth", l.max_depth},
             {"max_conditions", l.max_conditions},
             {"max_horizon", l.max_horizon},
             {"max_cubes", l.max_cubes},
             {"max_timeout_ms", l.max_timeout_ms},
             {"glibc_tunables", std::getenv("GLIBC_TUNABLES") ? std::getenv("GLIBC_TUNABLES") : ""}});
}

}  // namespace

int serve(const ServeConfig& config) {
  tune_malloc();
  const sigset_t signals = block_stop_signals();
  configure_logging(config);
  HttpServer server(config);
  int port = server.bind();
  if (port < 0) {
    log_event(spdlog::level::err, "cannot bind",
              {{"host", config.host}, {"port", config.port}, {"port_tries", config.port_tries}});
    return 1;
  }
  if (!config.port_file.empty() && !write_port_file(config.port_file, port)) {
    log_event(spdlog::level::err, "cannot write the port file",
              {{"path", config.port_file}, {"error", std::strerror(errno)}});
    return 1;
  }
  log_started(config, port);
  MemoryTrimmer trimmer(server.metrics());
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
  if (!server.stop_within(done, std::chrono::milliseconds(config.shutdown_grace_ms))) {
    log_event(spdlog::level::warn, "grace period over with requests in flight; exiting", {});
    Subprocess::kill_all();
    spdlog::shutdown();
    std::_Exit(0);
  }
  listener.join();
  if (!config.port_file.empty()) std::remove(config.port_file.c_str());
  log_event(spdlog::level::info, "stopped", {});
  return 0;
}

}  // namespace cbt::server
