#include "api/option_table.hpp"

#include <algorithm>
#include <charconv>

#include "api/text.hpp"

namespace cbt::api {
namespace {

template <class E, std::optional<E> (*parse)(std::string_view), E Options::*field>
bool set_enum(Options& o, std::string_view v) {
  const std::optional<E> e = parse(v);
  if (e) o.*field = *e;
  return e.has_value();
}

template <bool Options::*field>
bool set_flag(Options& o, std::string_view v) {
  if (v != "true" && v != "false") return false;
  o.*field = v == "true";
  return true;
}

bool set_outcomes(Options& o, std::string_view v) {
  return set_enum<OutcomeMode, outcomes_from_string, &Options::outcomes>(o, v);
}

// A bound as text, into `into`: "unbounded", or an integer from 0 to 2^32 - 1; false for
// anything else.
bool set_bound(std::optional<std::uint32_t>& into, std::string_view text) {
  if (text == "unbounded") {
    into.reset();
    return true;
  }
  std::uint32_t n = 0;
  const auto [end, ec] = std::from_chars(text.data(), text.data() + text.size(), n);
  if (text.empty() || ec != std::errc() || end != text.data() + text.size()) return false;
  into = n;
  return true;
}

bool set_version(Options& o, std::string_view v) {
  if (v != "3" && v != "4") return false;
  o.btcpp_version = v == "3" ? 3 : 4;
  return true;
}

}  // namespace

// A table of rows, one per option: exempt from the function size limit (tools/complexity).
// NOLINTNEXTLINE(readability-function-size)
const std::vector<OptionSpec>& option_specs() {
  static const std::vector<OptionSpec> table = {
      {"engine",
       OptionSpec::Kind::choice,
       "allsat: summaries, then projected model enumeration (fast); qe: Z3's quantifier elimination (the reference)",
       {"allsat", "qe"},
       set_enum<Engine, engine_from_string, &Options::engine>,
       nullptr,
       nullptr,
       [](const Options& o) { return std::string(to_string(o.engine)); }},
      {"semantics",
       OptionSpec::Kind::choice,
       "plans: some plan of the tree runs (the paper's semantics); execution: one tick of the tree, as "
       "BehaviorTree.CPP runs it, succeeds; compare: both, and the states where they differ",
       {"plans", "execution", "compare"},
       set_enum<Semantics, semantics_from_string, &Options::semantics>,
       nullptr,
       nullptr,
       [](const Options& o) { return std::string(to_string(o.semantics)); }},
      {"timeout_ms",
       OptionSpec::Kind::positive,
       "time budget of the request in milliseconds, from its arrival",
       {},
       nullptr,
       &Options::timeout_ms,
       &Limits::max_timeout_ms,
       [](const Options& o) { return std::to_string(o.timeout_ms); }},
      {"max_cubes",
       OptionSpec::Kind::positive,
       "the most cubes the engine may find before minimization",
       {},
       nullptr,
       &Options::max_cubes,
       &Limits::max_cubes,
       [](const Options& o) { return std::to_string(o.max_cubes); }},
      {"max_witnesses",
       OptionSpec::Kind::positive,
       "the most runs the check of \"initial_state\" lists",
       {},
       nullptr,
       &Options::max_witnesses,
       &Limits::max_witnesses,
       [](const Options& o) { return std::to_string(o.max_witnesses); }},
      {"explain",
       OptionSpec::Kind::flag,
       "with each cube of R, the plans or runs that serve it",
       {"true", "false"},
       set_flag<&Options::explain>,
       nullptr,
       nullptr,
       [](const Options& o) { return std::string(o.explain ? "true" : "false"); }},
      {"diagnose",
       OptionSpec::Kind::flag,
       "findings about the tree: dead and unreachable nodes, tests that test nothing, unused definitions (plans or "
       "execution semantics)",
       {"true", "false"},
       set_flag<&Options::diagnose>,
       nullptr,
       nullptr,
       [](const Options& o) { return std::string(o.diagnose ? "true" : "false"); }},
      {"btcpp_version",
       OptionSpec::Kind::choice,
       "execution semantics: the BehaviorTree.CPP major version whose runtime ticks the tree: 4 (Repeat, "
       "RetryUntilSuccessful and SequenceWithMemory return RUNNING between iterations and the root is ticked "
       "again) or 3 (they loop within one tick); XML: its BTCPP_format unless given",
       {"4", "3"},
       set_version,
       nullptr,
       nullptr,
       [](const Options& o) { return std::to_string(o.btcpp_version); }},
      {"outcomes",
       OptionSpec::Kind::choice,
       "execution semantics: which outcomes of the may_fail actions R covers: nominal (none fails), robust (R: "
       "the states from which every combination of outcomes succeeds), possible (some combination)",
       {"nominal", "robust", "possible"},
       set_outcomes,
       nullptr,
       nullptr,
       [](const Options& o) { return std::string(to_string(o.outcomes)); }},
      {"max_failures",
       OptionSpec::Kind::bound,
       "robust and possible: only combinations with at most this many failures of may_fail actions count "
       "(each failed tick one)",
       {},
       nullptr,
       nullptr,
       nullptr,
       [](const Options& o) { return o.max_failures ? std::to_string(*o.max_failures) : std::string("unbounded"); },
       &Options::max_failures},
      {"may_fail_all",
       OptionSpec::Kind::flag,
       "robust, possible and failure_profile: every action may fail (with its post_fail), as if the model said "
       "may_fail",
       {"true", "false"},
       set_flag<&Options::may_fail_all>,
       nullptr,
       nullptr,
       [](const Options& o) { return std::string(o.may_fail_all ? "true" : "false"); }},
      {"failure_profile",
       OptionSpec::Kind::flag,
       "execution semantics: with the answer, k_profile: the share of the allowed states in robust R for "
       "max_failures 0, 1, 2, ... until it is the unbounded answer (at most 8)",
       {"true", "false"},
       set_flag<&Options::failure_profile>,
       nullptr,
       nullptr,
       [](const Options& o) { return std::string(o.failure_profile ? "true" : "false"); }},
      {"strict",
       OptionSpec::Kind::flag,
       "the document's warnings (a condition used but not declared in \"conditions\", names that differ only in "
       "case or '_') are errors: a 422 instead of an answer",
       {"true", "false"},
       set_flag<&Options::strict>,
       nullptr,
       nullptr,
       [](const Options& o) { return std::string(o.strict ? "true" : "false"); }},
  };
  return table;
}

const OptionSpec* find_option(std::string_view name) {
  for (const OptionSpec& s : option_specs())
    if (s.name == name) return &s;
  return nullptr;
}

std::string OptionSpec::flag() const {
  std::string f = "--" + std::string(name);
  std::replace(f.begin(), f.end(), '_', '-');
  return f;
}

std::string OptionSpec::allowed() const {
  if (kind == Kind::positive) return "a positive integer";
  if (kind == Kind::bound) return "an integer from 0 or \"unbounded\"";
  if (kind == Kind::flag) return "true or false";
  std::string out;
  for (std::size_t i = 0; i < choices.size(); ++i)
    out += (i == 0 ? "" : i + 1 == choices.size() ? " or " : ", ") + ("\"" + std::string(choices[i]) + "\"");
  return out;
}

std::string set_option(const OptionSpec& spec, Options& options, std::string_view text, const Limits& limits) {
  if (spec.kind == OptionSpec::Kind::bound) {
    return set_bound(options.*spec.bound, text) ? "" : std::string(spec.name) + " must be " + spec.allowed();
  }
  if (spec.kind != OptionSpec::Kind::positive)
    return spec.set_choice(options, text) ? "" : std::string(spec.name) + " must be " + spec.allowed();
  std::uint64_t n = 0;
  const auto [end, ec] = std::from_chars(text.data(), text.data() + text.size(), n);
  if (text.empty() || ec != std::errc() || end != text.data() + text.size() || n == 0)
    return std::string(spec.name) + " must be " + spec.allowed();
  options.*spec.number = std::min(n, limits.*spec.ceiling);
  return "";
}

void Overrides::set(std::string name, std::string text) {
  for (auto& [n, t] : values)
    if (n == name) {
      t = std::move(text);
      return;
    }
  values.emplace_back(std::move(name), std::move(text));
}

std::string Overrides::apply(Options& options, const Limits& limits) const {
  for (const auto& [name, text] : values) {
    const OptionSpec* spec = find_option(name);
    if (!spec) return "unknown option " + name;
    if (std::string error = set_option(*spec, options, text, limits); !error.empty()) return error;
  }
  return "";
}

std::string Overrides::to_text() const {
  std::string out;
  for (const auto& [name, text] : values) out += name + "=" + text + "\n";
  auto joined = [](const std::vector<std::string>& items, const char* separator) {
    std::string text;
    for (const std::string& item : items) text += (text.empty() ? "" : separator) + item;
    return text;
  };
  if (initial_state) out += "initial_state=" + joined(*initial_state, ",") + "\n";
  if (assume) {
    std::vector<std::string> clauses;
    for (const std::vector<std::string>& c : *assume) clauses.push_back(joined(c, "|"));
    out += "assume=" + joined(clauses, ";") + "\n";
  }
  return out;
}

bool Overrides::from_text(std::string_view text, Overrides& out) {
  while (!text.empty()) {
    const std::size_t nl = text.find('\n'), eq = text.find('=');
    if (nl == std::string_view::npos || eq > nl) return false;
    const std::string_view name = text.substr(0, eq), value = text.substr(eq + 1, nl - eq - 1);
    if (name == "initial_state") {
      out.initial_state = pieces(value, ",");
    } else if (name == "assume") {
      out.assume.emplace();
      for (const std::string& clause : pieces(value, ";")) out.assume->push_back(pieces(clause, "|"));
    } else {
      out.set(std::string(name), std::string(value));
    }
    text.remove_prefix(nl + 1);
  }
  return true;
}

nlohmann::ordered_json options_schema() {
  nlohmann::ordered_json properties = nlohmann::ordered_json::object();
  const Options defaults;
  for (const OptionSpec& s : option_specs()) {
    nlohmann::ordered_json p;
    if (s.kind == OptionSpec::Kind::flag) {
      p["type"] = "boolean";
      p["default"] = s.show(defaults) == "true";
    } else if (s.kind == OptionSpec::Kind::choice) {
      p["enum"] = nlohmann::ordered_json::array();
      for (std::string_view c : s.choices) p["enum"].push_back(std::string(c));
      for (std::string_view c : s.choices)  // a choice of numbers is also taken as a JSON integer
        if (std::all_of(c.begin(), c.end(), [](char ch) { return ch >= '0' && ch <= '9'; }))
          p["enum"].push_back(std::stoi(std::string(c)));
      p["default"] = s.show(defaults);
    } else if (s.kind == OptionSpec::Kind::bound) {
      p["oneOf"] = {{{"type", "integer"}, {"minimum", 0}, {"maximum", 4294967295u}}, {{"const", "unbounded"}}};
      p["default"] = "unbounded";
    } else {
      p["type"] = "integer";
      p["minimum"] = 1;
      p["default"] = defaults.*s.number;
    }
    p["description"] = std::string(s.help);
    properties[std::string(s.name)] = std::move(p);
  }
  return {{"type", "object"}, {"additionalProperties", false}, {"properties", std::move(properties)}};
}

}  // namespace cbt::api
