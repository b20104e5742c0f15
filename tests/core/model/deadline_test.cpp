// Deadlines and the watchdog that interrupts a Z3 check when one passes.
#include <gtest/gtest.h>

#include <chrono>
#include <string>
#include <thread>

#include "core/model/deadline.hpp"

namespace cbt {
namespace {

using namespace std::chrono_literals;

// Pigeonhole: n + 1 pigeons in n holes, unsatisfiable and hard for resolution, so a check of
// it runs far past the budgets below unless it is interrupted.
void add_pigeonhole(z3::solver& s, int n) {
  z3::context& ctx = s.ctx();
  auto in = [&](int p, int h) { return ctx.bool_const(("p" + std::to_string(p) + "h" + std::to_string(h)).c_str()); };
  for (int p = 0; p <= n; ++p) {
    z3::expr_vector some(ctx);
    for (int h = 0; h < n; ++h) some.push_back(in(p, h));
    s.add(z3::mk_or(some));
  }
  for (int h = 0; h < n; ++h)
    for (int p = 0; p <= n; ++p)
      for (int q = p + 1; q <= n; ++q) s.add(!in(p, h) || !in(q, h));
}

TEST(Deadline, ExpiresAtItsBudgetAndThrowsTimeoutThen) {
  Deadline soon(50ms);
  EXPECT_FALSE(soon.expired());
  EXPECT_NO_THROW(soon.throw_if_expired());
  std::this_thread::sleep_for(60ms);
  EXPECT_TRUE(soon.expired());
  EXPECT_THROW(soon.throw_if_expired(), TimeoutError);
  EXPECT_GE(soon.elapsed_ms(), 50.0);
}

TEST(Watchdog, InterruptsACheckThatOutlivesTheDeadline) {
  z3::context ctx;
  z3::solver s = boolean_solver(ctx);
  add_pigeonhole(s, 14);
  Deadline d(200ms);
  Watchdog w(ctx, d);
  const z3::check_result r = s.check();
  w.stop();
  EXPECT_TRUE(w.fired());
  EXPECT_EQ(r, z3::unknown);
  EXPECT_THROW(checked(r, s, d), TimeoutError);
}

TEST(Watchdog, StoppedInTimeItLeavesTheContextAlone) {
  z3::context ctx;
  z3::solver s = boolean_solver(ctx);
  Deadline d(60s);
  {
    Watchdog w(ctx, d);
    s.add(ctx.bool_const("x"));
    EXPECT_EQ(checked(s.check(), s, d), z3::sat);
    w.stop();
    EXPECT_FALSE(w.fired());
  }
  s.add(!ctx.bool_const("x"));
  EXPECT_EQ(checked(s.check(), s, d), z3::unsat);
}

TEST(Checked, AnUnknownBeforeTheDeadlineIsAnErrorWithZ3sReason) {
  z3::context ctx;
  z3::solver s = boolean_solver(ctx);
  z3::params p(ctx);
  p.set("max_conflicts", 1u);  // gives up at once: unknown, though no deadline passed
  s.set(p);
  add_pigeonhole(s, 8);
  Deadline d(60s);
  const z3::check_result r = s.check();
  ASSERT_EQ(r, z3::unknown);
  try {
    checked(r, s, d);
    FAIL() << "no error";
  } catch (const TimeoutError&) {
    FAIL() << "taken for a timeout";
  } catch (const std::runtime_error& e) {
    EXPECT_NE(std::string(e.what()).find("unknown"), std::string::npos) << e.what();
  }
}

}  // namespace
}  // namespace cbt
