// `cbtreq render`: the pictures of the tree (api/render.hpp), read back as a user's tools read
// them: the SVG as XML (every node, its box, what is highlighted), the DOT by Graphviz's dot
// (tests/CMakeLists.txt runs that where dot is found), and README's picture up to date.
#include <pugixml.hpp>

#include <cctype>
#include <cstdio>
#include <fstream>
#include <map>

#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

#include "api/document_writer.hpp"
#include "api/render.hpp"
#include "api/response.hpp"
#include "bench/generators.hpp"
#include "tests/run_support.hpp"
#include "tests/support.hpp"

namespace cbt::test {
namespace {

const std::string kBin = CBTREQ_BIN;
const std::string kSource = CBTREQ_SOURCE_DIR;

struct SvgNode {
  double left, width, y;
  std::string stroke, fill, badge;
};

// The SVG's nodes by pointer: the box, the outline's colours, the badge text.
std::map<std::string, SvgNode> svg_nodes(const std::string& svg) {
  pugi::xml_document doc;
  const pugi::xml_parse_result parsed = doc.load_buffer(svg.data(), svg.size());
  EXPECT_TRUE(parsed) << parsed.description() << " at " << parsed.offset << ": " << svg.substr(0, 300);
  std::map<std::string, SvgNode> out;
  for (pugi::xml_node g = doc.document_element().child("g"); g; g = g.next_sibling("g")) {
    const char* pointer = g.attribute("data-pointer").value();
    if (!*pointer) continue;
    SvgNode n{};
    EXPECT_EQ(std::sscanf(g.attribute("data-box").value(), "%lf %lf", &n.left, &n.width), 2);
    EXPECT_EQ(std::sscanf(g.attribute("transform").value(), "translate(0,%lf)", &n.y), 1);
    const pugi::xml_node outline = g.child("rect") ? g.child("rect") : g.child("path");
    n.stroke = outline.attribute("stroke").value();
    n.fill = outline.attribute("fill").value();
    const pugi::xml_node text = g.child("text");
    if (text && text.next_sibling("text")) n.badge = text.next_sibling("text").child_value();
    out[pointer] = n;
  }
  return out;
}

TEST(Render, TheReadmePictureIsUpToDate) {
  const Outcome r = run("cd " + kSource + " && " + kBin + " render examples/paper.json --cube 1");
  ASSERT_EQ(r.exit_code, 0) << r.err;
  EXPECT_EQ(r.out, slurp(kSource + "/docs/paper-cube1.svg"))
      << "regenerate: cbtreq render examples/paper.json --cube 1 > docs/paper-cube1.svg";
}

TEST(Render, ACubesPlanIsLitAndNumbered) {
  const Outcome r = run(kBin + " render " + kSource + "/examples/paper.json --cube 1");
  ASSERT_EQ(r.exit_code, 0) << r.err;
  const auto nodes = svg_nodes(r.out);
  ASSERT_EQ(nodes.size(), 5u);
  EXPECT_EQ(nodes.at("/tree/children/0/children/1").badge, "1");  // PassObject, then UseObject
  EXPECT_EQ(nodes.at("/tree/children/1").badge, "2");
  EXPECT_EQ(nodes.at("/tree/children/1").stroke, "#1f6fd1");
  EXPECT_EQ(nodes.at("/tree/children/0/children/0").stroke, "#b3861e") << "the condition is not in this plan";
  EXPECT_NE(r.out.find("R = ObjectFunctioning  (plans semantics)"), std::string::npos);
  EXPECT_NE(r.out.find("cube 1: ObjectFunctioning — plan 1 of 2, from !ObjectNear &amp; ObjectFunctioning"),
            std::string::npos);
}

TEST(Render, AFailingStateMarksTheFailingNode) {
  // plans: the alternative's leaf whose precondition is false
  Outcome r = run(kBin + " render " + kSource + "/examples/paper.json --state '!ObjectFunctioning'");
  ASSERT_EQ(r.exit_code, 0) << r.err;
  auto nodes = svg_nodes(r.out);
  EXPECT_EQ(nodes.at("/tree/children/1").badge, "✗ ObjectFunctioning");
  EXPECT_EQ(nodes.at("/tree/children/1").stroke, "#c0392b");
  EXPECT_NE(r.out.find("state !ObjectFunctioning: fails (counterexample !ObjectNear &amp; !ObjectFunctioning)"),
            std::string::npos);
  // execution: the run, each ticked node with its status, the last false literal marked
  r = run(kBin + " render " + kSource +
          "/examples/paper.json --semantics execution --state '!ObjectNear,!ObjectFunctioning'");
  ASSERT_EQ(r.exit_code, 0) << r.err;
  nodes = svg_nodes(r.out);
  EXPECT_EQ(nodes.at("/tree/children/0/children/0").fill, "#f5c6c0") << "ObjectNear failed";
  EXPECT_EQ(nodes.at("/tree/children/0/children/1").fill, "#bfe6c9") << "PassObject succeeded";
  EXPECT_EQ(nodes.at("/tree/children/1").badge, "✗ ObjectFunctioning");
  // a state that holds: its run lit, nothing failing
  r = run(kBin + " render " + kSource + "/examples/paper.json --semantics execution --state ObjectFunctioning");
  ASSERT_EQ(r.exit_code, 0) << r.err;
  EXPECT_NE(r.out.find(": holds"), std::string::npos);
  EXPECT_EQ(r.out.find("#c0392b"), std::string::npos);
}

TEST(Render, DotHasEveryNodeAndEdge) {
  const Outcome r = run(kBin + " render --format dot " + kSource + "/examples/exec_explain.json --cube 2");
  ASSERT_EQ(r.exit_code, 0) << r.err;
  EXPECT_EQ(r.out.rfind("digraph cbt {", 0), 0u);
  const api::Request req = parse_ok(slurp(kSource + "/examples/exec_explain.json"));
  std::size_t nodes = 0, edges = 0, lit = 0;
  std::istringstream lines(r.out);
  for (std::string line; std::getline(lines, line);) {
    if (line.find(" -> ") != std::string::npos)
      ++edges;
    else if (line.size() > 3 && line.rfind("  n", 0) == 0 && std::isdigit(static_cast<unsigned char>(line[3])))
      ++nodes;
    if (line.find("penwidth=3") != std::string::npos) ++lit;
  }
  EXPECT_EQ(nodes, req.model.nodes.size());
  EXPECT_EQ(edges, req.model.nodes.size() - 1);
  EXPECT_GT(lit, 0u);
}

// Names holding characters XML cannot hold (C0 controls but tab, newline, return; and DEL) are
// drawn as their control pictures: the SVG stays well-formed XML (no such byte in it) and the
// name readable.
TEST(Render, ControlCharactersInNamesKeepTheSvgWellFormed) {
  const std::string doc = R"({"actions": {"Open": {"pre": ["!Door"], "post": ["Door"]}},
    "tree": {"type": "fallback", "name": "a\u0001b\u001f\u007f\t<&>\"", "children": [
      {"type": "condition", "condition": "Door", "name": "\u0000nul"}, {"type": "action", "action": "Open"}]}})";
  const std::string file = testing::TempDir() + "cbtreq-render-controls.json";
  std::ofstream(file) << doc;
  const Outcome r = run(kBin + " render " + file);
  ASSERT_EQ(r.exit_code, 0) << r.err << r.out;
  for (unsigned char c : r.out) EXPECT_TRUE(c >= 0x20 || c == '\n' || c == '\t') << "byte " << static_cast<int>(c);
  EXPECT_EQ(r.out.find('\x7f'), std::string::npos);
  EXPECT_NE(r.out.find("a\xE2\x90\x81"
                       "b\xE2\x90\x9F\xE2\x90\xA1\t&lt;&amp;&gt;&quot;"),
            std::string::npos)
      << r.out;
  EXPECT_NE(r.out.find("\xE2\x90\x80nul"), std::string::npos);
  EXPECT_EQ(svg_nodes(r.out).size(), 3u);
  std::remove(file.c_str());
}

TEST(Render, UsageErrors) {
  const std::string paper = kSource + "/examples/paper.json";
  for (const std::string& args :
       {"--cube 2 " + paper, "--cube 0 " + paper, "--cube x " + paper, "--format png " + paper,
        "--cube 1 --state ObjectNear " + paper, "--semantics compare --cube 1 " + paper, "--bogus " + paper}) {
    const Outcome r = run(kBin + " render " + args);
    EXPECT_EQ(r.exit_code, 2) << args << "\n" << r.out << r.err;
    EXPECT_FALSE(r.err.empty()) << args;
  }
  const Outcome compare = run(kBin + " render --semantics compare " + kSource + "/examples/exec_fallback_effects.json");
  ASSERT_EQ(compare.exit_code, 0) << compare.err;
  EXPECT_NE(compare.out.find("only plans: p &amp; !q &amp; r"), std::string::npos) << compare.out;
}

// The layout of random trees: no two nodes of a level overlap, children keep their order, and
// a parent stands over its children (between the first's centre and the last's).
TEST(Render, NodesOfALevelNeverOverlapAndParentsStandOverTheirChildren) {
  bench::RandomParams p;
  p.btcpp_share = 0.3;
  for (std::uint32_t seed = 1; seed <= 60; ++seed) {
    const Model m = bench::random_tree(seed, p);
    nlohmann::json doc = api::to_document(m);
    doc["options"] = {{"semantics", "execution"}};  // the random trees have decorators
    const api::Request req = parse_ok(doc.dump());
    const nlohmann::ordered_json answer = {
        {"requirements", {{"formula", "x"}, {"dnf", nlohmann::ordered_json::array()}}}, {"semantics", "execution"}};
    const auto nodes = svg_nodes(api::render_picture(api::drawn_tree(req), answer, {}));
    ASSERT_EQ(nodes.size(), m.nodes.size()) << seed;
    std::map<double, std::vector<SvgNode>> levels;
    for (const auto& [pointer, n] : nodes) levels[n.y].push_back(n);
    for (auto& [y, level] : levels) {
      std::sort(level.begin(), level.end(), [](const SvgNode& a, const SvgNode& b) { return a.left < b.left; });
      for (std::size_t i = 1; i < level.size(); ++i)
        EXPECT_GE(level[i].left, level[i - 1].left + level[i - 1].width + 13.9) << "seed " << seed << " level " << y;
    }
    const std::vector<std::string> pointers = api::node_pointers(m);
    for (NodeId id = 0; id < m.nodes.size(); ++id) {
      const auto& children = m.nodes[id].children;
      if (children.empty()) continue;
      const SvgNode& parent = nodes.at(pointers[id]);
      const SvgNode& first = nodes.at(pointers[children.front()]);
      const SvgNode& last = nodes.at(pointers[children.back()]);
      const double centre = parent.left + parent.width / 2;
      EXPECT_GE(centre, first.left + first.width / 2 - 0.11) << "seed " << seed << " " << pointers[id];
      EXPECT_LE(centre, last.left + last.width / 2 + 0.11) << "seed " << seed << " " << pointers[id];
      for (std::size_t k = 1; k < children.size(); ++k)
        EXPECT_LT(nodes.at(pointers[children[k - 1]]).left, nodes.at(pointers[children[k]]).left) << seed;
    }
  }
}

}  // namespace
}  // namespace cbt::test
