// cbtreq_circuit_sat_bench NODES CONDITIONS SEED [CHECKS]: one execution circuit (cbtreq_gen random
// NODES CONDITIONS SEED), the same checks in Z3's solver (as the allsat engine holds it: the
// inlined circuit, target named) and in CaDiCaL (core/engines/circuit_sat.hpp): each the cube a
// random state's tick read with one literal dropped, under the target's negation when the tick
// succeeded (the shrinking's refutation) or the target when it failed, the core read when it
// is unsatisfiable. Prints the time per check of each and whether every answer agreed.
#include <chrono>
#include <cstdio>
#include <random>
#include <string>

#include "bench/generators.hpp"
#include "core/encode/circuit_values.hpp"
#include "core/encode/execution.hpp"
#include "core/engines/circuit_sat.hpp"
#include "core/semantics/tick.hpp"

using namespace cbt;
using Seconds = std::chrono::duration<double>;

int main(int argc, char** argv) {
  if (argc < 4) {
    std::fprintf(stderr, "usage: cbtreq_circuit_sat_bench NODES CONDITIONS SEED [CHECKS]\n");
    return 2;
  }
  const Model m = bench::random_tree(static_cast<std::uint32_t>(std::stoul(argv[3])),
                                     bench::load_params(std::stoul(argv[1]), std::stoul(argv[2])));
  const std::size_t checks = argc > 4 ? std::stoul(argv[4]) : 2000;
  z3::context ctx;
  const ExecutionEncoding e = encode_execution(ctx, m);
  // the checks: (cube, whether the target is assumed true)
  std::mt19937_64 rng(7);
  std::vector<std::pair<Cube, bool>> asked;
  std::vector<bool> state(m.conditions.size());
  while (asked.size() < checks) {
    for (std::size_t c = 0; c < state.size(); ++c) state[c] = rng() & 1;
    const TickRun run = tick_from(m, state);
    Cube cube = run.read;
    if (!cube.empty()) cube.erase(cube.begin() + static_cast<std::ptrdiff_t>(rng() % cube.size()));
    asked.emplace_back(std::move(cube), !run.success);
  }
  const Deadline deadline(std::chrono::minutes(10));

  auto start = std::chrono::steady_clock::now();
  z3::solver z = boolean_solver(ctx);
  const InlinedCircuit inlined_circuit = inlined(e);
  z.add(inlined_circuit.definitions);
  const z3::expr goal = ctx.bool_const("target");
  z.add(goal == inlined_circuit.target);
  const double z3_setup = Seconds(std::chrono::steady_clock::now() - start).count();
  std::vector<bool> z3_sat;
  std::size_t z3_core = 0;
  start = std::chrono::steady_clock::now();
  for (const auto& [cube, target] : asked) {
    z3::expr_vector a(ctx);
    for (Lit l : cube)
      a.push_back(l.positive ? e.initial[static_cast<int>(l.cond)] : !e.initial[static_cast<int>(l.cond)]);
    a.push_back(target ? goal : !goal);
    z3_sat.push_back(z.check(a) == z3::sat);
    if (!z3_sat.back()) z3_core += z.unsat_core().size();
  }
  const double z3_time = Seconds(std::chrono::steady_clock::now() - start).count();

  start = std::chrono::steady_clock::now();
  CircuitSat sat{CircuitGates(e)};
  const double cadical_setup = Seconds(std::chrono::steady_clock::now() - start).count();
  std::size_t agree = 0, cadical_core = 0;
  start = std::chrono::steady_clock::now();
  for (std::size_t k = 0; k < asked.size(); ++k) {
    const auto& [cube, target] = asked[k];
    std::vector<int> a;
    for (Lit l : cube) a.push_back(sat.literal(l));
    a.push_back(target ? sat.target() : -sat.target());
    const bool s = sat.solve(a, deadline);
    agree += s == z3_sat[k];
    if (!s)
      for (int l : a) cadical_core += sat.failed(l);
  }
  const double cadical_time = Seconds(std::chrono::steady_clock::now() - start).count();
  std::size_t unsat = 0;
  for (bool s : z3_sat) unsat += !s;
  const double n = static_cast<double>(asked.size());
  const auto per_core = [&](std::size_t literals) {
    return unsat ? static_cast<double>(literals) / static_cast<double>(unsat) : 0.0;
  };
  std::printf("circuit of random %s %s seed %s: %zu conditions, %u definitions, %zu checks (%zu unsat)\n", argv[1],
              argv[2], argv[3], m.conditions.size(), e.definitions.size(), asked.size(), unsat);
  std::printf("z3:      set-up %.1f ms, %.1f us per check, %.2f literals per core\n", z3_setup * 1e3, z3_time / n * 1e6,
              per_core(z3_core));
  std::printf("cadical: set-up %.1f ms, %.1f us per check, %.2f literals per core\n", cadical_setup * 1e3,
              cadical_time / n * 1e6, per_core(cadical_core));
  std::printf("answers agree: %zu of %zu\n", agree, asked.size());
  return agree == asked.size() ? 0 : 1;
}
