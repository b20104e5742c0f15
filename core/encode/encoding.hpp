// The time-indexed encoding of a CBT as Z3 Boolean terms (section 3 of the paper).
//
// Two forms share this structure and the transition-system code:
//  - paper form: exactly the paper. Every action of A at every step 0..N-1, every condition at
//    every step 0..N, formulas (1)-(4) for all of them, and the plans formula of Algorithm 1
//    (an execution node at t is a_t and not b_t for every other action b). This is what
//    `cbtreq encode` prints and what the qe engine eliminates.
//  - compact form: the same initial requirements with far fewer terms, for the allsat engine.
//    Only the (action, step) pairs some leaf can occupy get a variable (the others are false in
//    every plan, so (1)-(2) hold trivially and they drop out of (3)-(4)); a condition that no
//    possible action writes at step t keeps its variable from t to t+1 (there (3)-(4) say
//    c_t <-> c_t+1); and the plans formula uses one selector per fallback child instead of
//    spelling out "not b_t" for every other action (a_t <-> some selected leaf puts a at t).
//    Both forms have the same projection onto the time-0 conditions; the tests check it on
//    random trees against each other and against a brute-force simulator.
#pragma once

#include <cstdint>
#include <deque>
#include <string>
#include <vector>

#include <z3++.h>

#include "core/model/deadline.hpp"
#include "core/model/model.hpp"
#include "core/semantics/schedule.hpp"

namespace cbt {

// One family of assertions, e.g. formula (1); labels are filled only when names are wanted.
struct Family {
  std::string name;                 // "pre", "post", "frame_delete", "frame_add", "plans", "goal"
  std::string description;          // one line, printed as a comment in SMT-LIB
  std::vector<std::string> labels;  // one per term, or empty
  z3::expr_vector terms;
};

class Encoding {
 public:
  Encoding(z3::context& ctx, const Model& model, Schedule sched);

  z3::context& ctx() const { return *ctx_; }
  const Model& model() const { return *model_; }
  const Schedule& sched() const { return sched_; }
  std::uint32_t horizon() const { return sched_.horizon; }

  z3::expr state(CondId c, std::uint32_t t) const;     // condition c at step t (0..N)
  z3::expr state(Lit l, std::uint32_t t) const;        // the literal at step t
  z3::expr action(ActionId a, std::uint32_t t) const;  // a at step t; false if it has no slot
  const std::vector<ActionId>& slots(std::uint32_t t) const { return slot_action_[t]; }
  z3::expr slot_var(std::uint32_t t, std::size_t k) const { return slot_var_[t][static_cast<int>(k)]; }

  bool full_state() const { return full_state_; }  // every condition has a variable per step
  // Compact form only: by NodeId, the term saying the node is part of the chosen plan.
  const std::vector<z3::expr>& selected() const { return selected_; }
  void set_selected(std::vector<z3::expr> selected) { selected_ = std::move(selected); }
  const std::deque<Family>& families() const { return families_; }
  std::size_t num_assertions() const;
  std::size_t num_variables() const { return num_variables_; }
  const std::vector<z3::expr>& declared() const { return declared_; }  // every variable, in order

  // Building blocks, used by encode_paper() and encode_compact() only.
  void add_slots(std::uint32_t t, std::vector<ActionId> sorted_actions);
  void add_state_versions(const std::vector<std::vector<std::uint32_t>>& change_steps);
  Family& family(const std::string& name, const std::string& description);
  z3::expr fresh(const std::string& name);
  bool named() const { return named_; }
  void set_named(bool v) { named_ = v; }

 private:
  z3::context* ctx_;
  const Model* model_;
  Schedule sched_;
  bool named_ = false;
  std::vector<std::vector<ActionId>> slot_action_;  // per step, sorted
  std::vector<z3::expr_vector> slot_var_;           // per step, aligned with slot_action_
  std::vector<std::vector<std::uint32_t>> since_;   // per condition, steps where a new variable starts
  std::vector<z3::expr_vector> version_;            // per condition, aligned with since_
  std::deque<Family> families_;                     // deque: family() hands out references that must stay valid
  std::vector<z3::expr> declared_;
  std::vector<z3::expr> selected_;
  std::size_t num_variables_ = 0;
  bool full_state_ = false;
};

// n-ary connectives that print as SMT-LIB even with zero or one operand (Z3 would print an
// empty `or` as the bare symbol `or`).
z3::expr disjunction(z3::context& ctx, const z3::expr_vector& v);
z3::expr conjunction(z3::context& ctx, const z3::expr_vector& v);

// transition.cpp: formulas (1)-(4) over the encoding's slots and state versions.
void encode_preconditions(Encoding& e);  // (1) a_i -> /\ {c_i | c in Pre_a}
void encode_effects(Encoding& e);        // (2) a_i -> /\ {c_i+1 | c in Post_a}
void encode_frame_axioms(Encoding& e);   // (3) and (4): a condition changes only by an action
void encode_goal(Encoding& e);           // the goal literals at step N

// plans.cpp
void encode_plans_paper(Encoding& e);      // Algorithm 1 with its timing done right
void encode_plans_selectors(Encoding& e);  // the compact equivalent (see above)

// The two forms, whole. Requires: validate(model) is empty. `named` labels every assertion.
Encoding encode_paper(z3::context& ctx, const Model& model, bool named);
Encoding encode_compact(z3::context& ctx, const Model& model);

// The size of the paper form, in variables plus literal occurrences, computed without
// building it, so that callers can refuse a tree too large for it.
std::uint64_t paper_size_estimate(const Model& model);

// smtlib.cpp: the paper form as an SMT-LIB2 script (declarations, named assertions per
// family, check-sat), for re-checking with any solver. Throws TimeoutError past the deadline
// and TooLargeError once the script passes max_bytes.
std::string to_smtlib(const Encoding& paper_form, const Deadline& deadline, std::size_t max_bytes);

}  // namespace cbt
