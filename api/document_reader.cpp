// One pass over the JSON parser's events (api/json_events.hpp) builds the Model. Invariants:
//  - levels_ holds a Level per open container, so the JSON Pointer of the value being read
//    is always known (built only when an error needs it), and nesting is bounded before a
//    container opens;
//  - a node's fields may come in any order, so a node is checked when its object closes, from
//    what its Pending frame kept; its errors are inserted where its object began, so that the
//    errors read in document order with a node before its children;
//  - conditions and actions get provisional ids as they are met; at the end they are numbered
//    as if the document were read section by section (conditions, actions with pre before
//    post, the tree in preorder, the goal), so that key order does not change the Model.
#include "api/document_reader.hpp"

#include <algorithm>
#include <cstdio>
#include <deque>
#include <functional>
#include <limits>
#include <numeric>
#include <optional>

#include "api/json_events.hpp"
#include "api/json_pointer.hpp"
#include "api/name_table.hpp"
#include "api/option_table.hpp"
#include "api/suggest.hpp"

namespace cbt::api::detail {
namespace {

// The kind of a JSON value, named as the error messages name it.
enum class Kind : std::uint8_t { null, boolean, number, string, array, object };

const char* kind_name(Kind k) {
  static const char* names[] = {"null", "boolean", "number", "string", "array", "object"};
  return names[static_cast<int>(k)];
}

// A scalar as read (or only the kind of a container), kept until its node's type says what it
// must be.
struct Scalar {
  Kind kind = Kind::null;
  bool is_count = false;    // a non-negative integer, in `count`
  std::uint64_t count = 0;  // ... or a boolean's value
  std::string_view text;    // a string; a negative or fractional number as written
};

// A scalar (or the kind of a container) that a node keeps until its type says what it must be.
struct Kept {
  Kept() = default;
  Kept(Kind k, const Scalar* s) : kind(k), present(true) {
    if (!s) return;
    is_count = s->is_count;
    count = s->count;
    text = s->text;
  }
  Kind kind = Kind::null;
  bool present = false;
  bool is_count = false;
  std::uint64_t count = 0;
  std::string text;
  void reset() {
    kind = Kind::null;
    present = is_count = false;
    count = 0;
    text.clear();
  }
  // How an error message shows it: a number as written, else its kind.
  std::string shown() const {
    if (kind != Kind::number) return kind_name(kind);
    return is_count ? std::to_string(count) : text;
  }
};

// What a container is, by where it stands.
enum class Place : std::uint32_t {  // 32 bits: an Opened is returned in registers, not stitched in memory

  root,
  conditions,
  actions,
  action,
  literals,
  options,
  state,
  clauses,
  clause,
  node,
  children,
  skip
};

enum RootField : std::uint32_t { r_conditions, r_actions, r_tree, r_goal, r_options, r_state, r_assume };
constexpr std::string_view root_fields[] = {"conditions", "actions",       "tree",  "goal",
                                            "options",    "initial_state", "assume"};

enum NodeField : std::uint32_t {
  n_type,
  n_name,
  n_action,
  n_condition,
  n_children,
  n_child,
  n_count,
  n_success,
  n_failure,
  n_max_failures,
  n_retries,
  n_wrap_around,
  n_fields
};
constexpr std::string_view node_fields[] = {"type",
                                            "name",
                                            "action",
                                            "condition",
                                            "children",
                                            "child",
                                            "count",
                                            "success_threshold",
                                            "failure_threshold",
                                            "max_failures",
                                            "number_of_retries",
                                            "wrap_around"};

// The literal lists: an action's pre, post or post_fail, or the goal; and an action's one other
// field, may_fail (a boolean).
enum ListPart : std::uint32_t { l_pre, l_post, l_post_fail, l_goal };
constexpr std::uint32_t a_may_fail = l_goal;
constexpr std::string_view action_fields[] = {"pre", "post", "post_fail", "may_fail"};

constexpr std::uint32_t kSkip = std::numeric_limits<std::uint32_t>::max();

struct Level {
  Place place = Place::skip;
  bool array = false;
  std::uint32_t field = kSkip;  // objects: the current key's field (by place); literals: the part
  std::uint32_t seen = 0;       // objects: the known fields read, for repeated keys
  std::uint32_t slot = 0;       // action: its provisional id; literals: the action's
  std::size_t index = 0;        // arrays: values completed
  std::string_view key;         // objects: the current key, in the body or in escaped_keys_
};

// What a node object said, checked when it closes.
struct Pending {
  NodeId id = 0;
  std::size_t schema_mark = 0, model_mark = 0, children_mark = 0;
  std::uint32_t seen = 0;  // NodeField bits
  std::optional<NodeType> type;
  std::string bad_type;           // a type that is none of the node types: quoted, or the JSON kind
  std::string name;               // the node's name, if any
  std::string name_kind;          // a name that is not a string: its kind
  Kind action_kind = Kind::null;  // the "action" field's, when present
  ActionId action = 0;            // ... a string: its provisional id
  Kept condition, count, success, failure, retries, wrap_around;
  std::string children_kind;  // "children" that is not an array: its kind
  std::size_t children = 0;
  std::vector<std::string> unknown;  // keys that are no node field

  // For the node `node`, keeping the strings' storage: a node object opens for every 40 bytes.
  void reset(NodeId node, std::size_t schema_at, std::size_t model_at, std::size_t children_at) {
    id = node;
    schema_mark = schema_at;
    model_mark = model_at;
    children_mark = children_at;
    seen = 0;
    type.reset();
    bad_type.clear();
    name.clear();
    name_kind.clear();
    action_kind = Kind::null;
    action = 0;
    for (Kept* k : {&condition, &count, &success, &failure, &retries, &wrap_around}) k->reset();
    children_kind.clear();
    children = 0;
    unknown.clear();
  }
};

// Where a condition is first met when the document is read section by section; the final
// CondIds follow this order.
struct FirstUse {
  std::uint32_t section, major;
  std::uint64_t minor;
  auto operator<=>(const FirstUse&) const = default;
};

struct ActionInfo {
  bool keyed = false;    // its key was read in "actions"
  bool defined = false;  // ... with an object as value
  std::uint32_t order = 0;
  NodeId first_node = std::numeric_limits<NodeId>::max();
  std::string first_pointer;  // of the first node naming it, while it is not defined
};

// ^[A-Za-z_][A-Za-z0-9_]*$, by hand: std::regex_match was costly in the server's profile
// (docs/design.md, "Measured choices").
bool name_syntax(std::string_view s) {
  auto letter = [](char c) { return (c >= 'A' && c <= 'Z') || (c >= 'a' && c <= 'z') || c == '_'; };
  if (s.empty() || !letter(s[0])) return false;
  return std::all_of(s.begin() + 1, s.end(), [&](char c) { return letter(c) || (c >= '0' && c <= '9'); });
}

// A literal's text: "Name" or "!Name".
struct SignedName {
  bool positive;
  std::string_view name;
};
SignedName signed_name(std::string_view text) {
  const bool positive = text.empty() || text[0] != '!';
  return {positive, positive ? text : text.substr(1)};
}

std::string in_quotes(std::string_view s) { return "'" + std::string(s) + "'"; }

// A name's first eight bytes as a number, zero-padded: enough to tell the fields of an object
// apart, compared without a call to memcmp.
constexpr std::uint64_t prefix_word(std::string_view s) {
  std::uint64_t w = 0;
  for (std::size_t i = 0; i < s.size() && i < 8; ++i) w |= std::uint64_t{static_cast<unsigned char>(s[i])} << (8 * i);
  return w;
}

// A fixed set of names, with their prefix words.
template <std::size_t N>
struct NameSet {
  constexpr explicit NameSet(const std::string_view (&names)[N]) {
    for (std::size_t i = 0; i < N; ++i) {
      name[i] = names[i];
      word[i] = prefix_word(names[i]);
    }
  }
  std::string_view name[N];
  std::uint64_t word[N] = {};
};

template <std::size_t N>
std::uint32_t field_of(const NameSet<N>& fields, std::string_view key) {
  const std::uint64_t w = prefix_word(key);
  for (std::uint32_t i = 0; i < N; ++i)
    if (fields.word[i] == w && fields.name[i].size() == key.size() && (key.size() <= 8 || fields.name[i] == key))
      return i;
  return kSkip;
}

constexpr NameSet root_field_set(root_fields);
constexpr NameSet node_field_set(node_fields);
constexpr NameSet action_field_set(action_fields);
constexpr NameSet node_type_set(kNodeTypeNames);

std::optional<NodeType> node_type(std::string_view s) {
  const std::uint32_t i = field_of(node_type_set, s);
  return i == kSkip ? std::nullopt : std::optional<NodeType>(static_cast<NodeType>(i));
}

std::string type_name(NodeType t) { return std::string(to_string(t)); }

std::string node_type_list() {
  std::string out;
  for (std::string_view t : kNodeTypeNames) out += (out.empty() ? "" : ", ") + std::string(t);
  return out;
}

std::uint32_t bit(std::uint32_t field) { return 1u << field; }

std::string repeated(std::string_view key) {
  return in_quotes(key) + " occurs more than once in this object (only one value would be kept)";
}

// Thresholds written out at their default value are stored as the default (0), so that the
// document means the same with or without them (the canonical form, the plans-only check).
void normalize_thresholds(Node& n, std::size_t k) {
  const std::size_t m = n.success_threshold ? n.success_threshold : k;
  if (n.success_threshold == k) n.success_threshold = 0;
  if (m <= k && n.failure_threshold == k - m + 1) n.failure_threshold = 0;
}

class Reader final {
 public:
  // A node takes some 40 bytes of text in real documents: reserving for that many spares the
  // node vector its doublings, each a copy into fresh pages.
  Reader(const Limits& limits, std::string_view body) : limits_(limits), max_levels_(max_levels(limits)), body_(body) {
    read_.request.model.nodes.reserve(std::min(limits.max_nodes, body.size() / 40));
  }

  // The events of api/json_events.hpp.
  void null() { scalar({Kind::null, false, 0, {}}); }
  void boolean(bool v) { scalar({Kind::boolean, false, v ? 1u : 0u, {}}); }
  void number(const JsonNumber& n) {
    scalar({Kind::number, n.is_count, n.count, n.is_count ? std::string_view() : n.text});
  }
  void string(std::string_view v) { scalar({Kind::string, false, 0, v}); }
  void start_object() { open(Kind::object); }
  void start_array() { open(Kind::array); }
  void key(std::string_view k);
  void end_object() { close(); }
  void end_array() { close(); }
  [[noreturn]] void malformed(std::size_t position, std::string message) {
    throw MalformedAt{here().str(), position, std::move(message)};
  }

  DocumentRead finish();

 private:
  // A JSON Pointer, built only when an error names it: that of the value at depth `levels`,
  // then `tail` ("/type").
  struct At {
    const Reader* reader;
    std::size_t levels;
    std::string_view tail = {};
    std::string str() const { return reader->pointer_to(levels) + std::string(tail); }
    At operator/(std::string_view field) const { return {reader, levels, field}; }
  };
  using Errors = std::vector<ProblemError>;

  struct Opened {
    Place place = Place::skip;
    std::uint32_t field = kSkip, slot = 0;
  };

  std::string pointer_to(std::size_t levels) const {
    std::string p;
    for (std::size_t i = 0; i < levels; ++i)
      p = levels_[i].array ? pointer_join(p, levels_[i].index) : pointer_join(p, levels_[i].key);
    return p;
  }
  At here() const { return {this, depth_}; }  // the value being read
  Level& top() { return levels_[depth_ - 1]; }
  void schema(std::string detail) { read_.schema.push_back({here().str(), std::move(detail)}); }

  void scalar(const Scalar& value) {
    route(value.kind, &value);
    advance();
  }
  void advance() {
    if (depth_ > 0 && top().array) ++top().index;
  }
  void open(Kind kind);
  void close();

  Opened route(Kind kind, const Scalar* value);
  Opened root_value(const Level& top, Kind kind);
  Opened node_value(Kind kind);
  Opened node_field(const Level& top, Kind kind, const Scalar* value);
  Opened action_value(const Level& top, Kind kind);
  void option_value(const Level& top, const Scalar* value);
  void bound_value(const OptionSpec& spec, const Scalar* value);
  void literal_item(const Level& top, Kind kind, const Scalar* value);
  void clause_item(Kind kind, const Scalar* value);
  void declare(Kind kind, const Scalar* value);

  void known_key(Level& top, std::uint32_t field, std::string_view owner);
  void action_name_key(Level& top);
  void node_key(Level& top);

  void finish_node(std::size_t level);
  void check_fields(const Pending& p, At at, Errors& errors) const;
  void read_leaf(const Pending& p, Node& n, At at, Errors& schema);
  void read_thresholds(const Pending& p, Node& n, At at, Errors& model) const;
  std::uint32_t read_count(const Kept& s, At at, std::size_t most, std::uint32_t stand_in, Errors& model) const;

  std::optional<Lit> literal(std::string_view text, FirstUse use, At at, Errors& errors);
  CondId intern(std::string_view name, FirstUse use, At at);
  ActionId action_id(std::string_view name);

  std::vector<CondId> first_use_order() const;
  void number_conditions(const std::vector<CondId>& order);
  void number_actions();
  void warn(Warning w);
  void condition_warnings(const std::vector<CondId>& order);
  void similar_names(const std::vector<std::pair<std::string_view, std::string>>& names, const char* what);
  std::string nearest_action(std::string_view name) const;

  const Limits& limits_;
  const std::size_t max_levels_;
  const std::string_view body_;
  std::deque<std::string> escaped_keys_;  // keys that are not in the body as they read (stable)
  // levels_[0, depth_) are the open containers; the rest are kept for their keys' storage.
  std::vector<Level> levels_;
  std::size_t depth_ = 0;
  // pending_[0, open_nodes_) are the open node objects, innermost last; the rest are kept for
  // their strings' storage.
  std::vector<Pending> pending_;
  std::size_t open_nodes_ = 0;
  Pending& innermost() { return pending_[open_nodes_ - 1]; }
  std::vector<NodeId> children_;  // the children read so far of the open nodes, from their marks
  std::vector<Lit> literals_;     // those of the open literal list (lists do not nest)
  DocumentRead read_;
  NameTable conds_, actions_;  // provisional ids
  std::vector<FirstUse> cond_use_;
  std::vector<std::string> cond_pointer_;  // by provisional id: where the name was first read
  std::vector<bool> declared_;
  std::vector<ActionInfo> action_info_;
  std::uint32_t actions_defined_ = 0;
  bool tree_read_ = false;
};

bool valid_name(std::string_view name, const std::string& at, const char* what, std::vector<ProblemError>& errors) {
  if (!name_syntax(name)) {
    errors.push_back({at, in_quotes(name) + " is not a valid " + what +
                              " name (letters, digits and '_', not starting with a digit)"});
    return false;
  }
  if (name == "true" || name == "false") {
    errors.push_back({at, in_quotes(name) + " is reserved for the formula constants"});
    return false;
  }
  return true;
}

void Reader::open(Kind kind) {
  if (depth_ >= max_levels_) throw too_deep(limits_, here().str());
  const Opened o = route(kind, nullptr);
  if (depth_ == levels_.size()) levels_.emplace_back();
  Level& l = levels_[depth_++];
  l.place = o.place;
  l.array = kind == Kind::array;
  l.field = o.field;
  l.seen = 0;
  l.slot = o.slot;
  l.index = 0;
  l.key = {};
}

void Reader::close() {
  const Place place = top().place;
  if (place == Place::literals) {  // one vector of the right size, where push_back grew it 1, 2, 4
    Model& m = read_.request.model;
    const Level& l = top();
    (l.field == l_goal   ? m.goal
     : l.field == l_pre  ? m.actions[l.slot].pre
     : l.field == l_post ? m.actions[l.slot].post
                         : m.actions[l.slot].post_fail) = literals_;
    literals_.clear();
  }
  if (place == Place::node) {
    finish_node(depth_ - 1);
    --open_nodes_;
  }
  if (place == Place::root && !tree_read_) read_.schema.push_back({"/tree", "missing required field 'tree'"});
  --depth_;
  advance();
}

// A value (a scalar, or a container being opened), by the container it is in; for a container,
// what it is.
Reader::Opened Reader::route(Kind kind, const Scalar* value) {
  if (depth_ == 0) {
    if (kind == Kind::object) return {Place::root};
    schema(std::string("the document must be a JSON object, not ") + kind_name(kind));
    return {};
  }
  const Level& top = this->top();
  switch (top.place) {
    case Place::root: return root_value(top, kind);
    case Place::conditions: declare(kind, value); return {};
    case Place::actions: return action_value(top, kind);
    case Place::action:
      if (top.field == kSkip) return {};
      if (top.field == a_may_fail) {
        if (kind == Kind::boolean)
          read_.request.model.actions[top.slot].may_fail = value->count != 0;
        else
          schema(std::string("must be true or false, not ") + kind_name(kind));
        return {};
      }
      if (kind == Kind::array) return {Place::literals, top.field, top.slot};
      schema(std::string("must be an array of literals, not ") + kind_name(kind));
      return {};
    case Place::literals: literal_item(top, kind, value); return {};
    case Place::options: option_value(top, value); return {};
    case Place::state:
      if (kind == Kind::boolean)
        read_.state.push_back({std::string(top.key), value->count != 0, here().str()});
      else
        schema(std::string("must be true or false, not ") + kind_name(kind));
      return {};
    case Place::clauses:
      if (kind == Kind::array) {
        read_.assume.push_back({here().str(), 0, {}});
        return {Place::clause};
      }
      schema(std::string("a clause must be an array of literals, not ") + kind_name(kind));
      return {};
    case Place::clause: clause_item(kind, value); return {};
    case Place::node: return node_field(top, kind, value);
    case Place::children: return node_value(kind);
    case Place::skip: return {};
  }
  return {};
}

Reader::Opened Reader::root_value(const Level& top, Kind kind) {
  auto expect = [&](Kind want, Opened o, const char* says) -> Opened {
    if (kind == want) return o;
    schema(says + std::string(kind_name(kind)));
    return {};
  };
  switch (top.field) {
    case r_conditions: return expect(Kind::array, {Place::conditions}, "must be an array of condition names, not ");
    case r_actions:
      return expect(Kind::object, {Place::actions}, "must be an object mapping action names to {pre, post}, not ");
    case r_tree: tree_read_ = true; return node_value(kind);
    case r_goal: return expect(Kind::array, {Place::literals, l_goal}, "must be an array of literals, not ");
    case r_options: return expect(Kind::object, {Place::options}, "must be an object, not ");
    case r_state:
      read_.state_given = true;
      return expect(Kind::object, {Place::state}, "must be an object mapping condition names to true or false, not ");
    case r_assume:
      return expect(Kind::array, {Place::clauses}, "must be an array of clauses (arrays of literals), not ");
    default: return {};
  }
}

// A value where a node belongs: "tree", an item of "children", or "child".
Reader::Opened Reader::node_value(Kind kind) {
  if (kind != Kind::object) {
    schema(std::string("a node must be an object with a \"type\", not ") + kind_name(kind));
    return {};
  }
  Model& m = read_.request.model;
  if (m.nodes.size() >= limits_.max_nodes)
    throw LimitHit{limit_exceeded("the tree has more than " + std::to_string(limits_.max_nodes) + " nodes (the limit)",
                                  here().str())};
  const auto id = static_cast<NodeId>(m.nodes.size());
  m.nodes.emplace_back();
  if (open_nodes_ > 0) {
    children_.push_back(id);
    ++innermost().children;
  }
  if (open_nodes_ == pending_.size()) pending_.emplace_back();
  pending_[open_nodes_++].reset(id, read_.schema.size(), read_.model.size(), children_.size());
  return {Place::node};
}

Reader::Opened Reader::node_field(const Level& top, Kind kind, const Scalar* value) {
  Pending& p = innermost();
  auto keep = [&](Kept& into) { into = Kept(kind, value); };
  switch (top.field) {
    case n_type:
      if (kind == Kind::string && (p.type = node_type(value->text))) return {};
      p.bad_type = kind == Kind::string ? in_quotes(value->text) : kind_name(kind);
      return {};
    case n_name:
      if (kind == Kind::string)
        p.name = value->text;
      else
        p.name_kind = kind_name(kind);
      return {};
    case n_action:
      p.action_kind = kind;
      if (kind == Kind::string) p.action = action_id(value->text);
      return {};
    case n_condition: keep(p.condition); return {};
    case n_count: keep(p.count); return {};
    case n_success: keep(p.success); return {};
    case n_failure:
    case n_max_failures: keep(p.failure); return {};  // parallel_all's failure threshold
    case n_retries: keep(p.retries); return {};
    case n_wrap_around: keep(p.wrap_around); return {};
    case n_children:
      if (kind == Kind::array) return {Place::children};
      p.children_kind = kind_name(kind);
      return {};
    case n_child: return node_value(kind);
    default: return {};
  }
}

Reader::Opened Reader::action_value(const Level& top, Kind kind) {
  if (top.field == kSkip) return {};
  if (kind != Kind::object) {
    schema(std::string(
               "an action must be an object with optional \"pre\", \"post\", \"may_fail\" and \"post_fail\", not ") +
           kind_name(kind));
    return {};
  }
  ActionInfo& info = action_info_[top.slot];
  info.defined = true;
  info.order = actions_defined_++;
  return {Place::action, kSkip, top.slot};
}

void Reader::option_value(const Level& top, const Scalar* value) {
  if (top.field == kSkip) return;
  const OptionSpec& spec = option_specs()[top.field];
  if (spec.kind == OptionSpec::Kind::positive) {
    if (value && value->is_count && value->count > 0)
      read_.request.options.*spec.number = std::min(value->count, limits_.*spec.ceiling);
    else
      schema("must be a positive integer");
  } else if (spec.kind == OptionSpec::Kind::flag) {
    if (!value || value->kind != Kind::boolean ||
        !spec.set_choice(read_.request.options, value->count ? "true" : "false"))
      schema(std::string(spec.name) + " must be " + spec.allowed());
  } else if (spec.kind == OptionSpec::Kind::bound) {
    bound_value(spec, value);
  } else if (value && value->is_count) {  // a choice of numbers (btcpp_version) taken as an integer
    if (!spec.set_choice(read_.request.options, std::to_string(value->count)))
      schema(std::string(spec.name) + " must be " + spec.allowed());
  } else if (!value || value->kind != Kind::string || !spec.set_choice(read_.request.options, value->text)) {
    schema(std::string(spec.name) + " must be " + spec.allowed());
  }
}

// A bound (max_failures): an integer from 0, or the string "unbounded".
void Reader::bound_value(const OptionSpec& spec, const Scalar* value) {
  std::string text = "-";
  if (value && value->is_count)
    text = std::to_string(value->count);
  else if (value && value->kind == Kind::string)
    text = value->text;
  if (!set_option(spec, read_.request.options, text, limits_).empty())
    schema(std::string(spec.name) + " must be " + spec.allowed());
}

void Reader::literal_item(const Level& top, Kind kind, const Scalar* value) {
  if (kind != Kind::string) {
    schema(std::string("a literal must be a string such as \"Door\" or \"!Door\", not ") + kind_name(kind));
    return;
  }
  const bool goal = top.field == l_goal;
  const auto index = static_cast<std::uint32_t>(top.index);
  const FirstUse use =
      goal ? FirstUse{3, index, 0} : FirstUse{1, action_info_[top.slot].order, std::uint64_t{top.field} << 32 | index};
  if (std::optional<Lit> l = literal(value->text, use, here(), read_.schema)) literals_.push_back(*l);
}

// A literal of a clause of "assume": its name must be a condition of the document, which is
// known only at the end (api/request.cpp resolves it).
void Reader::clause_item(Kind kind, const Scalar* value) {
  ++read_.assume.back().items;
  if (kind != Kind::string) {
    schema(std::string("a literal must be a string such as \"Door\" or \"!Door\", not ") + kind_name(kind));
    return;
  }
  const SignedName l = signed_name(value->text);
  if (valid_name(l.name, here().str(), "condition", read_.schema))
    read_.assume.back().literals.push_back({std::string(l.name), l.positive, here().str()});
}

void Reader::declare(Kind kind, const Scalar* value) {
  if (kind != Kind::string) {
    schema(std::string("a condition name must be a string, not ") + kind_name(kind));
    return;
  }
  if (!name_syntax(value->text) || value->text == "true" || value->text == "false") {
    valid_name(value->text, here().str(), "condition", read_.schema);
    return;
  }
  const CondId id = intern(value->text, {0, static_cast<std::uint32_t>(top().index), 0}, here());
  if (declared_[id]) schema("condition " + in_quotes(value->text) + " is declared twice");
  declared_[id] = true;
}

void Reader::key(std::string_view k) {
  Level& top = this->top();
  if (k.data() >= body_.data() && k.data() + k.size() <= body_.data() + body_.size()) {
    top.key = k;
  } else {  // decoded from escapes, into the parser's scratch buffer
    top.key = escaped_keys_.emplace_back(k);
  }
  switch (top.place) {
    case Place::root:
      if (k == "btcpp_xml") throw CarriesXml{};
      known_key(top, field_of(root_field_set, k), "");
      break;
    case Place::action: known_key(top, field_of(action_field_set, k), " for an action"); break;
    case Place::options: {
      const OptionSpec* spec = find_option(k);
      known_key(top, spec ? static_cast<std::uint32_t>(spec - option_specs().data()) : kSkip, "");
      break;
    }
    case Place::actions: action_name_key(top); break;
    case Place::node: node_key(top); break;
    default: break;
  }
}

// A key of an object with a fixed set of fields: unknown and repeated keys are errors, and
// their values are skipped.
void Reader::known_key(Level& top, std::uint32_t field, std::string_view owner) {
  top.field = kSkip;
  if (field == kSkip) return schema("unknown field " + in_quotes(top.key) + std::string(owner));
  if (top.seen & bit(field)) return schema(repeated(top.key));
  top.seen |= bit(field);
  top.field = field;
}

void Reader::action_name_key(Level& top) {
  top.field = kSkip;
  if (!name_syntax(top.key) || top.key == "true" || top.key == "false") {
    valid_name(top.key, here().str(), "action", read_.schema);
    return;
  }
  const ActionId id = action_id(top.key);
  if (action_info_[id].keyed) return schema(repeated(top.key));
  action_info_[id].keyed = true;
  top.field = 0;
  top.slot = id;
}

// A node's key: what it may be depends on a type perhaps not read yet, so only repeats are
// errors now; the rest is checked when the node closes.
void Reader::node_key(Level& top) {
  Pending& p = innermost();
  top.field = field_of(node_field_set, top.key);
  if (top.field == kSkip) {
    p.unknown.emplace_back(top.key);
  } else if (p.seen & bit(top.field)) {
    schema(repeated(top.key));
    top.field = kSkip;
  } else {
    p.seen |= bit(top.field);
  }
}

// The checks of the node whose object closes; `level` is that object's.
void Reader::finish_node(std::size_t level) {
  const Pending& p = innermost();
  const At at{this, level};
  Node& n = read_.request.model.nodes[p.id];
  n.children.assign(children_.begin() + static_cast<std::ptrdiff_t>(p.children_mark), children_.end());
  children_.resize(p.children_mark);
  Errors schema, model;
  if (!(p.seen & bit(n_type))) {
    schema.push_back({(at / "/type").str(), "missing required field 'type'"});
  } else if (!p.type) {
    schema.push_back(
        {(at / "/type").str(), "a node's type must be one of " + node_type_list() + "; not " + p.bad_type});
  } else {
    n.type = *p.type;
    if (!p.name.empty()) {
      std::vector<std::string>& names = read_.request.node_names;
      if (names.size() <= p.id) names.resize(p.id + 1);
      names[p.id] = p.name;
    }
    if (!p.name_kind.empty())
      schema.push_back({(at / "/name").str(), "a node's name must be a string, not " + p.name_kind});
    check_fields(p, at, schema);
    read_leaf(p, n, at, schema);
    read_thresholds(p, n, at, model);
  }
  auto insert = [](Errors& into, std::size_t mark, const Errors& errors) {
    into.insert(into.begin() + static_cast<std::ptrdiff_t>(mark), errors.begin(), errors.end());
  };
  if (!schema.empty()) insert(read_.schema, p.schema_mark, schema);
  if (!model.empty()) insert(read_.model, p.model_mark, model);
}

// The NodeField bits a node of type t may have.
std::uint32_t allowed_fields(NodeType t) {
  const std::uint32_t common = bit(n_type) | bit(n_name), inner = common | bit(n_children);
  const NodeType base = base_type(t);
  if (t == NodeType::action) return common | bit(n_action);
  if (t == NodeType::condition) return common | bit(n_condition);
  if (base == NodeType::sequence || base == NodeType::fallback || base == NodeType::if_then_else) return inner;
  if (t == NodeType::always_success || t == NodeType::always_failure) return common;
  if (t == NodeType::parallel) return inner | bit(n_success) | bit(n_failure);
  if (t == NodeType::parallel_all) return inner | bit(n_max_failures);
  if (t == NodeType::recovery) return inner | bit(n_retries);
  if (t == NodeType::round_robin) return inner | bit(n_wrap_around);
  const std::uint32_t decorator = inner | bit(n_child);
  return t == NodeType::repeat || t == NodeType::retry ? decorator | bit(n_count) : decorator;
}

// The fields a node's type has not, and the required ones it lacks.
void Reader::check_fields(const Pending& p, At at, Errors& errors) const {
  const NodeType t = *p.type;
  const std::uint32_t allowed = allowed_fields(t);
  auto unknown = [&](std::string_view key) {
    errors.push_back({pointer_join(at.str(), key),
                      "unknown field " + in_quotes(key) + " for a node of type " + in_quotes(type_name(t))});
  };
  for (std::uint32_t f = 0; f < n_fields; ++f)
    if (p.seen & ~allowed & bit(f)) unknown(node_fields[f]);
  for (const std::string& k : p.unknown) unknown(k);
  auto missing = [&](const char* field) {
    errors.push_back({pointer_join(at.str(), field), std::string("missing required field '") + field + "'"});
  };
  const bool decorator = is_decorator(t);
  if (decorator && (p.seen & bit(n_children)))
    errors.push_back({(at / "/children").str(), "a decorator has one 'child' (a node), not 'children'"});
  if ((t == NodeType::repeat || t == NodeType::retry) && !(p.seen & bit(n_count))) missing("count");
  if (decorator && !(p.seen & (bit(n_child) | bit(n_children)))) missing("child");
  if ((allowed & bit(n_children)) && !decorator && !(p.seen & bit(n_children))) missing("children");
  if ((allowed & bit(n_children)) && !decorator && !p.children_kind.empty())
    errors.push_back({(at / "/children").str(), "must be an array of nodes, not " + p.children_kind});
}

// An action node's action, a condition node's literal.
void Reader::read_leaf(const Pending& p, Node& n, At at, Errors& schema) {
  if (n.type == NodeType::action) {
    if (!(p.seen & bit(n_action))) return schema.push_back({(at / "/action").str(), "missing required field 'action'"});
    if (p.action_kind != Kind::string)
      return schema.push_back({(at / "/action").str(), std::string("must be the name of an action (a string), not ") +
                                                           kind_name(p.action_kind)});
    n.action = p.action;
    if (ActionInfo& info = action_info_[n.action]; !info.defined && p.id < info.first_node) {
      info.first_node = p.id;
      info.first_pointer = (at / "/action").str();
    }
  }
  if (n.type == NodeType::condition) {
    if (!p.condition.present)
      return schema.push_back({(at / "/condition").str(), "missing required field 'condition'"});
    if (p.condition.kind != Kind::string)
      return schema.push_back(
          {(at / "/condition").str(), std::string("a literal must be a string such as \"Door\" or \"!Door\", not ") +
                                          kind_name(p.condition.kind)});
    if (std::optional<Lit> l = literal(p.condition.text, {2, p.id, 0}, at / "/condition", schema)) n.lit = *l;
  }
}

// A parallel's thresholds (parallel_all's max_failures), a repeat's or retry's count.
void Reader::read_thresholds(const Pending& p, Node& n, At at, Errors& model) const {
  if (n.type == NodeType::parallel) {
    if (p.success.present) n.success_threshold = read_count(p.success, at / "/success_threshold", p.children, 0, model);
    if (p.failure.present) n.failure_threshold = read_count(p.failure, at / "/failure_threshold", p.children, 0, model);
    normalize_thresholds(n, p.children);
  }
  if (n.type == NodeType::parallel_all && p.failure.present) {
    n.failure_threshold = read_count(p.failure, at / "/max_failures", p.children, 0, model);
    if (n.failure_threshold == 1) n.failure_threshold = 0;  // the default, written out
  }
  if ((n.type == NodeType::repeat || n.type == NodeType::retry) && p.count.present)
    n.count = read_count(p.count, at / "/count", std::numeric_limits<std::uint32_t>::max(), 1, model);
  if (n.type == NodeType::recovery) {  // Nav2's default: one retry; none is allowed
    constexpr std::uint64_t most = std::numeric_limits<std::int32_t>::max();  // Nav2 reads an int
    n.count = 1;
    if (p.retries.present && p.retries.is_count && p.retries.count <= most)
      n.count = static_cast<std::uint32_t>(p.retries.count);
    else if (p.retries.present)
      model.push_back({(at / "/number_of_retries").str(),
                       "must be an integer from 0 to " + std::to_string(most) + ", not " + p.retries.shown()});
  }
  if (n.type == NodeType::round_robin && p.wrap_around.present) {
    if (p.wrap_around.kind == Kind::boolean)
      n.wrap_around = p.wrap_around.count != 0;
    else
      model.push_back({(at / "/wrap_around").str(), "must be true or false, not " + p.wrap_around.shown()});
  }
}

// A count or threshold: an integer from 1 to `most` (a 422 otherwise, as for the model checks;
// `stand_in` is kept then, so that the checks do not report it again).
std::uint32_t Reader::read_count(const Kept& s, At at, std::size_t most, std::uint32_t stand_in, Errors& model) const {
  if (s.is_count && s.count >= 1 && s.count <= most) return static_cast<std::uint32_t>(s.count);
  model.push_back({at.str(), "must be an integer from 1 to " + std::to_string(most) + ", not " + s.shown()});
  return stand_in;
}

std::optional<Lit> Reader::literal(std::string_view text, FirstUse use, At at, Errors& errors) {
  const SignedName l = signed_name(text);
  if (!name_syntax(l.name) || l.name == "true" || l.name == "false") {
    valid_name(l.name, at.str(), "condition", errors);
    return std::nullopt;
  }
  return Lit{intern(l.name, use, at), l.positive};
}

CondId Reader::intern(std::string_view name, FirstUse use, At at) {
  if (const CondId id = conds_.find(name); id != NameTable::npos) {
    if (use < cond_use_[id]) {  // the first use in the model's order, whatever the keys' order
      cond_use_[id] = use;
      cond_pointer_[id] = at.str();
    }
    return id;
  }
  if (conds_.size() >= limits_.max_conditions)
    throw LimitHit{
        limit_exceeded("more than " + std::to_string(limits_.max_conditions) + " conditions (the limit)", at.str())};
  cond_use_.push_back(use);
  cond_pointer_.push_back(at.str());
  declared_.push_back(false);
  return conds_.add(name);
}

void Reader::warn(Warning w) {
  if (read_.request.warnings.size() == kMostWarnings)
    ++read_.request.warnings_left_out;
  else
    read_.request.warnings.push_back(std::move(w));
}

// With "conditions" declared, each name used but not declared (a typo, most often); and every
// two names that differ only in case or '_', of conditions (with a declaration, the declared
// ones: the others are warned of already) and of defined actions.
void Reader::condition_warnings(const std::vector<CondId>& order) {
  const bool declaration = std::find(declared_.begin(), declared_.end(), true) != declared_.end();
  std::vector<std::string_view> declared;
  for (CondId c = 0; c < conds_.size(); ++c)
    if (declared_[c]) declared.push_back(conds_.name(c));
  std::vector<std::pair<std::string_view, std::string>> names;
  for (CondId c : order) {
    if (declared_[c] || !declaration) {
      names.emplace_back(conds_.name(c), cond_pointer_[c]);
      continue;
    }
    std::string near = read_.request.warnings.size() < kMostWarnings ? nearest_name(conds_.name(c), declared) : "";
    warn({"undeclared-condition", cond_pointer_[c],
          "condition " + in_quotes(conds_.name(c)) + " is not declared in \"conditions\"" +
              (near.empty() ? "" : " (did you mean " + in_quotes(near) + "?)"),
          std::move(near)});
  }
  similar_names(names, "conditions");
  names.clear();
  for (ActionId a = 0; a < action_info_.size(); ++a)
    if (action_info_[a].defined) names.emplace_back(actions_.name(a), "/actions/" + std::string(actions_.name(a)));
  similar_names(names, "actions");
}

// similar-names for each of `names` (name, pointer) whose folded() key an earlier one has: the
// keys sorted (stable: the earliest of equal keys first), no map to allocate per name.
void Reader::similar_names(const std::vector<std::pair<std::string_view, std::string>>& names, const char* what) {
  std::vector<std::pair<std::string, std::size_t>> keys;
  for (std::size_t i = 0; i < names.size(); ++i) keys.emplace_back(folded(names[i].first), i);
  std::sort(keys.begin(), keys.end());
  std::vector<std::size_t> earlier(names.size(), names.size());  // by name: the first with its key
  for (std::size_t k = 1; k < keys.size(); ++k)
    if (keys[k].first == keys[k - 1].first)
      earlier[keys[k].second] =
          earlier[keys[k - 1].second] < names.size() ? earlier[keys[k - 1].second] : keys[k - 1].second;
  for (std::size_t i = 0; i < names.size(); ++i)
    if (earlier[i] < names.size()) {
      const std::string_view first = names[earlier[i]].first;
      warn({"similar-names", names[i].second,
            std::string(what) + " " + in_quotes(names[i].first) + " and " + in_quotes(first) +
                " differ only in case or '_'",
            std::string(first)});
    }
}

std::string Reader::nearest_action(std::string_view name) const {
  std::vector<std::string_view> defined;
  for (ActionId a = 0; a < action_info_.size(); ++a)
    if (action_info_[a].defined) defined.push_back(actions_.name(a));
  return nearest_name(name, defined);
}

ActionId Reader::action_id(std::string_view name) {
  if (const ActionId id = actions_.find(name); id != NameTable::npos) return id;
  read_.request.model.actions.push_back({std::string(name), {}, {}});
  action_info_.emplace_back();
  return actions_.add(name);
}

// The provisional ids in the order of their first use, section by section.
std::vector<CondId> Reader::first_use_order() const {
  std::vector<CondId> order(cond_use_.size());
  std::iota(order.begin(), order.end(), CondId{0});
  std::stable_sort(order.begin(), order.end(), [&](CondId a, CondId b) { return cond_use_[a] < cond_use_[b]; });
  return order;
}

// Conditions in `order`.
void Reader::number_conditions(const std::vector<CondId>& order) {
  Model& m = read_.request.model;
  m.conditions.resize(order.size());
  for (std::size_t i = 0; i < order.size(); ++i) m.conditions[i] = conds_.name(order[i]);
  if (std::is_sorted(order.begin(), order.end())) return;
  std::vector<CondId> new_id(order.size());
  for (std::size_t i = 0; i < order.size(); ++i) new_id[order[i]] = static_cast<CondId>(i);
  auto renumber = [&](std::vector<Lit>& lits) {
    for (Lit& l : lits) l.cond = new_id[l.cond];
  };
  for (Action& a : m.actions) {
    renumber(a.pre);
    renumber(a.post);
    renumber(a.post_fail);
  }
  for (Node& n : m.nodes)
    if (n.type == NodeType::condition) n.lit.cond = new_id[n.lit.cond];
  renumber(m.goal);
}

// Defined actions in the order of "actions", then the unknown ones in the tree's order (their
// stand-ins); a key whose value was no action and that no node names is dropped.
void Reader::number_actions() {
  std::vector<ActionId> order;
  for (ActionId a = 0; a < action_info_.size(); ++a)
    if (action_info_[a].defined || action_info_[a].first_node != std::numeric_limits<NodeId>::max()) order.push_back(a);
  auto rank = [&](ActionId a) {
    const ActionInfo& i = action_info_[a];
    return i.defined ? std::pair<int, std::uint32_t>{0, i.order} : std::pair<int, std::uint32_t>{1, i.first_node};
  };
  auto before = [&](ActionId a, ActionId b) { return rank(a) < rank(b); };
  if (!std::is_sorted(order.begin(), order.end(), before)) std::sort(order.begin(), order.end(), before);
  Model& m = read_.request.model;
  if (order.size() == m.actions.size() && std::is_sorted(order.begin(), order.end())) return;
  std::vector<ActionId> new_id(m.actions.size());
  std::vector<Action> actions(order.size());
  for (std::size_t i = 0; i < order.size(); ++i) {
    new_id[order[i]] = static_cast<ActionId>(i);
    actions[i] = std::move(m.actions[order[i]]);
  }
  m.actions = std::move(actions);
  for (Node& n : m.nodes)
    if (n.type == NodeType::action) n.action = new_id[n.action];
}

DocumentRead Reader::finish() {
  std::vector<ActionId> unknown;
  for (ActionId a = 0; a < action_info_.size(); ++a)
    if (!action_info_[a].defined && action_info_[a].first_node != std::numeric_limits<NodeId>::max())
      unknown.push_back(a);
  std::sort(unknown.begin(), unknown.end(),
            [&](ActionId a, ActionId b) { return action_info_[a].first_node < action_info_[b].first_node; });
  for (ActionId a : unknown) {
    const std::string& name = read_.request.model.actions[a].name;
    const std::string near = read_.model.size() < kMostWarnings ? nearest_action(name) : "";
    read_.model.push_back(
        {action_info_[a].first_pointer,
         "unknown action " + in_quotes(name) + (near.empty() ? "" : " (did you mean " + in_quotes(near) + "?)")});
  }
  read_.request.node_names.resize(read_.request.model.nodes.size());
  // With schema errors the request is refused, and its nodes may not be what their ids say:
  // the conditions keep their provisional ids, named for initial_state's and assume's names.
  read_.request.declared_conditions = static_cast<std::size_t>(std::count(declared_.begin(), declared_.end(), true));
  if (read_.schema.empty()) {
    const std::vector<CondId> order = first_use_order();
    condition_warnings(order);
    number_conditions(order);
    number_actions();
  } else {
    for (CondId c = 0; c < conds_.size(); ++c) read_.request.model.conditions.push_back(std::string(conds_.name(c)));
  }
  return std::move(read_);
}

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

}  // namespace

std::optional<std::string> literal_problem(std::string_view text) {
  std::vector<ProblemError> errors;
  if (valid_name(signed_name(text).name, "", "condition", errors)) return std::nullopt;
  return errors.front().detail;
}

Problem malformed_problem(std::string_view body, const MalformedAt& m) {
  std::size_t end = std::min(m.position, body.size());
  std::size_t line = 1, column = 0;
  for (std::size_t i = 0; i < end; ++i) {
    if (body[i] == '\n') {
      ++line;
      column = 0;
    } else {
      ++column;
    }
  }
  std::string detail = "line " + std::to_string(line) + ", column " + std::to_string(std::max<std::size_t>(column, 1)) +
                       ": " + printable(m.message);
  Problem p = malformed_json(detail);
  p.errors.push_back({m.pointer, std::move(detail)});
  return p;
}

std::size_t max_levels(const Limits& limits) { return 2 * limits.max_depth + 1; }

LimitHit too_deep(const Limits& limits, std::string pointer) {
  return {limit_exceeded("the document nests deeper than " + std::to_string(max_levels(limits)) +
                             " levels (a tree may be at most " + std::to_string(limits.max_depth) + " levels deep)",
                         std::move(pointer))};
}

struct DocumentBuilder::Impl {
  explicit Impl(const Limits& limits) : reader(limits, {}) {}
  Reader reader;
};

DocumentBuilder::DocumentBuilder(const Limits& limits) : impl_(std::make_unique<Impl>(limits)) {}
DocumentBuilder::~DocumentBuilder() = default;
void DocumentBuilder::null() { impl_->reader.null(); }
void DocumentBuilder::boolean(bool v) { impl_->reader.boolean(v); }
void DocumentBuilder::count(std::uint64_t n) { impl_->reader.number({true, n, {}}); }
void DocumentBuilder::string(std::string_view v) { impl_->reader.string(v); }
void DocumentBuilder::start_object() { impl_->reader.start_object(); }
void DocumentBuilder::key(std::string_view k) { impl_->reader.key(k); }
void DocumentBuilder::end_object() { impl_->reader.end_object(); }
void DocumentBuilder::start_array() { impl_->reader.start_array(); }
void DocumentBuilder::end_array() { impl_->reader.end_array(); }
DocumentRead DocumentBuilder::finish() { return impl_->reader.finish(); }

void DocumentBuilder::value(const nlohmann::ordered_json& v) {
  using Json = nlohmann::ordered_json;
  struct Open {
    const Json* container;
    Json::const_iterator next;
  };
  std::vector<Open> open;
  const Json* at = &v;
  for (;;) {
    switch (at->type()) {
      case Json::value_t::object:
        start_object();
        open.push_back({at, at->begin()});
        break;
      case Json::value_t::array:
        start_array();
        open.push_back({at, at->begin()});
        break;
      case Json::value_t::null: null(); break;
      case Json::value_t::boolean: boolean(at->get<bool>()); break;
      case Json::value_t::number_unsigned: count(at->get<std::uint64_t>()); break;
      case Json::value_t::number_integer:
        if (at->get<std::int64_t>() >= 0) {
          count(static_cast<std::uint64_t>(at->get<std::int64_t>()));
          break;
        }
        [[fallthrough]];
      case Json::value_t::string: string(at->get_ref<const std::string&>()); break;
      default: {  // a negative or fractional number, as written
        const std::string text = at->dump();
        impl_->reader.number({false, 0, text});
      }
    }
    at = nullptr;
    while (!open.empty() && !at) {
      Open& top = open.back();
      if (top.next == top.container->end()) {
        if (top.container->is_object())
          end_object();
        else
          end_array();
        open.pop_back();
        continue;
      }
      if (top.container->is_object()) key(top.next.key());
      at = &*top.next;
      ++top.next;
    }
    if (!at) return;
  }
}

DocumentRead read_document(std::string_view body, const Limits& limits) {
  Reader reader(limits, body);
  parse_json(body, reader);  // a syntax error throws, from Reader::malformed
  return reader.finish();
}

namespace {

// Drops the errors of the document's own `field` (a pointer), which a replacement stands for.
void drop_errors_under(std::vector<ProblemError>& errors, const std::string& field) {
  std::erase_if(errors, [&](const ProblemError& e) {
    return e.pointer == field || std::string_view(e.pointer).starts_with(field + "/");
  });
}

}  // namespace

void replace_state(DocumentRead& read, const std::vector<std::string>& literals) {
  drop_errors_under(read.schema, "/initial_state");
  read.state_given = true;
  read.state.clear();
  for (const std::string& text : literals) {
    const SignedName l = signed_name(text);
    read.state.push_back({std::string(l.name), l.positive, pointer_join("/initial_state", l.name)});
  }
}

void replace_assume(DocumentRead& read, const std::vector<std::vector<std::string>>& clauses) {
  drop_errors_under(read.schema, "/assume");
  read.assume.clear();
  for (std::size_t i = 0; i < clauses.size(); ++i) {
    DocumentRead::ClauseRead clause{pointer_join("/assume", i), clauses[i].size(), {}};
    for (std::size_t j = 0; j < clauses[i].size(); ++j) {
      const std::string at = pointer_join(clause.pointer, j);
      const SignedName l = signed_name(clauses[i][j]);
      if (valid_name(l.name, at, "condition", read.schema))
        clause.literals.push_back({std::string(l.name), l.positive, at});
    }
    read.assume.push_back(std::move(clause));
  }
}

}  // namespace cbt::api::detail
