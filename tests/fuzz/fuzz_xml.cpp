// libFuzzer harness: the BehaviorTree.CPP XML reader. Any bytes, read as the XML of a request
// (and, from the same bytes, as a file that includes itself and one other file), must give a
// request whose answers serialise (the /validate document, the drawn tree: names and lines from
// the XML, as UTF-8) or a problem document that is valid JSON; never a crash, a hang or an
// exception.
#include <cstddef>
#include <cstdint>
#include <string>

#include <nlohmann/json.hpp>

#include "api/btcpp_xml.hpp"
#include "api/response.hpp"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  const std::string xml(reinterpret_cast<const char*>(data), size);
  cbt::api::Limits limits;
  limits.max_nodes = 2'000;
  limits.max_depth = 64;
  limits.max_reply_bytes = 1u << 20;
  nlohmann::ordered_json extra = nlohmann::ordered_json::object();
  extra["btcpp_includes"] = {{"a.xml", xml}, {"b.xml", "<root><include path=\"a.xml\"/></root>"}};
  for (const nlohmann::ordered_json& with : {nlohmann::ordered_json(), extra}) {
    cbt::api::Parsed parsed = cbt::api::parse_btcpp(xml, with, limits, {});
    if (parsed.request) {
      (void)cbt::api::canonical_form(*parsed.request);
      if (cbt::api::validation_document_bytes(*parsed.request) <= limits.max_reply_bytes)
        (void)cbt::api::validation_document(*parsed.request).dump(2);  // throws on bytes that are not UTF-8
    } else if (!nlohmann::json::accept(cbt::api::to_body(parsed.problem))) {
      __builtin_trap();  // a problem document that is not JSON
    }
  }
  return 0;
}
