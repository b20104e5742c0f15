// The qe engine: the paper's method as written, the reference the allsat engine is tested
// against. R = exists (all but the time-0 conditions) . (transition system & plans), handed to
// Z3's `simplify` then `qe2` tactics under try_for (Z3_tactic_apply ignores solver timeouts).
// qe2 over qe, by measurement (bench/RESULTS.md, "Decisions measured along the way": qe or
// qe2): qe is faster on small trees, but in Z3 4.8.12 it looks at its interrupt so rarely that
// it overruns its budget many times over; qe2 stops close to it. qe2 can throw "formula is not
// hoistable"; then the engine retries with qe, whose budget is only approximate.
// qe on Booleans case-splits naively, so this engine is exponential long before allsat is.
// The quantifier-free result is then covered by cubes: each model of it is shrunk to a prime
// implicant against its negation (an unsat core, then literal by literal), and blocked.
#include <algorithm>
#include <unordered_set>

#include "core/encode/encoding.hpp"
#include "core/encode/execution.hpp"
#include "core/internal.hpp"

namespace cbt {
namespace {

z3::expr eliminate_with(z3::context& ctx, const z3::expr& formula, const Deadline& deadline, const char* qe) {
  auto remaining = std::chrono::duration_cast<std::chrono::milliseconds>(deadline.end() - Clock::now());
  if (remaining.count() <= 0) throw TimeoutError();
  z3::goal g(ctx);
  g.add(formula);
  z3::tactic t =
      z3::try_for(z3::tactic(ctx, "simplify") & z3::tactic(ctx, qe), static_cast<unsigned>(remaining.count()));
  // Z3 4.8.12's tactics reject a ctrl_c parameter ("unknown parameter"), so tactic application
  // may install Z3's process-global Ctrl-C handler; the service and the CLI therefore run this
  // engine in a child process of its own (server/handlers.cpp), where no other solve runs.
  z3::apply_result r = t(g);
  z3::expr_vector parts(ctx);
  for (unsigned i = 0; i < r.size(); ++i) parts.push_back(r[static_cast<int>(i)].as_expr());
  return z3::mk_or(parts);
}

z3::expr eliminate(z3::context& ctx, const z3::expr& formula, const Deadline& deadline) {
  try {
    return eliminate_with(ctx, formula, deadline, "qe2");
  } catch (const z3::exception& e) {
    if (std::string(e.msg()).find("hoistable") == std::string::npos) throw;
    return eliminate_with(ctx, formula, deadline, "qe");
  }
}

// exists bound . body, or body when nothing is bound.
z3::expr exists_over(const z3::expr_vector& bound, const z3::expr& body) {
  return bound.empty() ? body : z3::exists(bound, body);
}

// R = `quantified` over `initial`, eliminated, then covered by cubes: a model of R, shrunk to a
// prime implicant against !R, blocked.
std::vector<Cube> eliminate_and_cover(z3::context& ctx, const z3::expr_vector& initial, const z3::expr& quantified,
                                      const Deadline& deadline, std::uint64_t max_cubes, Stats& stats) {
  const z3::expr r = eliminate(ctx, quantified, deadline);
  ++stats.solver_checks;
  z3::solver pos = boolean_solver(ctx), neg = boolean_solver(ctx);
  pos.add(r);
  neg.add(!r);
  const z3::expr_vector none(ctx);
  return enumerate_cubes(
      pos, initial,
      [&](const z3::model& mdl) {
        Cube model;
        for (CondId c = 0; c < initial.size(); ++c)
          model.push_back({c, mdl.eval(initial[static_cast<int>(c)], true).is_true()});
        return std::vector<Cube>{prime_implicant(z3_refuter(neg, initial, none, deadline, stats), model)};
      },
      deadline, max_cubes, stats);
}

}  // namespace

std::vector<Cube> eliminate_qe(z3::context& ctx, const Model& m, const Deadline& deadline, std::uint64_t max_cubes,
                               Stats& stats) {
  if (paper_size_estimate(m) > kMaxPaperSize)
    throw TooLargeError("the tree is too large for the qe engine (its encoding would exceed " +
                        std::to_string(kMaxPaperSize) + " terms); use the allsat engine");
  Encoding e = encode_paper(ctx, m, false);
  stats.encoding_variables = e.num_variables();
  stats.encoding_assertions = e.num_assertions();
  z3::expr_vector initial(ctx), bound(ctx), body(ctx);
  for (CondId c = 0; c < m.conditions.size(); ++c) initial.push_back(e.state(c, 0));
  std::unordered_set<unsigned> initial_ids;
  for (unsigned c = 0; c < initial.size(); ++c) initial_ids.insert(initial[static_cast<int>(c)].id());
  for (const z3::expr& v : e.declared())
    if (!initial_ids.count(v.id())) bound.push_back(v);
  for (const Family& f : e.families())
    for (unsigned k = 0; k < f.terms.size(); ++k) body.push_back(f.terms[static_cast<int>(k)]);
  return eliminate_and_cover(ctx, initial, exists_over(bound, z3::mk_and(body)), deadline, max_cubes, stats);
}

std::vector<Cube> eliminate_qe_execution(z3::context& ctx, const Model& m, const Deadline& deadline,
                                         std::uint64_t max_cubes, Stats& stats, bool every_choice) {
  ExecutionEncoding e = encode_execution(ctx, m);
  stats.encoding_variables = m.conditions.size() + e.defined.size() + e.choices.size();
  stats.encoding_assertions = e.definitions.size() + 1;
  const z3::expr body = conjunction(ctx, e.definitions) && e.target;
  z3::expr_vector bound(ctx);
  for (const z3::expr_vector* v : {&e.defined, &e.choices})
    for (unsigned i = 0; i < v->size(); ++i) bound.push_back((*v)[static_cast<int>(i)]);
  // the definitions have one model for each state and choices, so "every choice succeeds" is
  // one universal block: for all variables, the definitions imply the target
  if (every_choice && !e.choices.empty())
    return eliminate_and_cover(ctx, e.initial,
                               z3::forall(bound, z3::implies(conjunction(ctx, e.definitions), e.target)), deadline,
                               max_cubes, stats);
  return eliminate_and_cover(ctx, e.initial, exists_over(bound, body), deadline, max_cubes, stats);
}

}  // namespace cbt
