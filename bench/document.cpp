#include "bench/document.hpp"

#include <nlohmann/json.hpp>

#include "api/response.hpp"

namespace cbt::bench {
namespace {

using nlohmann::ordered_json;

ordered_json literals(const Model& m, const std::vector<Lit>& ls) {
  ordered_json a = ordered_json::array();
  for (Lit l : ls) a.push_back(api::render_literal(l, m));
  return a;
}

}  // namespace

std::string request_document(const Model& m) {
  ordered_json doc;
  doc["conditions"] = m.conditions;
  doc["actions"] = ordered_json::object();
  for (const Action& a : m.actions) {
    doc["actions"][a.name] = {{"pre", literals(m, a.pre)}, {"post", literals(m, a.post)}};
    if (a.may_fail) doc["actions"][a.name]["may_fail"] = true;
    if (!a.post_fail.empty()) doc["actions"][a.name]["post_fail"] = literals(m, a.post_fail);
  }
  // Without recursion: the generators number children after their parents, so building from
  // the last node up finds every child complete.
  std::vector<ordered_json> node(m.nodes.size());
  for (std::size_t i = m.nodes.size(); i-- > 0;) {
    const Node& n = m.nodes[i];
    ordered_json j = api::node_fields(m, n);
    if (is_decorator(n.type)) {
      j["child"] = std::move(node[n.children.at(0)]);
    } else if (!n.children.empty()) {
      j["children"] = ordered_json::array();
      for (NodeId c : n.children) j["children"].push_back(std::move(node[c]));
    }
    node[i] = std::move(j);
  }
  doc["tree"] = std::move(node.at(0));
  if (!m.goal.empty()) doc["goal"] = literals(m, m.goal);
  return doc.dump();
}

}  // namespace cbt::bench
