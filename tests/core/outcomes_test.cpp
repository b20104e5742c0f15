// The robust and possible outcomes (Action::may_fail, Options::outcomes) against the brute force
// of tests/support.hpp (every initial state under every combination of outcomes), and the
// relations between the three answers.
#include <random>

#include "core/explain/failure_profile.hpp"
#include "core/model/assumption.hpp"
#include "tests/exactness.hpp"
#include "tests/run_support.hpp"

namespace cbt::test {
namespace {

// The i-th of the random trees with may_fail actions: decorators, parallels with thresholds,
// if_then_else, Nav2's nodes, goals; every fifth with an assumption of one clause. Under
// BehaviorTree.CPP 3, so that most are one tick (the brute force's reach).
Model fallible_tree(std::uint32_t i) {
  bench::RandomParams p;
  p.conditions = 1 + i % 7;
  p.actions = 1 + i % 5;
  p.nodes = 1 + (7 * i) % 16;
  p.max_children = 3;
  p.parallel_share = 0.2;
  p.decorator_share = 0.25;
  p.btcpp_share = i % 3 == 0 ? 0.2 : 0;
  p.nav2_share = i % 4 == 1 ? 0.2 : 0;
  p.may_fail_share = 0.5;
  Model m = bench::random_tree(20261224 + i, p);
  m.btcpp_version = 3;
  if (i % 5 == 4 && m.conditions.size() >= 2)
    m.assume = {{{0, i % 2 == 0}, {static_cast<CondId>(m.conditions.size() - 1), true}}};
  return m;
}

// The execution semantics under `mode` with at most k failures.
Options outcome_options(OutcomeMode mode, std::optional<std::uint32_t> k) {
  Options o;
  o.semantics = Semantics::execution;
  o.outcomes = mode;
  o.max_failures = k;
  return o;
}

std::string bound_text(std::optional<std::uint32_t> k) { return k ? std::to_string(*k) : "unbounded"; }

// R of the request's model under `mode` and at most k failures, as a formula.
std::string formula_under(const api::Request& req, OutcomeMode mode, std::optional<std::uint32_t> k) {
  Options o = req.options;
  o.outcomes = mode;
  o.max_failures = k;
  const Result res = solve(req.model, o);
  EXPECT_EQ(res.status, Status::solved) << res.message;
  return api::render_formula(res.requirements.formula, req.model);
}

// The outcomes a run's trace took, as the brute force consumes them: each tick of a may_fail
// action whose pre held, while fewer than `most` had failed.
std::vector<bool> schedule_of(const Model& m, const TracedRun& run, std::uint32_t most) {
  std::vector<bool> out;
  std::uint32_t failed = 0;
  for (const TickStep& step : run.trace) {
    const Node& n = m.nodes[step.node];
    if (n.type != NodeType::action || !m.actions[n.action].may_fail || step.status == TickStatus::running) continue;
    if (!step.success() && !step.chosen_failure) continue;  // its pre did not hold: no outcome
    if (failed >= most) continue;
    out.push_back(step.chosen_failure);
    failed += step.chosen_failure ? 1 : 0;
  }
  return out;
}

// Robust's fragile states are nominal R less R, exactly (primes, irredundant, up to the
// assumption); each cube's schedule fails, by the brute force, from every allowed state of the
// run's states, which lie in the cube.
void expect_fragile(const Model& m, const Options& o, const Result& res, const std::vector<bool>& nominal,
                    const std::vector<bool>& robust, const std::vector<bool>& allowed, const std::string& what) {
  ASSERT_TRUE(res.fragile) << what;
  std::vector<bool> truth(robust.size());
  for (std::size_t s = 0; s < truth.size(); ++s) truth[s] = nominal[s] && !robust[s];
  Result fragile;
  fragile.requirements = *res.fragile;
  expect_exact(m, fragile, truth, what + " fragile", &allowed);
  const Deadline deadline{kTestBudget};
  const FailureSchedules schedules = failure_schedules(m, res.fragile->dnf, o, 1'000, deadline);
  ASSERT_EQ(schedules.runs.size(), res.fragile->dnf.size()) << what;
  const std::uint32_t most = o.max_failures.value_or(~std::uint32_t(0));
  for (std::size_t i = 0; i < schedules.runs.size(); ++i) {
    const TracedRun& run = schedules.runs[i];
    EXPECT_FALSE(run.success) << what << " schedule " << i;
    EXPECT_GT(run.failures, 0u) << what << " schedule " << i;
    EXPECT_TRUE(
        std::includes(run.states.begin(), run.states.end(), res.fragile->dnf[i].begin(), res.fragile->dnf[i].end()))
        << what << " schedule " << i;
    int replayed = 0;
    for (std::uint64_t s = 0; s < truth.size(); ++s) {
      if (!allowed[s] || !in(run.states, s)) continue;
      BruteOutcomes outcomes{schedule_of(m, run, most), most};
      std::uint64_t end = s;
      bool ok = tick_brute(m, 0, end, nullptr, &outcomes);
      for (Lit l : m.goal) ok = ok && bool((end >> l.cond) & 1) == l.positive;
      EXPECT_FALSE(outcomes.ran_out) << what << " schedule " << i << " state " << s;
      EXPECT_FALSE(ok) << what << " schedule " << i << " state " << s;
      ++replayed;
    }
    EXPECT_GT(replayed, 0) << what << " schedule " << i;
  }
}

// The ways to R under outcomes held against the brute force: solve() as it goes (the summaries,
// the enumeration where they give up), the enumeration alone, qe (its universal over the
// choices under robust), and the runs path, which solve() takes only for trees that are not one
// tick each (called directly here).
enum class Way { solve, enumeration, qe, runs };
constexpr Way kWays[] = {Way::solve, Way::enumeration, Way::qe, Way::runs};
constexpr const char* kWayNames[] = {"solve", "enumeration", "qe", "runs"};

Result outcomes_by(const Model& m, const Options& o, Way way) {
  if (way != Way::runs) {
    Options by = o;
    if (way == Way::enumeration) by.summary_limit = 0;
    if (way == Way::qe) by.engine = Engine::qe;
    return solve(m, by);
  }
  Result res;
  const Deadline deadline{kTestBudget};
  const std::vector<Cube> dont_care = ruled_out(m);
  std::vector<Cube> fragile;
  res.requirements = requirements_of(outcome_run_cubes(m, o, dont_care, deadline, res.stats, &fragile), dont_care,
                                     deadline, res.stats);
  if (o.outcomes == OutcomeMode::robust)
    res.fragile = requirements_of(std::move(fragile), dont_care, deadline, res.stats);
  res.status = Status::solved;
  return res;
}

// The path a way must have taken.
bool took(Way way, Path path) {
  switch (way) {
    case Way::solve: return path == Path::summaries || path == Path::enumeration;
    case Way::enumeration: return path == Path::enumeration;
    case Way::qe: return path == Path::elimination;
    case Way::runs: return path == Path::runs;
  }
  return false;
}

TEST(Outcomes, RobustAndPossibleEqualTheBruteForceOnRandomTrees) {
  const std::optional<std::uint32_t> bounds[] = {0u, 1u, 2u, 3u, std::nullopt};
  int compared = 0, fragile = 0;
  for (std::uint32_t i = 0; i < 300; ++i) {
    const Model m = fallible_tree(i);
    ASSERT_TRUE(validate(m, Semantics::execution).empty()) << "tree " << i;
    if (!one_tick_exact(m)) continue;
    const std::vector<bool> allowed = allowed_states(m);
    const std::vector<bool> nominal = simulate_ticks(m);
    for (OutcomeMode mode : {OutcomeMode::robust, OutcomeMode::possible})
      for (std::optional<std::uint32_t> k : bounds) {
        Options o;
        o.semantics = Semantics::execution;
        o.timeout_ms = kTestBudget.count();
        o.outcomes = mode;
        o.max_failures = k;
        const std::vector<bool> truth = simulate_outcomes(m, mode, k.value_or(~std::uint32_t(0)));
        for (Way way : kWays) {
          if (way == Way::qe && i % 3 != 0) continue;  // the slowest by far: a third of the trees
          const Result res = outcomes_by(m, o, way);
          const std::string what = "tree " + std::to_string(i) + " " + std::string(to_string(mode)) + " k " +
                                   bound_text(k) + " " + kWayNames[static_cast<int>(way)];
          expect_exact(m, res, truth, what, &allowed);
          if (::testing::Test::HasFatalFailure()) return;
          EXPECT_TRUE(took(way, res.stats.path)) << what << ": " << to_string(res.stats.path);
          if (mode == OutcomeMode::robust) expect_fragile(m, o, res, nominal, truth, allowed, what);
          if (k) {
            EXPECT_LE(res.stats.most_failures, *k) << what;
          }
        }
        const std::string what =
            "tree " + std::to_string(i) + " " + std::string(to_string(mode)) + " k " + bound_text(k);
        for (std::uint64_t s = 0; s < truth.size(); ++s) {
          // robust <= nominal <= possible, and with k = 0 both are nominal
          if (mode == OutcomeMode::robust) {
            EXPECT_TRUE(!truth[s] || nominal[s]) << what << " state " << s;
            fragile += nominal[s] && !truth[s] ? 1 : 0;
          } else {
            EXPECT_TRUE(!nominal[s] || truth[s]) << what << " state " << s;
          }
          if (k == 0u) {
            EXPECT_EQ(truth[s], nominal[s]) << what << " state " << s;
          }
        }
        ++compared;
      }
  }
  EXPECT_GT(compared, 2'000);
  EXPECT_GT(fragile, 1'000);  // failures must matter on many trees, or the test tests little
}

// Whether the run's combination of outcomes, replayed by the brute force from state s, succeeds.
bool replays_to_success(const Model& m, const TracedRun& run, std::uint64_t s, std::uint32_t most,
                        const std::string& what) {
  BruteOutcomes outcomes{schedule_of(m, run, most), most};
  bool ok = tick_brute(m, 0, s, nullptr, &outcomes);
  for (Lit l : m.goal) ok = ok && bool((s >> l.cond) & 1) == l.positive;
  EXPECT_FALSE(outcomes.ran_out) << what;
  return ok;
}

// The check of a state under robust and possible outcomes: holds as membership in R says; a
// robust counterexample's run fails under its combination, a possible state's runs succeed
// under theirs and cover its allowed completions; all replayed by the brute force.
TEST(Outcomes, ChecksOfAStateAgreeWithTheBruteForce) {
  std::mt19937 rng(35);
  const Deadline deadline{kTestBudget};
  int failing = 0, covering = 0;
  for (std::uint32_t i = 0; i < 300; ++i) {
    const Model m = fallible_tree(i);
    if (!one_tick_exact(m)) continue;
    const std::vector<bool> allowed = allowed_states(m);
    for (OutcomeMode mode : {OutcomeMode::robust, OutcomeMode::possible}) {
      const Options o = outcome_options(mode, i % 3 == 1 ? std::optional<std::uint32_t>(1) : std::nullopt);
      const std::uint32_t most = o.max_failures.value_or(~std::uint32_t(0));
      const std::vector<bool> truth = simulate_outcomes(m, mode, most);
      const Result res = solve(m, o);
      ASSERT_EQ(res.status, Status::solved) << res.message;
      for (int k = 0; k < 3; ++k) {  // three random states of the tree
        Cube state;
        for (CondId c = 0; c < m.conditions.size(); ++c)
          if (rng() % 2 == 0) state.push_back({c, rng() % 2 == 0});
        const std::string what = "tree " + std::to_string(i) + " " + std::string(to_string(mode));
        const StateCheck check = check_state(m, state, res.requirements.dnf, 1'000, deadline, o);
        bool every = true, any_allowed = false;
        for (std::uint64_t s = 0; s < truth.size(); ++s)
          if (allowed[s] && in(state, s)) {
            any_allowed = true;
            every = every && truth[s];
          }
        ASSERT_EQ(check.ruled_out, !any_allowed) << what;
        if (check.ruled_out) continue;
        ASSERT_EQ(check.holds, every) << what;
        if (!check.holds) {
          std::uint64_t ce = 0;
          for (CondId c = 0; c < m.conditions.size(); ++c) ce |= std::uint64_t(check.counterexample[c]) << c;
          EXPECT_TRUE(allowed[ce] && in(state, ce) && !truth[ce]) << what;
          ASSERT_TRUE(check.failing_run) << what;
          EXPECT_FALSE(check.failing_run->success) << what;
          EXPECT_FALSE(replays_to_success(m, *check.failing_run, ce, most, what)) << what;
          failing += check.failing_run->failures > 0 ? 1 : 0;
          continue;
        }
        std::vector<bool> covered(truth.size(), false);
        for (const TracedRun& run : check.runs) {
          EXPECT_TRUE(run.success) << what;
          if (mode == OutcomeMode::robust) {
            EXPECT_EQ(run.failures, 0u) << what;
          }
          for (std::uint64_t s = 0; s < truth.size(); ++s)
            if (allowed[s] && in(run.states, s)) {
              EXPECT_TRUE(in(state, s)) << what;
              EXPECT_TRUE(replays_to_success(m, run, s, most, what)) << what << " state " << s;
              covered[s] = true;
            }
        }
        if (check.more_runs) continue;
        for (std::uint64_t s = 0; s < truth.size(); ++s)
          if (allowed[s] && in(state, s)) {
            EXPECT_TRUE(covered[s]) << what << " state " << s;
          }
        covering += mode == OutcomeMode::possible && std::any_of(check.runs.begin(), check.runs.end(),
                                                                 [](const TracedRun& r) { return r.failures > 0; });
      }
    }
  }
  EXPECT_GT(failing, 20);  // robust counterexamples broken by a failure
  EXPECT_GT(covering, 5);  // possible states served by a run with a failure
}

// The door: Unlock may fail (jammed), with one retry, then Open needs !Locked. Nominal:
// !Locked, or Locked & HasKey (Unlock succeeds). Robust with k = 1: the first Unlock may fail,
// the retry succeeds: still !Locked | HasKey; with k = 2 both tries may fail: only !Locked.
// Possible: as nominal (failure only loses here).
TEST(Outcomes, TheDoorThatJamsOnce) {
  const std::string doc = R"({"conditions": ["Locked", "HasKey"],
    "actions": {"Unlock": {"pre": ["HasKey"], "post": ["!Locked"], "may_fail": true},
                "Open": {"pre": ["!Locked"], "post": []}},
    "tree": {"type": "sequence", "children": [
      {"type": "fallback", "children": [
        {"type": "condition", "condition": "!Locked"},
        {"type": "retry", "count": 2, "child": {"type": "action", "action": "Unlock"}}]},
      {"type": "action", "action": "Open"}]},
    "options": {"semantics": "execution"}})";
  const api::Request req = parse_ok(doc);
  auto formula = [&](OutcomeMode mode, std::optional<std::uint32_t> k) { return formula_under(req, mode, k); };
  EXPECT_EQ(formula(OutcomeMode::nominal, std::nullopt), "!Locked | HasKey");
  EXPECT_EQ(formula(OutcomeMode::robust, 1), "!Locked | HasKey");
  EXPECT_EQ(formula(OutcomeMode::robust, 2), "!Locked");
  EXPECT_EQ(formula(OutcomeMode::robust, std::nullopt), "!Locked");
  EXPECT_EQ(formula(OutcomeMode::possible, std::nullopt), "!Locked | HasKey");
}

// examples/exec_outcomes_nav2.json, a navigator in the style of Nav2's: a RecoveryNode (one
// retry, BackUp: !Blocked) around a PipelineSequence of the planner (ComputePathToPose, may
// fail, in a RecoveryNode with ClearGlobalCostmap) and the controller (FollowPath: needs
// HavePath & !Blocked, may fail with post_fail Blocked, in a RecoveryNode with
// ClearLocalCostmap, which unblocks nothing). Worked by hand:
// - k = 0: the planner always ends with MapClear & HavePath; FollowPath succeeds iff !Blocked,
//   and from Blocked the navigation fails, BackUp unblocks, the second navigation succeeds:
//   R = true.
// - k = 1: a planner failure is recovered by its own RecoveryNode; a FollowPath failure in the
//   first navigation (from !Blocked) blocks, its retry fails, BackUp unblocks, the second
//   navigation has no failure left: success. From Blocked the first navigation fails anyway
//   and the one failure may strike FollowPath in the second, with no retry left: R = !Blocked,
//   fragile = Blocked.
// - k = 2: FollowPath fails in both navigations: R = false, fragile = true.
// Possible is nominal's true whatever k.
TEST(Outcomes, TheNavigatorSurvivesOneFailureUnlessBlocked) {
  const api::Request req = parse_ok(slurp(std::string(CBTREQ_SOURCE_DIR) + "/examples/exec_outcomes_nav2.json"));
  auto formula = [&](OutcomeMode mode, std::optional<std::uint32_t> k) { return formula_under(req, mode, k); };
  EXPECT_EQ(formula(OutcomeMode::nominal, std::nullopt), "true");
  EXPECT_EQ(formula(OutcomeMode::robust, 0), "true");
  EXPECT_EQ(formula(OutcomeMode::robust, 1), "!Blocked");
  EXPECT_EQ(formula(OutcomeMode::robust, 2), "false");
  EXPECT_EQ(formula(OutcomeMode::robust, std::nullopt), "false");
  for (std::optional<std::uint32_t> k : {std::optional<std::uint32_t>(1), std::optional<std::uint32_t>(2)})
    EXPECT_EQ(formula(OutcomeMode::possible, k), "true");
  Options o = req.options;
  o.max_failures = 1;
  const Result res = solve(req.model, o);
  ASSERT_TRUE(res.fragile);
  EXPECT_EQ(api::render_formula(res.fragile->formula, req.model), "Blocked");
}

// Witnesses under the outcomes. Robust: each cube's runs without a failure partition it as
// nominal witnesses do, then one run with a failure follows, which succeeds (replayed by the
// brute force) whenever a may_fail action's tick with its pre true occurs in those runs (that
// tick failing is a combination, and every combination succeeds from R). Possible: each run
// succeeds under its combination, and the runs cover the cube's allowed states.
TEST(Outcomes, WitnessesShowARecoveryUnderRobustAndCoverUnderPossible) {
  const Deadline deadline{kTestBudget};
  int recoveries = 0, covered_cubes = 0;
  for (std::uint32_t i = 0; i < 300; ++i) {
    const Model m = fallible_tree(i);
    if (!one_tick_exact(m)) continue;
    const std::vector<bool> allowed = allowed_states(m);
    for (OutcomeMode mode : {OutcomeMode::robust, OutcomeMode::possible}) {
      const Options o = outcome_options(mode, i % 2 ? std::optional<std::uint32_t>(1) : std::nullopt);
      const std::uint32_t most = o.max_failures.value_or(~std::uint32_t(0));
      const Result res = solve(m, o);
      ASSERT_EQ(res.status, Status::solved) << res.message;
      const Witnesses w = witnesses(m, res.requirements.dnf, 10'000, deadline, o);
      ASSERT_EQ(w.cubes_left_out, 0u) << "tree " << i;
      for (std::size_t c = 0; c < w.runs.size(); ++c) {
        const std::string what =
            "tree " + std::to_string(i) + " " + std::string(to_string(mode)) + " cube " + std::to_string(c);
        const Cube& cube = res.requirements.dnf[c];
        std::vector<bool> covered(allowed.size(), false);
        bool may_recover = false;
        for (const TracedRun& run : w.runs[c]) {
          EXPECT_TRUE(run.success) << what;
          EXPECT_TRUE(std::includes(run.states.begin(), run.states.end(), cube.begin(), cube.end())) << what;
          for (std::uint64_t st = 0; st < allowed.size(); ++st)
            if (allowed[st] && in(run.states, st)) {
              EXPECT_TRUE(replays_to_success(m, run, st, most, what)) << what << " state " << st;
              covered[st] = true;
            }
          if (run.failures > 0) continue;
          for (const TickStep& step : run.trace) {
            const Node& n = m.nodes[step.node];
            may_recover = may_recover ||
                          (most > 0 && n.type == NodeType::action && m.actions[n.action].may_fail && step.success());
          }
        }
        for (std::uint64_t st = 0; st < allowed.size(); ++st)
          EXPECT_TRUE(!allowed[st] || !in(cube, st) || covered[st]) << what << " state " << st;
        ++covered_cubes;
        if (mode != OutcomeMode::robust) continue;
        const auto with_failure =
            std::count_if(w.runs[c].begin(), w.runs[c].end(), [](const TracedRun& r) { return r.failures > 0; });
        EXPECT_EQ(with_failure, may_recover ? 1 : 0) << what;
        EXPECT_TRUE(w.runs[c].back().failures > 0 || !may_recover) << what;  // after the nominal runs
        recoveries += static_cast<int>(with_failure);
      }
    }
  }
  EXPECT_GT(recoveries, 25);
  EXPECT_GT(covered_cubes, 350);
}

// The failure profile: each step's count of allowed states in robust R is the brute force's for
// that k, the profile stops at the first k whose R is the unbounded one (or after 8), and the
// shares of states of random cube sets are exact.
TEST(Outcomes, TheFailureProfileCountsTheBruteForcesRobustStates) {
  int steps = 0, longer = 0;
  for (std::uint32_t i = 0; i < 300; ++i) {
    const Model m = fallible_tree(i);
    if (!one_tick_exact(m)) continue;
    const std::vector<bool> allowed = allowed_states(m);
    const auto count = [&](const std::vector<bool>& r) {
      double n = 0;
      for (std::size_t s = 0; s < r.size(); ++s) n += allowed[s] && r[s] ? 1 : 0;
      return n;
    };
    const double all = count(std::vector<bool>(allowed.size(), true));
    Options o;
    o.semantics = Semantics::execution;
    o.timeout_ms = kTestBudget.count();
    Workspace workspace;
    const FailureProfile p = failure_profile(m, o, workspace);
    ASSERT_EQ(p.status, Status::solved) << "tree " << i << ": " << p.message;
    const std::vector<bool> unbounded = simulate_outcomes(m, OutcomeMode::robust);
    EXPECT_EQ(p.unbounded.states, count(unbounded)) << "tree " << i;
    ASSERT_FALSE(p.steps.empty());
    for (std::size_t k = 0; k < p.steps.size(); ++k) {
      const std::vector<bool> truth = simulate_outcomes(m, OutcomeMode::robust, static_cast<std::uint32_t>(k));
      const std::string what = "tree " + std::to_string(i) + " k " + std::to_string(k);
      EXPECT_EQ(p.steps[k].max_failures, k) << what;
      EXPECT_EQ(p.steps[k].states, count(truth)) << what;
      EXPECT_DOUBLE_EQ(p.steps[k].fraction, all > 0 ? count(truth) / all : 0) << what;
      bool same = true;  // as the unbounded R on the allowed states
      for (std::size_t st = 0; st < truth.size(); ++st) same = same && (!allowed[st] || truth[st] == unbounded[st]);
      EXPECT_EQ(same, k + 1 == p.steps.size() && p.settled) << what;
      ++steps;
    }
    EXPECT_TRUE(p.settled || p.steps.size() == kMostProfiledFailures + 1) << "tree " << i;
    longer += p.steps.size() > 2 ? 1 : 0;
  }
  EXPECT_GT(steps, 350);
  EXPECT_GT(longer, 15);  // some trees survive one failure but not two, or the test tests little
  std::mt19937 rng(8);
  const Deadline deadline{kTestBudget};
  for (int t = 0; t < 200; ++t) {
    const std::size_t n = 1 + rng() % 8;
    std::vector<Cube> cubes(rng() % 6);
    for (Cube& c : cubes)
      for (CondId v = 0; v < n; ++v)
        if (rng() % 3 == 0) c.push_back({v, rng() % 2 == 0});
    double in = 0;
    for (std::uint64_t s = 0; s < (std::uint64_t(1) << n); ++s)
      in += std::any_of(cubes.begin(), cubes.end(), [&](const Cube& c) { return test::in(c, s); }) ? 1 : 0;
    EXPECT_DOUBLE_EQ(share_of_states(cubes, n, deadline), in / double(std::uint64_t(1) << n)) << t;
  }
}

// The runs path ticks every combination: n may_fail ticks without pre are 2^n runs, and past
// kMostOutcomeRuns (2^20) it refuses with the limit named; max_failures lowers the count. The
// Repeat under the ReactiveSequence pauses (BehaviorTree.CPP 4), so the tree is not one tick
// and only the runs answer it.
std::string may_fail_ticks_doc(int n) {
  std::string ticks;
  for (int i = 0; i < n; ++i)
    ticks += std::string(i ? "," : "") + R"({"type": "force_success", "child": {"type": "action", "action": "A"}})";
  return R"({"conditions": ["p"], "actions": {"A": {"may_fail": true}},
    "tree": {"type": "reactive_sequence", "children": [
      {"type": "repeat", "count": 2, "child": {"type": "always_success"}},
      {"type": "sequence", "children": [)" +
         ticks + R"(]}]},
    "options": {"semantics": "execution", "outcomes": "possible"}})";
}

TEST(Outcomes, TheRunsPathRefusesPastItsLimitOfRuns) {
  static_assert(kMostOutcomeRuns == std::size_t(1) << 20);
  api::Request below = parse_ok(may_fail_ticks_doc(19));
  below.options.timeout_ms = kTestBudget.count();
  ASSERT_FALSE(one_tick_exact(below.model));
  Result res = solve(below.model, below.options);
  ASSERT_EQ(res.status, Status::solved) << res.message;
  EXPECT_EQ(to_string(res.stats.path), "runs");
  EXPECT_EQ(res.stats.most_failures, 19u);
  api::Request above = parse_ok(may_fail_ticks_doc(21));
  above.options.timeout_ms = kTestBudget.count();  // 2^20 runs before the refusal: long under a sanitizer
  res = solve(above.model, above.options);
  ASSERT_EQ(res.status, Status::too_large);
  EXPECT_NE(res.message.find("more than 1048576"), std::string::npos) << res.message;
  EXPECT_NE(res.message.find("max_failures"), std::string::npos) << res.message;
  above.options.max_failures = 3;
  res = solve(above.model, above.options);
  ASSERT_EQ(res.status, Status::solved) << res.message;
  EXPECT_EQ(res.stats.most_failures, 3u);
}

// A failure's error code is what a recovery reads: FollowPath may fail with post_fail
// PathBlocked; the fallback's second branch backs up (BackUp needs PathBlocked, sets HasPath and
// clears it) and follows again. Nominal: HasPath & !PathBlocked follows at once, PathBlocked
// backs up first: HasPath | PathBlocked. Robust, k = 1: from HasPath & !PathBlocked the first
// FollowPath may fail (PathBlocked), BackUp clears it, the second cannot fail (the one failure is
// spent); from PathBlocked the first fails by its pre, so the second may fail: R = HasPath &
// !PathBlocked. k = 2: both may fail, R = false. Possible: as nominal.
TEST(Outcomes, AnErrorCodeLeadsTheRecovery) {
  const std::string doc = R"({"conditions": ["HasPath", "PathBlocked", "AtGoal"],
    "actions": {"FollowPath": {"pre": ["HasPath", "!PathBlocked"], "post": ["AtGoal"],
                               "may_fail": true, "post_fail": ["PathBlocked"]},
                "BackUp": {"pre": ["PathBlocked"], "post": ["!PathBlocked", "HasPath"]}},
    "tree": {"type": "fallback", "children": [
      {"type": "action", "action": "FollowPath"},
      {"type": "sequence", "children": [
        {"type": "action", "action": "BackUp"}, {"type": "action", "action": "FollowPath"}]}]},
    "goal": ["AtGoal"], "options": {"semantics": "execution"}})";
  const api::Request req = parse_ok(doc);
  auto formula = [&](OutcomeMode mode, std::optional<std::uint32_t> k) { return formula_under(req, mode, k); };
  EXPECT_EQ(formula(OutcomeMode::nominal, std::nullopt), "HasPath | PathBlocked");
  EXPECT_EQ(formula(OutcomeMode::robust, 1), "HasPath & !PathBlocked");
  EXPECT_EQ(formula(OutcomeMode::robust, 2), "false");
  EXPECT_EQ(formula(OutcomeMode::robust, std::nullopt), "false");
  EXPECT_EQ(formula(OutcomeMode::possible, std::nullopt), "HasPath | PathBlocked");
}

}  // namespace
}  // namespace cbt::test
