// The options of a document's "options" object, each written once: name, values, default
// (core/model/options.hpp's Options), the server's ceiling, help. The reader (request.cpp), the
// command line's overrides and --help, the OpenAPI schema and the README check of the tests
// are all made from this table.
#pragma once

#include <optional>
#include <string>
#include <string_view>
#include <utility>
#include <vector>

#include <nlohmann/json.hpp>

#include "api/request.hpp"

namespace cbt::api {

struct OptionSpec {
  // flag: a JSON boolean in documents, "true" or "false" on the command line (its choices).
  // bound: an integer from 0, or "unbounded" (the default).
  enum class Kind { choice, positive, flag, bound };
  std::string_view name;  // the member of "options"
  Kind kind;
  std::string_view help;
  std::vector<std::string_view> choices;           // choice, flag: the values accepted
  bool (*set_choice)(Options&, std::string_view);  // choice, flag: false when not one of them
  std::uint64_t Options::*number;                  // positive: the field
  std::uint64_t Limits::*ceiling;                  // positive: the server's cap; larger values are lowered to it
  std::string (*show)(const Options&);             // the value as text
  std::optional<std::uint32_t> Options::*bound = nullptr;  // bound: the field

  std::string flag() const;     // the command line's flag: --timeout-ms for timeout_ms
  std::string allowed() const;  // "\"allsat\" or \"qe\"", or "a positive integer"
};

const std::vector<OptionSpec>& option_specs();
const OptionSpec* find_option(std::string_view name);

// Sets the option from text as the command line gives it; empty on success, else what is
// wrong with the value. A positive value above the ceiling is lowered to it.
std::string set_option(const OptionSpec& spec, Options& options, std::string_view text, const Limits& limits);

// Options given outside the document (the command line, the qe child's effective budget),
// applied over what the document says: (name, text) pairs, the last one of a name winning.
// And the fields "initial_state" and "assume" given outside it (--state, --assume), in place
// of the document's own: read as if the document held them, errors at the pointers they would
// have there (`/initial_state/Door`, `/assume/0/1`).
struct Overrides {
  std::vector<std::pair<std::string, std::string>> values;
  std::optional<std::vector<std::string>> initial_state;        // literals: "Door", "!Locked"
  std::optional<std::vector<std::vector<std::string>>> assume;  // clauses of literals
  void set(std::string name, std::string text);
  // Applies every value; the first error, if any (names not in the table are errors).
  std::string apply(Options& options, const Limits& limits) const;
  // name=value lines; the fields as "initial_state=A,!B" and "assume=A|!B;C". For the qe
  // child, after the parent read them: their literals are names, which hold none of ",|;=".
  std::string to_text() const;
  static bool from_text(std::string_view text, Overrides& out);
};

// The JSON Schema of "options" (the OpenAPI document's, with defaults).
nlohmann::ordered_json options_schema();

}  // namespace cbt::api
