// The request reader's JSON parser (api/json_events.hpp) against nlohmann's: the same texts
// accepted, the same events for them, on hand-made edge cases, every example and seeded
// mutations of them; and its own error positions and words.
#include <gtest/gtest.h>

#include <cstdio>
#include <filesystem>
#include <fstream>
#include <random>
#include <sstream>

#include "tests/json_recorders.hpp"

namespace cbt::test {
namespace {

void expect_same_as_nlohmann(const std::string& text) {
  Recorder ours;
  ASSERT_TRUE(parsers_agree(text, ours)) << "'" << text << "': " << ours.message;
  if (!ours.message.empty()) {
    EXPECT_GE(ours.position, 1u) << text;
    EXPECT_LE(ours.position, text.size() + 1) << text;
  }
}

const char* const kEdgeCases[] = {
    "",
    " ",
    "\t\r\n ",
    "1",
    "-",
    "-0",
    "0",
    "01",
    "-01",
    "1.",
    "1.5",
    ".5",
    "1e",
    "1e+",
    "1e-2",
    "1E5",
    "1e400",
    "-1e400",
    "1e-400",
    "18446744073709551615",
    "18446744073709551616",
    "-9223372036854775808",
    "-9223372036854775809",
    "123456789012345678901234567890",
    "+1",
    "0x10",
    "1 2",
    "[1,]",
    "[,1]",
    "[1 2]",
    "{,}",
    "{\"a\"}",
    "{\"a\":}",
    "{\"a\":1,}",
    "{\"a\" 1}",
    "{1:2}",
    "{\"a\":1 \"b\":2}",
    "[]",
    "{}",
    "[[]]",
    "[{}]",
    "{\"\":\"\"}",
    "[true,false,null]",
    "tru",
    "nul",
    "falsey",
    "True",
    "\"\\u0000\"",
    "\"\\ud800\"",
    "\"\\ud800\\udc00\"",
    "\"\\udbff\\udfff\"",
    "\"\\udc00\"",
    "\"\\ud800\\u0041\"",
    "\"\\ud800x\"",
    "\"\\u12\"",
    "\"\\u12G4\"",
    "\"\\x\"",
    "\"\\/\\b\\f\\n\\r\\t\\\"\\\\\"",
    "\"\x7f\"",
    "\"\t\"",
    "\"\x01\"",
    "\"abc",
    "\"abc\\",
    "\"\\",
    "\xef\xbb\xbf{}",
    "\xef\xbb\xbf",
    "\xef\xbb",
    "\xef\xbb\xbf\xef\xbb\xbf{}",
    "\"\xc3\xa9\"",
    "\"\xc3\"",
    "\"\xc3x\"",
    "\"\xe2\x82\xac\"",
    "\"\xe2\x82\"",
    "\"\xed\x9f\xbf\"",
    "\"\xed\xa0\x80\"",
    "\"\xf0\x9f\x98\x80\"",
    "\"\xf0\x8f\xbf\xbf\"",
    "\"\xf4\x8f\xbf\xbf\"",
    "\"\xf4\x90\x80\x80\"",
    "\"\xf5\x80\x80\x80\"",
    "\"\xc0\xaf\"",
    "\"\xc1\xbf\"",
    "\"\xe0\x9f\xbf\"",
    "\"\xff\"",
    "\xff",
    "{\"a\":[1,{\"b\":null}],\"c\":\"d\"}",
    "[1]x",
    "{}}",
    "[1]]",
    "[\"a\"\"b\"]",
    "  [ 1 , 2 ]  ",
    "-a",
    "1.e3",
    "1.0e",
    "[-]",
    "\"\\u00e9\\u20AC\"",
};

TEST(JsonEvents, EdgeCasesAsNlohmann) {
  for (const char* text : kEdgeCases) expect_same_as_nlohmann(text);
}

std::vector<std::string> example_texts() {
  std::vector<std::string> out;
  for (const auto& e : std::filesystem::directory_iterator(CBTREQ_SOURCE_DIR "/examples")) {
    if (e.path().extension() != ".json") continue;
    std::ifstream in(e.path());
    std::stringstream s;
    s << in.rdbuf();
    out.push_back(s.str());
  }
  return out;
}

TEST(JsonEvents, EveryExampleAsNlohmann) {
  const std::vector<std::string> texts = example_texts();
  ASSERT_GE(texts.size(), 20u);
  for (const std::string& text : texts) expect_same_as_nlohmann(text);
}

// Each example with bytes replaced, inserted or deleted, seeded: mostly malformed texts.
TEST(JsonEvents, MutatedExamplesAsNlohmann) {
  const std::vector<std::string> texts = example_texts();
  const std::string bytes = "{}[]:,\"\\ u0123456789abcdefABCDEF.eE+-tfnrl\x01\x7f\x80\xbf\xc3\xe2\xed\xf0\xf4\xff";
  std::mt19937 rng(20261217);
  for (int round = 0; round < 4000; ++round) {
    std::string text = texts[rng() % texts.size()];
    for (int edits = 1 + static_cast<int>(rng() % 3); edits > 0; --edits) {
      const std::size_t at = rng() % (text.size() + 1);
      const char b = bytes[rng() % bytes.size()];
      switch (rng() % 3) {
        case 0:
          if (at < text.size()) text[at] = b;
          break;
        case 1: text.insert(text.begin() + static_cast<std::ptrdiff_t>(at), b); break;
        default:
          if (at < text.size()) text.erase(at, 1 + rng() % 8);
          break;
      }
    }
    expect_same_as_nlohmann(text);
  }
}

Recorder refused(const std::string& text) {
  Recorder r;
  EXPECT_FALSE(api::parse_json(text, r)) << text;
  return r;
}

// The position is the offending byte's offset + 1, or the size + 1 at the end of the text.
TEST(JsonEvents, ErrorsNameTheOffendingByte) {
  struct Case {
    std::string text;
    std::size_t position;
    std::string says;
  };
  const Case cases[] = {
      {"{\"a\": }", 7, "unexpected '}'; expected a value"},
      {"{\"a\": 1", 8, "unexpected end of input; expected ',' or '}'"},
      {"[1 2]", 4, "expected ',' or ']'"},
      {"{\"a\" 1}", 6, "expected ':'"},
      {"{1}", 2, "expected a key (a string in double quotes) or '}'"},
      {"{\"a\":1,}", 8, "expected a key (a string in double quotes)"},
      {"[tru]", 5, "invalid literal"},
      {"[-]", 3, "expected a digit after '-'"},
      {"1.", 3, "expected a digit after '.'"},
      {"1e+", 4, "expected a digit in the exponent"},
      {"[1e400]", 2, "number overflow parsing '1e400'"},
      {"\"a\tb\"", 3, "control character U+0009 must be escaped"},
      {"\"\\q\"", 3, "'\\q' is no escape"},
      {"\"\\u12x4\"", 6, "four hex digits"},
      {"\"\\udc00\"", 2, "a low surrogate \\uDC00 alone"},
      {"\"\\ud800\"", 2, "the high surrogate \\uD800 must be followed by a low one"},
      {"\"\xe2\x82\"", 4, "ill-formed UTF-8 byte"},
      {"\"\xed\xa0\x80\"", 3, "ill-formed UTF-8 byte"},
      {"\"\xc0\xaf\"", 2, "ill-formed UTF-8 byte"},
      {"\"abc", 5, "unexpected end of input in a string"},
      {"{} x", 4, "unexpected 'x' after the document; expected end of input"},
      {std::string("{}\0x", 4), 3, "a NUL byte; a JSON text has none"},
      {std::string("[\"a\0\"]", 6), 4, "a NUL byte; a JSON text has none"},
      {"", 1, "unexpected end of input; expected a value"},
  };
  for (const Case& c : cases) {
    const Recorder r = refused(c.text);
    EXPECT_EQ(r.position, c.position) << c.text;
    EXPECT_NE(r.message.find(c.says), std::string::npos) << c.text << ": " << r.message;
  }
}

// A string with escapes is decoded; one without is a view into the text itself.
TEST(JsonEvents, StringsWithoutEscapesAreViewsOfTheText) {
  struct Views {
    const char* begin;
    const char* end;
    std::vector<bool> inside;
    std::vector<std::string> strings;
    void null() {}
    void boolean(bool) {}
    void number(const api::JsonNumber&) {}
    void string(std::string_view s) {
      inside.push_back(s.data() >= begin && s.data() + s.size() <= end);
      strings.emplace_back(s);
    }
    void key(std::string_view s) { string(s); }
    void start_object() {}
    void end_object() {}
    void start_array() {}
    void end_array() {}
    void malformed(std::size_t, std::string) {}
  };
  const std::string text = R"({"plain": "a\nb", "x\u00e9": "ok"})";
  Views v{text.data(), text.data() + text.size(), {}, {}};
  ASSERT_TRUE(api::parse_json(text, v));
  EXPECT_EQ(v.strings, (std::vector<std::string>{"plain", "a\nb", "x\xc3\xa9", "ok"}));
  EXPECT_EQ(v.inside, (std::vector<bool>{true, false, false, true}));
}

// 1,000,000 levels of nesting are read without recursion (the request reader bounds them
// long before; the parser itself must not need the stack).
TEST(JsonEvents, DeepNestingNeedsNoStack) {
  const std::size_t depth = 1'000'000;
  const std::string text = std::string(depth, '[') + std::string(depth, ']');
  struct Depth {
    std::size_t now = 0, most = 0;
    void null() {}
    void boolean(bool) {}
    void number(const api::JsonNumber&) {}
    void string(std::string_view) {}
    void key(std::string_view) {}
    void start_object() {}
    void end_object() {}
    void start_array() { most = std::max(most, ++now); }
    void end_array() { --now; }
    void malformed(std::size_t, std::string) {}
  } d;
  ASSERT_TRUE(api::parse_json(text, d));
  EXPECT_EQ(d.most, depth);
  EXPECT_EQ(d.now, 0u);
}

}  // namespace
}  // namespace cbt::test
