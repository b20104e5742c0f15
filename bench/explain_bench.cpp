// cbtreq_explain_bench: the execution semantics' answer with and without its witnesses
// ("explain": the runs of every cube of R) and the check of a state, after R or alone (POST
// /check), on generated families.
//   build/bench/cbtreq_explain_bench [--benchmark_filter=REGEX]
#include <benchmark/benchmark.h>

#include <chrono>
#include <random>

#include "bench/generators.hpp"
#include "core/core.hpp"
#include "core/explain/diagnose.hpp"
#include "core/explain/plan_witness.hpp"

namespace {

using namespace cbt;

Options execution() {
  Options o;
  o.semantics = Semantics::execution;
  return o;
}

// The random tree of the first seed whose R has at least 4 cubes under the execution
// semantics (most random trees fail from every state when ticked once).
Model with_cubes(bench::RandomParams p) {
  for (std::uint32_t seed = 1;; ++seed) {
    Model m = bench::random_tree(seed, p);
    if (solve(m, execution()).requirements.dnf.size() >= 4) return m;
  }
}

Model family(int which) {
  bench::RandomParams dec = bench::load_params(100, 16);
  dec.decorator_share = 0.3;
  switch (which) {
    case 0: return with_cubes(bench::load_params(300, 16));
    case 1: return with_cubes(dec);
    case 2: return bench::wide_tree(3000, 64, 1);
    case 3: return bench::wide_tree(10000, 64, 1);
    case 4: return bench::random_tree(1, bench::load_params(10000, 64));
    default: return bench::fallback_chain(3333);
  }
}

const char* family_name(int which) {
  static const char* names[] = {"random 300/16", "random+dec 100/16", "wide 3000/64",
                                "wide 10000/64", "random 10000/64",   "chain 10000/6666"};
  return names[which];
}

void answer(benchmark::State& state) {
  const Model m = family(static_cast<int>(state.range(0)));
  Workspace ws;
  for (auto _ : state) benchmark::DoNotOptimize(solve(m, execution(), ws));
  state.SetLabel(family_name(static_cast<int>(state.range(0))));
}

void answer_with_witnesses(benchmark::State& state) {
  const Model m = family(static_cast<int>(state.range(0)));
  Workspace ws;
  std::size_t runs = 0, left_out = 0;
  for (auto _ : state) {
    const Result r = solve(m, execution(), ws);
    const Deadline deadline{std::chrono::seconds(60)};
    const Witnesses w = witnesses(m, r.requirements.dnf, 100, deadline);
    runs = 0;
    for (const auto& list : w.runs) runs += list.size();
    left_out = w.cubes_left_out;
    benchmark::DoNotOptimize(w);
  }
  state.SetLabel(std::string(family_name(static_cast<int>(state.range(0)))) + ", " + std::to_string(runs) + " runs, " +
                 std::to_string(left_out) + " cubes left out");
}

// The check of the state that fixes nothing (every run of the tree up to 100, or a
// counterexample), after the answer.
void answer_with_check(benchmark::State& state) {
  const Model m = family(static_cast<int>(state.range(0)));
  Workspace ws;
  for (auto _ : state) {
    const Result r = solve(m, execution(), ws);
    const Deadline deadline{std::chrono::seconds(60)};
    benchmark::DoNotOptimize(check_state(m, {}, r.requirements.dnf, 100, deadline));
  }
  state.SetLabel(family_name(static_cast<int>(state.range(0))));
}

// POST /check's work: the check alone, from a state that fixes every condition (one run), each
// with probability 1/2 (state.range(1) = 1), or every condition true (2: the chain's tick then
// runs through all 3,333 fallbacks), the same state every iteration.
void check_alone(benchmark::State& state) {
  const Model m = family(static_cast<int>(state.range(0)));
  std::mt19937 rng(1);
  Cube given;
  for (CondId c = 0; c < m.conditions.size(); ++c)
    if (state.range(1) != 1 || rng() % 2 == 0) given.push_back({c, state.range(1) == 2 || rng() % 2 == 0});
  Workspace ws;
  StandaloneCheck c;
  for (auto _ : state) {
    c = check_state_alone(m, given, execution(), ws);
    benchmark::DoNotOptimize(c);
  }
  state.SetLabel(std::string(family_name(static_cast<int>(state.range(0)))) +
                 (state.range(1) == 1   ? ", half"
                  : state.range(1) == 2 ? ", true"
                                        : ", full") +
                 " state, " + (c.solved_r ? "through R" : "runs") + ", " + std::to_string(c.runs) + " runs, " +
                 (c.check.holds ? "holds" : "fails"));
}

// The findings about the tree alone (cbtreq lint's work), on the workspace a server thread
// keeps, under the execution semantics (state.range(1) = 0) or the plans semantics (1).
void diagnostics(benchmark::State& state) {
  const Model m = family(static_cast<int>(state.range(0)));
  const Options o = state.range(1) == 0 ? execution() : Options{};
  Workspace ws;
  Diagnosis d;
  for (auto _ : state) {
    d = diagnose(m, o, ws);
    benchmark::DoNotOptimize(d);
  }
  state.SetLabel(std::string(family_name(static_cast<int>(state.range(0)))) +
                 (state.range(1) == 0 ? ", execution, " : ", plans, ") + std::to_string(d.findings.size()) +
                 " findings" + (d.status == Status::solved ? "" : ", not solved: " + d.message));
}

// The plans semantics' answer, and with its witnesses (plans), on the families without
// decorators.
void plans_answer(benchmark::State& state) {
  const Model m = family(static_cast<int>(state.range(0)));
  Workspace ws;
  for (auto _ : state) benchmark::DoNotOptimize(solve(m, Options{}, ws));
  state.SetLabel(family_name(static_cast<int>(state.range(0))));
}

void plans_answer_with_witnesses(benchmark::State& state) {
  const Model m = family(static_cast<int>(state.range(0)));
  Workspace ws;
  std::size_t plans = 0, left_out = 0, cubes = 0;
  for (auto _ : state) {
    const Result r = solve(m, Options{}, ws);
    const Deadline deadline{std::chrono::seconds(60)};
    const PlanWitnesses w = plan_witnesses(m, r.requirements.dnf, 100, deadline, ws);
    plans = 0;
    for (const auto& list : w.plans) plans += list.size();
    left_out = w.cubes_left_out;
    cubes = r.requirements.dnf.size();
    benchmark::DoNotOptimize(w);
  }
  state.SetLabel(std::string(family_name(static_cast<int>(state.range(0)))) + ", " + std::to_string(cubes) +
                 " cubes, " + std::to_string(plans) + " plans, " + std::to_string(left_out) + " cubes left out");
}

BENCHMARK(answer)->DenseRange(0, 3)->Unit(benchmark::kMicrosecond);
BENCHMARK(plans_answer)->Arg(0)->Arg(2)->Arg(3)->Unit(benchmark::kMicrosecond);
BENCHMARK(plans_answer_with_witnesses)->Arg(0)->Arg(2)->Arg(3)->Unit(benchmark::kMicrosecond);
BENCHMARK(diagnostics)->ArgsProduct({{0, 1, 2, 3}, {0}})->ArgsProduct({{0, 2, 3}, {1}})->Unit(benchmark::kMillisecond);
BENCHMARK(check_alone)->ArgsProduct({{0, 1, 2, 3, 4, 5}, {0, 1}})->Args({5, 2})->Unit(benchmark::kMicrosecond);
BENCHMARK(answer_with_witnesses)->DenseRange(0, 3)->Unit(benchmark::kMicrosecond);
BENCHMARK(answer_with_check)->DenseRange(0, 3)->Unit(benchmark::kMicrosecond);

}  // namespace

BENCHMARK_MAIN();
