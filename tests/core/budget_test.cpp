// Time and size budgets of the phases that have no solver to interrupt: the summaries, the
// minimizer, the factoring of the formula and the SMT-LIB writer. Each must stop on its own
// once the budget is spent, with a timeout (or a size error), never a partial answer. The
// bounds asserted are loose on purpose (machines are shared and noisy; bench/RESULTS.md has
// the measured lateness): they catch a phase that ignores the clock, not a slow machine.
#include <algorithm>
#include <chrono>

#include "core/encode/encoding.hpp"
#include "tests/support.hpp"

namespace cbt::test {
namespace {

using Clock = std::chrono::steady_clock;

// How late a timeout may be here: a sanitizer build is an unoptimized one, many times slower
// between two looks at the clock (ThreadSanitizer's run on a busy CI machine was 2 ms past a
// 1 s slack).
constexpr std::chrono::milliseconds kSlack{1'000 * std::min(kSlowdown, 10)};

// A fallback of k sequences [x_i, (y_i | z_i)]: 2k prime cubes over 3k conditions, a large
// answer that the summaries, the minimizer and factor() all have to work through.
std::string wide_answer(int k, std::uint64_t timeout_ms) {
  std::string json = R"({"tree": {"type": "fallback", "children": [)";
  for (int i = 0; i < k; ++i) {
    const std::string n = std::to_string(i);
    json += std::string(i ? "," : "") + R"({"type": "sequence", "children": [{"type": "condition", "condition": "x)" +
            n + R"("}, {"type": "fallback", "children": [{"type": "condition", "condition": "y)" + n +
            R"("}, {"type": "condition", "condition": "z)" + n + R"("}]}]})";
  }
  return json + R"(]}, "options": {"max_cubes": 100000, "timeout_ms": )" + std::to_string(timeout_ms) + "}}";
}

// R of a chain of 4 fallbacks has 16 primes: every engine and path of both semantics stops
// at max_cubes 3, none keeps going until the time budget: with the size error under plans,
// with R's circuit under execution.
TEST(Budget, EveryPathStopsAtMaxCubes) {
  for (const char* semantics : {"plans", "execution"}) {
    const api::Request r = parse_ok(fallback_chain_document(
        4, std::string(R"({"max_cubes": 3, "timeout_ms": 60000, "semantics": ")") + semantics + "\"}"));
    const bool execution = std::string(semantics) == "execution";
    for (const Method& method : every_method(r.options)) {
      const Result res = solve(r.model, method.options);
      EXPECT_EQ(res.status, execution ? Status::solved : Status::too_large)
          << semantics << " " << method.name << ": " << res.message;
      EXPECT_EQ(res.requirements.circuit.has_value(), execution) << method.name;
    }
  }
}

// 3,000 sequences are about 1.1 s of work in a Release build, so the 300 ms budget runs out on
// any machine (1,500 took 0.29 s on an idle one, and sometimes finished within it).
TEST(Budget, ALargeAnswerStopsAtItsBudget) {
  api::Request req = parse_ok(wide_answer(3000, 300));
  auto started = Clock::now();
  Result res = solve(req.model, req.options);
  auto took = Clock::now() - started;
  EXPECT_EQ(res.status, Status::timeout);
  EXPECT_TRUE(res.requirements.dnf.empty());
  EXPECT_LT(took, std::chrono::milliseconds(300) + kSlack) << "a phase ignored the clock";
}

TEST(Budget, ALargeAnswerWithTimeIsExact) {
  api::Request req = parse_ok(wide_answer(40, 60'000));
  Result res = solve(req.model, req.options);
  ASSERT_EQ(res.status, Status::solved) << res.message;
  EXPECT_EQ(res.requirements.dnf.size(), 80u);
  for (std::uint64_t s = 0; s < 64; ++s) {
    std::vector<bool> state(req.model.conditions.size());
    for (std::size_t c = 0; c < state.size(); ++c) state[c] = ((s * 0x9e3779b97f4a7c15ULL) >> (c % 61)) & 1;
    EXPECT_EQ(evaluate(res.requirements.formula, state), evaluate(res.requirements.dnf, state));
  }
}

TEST(Budget, TheEncodingHasASizeCapAndABudget) {
  api::Request req = parse_ok(wide_answer(30, 60'000));
  SmtlibResult small = encode_smtlib(req.model, 60'000, 4096);
  EXPECT_EQ(small.status, Status::too_large);
  EXPECT_NE(small.message.find("larger than 4096 bytes"), std::string::npos) << small.message;
  EXPECT_TRUE(small.script.empty());
  SmtlibResult whole = encode_smtlib(req.model, 60'000, std::size_t(1) << 30);
  ASSERT_EQ(whole.status, Status::solved);
  EXPECT_NE(whole.script.find("(check-sat)"), std::string::npos);
  SmtlibResult late = encode_smtlib(req.model, 0, std::size_t(1) << 30);
  EXPECT_EQ(late.status, Status::timeout);
  EXPECT_TRUE(late.script.empty());
}

// A tree whose paper form passes kMaxEncodeSize is refused before any term is built (a
// sequence of 300 actions over 200 conditions: about 842,000 terms, 441 MB and 10 s to build).
TEST(Budget, AnEncodingTooLargeIsRefusedUpFront) {
  std::string actions, children;
  for (int i = 0; i < 300; ++i) {
    const std::string a = "A" + std::to_string(i);
    actions += (i ? "," : "") + std::string("\"") + a + R"(": {"pre": ["c)" + std::to_string(i % 200) +
               R"("], "post": ["!c)" + std::to_string((i + 1) % 200) + R"("]})";
    children += (i ? "," : "") + std::string(R"({"type": "action", "action": ")") + a + "\"}";
  }
  api::Request req =
      parse_ok(R"({"actions": {)" + actions + R"(}, "tree": {"type": "sequence", "children": [)" + children + "]}}");
  ASSERT_GT(paper_size_estimate(req.model), kMaxEncodeSize);
  auto started = Clock::now();
  SmtlibResult r = encode_smtlib(req.model, 60'000, std::size_t(1) << 30);
  EXPECT_EQ(r.status, Status::too_large);
  EXPECT_NE(r.message.find("at most 400000"), std::string::npos) << r.message;
  EXPECT_LT(Clock::now() - started, kSlack);
}

}  // namespace
}  // namespace cbt::test
