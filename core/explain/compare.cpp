#include "core/explain/compare.hpp"

#include <algorithm>
#include <chrono>

#include "core/internal.hpp"
#include "core/model/assumption.hpp"
#include "core/model/deadline.hpp"

namespace cbt {
namespace {

// The literal of `cube` on condition c, if any (cubes are sorted by condition).
const Lit* literal_on(const Cube& cube, CondId c) {
  auto it = std::lower_bound(cube.begin(), cube.end(), c, [](Lit l, CondId v) { return l.cond < v; });
  return it != cube.end() && it->cond == c ? &*it : nullptr;
}

Cube with(Cube cube, Lit l) {
  cube.insert(std::upper_bound(cube.begin(), cube.end(), l), l);
  return cube;
}

// a & !b as disjoint cubes: a itself when they clash, else a & b_1 & ... & b_{i-1} & !b_i for
// every literal b_i of b that a does not hold.
void sharp(const Cube& a, const Cube& b, std::vector<Cube>& out) {
  for (Lit l : b)
    if (const Lit* mine = literal_on(a, l.cond); mine && mine->positive != l.positive) {
      out.push_back(a);
      return;
    }
  Cube prefix = a;
  for (Lit l : b) {
    if (literal_on(a, l.cond)) continue;
    out.push_back(with(prefix, l.negated()));
    prefix = with(std::move(prefix), l);
  }
}

Difference minimal(std::vector<Cube> cubes, const Model& model, const std::vector<Cube>& dont_care,
                   const Deadline& deadline) {
  Stats ignored;
  Difference d;
  d.dnf = cubes.empty() ? std::vector<Cube>{} : minimize(std::move(cubes), dont_care, deadline, ignored);
  d.formula = factor(d.dnf, deadline);
  // Irredundant up to the assumption, each cube holds an allowed state.
  if (!d.dnf.empty()) d.example = uncovered_state(model.conditions.size(), dont_care, {}, d.dnf[0], deadline);
  return d;
}

}  // namespace

std::vector<Cube> difference(const std::vector<Cube>& a, const std::vector<Cube>& b, const Deadline& deadline,
                             std::uint64_t max_cubes) {
  std::vector<Cube> left = a;
  for (const Cube& cut : b) {
    std::vector<Cube> next;
    for (const Cube& c : left) {
      deadline.throw_if_expired();
      sharp(c, cut, next);
      if (next.size() > max_cubes) throw too_many_cubes(max_cubes);
    }
    left = std::move(next);
  }
  return left;
}

Comparison compare(const Model& model, const Options& options, Workspace& workspace) {
  const Deadline deadline{std::chrono::milliseconds(options.timeout_ms)};
  Comparison out;
  Options o = options;
  o.semantics = Semantics::plans;
  out.plans = solve(model, o, workspace);
  o.semantics = Semantics::execution;
  o.timeout_ms = deadline.left_ms();
  if (out.plans.status == Status::solved) out.execution = solve(model, o, workspace);
  if (out.execution.requirements.circuit) {  // the differences are of DNFs
    out.execution.status = Status::too_large;
    out.execution.message = too_many_cubes(options.max_cubes).what();
  }
  for (const Result* r : {&out.plans, &out.execution})
    if (r->status != Status::solved) {
      out.status = r->status;
      out.message = r->message;
      break;
    }
  if (out.status == Status::solved)
    out.status = guarded(
        [&] {
          const std::vector<Cube>& p = out.plans.requirements.dnf;
          const std::vector<Cube>& e = out.execution.requirements.dnf;
          const std::vector<Cube> dont_care = ruled_out(model);
          out.only_plans = minimal(difference(p, e, deadline, options.max_cubes), model, dont_care, deadline);
          out.only_execution = minimal(difference(e, p, deadline, options.max_cubes), model, dont_care, deadline);
          return Status::solved;
        },
        deadline, options.timeout_ms, out.message);
  out.time_ms = deadline.elapsed_ms();
  return out;
}

}  // namespace cbt
