#include "core/model/deadline.hpp"

#include <condition_variable>
#include <map>
#include <mutex>
#include <thread>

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

// The timer thread of every Watchdog: it sleeps until the earliest armed deadline and fires
// that watchdog, under the lock that disarm() takes, so a watchdog stopped is never fired
// after. Started with the first Watchdog, stopped at exit.
class WatchdogTimer {
 public:
  static WatchdogTimer& instance() {
    static WatchdogTimer timer;
    return timer;
  }
  std::uint64_t arm(Watchdog& w) {
    std::lock_guard lock(mu_);
    const std::uint64_t id = next_id_++;
    const bool earliest = armed_.empty() || w.end_ < armed_.begin()->first.first;
    armed_.emplace(std::pair{w.end_, id}, &w);
    if (earliest) cv_.notify_one();
    return id;
  }
  void disarm(Watchdog& w) {
    std::lock_guard lock(mu_);
    armed_.erase({w.end_, w.id_});
  }

 private:
  WatchdogTimer() : thread_([this] { run(); }) {}
  ~WatchdogTimer() {
    {
      std::lock_guard lock(mu_);
      stop_ = true;
    }
    cv_.notify_one();
    thread_.join();
  }
  void run() {
    std::unique_lock lock(mu_);
    while (!stop_) {
      if (armed_.empty()) {
        cv_.wait(lock);
      } else if (const Clock::time_point until = armed_.begin()->first.first; Clock::now() < until) {
        cv_.wait_until(lock, until);  // a copy: the entry may be disarmed while the lock is let go
      } else {
        const auto first = armed_.begin();
        first->second->fired_ = true;
        first->second->ctx_.interrupt();
        armed_.erase(first);
      }
    }
  }

  std::mutex mu_;
  std::condition_variable cv_;
  std::map<std::pair<Clock::time_point, std::uint64_t>, Watchdog*> armed_;
  std::uint64_t next_id_ = 0;
  bool stop_ = false;
  std::thread thread_;
};

Watchdog::Watchdog(z3::context& ctx, const Deadline& deadline)
    : ctx_(ctx), end_(deadline.end()), id_(WatchdogTimer::instance().arm(*this)) {}

void Watchdog::stop() {
  if (!armed_) return;
  armed_ = false;
  WatchdogTimer::instance().disarm(*this);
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
