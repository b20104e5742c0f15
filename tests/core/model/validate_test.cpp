// Every model check: status 422, its JSON Pointer and its sentence.
#include "tests/support.hpp"

namespace cbt::test {
namespace {

void expect_model_error(const std::string& json, const std::string& pointer, const std::string& says) {
  api::Problem p = parse_fail(json);
  EXPECT_EQ(p.status, 422) << api::to_body(p);
  EXPECT_EQ(p.id, "model-check-failed");
  ASSERT_FALSE(p.errors.empty()) << api::to_body(p);
  EXPECT_EQ(p.errors[0].pointer, pointer) << api::to_body(p);
  EXPECT_NE(p.errors[0].detail.find(says), std::string::npos) << p.errors[0].detail;
}

const std::string kLeaf = R"("tree": {"type": "action", "action": "A"})";

TEST(Check, PreconditionHoldsBothLiterals) {  // assumption 3, even for an unused action
  expect_model_error(R"({"actions": {"A": {}, "Bad": {"pre": ["c", "d", "!c"]}}, )" + kLeaf + "}", "/actions/Bad/pre/2",
                     "pre holds both 'c' and '!c'");
}

TEST(Check, PostconditionHoldsBothLiterals) {  // assumption 4
  expect_model_error(R"({"actions": {"A": {"post": ["!x", "x"]}}, )" + kLeaf + "}", "/actions/A/post/1",
                     "post holds both '!x' and 'x'");
}

TEST(Check, ParallelChildrenWithConflictingPosts) {  // assumption 5
  expect_model_error(R"({"actions": {"On": {"post": ["L"]}, "Off": {"post": ["!L"]}},
      "tree": {"type": "sequence", "children": [
        {"type": "condition", "condition": "x"},
        {"type": "parallel", "children": [
          {"type": "action", "action": "On"}, {"type": "action", "action": "Off"}]}]}})",
                     "/tree/children/1/children/1", "conflicts with 'L' of action 'On' (child 0)");
}

TEST(Check, ParallelChildThatIsNotALeaf) {
  expect_model_error(R"({"actions": {"A": {}}, "tree": {"type": "parallel", "children": [
        {"type": "action", "action": "A"},
        {"type": "sequence", "children": [{"type": "action", "action": "A"}]}]}})",
                     "/tree/children/1", "must be actions or conditions");
}

TEST(Check, UnknownAction) {
  expect_model_error(R"({"actions": {"PassObject": {}}, "tree": {"type": "sequence", "children": [
        {"type": "action", "action": "Pas"}]}})",
                     "/tree/children/0/action", "unknown action 'Pas'");
}

TEST(Check, EmptyChildren) {
  for (std::string type : {"sequence", "fallback", "parallel"})
    expect_model_error(R"({"tree": {"type": ")" + type + R"(", "children": []}})", "/tree/children",
                       "must not be empty");
}

TEST(Check, GoalWithBothLiterals) {
  expect_model_error(R"({"actions": {"A": {}}, "goal": ["g", "!g"], )" + kLeaf + "}", "/goal/1",
                     "goal holds both 'g' and '!g'");
}

TEST(Check, AllErrorsAtOnce) {
  api::Problem p = parse_fail(R"({"actions": {"A": {"pre": ["c", "!c"], "post": ["d", "!d"]}},
      "tree": {"type": "sequence", "children": [
        {"type": "action", "action": "Nope"}, {"type": "fallback", "children": []}]}})");
  ASSERT_EQ(p.errors.size(), 4u) << api::to_body(p);
  std::vector<std::string> pointers;
  for (auto& e : p.errors) pointers.push_back(e.pointer);
  std::sort(pointers.begin(), pointers.end());
  EXPECT_EQ(pointers, (std::vector<std::string>{"/actions/A/post/1", "/actions/A/pre/1", "/tree/children/0/action",
                                                "/tree/children/1/children"}));
}

}  // namespace
}  // namespace cbt::test
