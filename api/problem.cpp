#include "api/problem.hpp"

namespace cbt::api {
namespace {

Problem make(std::string id, std::string title, int status, std::string detail, std::vector<ProblemError> errors = {}) {
  return {std::move(id), std::move(title), status, std::move(detail), std::move(errors)};
}

std::string count_detail(const std::vector<ProblemError>& errors, const char* what) {
  std::string d = std::to_string(errors.size()) + " " + what + (errors.size() == 1 ? "" : "s");
  if (!errors.empty()) d += "; first at '" + errors[0].pointer + "': " + errors[0].detail;
  return d;
}

}  // namespace

Problem malformed_json(std::string detail) { return make("malformed-json", "Malformed JSON", 400, std::move(detail)); }
Problem malformed_xml(std::string detail, XmlPlace place) {
  std::vector<ProblemError> errors{{"", detail, std::move(place)}};
  return make("malformed-xml", "Malformed XML", 400, std::move(detail), std::move(errors));
}
Problem invalid_document(std::vector<ProblemError> errors) {
  std::string d = count_detail(errors, "schema error");
  return make("invalid-document", "Invalid document", 400, std::move(d), std::move(errors));
}
Problem model_check_failed(std::vector<ProblemError> errors) {
  std::string d = count_detail(errors, "model error");
  return make("model-check-failed", "Model check failed", 422, std::move(d), std::move(errors));
}
Problem limit_exceeded(std::string detail, std::string pointer) {
  std::vector<ProblemError> errors{{std::move(pointer), detail}};
  return make("limit-exceeded", "Limit exceeded", 422, std::move(detail), std::move(errors));
}
Problem unsatisfiable_assumption(std::string detail, std::string pointer) {
  std::vector<ProblemError> errors{{std::move(pointer), detail}};
  return make("unsatisfiable-assumption", "Unsatisfiable assumption", 422, std::move(detail), std::move(errors));
}
Problem result_too_large(std::string detail) {
  return make("result-too-large", "Result too large", 422, std::move(detail));
}
std::string reply_too_large_message(std::uint64_t bytes, std::uint64_t limit) {
  return "the reply would be " + std::to_string(bytes) + " bytes, more than the reply limit of " +
         std::to_string(limit) + " bytes (--max-reply-bytes)";
}
Problem timeout(std::string detail) { return make("timeout", "Time budget exceeded", 504, std::move(detail)); }
Problem payload_too_large(std::string detail) {
  return make("payload-too-large", "Payload too large", 413, std::move(detail));
}
Problem internal_error(std::string detail) { return make("internal-error", "Internal error", 500, std::move(detail)); }

Problem bad_request(std::string detail) { return make("bad-request", "Bad request", 400, std::move(detail)); }
Problem not_found() { return not_found("no such route; see GET /openapi.json"); }
Problem not_found(const std::string& detail) { return make("not-found", "Not found", 404, detail); }
Problem method_not_allowed(const std::string& path, const std::string& allowed) {
  return make("method-not-allowed", "Method not allowed", 405, path + " answers " + allowed + " only");
}
Problem request_timeout() {
  return make("request-timeout", "Request timeout", 408, "the request did not arrive within the read deadline");
}
Problem length_required() {
  return make("length-required", "Length required", 411,
              "a POST body needs a Content-Length or Transfer-Encoding: chunked");
}
Problem expectation_failed() {
  return make("expectation-failed", "Expectation failed", 417, "the only Expect taken is 100-continue");
}
Problem uri_too_long() { return make("uri-too-long", "URI too long", 414, "the request line is too long"); }
Problem unsupported_media_type(const std::string& type) {
  return make("unsupported-media-type", "Unsupported media type", 415,
              "the body must be application/json or application/xml (BehaviorTree.CPP's XML), not " + type);
}
Problem unsupported_encoding(std::string detail) {
  return make("unsupported-media-type", "Unsupported media type", 415, std::move(detail));
}
Problem headers_too_large(std::size_t limit) {
  return make("headers-too-large", "Request header fields too large", 431,
              "the request line and headers are larger than " + std::to_string(limit) + " bytes (the limit)");
}
Problem not_implemented(std::string detail) {
  return make("not-implemented", "Not implemented", 501, std::move(detail));
}
Problem replies_held() {
  return make(
      "overloaded", "Service overloaded", 503,
      "the replies waiting for their clients to read them hold the memory set aside for replies; retry shortly");
}
Problem overloaded() {
  return make("overloaded", "Service overloaded", 503,
              "every solver thread is busy and the wait queue is full; retry shortly");
}
Problem too_many_connections() {
  return make("too-many-connections", "Too many connections", 503, "every connection worker is busy; retry shortly");
}
Problem shutting_down() {
  return make("shutting-down", "Shutting down", 503, "the server is draining and takes no new work");
}
Problem http_error(int status) {
  return make("http-error", "HTTP error", status, "the request failed with HTTP status " + std::to_string(status));
}

nlohmann::ordered_json to_json(const Problem& p) {
  nlohmann::ordered_json j = {
      {"type", "urn:cbtreq:problem:" + p.id}, {"title", p.title}, {"status", p.status}, {"detail", p.detail}};
  if (!p.errors.empty()) {
    j["errors"] = nlohmann::ordered_json::array();
    for (const ProblemError& e : p.errors) {
      nlohmann::ordered_json error = {{"pointer", e.pointer}, {"detail", e.detail}};
      if (e.place) {
        error["line"] = e.place->line;
        error["column"] = e.place->column;
        error["element"] = e.place->element;
        if (!e.place->file.empty()) error["file"] = e.place->file;
      }
      j["errors"].push_back(std::move(error));
    }
  }
  return j;
}

std::string to_body(const Problem& p) {
  return to_json(p).dump(2, ' ', false, nlohmann::ordered_json::error_handler_t::replace) + "\n";
}

}  // namespace cbt::api
