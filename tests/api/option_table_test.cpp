// The one table of options (api/option_table.hpp) and of serve's settings: the reader, the
// command line, the OpenAPI schema and docs/ (input-format.md, http.md) all say what the tables say.
#include <gtest/gtest.h>

#include <fstream>
#include <regex>
#include <sstream>

#include <nlohmann/json.hpp>

#include "api/openapi.hpp"
#include "api/option_table.hpp"
#include "server/config.hpp"
#include "tests/support.hpp"

namespace cbt::test {
namespace {

std::string doc(const std::string& path) {
  std::ifstream in(std::string(CBTREQ_SOURCE_DIR) + "/" + path);
  std::stringstream s;
  s << in.rdbuf();
  return s.str();
}

std::string unquoted(std::string s) {
  s.erase(std::remove(s.begin(), s.end(), '`'), s.end());
  return s;
}

TEST(OptionTable, TheDocumentedTableListsEveryOptionWithItsDefaultAndCeiling) {
  const std::string all = doc("docs/input-format.md");
  const std::size_t head = all.find("| option | values | default |");
  ASSERT_NE(head, std::string::npos);
  const std::string text = all.substr(head, all.find("\n\n", head) - head);
  const std::regex row(R"(\n  \| `([a-z_]+)` \| ([^|\n]*) \| ([^|\n]*) \|)");
  std::map<std::string, std::pair<std::string, std::string>> rows;
  for (auto it = std::sregex_iterator(text.begin(), text.end(), row); it != std::sregex_iterator(); ++it)
    rows[(*it)[1]] = {(*it)[2], unquoted((*it)[3])};
  const Options defaults;
  const api::Limits limits;
  for (const api::OptionSpec& s : api::option_specs()) {
    const std::string name(s.name);
    ASSERT_TRUE(rows.count(name)) << "docs/input-format.md's options table has no row for " << name;
    EXPECT_EQ(rows[name].second, s.show(defaults)) << name;
    if (s.ceiling) {
      EXPECT_NE(rows[name].first.find(std::to_string(limits.*s.ceiling)), std::string::npos) << name;
    }
    for (std::string_view c : s.choices) EXPECT_NE(rows[name].first.find(std::string(c)), std::string::npos) << name;
    rows.erase(name);
  }
  EXPECT_TRUE(rows.empty()) << "docs/input-format.md lists an option the table does not have: " << rows.begin()->first;
}

TEST(OptionTable, TheDocumentedTableListsEveryServeFlagWithItsVariableAndDefault) {
  const std::string text = doc("docs/http.md");
  const std::regex row(R"(\n\| `(--[a-z-]+)` \| `(CBTREQ_[A-Z_]+)` \| ([^|\n]*) \|)");
  std::map<std::string, std::pair<std::string, std::string>> rows;
  for (auto it = std::sregex_iterator(text.begin(), text.end(), row); it != std::sregex_iterator(); ++it)
    rows[(*it)[1]] = {(*it)[2], (*it)[3]};
  for (const server::FlagInfo& f : server::serve_flags()) {
    ASSERT_TRUE(rows.count(f.flag)) << "docs/http.md's serve table has no row for " << f.flag;
    EXPECT_EQ(rows[f.flag].first, f.env);
    const std::string cell = rows[f.flag].second;
    EXPECT_EQ(cell.substr(0, cell.find(' ')), f.default_text) << f.flag;
    rows.erase(f.flag);
  }
  EXPECT_TRUE(rows.empty()) << "docs/http.md lists a flag serve does not have: " << rows.begin()->first;
}

TEST(OptionTable, TheOpenApiSchemaTakesItsOptionsFromTheTable) {
  const auto doc = nlohmann::json::parse(api::openapi_document());
  const auto& options = doc["components"]["schemas"]["Cbt"]["properties"]["options"]["properties"];
  const Options defaults;
  ASSERT_EQ(options.size(), api::option_specs().size());
  for (const api::OptionSpec& s : api::option_specs()) {
    const auto& p = options[std::string(s.name)];
    if (s.number) {
      EXPECT_EQ(p["default"], defaults.*s.number) << s.name;
    } else if (s.kind == api::OptionSpec::Kind::flag) {
      EXPECT_EQ(p["type"], "boolean") << s.name;
      EXPECT_EQ(p["default"], s.show(defaults) == "true") << s.name;
    } else {
      EXPECT_EQ(p["default"], s.show(defaults)) << s.name;
    }
  }
}

TEST(OptionTable, TheReaderNamesTheValuesAnOptionTakes) {
  api::Problem p = parse_fail(R"({"tree": {"type": "condition", "condition": "a"},
                                  "options": {"engine": "fast", "max_cubes": 0, "colour": 1}})");
  std::map<std::string, std::string> errors;
  const auto doc = nlohmann::json::parse(api::to_body(p));
  for (const auto& e : doc["errors"]) errors[e["pointer"].get<std::string>()] = e["detail"].get<std::string>();
  ASSERT_EQ(errors.size(), 3u) << api::to_body(p);
  EXPECT_EQ(errors["/options/engine"], R"(engine must be "allsat" or "qe")");
  EXPECT_EQ(errors["/options/max_cubes"], "must be a positive integer");
  EXPECT_EQ(errors["/options/colour"], "unknown field 'colour'");
}

TEST(OptionTable, OverridesApplyLastWinsAndTravelAsText) {
  api::Overrides o;
  o.set("engine", "qe");
  o.set("timeout_ms", "999999999");
  o.set("engine", "allsat");
  api::Overrides back;
  ASSERT_TRUE(api::Overrides::from_text(o.to_text(), back));
  Options options;
  EXPECT_EQ(back.apply(options, api::Limits{}), "");
  EXPECT_EQ(options.engine, Engine::allsat);
  EXPECT_EQ(options.timeout_ms, api::Limits{}.max_timeout_ms);  // lowered to the ceiling
  api::Overrides bad;
  bad.set("max_cubes", "-1");
  EXPECT_EQ(bad.apply(options, api::Limits{}), "max_cubes must be a positive integer");
  EXPECT_FALSE(api::Overrides::from_text("engine", back));
}

// The fields given outside the document (cbtreq's --state and --assume) stand in for the
// document's own, errors and all, and reach the qe child as text.
TEST(OptionTable, FieldOverridesStandForTheDocumentsFields) {
  using Clauses = std::vector<std::vector<std::string>>;
  const std::string doc = R"({"conditions": ["A", "B"], "tree": {"type": "condition", "condition": "A"},
                              "initial_state": 3, "assume": [["A", "B"], "nope"]})";
  EXPECT_FALSE(api::parse_request(doc, api::Limits{}).request);  // the document's own fields are wrong
  api::Overrides o;
  o.initial_state = {"A", "!B"};
  o.assume = Clauses{{"A", "!B"}, {"B"}};
  api::Parsed p = api::parse_request(doc, api::Limits{}, o);
  ASSERT_TRUE(p.request) << api::to_body(p.problem);
  EXPECT_EQ(*p.request->initial_state, (Cube{{0, true}, {1, false}}));
  EXPECT_EQ(p.request->model.assume, (std::vector<Clause>{{{0, true}, {1, false}}, {{1, true}}}));

  api::Overrides back;
  ASSERT_TRUE(api::Overrides::from_text(o.to_text(), back));
  EXPECT_EQ(back.initial_state, o.initial_state);
  EXPECT_EQ(back.assume, o.assume);

  // errors at the pointers the fields would give them
  auto first_error = [&](const api::Overrides& given) {
    const api::Parsed bad = api::parse_request(doc, api::Limits{}, given);
    EXPECT_FALSE(bad.request);
    return bad.problem.errors.empty() ? std::pair<std::string, std::string>{}
                                      : std::pair{bad.problem.errors[0].pointer, bad.problem.errors[0].detail};
  };
  api::Overrides twice;
  twice.initial_state = {"A", "!A"};
  twice.assume = Clauses{{"A"}};
  EXPECT_EQ(first_error(twice),
            (std::pair<std::string, std::string>{"/initial_state/A", "'A' occurs more than once in this object"}));
  api::Overrides unknown;
  unknown.initial_state = {"Nowhere"};
  unknown.assume = Clauses{{"A"}};
  EXPECT_EQ(first_error(unknown).first, "/initial_state/Nowhere");
  api::Overrides bad_literal;
  bad_literal.assume = Clauses{{"A", "no-name"}};
  bad_literal.initial_state = std::vector<std::string>{};
  EXPECT_EQ(first_error(bad_literal).first, "/assume/0/1");
}

}  // namespace
}  // namespace cbt::test
