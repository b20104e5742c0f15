// GET / and its files (server/web_assets.hpp), and the tree POST /validate gives the page to
// draw. The page itself is tested in a browser by tests/browser/playground.cjs.
#include <gtest/gtest.h>

#include "api/response.hpp"
#include "server/web_assets.hpp"
#include "tests/server_support.hpp"

namespace cbt::test {
namespace {

std::string asset_body(std::string_view route, bool gzip) {
  for (const server::WebAsset& a : server::web_assets())
    if (a.route == route) return std::string(gzip ? a.gzip : a.body);
  return "";
}

httplib::Result get(httplib::Client& c, const std::string& path, const std::string& accept_encoding) {
  c.set_decompress(false);  // the bytes as sent
  httplib::Headers headers;
  if (!accept_encoding.empty()) headers.emplace("Accept-Encoding", accept_encoding);
  return c.Get(path, headers);
}

TEST(Page, TheRootServesThePageAsItIsOrGzipped) {
  Running s;
  auto c = s.client();
  auto plain = get(c, "/", "");
  ASSERT_TRUE(plain);
  EXPECT_EQ(plain->status, 200);
  EXPECT_EQ(plain->get_header_value("Content-Type"), "text/html; charset=utf-8");
  EXPECT_FALSE(plain->has_header("Content-Encoding"));
  EXPECT_EQ(plain->body, asset_body("/", false));
  EXPECT_NE(plain->body.find("<title>cbtreq"), std::string::npos);
  EXPECT_EQ(plain->get_header_value("Vary"), "Accept-Encoding");
  EXPECT_EQ(plain->get_header_value("Accept-Ranges"), "none");  // a Range is ignored, so none is offered
  httplib::Headers range{{"Range", "bytes=0-9"}};
  auto ranged = c.Get("/", range);
  ASSERT_TRUE(ranged);
  EXPECT_EQ(ranged->status, 200);
  EXPECT_EQ(ranged->body, asset_body("/", false));
  // nothing the page loads or asks may come from elsewhere
  EXPECT_EQ(plain->get_header_value("Content-Security-Policy").rfind("default-src 'self';", 0), 0u);

  auto gz = get(c, "/", "br, gzip;q=0.8");
  ASSERT_TRUE(gz);
  EXPECT_EQ(gz->status, 200);
  EXPECT_EQ(gz->get_header_value_count("Content-Encoding"), 1u);  // compressed once, by us, not again by httplib
  EXPECT_EQ(gz->get_header_value("Content-Encoding"), "gzip");
  EXPECT_EQ(gz->body, asset_body("/", true));
  ASSERT_GE(gz->body.size(), 2u);
  EXPECT_EQ(static_cast<unsigned char>(gz->body[0]), 0x1f);
  EXPECT_EQ(static_cast<unsigned char>(gz->body[1]), 0x8b);

  for (const char* refused : {"gzip;q=0", "gzip; q=0.000, identity", "identity", "deflate"}) {
    auto r = get(c, "/", refused);
    ASSERT_TRUE(r) << refused;
    EXPECT_FALSE(r->has_header("Content-Encoding")) << refused;
    EXPECT_EQ(r->body, asset_body("/", false)) << refused;
  }
  auto any = get(c, "/", "*");
  ASSERT_TRUE(any);
  EXPECT_EQ(any->get_header_value("Content-Encoding"), "gzip");
}

TEST(Page, ThePlaygroundsFilesOrA404SayingItWasNotBuilt) {
  Running s;
  auto c = s.client();
  const std::string root = get(c, "/", "")->body;
  for (const auto& [path, type] :
       {std::pair{"/app.js", "text/javascript; charset=utf-8"}, {"/app.css", "text/css; charset=utf-8"}}) {
    auto r = get(c, path, "gzip");
    ASSERT_TRUE(r) << path;
    if (server::playground_built()) {
      EXPECT_EQ(r->status, 200) << path;
      EXPECT_EQ(r->get_header_value("Content-Type"), type) << path;
      EXPECT_EQ(r->body, asset_body(path, true)) << path;
      EXPECT_GT(asset_body(path, false).size(), asset_body(path, true).size()) << path;
      EXPECT_NE(root.find(std::string("\"") + (path + 1) + "\""), std::string::npos) << "the page loads " << path;
    } else {
      EXPECT_EQ(r->status, 404) << path;
      EXPECT_NE(r->body.find("without the playground"), std::string::npos) << r->body;
    }
  }
  if (!server::playground_built()) {
    EXPECT_NE(root.find("tools/deps"), std::string::npos) << "says how to build it";
  }
  auto post = c.Post("/", "{}", "application/json");
  ASSERT_TRUE(post);
  EXPECT_EQ(post->status, 405);
  EXPECT_EQ(post->get_header_value("Allow"), "GET");
}

TEST(Page, ValidateGivesTheTreeToDraw) {
  Running s;
  auto c = s.client();
  auto v = c.Post("/validate", paper(), "application/json");
  ASSERT_TRUE(v);
  ASSERT_EQ(v->status, 200) << v->body;
  const json tree = json::parse(v->body)["tree"];
  EXPECT_EQ(json::parse(v->body)["semantics"], "plans");
  EXPECT_EQ(tree["pointer"], "/tree");
  EXPECT_EQ(tree["type"], "sequence");
  ASSERT_EQ(tree["children"].size(), 2u);
  const json& fallback = tree["children"][0];
  EXPECT_EQ(fallback["pointer"], "/tree/children/0");
  EXPECT_EQ(
      fallback["children"][0],
      json::parse(R"({"pointer": "/tree/children/0/children/0", "type": "condition", "condition": "ObjectNear"})"));
  EXPECT_EQ(fallback["children"][1],
            json::parse(R"({"pointer": "/tree/children/0/children/1", "type": "action", "action": "PassObject",
                                                    "pre": ["!ObjectNear"], "post": ["ObjectNear"]})"));
  EXPECT_FALSE(tree["children"][1].contains("children"));

  // XML: each node's line; decorators and thresholds as drawn
  const std::string xml = R"(<root BTCPP_format="4">
  <BehaviorTree ID="Main">
    <Parallel name="both" success_count="1">
      <Inverter>
        <Condition ID="IsNear"/>
      </Inverter>
      <RetryUntilSuccessful num_attempts="3"><Action ID="Grab"/></RetryUntilSuccessful>
    </Parallel>
  </BehaviorTree>
  <TreeNodesModel><Condition ID="IsNear" literal="near"/><Action ID="Grab" pre="near" post="held"/></TreeNodesModel>
</root>)";
  auto x = c.Post("/validate", xml, "application/xml");
  ASSERT_TRUE(x);
  ASSERT_EQ(x->status, 200) << x->body;
  const json xt = json::parse(x->body)["tree"];
  EXPECT_EQ(json::parse(x->body)["semantics"], "execution");
  EXPECT_EQ(xt["line"], 3);
  EXPECT_EQ(xt["name"], "both");
  EXPECT_EQ(xt["success_threshold"], 1);
  EXPECT_EQ(xt["children"][0]["type"], "inverter");
  EXPECT_EQ(xt["children"][0]["children"][0]["pointer"], "/tree/children/0/child");
  EXPECT_EQ(xt["children"][0]["children"][0]["line"], 5);
  EXPECT_EQ(xt["children"][1]["type"], "retry");
  EXPECT_EQ(xt["children"][1]["count"], 3);
  EXPECT_EQ(xt["children"][1]["line"], 7);
}

TEST(Page, TheTreeOfADeepChainIsBuiltWithoutRecursion) {
  std::string doc = R"({"conditions": ["a"], "actions": {"A": {"pre": [], "post": ["a"]}}, "tree": )";
  const int depth = 2000;
  for (int i = 0; i < depth; ++i) doc += R"({"type": "inverter", "child": )";
  doc += R"({"type": "action", "action": "A"})";
  for (int i = 0; i < depth; ++i) doc += "}";
  doc += R"(, "options": {"semantics": "execution"}})";
  api::Limits limits;
  limits.max_depth = depth + 10;
  const api::Parsed parsed = api::parse_request(doc, limits);
  ASSERT_TRUE(parsed.request) << parsed.problem.detail;
  const nlohmann::ordered_json tree = api::drawn_tree(*parsed.request);
  const nlohmann::ordered_json* n = &tree;
  int levels = 0;
  while (n->contains("children")) {
    n = &(*n)["children"][0];
    ++levels;
  }
  EXPECT_EQ(levels, depth);
  EXPECT_EQ((*n)["action"], "A");
}

}  // namespace
}  // namespace cbt::test
