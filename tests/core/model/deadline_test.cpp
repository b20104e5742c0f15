// Deadlines and the watchdog that interrupts a Z3 check when one passes.
#include <gtest/gtest.h>

#include <chrono>
#include <filesystem>
#include <memory>
#include <string>
#include <thread>
#include <vector>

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

// The threads of this process, from /proc.
std::size_t threads() {
  std::size_t n = 0;
  for ([[maybe_unused]] const auto& e : std::filesystem::directory_iterator("/proc/self/task")) ++n;
  return n;
}

// One timer thread serves every watchdog: many at once, each with its own deadline, each fires
// at its own and not before, those stopped in time never; and they start no thread of their own.
TEST(Watchdog, ManyAtOnceEachFiresAtItsOwnDeadline) {
  {  // the timer thread exists from the first watchdog on
    z3::context ctx;
    Watchdog started(ctx, Deadline(60s));
  }
  const std::size_t before = threads();
  std::vector<std::unique_ptr<z3::context>> contexts;
  std::vector<std::unique_ptr<Watchdog>> dogs;
  std::vector<Deadline> deadlines;
  for (int i = 0; i < 40; ++i) deadlines.emplace_back(std::chrono::milliseconds(i % 2 ? 60'000 : 20 + 10 * i));
  for (int i = 0; i < 40; ++i) {
    contexts.push_back(std::make_unique<z3::context>());
    dogs.push_back(std::make_unique<Watchdog>(*contexts.back(), deadlines[i]));
  }
  EXPECT_EQ(threads(), before);
  for (int i = 0; i < 40; i += 2) {  // the even ones pass their deadlines in turn
    while (!deadlines[i].expired()) std::this_thread::sleep_for(1ms);
    for (int tries = 0; tries < 1000 && !dogs[i]->fired(); ++tries) std::this_thread::sleep_for(1ms);
    EXPECT_TRUE(dogs[i]->fired()) << i;
    for (int j = i + 2; j < 40; j += 2) {
      const bool fired = dogs[j]->fired();  // read first: a watchdog fires only past its deadline
      EXPECT_TRUE(!fired || deadlines[j].expired()) << j << " fired before its deadline";
    }
  }
  for (int i = 1; i < 40; i += 2) {
    dogs[i]->stop();
    EXPECT_FALSE(dogs[i]->fired()) << i;
  }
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
