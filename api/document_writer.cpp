#include "api/document_writer.hpp"

#include <algorithm>
#include <string>
#include <vector>

#include "api/option_table.hpp"
#include "api/response.hpp"

namespace cbt::api {
namespace {

using nlohmann::ordered_json;

ordered_json actions(const Model& m) {
  ordered_json out = ordered_json::object();
  for (const Action& a : m.actions) {
    ordered_json& j = out[a.name];
    j = {{"pre", literal_array(a.pre, m)}, {"post", literal_array(a.post, m)}};
    if (a.may_fail) j["may_fail"] = true;
    if (!a.post_fail.empty()) j["post_fail"] = literal_array(a.post_fail, m);
  }
  return out;
}

// Without recursion (a tree may be as deep as the depth limit): children have larger ids than
// their parent, so building from the last node up finds every child complete.
ordered_json tree(const Model& m, const std::vector<std::string>& names) {
  std::vector<ordered_json> built(m.nodes.size());
  for (std::size_t i = m.nodes.size(); i-- > 0;) {
    const Node& n = m.nodes[i];
    ordered_json j = node_fields(m, n);
    if (i < names.size() && !names[i].empty()) j["name"] = names[i];
    if (is_decorator(n.type)) {
      j["child"] = std::move(built[n.children.at(0)]);
    } else if (!n.children.empty()) {
      ordered_json& children = j["children"] = ordered_json::array();
      for (NodeId c : n.children) children.push_back(std::move(built[c]));
    }
    built[i] = std::move(j);
  }
  return built.empty() ? ordered_json() : std::move(built[0]);
}

// An option's value as the document writes it: a number, a boolean, or a string.
ordered_json option_value(const OptionSpec& spec, const std::string& text) {
  switch (spec.kind) {
    case OptionSpec::Kind::positive: return std::stoull(text);
    case OptionSpec::Kind::flag: return text == "true";
    case OptionSpec::Kind::bound: return text == "unbounded" ? ordered_json(text) : ordered_json(std::stoull(text));
    case OptionSpec::Kind::choice:
      if (std::all_of(text.begin(), text.end(), [](char c) { return c >= '0' && c <= '9'; }))
        return std::stoull(text);  // btcpp_version: 3 or 4
      return text;
  }
  return text;
}

ordered_json options(const Options& given) {
  const Options defaults;
  ordered_json out = ordered_json::object();
  for (const OptionSpec& spec : option_specs())
    if (const std::string text = spec.show(given); text != spec.show(defaults))
      out[std::string(spec.name)] = option_value(spec, text);
  return out;
}

}  // namespace

ordered_json to_document(const Request& req) {
  const Model& m = req.model;
  ordered_json doc = ordered_json::object();
  if (req.declared_conditions > 0)
    doc["conditions"] = std::vector<std::string>(m.conditions.begin(), m.conditions.begin() + req.declared_conditions);
  if (!m.actions.empty()) doc["actions"] = actions(m);
  doc["tree"] = tree(m, req.node_names);
  if (!m.goal.empty()) doc["goal"] = literal_array(m.goal, m);
  if (!m.assume.empty()) {
    ordered_json& assume = doc["assume"] = ordered_json::array();
    for (const Clause& c : m.assume) assume.push_back(literal_array(c, m));
  }
  if (req.initial_state) {
    ordered_json& state = doc["initial_state"] = ordered_json::object();
    for (Lit l : *req.initial_state) state[m.conditions[l.cond]] = l.positive;
  }
  if (ordered_json o = options(req.options); !o.empty()) doc["options"] = std::move(o);
  return doc;
}

std::uint64_t indented_bytes(const ordered_json& j) {
  std::uint64_t total = j.dump().size();
  // What indenting adds to the compact text: each member or element of a non-empty container
  // at level L goes on a line of its own at 2 (L + 1) spaces (a member with a space after its
  // colon), and the closing bracket on one at 2 L.
  std::vector<std::pair<const ordered_json*, std::uint64_t>> stack{{&j, 0}};
  while (!stack.empty()) {
    const auto [v, level] = stack.back();
    stack.pop_back();
    if (!v->is_structured() || v->empty()) continue;
    total += v->size() * (1 + 2 * (level + 1) + (v->is_object() ? 1 : 0)) + 1 + 2 * level;
    for (const ordered_json& child : *v) stack.emplace_back(&child, level + 1);
  }
  return total;
}

ordered_json to_document(const Model& model) {
  Request req;
  req.model = model;
  req.declared_conditions = model.conditions.size();
  req.options.btcpp_version = model.btcpp_version;
  return to_document(req);
}

}  // namespace cbt::api
