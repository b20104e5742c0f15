// The Encoding container and the assembly of its two forms (see encode.hpp).
#include <algorithm>

#include "core/encode/encoding.hpp"

namespace cbt {

z3::expr disjunction(z3::context& ctx, const z3::expr_vector& v) {
  if (v.empty()) return ctx.bool_val(false);
  return v.size() == 1 ? v[0] : z3::mk_or(v);
}

z3::expr conjunction(z3::context& ctx, const z3::expr_vector& v) {
  if (v.empty()) return ctx.bool_val(true);
  return v.size() == 1 ? v[0] : z3::mk_and(v);
}

Encoding::Encoding(z3::context& ctx, const Model& model, Schedule sched)
    : ctx_(&ctx), model_(&model), sched_(std::move(sched)) {
  slot_action_.resize(sched_.horizon);
  for (std::uint32_t t = 0; t < sched_.horizon; ++t) slot_var_.emplace_back(ctx);
}

z3::expr Encoding::fresh(const std::string& name) {
  z3::expr v = ctx_->bool_const(name.c_str());
  declared_.push_back(v);
  ++num_variables_;
  return v;
}

void Encoding::add_slots(std::uint32_t t, std::vector<ActionId> sorted_actions) {
  for (ActionId a : sorted_actions)
    slot_var_[t].push_back(fresh("a:" + sched_.actions[a].name + "@" + std::to_string(t)));
  slot_action_[t] = std::move(sorted_actions);
}

void Encoding::add_state_versions(const std::vector<std::vector<std::uint32_t>>& change_steps) {
  since_ = change_steps;
  full_state_ = true;
  for (const auto& steps : since_) full_state_ = full_state_ && steps.size() == sched_.horizon + 1u;
  for (CondId c = 0; c < since_.size(); ++c) {
    version_.emplace_back(*ctx_);
    for (std::uint32_t t : since_[c])
      version_.back().push_back(fresh("c:" + model_->conditions[c] + "@" + std::to_string(t)));
  }
}

z3::expr Encoding::state(CondId c, std::uint32_t t) const {
  const auto& steps = since_[c];
  auto k = std::upper_bound(steps.begin(), steps.end(), t) - steps.begin() - 1;
  return version_[c][static_cast<int>(k)];
}

z3::expr Encoding::state(Lit l, std::uint32_t t) const {
  z3::expr v = state(l.cond, t);
  return l.positive ? v : !v;
}

z3::expr Encoding::action(ActionId a, std::uint32_t t) const {
  const auto& ids = slot_action_[t];
  auto it = std::lower_bound(ids.begin(), ids.end(), a);
  if (it == ids.end() || *it != a) return ctx_->bool_val(false);
  return slot_var_[t][static_cast<int>(it - ids.begin())];
}

Family& Encoding::family(const std::string& name, const std::string& description) {
  for (Family& f : families_)
    if (f.name == name) return f;
  families_.push_back({name, description, {}, z3::expr_vector(*ctx_)});
  return families_.back();
}

std::size_t Encoding::num_assertions() const {
  std::size_t n = 0;
  for (const Family& f : families_) n += f.terms.size();
  return n;
}

Encoding encode_paper(z3::context& ctx, const Model& model, bool named) {
  Encoding e(ctx, model, schedule(model));
  e.set_named(named);
  std::vector<ActionId> all(e.sched().actions.size());
  for (ActionId a = 0; a < all.size(); ++a) all[a] = a;
  for (std::uint32_t t = 0; t < e.horizon(); ++t) e.add_slots(t, all);
  std::vector<std::uint32_t> every_step(e.horizon() + 1);
  for (std::uint32_t t = 0; t <= e.horizon(); ++t) every_step[t] = t;
  e.add_state_versions(std::vector(model.conditions.size(), every_step));
  encode_preconditions(e);
  encode_effects(e);
  encode_frame_axioms(e);
  encode_plans_paper(e);
  encode_goal(e);
  return e;
}

Encoding encode_compact(z3::context& ctx, const Model& model) {
  Encoding e(ctx, model, schedule(model));
  encode_plans_selectors(e);  // creates the slots some leaf can occupy
  std::vector<std::vector<std::uint32_t>> change(model.conditions.size(), {0});
  for (std::uint32_t t = 0; t < e.horizon(); ++t)
    for (ActionId a : e.slots(t))
      for (Lit l : e.sched().actions[a].post)
        if (change[l.cond].back() != t + 1) change[l.cond].push_back(t + 1);
  e.add_state_versions(change);
  encode_preconditions(e);
  encode_effects(e);
  encode_frame_axioms(e);
  encode_goal(e);
  return e;
}

std::uint64_t paper_size_estimate(const Model& model) {
  auto len = node_lengths(model);
  std::uint64_t horizon = model.nodes.empty() ? 0 : len[0];
  std::uint64_t actions = model.actions.size() + model.nodes.size() + 1;  // upper bound on |A|
  std::uint64_t literals = 0;
  for (const Action& a : model.actions) literals += a.pre.size() + a.post.size();
  // variables, (1)-(2), (3)-(4), and |A| literals per execution node in the plans formula.
  return horizon * (model.conditions.size() + actions + literals + 4 * model.conditions.size()) +
         std::uint64_t(model.nodes.size()) * actions;
}

}  // namespace cbt
