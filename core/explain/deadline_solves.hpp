// Solves that share one deadline, for the explanations made of several answers (the failure
// profile, the outcome findings): each gets what is left of the budget, and the first that does
// not answer is kept with its message.
#pragma once

#include <algorithm>
#include <optional>
#include <string>

#include "core/core.hpp"
#include "core/internal.hpp"

namespace cbt {

class DeadlineSolves {
 public:
  // `options` with nothing that is not R itself (explain, diagnose, the profile), under the
  // execution semantics.
  DeadlineSolves(const Options& options, Workspace& workspace, const Deadline& deadline)
      : options_(options), workspace_(workspace), deadline_(deadline) {
    options_.explain = options_.diagnose = options_.failure_profile = false;
    options_.semantics = Semantics::execution;
  }

  // R of `m` under `mode` with at most k failures (nullopt: unbounded), or nullopt when that
  // solve did not answer (status and message say why) or answered with R's circuit (too
  // large: the explanations count and compare DNFs). Throws TimeoutError past the deadline.
  std::optional<Result> operator()(const Model& m, OutcomeMode mode, std::optional<std::uint32_t> k) {
    deadline_.throw_if_expired();
    options_.outcomes = mode;
    options_.max_failures = k;
    options_.timeout_ms = std::max<std::uint64_t>(deadline_.left_ms(), 1);
    Result r = solve(m, options_, workspace_);
    if (r.requirements.circuit) {
      r.status = Status::too_large;
      r.message = too_many_cubes(options_.max_cubes).what();
    }
    if (r.status == Status::solved) return r;
    status = r.status;
    message = std::move(r.message);
    return std::nullopt;
  }

  Status status = Status::solved;
  std::string message;

 private:
  Options options_;
  Workspace& workspace_;
  const Deadline& deadline_;
};

}  // namespace cbt
