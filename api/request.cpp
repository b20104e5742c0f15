// Request parsing: JSON text -> Model + Options, collecting every error with its pointer.
// Schema errors (wrong shape, unknown field, bad literal) make a 400; when the shape is right,
// unknown actions and the core model checks make a 422. Limits stop the parse at once (422).
//
// The parse never recurses on the document: the JSON parser (api/json_events.hpp) is
// iterative, and the model is built from its events as they come (api/document_reader.cpp),
// nesting bounded on the way.
#include "api/request.hpp"

#include <algorithm>
#include <charconv>
#include <cstdio>
#include <cstring>
#include <optional>
#include <string_view>
#include <unordered_map>

#include "api/btcpp_xml.hpp"
#include "api/document_reader.hpp"
#include "api/json_pointer.hpp"
#include "api/option_table.hpp"
#include "api/suggest.hpp"
#include "core/semantics/tick.hpp"

namespace cbt::api {
namespace {

// The checks that need the whole model: the horizon, then core's model checks.
class Finisher {
 public:
  Finisher(const Limits& limits, detail::DocumentRead read) : limits_(limits), read_(std::move(read)) {}

  Parsed finish(const Overrides& overrides) {
    if (std::string error = overrides.apply(read_.request.options, limits_); !error.empty())
      return {std::nullopt, internal_error("an override is invalid: " + error)};
    if (overrides.initial_state) detail::replace_state(read_, *overrides.initial_state);
    if (overrides.assume) detail::replace_assume(read_, *overrides.assume);
    if (read_.state_given) read_state();
    read_assume();
    if (!read_.schema.empty()) {
      read_.schema.insert(read_.schema.end(), read_.model.begin(), read_.model.end());
      return {std::nullopt, invalid_document(std::move(read_.schema))};
    }
    read_.request.model.btcpp_version = read_.request.options.btcpp_version;
    const Request& req = read_.request;
    std::uint32_t horizon = horizon_of(req.model, req.options.semantics);
    if (horizon > limits_.max_horizon)
      throw detail::LimitHit{limit_exceeded("the tree's horizon is " + std::to_string(horizon) + " steps, more than " +
                                                std::to_string(limits_.max_horizon) + " (the limit)",
                                            "/tree")};
    if (req.initial_state && req.options.semantics == Semantics::compare)
      return {std::nullopt, not_implemented("\"initial_state\" is checked under \"semantics\": \"plans\" or "
                                            "\"execution\", not under \"compare\"")};
    if (req.options.explain && req.options.semantics == Semantics::compare)
      return {std::nullopt, not_implemented("\"explain\" is answered under \"semantics\": \"plans\" or \"execution\", "
                                            "not under \"compare\"")};
    if (req.options.diagnose && req.options.semantics == Semantics::compare)
      return {std::nullopt, not_implemented("\"diagnose\" is answered under \"semantics\": \"plans\" or "
                                            "\"execution\", not under \"compare\"")};
    if (std::optional<Problem> refused = outcomes_refused()) return {std::nullopt, std::move(*refused)};
    if (req.options.strict && !req.warnings.empty()) {
      std::vector<ProblemError> errors;
      for (const Warning& w : req.warnings) errors.push_back({w.pointer, w.detail + " (options.strict)"});
      return {std::nullopt, model_check_failed(std::move(errors))};
    }
    const std::vector<ValidationIssue> issues = validate(req.model, req.options.semantics);
    // An answer that names nodes (runs, findings, the issues below) holds their pointers: past
    // the reply limit, it could not be sent, and building them would take that much memory.
    if (!issues.empty() || req.initial_state || req.options.explain || req.options.diagnose)
      if (std::string too_large = pointers_too_large(req.model, limits_.max_reply_bytes); !too_large.empty())
        throw detail::LimitHit{limit_exceeded(std::move(too_large), "/tree")};
    if (!issues.empty()) nodes_ = node_pointers(req.model);
    for (const ValidationIssue& issue : issues) read_.model.push_back({check_pointer(issue), issue.detail});
    if (!read_.model.empty()) return {std::nullopt, model_check_failed(std::move(read_.model))};
    return {std::move(read_.request), {}};
  }

 private:
  // Robust and possible outcomes, and the failure profile: refused under the plans semantics
  // (422); else, with may_fail_all, every action may fail.
  std::optional<Problem> outcomes_refused() {
    Request& req = read_.request;
    if (req.options.failure_profile && req.options.semantics != Semantics::execution)
      return model_check_failed({{"/options/failure_profile",
                                  "needs \"semantics\": \"execution\": the plans semantics has no action that fails "
                                  "when its preconditions hold"}});
    if (req.options.may_fail_all && (req.options.outcomes != OutcomeMode::nominal || req.options.failure_profile))
      for (Action& a : req.model.actions) a.may_fail = true;
    if (req.options.outcomes == OutcomeMode::nominal) return std::nullopt;
    const std::string outcomes(to_string(req.options.outcomes));
    if (req.options.semantics != Semantics::execution)
      return model_check_failed({{"/options/outcomes", "\"" + outcomes +
                                                           "\" needs \"semantics\": \"execution\": the plans "
                                                           "semantics has no action that fails when its preconditions "
                                                           "hold"}});
    return std::nullopt;
  }

  // The id of the condition `ref` names; a name the document does not know is a schema error
  // at its pointer.
  std::optional<CondId> resolve(const detail::DocumentRead::ConditionRef& ref) {
    const Model& m = read_.request.model;
    if (ids_.empty())
      for (CondId c = 0; c < m.conditions.size(); ++c) ids_.emplace(m.conditions[c], c);
    if (auto it = ids_.find(ref.name); it != ids_.end()) return it->second;
    std::string near;
    if (read_.schema.size() < kMostWarnings) {  // the nearest known name, for the first ones
      const std::vector<std::string_view> known(m.conditions.begin(), m.conditions.end());
      near = nearest_name(ref.name, known);
    }
    read_.schema.push_back({ref.pointer, "unknown condition '" + ref.name +
                                             "' (not declared in \"conditions\" nor used by the document)" +
                                             (near.empty() ? "" : "; did you mean '" + near + "'?")});
    return std::nullopt;
  }

  // "initial_state" as a cube, once every condition has its id.
  void read_state() {
    Cube state;
    std::vector<bool> seen(read_.request.model.conditions.size(), false);
    for (const detail::DocumentRead::ConditionRef& e : read_.state) {
      const std::optional<CondId> id = resolve(e);
      if (!id) continue;
      if (seen[*id]) {
        read_.schema.push_back({e.pointer, "'" + e.name + "' occurs more than once in this object"});
      } else {
        seen[*id] = true;
        state.push_back({*id, e.value});
      }
    }
    std::sort(state.begin(), state.end());
    read_.request.initial_state = std::move(state);
  }

  // "assume" as clauses: sorted, a literal written twice kept once, a clause holding c and !c
  // (true in every state) dropped; an empty clause is a model error (no state satisfies it).
  void read_assume() {
    std::vector<Clause>& out = read_.request.model.assume;
    for (const detail::DocumentRead::ClauseRead& read : read_.assume) {
      Clause clause;
      for (const detail::DocumentRead::ConditionRef& e : read.literals)
        if (const std::optional<CondId> id = resolve(e)) clause.push_back({*id, e.value});
      if (read.items == 0)
        read_.model.push_back({read.pointer, "an empty clause is false: no state would satisfy the assumption"});
      std::sort(clause.begin(), clause.end());
      clause.erase(std::unique(clause.begin(), clause.end()), clause.end());
      const bool always_true = std::adjacent_find(clause.begin(), clause.end(),
                                                  [](Lit a, Lit b) { return a.cond == b.cond; }) != clause.end();
      if (!clause.empty() && !always_true) out.push_back(std::move(clause));
    }
    std::sort(out.begin(), out.end());
    out.erase(std::unique(out.begin(), out.end()), out.end());
  }

  std::string check_pointer(const ValidationIssue& issue) const {
    const Model& m = read_.request.model;
    switch (issue.where) {
      case ValidationIssue::Where::action_pre:
        return pointer_join(pointer_join("/actions", m.actions[issue.id].name) + "/pre", issue.index);
      case ValidationIssue::Where::action_post:
        return pointer_join(pointer_join("/actions", m.actions[issue.id].name) + "/post", issue.index);
      case ValidationIssue::Where::action_post_fail:
        return pointer_join(pointer_join("/actions", m.actions[issue.id].name) + "/post_fail", issue.index);
      case ValidationIssue::Where::node_children: return nodes_[issue.id] + "/children";
      case ValidationIssue::Where::node_child: return pointer_join(nodes_[issue.id] + "/children", issue.index);
      case ValidationIssue::Where::goal: return pointer_join("/goal", issue.index);
      case ValidationIssue::Where::node: return nodes_[issue.id];
      case ValidationIssue::Where::node_field: return nodes_[issue.id] + "/" + issue.field;
    }
    return "";
  }

  const Limits& limits_;
  detail::DocumentRead read_;
  std::vector<std::string> nodes_;                    // pointers, when a check names a node
  std::unordered_map<std::string_view, CondId> ids_;  // condition names, once one is resolved
};

}  // namespace

Parsed detail::finish_request(DocumentRead read, const Limits& limits, const Overrides& overrides) {
  try {
    return Finisher(limits, std::move(read)).finish(overrides);
  } catch (const LimitHit& hit) {
    return {std::nullopt, hit.problem};
  }
}

Parsed parse_request(std::string_view body, const Limits& limits, const Overrides& overrides) {
  if (body.size() > limits.max_body_bytes) {
    // an XML text wrapped into {"btcpp_xml": ...} grows by its escapes: the limit is the text's
    // (memmem, not string_view::find: find stops at every '"' of the body)
    constexpr std::string_view key = "\"btcpp_xml\"";
    if (memmem(body.data(), body.size(), key.data(), key.size()))
      if (std::optional<Parsed> xml = parse_embedded_btcpp(body, limits, overrides)) return std::move(*xml);
    return {std::nullopt, payload_too_large("the body has " + std::to_string(body.size()) + " bytes, more than " +
                                            std::to_string(limits.max_body_bytes) + " (the limit)")};
  }
  try {
    return detail::finish_request(detail::read_document(body, limits), limits, overrides);
  } catch (const detail::CarriesXml&) {
    return parse_embedded_btcpp(body, limits, overrides).value();  // the root has "btcpp_xml"
  } catch (const detail::LimitHit& hit) {
    return {std::nullopt, hit.problem};
  } catch (const detail::MalformedAt& m) {
    return {std::nullopt, detail::malformed_problem(body, m)};
  }
}

Parsed parse_request(std::string_view body, const Limits& limits) { return parse_request(body, limits, Overrides{}); }

std::vector<std::string> node_pointers(const Model& model) {
  std::vector<std::string> out(model.nodes.size());
  if (!out.empty()) out[0] = "/tree";
  // Children have larger ids than their parent (the nodes are numbered in preorder).
  for (NodeId id = 0; id < model.nodes.size(); ++id) {
    const Node& n = model.nodes[id];
    for (std::size_t k = 0; k < n.children.size(); ++k)
      out[n.children[k]] = is_decorator(n.type) && k == 0 ? out[id] + "/child" : pointer_join(out[id] + "/children", k);
  }
  return out;
}

std::optional<NodeId> node_at(const Model& model, std::string_view pointer) {
  if (model.nodes.empty() || !(pointer == "/tree" || pointer.starts_with("/tree/"))) return std::nullopt;
  pointer.remove_prefix(5);
  NodeId id = 0;
  auto segment = [&] {  // the next segment, taken off `pointer`
    pointer.remove_prefix(1);
    const std::string_view s = pointer.substr(0, pointer.find('/'));
    pointer.remove_prefix(s.size());
    return s;
  };
  while (!pointer.empty()) {
    const Node& n = model.nodes[id];
    const std::string_view field = segment();
    if (field == "child" && is_decorator(n.type) && !n.children.empty()) {
      id = n.children[0];
      continue;
    }
    if (field != "children" || pointer.empty()) break;
    const std::string_view index = segment();
    std::size_t k = 0;
    const auto [end, error] = std::from_chars(index.data(), index.data() + index.size(), k);
    const bool canonical = !index.empty() && (index.size() == 1 || index[0] != '0');  // RFC 6901: no leading 0
    if (!canonical || error != std::errc() || end != index.data() + index.size() || k >= n.children.size()) break;
    id = n.children[k];
  }
  return id;
}

std::string pointer_bytes_message(std::uint64_t bytes, std::size_t limit) {
  return "the tree's node pointers take " + std::to_string(bytes) + " bytes, more than the reply limit of " +
         std::to_string(limit) + " bytes: no answer that names its nodes could be sent (a tree this deep and wide)";
}

std::string pointers_too_large(const Model& model, std::size_t limit) {
  const std::uint64_t bytes = node_pointer_bytes(model);
  return bytes > limit ? pointer_bytes_message(bytes, limit) : std::string();
}

std::vector<std::uint64_t> node_pointer_lengths(const Model& model) {
  std::vector<std::uint64_t> length(model.nodes.size(), 0);
  if (!length.empty()) length[0] = 5;  // "/tree"
  for (NodeId id = 0; id < model.nodes.size(); ++id) {
    const Node& n = model.nodes[id];
    for (std::size_t k = 0; k < n.children.size(); ++k)
      length[n.children[k]] =
          length[id] + (is_decorator(n.type) && k == 0 ? 6 : 10 + std::to_string(k).size());  // "/child", "/children/k"
  }
  return length;
}

std::uint64_t node_pointer_bytes(const Model& model) {
  std::uint64_t total = 0;
  for (std::uint64_t l : node_pointer_lengths(model)) total += l;
  return total;
}

namespace {

// The pieces of the canonical form. Names are [A-Za-z_][A-Za-z0-9_]*, so the separators
// cannot occur in them.
void append_lits(std::string& out, const std::vector<Lit>& ls) {
  for (Lit l : ls) out += (l.positive ? " " : " !") + std::to_string(l.cond);
}

void append_node(std::string& out, const Node& n) {
  out += "\nN" + std::to_string(static_cast<int>(n.type));
  if (n.type == NodeType::action) out += ' ' + std::to_string(n.action);
  if (n.type == NodeType::condition) append_lits(out, {n.lit});
  if (n.type == NodeType::repeat || n.type == NodeType::retry || n.type == NodeType::recovery)
    out += " x" + std::to_string(n.count);
  if (n.type == NodeType::round_robin && n.wrap_around) out += " w";
  if (n.type == NodeType::parallel)  // as the tick reads them: F past reach is the default
    out += " s" + std::to_string(success_threshold(n)) + " f" + std::to_string(failure_threshold(n));
  if (n.type == NodeType::parallel_all) out += " m" + std::to_string(max_failures(n));
  for (NodeId c : n.children) out += ' ' + std::to_string(c);
}

// Runs and findings name their nodes, by name and (XML input) line: both change the answer (a
// name is length-prefixed, as it may hold any character; "@0" is a node without a line).
void append_node_names(std::string& out, const Request& req) {
  out += "\nL";
  for (std::size_t id = 0; id < req.model.nodes.size(); ++id) {
    const std::string& name = id < req.node_names.size() ? req.node_names[id] : std::string();
    const int line = id < req.node_lines.size() ? req.node_lines[id] : 0;
    const int column = id < req.node_columns.size() ? req.node_columns[id] : 0;
    const std::string& file = id < req.node_files.size() ? req.node_files[id] : std::string();
    if (name.empty() && line <= 0) continue;
    out += " " + std::to_string(id) + "=" + std::to_string(name.size()) + ":" + name + "@" + std::to_string(line) +
           "." + std::to_string(column);
    if (!file.empty()) out += "@" + std::to_string(file.size()) + ":" + file;
  }
  out += "\nP";
  for (const auto& [pointer, at] : req.model_places)
    out += " " + std::to_string(pointer.size()) + ":" + pointer + "@" + std::to_string(at.line) + "@" +
           std::to_string(at.file.size()) + ":" + at.file;
}

}  // namespace

std::string canonical_form(const Request& req) {
  const Model& m = req.model;
  std::string out = "v3";
  // Every option of the table but the budget, by name: an option added to the table splits
  // entries from the start, never shares them by omission.
  for (const OptionSpec& spec : option_specs())
    if (spec.name != "timeout_ms") out += " " + std::string(spec.name) + "=" + spec.show(req.options);
  out += "\nC";
  for (const std::string& c : m.conditions) out += ' ' + c;
  for (const Action& a : m.actions) {
    out += "\nA " + a.name + " :";
    append_lits(out, a.pre);
    out += " :";
    append_lits(out, a.post);
    out += a.may_fail ? " :F" : " :-";
    append_lits(out, a.post_fail);
  }
  for (const Node& n : m.nodes) append_node(out, n);
  out += "\nG";
  append_lits(out, m.goal);
  for (const Clause& c : m.assume) {
    out += "\nU";
    append_lits(out, c);
  }
  // An empty "initial_state" is a state to check (the answer has a "check"); no field is none.
  out += req.initial_state ? "\nS" : "\n-";
  if (req.initial_state) append_lits(out, *req.initial_state);
  if (req.options.diagnose) out += "\nD " + std::to_string(req.declared_conditions);
  if (req.initial_state || req.options.explain || req.options.diagnose) append_node_names(out, req);
  for (const Warning& w : req.warnings) out += "\nW " + w.code + ' ' + w.pointer + ' ' + w.detail;  // in the answer
  return out;
}

}  // namespace cbt::api
