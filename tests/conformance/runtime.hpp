// BehaviorTree.CPP 4.10.0 with synchronous leaves from a cbtreq model: its own translation
// unit (runtime.cpp), since BehaviorTree.CPP carries a nlohmann::json of another version than
// the one api/ is built with.
#pragma once

#include <memory>
#include <string>
#include <vector>

#include "core/model/model.hpp"
#include "core/semantics/tick.hpp"

namespace cbt::test {

// The leaves of an XML document's <TreeNodesModel> (Action `pre`/`post`, Condition `literal`,
// over the conditions of `m`) registered in a factory of their own, and the document's trees,
// over one world: the root blackboard, each condition a bool entry of its name (a condition
// `key_is_value` of a script's finite domain: the integer entry `key`, the enums of the main
// tree's model entry registered), which the trees' scripts read and write too. An action succeeds and applies `post`
// when every literal of `pre` holds, else fails; a condition succeeds iff its literal holds.
class Runtime {
 public:
  Runtime(const Model& m, const std::string& xml);
  ~Runtime();

  // A fresh tree (the one main_tree_to_execute names, the only one, else "Main") ticked from `initial` as
  // tickWhileRunning() does (tickExactlyOnce() while the root returns RUNNING, without the sleep), cut off as never
  // returning after kMostRootTicks ticks of the root. `representable` is false for a state that gives a key of a finite
  // domain (a condition `key_is_value`) no value or two: no run. An action with may_fail="true" (and post_fail) whose
  // pre holds takes its outcome from `schedule`, in order, while fewer than `most` of them failed (true: Failure,
  // post_fail applied); past the schedule's end it succeeds, and the run says `ran_out`.
  struct Run {
    Ending ending = Ending::failure;
    std::vector<bool> final_state;
    bool representable = true;
    bool ran_out = false;
  };
  Run run(const std::vector<bool>& initial, const std::vector<bool>& schedule = {},
          std::uint32_t most = ~std::uint32_t(0));

  static constexpr std::uint32_t kMostRootTicks = 20'000;  // far more than any run of the suite that returns

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

// What BehaviorTree.CPP's own check of an XML file (BT::VerifyXML) says of `xml` with its
// built-in nodes, `actions` registered as actions and `controls` as controls: "" when it
// accepts it.
std::string btcpp_verdict(const std::string& xml, const std::vector<std::string>& actions,
                          const std::vector<std::string>& controls);

}  // namespace cbt::test
