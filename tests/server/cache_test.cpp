// The result cache: on its own (least recently used out first, bounded by bytes, counted),
// and its key against the bodies it stands for.
#include <gtest/gtest.h>

#include <nlohmann/json.hpp>

#include "server/cache.hpp"
#include "server/handlers.hpp"

namespace cbt::server {
namespace {

TEST(ResultCache, EvictsLeastRecentlyUsedToStayWithinItsBytes) {
  ResultCache c(30);  // each entry below costs 1 (key) + 9 (body) = 10 bytes
  c.insert("a", {"aaaaaaaaa", 1});
  c.insert("b", {"bbbbbbbbb", 2});
  c.insert("c", {"ccccccccc", 3});
  EXPECT_EQ(c.counts().bytes, 30u);
  ASSERT_TRUE(c.find("a"));  // a is now the most recent; b the least
  c.insert("d", {"ddddddddd", 4});
  EXPECT_FALSE(c.find("b"));
  auto a = c.find("a");
  ASSERT_TRUE(a);
  EXPECT_EQ(a->body, "aaaaaaaaa");
  EXPECT_EQ(a->cubes, 1);
  EXPECT_TRUE(c.find("c"));
  EXPECT_TRUE(c.find("d"));
  ResultCache::Counts n = c.counts();
  EXPECT_EQ(n.entries, 3u);
  EXPECT_EQ(n.bytes, 30u);
  EXPECT_EQ(n.evictions, 1u);
  EXPECT_EQ(n.hits, 4u);
  EXPECT_EQ(n.misses, 1u);
}

TEST(ResultCache, AnEntryLargerThanTheWholeCacheIsNotKept) {
  ResultCache c(8);
  c.insert("k", {"123456789", 0});
  EXPECT_FALSE(c.find("k"));
  EXPECT_EQ(c.counts().entries, 0u);
  EXPECT_EQ(c.counts().bytes, 0u);
}

TEST(ResultCache, ASecondInsertOfAKeyKeepsTheFirst) {
  ResultCache c(100);
  c.insert("k", {"first", 0});
  c.insert("k", {"second", 0});
  EXPECT_EQ(c.find("k")->body, "first");
  EXPECT_EQ(c.counts().entries, 1u);
}

}  // namespace
}  // namespace cbt::server

// The key of the result cache (api::canonical_form) against the bodies themselves: of every
// two requests below, which differ in one field or several (the tree, node names, XML lines
// and the input form, initial_state absent, empty or set, the goal, the assumption, each
// option), either the keys differ or the bodies do not (stats aside: they time the solve).
namespace cbt::server {
namespace {

// The body with every "stats" member left out.
nlohmann::json without_stats(nlohmann::json j) {
  if (j.is_object()) {
    j.erase("stats");
    for (auto& [k, v] : j.items()) v = without_stats(v);
  } else if (j.is_array()) {
    for (auto& v : j) v = without_stats(v);
  }
  return j;
}

std::string json_tree(const std::string& first_name, const std::string& kind) {
  return R"({"type": ")" + kind + R"(", "name": ")" + first_name + R"(", "children": [
    {"type": "condition", "condition": "Door", "name": "open?"},
    {"type": "action", "action": "Open"}]})";
}

std::string xml_tree(int blank_lines, const std::string& first_name) {
  return std::string(static_cast<std::size_t>(blank_lines), '\n') +
         "<root BTCPP_format=\"4\">\n<BehaviorTree ID=\"Main\">\n<Fallback name=\"" + first_name +
         "\">\n<Condition ID=\"IsDoor\" name=\"open?\"/>\n<Action ID=\"Open\"/>\n</Fallback>\n</BehaviorTree>\n"
         "<TreeNodesModel>\n<Action ID=\"Open\" pre=\"!Door\" post=\"Door\"/>\n"
         "<Condition ID=\"IsDoor\" literal=\"Door\"/>\n</TreeNodesModel>\n</root>\n";
}

std::vector<std::string> request_family() {
  const std::vector<std::string> states = {"", R"("initial_state": {}, )", R"("initial_state": {"Door": false}, )"};
  const std::vector<std::string> options = {"{}",
                                            R"({"explain": true})",
                                            R"({"diagnose": true})",
                                            R"({"explain": true, "max_witnesses": 1})",
                                            R"({"semantics": "execution"})",
                                            R"({"semantics": "execution", "explain": true})",
                                            R"({"timeout_ms": 5000})",
                                            R"({"max_cubes": 1})"};
  std::vector<std::string> docs;
  for (const std::string& state : states)
    for (const std::string& opts : options) {
      for (const auto& [name, kind] : std::vector<std::pair<std::string, std::string>>{
               {"enter", "fallback"}, {"go in", "fallback"}, {"enter", "sequence"}})
        docs.push_back(R"({"actions": {"Open": {"pre": ["!Door"], "post": ["Door"]}}, )" + state + R"("tree": )" +
                       json_tree(name, kind) + R"(, "options": )" + opts + "}");
      docs.push_back(R"({"actions": {"Open": {"pre": ["!Door"], "post": ["Door"]}}, "goal": ["Door"], )" + state +
                     R"("tree": )" + json_tree("enter", "fallback") + R"(, "options": )" + opts + "}");
      docs.push_back(R"({"actions": {"Open": {"pre": ["!Door"], "post": ["Door"]}}, "assume": [["!Door"]], )" + state +
                     R"("tree": )" + json_tree("enter", "fallback") + R"(, "options": )" + opts + "}");
      for (int shift : {0, 6})
        for (const char* name : {"enter", "go in"}) {
          nlohmann::json doc = nlohmann::json::parse("{" + state + R"("options": )" + opts + "}");
          doc["btcpp_xml"] = xml_tree(shift, name);
          docs.push_back(doc.dump());
        }
    }
  return docs;
}

TEST(CacheKey, RequestsWithOneKeyHaveOneBody) {
  const std::vector<std::string> docs = request_family();
  std::vector<std::string> keys, bodies;
  for (const std::string& doc : docs) {
    const api::Parsed parsed = api::parse_request(doc, {});
    ASSERT_TRUE(parsed.request) << doc << "\n" << parsed.problem.detail;
    keys.push_back(api::canonical_form(*parsed.request));
    const Reply r = handle_requirements(doc, {});
    ASSERT_TRUE(r.status == 200 || r.status == 422) << doc << "\n" << r.body;
    bodies.push_back(without_stats(nlohmann::json::parse(r.body)).dump());
  }
  std::size_t shared = 0;
  for (std::size_t i = 0; i < docs.size(); ++i)
    for (std::size_t j = i + 1; j < docs.size(); ++j) {
      if (keys[i] != keys[j]) continue;
      ++shared;
      EXPECT_EQ(bodies[i], bodies[j]) << "one key, two bodies:\n" << docs[i] << "\n" << docs[j];
    }
  // The family holds requests that share a key (a timeout, a name no run shows, XML lines where
  // nothing names a node): the test compares bodies, not only keys that all differ.
  EXPECT_GT(shared, 20u);
}

// The two faults of the first key: an empty initial_state beside none, and the same XML six
// lines down (or the JSON it stands for) under explain.
TEST(CacheKey, AnEmptyStateAndShiftedLinesAreOtherRequests) {
  auto key = [](const std::string& doc) {
    const api::Parsed p = api::parse_request(doc, {});
    EXPECT_TRUE(p.request) << doc;
    return p.request ? api::canonical_form(*p.request) : std::string();
  };
  const std::string tree = R"("tree": )" + json_tree("enter", "fallback");
  const std::string actions = R"({"actions": {"Open": {"pre": ["!Door"], "post": ["Door"]}}, )";
  for (const char* opts : {R"({"explain": true})", R"({"diagnose": true})"})
    EXPECT_NE(key(actions + R"("initial_state": {}, )" + tree + R"(, "options": )" + opts + "}"),
              key(actions + tree + R"(, "options": )" + opts + "}"))
        << opts;
  auto xml = [](int shift) {
    nlohmann::json doc = {{"btcpp_xml", xml_tree(shift, "enter")}, {"options", {{"explain", true}}}};
    return doc.dump();
  };
  EXPECT_NE(key(xml(0)), key(xml(6)));
  EXPECT_NE(key(xml(0)), key(actions + tree + R"(, "options": {"explain": true}})"));
}

}  // namespace
}  // namespace cbt::server
