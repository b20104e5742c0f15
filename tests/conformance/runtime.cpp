#include "tests/conformance/runtime.hpp"

#include <behaviortree_cpp/bt_factory.h>
#include <behaviortree_cpp/xml_parsing.h>
#ifdef CBTREQ_NAV2
#include <nav2_behavior_tree/plugins/control/pipeline_sequence.hpp>
#include <nav2_behavior_tree/plugins/control/recovery_node.hpp>
#include <nav2_behavior_tree/plugins/control/round_robin_node.hpp>
#endif

#include <algorithm>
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
               e.attribute("literal").value());
      return true;
    } catch (const std::runtime_error&) {
      return false;
    }
  }
  bool holds(Lit l) const { return world->get<bool>(m.conditions[l.cond]) == l.positive; }
};

Runtime::Runtime(const Model& m, const std::string& xml) : impl_(new Impl{m, nullptr, {}}) {
  pugi::xml_document doc;
  if (!doc.load_string(xml.c_str())) throw std::runtime_error("the XML does not parse");
  Impl& r = *impl_;
  for (pugi::xml_node e : doc.child("root").child("TreeNodesModel").children()) {
    const std::string tag = e.name(), id = e.attribute("ID").value();
    if ((tag == "Action" || tag == "Condition") && !r.known(e)) {  // unused: the tree reads no such condition
      r.factory.registerSimpleAction(id, [id](BT::TreeNode&) -> BT::NodeStatus {
        throw std::logic_error(id + " names a condition that cbtreq did not read, yet it was ticked");
      });
    } else if (tag == "Action") {
      const std::vector<Lit> pre = r.literals(e.attribute("pre").value()),
                             post = r.literals(e.attribute("post").value());
      r.factory.registerSimpleAction(id, [&r, pre, post](BT::TreeNode&) {
        for (Lit l : pre)
          if (!r.holds(l)) return BT::NodeStatus::FAILURE;
        for (Lit l : post) r.world->set(r.m.conditions[l.cond], l.positive);
        return BT::NodeStatus::SUCCESS;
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

Runtime::Run Runtime::run(const std::vector<bool>& initial) {
  Impl& r = *impl_;
  r.world = BT::Blackboard::create();
  for (std::size_t c = 0; c < initial.size(); ++c) r.world->set(r.m.conditions[c], static_cast<bool>(initial[c]));
  BT::Tree tree = r.factory.createTree("Main", r.world);
  BT::NodeStatus status = tree.tickExactlyOnce();
  for (std::uint32_t ticks = 1; status == BT::NodeStatus::RUNNING; ++ticks) {
    if (ticks == kMostRootTicks) return {Ending::never, {}};
    status = tree.tickExactlyOnce();
  }
  std::vector<bool> final_state(initial.size());
  for (std::size_t c = 0; c < initial.size(); ++c) final_state[c] = r.world->get<bool>(r.m.conditions[c]);
  return {status == BT::NodeStatus::SUCCESS ? Ending::success : Ending::failure, final_state};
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
