// The slow suite (ctest label "slow", run by CI): what the default suite checks on a sample,
// in full.
#include "tests/exactness.hpp"

namespace cbt::test {
namespace {

TEST(RandomSlow, EliminationEqualsTheSimulatorOn500Trees) { method_equals_the_simulator("elimination", 500); }

}  // namespace
}  // namespace cbt::test
