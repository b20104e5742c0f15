// A request written as its JSON document (api/document_writer.hpp) reads back as the same
// request: model (conditions in the same order), options, initial state, node names and
// warnings; for random trees of both semantics and every example, JSON and XML.
#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>
#include <random>
#include <sstream>

#include "api/btcpp_xml.hpp"
#include "api/document_writer.hpp"
#include "api/option_table.hpp"
#include "server/handlers.hpp"
#include "tests/support.hpp"

namespace cbt::test {
namespace {

// Every part of a request the document says, field by field.
void expect_same(const api::Request& a, const api::Request& b, const std::string& where) {
  SCOPED_TRACE(where);
  const Model &m = a.model, &n = b.model;
  EXPECT_EQ(m.conditions, n.conditions);
  EXPECT_EQ(a.declared_conditions, b.declared_conditions);
  ASSERT_EQ(m.actions.size(), n.actions.size());
  for (std::size_t i = 0; i < m.actions.size(); ++i) {
    const Action &x = m.actions[i], &y = n.actions[i];
    EXPECT_TRUE(x.name == y.name && x.pre == y.pre && x.post == y.post && x.may_fail == y.may_fail &&
                x.post_fail == y.post_fail)
        << "action " << i << ": " << x.name << " / " << y.name;
  }
  ASSERT_EQ(m.nodes.size(), n.nodes.size());
  for (std::size_t i = 0; i < m.nodes.size(); ++i) {
    const Node &x = m.nodes[i], &y = n.nodes[i];
    EXPECT_TRUE(x.type == y.type && x.action == y.action && x.lit == y.lit && x.children == y.children &&
                x.count == y.count && x.wrap_around == y.wrap_around && x.success_threshold == y.success_threshold &&
                x.failure_threshold == y.failure_threshold)
        << "node " << i;
  }
  EXPECT_EQ(m.goal, n.goal);
  EXPECT_EQ(m.assume, n.assume);
  EXPECT_EQ(m.btcpp_version, n.btcpp_version);
  for (const api::OptionSpec& spec : api::option_specs())
    EXPECT_EQ(spec.show(a.options), spec.show(b.options)) << spec.name;
  EXPECT_EQ(a.initial_state, b.initial_state);
  EXPECT_EQ(a.node_names, b.node_names);
  ASSERT_EQ(a.warnings.size(), b.warnings.size());
  for (std::size_t i = 0; i < a.warnings.size(); ++i)
    EXPECT_TRUE(a.warnings[i].code == b.warnings[i].code && a.warnings[i].pointer == b.warnings[i].pointer &&
                a.warnings[i].detail == b.warnings[i].detail && a.warnings[i].suggestion == b.warnings[i].suggestion)
        << "warning " << i << ": " << a.warnings[i].detail << " / " << b.warnings[i].detail;
  EXPECT_EQ(a.warnings_left_out, b.warnings_left_out);
}

void expect_round_trip(const std::string& body, const std::string& where) {
  const api::Parsed first = api::parse_request(body, {});
  ASSERT_TRUE(first.request) << where << "\n" << api::to_body(first.problem);
  const std::string written = api::to_document(*first.request).dump(2);
  const api::Parsed back = api::parse_request(written, {});
  ASSERT_TRUE(back.request) << where << "\n" << written << "\n" << api::to_body(back.problem);
  expect_same(*first.request, *back.request, where + "\n" + written);
  // and written again, the same text; its size known before it is written
  EXPECT_EQ(api::to_document(*back.request).dump(2), written) << where;
  EXPECT_EQ(api::indented_bytes(api::to_document(*back.request)), written.size()) << where;
}

// The i-th random document: a tree of either semantics, names on some nodes, sometimes a
// partial declaration of the conditions (warnings), an assumption, a goal, a state, options.
std::string random_document(std::uint32_t i) {
  const bool execution = i % 2 == 1;
  Model m = execution ? larger_execution_tree(i % 300) : small_random_tree(4100, i, 40);
  std::mt19937 rng(i);
  if (execution)
    for (Action& a : m.actions)
      if (rng() % 2) {
        a.may_fail = true;
        if (rng() % 2) a.post_fail = {Lit{static_cast<CondId>(rng() % m.conditions.size()), rng() % 2 == 0}};
      }
  if (rng() % 3 == 0) m.assume = random_assumption(m, rng);
  if (rng() % 3 == 0) m.goal = {Lit{static_cast<CondId>(rng() % m.conditions.size()), rng() % 2 == 0}};
  nlohmann::ordered_json doc = api::to_document(m);
  // Declare the first conditions only (the others, where used, are warnings); the state and
  // the assumption then name declared ones.
  std::size_t known = m.conditions.size();
  if (m.assume.empty() && rng() % 4 == 0) {
    known = rng() % m.conditions.size();
    if (known == 0)
      doc.erase("conditions");
    else
      doc["conditions"] = std::vector<std::string>(m.conditions.begin(), m.conditions.begin() + known);
  }
  std::vector<nlohmann::ordered_json*> nodes{&doc["tree"]};  // a name on every third node
  for (std::size_t k = 0; k < nodes.size(); ++k) {
    nlohmann::ordered_json& node = *nodes[k];
    if (k % 3 == 0) node["name"] = "n" + std::to_string(k);
    if (node.contains("child")) nodes.push_back(&node["child"]);
    if (node.contains("children"))
      for (auto& c : node["children"]) nodes.push_back(&c);
  }
  if (known > 0 && rng() % 3 == 0) doc["initial_state"] = {{m.conditions[rng() % known], rng() % 2 == 0}};
  nlohmann::ordered_json options = {{"semantics", execution ? "execution" : "plans"}};
  if (rng() % 2) options["max_witnesses"] = 7;
  if (execution && rng() % 2) {
    options["outcomes"] = rng() % 2 ? "robust" : "possible";
    options["max_failures"] = rng() % 3;
  }
  if (execution && rng() % 3 == 0) options["btcpp_version"] = 3;
  if (rng() % 4 == 0) options["timeout_ms"] = 999'999'999;  // lowered to the ceiling
  doc["options"] = options;
  return doc.dump();
}

TEST(DocumentWriter, RandomRequestsReadBackTheSame) {
  for (std::uint32_t i = 0; i < 400; ++i) expect_round_trip(random_document(i), "document " + std::to_string(i));
}

TEST(DocumentWriter, EveryExampleReadsBackTheSameJsonOrXml) {
  int read = 0;
  for (const auto& e : std::filesystem::directory_iterator(CBTREQ_SOURCE_DIR "/examples")) {
    const std::string path = e.path().string();
    if (path.ends_with(".expected.json") || !(path.ends_with(".json") || path.ends_with(".xml"))) continue;
    std::ifstream in(path);
    std::stringstream text;
    text << in.rdbuf();
    const std::string body = path.ends_with(".xml") ? nlohmann::json{{"btcpp_xml", text.str()}}.dump() : text.str();
    expect_round_trip(body, path);
    ++read;
  }
  EXPECT_GE(read, 40);
}

TEST(DocumentWriter, WritesTheDefaultsOutAndKeepsTheDeclaredConditionsOnly) {
  const api::Request r = parse_ok(R"({"conditions": ["A"], "actions": {"Go": {"pre": ["A", "b"]}},
    "tree": {"type": "action", "action": "Go", "name": "go"}, "options": {"engine": "allsat", "max_failures": "unbounded"}})");
  EXPECT_EQ(api::to_document(r).dump(), R"({"conditions":["A"],"actions":{"Go":{"pre":["A","b"],"post":[]}},)"
                                        R"("tree":{"type":"action","action":"Go","name":"go"}})");
}

// A deep tree's indentation grows with nodes x depth: the export measures it first, and past the
// reply limit answers 422 instead of writing it.
TEST(DocumentWriter, AnExportPastTheReplyLimitIsRefusedBeforeItIsWritten) {
  nlohmann::json tree = {{"type", "condition"}, {"condition", "A"}};
  for (int i = 0; i < 300; ++i) tree = {{"type", "sequence"}, {"children", {tree}}};
  const std::string doc = nlohmann::json{{"tree", tree}}.dump();
  const api::Parsed p = api::parse_request(doc, {});
  ASSERT_TRUE(p.request) << api::to_body(p.problem);
  const std::uint64_t bytes = api::indented_bytes(api::to_document(*p.request)) + 1;
  api::Limits limits;
  limits.max_reply_bytes = bytes;
  const server::Reply fits = server::handle_export(doc, limits, server::ExportFormat::json);
  ASSERT_EQ(fits.status, 200) << fits.body;
  EXPECT_EQ(fits.body.size(), bytes);
  limits.max_reply_bytes = bytes - 1;
  const server::Reply refused = server::handle_export(doc, limits, server::ExportFormat::json);
  EXPECT_EQ(refused.status, 422);
  EXPECT_NE(refused.body.find(std::to_string(bytes)), std::string::npos) << refused.body;
}

}  // namespace
}  // namespace cbt::test
