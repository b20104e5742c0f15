#include "tests/conformance/runtime.hpp"

#include <behaviortree_cpp/bt_factory.h>
#include <behaviortree_cpp/xml_parsing.h>
#ifdef CBTREQ_NAV2
#include <nav2_behavior_tree/plugins/control/pipeline_sequence.hpp>
#include <nav2_behavior_tree/plugins/control/recovery_node.hpp>
#include <nav2_behavior_tree/plugins/control/round_robin_node.hpp>
#endif

#include <algorithm>
#include <cctype>
#include <map>
#include <sstream>
#include <stdexcept>

#include <pugixml.hpp>

namespace cbt::test {

namespace {

// Nav2's node of kind `kind` under the ID `id`: registered by hand, as its BT_REGISTER_NODES is
// a static function without BT_PLUGIN_EXPORT.
void register_nav2(BT::BehaviorTreeFactory& factory, const std::string& id, const std::string& kind) {
#ifdef CBTREQ_NAV2
  if (kind == "recovery") return factory.registerNodeType<nav2_behavior_tree::RecoveryNode>(id);
  if (kind == "pipeline_sequence") return factory.registerNodeType<nav2_behavior_tree::PipelineSequence>(id);
  if (kind == "round_robin") return factory.registerNodeType<nav2_behavior_tree::RoundRobinNode>(id);
#else
  (void)factory;
  (void)id;
#endif
  throw std::runtime_error("no node of kind " + kind + " is compiled in (CBTREQ_NAV2_SOURCE)");
}

}  // namespace

struct Runtime::Impl {
  const Model& m;
  BT::Blackboard::Ptr world;  // the conditions, as bool entries of the root blackboard
  BT::BehaviorTreeFactory factory;
  // The conditions `key_is_value` of the scripts' finite domains: an integer entry `key` each.
  struct Valued {
    std::string key;
    std::int64_t value;
  };
  std::map<CondId, Valued> valued;
  std::string main = "Main";  // the tree ticked: main_tree_to_execute, the only one, else "Main"
  // The outcomes of this run's may_fail ticks (Runtime::run()).
  std::vector<bool> schedule = {};
  std::size_t next = 0;
  std::uint32_t most = 0, failed = 0;
  bool ran_out = false;

  // Whether this tick of a may_fail action (its pre true) fails by its outcome.
  bool fails_now() {
    if (failed >= most) return false;
    if (next == schedule.size()) {
      ran_out = true;
      return false;
    }
    if (!schedule[next++]) return false;
    ++failed;
    return true;
  }

  // The finite domains of the model's conditions, by their names (api::script::value_condition()).
  void find_domains(const std::map<std::string, std::int64_t>& enums) {
    for (CondId c = 0; c < m.conditions.size(); ++c) {
      const std::string& name = m.conditions[c];
      const std::size_t at = name.rfind("_is_");
      if (at == std::string::npos) continue;
      const std::string v = name.substr(at + 4);
      std::int64_t value = 0;
      if (const auto e = enums.find(v); e != enums.end())
        value = e->second;
      else if (!v.empty() && std::all_of(v.begin() + (v[0] == 'm'), v.end(), ::isdigit) && v != "m")
        value = v[0] == 'm' ? -std::stoll(v.substr(1)) : std::stoll(v);
      else
        continue;
      valued[c] = {name.substr(0, at), value};
    }
  }

  std::vector<Lit> literals(const std::string& text) const {
    std::vector<Lit> out;
    std::istringstream words(text);
    for (std::string w; words >> w;) {
      const bool positive = w[0] != '!';
      const std::string name = positive ? w : w.substr(1);
      const auto at = std::find(m.conditions.begin(), m.conditions.end(), name) - m.conditions.begin();
      if (static_cast<std::size_t>(at) == m.conditions.size()) throw std::runtime_error("no condition " + name);
      out.push_back({static_cast<CondId>(at), positive});
    }
    return out;
  }
  // Whether every condition an entry names is one of the model's.
  bool known(pugi::xml_node e) const {
    try {
      literals(std::string(e.attribute("pre").value()) + " " + e.attribute("post").value() + " " +
               e.attribute("post_fail").value() + " " + e.attribute("literal").value());
      return true;
    } catch (const std::runtime_error&) {
      return false;
    }
  }
  bool value_of(CondId c) const {
    if (const auto v = valued.find(c); v != valued.end())
      return world->getAnyLocked(v->second.key)->cast<double>() == static_cast<double>(v->second.value);
    return world->get<bool>(m.conditions[c]);
  }
  bool holds(Lit l) const { return value_of(l.cond) == l.positive; }
};

Runtime::Runtime(const Model& m, const std::string& xml) : impl_(new Impl{m, nullptr, {}, {}}) {
  pugi::xml_document doc;
  if (!doc.load_string(xml.c_str())) throw std::runtime_error("the XML does not parse");
  Impl& r = *impl_;
  const pugi::xml_node root = doc.child("root");
  if (const char* main = root.attribute("main_tree_to_execute").as_string(nullptr))
    r.main = main;
  else if (const pugi::xml_node only = root.child("BehaviorTree"); only && !only.next_sibling("BehaviorTree"))
    r.main = only.attribute("ID").as_string("Main");
  std::map<std::string, std::int64_t> enums;
  for (pugi::xml_node e : doc.child("root").child("TreeNodesModel").children("SubTree"))
    for (std::istringstream items(e.attribute("enums").value()); !items.eof();) {
      std::string item;
      items >> item;
      if (const std::size_t eq = item.find('='); eq != std::string::npos) {
        enums[item.substr(0, eq)] = std::stoll(item.substr(eq + 1));
        r.factory.registerScriptingEnum(item.substr(0, eq), std::stoi(item.substr(eq + 1)));
      }
    }
  r.find_domains(enums);
  for (pugi::xml_node e : doc.child("root").child("TreeNodesModel").children()) {
    const std::string tag = e.name(), id = e.attribute("ID").value();
    if ((tag == "Action" || tag == "Condition") && !r.known(e)) {  // unused: the tree reads no such condition
      r.factory.registerSimpleAction(id, [id](BT::TreeNode&) -> BT::NodeStatus {
        throw std::logic_error(id + " names a condition that cbtreq did not read, yet it was ticked");
      });
    } else if (tag == "Action") {
      const std::vector<Lit> pre = r.literals(e.attribute("pre").value()),
                             post = r.literals(e.attribute("post").value()),
                             post_fail = r.literals(e.attribute("post_fail").value());
      const bool may_fail = std::string(e.attribute("may_fail").value()) == "true";
      r.factory.registerSimpleAction(id, [&r, pre, post, post_fail, may_fail](BT::TreeNode&) {
        for (Lit l : pre)
          if (!r.holds(l)) return BT::NodeStatus::FAILURE;
        const bool fails = may_fail && r.fails_now();
        for (Lit l : fails ? post_fail : post) r.world->set(r.m.conditions[l.cond], l.positive);
        return fails ? BT::NodeStatus::FAILURE : BT::NodeStatus::SUCCESS;
      });
    } else if (tag == "Condition") {
      const Lit l = r.literals(e.attribute("literal").value()).at(0);
      r.factory.registerSimpleCondition(
          id, [&r, l](BT::TreeNode&) { return r.holds(l) ? BT::NodeStatus::SUCCESS : BT::NodeStatus::FAILURE; });
    } else if (tag == "Control") {
      register_nav2(r.factory, id, e.attribute("kind").value());
    }
  }
  r.factory.registerBehaviorTreeFromText(xml);
}

Runtime::~Runtime() = default;

Runtime::Run Runtime::run(const std::vector<bool>& initial, const std::vector<bool>& schedule, std::uint32_t most) {
  Impl& r = *impl_;
  r.world = BT::Blackboard::create();
  r.schedule = schedule;
  r.next = 0;
  r.most = most;
  r.failed = 0;
  r.ran_out = false;
  std::map<std::string, int> set;  // how many of a key's values the state gives it
  for (std::size_t c = 0; c < initial.size(); ++c) {
    const auto v = r.valued.find(static_cast<CondId>(c));
    if (v == r.valued.end()) {
      r.world->set(r.m.conditions[c], static_cast<bool>(initial[c]));
      continue;
    }
    set[v->second.key] += initial[c] ? 1 : 0;
    if (initial[c]) r.world->set(v->second.key, v->second.value);
  }
  for (const auto& [key, n] : set)
    if (n != 1) return {Ending::failure, {}, false};  // no integer holds two values, or none
  BT::Tree tree = r.factory.createTree(r.main, r.world);
  BT::NodeStatus status = tree.tickExactlyOnce();
  for (std::uint32_t ticks = 1; status == BT::NodeStatus::RUNNING; ++ticks) {
    if (ticks == kMostRootTicks) return {Ending::never, {}, true, r.ran_out};
    status = tree.tickExactlyOnce();
  }
  std::vector<bool> final_state(initial.size());
  for (std::size_t c = 0; c < initial.size(); ++c) final_state[c] = r.value_of(static_cast<CondId>(c));
  return {status == BT::NodeStatus::SUCCESS ? Ending::success : Ending::failure, final_state, true, r.ran_out};
}

std::string btcpp_verdict(const std::string& xml, const std::vector<std::string>& actions,
                          const std::vector<std::string>& controls) {
  std::unordered_map<std::string, BT::NodeType> registered;
  const BT::BehaviorTreeFactory factory;  // its built-in nodes
  for (const auto& [id, manifest] : factory.manifests()) registered[id] = manifest.type;
  for (const std::string& id : actions) registered[id] = BT::NodeType::ACTION;
  for (const std::string& id : controls) registered[id] = BT::NodeType::CONTROL;
  try {
    BT::VerifyXML(xml, registered);
    return "";
  } catch (const std::exception& e) {
    return e.what();
  }
}

}  // namespace cbt::test
