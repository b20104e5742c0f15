// libFuzzer harness: the request reader alone. Any bytes must give a request or a problem
// document that serialises to valid JSON; never a crash, a hang or an exception. Of a request,
// the result cache's key (api::canonical_form) must ignore the budget and must tell apart what
// shapes the body: initial_state absent or given, explain, the XML lines of named nodes.
#include <cstddef>
#include <cstdint>
#include <string_view>

#include <nlohmann/json.hpp>

#include "api/request.hpp"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  const std::string_view body(reinterpret_cast<const char*>(data), size);
  cbt::api::Limits limits;
  limits.max_nodes = 2'000;
  limits.max_depth = 64;
  cbt::api::Parsed parsed = cbt::api::parse_request(body, limits);
  if (parsed.request) {
    cbt::api::Request req = std::move(*parsed.request);
    const std::string key = cbt::api::canonical_form(req);
    cbt::api::Request other = req;
    other.options.timeout_ms = req.options.timeout_ms + 1;
    if (cbt::api::canonical_form(other) != key) __builtin_trap();  // the budget split an entry
    other = req;
    if (other.initial_state) other.initial_state.reset();
    else other.initial_state.emplace();
    if (cbt::api::canonical_form(other) == key) __builtin_trap();  // a state to check, or none, shared one
    other = req;
    other.options.explain = !req.options.explain;
    if (cbt::api::canonical_form(other) == key) __builtin_trap();
    other = req;
    other.options.explain = true;
    const std::string explained = cbt::api::canonical_form(other);
    other.node_lines.resize(other.model.nodes.size(), 0);
    for (int& line : other.node_lines) ++line;  // every node one line further down
    if (cbt::api::canonical_form(other) == explained) __builtin_trap();  // lines shown, not keyed
  } else if (!nlohmann::json::accept(cbt::api::to_body(parsed.problem))) {
    __builtin_trap();  // a problem document that is not JSON
  }
  return 0;
}
