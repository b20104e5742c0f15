// libFuzzer harness: the request reader alone. Any bytes must give a request or a problem
// document that serialises to valid JSON; never a crash, a hang or an exception.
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
    (void)cbt::api::canonical_form(*parsed.request);
  } else if (!nlohmann::json::accept(cbt::api::to_body(parsed.problem))) {
    __builtin_trap();  // a problem document that is not JSON
  }
  return 0;
}
