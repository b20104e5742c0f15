// cbtreq_explain_bench: the execution semantics' answer with and without its witnesses
// ("explain": the runs of every cube of R) and the check of a state, on generated families.
//   build/bench/cbtreq_explain_bench [--benchmark_filter=REGEX]
#include <benchmark/benchmark.h>

#include <chrono>

#include "bench/generators.hpp"
#include "core/core.hpp"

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
    default: return bench::wide_tree(10000, 64, 1);
  }
}

const char* family_name(int which) {
  static const char* names[] = {"random 300/16", "random+dec 100/16", "wide 3000/64", "wide 10000/64"};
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

BENCHMARK(answer)->DenseRange(0, 3)->Unit(benchmark::kMicrosecond);
BENCHMARK(answer_with_witnesses)->DenseRange(0, 3)->Unit(benchmark::kMicrosecond);
BENCHMARK(answer_with_check)->DenseRange(0, 3)->Unit(benchmark::kMicrosecond);

}  // namespace

BENCHMARK_MAIN();
