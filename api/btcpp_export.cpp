// A request as BehaviorTree.CPP v4 XML (api/btcpp_xml.hpp, to_btcpp). Leaves are written in
// the explicit form (<Action ID="..."/>, <Condition ID="..."/>) so that no action name can be
// read as a built-in node; a condition node gets the ID Is<Name> or Not<Name> (made unique
// against the actions and each other), with its literal in <TreeNodesModel>.
#include <map>
#include <set>

#include <tinyxml2.h>

#include "api/btcpp_xml.hpp"
#include "core/tick.hpp"

namespace cbt::api {
namespace {

using tinyxml2::XMLElement;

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
    XMLElement* root = doc_.NewElement("root");
    doc_.InsertEndChild(root);
    root->SetAttribute("BTCPP_format", "4");
    root->SetAttribute("main_tree_to_execute", "Main");
    XMLElement* tree = doc_.NewElement("BehaviorTree");
    tree->SetAttribute("ID", "Main");
    root->InsertEndChild(tree);
    build(tree);
    root->InsertEndChild(model());
    tinyxml2::XMLPrinter printer;
    doc_.Print(&printer);
    return printer.CStr();
  }

 private:
  // The tree under `parent`, without recursion: each node's element is made when its parent's is.
  void build(XMLElement* parent) {
    std::vector<std::pair<NodeId, XMLElement*>> stack{{0, parent}};
    while (!stack.empty()) {
      const auto [id, into] = stack.back();
      stack.pop_back();
      XMLElement* e = element(id);
      into->InsertEndChild(e);
      const std::vector<NodeId>& kids = m_.nodes[id].children;
      for (auto it = kids.rbegin(); it != kids.rend(); ++it) stack.push_back({*it, e});  // the first child on top
    }
  }

  XMLElement* element(NodeId id) {
    const Node& n = m_.nodes[id];
    XMLElement* e = nullptr;
    switch (n.type) {
      case NodeType::action:
        e = doc_.NewElement("Action");
        e->SetAttribute("ID", m_.actions[n.action].name.c_str());
        break;
      case NodeType::condition:
        e = doc_.NewElement("Condition");
        e->SetAttribute("ID", condition_id(n.lit).c_str());
        break;
      case NodeType::sequence: e = doc_.NewElement("Sequence"); break;
      case NodeType::fallback: e = doc_.NewElement("Fallback"); break;
      case NodeType::parallel:
        e = doc_.NewElement("Parallel");
        e->SetAttribute("success_count", success_threshold(n));
        e->SetAttribute("failure_count", failure_threshold(n));
        break;
      case NodeType::inverter: e = doc_.NewElement("Inverter"); break;
      case NodeType::force_success: e = doc_.NewElement("ForceSuccess"); break;
      case NodeType::force_failure: e = doc_.NewElement("ForceFailure"); break;
      case NodeType::repeat:
        e = doc_.NewElement("Repeat");
        e->SetAttribute("num_cycles", n.count);
        break;
      case NodeType::retry:
        e = doc_.NewElement("RetryUntilSuccessful");
        e->SetAttribute("num_attempts", n.count);
        break;
      case NodeType::always_success: e = doc_.NewElement("AlwaysSuccess"); break;
      case NodeType::always_failure: e = doc_.NewElement("AlwaysFailure"); break;
      case NodeType::if_then_else: e = doc_.NewElement("IfThenElse"); break;
      case NodeType::parallel_all:
        e = doc_.NewElement("ParallelAll");
        e->SetAttribute("max_failures", max_failures(n));
        break;
    }
    if (id < req_.node_names.size() && !req_.node_names[id].empty()) e->SetAttribute("name", req_.node_names[id].c_str());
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

  XMLElement* model() {
    XMLElement* models = doc_.NewElement("TreeNodesModel");
    XMLElement* main = doc_.NewElement("SubTree");
    main->SetAttribute("ID", "Main");
    if (req_.declared_conditions > 0) {
      std::string declared;
      for (std::size_t c = 0; c < req_.declared_conditions; ++c) declared += (c ? " " : "") + m_.conditions[c];
      main->SetAttribute("conditions", declared.c_str());
    }
    if (!m_.goal.empty()) main->SetAttribute("goal", literals(m_, m_.goal).c_str());
    if (!m_.assume.empty()) {
      std::string clauses;
      for (const Clause& c : m_.assume) clauses += (clauses.empty() ? "" : "; ") + literals(m_, c, " | ");
      main->SetAttribute("assume", clauses.c_str());
    }
    models->InsertEndChild(main);
    for (const Action& a : m_.actions) {
      XMLElement* e = doc_.NewElement("Action");
      e->SetAttribute("ID", a.name.c_str());
      e->SetAttribute("pre", literals(m_, a.pre).c_str());
      e->SetAttribute("post", literals(m_, a.post).c_str());
      models->InsertEndChild(e);
    }
    for (const auto& [lit, id] : condition_ids_) {
      XMLElement* e = doc_.NewElement("Condition");
      e->SetAttribute("ID", id.c_str());
      e->SetAttribute("literal", literals(m_, {lit}).c_str());
      models->InsertEndChild(e);
    }
    return models;
  }

  const Request& req_;
  const Model& m_;
  tinyxml2::XMLDocument doc_;
  std::set<std::string> taken_;  // node IDs in use
  std::map<Lit, std::string> condition_ids_;
};

}  // namespace

std::string to_btcpp(const Request& req) { return Exporter(req).write(); }

}  // namespace cbt::api
