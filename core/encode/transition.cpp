// The transition system of section 3.2, formulas (1)-(4), for i = 0..N-1, over whatever slots
// and state versions the Encoding holds. Implications with an empty right-hand side of the
// form a_i -> true are left out: they constrain nothing.
#include "core/encode/encoding.hpp"

namespace cbt {
namespace {

std::string at(const std::string& name, std::uint32_t t) { return name + "@" + std::to_string(t); }

void add(Encoding& e, Family& f, const z3::expr& term, const std::string& label) {
  f.terms.push_back(term);
  if (e.named()) f.labels.push_back(label);
}

z3::expr literals_at(Encoding& e, const std::vector<Lit>& lits, std::uint32_t t) {
  z3::expr_vector v(e.ctx());
  for (Lit l : lits) v.push_back(e.state(l, t));
  return conjunction(e.ctx(), v);
}

// (1) and (2) share their shape: a slot implies a literal set at step t + shift.
void encode_implications(Encoding& e, Family& f, bool effects) {
  for (std::uint32_t t = 0; t < e.horizon(); ++t) {
    const auto& ids = e.slots(t);
    for (std::size_t k = 0; k < ids.size(); ++k) {
      const Action& a = e.sched().actions[ids[k]];
      const auto& lits = effects ? a.post : a.pre;
      if (lits.empty()) continue;
      add(e, f, z3::implies(e.slot_var(t, k), literals_at(e, lits, effects ? t + 1 : t)), at(a.name, t));
    }
  }
}

}  // namespace

void encode_preconditions(Encoding& e) {
  encode_implications(e, e.family("pre", "(1) a_i -> /\\ {c_i | c in Pre_a}"), false);
}

void encode_effects(Encoding& e) {
  encode_implications(e, e.family("post", "(2) a_i -> /\\ {c_i+1 | c in Post_a}"), true);
}

namespace {

// The slot variables of step t whose action makes each condition true / false, filled for the
// conditions step t writes (returned, in order of first write); the caller clears them.
std::vector<CondId> writers_at(Encoding& e, std::uint32_t t, std::vector<z3::expr_vector>& makes_true,
                               std::vector<z3::expr_vector>& makes_false) {
  std::vector<CondId> touched;
  const auto& ids = e.slots(t);
  for (std::size_t k = 0; k < ids.size(); ++k)
    for (Lit l : e.sched().actions[ids[k]].post) {
      if (makes_true[l.cond].empty() && makes_false[l.cond].empty()) touched.push_back(l.cond);
      (l.positive ? makes_true : makes_false)[l.cond].push_back(e.slot_var(t, k));
    }
  return touched;
}

}  // namespace

void encode_frame_axioms(Encoding& e) {
  Family& del = e.family("frame_delete", "(3) (c_i & !c_i+1) -> \\/ {a_i | !c in Post_a}");
  Family& addf = e.family("frame_add", "(4) (!c_i & c_i+1) -> \\/ {a_i | c in Post_a}");
  const std::size_t C = e.model().conditions.size();
  std::vector<z3::expr_vector> makes_true, makes_false;
  for (std::size_t c = 0; c < C; ++c) {
    makes_true.emplace_back(e.ctx());
    makes_false.emplace_back(e.ctx());
  }
  // Only a condition written at t gets a new variable at t+1, unless every step has one.
  std::vector<CondId> all;
  if (e.full_state())
    for (CondId c = 0; c < C; ++c) all.push_back(c);
  for (std::uint32_t t = 0; t < e.horizon(); ++t) {
    const std::vector<CondId> touched = writers_at(e, t, makes_true, makes_false);
    for (CondId c : e.full_state() ? all : touched) {
      z3::expr now = e.state(c, t), next = e.state(c, t + 1);
      if (z3::eq(now, next)) continue;  // no new variable: the frame axioms are c_t <-> c_t
      const std::string& name = e.model().conditions[c];
      add(e, del, z3::implies(now && !next, disjunction(e.ctx(), makes_false[c])), at(name, t));
      add(e, addf, z3::implies(!now && next, disjunction(e.ctx(), makes_true[c])), at(name, t));
    }
    for (CondId c : touched) {
      makes_true[c].resize(0);
      makes_false[c].resize(0);
    }
  }
}

void encode_goal(Encoding& e) {
  if (e.model().goal.empty()) return;
  Family& f = e.family("goal", "the goal literals hold at step N");
  add(e, f, literals_at(e, e.model().goal, e.horizon()), "goal");
}

}  // namespace cbt
