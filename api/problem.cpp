#include "api/problem.hpp"

namespace cbt::api {
namespace {

Problem make(std::string id, std::string title, int status, std::string detail,
             std::vector<ProblemError> errors = {}) {
  return {std::move(id), std::move(title), status, std::move(detail), std::move(errors)};
}

std::string count_detail(const std::vector<ProblemError>& errors, const char* what) {
  std::string d = std::to_string(errors.size()) + " " + what + (errors.size() == 1 ? "" : "s");
  if (!errors.empty()) d += "; first at '" + errors[0].pointer + "': " + errors[0].detail;
  return d;
}

}  // namespace

Problem malformed_json(std::string detail) {
  return make("malformed-json", "Malformed JSON", 400, std::move(detail));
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
Problem result_too_large(std::string detail) {
  return make("result-too-large", "Result too large", 422, std::move(detail));
}
Problem timeout(std::string detail) {
  return make("timeout", "Time budget exceeded", 504, std::move(detail));
}
Problem payload_too_large(std::string detail) {
  return make("payload-too-large", "Payload too large", 413, std::move(detail));
}
Problem internal_error(std::string detail) {
  return make("internal-error", "Internal error", 500, std::move(detail));
}

nlohmann::ordered_json to_json(const Problem& p) {
  nlohmann::ordered_json j = {{"type", "urn:cbtreq:problem:" + p.id},
                      {"title", p.title},
                      {"status", p.status},
                      {"detail", p.detail}};
  if (!p.errors.empty()) {
    j["errors"] = nlohmann::ordered_json::array();
    for (const ProblemError& e : p.errors) j["errors"].push_back({{"pointer", e.pointer}, {"detail", e.detail}});
  }
  return j;
}

std::string to_body(const Problem& p) { return to_json(p).dump(2) + "\n"; }

}  // namespace cbt::api
