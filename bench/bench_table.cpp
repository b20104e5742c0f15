// cbtreq_bench: solves every case of the generator families and prints one Markdown row per
// case: family, nodes, conditions, horizon, cubes, then the wall time of solve() (encoding,
// engine, minimizer) three ways: allsat as the service runs it (per-node summaries first,
// enumeration when a summary outgrows its limit; the path taken and the largest summary are
// shown), allsat by enumeration alone, and qe; and the peak resident memory of the process
// that ran the allsat solve. Each solve runs in a child of its own (this binary spawned again
// with --child), so memory figures do not mix.
//
// With --warm, the allsat columns are instead the mean of 10 solves on a workspace that
// already solved the case once: the service's path, where each worker thread keeps its Z3
// context.
//
//   cbtreq_bench [--quick] [--warm] [--qe-timeout-ms N] [--allsat-timeout-ms N] [--seeds N]
//                [--only FAMILY-SUBSTRING] [--semantics plans|execution]
//
// With --semantics execution every case is solved as one tick (the plans trees are valid
// execution trees; the "random+dec" family adds decorators and thresholds).
//
// With --sweep N (allsat) or --qe-sweep N (qe) it prints instead, per random size, how seeds
// 1..N fare (see run_sweep).
#include <cstdio>
#include <cstring>
#include <functional>
#include <iostream>
#include <string>
#include <vector>

#include "bench/generators.hpp"
#include "core/core.hpp"
#include "server/subprocess.hpp"

namespace {

using namespace cbt;

struct Case {
  std::string family;
  std::function<Model()> make;
};

struct Measure {
  int status = -1;  // Status, or -1 when the child failed
  double ms = 0;
  std::uint64_t cubes = 0, found = 0;
  std::uint32_t horizon = 0;
  Path path = Path::none;
  std::uint64_t summary_pairs = 0;
  long peak_kib = 0;
};

// What selects the cases: the same flags give the same list, in the parent and in a child.
struct Selection {
  bool quick = false;
  std::uint32_t seeds = 3;
  std::string only;
  Semantics semantics = Semantics::plans;  // execution: the same trees, solved as one tick
};

// One solve to measure, as a child gets it on its command line.
struct Job {
  std::size_t index = 0;  // into cases(selection)
  Engine engine = Engine::allsat;
  std::size_t summary_limit = 0;
  std::uint64_t timeout_ms = 0;
  bool warm = false;
  Semantics semantics = Semantics::plans;
};

Measure measure(const Case& c, const Job& job) {
  Model m = c.make();
  Options o;
  o.engine = job.engine;
  o.timeout_ms = job.timeout_ms;
  o.max_cubes = 100'000;
  o.summary_limit = job.summary_limit;
  o.semantics = job.semantics;
  Workspace ws;
  Result r = solve(m, o, ws);
  double ms = r.stats.time_ms;
  if (job.warm && r.status == Status::solved) {
    constexpr int kRuns = 10;
    ms = 0;
    for (int i = 0; i < kRuns; ++i) ms += solve(m, o, ws).stats.time_ms / kRuns;
  }
  return {static_cast<int>(r.status), ms, r.stats.cubes_final, r.stats.cubes_found, r.horizon, r.stats.path,
          r.stats.summary_pairs,      0};
}

// The child's line on standard output, read back by run_in_child.
std::string to_line(const Measure& m) {
  char buf[256];
  std::snprintf(buf, sizeof buf, "%d %.6f %llu %llu %u %d %llu\n", m.status, m.ms,
                static_cast<unsigned long long>(m.cubes), static_cast<unsigned long long>(m.found), m.horizon,
                static_cast<int>(m.path), static_cast<unsigned long long>(m.summary_pairs));
  return buf;
}

Measure from_line(const std::string& line) {
  Measure m;
  unsigned long long cubes = 0, found = 0, pairs = 0;
  int path = 0;
  if (std::sscanf(line.c_str(), "%d %lf %llu %llu %u %d %llu", &m.status, &m.ms, &cubes, &found, &m.horizon, &path,
                  &pairs) != 7)
    return {};
  m.cubes = cubes;
  m.found = found;
  m.path = static_cast<Path>(path);
  m.summary_pairs = pairs;
  return m;
}

std::vector<std::string> child_arguments(const Selection& s, const Job& job) {
  std::vector<std::string> a = {"cbtreq_bench", "--seeds", std::to_string(s.seeds)};
  if (s.quick) a.push_back("--quick");
  if (!s.only.empty()) a.insert(a.end(), {"--only", s.only});
  a.insert(a.end(), {"--semantics", std::string(to_string(job.semantics))});
  a.insert(a.end(), {"--child", std::to_string(job.index), job.engine == Engine::qe ? "qe" : "allsat",
                     std::to_string(job.summary_limit), std::to_string(job.timeout_ms), job.warm ? "1" : "0"});
  return a;
}

// Runs `job` in a fresh process; a generous wall-clock cap (the budget is the solve's own
// business) keeps a stuck child from stopping the table.
Measure run_in_child(const Selection& s, const Job& job) {
  server::Subprocess child = server::Subprocess::spawn("/proc/self/exe", child_arguments(s, job));
  std::string line;
  const auto cap = std::chrono::milliseconds(job.timeout_ms * (job.warm ? 22 : 2) + 60'000);
  const bool done = child.send_and_close("") && child.read_until(server::Subprocess::Clock::now() + cap, line);
  const server::Subprocess::Exit exit = child.finish(!done);
  Measure got = done && exit.exited_zero() ? from_line(line) : Measure{};
  got.peak_kib = exit.peak_kib;
  return got;
}

std::string cell(const Measure& m) {
  char buf[64];
  switch (m.status) {
    case static_cast<int>(Status::solved): std::snprintf(buf, sizeof buf, "%.1f", m.ms); return buf;
    case static_cast<int>(Status::timeout): std::snprintf(buf, sizeof buf, "timeout (%.0f)", m.ms); return buf;
    case static_cast<int>(Status::too_large): return "too large";
    default: return "failed";
  }
}

// --sweep N (allsat as served, every random size) and --qe-sweep N (qe, the sizes over 12 to 18
// conditions where elimination used to run out of budget): seeds 1..N of each size, solved
// in-process; one row per size with the spread of times and the path taken.
struct Sweep {
  Engine engine = Engine::allsat;
  Semantics semantics = Semantics::plans;
  std::uint64_t timeout_ms = 0;
  std::vector<std::size_t> nodes, conditions;
};

int run_sweep(std::uint32_t seeds, const Sweep& sweep) {
  std::cout
      << "| nodes (budget) | conditions | trees | by summaries | by "
      << to_string(sweep.engine == Engine::qe ? Path::elimination : Path::enumeration)
      << " | unsolved | mean ms | slowest ms (seed) | over 1 s |\n|---:|---:|---:|---:|---:|---:|---:|---:|---:|\n";
  for (std::size_t n : sweep.nodes)
    for (std::size_t c : sweep.conditions) {
      double total = 0, worst = 0;
      std::uint32_t worst_seed = 0, summarized = 0, unsolved = 0, slow = 0;
      Workspace ws;
      for (std::uint32_t s = 1; s <= seeds; ++s) {
        Options o;
        o.engine = sweep.engine;
        o.semantics = sweep.semantics;
        o.timeout_ms = sweep.timeout_ms;
        o.max_cubes = 100'000;
        Result r = solve(bench::random_tree(s, bench::load_params(n, c)), o, ws);
        summarized += r.status == Status::solved && r.stats.path == Path::summaries;  // else unsolved
        unsolved += r.status != Status::solved;
        slow += r.stats.time_ms > 1000;
        total += r.stats.time_ms;
        if (r.stats.time_ms > worst) worst = r.stats.time_ms, worst_seed = s;
      }
      std::printf("| %zu | %zu | %u | %u | %u | %u | %.1f | %.1f (%u) | %u |\n", n, c, seeds, summarized,
                  seeds - summarized - unsolved, unsolved, total / seeds, worst, worst_seed, slow);
      std::fflush(stdout);
    }
  return 0;
}

std::vector<Case> cases(const Selection& sel) {
  const bool quick = sel.quick;
  std::vector<Case> cases;
  std::vector<std::size_t> random_nodes =
      quick ? std::vector<std::size_t>{10, 100} : std::vector<std::size_t>{10, 30, 100, 300, 1000};
  std::vector<std::size_t> random_conds =
      quick ? std::vector<std::size_t>{8, 64} : std::vector<std::size_t>{8, 16, 32, 64};
  for (std::size_t n : random_nodes)
    for (std::size_t c : random_conds)
      for (std::uint32_t s = 1; s <= (quick ? 1 : sel.seeds); ++s) {
        bench::RandomParams p = bench::load_params(n, c);
        cases.push_back({"random s" + std::to_string(s), [p, s] { return bench::random_tree(s, p); }});
      }
  for (std::size_t k : quick ? std::vector<std::size_t>{4, 8} : std::vector<std::size_t>{4, 8, 10, 12, 14})
    cases.push_back({"fallback chain k=" + std::to_string(k), [k] { return bench::fallback_chain(k); }});
  for (std::size_t n : quick ? std::vector<std::size_t>{1000} : std::vector<std::size_t>{1000, 3000, 10000})
    for (std::size_t c : {64, 256}) cases.push_back({"wide", [n, c] { return bench::wide_tree(n, c, 1); }});
  for (std::size_t d : quick ? std::vector<std::size_t>{100} : std::vector<std::size_t>{100, 300, 1000})
    cases.push_back({"deep", [d] { return bench::deep_tree(d, 64); }});
  for (std::size_t k : quick ? std::vector<std::size_t>{500} : std::vector<std::size_t>{500, 1000, 2000})
    cases.push_back({"large answer k=" + std::to_string(k), [k] { return bench::large_answer(k); }});
  for (const auto& [k, m] :
       quick ? std::vector<std::pair<std::size_t, std::size_t>>{{13, 17}}
             : std::vector<std::pair<std::size_t, std::size_t>>{{12, 17}, {13, 16}, {13, 17}, {20, 24}})
    cases.push_back({"overwrites k=" + std::to_string(k) + " m=" + std::to_string(m),
                     [k, m] { return bench::overwritten_writes(k, m); }});
  // the next cliffs of the kind (bench/generators.hpp): other writers, other overwriters
  using bench::Overwriter, bench::Writers;
  const std::pair<const char*, std::pair<Writers, Overwriter>> variants[] = {
      {"parallels, Mid", {Writers::parallels, Overwriter::action}},
      {"partial runs, Mid", {Writers::partial_runs, Overwriter::action}},
      {"actions, sequence", {Writers::actions, Overwriter::sequence}},
      {"actions, fallback", {Writers::actions, Overwriter::fallback}},
      {"actions, parallel", {Writers::actions, Overwriter::parallel}},
      {"partial runs, sequence", {Writers::partial_runs, Overwriter::sequence}},
      {"partial runs, fallback", {Writers::partial_runs, Overwriter::fallback}},
      {"partial runs, parallel", {Writers::partial_runs, Overwriter::parallel}}};
  if (!quick)
    for (const auto& [name, how] : variants)
      cases.push_back({std::string("overwrites k=20 m=24 (") + name + ")",
                       [how] { return bench::overwritten_writes(20, 24, how.first, how.second); }});
  if (sel.semantics == Semantics::execution)
    for (std::size_t n : quick ? std::vector<std::size_t>{100} : std::vector<std::size_t>{10, 100, 1000})
      for (std::size_t c : {16, 64}) {
        bench::RandomParams p = bench::load_params(n, c);
        p.decorator_share = 0.15;
        p.parallel_share = 0.25;
        cases.push_back({"random+dec s1", [p] { return bench::random_tree(1, p); }});
      }
  if (!sel.only.empty())
    std::erase_if(cases, [&](const Case& c) { return c.family.find(sel.only) == std::string::npos; });
  return cases;
}

// --child INDEX ENGINE SUMMARY_LIMIT TIMEOUT_MS WARM: one measurement, printed as a line.
int run_child(const Selection& sel, char** args) {
  Job job;
  job.index = std::stoul(args[0]);
  job.engine = std::string(args[1]) == "qe" ? Engine::qe : Engine::allsat;
  job.summary_limit = std::stoul(args[2]);
  job.timeout_ms = std::stoull(args[3]);
  job.warm = std::string(args[4]) == "1";
  job.semantics = sel.semantics;
  std::vector<Case> all = cases(sel);
  if (job.index >= all.size()) return 2;
  std::cout << to_line(measure(all[job.index], job)) << std::flush;
  return 0;
}

int run_table(const Selection& sel, bool warm, std::uint64_t allsat_timeout, std::uint64_t qe_timeout) {
  const char* w = warm ? " (warm)" : "";
  std::cout << "| family | nodes | conditions | horizon | cubes (found) | allsat ms" << w
            << " | path (largest summary) | allsat peak MiB | enumeration alone ms" << w << " | qe ms (cap "
            << qe_timeout << ") |\n|---|---:|---:|---:|---:|---:|---|---:|---:|---:|\n";
  const Options defaults;
  const std::vector<Case> all = cases(sel);
  for (std::size_t i = 0; i < all.size(); ++i) {
    const Case& c = all[i];
    Model m = c.make();
    Measure a = run_in_child(sel, {i, Engine::allsat, defaults.summary_limit, allsat_timeout, warm, sel.semantics});
    Measure e = run_in_child(sel, {i, Engine::allsat, 0, allsat_timeout, warm, sel.semantics});
    Measure q = run_in_child(sel, {i, Engine::qe, 0, qe_timeout, false, sel.semantics});
    std::string path = std::string(to_string(a.path)) + " (" + std::to_string(a.summary_pairs) + ")";
    std::printf("| %s | %zu | %zu | %u | %llu (%llu) | %s | %s | %.1f | %s | %s |\n", c.family.c_str(), m.nodes.size(),
                m.conditions.size(), a.horizon, static_cast<unsigned long long>(a.cubes),
                static_cast<unsigned long long>(a.found), cell(a).c_str(), path.c_str(),
                static_cast<double>(a.peak_kib) / 1024.0, cell(e).c_str(), cell(q).c_str());
    std::fflush(stdout);
  }
  return 0;
}

}  // namespace

int main(int argc, char** argv) {
  Selection sel;
  bool warm = false;
  std::uint64_t qe_timeout = 10'000, allsat_timeout = 60'000;
  std::uint32_t sweep = 0;
  bool qe_sweep = false;
  for (int i = 1; i < argc; ++i) {
    std::string a = argv[i];
    if (a == "--quick")
      sel.quick = true;
    else if (a == "--warm")
      warm = true;
    else if (a == "--qe-timeout-ms" && i + 1 < argc)
      qe_timeout = std::stoull(argv[++i]);
    else if (a == "--allsat-timeout-ms" && i + 1 < argc)
      allsat_timeout = std::stoull(argv[++i]);
    else if (a == "--seeds" && i + 1 < argc)
      sel.seeds = static_cast<std::uint32_t>(std::stoul(argv[++i]));
    else if ((a == "--sweep" || a == "--qe-sweep") && i + 1 < argc) {
      sweep = static_cast<std::uint32_t>(std::stoul(argv[++i]));
      qe_sweep = a == "--qe-sweep";
    } else if (a == "--only" && i + 1 < argc)
      sel.only = argv[++i];
    else if (a == "--semantics" && i + 1 < argc && semantics_from_string(argv[i + 1]) &&
             *semantics_from_string(argv[i + 1]) != Semantics::compare)
      sel.semantics = *semantics_from_string(argv[++i]);
    else if (a == "--child" && i + 6 == argc)
      return run_child(sel, argv + i + 1);
    else {
      std::cerr << "usage: cbtreq_bench [--quick] [--warm] [--qe-timeout-ms N] [--allsat-timeout-ms N] [--seeds N]\n"
                   "                    [--only FAMILY-SUBSTRING] [--semantics plans|execution]\n"
                   "       cbtreq_bench --sweep N [--allsat-timeout-ms N] [--semantics plans|execution]\n"
                   "       cbtreq_bench --qe-sweep N [--qe-timeout-ms N] [--semantics plans|execution]\n";
      return 2;
    }
  }
  if (sweep && qe_sweep) return run_sweep(sweep, {Engine::qe, sel.semantics, qe_timeout, {10, 30, 100}, {12, 15, 18}});
  if (sweep)
    return run_sweep(sweep, {Engine::allsat, sel.semantics, allsat_timeout, {10, 30, 100, 300, 1000}, {8, 16, 32, 64}});
  return run_table(sel, warm, allsat_timeout, qe_timeout);
}
