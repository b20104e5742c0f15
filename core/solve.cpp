// The one entry point: budget, engine, minimizer, and the mapping of every way a solve can
// stop early onto Status. One Z3 context per thread (a Workspace), so concurrent solves share
// nothing.
#include <algorithm>
#include <cassert>

#include "core/core.hpp"
#include "core/encode/answer_circuit.hpp"
#include "core/encode/encoding.hpp"
#include "core/encode/execution.hpp"
#include "core/engines/circuit_sat.hpp"
#include "core/internal.hpp"
#include "core/model/assumption.hpp"
#include "core/semantics/outcome_form.hpp"
#include "core/semantics/tick.hpp"

namespace cbt {

std::string_view to_string(Engine e) { return e == Engine::qe ? "qe" : "allsat"; }
std::string_view to_string(Path p) {
  switch (p) {
    case Path::none: return "none";
    case Path::summaries: return "summaries";
    case Path::enumeration: return "enumeration";
    case Path::elimination: return "elimination";
    case Path::runs: return "runs";
  }
  return "none";
}
std::string_view to_string(Semantics s) {
  switch (s) {
    case Semantics::plans: return "plans";
    case Semantics::execution: return "execution";
    case Semantics::compare: return "compare";
  }
  return "plans";
}
std::string_view to_string(OutcomeMode o) {
  switch (o) {
    case OutcomeMode::nominal: return "nominal";
    case OutcomeMode::robust: return "robust";
    case OutcomeMode::possible: return "possible";
  }
  return "nominal";
}
std::optional<OutcomeMode> outcomes_from_string(std::string_view s) {
  if (s == "nominal") return OutcomeMode::nominal;
  if (s == "robust") return OutcomeMode::robust;
  if (s == "possible") return OutcomeMode::possible;
  return std::nullopt;
}
std::optional<Engine> engine_from_string(std::string_view s) {
  if (s == "allsat") return Engine::allsat;
  if (s == "qe") return Engine::qe;
  return std::nullopt;
}
std::optional<Semantics> semantics_from_string(std::string_view s) {
  if (s == "plans") return Semantics::plans;
  if (s == "execution") return Semantics::execution;
  if (s == "compare") return Semantics::compare;
  return std::nullopt;
}

Workspace::Workspace() = default;
Workspace::~Workspace() { discard(); }

z3::context& Workspace::context() {
  if (!ctx_) ctx_ = std::make_unique<z3::context>();
  return *ctx_;
}

Progress& Workspace::progress() { return progress_; }

z3::solver& Workspace::solver() {
  if (!solver_) solver_ = std::make_unique<z3::solver>(boolean_solver(context()));
  return *solver_;
}

void Workspace::discard() {
  solver_.reset();
  ctx_.reset();
  uses_ = 0;
  variables_ = 0;
}

void Workspace::used(std::uint64_t variables) {
  variables_ += variables;
  if (++uses_ >= kRenewAfter || variables_ >= kRenewVariables) discard();
}

Result solve(const Model& model, const Options& options) {
  Workspace workspace;
  return solve(model, options, workspace);
}

namespace {

// The model over only the conditions something reads (a pre, a condition node, the goal), with
// the writes of the others dropped, and the id in `model` of each one kept. A condition that
// nothing reads cannot constrain R (validate() has refused clashing posts in a parallel), but every
// one the solver sees multiplies what qe eliminates and what enumeration may split on.
struct ReadConditions {
  Model model;
  std::vector<CondId> id;
};
ReadConditions read_only(const Model& model) {
  constexpr CondId kUnread = ~CondId(0);
  std::vector<CondId> to(model.conditions.size(), kUnread);
  ReadConditions out;
  auto map = [&](Lit& l) {
    if (to[l.cond] == kUnread) {
      to[l.cond] = static_cast<CondId>(out.id.size());
      out.id.push_back(l.cond);
    }
    l.cond = to[l.cond];
  };
  out.model = model;
  for (Node& n : out.model.nodes)
    if (n.type == NodeType::condition) map(n.lit);
  for (Action& a : out.model.actions)
    for (Lit& l : a.pre) map(l);
  for (Lit& l : out.model.goal) map(l);
  for (CondId& c : out.model.failure_counter) {
    Lit l{c, true};
    map(l);
    c = l.cond;
  }
  for (Action& a : out.model.actions)
    for (std::vector<Lit>* writes : {&a.post, &a.post_fail}) {
      std::erase_if(*writes, [&](Lit l) { return to[l.cond] == kUnread; });
      for (Lit& l : *writes) l.cond = to[l.cond];
    }
  out.model.conditions.clear();
  for (CondId c : out.id) out.model.conditions.push_back(model.conditions[c]);
  return out;
}

// Cubes over the conditions of `read.model` as cubes over those of the model it was read from.
std::vector<Cube> in_model(std::vector<Cube> cubes, const ReadConditions& read) {
  for (Cube& c : cubes) {
    for (Lit& l : c) l.cond = read.id[l.cond];
    std::sort(c.begin(), c.end());
  }
  return cubes;
}

// R as cubes by a solver engine, on the conditions something reads; `every_choice`: qe's
// universal over the choices (eliminate_qe_execution()).
std::vector<Cube> solver_cubes(const Model& model, const Options& options, Workspace& workspace,
                               const Deadline& deadline, Stats& stats, bool every_choice) {
  const bool execution = options.semantics == Semantics::execution;
  const ReadConditions m = read_only(model);
  const std::uint64_t most = options.max_cubes;
  if (options.engine == Engine::qe)
    return in_model(execution
                        ? eliminate_qe_execution(workspace.context(), m.model, deadline, most, stats, every_choice)
                        : eliminate_qe(workspace.context(), m.model, deadline, most, stats),
                    m);
  return in_model(execution ? enumerate_allsat_execution(workspace.context(), m.model, deadline, most, stats)
                            : enumerate_allsat(workspace.solver(), m.model, deadline, most, stats),
                  m);
}

// R_exec by the walk and the enumeration in turns (summaries/summarize.cpp), from whichever completes first;
// the enumeration goes on where it stopped when the walk gives up or ends past max_cubes, and
// its TooLargeError (past max_cubes primes) ends both. The enumeration's terms live in a
// context of their own, made at its first turn and gone with it, so that no discard of the
// request's workspace can come between them; every turn runs under a Watchdog of that context.
std::vector<Cube> walked_or_enumerated(const Model& model, const Options& options, const Deadline& deadline,
                                       Stats& stats) {
  Workspace own;
  std::optional<ReadConditions> read;
  std::optional<ExecutionEnumeration> enumeration;
  const auto turn = [&](std::uint64_t steps) {
    Watchdog watchdog(own.context(), deadline);
    if (!enumeration) {
      read = read_only(model);
      enumeration.emplace(own.context(), read->model, deadline, options.max_cubes, stats);
    }
    return enumeration->run(steps);
  };
  const std::function<bool()> meanwhile = [&] { return turn(kTurnSteps); };
  take_path(stats, Path::summaries);
  if (std::optional<std::vector<Cube>> cubes =
          summarize(model, Semantics::execution, deadline, options.summary_limit, stats, meanwhile);
      cubes && cubes->size() <= options.max_cubes) {
    found_cubes(stats, cubes->size());
    return std::move(*cubes);
  }
  take_path(stats, Path::enumeration);
  if (!enumeration || !enumeration->complete()) turn(~std::uint64_t(0));
  return in_model(enumeration->take(), *read);
}

// R_exec from the runs themselves: each successful run's cube, the runs split where they read
// a condition (for_each_run()), for a tree whose runs the circuit and the summaries do not follow.
std::vector<Cube> run_cubes(const Model& model, const Deadline& deadline, Stats& stats) {
  take_path(stats, Path::runs);
  std::vector<Cube> cubes;
  for_each_run(
      model, {}, deadline,
      [&](TracedRun&& run) {
        if (!run.success) return true;
        if (cubes.size() == kMostRunCubes)
          throw TooLargeError("the tree's runs that succeed are more than " + std::to_string(kMostRunCubes) +
                              " (the limit of the runs path, which trees whose nodes return RUNNING take)");
        cubes.push_back(std::move(run.states));
        found_cubes(stats, cubes.size());
        return true;
      },
      false);
  return cubes;
}

// The states of both cubes, or nothing when they clash.
std::optional<Cube> both(const Cube& a, const Cube& b) {
  Cube out;
  std::merge(a.begin(), a.end(), b.begin(), b.end(), std::back_inserter(out));
  out.erase(std::unique(out.begin(), out.end()), out.end());
  for (std::size_t i = 1; i < out.size(); ++i)
    if (out[i].cond == out[i - 1].cond) return std::nullopt;
  return out;
}

// Robust R from F (cubes of the states from which some combination of outcomes fails) and
// nominal R: the complement of F, and in `fragile` nominal R & F. Both are minimized first.
std::vector<Cube> robust_of(std::vector<Cube> failing, std::vector<Cube> nominal, const Options& options,
                            const std::vector<Cube>& dont_care, const Deadline& deadline, Stats& stats,
                            std::vector<Cube>& fragile) {
  failing = minimize(std::move(failing), dont_care, deadline, stats);
  for (const Cube& n : minimize(std::move(nominal), dont_care, deadline, stats))
    for (const Cube& f : failing)
      if (std::optional<Cube> c = both(n, f)) {
        if (fragile.size() >= options.max_cubes) throw too_many_cubes(options.max_cubes);
        fragile.push_back(std::move(*c));
      }
  return complement(failing, deadline, options.max_cubes);
}

}  // namespace

// R under the robust or possible outcomes, from the runs of every combination of outcomes
// (for_each_run() choosing them): possible, the states of the runs that succeed; robust, the
// complement of those of the runs that do not, and in `fragile` the states of nominal R (the
// runs without a failure that succeed) that some failing run reaches.
std::vector<Cube> outcome_run_cubes(const Model& model, const Options& options, const std::vector<Cube>& dont_care,
                                    const Deadline& deadline, Stats& stats, std::vector<Cube>* fragile) {
  take_path(stats, Path::runs);
  const bool robust = options.outcomes == OutcomeMode::robust;
  std::vector<Cube> cubes, nominal;
  std::size_t runs = 0;
  for_each_run(
      model, {}, deadline,
      [&](TracedRun&& run) {
        if (++runs > kMostOutcomeRuns)
          throw TooLargeError("the tree's runs over the combinations of outcomes are more than " +
                              std::to_string(kMostOutcomeRuns) +
                              " (the limit of the runs path; max_failures lowers them)");
        stats.most_failures = std::max(stats.most_failures, run.failures);
        if (robust && run.success && run.failures == 0) nominal.push_back(run.states);
        if (run.success != robust) cubes.push_back(std::move(run.states));
        found_cubes(stats, cubes.size());
        return true;
      },
      false, outcome_choice(options));
  // The runs are many cubes each (one per combination): their primes, up to the don't-cares
  // as R's, are few; max_cubes bounds those, and the complement and intersection are of them.
  if (!robust) return minimize(std::move(cubes), dont_care, deadline, stats);
  return robust_of(std::move(cubes), std::move(nominal), options, dont_care, deadline, stats, *fragile);
}

namespace {

// R as cubes, by the engine the options name, of a tree whose runs are one tick each; a Z3
// context only when a solver is needed.
std::vector<Cube> one_tick_cubes(const Model& model, const Options& options, Workspace& workspace,
                                 const Deadline& deadline, Stats& stats, bool every_choice = false) {
  if (options.engine == Engine::allsat && options.summary_limit > 0) {
    if (options.semantics == Semantics::execution) return walked_or_enumerated(model, options, deadline, stats);
    take_path(stats, Path::summaries);
    if (auto cubes = summarize(model, options.semantics, deadline, options.summary_limit, stats, nullptr)) {
      found_cubes(stats, cubes->size());
      return std::move(*cubes);
    }
  }
  take_path(stats, options.engine == Engine::qe ? Path::elimination : Path::enumeration);
  std::vector<Cube> cubes;
  watched(workspace, deadline, [&](z3::context&) {
    cubes = solver_cubes(model, options, workspace, deadline, stats, every_choice);
    return stats.encoding_variables;
  });
  return cubes;
}

// R under the outcomes of `options` with the failures bounded by `bound` (none: unbounded), by
// the engines on the outcome form; `nominal` is nominal R's cubes, under robust.
std::vector<Cube> outcome_form_cubes(const Model& one_tick, std::optional<std::uint32_t> bound, const Options& options,
                                     Workspace& workspace, const Deadline& deadline, Stats& stats,
                                     const std::vector<Cube>& dont_care, std::vector<Cube> nominal,
                                     std::vector<Cube>& fragile) {
  const bool possible = options.outcomes == OutcomeMode::possible, by_qe = options.engine == Engine::qe;
  const OutcomeForm form = outcome_form(one_tick, bound, !possible && !by_qe);
  std::vector<Cube> cubes =
      at_no_failures(one_tick_cubes(form.model, options, workspace, deadline, stats, by_qe && !possible), form);
  if (possible) return cubes;
  if (by_qe)  // robust R itself: F is its complement
    cubes = complement(minimize(std::move(cubes), dont_care, deadline, stats), deadline, options.max_cubes);
  return robust_of(std::move(cubes), std::move(nominal), options, dont_care, deadline, stats, fragile);
}

// R under the robust or possible outcomes of a tree whose runs are one tick each, by the
// engines of the nominal answer on its outcome forms (core/semantics/outcome_form.hpp):
// possible, the form's R; robust, by qe its universal over the choices, else the complement
// of F, the failing form's R, and `fragile` nominal R & F. A bound of 0 is the nominal answer,
// and one of at least the may_fail ticks none: stats.most_failures says which bound was used.
std::vector<Cube> outcome_one_tick_cubes(const Model& one_tick, const Options& options, Workspace& workspace,
                                         const Deadline& deadline, Stats& stats, const std::vector<Cube>& dont_care,
                                         std::vector<Cube>& fragile) {
  const auto [most, bound] = failure_bound(one_tick, options.max_failures);
  stats.most_failures = most;
  if (most == 0) return one_tick_cubes(one_tick, options, workspace, deadline, stats);
  const bool possible = options.outcomes == OutcomeMode::possible;
  // robust: nominal R first, so that the stats' path is the form's
  std::vector<Cube> nominal =
      possible ? std::vector<Cube>{} : one_tick_cubes(one_tick, options, workspace, deadline, stats);
  if (!possible && nominal.empty()) return {};  // robust R lies within nominal R
  if (bound) {
    // The unbounded answer, without the counter, lies within robust R for k (and holds possible
    // R for k): where it is nominal R (where it is false) the bounded one is too.
    std::vector<Cube> unbounded_fragile;
    const std::vector<Cube> unbounded = outcome_form_cubes(one_tick, std::nullopt, options, workspace, deadline, stats,
                                                           dont_care, nominal, unbounded_fragile);
    if (possible ? unbounded.empty()
                 : inside_allowed(nominal, unbounded, dont_care, one_tick.conditions.size(), deadline))
      return possible ? unbounded : nominal;
  }
  return outcome_form_cubes(one_tick, bound, options, workspace, deadline, stats, dont_care, std::move(nominal),
                            fragile);
}

// R as cubes: by the runs where they are not one tick each, else by one_tick_cubes(), on the
// one-tick form where the model has one.
std::vector<Cube> find_cubes(const Model& model, const Options& options, Workspace& workspace, const Deadline& deadline,
                             Stats& stats, const std::vector<Cube>& dont_care, std::vector<Cube>* fragile) {
  if (options.semantics != Semantics::execution) return one_tick_cubes(model, options, workspace, deadline, stats);
  const bool outcomes = options.outcomes != OutcomeMode::nominal;
  std::optional<Model> form;
  if (one_tick_exact(model) && (!has_one_tick_form(model) || (form = one_tick_form(model)))) {
    const Model& one_tick = form ? *form : model;
    return outcomes ? outcome_one_tick_cubes(one_tick, options, workspace, deadline, stats, dont_care, *fragile)
                    : one_tick_cubes(one_tick, options, workspace, deadline, stats);
  }
  return outcomes ? outcome_run_cubes(model, options, dont_care, deadline, stats, fragile)
                  : run_cubes(model, deadline, stats);
}

}  // namespace

// The answer whose cubes are `cubes`, up to the don't-cares: prime, irredundant, factored.
Requirements requirements_of(std::vector<Cube> cubes, const std::vector<Cube>& dont_care, const Deadline& deadline,
                             Stats& stats) {
  Requirements r;
  r.dnf = minimize(std::move(cubes), dont_care, deadline, stats);
  r.formula = factor(r.dnf, deadline);
  r.satisfiable = !r.dnf.empty();
  r.valid = r.dnf.size() == 1 && r.dnf[0].empty();
  return r;
}

namespace {

// R as its circuit (Requirements::circuit), for an answer whose DNF passes max_cubes: under
// the execution semantics and the nominal outcomes, of a tree whose runs are one tick (the
// circuit of its one-tick form); none for the others, which stay too large.
std::optional<Requirements> circuit_requirements(const Model& model, const Options& options,
                                                 const std::vector<Cube>& dont_care, Workspace& workspace,
                                                 const Deadline& deadline) {
  if (options.semantics != Semantics::execution || options.outcomes != OutcomeMode::nominal || !one_tick_exact(model))
    return std::nullopt;
  const std::optional<Model> form = has_one_tick_form(model) ? one_tick_form(model) : model;
  if (!form) return std::nullopt;
  Requirements r;
  watched(workspace, deadline, [&](z3::context& ctx) {
    const ExecutionEncoding e = encode_execution(ctx, *form);
    const CircuitGates gates(e);
    if (gates.choices.empty()) r.circuit = answer_circuit(gates);
    return form->conditions.size() + e.defined.size();
  });
  if (!r.circuit) return std::nullopt;
  CircuitSat sat(gates_of(*r.circuit, model.conditions.size()));
  for (const Cube& d : dont_care) sat.rule_out(d);
  r.satisfiable = sat.solve({sat.target()}, deadline);
  r.valid = !sat.solve({-sat.target()}, deadline);
  return r;
}

// The invariants of core/model/model.hpp: node 0 is the root, children come after their parent
// (pre-order ids), every id is in range.
[[maybe_unused]] bool well_formed(const Model& m) {
  if (m.nodes.empty()) return false;
  for (std::size_t id = 0; id < m.nodes.size(); ++id) {
    const Node& n = m.nodes[id];
    if (n.type == NodeType::action && n.action >= m.actions.size()) return false;
    if (n.type == NodeType::condition && n.lit.cond >= m.conditions.size()) return false;
    for (NodeId c : n.children)
      if (c <= id || c >= m.nodes.size()) return false;
  }
  return true;
}

}  // namespace

void watched(Workspace& workspace, const Deadline& deadline, const std::function<std::uint64_t(z3::context&)>& work) {
  z3::context& ctx = workspace.context();
  Watchdog watchdog(ctx, deadline);
  std::uint64_t variables = 0;
  try {
    variables = work(ctx);
  } catch (...) {
    watchdog.stop();
    workspace.discard();
    throw;
  }
  watchdog.stop();
  if (watchdog.fired())
    workspace.discard();
  else
    workspace.used(variables);
}

Status guarded(const std::function<Status()>& work, const Deadline& deadline, std::uint64_t budget_ms,
               std::string& message) {
  try {
    return work();
  } catch (const TimeoutError&) {
  } catch (const TooLargeError& e) {
    message = e.what();
    return Status::too_large;
  } catch (const z3::exception& e) {
    if (!deadline.expired()) throw std::runtime_error(std::string("Z3: ") + e.msg());
  }
  message = budget_message(budget_ms);
  return Status::timeout;
}

Result solve(const Model& model, const Options& options, Workspace& workspace) {
  assert(well_formed(model) && validate(model, options.semantics).empty() && options.semantics != Semantics::compare);
  Result res;
  Deadline deadline{std::chrono::milliseconds(options.timeout_ms)};
  workspace.progress().reset();
  res.stats.progress = &workspace.progress();
  res.horizon = horizon_of(model, options.semantics);
  res.status = guarded(
      [&] {
        const std::vector<Cube> dont_care = ruled_out(model);
        if (!allowed_within(dont_care, {}, deadline)) {
          res.message = kUnsatisfiableAssumption;
          return Status::unsatisfiable_assumption;
        }
        std::vector<Cube> fragile, cubes;
        try {
          cubes = find_cubes(model, options, workspace, deadline, res.stats, dont_care, &fragile);
          if (cubes.size() > options.max_cubes) throw too_many_cubes(options.max_cubes);
        } catch (const TooManyCubesError&) {
          std::optional<Requirements> r = circuit_requirements(model, options, dont_care, workspace, deadline);
          if (!r) throw;
          res.requirements = std::move(*r);
          return Status::solved;
        }
        res.stats.cubes_found = cubes.size();
        res.requirements = requirements_of(std::move(cubes), dont_care, deadline, res.stats);
        res.stats.cubes_final = res.requirements.dnf.size();
        if (options.outcomes == OutcomeMode::robust)
          res.fragile = requirements_of(std::move(fragile), dont_care, deadline, res.stats);
        return Status::solved;
      },
      deadline, options.timeout_ms, res.message);
  if (res.status != Status::solved) {
    res.requirements = {};
    res.fragile.reset();
  }
  res.stats.time_ms = deadline.elapsed_ms();
  res.stats.progress = nullptr;
  return res;
}

SmtlibResult encode_smtlib(const Model& model, std::uint64_t timeout_ms, std::size_t max_bytes, Semantics semantics) {
  const bool execution = semantics == Semantics::execution;
  if (execution && !one_tick_exact(model))
    return {Status::too_large,
            {},
            "the execution circuit follows one tick without RUNNING; this tree has a node that returns RUNNING "
            "under a node that ticks it again or goes on without it, or a node with memory ticked twice "
            "(POST /requirements answers it from its runs)",
            true};
  // The circuit is of the one-tick form where there is one: the size limit is the form's.
  const bool rewritten = execution && has_one_tick_form(model);
  const std::optional<Model> form = rewritten ? one_tick_form(model) : std::nullopt;
  if (rewritten && !form)
    return {Status::too_large,
            {},
            "the one-tick form of the tree's recoveries would have more than " + std::to_string(kMostOneTickNodes) +
                " nodes"};
  const Model& encoded = form ? *form : model;
  if (const std::uint64_t size = execution ? execution_size_estimate(encoded) : paper_size_estimate(model);
      size > kMaxEncodeSize)
    return {Status::too_large,
            {},
            std::string(execution ? "the execution circuit" : "the paper form") + " would have about " +
                std::to_string(size) + " terms; an encoding is written for at most " + std::to_string(kMaxEncodeSize) +
                " (about 12 MiB of SMT-LIB2)"};
  Deadline deadline{std::chrono::milliseconds(timeout_ms)};
  try {
    z3::context ctx;
    if (execution) {
      ExecutionEncoding e = encode_execution(ctx, encoded);
      deadline.throw_if_expired();
      return {Status::solved, to_smtlib(e, deadline, max_bytes), {}};
    }
    Encoding e = encode_paper(ctx, model, true);
    deadline.throw_if_expired();
    return {Status::solved, to_smtlib(e, deadline, max_bytes), {}};
  } catch (const TimeoutError&) {
    return {Status::timeout, {}, {}};
  } catch (const TooLargeError& e) {
    return {Status::too_large, {}, e.what()};
  }
}

}  // namespace cbt
