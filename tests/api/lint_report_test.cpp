// cbtreq lint's report (api/lint_report.hpp): one rule per finding code, in the codes' order.
#include <gtest/gtest.h>

#include "api/lint_report.hpp"
#include "core/explain/diagnose.hpp"

namespace cbt {
namespace {

TEST(LintReport, TheRulesAreTheFindingCodesInOrder) {
  const auto& rules = api::finding_rules();
  std::size_t i = 0;
  for (auto code = Finding::Code::unused_action;; code = static_cast<Finding::Code>(static_cast<int>(code) + 1), ++i) {
    ASSERT_LT(i, rules.size());
    EXPECT_EQ(rules[i].code, to_string(code));
    if (code == Finding::Code::single_point_of_failure) break;  // the last code
  }
  ASSERT_EQ(rules.size(), i + 3);  // and the two codes of the document's warnings
  EXPECT_EQ(rules[i + 1].code, "undeclared-condition");
  EXPECT_EQ(rules[i + 2].code, "similar-names");
  EXPECT_EQ(api::severity_of("goal-unreachable"), "error");
  EXPECT_EQ(api::severity_of("dead-node"), "warning");
}

TEST(LintReport, SarifPlacesAFindingAtItsFileAndLine) {
  const nlohmann::ordered_json findings = nlohmann::ordered_json::parse(R"([
    {"pointer": "/tree/children/1", "line": 7, "code": "dead-node", "reason": "r1"},
    {"pointer": "/actions/A", "line": 3, "file": "model.xml", "code": "unused-action", "reason": "r2"},
    {"pointer": "/goal", "code": "goal-unreachable", "reason": "r3"}])");
  const nlohmann::ordered_json log = api::to_sarif(findings, "tree.xml", "9.9.9");
  const auto& results = log["runs"][0]["results"];
  ASSERT_EQ(results.size(), 3u);
  EXPECT_EQ(results[0]["locations"][0]["physicalLocation"]["artifactLocation"]["uri"], "tree.xml");
  EXPECT_EQ(results[0]["locations"][0]["physicalLocation"]["region"]["startLine"], 7);
  EXPECT_EQ(results[1]["locations"][0]["physicalLocation"]["artifactLocation"]["uri"], "model.xml");
  EXPECT_FALSE(results[2]["locations"][0]["physicalLocation"].contains("region"));
  EXPECT_EQ(results[2]["level"], "error");
  EXPECT_EQ(results[2]["message"]["text"], "r3");
  EXPECT_EQ(log["runs"][0]["tool"]["driver"]["version"], "9.9.9");
}

}  // namespace
}  // namespace cbt
