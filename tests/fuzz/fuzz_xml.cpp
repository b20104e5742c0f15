// libFuzzer harness: the BehaviorTree.CPP XML reader. Any bytes, read as the XML of a request
// (and, from the same bytes, as a file that includes itself and one other file, and as the model
// file beside a tree), must give a request whose answers serialise (the /validate document, the
// drawn tree: names and lines from the XML, as UTF-8) or a problem document that is valid JSON;
// the model skeleton of the bytes, and of a tree with the bytes as its model file, and the
// export of either with its model written in, must be XML that parses, or a problem; never a
// crash, a hang or an exception.
#include <cstddef>
#include <cstdint>
#include <string>

#include <nlohmann/json.hpp>

#include <pugixml.hpp>

#include "api/btcpp_model.hpp"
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
  nlohmann::ordered_json beside = extra;
  beside["btcpp_model"] = "a.xml";
  for (const nlohmann::ordered_json& with : {nlohmann::ordered_json(), extra, beside}) {
    cbt::api::Parsed parsed = cbt::api::parse_btcpp(xml, with, limits, {});
    if (parsed.request) {
      (void)cbt::api::canonical_form(*parsed.request);
      if (cbt::api::validation_document_bytes(*parsed.request) <= limits.max_reply_bytes)
        (void)cbt::api::validation_document(*parsed.request).dump(2);  // throws on bytes that are not UTF-8
    } else if (!nlohmann::json::accept(cbt::api::to_body(parsed.problem))) {
      __builtin_trap();  // a problem document that is not JSON
    }
  }
  const std::string tree = "<root><BehaviorTree><Sequence><A x=\"1\"/><B/><C><D/></C></Sequence></BehaviorTree></root>";
  for (const nlohmann::ordered_json& doc :
       {nlohmann::ordered_json{{"btcpp_xml", xml}},
        nlohmann::ordered_json{{"btcpp_xml", tree}, {"btcpp_includes", {{"a.xml", xml}}}, {"btcpp_model", "a.xml"}}}) {
    const cbt::api::Skeleton skeleton =
        cbt::api::model_skeleton(doc.dump(-1, ' ', false, nlohmann::ordered_json::error_handler_t::replace), limits);
    if (skeleton.problem) {
      if (!nlohmann::json::accept(cbt::api::to_body(*skeleton.problem))) __builtin_trap();
      continue;
    }
    pugi::xml_document written;
    if (!written.load_buffer(skeleton.xml.data(), skeleton.xml.size(), pugi::parse_default | pugi::parse_comments))
      __builtin_trap();  // a skeleton that is not XML
    const std::optional<cbt::api::Skeleton> exported =
        cbt::api::model_written_in(doc.dump(-1, ' ', false, nlohmann::ordered_json::error_handler_t::replace), limits);
    if (!exported) __builtin_trap();  // a document with "btcpp_xml" is exported as XML
    if (exported->problem ? !nlohmann::json::accept(cbt::api::to_body(*exported->problem))
                          : !written.load_buffer(exported->xml.data(), exported->xml.size()))
      __builtin_trap();  // an export that is neither a problem document nor XML
  }
  return 0;
}
