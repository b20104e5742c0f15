// Request parsing: JSON text -> Model + Options, collecting every error with its pointer.
// Schema errors (wrong shape, unknown field, bad literal) make a 400; when the shape is right,
// unknown actions and the core model checks make a 422. Limits stop the parse at once (422).
//
// The parse never recurses on the document: nesting is bounded while nlohmann parses (its
// parser is iterative; a SAX handler counts levels and stops past the limit), and the tree is
// walked with an explicit stack.
#include "api/request.hpp"

#include <algorithm>
#include <cstdio>
#include <iterator>
#include <limits>
#include <map>
#include <memory>
#include <unordered_map>
#include <unordered_set>

#include <nlohmann/json.hpp>

#include "api/json_pointer.hpp"
#include "api/option_table.hpp"

namespace cbt::api {
namespace {

using Json = nlohmann::ordered_json;

struct LimitHit {
  Problem problem;
};

// A syntax error, with the JSON Pointer of the value being read and the byte offset.
struct MalformedAt {
  std::string pointer;
  std::size_t position;
  std::string message;
};

// Builds the document through nlohmann's public SAX interface, in time linear in its size:
// object members are appended (ordered_json's own insertion searches the object, quadratic in
// its keys; repeated keys are found here by a hash set instead and refused). It tracks the JSON
// Pointer of the value being parsed, so that nesting past the limit and syntax errors are
// reported where they happen.
class DomBuilder final : public nlohmann::json_sax<Json> {
 public:
  DomBuilder(Json& doc, std::size_t max_levels, std::size_t max_depth)
      : root_(doc), max_(max_levels), depth_(max_depth) {}

  bool null() override { return put(nullptr); }
  bool boolean(bool v) override { return put(v); }
  bool number_integer(number_integer_t v) override { return put(v); }
  bool number_unsigned(number_unsigned_t v) override { return put(v); }
  bool number_float(number_float_t v, const string_t&) override { return put(v); }
  bool string(string_t& v) override { return put(std::move(v)); }
  bool binary(binary_t& v) override { return put(Json::binary(std::move(v))); }
  bool start_object(std::size_t) override { return open(Json::object(), false); }
  bool start_array(std::size_t) override { return open(Json::array(), true); }
  bool key(string_t& k) override {
    Frame& f = frames_.back();
    f.key = k;
    if (!f.keys.insert(k).second) duplicates_.push_back({pointer(), k});
    auto& members = static_cast<std::vector<std::pair<const std::string, Json>>&>(f.value->get_ref<Json::object_t&>());
    members.emplace_back(std::move(k), nullptr);
    return true;
  }
  bool end_object() override { return close(); }
  bool end_array() override { return close(); }
  bool parse_error(std::size_t position, const std::string&, const Json::exception& ex) override {
    throw MalformedAt{pointer(), position, ex.what()};
  }

  // Keys that occurred twice in one object (pointer, key): a DOM keeps only one of the values,
  // so the document is refused rather than read with a value silently dropped.
  const std::vector<std::pair<std::string, std::string>>& duplicates() const { return duplicates_; }

 private:
  struct Frame {
    Json* value;
    bool array;
    std::size_t index = 0;
    std::string key;
    std::unordered_set<std::string> keys;  // objects only
  };
  // Where the next value goes: the root, the end of the open array, or the open object's
  // newest member. Only the innermost container grows, so pointers to the others stay valid.
  Json* slot() {
    if (frames_.empty()) return &root_;
    Frame& f = frames_.back();
    if (f.array) return &f.value->get_ref<Json::array_t&>().emplace_back();
    return &f.value->get_ref<Json::object_t&>().back().second;
  }
  template <class V>
  bool put(V&& v) {
    *slot() = Json(std::forward<V>(v));
    if (!frames_.empty() && frames_.back().array) ++frames_.back().index;
    return true;
  }
  bool open(Json container, bool array) {
    if (frames_.size() >= max_)
      throw LimitHit{limit_exceeded("the document nests deeper than " + std::to_string(max_) +
                                        " levels (a tree may be at most " + std::to_string(depth_) + " levels deep)",
                                    pointer())};
    Json* at = slot();
    *at = std::move(container);
    frames_.push_back({at, array, 0, {}, {}});
    return true;
  }
  bool close() {
    frames_.pop_back();
    if (!frames_.empty() && frames_.back().array) ++frames_.back().index;
    return true;
  }
  std::string pointer() const {
    std::string p;
    for (const Frame& f : frames_) p = f.array ? pointer_join(p, f.index) : pointer_join(p, f.key);
    return p;
  }
  Json& root_;
  std::size_t max_, depth_;
  std::vector<Frame> frames_;
  std::vector<std::pair<std::string, std::string>> duplicates_;
};

// A parser message for a client: bytes outside printable ASCII as \xNN (the message may
// quote the body, which is not necessarily UTF-8).
std::string printable(std::string_view s) {
  std::string out;
  for (unsigned char c : s) {
    if (c >= 0x20 && c < 0x7f) {
      out += static_cast<char>(c);
    } else {
      char buf[5];
      std::snprintf(buf, sizeof buf, "\\x%02x", c);
      out += buf;
    }
  }
  return out;
}

// "line L, column C: what" for the byte at `position` (nlohmann counts the offending byte).
Problem malformed_at(std::string_view body, std::size_t position, std::string message, std::string pointer) {
  std::size_t end = std::min(position, body.size());
  std::size_t line = 1, column = 0;
  for (std::size_t i = 0; i < end; ++i) {
    if (body[i] == '\n') {
      ++line;
      column = 0;
    } else {
      ++column;
    }
  }
  // nlohmann's text: "[json.exception.parse_error.101] parse error at line 1, column 2: what".
  if (auto at = message.find("] "); at != std::string::npos) message.erase(0, at + 2);
  if (message.rfind("parse error", 0) == 0)
    if (auto at = message.find(": "); at != std::string::npos) message.erase(0, at + 2);
  std::string detail = "line " + std::to_string(line) + ", column " + std::to_string(std::max<std::size_t>(column, 1)) +
                       ": " + printable(message);
  Problem p = malformed_json(detail);
  p.errors.push_back({std::move(pointer), std::move(detail)});
  return p;
}

// ^[A-Za-z_][A-Za-z0-9_]*$, by hand: std::regex_match was costly in the server's profile
// (bench/RESULTS.md, "HTTP load, session 2").
bool name_syntax(std::string_view s) {
  auto letter = [](char c) { return (c >= 'A' && c <= 'Z') || (c >= 'a' && c <= 'z') || c == '_'; };
  if (s.empty() || !letter(s[0])) return false;
  return std::all_of(s.begin() + 1, s.end(), [&](char c) { return letter(c) || (c >= '0' && c <= '9'); });
}

std::string in_quotes(std::string_view s) { return "'" + std::string(s) + "'"; }

std::string type_name(const Json& j) { return j.type_name(); }

class Reader {
 public:
  explicit Reader(const Limits& limits) : limits_(limits) {}

  Parsed read(const Json& doc, const std::vector<std::pair<std::string, std::string>>& duplicates) {
    for (const auto& [pointer, key] : duplicates)
      schema(pointer, in_quotes(key) + " occurs more than once in this object (only one value would be kept)");
    if (!doc.is_object()) {
      schema("", "the document must be a JSON object, not " + type_name(doc));
      return finish();
    }
    only_fields(doc, "", {"conditions", "actions", "tree", "goal", "options"});
    if (auto it = doc.find("conditions"); it != doc.end()) read_conditions(*it, "/conditions");
    if (auto it = doc.find("actions"); it != doc.end()) read_actions(*it, "/actions");
    if (auto it = doc.find("tree"); it != doc.end())
      read_tree(*it, "/tree");
    else
      schema("/tree", "missing required field 'tree'");
    if (auto it = doc.find("goal"); it != doc.end()) req_.model.goal = read_literals(*it, "/goal");
    if (auto it = doc.find("options"); it != doc.end()) read_options(*it, "/options");
    return finish();
  }

 private:
  void schema(std::string pointer, std::string detail) { schema_.push_back({std::move(pointer), std::move(detail)}); }
  void model(std::string pointer, std::string detail) { model_.push_back({std::move(pointer), std::move(detail)}); }

  void only_fields(const Json& obj, const std::string& ptr, std::initializer_list<std::string_view> allowed,
                   std::string_view owner = "") {
    for (const auto& [key, value] : obj.items())
      if (std::find(allowed.begin(), allowed.end(), key) == allowed.end())
        schema(pointer_join(ptr, key),
               "unknown field " + in_quotes(key) + (owner.empty() ? "" : " for " + std::string(owner)));
  }

  bool valid_name(const std::string& name, const std::string& ptr, const char* what) {
    if (!name_syntax(name)) {
      schema(ptr, in_quotes(name) + " is not a valid " + what +
                      " name (letters, digits and '_', not starting with a digit)");
      return false;
    }
    if (name == "true" || name == "false") {
      schema(ptr, in_quotes(name) + " is reserved for the formula constants");
      return false;
    }
    return true;
  }

  CondId intern(const std::string& name, const std::string& ptr) {
    auto [it, inserted] = conds_.emplace(name, static_cast<CondId>(req_.model.conditions.size()));
    if (inserted) {
      if (req_.model.conditions.size() >= limits_.max_conditions)
        throw LimitHit{
            limit_exceeded("more than " + std::to_string(limits_.max_conditions) + " conditions (the limit)", ptr)};
      req_.model.conditions.push_back(name);
    }
    return it->second;
  }

  std::optional<Lit> read_literal(const Json& j, const std::string& ptr) {
    if (!j.is_string()) {
      schema(ptr, "a literal must be a string such as \"Door\" or \"!Door\", not " + type_name(j));
      return std::nullopt;
    }
    std::string text = j.get<std::string>();
    bool positive = text.empty() || text[0] != '!';
    std::string name = positive ? text : text.substr(1);
    if (!valid_name(name, ptr, "condition")) return std::nullopt;
    return Lit{intern(name, ptr), positive};
  }

  std::vector<Lit> read_literals(const Json& j, const std::string& ptr) {
    std::vector<Lit> out;
    if (!j.is_array()) {
      schema(ptr, "must be an array of literals, not " + type_name(j));
      return out;
    }
    for (std::size_t i = 0; i < j.size(); ++i)
      if (auto l = read_literal(j[i], pointer_join(ptr, i))) out.push_back(*l);
    return out;
  }

  void read_conditions(const Json& j, const std::string& ptr) {
    if (!j.is_array()) return schema(ptr, "must be an array of condition names, not " + type_name(j));
    for (std::size_t i = 0; i < j.size(); ++i) {
      std::string p = pointer_join(ptr, i);
      if (!j[i].is_string()) {
        schema(p, "a condition name must be a string, not " + type_name(j[i]));
        continue;
      }
      std::string name = j[i].get<std::string>();
      if (!valid_name(name, p, "condition")) continue;
      if (conds_.count(name))
        schema(p, "condition " + in_quotes(name) + " is declared twice");
      else
        intern(name, p);
    }
  }

  void read_actions(const Json& j, const std::string& ptr) {
    if (!j.is_object())
      return schema(ptr, "must be an object mapping action names to {pre, post}, not " + type_name(j));
    for (const auto& [name, def] : j.items()) {
      std::string p = pointer_join(ptr, name);
      if (!valid_name(name, p, "action")) continue;
      if (!def.is_object()) {
        schema(p, "an action must be an object with optional \"pre\" and \"post\", not " + type_name(def));
        continue;
      }
      only_fields(def, p, {"pre", "post"}, "an action");
      Action a{name, {}, {}};
      if (auto it = def.find("pre"); it != def.end()) a.pre = read_literals(*it, p + "/pre");
      if (auto it = def.find("post"); it != def.end()) a.post = read_literals(*it, p + "/post");
      actions_.emplace(name, static_cast<ActionId>(req_.model.actions.size()));
      req_.model.actions.push_back(std::move(a));
    }
  }

  ActionId resolve_action(const Json& j, const std::string& ptr) {
    if (!j.is_string()) {
      schema(ptr, "must be the name of an action (a string), not " + type_name(j));
      return 0;
    }
    std::string name = j.get<std::string>();
    if (auto it = actions_.find(name); it != actions_.end()) return it->second;
    model(ptr, "unknown action " + in_quotes(name));
    // A stand-in without conditions lets the model checks run and report the rest.
    auto id = static_cast<ActionId>(req_.model.actions.size());
    actions_.emplace(name, id);
    req_.model.actions.push_back({name, {}, {}});
    return id;
  }

  void read_tree(const Json& root, const std::string& root_ptr) {
    static const std::map<std::string, NodeType, std::less<>> types = {
        {"action", NodeType::action},       {"condition", NodeType::condition},
        {"sequence", NodeType::sequence},   {"fallback", NodeType::fallback},
        {"parallel", NodeType::parallel},   {"inverter", NodeType::inverter},
        {"force_success", NodeType::force_success}, {"force_failure", NodeType::force_failure},
        {"repeat", NodeType::repeat},       {"retry", NodeType::retry}};
    struct Todo {
      const Json* json;
      std::string ptr;
      std::optional<NodeId> parent;
    };
    std::vector<Todo> stack{{&root, root_ptr, std::nullopt}};
    Model& m = req_.model;
    while (!stack.empty()) {
      Todo todo = std::move(stack.back());
      stack.pop_back();
      const Json& j = *todo.json;
      if (m.nodes.size() >= limits_.max_nodes)
        throw LimitHit{limit_exceeded(
            "the tree has more than " + std::to_string(limits_.max_nodes) + " nodes (the limit)", todo.ptr)};
      if (!j.is_object()) {
        schema(todo.ptr, "a node must be an object with a \"type\", not " + type_name(j));
        continue;
      }
      auto type_it = j.find("type");
      if (type_it == j.end()) {
        schema(todo.ptr + "/type", "missing required field 'type'");
        continue;
      }
      auto type = type_it->is_string() ? types.find(type_it->get<std::string>()) : types.end();
      if (type == types.end()) {
        schema(todo.ptr + "/type",
               "a node's type must be one of action, condition, sequence, fallback, parallel, inverter, "
               "force_success, force_failure, repeat, retry; not " +
                   (type_it->is_string() ? in_quotes(type_it->get<std::string>()) : type_name(*type_it)));
        continue;
      }
      if (auto it = j.find("name"); it != j.end() && !it->is_string())
        schema(todo.ptr + "/name", "a node's name must be a string, not " + type_name(*it));

      auto id = static_cast<NodeId>(m.nodes.size());
      m.nodes.push_back({type->second, 0, {}, {}});
      req_.node_pointers.push_back(todo.ptr);
      if (todo.parent) m.nodes[*todo.parent].children.push_back(id);
      Node& n = m.nodes.back();
      const std::string owner = "a node of type " + in_quotes(type->first);
      switch (n.type) {
        case NodeType::action:
          only_fields(j, todo.ptr, {"type", "name", "action"}, owner);
          if (auto it = j.find("action"); it != j.end())
            n.action = resolve_action(*it, todo.ptr + "/action");
          else
            schema(todo.ptr + "/action", "missing required field 'action'");
          break;
        case NodeType::condition:
          only_fields(j, todo.ptr, {"type", "name", "condition"}, owner);
          if (auto it = j.find("condition"); it != j.end()) {
            if (auto l = read_literal(*it, todo.ptr + "/condition")) m.nodes[id].lit = *l;
          } else {
            schema(todo.ptr + "/condition", "missing required field 'condition'");
          }
          break;
        case NodeType::sequence:
        case NodeType::fallback:
          only_fields(j, todo.ptr, {"type", "name", "children"}, owner);
          push_children(j, todo.ptr, id, stack);
          break;
        case NodeType::parallel: {
          only_fields(j, todo.ptr, {"type", "name", "children", "success_threshold", "failure_threshold"}, owner);
          const std::size_t k = push_children(j, todo.ptr, id, stack);
          if (auto it = j.find("success_threshold"); it != j.end())
            m.nodes[id].success_threshold = read_count(*it, todo.ptr + "/success_threshold", k, 0);
          if (auto it = j.find("failure_threshold"); it != j.end())
            m.nodes[id].failure_threshold = read_count(*it, todo.ptr + "/failure_threshold", k, 0);
          normalize_thresholds(m.nodes[id], k);
          break;
        }
        default: {  // the decorators
          const bool counted = n.type == NodeType::repeat || n.type == NodeType::retry;
          if (j.contains("children"))
            schema(todo.ptr + "/children", "a decorator has one 'child' (a node), not 'children'");
          if (counted) {
            only_fields(j, todo.ptr, {"type", "name", "child", "count", "children"}, owner);
            if (auto it = j.find("count"); it != j.end())
              m.nodes[id].count = read_count(*it, todo.ptr + "/count", std::numeric_limits<std::uint32_t>::max(), 1);
            else
              schema(todo.ptr + "/count", "missing required field 'count'");
          } else {
            only_fields(j, todo.ptr, {"type", "name", "child", "children"}, owner);
          }
          if (auto it = j.find("child"); it != j.end())
            stack.push_back({&*it, todo.ptr + "/child", id});
          else if (!j.contains("children"))
            schema(todo.ptr + "/child", "missing required field 'child'");
        }
      }
    }
  }

  // Thresholds written out at their default value are stored as the default (0), so that the
  // document means the same with or without them (the canonical form, the plans-only check).
  static void normalize_thresholds(Node& n, std::size_t k) {
    const std::size_t m = n.success_threshold ? n.success_threshold : k;
    if (n.success_threshold == k) n.success_threshold = 0;
    if (m <= k && n.failure_threshold == k - m + 1) n.failure_threshold = 0;
  }

  // Pushes the node's "children" (reversed: the first child is popped first); their number.
  template <class Stack>
  std::size_t push_children(const Json& j, const std::string& ptr, NodeId id, Stack& stack) {
    auto it = j.find("children");
    if (it == j.end()) {
      schema(ptr + "/children", "missing required field 'children'");
      return 0;
    }
    if (!it->is_array()) {
      schema(ptr + "/children", "must be an array of nodes, not " + type_name(*it));
      return 0;
    }
    for (std::size_t k = it->size(); k-- > 0;) stack.push_back({&(*it)[k], ptr + "/children/" + std::to_string(k), id});
    return it->size();
  }

  // A count or threshold: an integer from 1 to `most` (a 422 otherwise, as for the model checks;
  // `stand_in` is kept then, so that the checks do not report it again).
  std::uint32_t read_count(const Json& j, const std::string& ptr, std::size_t most, std::uint32_t stand_in) {
    if (j.is_number_unsigned() && j.get<std::uint64_t>() >= 1 && j.get<std::uint64_t>() <= most)
      return static_cast<std::uint32_t>(j.get<std::uint64_t>());
    model(ptr, "must be an integer from 1 to " + std::to_string(most) + ", not " + (j.is_number() ? j.dump() : type_name(j)));
    return stand_in;
  }

  void read_positive(const Json& j, const std::string& ptr, std::uint64_t ceiling, std::uint64_t& out) {
    if (!j.is_number_integer() || (j.is_number_integer() && !j.is_number_unsigned() && j.get<std::int64_t>() <= 0) ||
        (j.is_number_unsigned() && j.get<std::uint64_t>() == 0))
      return schema(ptr, "must be a positive integer");
    out = std::min(j.get<std::uint64_t>(), ceiling);
  }

  void read_options(const Json& j, const std::string& ptr) {
    if (!j.is_object()) return schema(ptr, "must be an object, not " + type_name(j));
    for (const auto& [key, value] : j.items())
      if (!find_option(key)) schema(pointer_join(ptr, key), "unknown field " + in_quotes(key));
    for (const OptionSpec& spec : option_specs()) {
      auto it = j.find(std::string(spec.name));
      if (it == j.end()) continue;
      const std::string at = ptr + "/" + std::string(spec.name);
      if (spec.kind == OptionSpec::Kind::positive)
        read_positive(*it, at, limits_.*spec.ceiling, req_.options.*spec.number);
      else if (!it->is_string() || !spec.set_choice(req_.options, it->get<std::string>()))
        schema(at, std::string(spec.name) + " must be " + spec.allowed());
    }
  }

  std::string check_pointer(const CheckIssue& issue) const {
    const Model& m = req_.model;
    switch (issue.where) {
      case CheckIssue::Where::action_pre:
        return pointer_join(pointer_join("/actions", m.actions[issue.id].name) + "/pre", issue.index);
      case CheckIssue::Where::action_post:
        return pointer_join(pointer_join("/actions", m.actions[issue.id].name) + "/post", issue.index);
      case CheckIssue::Where::node_children: return req_.node_pointers[issue.id] + "/children";
      case CheckIssue::Where::node_child: return pointer_join(req_.node_pointers[issue.id] + "/children", issue.index);
      case CheckIssue::Where::goal: return pointer_join("/goal", issue.index);
      case CheckIssue::Where::node: return req_.node_pointers[issue.id];
      case CheckIssue::Where::node_field: return req_.node_pointers[issue.id] + "/" + issue.field;
    }
    return "";
  }

  Parsed finish() {
    if (!schema_.empty()) {
      schema_.insert(schema_.end(), model_.begin(), model_.end());
      return {std::nullopt, invalid_document(std::move(schema_))};
    }
    std::uint32_t horizon = horizon_of(req_.model, req_.options.semantics);
    if (horizon > limits_.max_horizon)
      throw LimitHit{limit_exceeded("the tree's horizon is " + std::to_string(horizon) + " steps, more than " +
                                        std::to_string(limits_.max_horizon) + " (the limit)",
                                    "/tree")};
    for (const CheckIssue& issue : check(req_.model, req_.options.semantics))
      model(check_pointer(issue), issue.detail);
    if (!model_.empty()) return {std::nullopt, model_check_failed(std::move(model_))};
    return {std::move(req_), {}};
  }

  const Limits& limits_;
  Request req_;
  std::unordered_map<std::string, CondId> conds_;
  std::unordered_map<std::string, ActionId> actions_;
  std::vector<ProblemError> schema_, model_;
};

}  // namespace

Parsed parse_request(std::string_view body, const Limits& limits) {
  if (body.size() > limits.max_body_bytes)
    return {std::nullopt, payload_too_large("the body has " + std::to_string(body.size()) + " bytes, more than " +
                                            std::to_string(limits.max_body_bytes) + " (the limit)")};
  // The lexer takes a NUL byte for the end of the input, but no JSON text holds one: the text
  // is refused at the first NUL unless a syntax error comes before it.
  const std::size_t nul = body.find('\0');
  auto nul_problem = [&] { return malformed_at(body, nul + 1, "a NUL byte; a JSON text has none", ""); };
  try {
    // Node level L sits at nesting 2L (object, children array, object, ...).
    Json doc;
    DomBuilder builder(doc, 2 * limits.max_depth + 1, limits.max_depth);
    Json::sax_parse(body.begin(), body.end(), &builder);
    if (nul != std::string_view::npos) return {std::nullopt, nul_problem()};
    return Reader(limits).read(doc, builder.duplicates());
  } catch (const LimitHit& hit) {
    return {std::nullopt, hit.problem};
  } catch (const MalformedAt& m) {
    if (nul != std::string_view::npos && nul < m.position) return {std::nullopt, nul_problem()};
    return {std::nullopt, malformed_at(body, m.position, m.message, m.pointer)};
  }
}

std::string canonical_form(const Request& req) {
  // Names are [A-Za-z_][A-Za-z0-9_]*, so the separators below cannot occur in them.
  const Model& m = req.model;
  std::string out = "v1 ";
  out += to_string(req.options.engine);
  out += ' ';
  out += to_string(req.options.semantics);
  out += ' ' + std::to_string(req.options.max_cubes) + "\nC";
  for (const std::string& c : m.conditions) out += ' ' + c;
  auto lits = [&](const std::vector<Lit>& ls) {
    for (Lit l : ls) out += (l.positive ? " " : " !") + std::to_string(l.cond);
  };
  for (const Action& a : m.actions) {
    out += "\nA " + a.name + " :";
    lits(a.pre);
    out += " :";
    lits(a.post);
  }
  for (const Node& n : m.nodes) {
    out += "\nN" + std::to_string(static_cast<int>(n.type));
    if (n.type == NodeType::action) out += ' ' + std::to_string(n.action);
    if (n.type == NodeType::condition) lits({n.lit});
    if (n.type == NodeType::repeat || n.type == NodeType::retry) out += " x" + std::to_string(n.count);
    if (n.type == NodeType::parallel)
      out += " s" + std::to_string(n.success_threshold) + " f" + std::to_string(n.failure_threshold);
    for (NodeId c : n.children) out += ' ' + std::to_string(c);
  }
  out += "\nG";
  lits(m.goal);
  return out;
}

}  // namespace cbt::api
