// A request as BehaviorTree.CPP v4 XML (api/btcpp_xml.hpp, to_btcpp). Leaves are written in
// the explicit form (<Action ID="..."/>, <Condition ID="..."/>) so that no action name can be
// read as a built-in node; a condition node gets the ID Is<Name> or Not<Name> (made unique
// against the actions and each other), with its literal in <TreeNodesModel>.
#include <map>
#include <set>
#include <sstream>

#include <pugixml.hpp>

#include "api/btcpp_xml.hpp"
#include "core/semantics/tick.hpp"

namespace cbt::api {
namespace {

using Element = pugi::xml_node;

std::string literals(const Model& m, const std::vector<Lit>& lits, const char* separator = " ") {
  std::string out;
  for (Lit l : lits) out += (out.empty() ? "" : separator) + std::string(l.positive ? "" : "!") + m.conditions[l.cond];
  return out;
}

class Exporter {
 public:
  explicit Exporter(const Request& req) : req_(req), m_(req.model) {
    for (const Action& a : m_.actions) taken_.insert(a.name);
  }

  std::string write() {
    Element root = doc_.append_child("root");
    root.append_attribute("BTCPP_format") = m_.btcpp_version == 3 ? "3" : "4";
    root.append_attribute("main_tree_to_execute") = "Main";
    Element tree = root.append_child("BehaviorTree");
    tree.append_attribute("ID") = "Main";
    build(tree);
    model(root.append_child("TreeNodesModel"));
    std::ostringstream out;
    doc_.save(out, "    ", pugi::format_indent | pugi::format_no_declaration, pugi::encoding_utf8);
    return out.str();
  }

 private:
  // The tree under `parent`, without recursion: each node's element is made when its parent's is.
  void build(Element parent) {
    std::vector<std::pair<NodeId, Element>> stack{{0, parent}};
    while (!stack.empty()) {
      const auto [id, into] = stack.back();
      stack.pop_back();
      Element e = element(id, into);
      const std::vector<NodeId>& kids = m_.nodes[id].children;
      for (auto it = kids.rbegin(); it != kids.rend(); ++it) stack.push_back({*it, e});  // the first child on top
    }
  }

  // The element of node `id`, the last child of `into`.
  Element element(NodeId id, Element into) {
    const Node& n = m_.nodes[id];
    auto make = [&](const char* tag) { return into.append_child(tag); };
    Element e;
    switch (n.type) {
      case NodeType::action: e = leaf(into, "Action", m_.actions[n.action].name); break;
      case NodeType::condition: e = leaf(into, "Condition", condition_id(n.lit)); break;
      case NodeType::sequence: e = make("Sequence"); break;
      case NodeType::fallback: e = make("Fallback"); break;
      case NodeType::parallel:
        e = make("Parallel");
        e.append_attribute("success_count") = success_threshold(n);
        e.append_attribute("failure_count") = failure_threshold(n);
        break;
      case NodeType::inverter: e = make("Inverter"); break;
      case NodeType::force_success: e = make("ForceSuccess"); break;
      case NodeType::force_failure: e = make("ForceFailure"); break;
      case NodeType::repeat:
        e = make("Repeat");
        e.append_attribute("num_cycles") = n.count;
        break;
      case NodeType::retry:
        e = make("RetryUntilSuccessful");
        e.append_attribute("num_attempts") = n.count;
        break;
      case NodeType::always_success: e = make("AlwaysSuccess"); break;
      case NodeType::always_failure: e = make("AlwaysFailure"); break;
      case NodeType::if_then_else: e = make("IfThenElse"); break;
      case NodeType::while_do_else: e = make("WhileDoElse"); break;
      case NodeType::reactive_sequence: e = make("ReactiveSequence"); break;
      case NodeType::reactive_fallback: e = make("ReactiveFallback"); break;
      case NodeType::sequence_with_memory: e = make("SequenceWithMemory"); break;
      case NodeType::parallel_all:
        e = make("ParallelAll");
        e.append_attribute("max_failures") = max_failures(n);
        break;
      case NodeType::recovery:
        e = make(nav2_id(n.type).c_str());
        e.append_attribute("number_of_retries") = n.count;
        break;
      case NodeType::pipeline_sequence: e = make(nav2_id(n.type).c_str()); break;
      case NodeType::round_robin:
        e = make(nav2_id(n.type).c_str());
        if (n.wrap_around) e.append_attribute("wrap_around") = "true";
        break;
    }
    if (id < req_.node_names.size() && !req_.node_names[id].empty())
      e.append_attribute("name") = req_.node_names[id].c_str();
    return e;
  }

  // A leaf in the explicit form, but under a ReactiveSequence in the compact one where its ID
  // names no built-in node: BehaviorTree.CPP 4.10 looks a ReactiveSequence's children up by
  // element name and refuses <Action ID="..."/> there.
  static Element leaf(Element into, const char* tag, const std::string& id) {
    if (std::string_view(into.name()) == "ReactiveSequence" && !builtin_id(id)) return into.append_child(id.c_str());
    Element e = into.append_child(tag);
    e.append_attribute("ID") = id.c_str();
    return e;
  }

  // Is<Name> or Not<Name>, the same for every node of one literal, unique among the IDs.
  std::string condition_id(Lit l) {
    auto [it, fresh] = condition_ids_.try_emplace(l);
    if (!fresh) return it->second;
    std::string id = (l.positive ? "Is" : "Not") + m_.conditions[l.cond];
    while (!taken_.insert(id).second) id += "_";
    it->second = id;
    return id;
  }

  // The ID of a Nav2 control node, declared in <TreeNodesModel> with its kind: Nav2's own name
  // (RecoveryNode, PipelineSequence, RoundRobin), made unique against the actions.
  const std::string& nav2_id(NodeType t) {
    auto [it, fresh] = nav2_ids_.try_emplace(t);
    if (!fresh) return it->second;
    std::string id = t == NodeType::recovery      ? "RecoveryNode"
                     : t == NodeType::round_robin ? "RoundRobin"
                                                  : "PipelineSequence";
    while (!taken_.insert(id).second) id += "_";
    return it->second = id;
  }

  // <TreeNodesModel> into `models`: the main tree's entry, the actions, the conditions, the
  // Nav2 control nodes.
  void model(Element models) {
    Element main = models.append_child("SubTree");
    main.append_attribute("ID") = "Main";
    if (req_.declared_conditions > 0) {
      std::string declared;
      for (std::size_t c = 0; c < req_.declared_conditions; ++c) declared += (c ? " " : "") + m_.conditions[c];
      main.append_attribute("conditions") = declared.c_str();
    }
    if (!m_.goal.empty()) main.append_attribute("goal") = literals(m_, m_.goal).c_str();
    if (!m_.assume.empty()) {
      std::string clauses;
      for (const Clause& c : m_.assume) clauses += (clauses.empty() ? "" : "; ") + literals(m_, c, " | ");
      main.append_attribute("assume") = clauses.c_str();
    }
    for (const Action& a : m_.actions) {
      Element e = models.append_child("Action");
      e.append_attribute("ID") = a.name.c_str();
      e.append_attribute("pre") = literals(m_, a.pre).c_str();
      e.append_attribute("post") = literals(m_, a.post).c_str();
      if (a.may_fail) e.append_attribute("may_fail") = "true";
      if (!a.post_fail.empty()) e.append_attribute("post_fail") = literals(m_, a.post_fail).c_str();
    }
    for (const auto& [lit, id] : condition_ids_) {
      Element e = models.append_child("Condition");
      e.append_attribute("ID") = id.c_str();
      e.append_attribute("literal") = literals(m_, {lit}).c_str();
    }
    for (const auto& [type, id] : nav2_ids_) {
      Element e = models.append_child("Control");
      e.append_attribute("ID") = id.c_str();
      e.append_attribute("kind") = std::string(to_string(type)).c_str();
    }
  }

  const Request& req_;
  const Model& m_;
  pugi::xml_document doc_;
  std::set<std::string> taken_;  // node IDs in use
  std::map<Lit, std::string> condition_ids_;
  std::map<NodeType, std::string> nav2_ids_;
};

}  // namespace

std::string to_btcpp(const Request& req) { return Exporter(req).write(); }

}  // namespace cbt::api
