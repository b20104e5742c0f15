// How `cbtreq lint` reports findings for CI (docs/cli.md, "lint"): each code's severity, and the
// findings as SARIF 2.1.0 (what code review tools show on the file's lines).
#pragma once

#include <string>
#include <string_view>
#include <vector>

#include <nlohmann/json.hpp>

namespace cbt::api {

// "error" for a finding that says the tree cannot do its job (goal-unreachable,
// never-returns), "warning" for the others.
std::string_view severity_of(std::string_view code);

// Every finding code, in the order of Finding::Code, then the codes of the document's warnings
// (which lint reports as findings), each with one line saying what it means.
struct FindingRule {
  std::string_view code;
  std::string_view summary;
};
const std::vector<FindingRule>& finding_rules();

// A SARIF 2.1.0 log of `diagnostics` (render_diagnostics()'s array) about `file`: one result per
// finding, at its line (and included file) where it has one, with its pointer as a property.
nlohmann::ordered_json to_sarif(const nlohmann::ordered_json& diagnostics, const std::string& file,
                                std::string_view version);

}  // namespace cbt::api
