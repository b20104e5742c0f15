// Time budgets. Z3_tactic_apply ignores solver timeouts and a blocked check cannot look at a
// clock, so a Watchdog thread interrupts the request's Z3 context when its Deadline passes;
// code between solver calls asks expired() itself. One context per request keeps the
// interrupt from reaching anybody else's work.
#pragma once

#include <atomic>
#include <chrono>
#include <cstdint>
#include <stdexcept>
#include <string>

#include <z3++.h>

namespace cbt {

using Clock = std::chrono::steady_clock;

class Deadline {
 public:
  explicit Deadline(std::chrono::milliseconds budget) : start_(Clock::now()), end_(start_ + budget) {}
  bool expired() const { return Clock::now() >= end_; }
  Clock::time_point end() const { return end_; }
  double elapsed_ms() const { return std::chrono::duration<double, std::milli>(Clock::now() - start_).count(); }
  // What is left of the budget, at least a millisecond (a budget for the next step, which then
  // looks at its own deadline).
  std::uint64_t left_ms() const;
  void throw_if_expired() const;  // throws TimeoutError

 private:
  Clock::time_point start_, end_;
};

// The message of a Status::timeout: "no answer within the time budget of N ms".
std::string budget_message(std::uint64_t budget_ms);

// Thrown by engine code when the deadline has passed; solve() turns it into Status::timeout.
struct TimeoutError : std::runtime_error {
  TimeoutError() : std::runtime_error("time budget exhausted") {}
};

// Thrown when the result would exceed a limit; solve() turns it into Status::too_large.
struct TooLargeError : std::runtime_error {
  using std::runtime_error::runtime_error;
};

// The TooLargeError of cubes past max_cubes (too_many_cubes()): where R has a circuit, solve()
// answers with it instead.
struct TooManyCubesError : TooLargeError {
  using TooLargeError::TooLargeError;
};

// Interrupts `ctx` when the deadline passes, unless stopped before. One timer thread of the
// process serves every Watchdog, earliest deadline first, so a solve starts no thread.
class Watchdog {
 public:
  Watchdog(z3::context& ctx, const Deadline& deadline);
  ~Watchdog() { stop(); }
  void stop();                           // the context is not interrupted after this returns
  bool fired() const { return fired_; }  // whether it interrupted the context (final after stop)
  Watchdog(const Watchdog&) = delete;
  Watchdog& operator=(const Watchdog&) = delete;

 private:
  // In this order: the timer may fire it as soon as id_ is given, so the rest is set before.
  z3::context& ctx_;
  Clock::time_point end_;
  std::atomic<bool> fired_{false};
  bool armed_ = true;          // until stop()
  std::uint64_t id_;           // its place among the armed ones, with end_
  friend class WatchdogTimer;  // deadline.cpp: fires it
};

// Runs a solver check and maps "unknown" to TimeoutError when the deadline has passed (an
// interrupt), to std::runtime_error with Z3's reason otherwise.
z3::check_result checked(z3::check_result r, const z3::solver& s, const Deadline& d);

// A solver for pure Boolean problems with Z3's Ctrl-C handler off (it is process-global and not
// thread-safe) and models left uncompacted.
z3::solver boolean_solver(z3::context& ctx);

}  // namespace cbt
