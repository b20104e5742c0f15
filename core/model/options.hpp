// The options of one solve, with their defaults and ranges: api/ parses "options" against
// these, the CLI overrides them, the server caps them.
#pragma once

#include <cstddef>
#include <cstdint>
#include <optional>
#include <string_view>

namespace cbt {

enum class Engine { allsat, qe };

// What a "successful run" of the tree means. plans: some plan of the tree (section 3.3 of the
// paper) is executable from the initial state. execution: one tick of the tree, as
// BehaviorTree.CPP runs it (core/semantics/tick.hpp), returns Success. compare: both, and where they
// differ (core/explain/compare.hpp); solve() itself takes plans or execution only.
enum class Semantics { plans, execution, compare };

// Which combinations of the may_fail actions' outcomes a successful tick must cover, under the
// execution semantics. nominal: none fails (may_fail is ignored). robust: R holds the states
// from which every combination (of at most max_failures failures) succeeds; possible: some.
enum class OutcomeMode { nominal, robust, possible };

std::string_view to_string(Engine e);
std::string_view to_string(Semantics s);
std::string_view to_string(OutcomeMode o);
std::optional<Engine> engine_from_string(std::string_view s);
std::optional<Semantics> semantics_from_string(std::string_view s);
std::optional<OutcomeMode> outcomes_from_string(std::string_view s);

struct Options {
  Engine engine = Engine::allsat;  // allsat: fast; qe: Z3's quantifier elimination, the reference
  Semantics semantics = Semantics::plans;
  std::uint64_t timeout_ms = 10'000;  // wall-clock budget of the whole solve
  std::uint64_t max_cubes = 10'000;   // most cubes an engine may find before minimization
  std::uint64_t max_witnesses = 100;  // most runs a state check or an explanation lists (core/explain/state_check.hpp)
  bool explain = false;               // with each cube of R, the runs that serve it
  bool diagnose = false;              // with R, the findings about the tree (core/explain/diagnose.hpp)
  // The BehaviorTree.CPP major version whose runtime ticks the tree under the execution
  // semantics (core/semantics/tick.hpp): 4, or 3 (nothing pauses between iterations). A
  // document's XML says it by BTCPP_format unless the option is given; api/ copies it into the
  // model (Model::btcpp_version).
  std::uint8_t btcpp_version = 4;
  // Execution semantics: the outcomes R covers (nominal by default), the most failures of
  // may_fail actions a combination counts (absent: unbounded; each tick of such an action whose
  // pre holds is one outcome), and every action read as may_fail (with its post_fail).
  OutcomeMode outcomes = OutcomeMode::nominal;
  std::optional<std::uint32_t> max_failures;
  bool may_fail_all = false;
  // Execution semantics: with the answer, robust R's size for max_failures 0, 1, 2, ... until it
  // is the unbounded one (core/explain/failure_profile.hpp).
  bool failure_profile = false;
  // api/ only: a document's warnings (a condition used but not declared, names that differ only
  // in case or '_') refused as errors, a 422, instead of answered with.
  bool strict = false;
  // allsat only: per-node summaries (a node's own summary capped at 4,096 pairs, or this if
  // lower) and the backward walk are tried first, and given up for enumeration as soon as a
  // set of the walk holds more rows than this; 0 means enumeration alone. Not on the wire:
  // bench/ and tests/ change it to measure and check each path alone.
  std::size_t summary_limit = 65'536;
};

inline constexpr std::uint64_t kMaxTimeoutMs = 3'600'000;  // ceiling accepted in a document
inline constexpr std::uint64_t kMaxCubesCeiling = 1'000'000;

}  // namespace cbt
