// summarize(): R without a solver, for either semantics: the summaries bottom-up
// (plans_summary.cpp, execution_summary.cpp), then the backward walk above the nodes whose summary
// grew too large (plans_walk.cpp, execution_walk.cpp). Under the execution semantics the walk
// calls `meanwhile` between turns of work (the enumeration's turn) and gives up once it answers.
#include <algorithm>
#include <cassert>

#include "core/encode/execution.hpp"
#include "core/internal.hpp"
#include "core/summaries/execution_summary.hpp"
#include "core/summaries/liveness.hpp"

namespace cbt {
namespace {

std::size_t check_cost_words(const Model& model) {
  const std::uint64_t terms = std::min<std::uint64_t>(execution_size_estimate(model), std::uint64_t(1) << 40);
  return static_cast<std::size_t>(kCheckSetupWords + kCheckWordsPerTerm * terms);
}

}  // namespace

std::optional<std::vector<Cube>> summarize(const Model& model, Semantics semantics, const Deadline& deadline,
                                           std::size_t limit, Stats& stats, const std::function<bool()>& meanwhile) {
  assert(semantics != Semantics::execution || (one_tick_exact(model) && !has_one_tick_form(model)));
  const SummaryVariables vars(model);
  const std::size_t w = vars.words();
  if (model.nodes.size() * w > kMaxLivenessWords) return std::nullopt;
  PairSet goal(w);
  std::vector<Word> g(4 * w, 0);
  if (!vars.set(g.data(), 0, model.goal)) return std::vector<Cube>{};
  goal.insert(g.data());
  const std::vector<Word> live = live_out(model, vars, semantics);
  PairAlgebra algebra(w, deadline, stats);
  algebra.set_limit(std::min(limit, semantics == Semantics::execution ? kExecutionNodeLimit : kNodeLimit));
  std::optional<PairSet> root;
  if (semantics == Semantics::execution) {
    std::optional<std::vector<std::optional<Outcomes>>> summary = summarize_ticks(model, vars, live, algebra);
    if (!summary) return std::nullopt;
    algebra.set_limit(std::min(limit, kExecutionWalkLimit));
    struct AnsweredMeanwhile {};
    const std::size_t between_turns = check_cost_words(model);
    std::function<void()> turn;
    turn = [&] {
      if (meanwhile()) throw AnsweredMeanwhile{};
      algebra.after_work(between_turns, turn);
    };
    if (meanwhile) algebra.after_work(between_turns, turn);
    try {
      root = tick_requirements(model, *summary, algebra, std::move(goal));
    } catch (const AnsweredMeanwhile&) {
      return std::nullopt;
    }
  } else {
    std::optional<Summaries> summary = summarize_nodes(model, vars, live, algebra);
    if (!summary) return std::nullopt;
    algebra.set_limit(limit);
    root = plan_requirements(model, *summary, algebra, std::move(goal));
  }
  if (!root) return std::nullopt;
  std::vector<Cube> cubes;
  for (std::size_t i = 0; i < root->rows(); ++i)
    if (root->alive(i)) cubes.push_back(vars.cube_of(root->row(i)));
  return cubes;
}

}  // namespace cbt
