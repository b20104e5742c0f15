#include "core/model/deadline.hpp"

namespace cbt {

std::string budget_message(std::uint64_t budget_ms) {
  return "no answer within the time budget of " + std::to_string(budget_ms) + " ms";
}

std::uint64_t Deadline::left_ms() const {
  const auto left = std::chrono::duration_cast<std::chrono::milliseconds>(end_ - Clock::now()).count();
  return left < 1 ? 1 : static_cast<std::uint64_t>(left);
}

void Deadline::throw_if_expired() const {
  if (expired()) throw TimeoutError();
}

Watchdog::Watchdog(z3::context& ctx, const Deadline& deadline)
    : thread_([this, &ctx, end = deadline.end()] {
        std::unique_lock lock(mu_);
        if (!cv_.wait_until(lock, end, [this] { return done_; })) {
          fired_ = true;
          ctx.interrupt();
        }
      }) {}

void Watchdog::stop() {
  {
    std::lock_guard lock(mu_);
    done_ = true;
  }
  cv_.notify_one();
  if (thread_.joinable()) thread_.join();
}

z3::check_result checked(z3::check_result r, const z3::solver& s, const Deadline& d) {
  if (r != z3::unknown) return r;
  if (d.expired()) throw TimeoutError();
  throw std::runtime_error("solver returned unknown: " + s.reason_unknown());
}

z3::solver boolean_solver(z3::context& ctx) {
  z3::solver s(ctx, "QF_FD");
  z3::params p(ctx);
  p.set("ctrl_c", false);
  // Compacting a model costs a pass over the whole circuit at every get_model(), which the
  // engines call once per cube (docs/design.md, "Measured choices").
  p.set("model.compact", false);
  s.set(p);
  return s;
}

}  // namespace cbt
