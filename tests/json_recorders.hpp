// Two recorders of a JSON text's events, as lines: one for api/json_events.hpp, one for
// nlohmann's SAX parser, so that the two parsers can be compared (tests/api/json_events_test.cpp,
// tests/fuzz/fuzz_json.cpp).
#pragma once

#include <cstdio>
#include <cstdlib>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include "api/json_events.hpp"

namespace cbt::test {

inline std::string shown(double v) {
  char buf[40];
  std::snprintf(buf, sizeof buf, "%.17g", v + 0.0);  // -0 as 0: nlohmann reads "-0" as the integer 0
  return buf;
}

// Events as one line each; a number by its value (an integer that fits 64 unsigned bits
// exactly, any other as a double).
struct Recorder {
  std::vector<std::string> events;
  std::size_t position = 0;
  std::string message;
  void null() { events.push_back("null"); }
  void boolean(bool v) { events.push_back(v ? "true" : "false"); }
  void number(const api::JsonNumber& n) {
    events.push_back(n.is_count ? "u" + std::to_string(n.count)
                                : "d" + shown(std::strtod(std::string(n.text).c_str(), nullptr)));
  }
  void string(std::string_view s) { events.push_back("s" + std::string(s)); }
  void key(std::string_view s) { events.push_back("k" + std::string(s)); }
  void start_object() { events.push_back("{"); }
  void end_object() { events.push_back("}"); }
  void start_array() { events.push_back("["); }
  void end_array() { events.push_back("]"); }
  void malformed(std::size_t at, std::string what) {
    position = at;
    message = std::move(what);
  }
};

struct NlohmannRecorder : nlohmann::json_sax<nlohmann::json> {
  std::vector<std::string> events;
  bool null() override { return events.push_back("null"), true; }
  bool boolean(bool v) override { return events.push_back(v ? "true" : "false"), true; }
  bool number_integer(number_integer_t v) override {
    return events.push_back("d" + shown(static_cast<double>(v))), true;
  }
  bool number_unsigned(number_unsigned_t v) override { return events.push_back("u" + std::to_string(v)), true; }
  bool number_float(number_float_t v, const string_t&) override { return events.push_back("d" + shown(v)), true; }
  bool string(string_t& s) override { return events.push_back("s" + s), true; }
  bool binary(binary_t&) override { return false; }
  bool start_object(std::size_t) override { return events.push_back("{"), true; }
  bool key(string_t& s) override { return events.push_back("k" + s), true; }
  bool end_object() override { return events.push_back("}"), true; }
  bool start_array(std::size_t) override { return events.push_back("["), true; }
  bool end_array() override { return events.push_back("]"), true; }
  bool parse_error(std::size_t, const std::string&, const nlohmann::detail::exception&) override { return false; }
};

// Whether both parsers accept `text` with the same events, or both refuse it. nlohmann's
// parser takes a NUL byte for the end of the input; ours refuses it where it stands, so a text
// with one must be refused.
inline bool parsers_agree(const std::string& text, Recorder& ours) {
  const bool accepted = api::parse_json(text, ours);
  if (text.find('\0') != std::string::npos) return !accepted;
  NlohmannRecorder theirs;
  if (accepted != nlohmann::json::sax_parse(text, &theirs)) return false;
  return !accepted || ours.events == theirs.events;
}

}  // namespace cbt::test
