#include "core/explain/failure_profile.hpp"

#include <algorithm>
#include <cmath>

#include "core/explain/deadline_solves.hpp"
#include "core/internal.hpp"
#include "core/model/assumption.hpp"

namespace cbt {
namespace {

// The cubes with `l` true: those that clash with it dropped, the others without it.
std::vector<Cube> with(const std::vector<Cube>& cubes, Lit l) {
  std::vector<Cube> out;
  for (const Cube& c : cubes) {
    if (std::find(c.begin(), c.end(), l.negated()) != c.end()) continue;
    Cube rest;
    std::copy_if(c.begin(), c.end(), std::back_inserter(rest), [&](Lit m) { return m != l; });
    out.push_back(std::move(rest));
  }
  return out;
}

// `cubes` with the condition `gone` (fixed by with()) left out of the numbering.
std::vector<Cube> renumbered(std::vector<Cube> cubes, CondId gone) {
  for (Cube& c : cubes)
    for (Lit& l : c) l.cond -= l.cond > gone ? 1 : 0;
  return cubes;
}

// The allowed states of robust R (its cubes, up to the ruled-out ones): R | DC less DC, where
// `ruled` is DC's share of the states.
ProfileStep step_of(std::uint32_t k, std::vector<Cube> r, const std::vector<Cube>& dont_care, double ruled,
                    std::size_t n, const Deadline& deadline) {
  r.insert(r.end(), dont_care.begin(), dont_care.end());
  const double share = share_of_states(r, n, deadline) - ruled;
  return {k, std::ldexp(share, static_cast<int>(n)), ruled < 1 ? share / (1 - ruled) : 0};
}

}  // namespace

double share_of_states(const std::vector<Cube>& cubes, std::size_t conditions, const Deadline& deadline) {
  deadline.throw_if_expired();
  if (cubes.empty()) return 0;
  std::vector<std::size_t> uses(conditions, 0);
  for (const Cube& c : cubes) {
    if (c.empty()) return 1;
    for (Lit l : c) ++uses[l.cond];
  }
  if (cubes.size() == 1) return std::ldexp(1.0, -static_cast<int>(cubes[0].size()));
  const auto most = static_cast<CondId>(std::max_element(uses.begin(), uses.end()) - uses.begin());
  return (share_of_states(renumbered(with(cubes, {most, true}), most), conditions - 1, deadline) +
          share_of_states(renumbered(with(cubes, {most, false}), most), conditions - 1, deadline)) /
         2;
}

FailureProfile failure_profile(const Model& model, const Options& options, Workspace& workspace) {
  FailureProfile out;
  const Deadline deadline{std::chrono::milliseconds(options.timeout_ms)};
  const std::size_t n = model.conditions.size();
  const std::vector<Cube> dont_care = ruled_out(model);
  DeadlineSolves solves(options, workspace, deadline);
  // robust R for `k` failures at most (nullopt: unbounded), or nullopt when the solve stopped
  const auto robust_r = [&](std::optional<std::uint32_t> k) -> std::optional<std::vector<Cube>> {
    std::optional<Result> r = solves(model, OutcomeMode::robust, k);
    if (!r) {
      out.message = solves.message;
      return std::nullopt;
    }
    return std::move(r->requirements.dnf);
  };
  const Status status = guarded(
      [&] {
        const std::optional<std::vector<Cube>> unbounded = robust_r(std::nullopt);
        if (!unbounded) return solves.status;
        const double ruled = share_of_states(dont_care, n, deadline);
        out.unbounded = step_of(0, *unbounded, dont_care, ruled, n, deadline);
        for (std::uint32_t k = 0; k <= kMostProfiledFailures && !out.settled; ++k) {
          const std::optional<std::vector<Cube>> r = robust_r(k);
          if (!r) return solves.status;
          out.steps.push_back(step_of(k, *r, dont_care, ruled, n, deadline));
          out.settled = inside_allowed(*r, *unbounded, dont_care, n, deadline);
        }
        return Status::solved;
      },
      deadline, options.timeout_ms, out.message);
  out.status = status;
  if (out.status != Status::solved) out.steps.clear();
  return out;
}

}  // namespace cbt
