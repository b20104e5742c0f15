#include "api/lint_report.hpp"

#include <algorithm>

namespace cbt::api {

const std::vector<FindingRule>& finding_rules() {
  static const std::vector<FindingRule> rules = {
      {"unused-action", "an action defined that no node uses"},
      {"unused-condition", "a condition nothing mentions"},
      {"unreachable-child", "a node never ticked although its parent is"},
      {"dead-node", "a node that no succeeding run (or plan) is made with"},
      {"always-fails", "a condition false, or an action's precondition false, wherever it is ticked"},
      {"always-succeeds", "a condition true wherever it is ticked: it tests nothing"},
      {"goal-unreachable", "the tree succeeds from no allowed state (R is false)"},
      {"never-returns", "from some states the root returns RUNNING forever"},
      {"round-robin-last-succeeds",
       "a RoundRobin without wrap_around whose last child can succeed: Nav2 returns "
       "Failure then"},
      {"recovery-never-helps", "a fallback or recovery branch whose removal leaves robust R unchanged"},
      {"single-point-of-failure", "a may_fail action whose one failure breaks every state of nominal R"},
      // the document's warnings (api/request.hpp, Warning)
      {"undeclared-condition", "a condition used but not declared in \"conditions\": a typo, most often"},
      {"similar-names", "two names that differ only in case or '_'"},
  };
  return rules;
}

std::string_view severity_of(std::string_view code) {
  return code == "goal-unreachable" || code == "never-returns" ? "error" : "warning";
}

nlohmann::ordered_json to_sarif(const nlohmann::ordered_json& diagnostics, const std::string& file,
                                std::string_view version) {
  nlohmann::ordered_json rules = nlohmann::ordered_json::array();
  for (const FindingRule& r : finding_rules())
    rules.push_back({{"id", std::string(r.code)},
                     {"shortDescription", {{"text", std::string(r.summary)}}},
                     {"defaultConfiguration", {{"level", std::string(severity_of(r.code))}}}});
  nlohmann::ordered_json results = nlohmann::ordered_json::array();
  for (const auto& d : diagnostics) {
    const std::string code = d["code"].get<std::string>();
    nlohmann::ordered_json location = {
        {"physicalLocation",
         {{"artifactLocation", {{"uri", d.contains("file") ? d["file"].get<std::string>() : file}}}}}};
    if (d.contains("line")) location["physicalLocation"]["region"] = {{"startLine", d["line"]}};
    const auto rule = std::find_if(finding_rules().begin(), finding_rules().end(),
                                   [&](const FindingRule& r) { return r.code == code; });
    results.push_back({{"ruleId", code},
                       {"ruleIndex", rule - finding_rules().begin()},
                       {"level", std::string(severity_of(code))},
                       {"message", {{"text", d["reason"].get<std::string>()}}},
                       {"locations", nlohmann::ordered_json::array({location})},
                       {"properties", {{"pointer", d["pointer"]}}}});
  }
  return {{"$schema", "https://json.schemastore.org/sarif-2.1.0.json"},
          {"version", "2.1.0"},
          {"runs",
           nlohmann::ordered_json::array(
               {{{"tool",
                  {{"driver", {{"name", "cbtreq"}, {"version", std::string(version)}, {"rules", std::move(rules)}}}}},
                 {"results", std::move(results)}}})}};
}

}  // namespace cbt::api
