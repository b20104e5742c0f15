#include "api/btcpp_xml.hpp"

#include <algorithm>
#include <array>
#include <cctype>
#include <cstring>
#include <deque>
#include <filesystem>
#include <limits>
#include <map>
#include <memory>
#include <set>
#include <tuple>
#include <unordered_map>
#include <unordered_set>

#include <pugixml.hpp>

#include "api/btcpp_ports.hpp"
#include "api/btcpp_script.hpp"
#include "api/document_reader.hpp"
#include "api/json_dom.hpp"
#include "api/json_events.hpp"
#include "api/json_pointer.hpp"
#include "api/suggest.hpp"
#include "api/text.hpp"
#include "api/xml_text.hpp"
#include "core/model/deadline.hpp"

namespace cbt::api {
namespace {

using xml::attribute;
using xml::elements;
using xml::first_element;
using xml::models_action;
using xml::next_element;
using XmlNode = xml::Node;  // not Node: cbt::Node is the model's (a unity batch sees both)
using xml::Source;
using Json = nlohmann::ordered_json;

// What a BehaviorTree.CPP node ID means here: a node type of the wire format. A declared
// `pass` (a custom decorator that ticks its child once and returns its status) is a repeat of
// count 1.
using Kind = NodeType;

struct Builtin {
  std::string_view id;
  Kind kind;
  std::array<std::string_view, 3> ports;  // the attributes it reads, "" past the last
};

// The built-in nodes cbtreq models exactly, v4 names and the v3 ones still met.
constexpr Builtin kBuiltins[] = {
    {"Sequence", Kind::sequence, {}},
    {"SequenceWithMemory", Kind::sequence_with_memory, {}},
    {"SequenceStar", Kind::sequence_with_memory, {}},
    {"ReactiveSequence", Kind::reactive_sequence, {}},
    {"Fallback", Kind::fallback, {}},
    {"FallbackStar", Kind::fallback, {}},
    {"ReactiveFallback", Kind::reactive_fallback, {}},
    {"Parallel", Kind::parallel, {"success_count", "failure_count", "threshold"}},
    {"ParallelAll", Kind::parallel_all, {"max_failures"}},
    {"Inverter", Kind::inverter, {}},
    {"ForceSuccess", Kind::force_success, {}},
    {"ForceFailure", Kind::force_failure, {}},
    {"Repeat", Kind::repeat, {"num_cycles"}},
    {"RetryUntilSuccessful", Kind::retry, {"num_attempts"}},
    {"RetryUntilSuccesful", Kind::retry, {"num_attempts"}},  // v3's spelling
    {"AlwaysSuccess", Kind::always_success, {}},
    {"AlwaysFailure", Kind::always_failure, {}},
    {"IfThenElse", Kind::if_then_else, {}},
    {"WhileDoElse", Kind::while_do_else, {}},
};

// The built-in nodes whose meaning is not one atomic tick over the conditions, and why.
constexpr std::pair<std::string_view, std::string_view> kRefused[] = {
    {"Timeout", "its child's result depends on a deadline across ticks"},
    {"Delay", "it waits across ticks before it ticks its child"},
    {"Sleep", "it returns RUNNING until a time has passed"},
    {"RunOnce", "it remembers across ticks whether its child ran"},
    {"KeepRunningUntilFailure", "it returns RUNNING until its child fails, across ticks"},
    {"SetBlackboard", "it writes the blackboard"},
    {"UnsetBlackboard", "it writes the blackboard"},
    {"Switch2", "it picks a child by a blackboard value"},
    {"Switch3", "it picks a child by a blackboard value"},
    {"Switch4", "it picks a child by a blackboard value"},
    {"Switch5", "it picks a child by a blackboard value"},
    {"Switch6", "it picks a child by a blackboard value"},
    {"TryCatch", "it runs its last child when another fails or is halted, across ticks"},
    {"LoopInt", "it iterates over a blackboard queue"},
    {"LoopDouble", "it iterates over a blackboard queue"},
    {"LoopString", "it iterates over a blackboard queue"},
    {"LoopBool", "it iterates over a blackboard queue"},
    {"SkipUnlessUpdated", "it depends on blackboard updates"},
    {"WaitValueUpdate", "it depends on blackboard updates"},
    {"WasEntryUpdated", "it depends on blackboard updates"},
    {"ManualSelector", "a person picks the child"},
};

}  // namespace

bool builtin_id(std::string_view id) {
  static constexpr std::string_view kStructural[] = {
      "Action", "Condition", "Control", "Decorator", "SubTree", "BehaviorTree", "TreeNodesModel", "root", "include"};
  return std::any_of(std::begin(kBuiltins), std::end(kBuiltins), [&](const Builtin& b) { return b.id == id; }) ||
         std::any_of(std::begin(kRefused), std::end(kRefused), [&](const auto& r) { return r.first == id; }) ||
         id == "Script" || id == "ScriptCondition" || id == "Precondition" ||
         std::find(std::begin(kStructural), std::end(kStructural), id) != std::end(kStructural);
}

namespace {

// v4's scripting attributes (tree_node.cpp): the pre-conditions, checked in this order before
// the node's tick, and the post-conditions, run after it returned Success or Failure.
constexpr const char* kPreConditions[] = {"_failureIf", "_successIf", "_skipIf", "_while"};
constexpr const char* kPostConditions[] = {"_onSuccess", "_onFailure", "_post"};

// The kinds a custom control or decorator may be declared as ("kind" in <TreeNodesModel>,
// "node_kinds" in JSON); the last three are Nav2's, with their ports (nav2_ports()).
constexpr std::pair<std::string_view, Kind> kDeclarable[] = {
    {"sequence", Kind::sequence},
    {"fallback", Kind::fallback},
    {"pass", Kind::repeat},
    {"inverter", Kind::inverter},
    {"force_success", Kind::force_success},
    {"force_failure", Kind::force_failure},
    {"if_then_else", Kind::if_then_else},
    {"reactive_sequence", Kind::reactive_sequence},
    {"reactive_fallback", Kind::reactive_fallback},
    {"sequence_with_memory", Kind::sequence_with_memory},
    {"while_do_else", Kind::while_do_else},
    {"recovery", Kind::recovery},
    {"pipeline_sequence", Kind::pipeline_sequence},
    {"round_robin", Kind::round_robin},
};

bool one_child(Kind k) { return is_decorator(k); }

// The tags whose node is named by an ID attribute.
bool explicit_form(std::string_view tag) {
  return tag == "Action" || tag == "Condition" || tag == "Control" || tag == "Decorator" || tag == "SubTree" ||
         tag == "SubTreePlus";
}

// Literals in an attribute, separated by spaces or commas.
std::vector<std::string> literal_list(const char* text) { return pieces(text, " ,\t\r\n"); }

bool blackboard_value(std::string_view v) { return v.size() >= 2 && v.front() == '{' && v.back() == '}'; }

// An integer attribute as BT.CPP reads it, or nullopt.
std::optional<long long> integer(const char* text) {
  const std::string s(text);
  if (s.empty()) return std::nullopt;
  std::size_t used = 0;
  try {
    const long long v = std::stoll(s, &used);
    if (used != s.size()) return std::nullopt;
    return v;
  } catch (const std::exception&) {
    return std::nullopt;
  }
}

constexpr int kMaxIncludes = 64;             // files read for one request, a cycle of includes included
constexpr std::size_t kNodesPerLook = 1024;  // nodes admitted between two looks at the clock

struct LimitHit {
  Problem problem;
};

// What the XML reader gives: the document reader's read of the document the XML stands for,
// where each of its nodes (by pointer) and model entries came from (of two places of one
// pointer the later holds: a subtree's root over its <SubTree>), or the problem.
struct XmlRead {
  std::optional<detail::DocumentRead> read;
  std::vector<std::pair<std::string, XmlPlace>> places;
  script::Domains domains;                        // the finite domains the scripts name
  std::map<std::string, XmlPlace> domain_places;  // where each key first met a number
  std::map<std::string, std::string> made_for;    // the nodes written for a script: pointer -> its attribute
  std::map<std::string, std::string> subtrees;    // a <SubTree>'s tree root: its pointer -> the SubTree's ID
  std::optional<Problem> problem;
};

class XmlReader {
 public:
  // The JSON fields are looked up once here: an ordered_json finds a key by a linear scan.
  XmlReader(const nlohmann::ordered_json& extra, const Limits& limits, std::uint64_t budget_ms,
            const script::Domains* known = nullptr)
      : known_(known),
        extra_(extra),
        limits_(limits),
        doc_(limits),
        budget_ms_(budget_ms),
        deadline_(std::chrono::milliseconds(budget_ms)) {
    if (!extra_.is_object()) return;
    if (auto files = extra_.find("btcpp_includes"); files != extra_.end() && files->is_object())
      for (const auto& [path, text] : files->items()) include_texts_.emplace(path, &text);
    if (auto actions = extra_.find("actions"); actions != extra_.end() && actions->is_object())
      for (const auto& [id, model] : actions->items()) json_actions_.insert(id);
    if (auto main = extra_.find("main_tree"); main != extra_.end()) {
      if (main->is_string() && !main->get_ref<const std::string&>().empty())
        picked_ = main->get<std::string>();
      else
        invalid_.push_back({"/main_tree", "must be the ID of a <BehaviorTree> (a non-empty string)"});
    }
  }

  // The request the XML stands for, read into the document reader as the tree is expanded;
  // a problem instead when the XML cannot be read.
  XmlRead read(std::string_view xml) {
    XmlRead out;
    try {
      std::optional<Problem> bad;
      if (const auto model = model_file(extra_, bad)) {
        included_.insert(model->first);
        bad = load(model->second, model->first);
      }
      if (!bad) bad = load(std::string(xml), "");
      if (bad) {
        out.problem = std::move(*bad);
        return out;
      }
      read_json_kinds();
      if (const XmlNode main = main_tree()) {
        main_id_ = attribute(main, "ID") ? attribute(main, "ID") : "";
        document(main);
      }
      report_unmodelled();
      dedupe(refused_);
      out.domains = found_;
      out.domain_places = domain_places_;
      if (!invalid_.empty()) {
        out.problem = invalid_document(std::move(invalid_));
        return out;
      }
      out.read = doc_.finish();
      out.places = std::move(places_);
      out.made_for = std::move(made_for_);
      out.subtrees = std::move(subtrees_);
      if (!refused_.empty()) out.problem = model_check_failed(std::move(refused_));
    } catch (const LimitHit& hit) {
      out.problem = hit.problem;
    } catch (const detail::LimitHit& hit) {
      out.problem = hit.problem;
    }
    return out;
  }

 private:
  // An action's model: pre and post as the entry (or, for an instance of a parametric one, the
  // instance) gives them, and where.
  struct ActionModel {
    std::vector<std::string> pre, post;
    XmlPlace place;
    bool may_fail = false;
    std::vector<std::string> post_fail = {};
    bool parametric() const {
      return std::any_of(pre.begin(), pre.end(), api::parametric) ||
             std::any_of(post.begin(), post.end(), api::parametric) ||
             std::any_of(post_fail.begin(), post_fail.end(), api::parametric);
    }
  };

  // Parses one text (the body, or an included file named `origin`) and takes its trees and
  // models; a problem when it is not well-formed XML.
  std::optional<Problem> load(std::string text, const std::string& origin) {
    look_at_the_clock();
    text_bytes_ += text.size();
    if (text_bytes_ > limits_.max_body_bytes)
      throw LimitHit{payload_too_large("the XML and the files it includes have " + std::to_string(text_bytes_) +
                                       " bytes, more than " + std::to_string(limits_.max_body_bytes) + " (the limit)")};
    Source& src = sources_.emplace_back(std::move(text), origin);
    if (std::optional<Problem> p = src.parse()) return p;
    source_of_[src.doc.internal_object()] = &src;
    const XmlNode root = first_element(src.doc);
    if (std::string_view(root.name()) != "root") {
      invalid(root, "the document element must be <root> (BehaviorTree.CPP's format)");
      return std::nullopt;
    }
    if (origin.empty()) root_ = root;
    if (origin.empty() && attribute(root, "main_tree_to_execute")) main_name_ = attribute(root, "main_tree_to_execute");
    if (origin.empty() && attribute(root, "BTCPP_format"))
      v3_ = std::string_view(attribute(root, "BTCPP_format")) == "3";
    for (XmlNode e = first_element(root); e; e = next_element(e)) {
      const std::string_view name = e.name();
      if (name == "BehaviorTree") {
        add_tree(e);
      } else if (name == "TreeNodesModel") {
        read_models(e);
      } else if (name == "include") {
        if (std::optional<Problem> p = include(e)) return p;
      } else {
        invalid(e, "unknown element <" + std::string(name) +
                       "> in <root> (expected <BehaviorTree>, <TreeNodesModel> or <include>)");
      }
    }
    return std::nullopt;
  }

  std::optional<Problem> include(XmlNode e) {
    const char* path = attribute(e, "path");
    if (!path) {
      invalid(e, "<include> needs a path attribute");
      return std::nullopt;
    }
    const auto file = include_texts_.find(path);
    if (file == include_texts_.end() || !file->second->is_string()) {
      refuse(e, std::string("<include path=\"") + path +
                    "\"> is refused here: the service reads no files (cbtreq solve FILE.xml reads them, or put the "
                    "included trees in the body)");
      return std::nullopt;
    }
    if (std::find(loading_.begin(), loading_.end(), path) != loading_.end()) {
      refuse(e, std::string("<include path=\"") + path + "\"> includes itself (a cycle of includes)");
      return std::nullopt;
    }
    // Parsed once: a second include of a path brings the same trees again, which
    // BehaviorTree.CPP registers over the first ones.
    if (!included_.insert(path).second) return std::nullopt;
    if (included_.size() > static_cast<std::size_t>(kMaxIncludes)) {
      refuse(e, "more than " + std::to_string(kMaxIncludes) + " files included");
      return std::nullopt;
    }
    loading_.push_back(path);
    std::optional<Problem> p = load(file->second->get<std::string>(), path);
    loading_.pop_back();
    return p;
  }

  void add_tree(XmlNode e) {
    const std::string id = attribute(e, "ID") ? attribute(e, "ID") : "";
    if (trees_.count(id)) return invalid(e, "a second <BehaviorTree ID=\"" + id + "\">");
    XmlNode child = first_element(e);
    if (!child || next_element(child)) return invalid(e, "a <BehaviorTree> must hold exactly one node (its root)");
    trees_[id] = e;
    tree_order_.push_back(id);
  }

  // <TreeNodesModel>: actions with pre and post, conditions with their literal, custom
  // controls and decorators with their kind. An entry without these (a Groot2 palette's, or
  // one BehaviorTree.CPP writes, with ports and descriptions only) says nothing about the node.
  void read_models(XmlNode models) {
    for (XmlNode e = first_element(models); e; e = next_element(e)) {
      const char* id = attribute(e, "ID");
      if (!id) continue;  // Groot2 writes only entries with an ID; others say nothing about nodes
      const std::string_view what = e.name();
      read_port_defaults(e, id);
      if (models_action(e)) {
        read_action(e, id);
      } else if (what == "Condition") {
        read_condition(e, id);
      } else if (what == "SubTree") {
        tree_models_.try_emplace(id, e);
      } else if ((what == "Control" || what == "Decorator") && attribute(e, "kind")) {
        if (agrees(e, id, std::string("kind=\"") + attribute(e, "kind") + "\""))
          declare(id, attribute(e, "kind"), [&](const std::string& message) { refuse(e, message); });
      }
    }
  }

  void read_action(XmlNode e, const std::string& id) {
    auto list = [&](const char* name) { return literal_list(attribute(e, name) ? attribute(e, name) : ""); };
    ActionModel a{list("pre"), list("post"), place(e), false, list("post_fail")};
    if (const char* may_fail = attribute(e, "may_fail")) {
      if (std::string_view(may_fail) != "true" && std::string_view(may_fail) != "false")
        return refuse(e, "may_fail of '" + id + "' must be \"true\" or \"false\", not \"" + may_fail + "\"");
      a.may_fail = std::string_view(may_fail) == "true";
    }
    std::string meaning = "pre=\"" + joined(a.pre) + "\" post=\"" + joined(a.post) + "\"";
    if (a.may_fail) meaning += " may_fail=\"true\"";
    if (!a.post_fail.empty()) meaning += " post_fail=\"" + joined(a.post_fail) + "\"";
    if (!agrees(e, id, meaning) || !templates_ok(e, id, a)) return;
    if (actions_.emplace(id, std::move(a)).second) action_order_.push_back(id);
  }

  // A condition's literal (without one, it tests its ID, unless another entry says what).
  void read_condition(XmlNode e, const std::string& id) {
    const char* given = attribute(e, "literal");
    if (!given) {
      conditions_.try_emplace(id, id);
      return;
    }
    const std::string literal = given;
    if (const std::optional<std::string> wrong = template_problem(literal))
      refuse(e, "the literal of '" + id + "': " + *wrong);
    else if (agrees(e, id, "literal=\"" + literal + "\""))
      conditions_[id] = literal;
  }

  // The defaults of an entry's <input_port name default>s: the value a parametric literal takes
  // where an instance does not set the port (the first entry to give one holds).
  void read_port_defaults(XmlNode e, const std::string& id) {
    for (XmlNode port = first_element(e); port; port = next_element(port))
      if (std::string_view(port.name()) == "input_port" && attribute(port, "name") && attribute(port, "default"))
        port_defaults_[id].try_emplace(attribute(port, "name"), attribute(port, "default"));
  }

  // Whether the parametric literals of an action's model are well formed (the others are the
  // document reader's to check, at the entry's line too); a 422 at the entry when not.
  bool templates_ok(XmlNode e, const std::string& id, const ActionModel& a) {
    bool ok = true;
    for (const auto* list : {&a.pre, &a.post, &a.post_fail})
      for (const std::string& literal : *list)
        if (literal.find_first_of("{}") != std::string::npos)
          if (const std::optional<std::string> wrong = template_problem(literal)) {
            refuse(e, "the model of '" + id + "': " + *wrong);
            ok = false;
          }
    return ok;
  }

  // Whether `meaning` agrees with what an earlier model entry said `id` means (the first one
  // holds); when not, a 422 at `e` naming the other place.
  bool agrees(XmlNode e, const std::string& id, const std::string& meaning) {
    const auto [it, first] = meanings_.try_emplace(id, meaning, place(e));
    if (first || it->second.first == meaning) return true;
    refuse(e, "a second model of '" + id + "' that says otherwise: " + meaning + " here, " + it->second.first + " at " +
                  where(it->second.second));
    return false;
  }
  static std::string where(const XmlPlace& p) {
    return (p.file.empty() ? "" : p.file + ", ") + "line " + std::to_string(p.line) + ", column " +
           std::to_string(p.column);
  }
  static std::string joined(const std::vector<std::string>& literals) {
    std::string out;
    for (const std::string& l : literals) out += (out.empty() ? "" : " ") + l;
    return out;
  }

  // "node_kinds" of the JSON: ID -> a kind, or {"condition": literal}; they win over the XML's.
  void read_json_kinds() {
    if (!extra_.is_object() || !extra_.contains("node_kinds")) return;
    const Json& kinds = extra_["node_kinds"];
    if (!kinds.is_object()) {
      invalid_.push_back({"/node_kinds", "must be an object: node ID -> kind"});
      return;
    }
    for (const auto& [id, value] : kinds.items()) {
      const std::string at = pointer_join("/node_kinds", id);
      if (value.is_object() && value.size() == 1 && value.contains("condition") && value["condition"].is_string()) {
        json_conditions_[id] = value["condition"].get<std::string>();
        kinds_.erase(id);
      } else if (value.is_string()) {
        declare(id, value.get<std::string>(), [&](const std::string& message) { invalid_.push_back({at, message}); });
      } else {
        invalid_.push_back({at, "must be a kind (" + declarable_kinds() + ") or {\"condition\": literal}"});
      }
    }
  }

  template <class Report>
  void declare(const std::string& id, const std::string& kind, Report report) {
    kinds_.erase(id);
    misdeclared_.erase(id);
    for (const auto& [name, k] : kDeclarable)
      if (name == kind) {
        kinds_[id] = k;
        return;
      }
    misdeclared_.insert(id);
    report("unknown kind '" + kind + "' for '" + id + "': one of " + declarable_kinds());
  }

  XmlNode main_tree() {
    if (!invalid_.empty()) return XmlNode();
    if (trees_.empty()) {
      invalid(root_, "no <BehaviorTree> in the document");
      return XmlNode();
    }
    std::string ids;
    for (const std::string& id : tree_order_) ids += (ids.empty() ? "" : ", ") + id;
    if (picked_.empty() && main_name_.empty() && trees_.size() > 1) {
      invalid(root_, "several <BehaviorTree>s (" + ids +
                         ") and no main_tree_to_execute on <root>: pick one with --main-tree ID (\"main_tree\" in "
                         "JSON, ?main_tree=ID over HTTP), as createTree(ID) does");
      return XmlNode();
    }
    const std::string& name = !picked_.empty() ? picked_ : main_name_.empty() ? tree_order_[0] : main_name_;
    auto it = trees_.find(name);
    if (it == trees_.end()) {
      invalid(root_, std::string(picked_.empty() ? "main_tree_to_execute" : "main_tree") + " names \"" + name +
                         "\", but no <BehaviorTree> has that ID (the trees: " + ids + ")");
      return XmlNode();
    }
    return it->second;
  }

  // Where an element's start tag begins ('<' is the byte before its name).
  XmlPlace place(XmlNode e) const {
    if (!e) return {1, 1, "", ""};
    const auto src = source_of_.find(e.root().internal_object());
    if (src == source_of_.end()) return {1, 1, e.name(), ""};
    return src->second->place(e);
  }
  void invalid(XmlNode e, std::string message) { invalid_.push_back({"", std::move(message), place(e)}); }
  void refuse(XmlNode e, std::string message) { refused_.push_back({"", std::move(message), place(e)}); }

  // The expansion, without recursion: a stack of steps, each a node to read from an element or
  // events to write once everything above it in the stack is written. A node's children are
  // met one at a time (a Children step holds the next), so the stack grows with the depth of
  // the tree, not its width.
  struct Step {
    enum class Kind { node, children, close_object, close_children, end_subtree, then };
    Kind kind = Kind::node;
    XmlNode e{};                           // node: its element; children: the next child
    std::string pointer{};                 // node: where it stands; children: the parent's
    std::size_t depth = 0;                 // of the node (children: of the next child)
    std::string name{};                    // node: the name it takes when it has none of its own
    long long index = 0;                   // children: the next child's
    script::Under under{};                 // node: how its parent takes it (the root's by default)
    NodeType parent = NodeType::sequence;  // children: the parent's kind
    bool scripted = false;                 // node: its scripting attributes are written around it already
    std::function<void()> then{};          // then: events to write
  };

  void expand(XmlNode root) {
    std::vector<Step> stack;
    stack.push_back({Step::Kind::node, root, "/tree", 1});
    while (!stack.empty()) {
      Step s = std::move(stack.back());
      stack.pop_back();
      switch (s.kind) {
        case Step::Kind::node: node(s, stack); break;
        case Step::Kind::children:
          if (!s.e) {
            close_children();
            break;
          }
          stack.push_back({Step::Kind::children, next_element(s.e), s.pointer, s.depth, "", s.index + 1, {}, s.parent});
          stack.push_back({Step::Kind::node, s.e,
                           pointer_join(s.pointer + "/children", static_cast<std::size_t>(s.index)), s.depth, "", 0,
                           script::under(s.parent, s.index, s.parent == Kind::if_then_else ? siblings(s.e) : 0)});
          break;
        case Step::Kind::close_object: doc_.end_object(); break;
        case Step::Kind::close_children: close_children(); break;
        case Step::Kind::end_subtree:
          expanding_.pop_back();
          calls_.pop_back();
          break;
        case Step::Kind::then: s.then(); break;
      }
    }
  }

  // How many children the parent of a first child `e` has.
  static std::size_t siblings(XmlNode e) {
    std::size_t n = 0;
    for (; e; e = next_element(e)) ++n;
    return n;
  }

  void open_node(std::string_view type, const std::string& name) {
    doc_.start_object();
    doc_.key("type");
    doc_.string(type);
    if (!name.empty()) {
      doc_.key("name");
      doc_.string(name);
    }
  }
  // A control node whose children come next, closed by close_children().
  void open_parent(std::string_view type, const std::string& name) {
    open_node(type, name);
    doc_.key("children");
    doc_.start_array();
  }
  void close_children() {
    doc_.end_array();
    doc_.end_object();
  }
  // What stands for a node that is refused (the request is refused with it, so any node does):
  // a sequence of the element's children, read on so that their errors are reported too.
  void refused_node(const Step& s, std::vector<Step>& stack) {
    if (!first_element(s.e)) return refused_leaf();
    open_node("sequence", "");
    children(s, first_element(s.e), Kind::sequence, stack);
  }
  void refused_leaf() {
    open_node("always_success", "");
    doc_.end_object();
  }
  // A node's children, the first one next, under a parent of kind k.
  void children(const Step& s, XmlNode first, Kind k, std::vector<Step>& stack) {
    doc_.key("children");
    doc_.start_array();
    stack.push_back({Step::Kind::children, first, s.pointer, s.depth + 1, "", 0, {}, k});
  }

  // The node an element stands for.
  void node(const Step& s, std::vector<Step>& stack) {
    const XmlNode e = s.e;
    admit(s.pointer, e, s.depth);
    const std::string_view tag = e.name();
    const char* id_attr = explicit_form(tag) ? attribute(e, "ID") : e.name();
    if (!id_attr) {
      invalid(e, "<" + std::string(tag) + "> needs an ID attribute");
      return refused_node(s, stack);
    }
    const std::string id = id_attr;
    if (!s.scripted && scripted(e)) return scripts(s, id, stack);
    if (tag == "SubTree" || tag == "SubTreePlus") return subtree(s, id, stack);
    if (attribute(e, "_onHalted"))
      refuse(e, "_onHalted runs when a node is halted, which no run of one atomic tick does: cbtreq does not model it");
    const std::string name = attribute(e, "name") ? attribute(e, "name") : s.name;
    if (id == "Script") return script(s, name);
    if (id == "ScriptCondition") return script_condition(s, name);
    if (id == "Precondition") return precondition(s, name, stack);
    if (auto refused =
            std::find_if(std::begin(kRefused), std::end(kRefused), [&](const auto& r) { return r.first == id; });
        refused != std::end(kRefused)) {
      refuse(e, id + " cannot be modelled exactly: " + std::string(refused->second));
      return refused_node(s, stack);
    }
    for (const Builtin& b : kBuiltins)
      if (b.id == id) return inner(s, id, b.kind, &b, name, stack);
    if (auto k = kinds_.find(id); k != kinds_.end()) return inner(s, id, k->second, nullptr, name, stack);
    leaf(s, id, tag, name, stack);
  }

  // A <SubTree>: its tree's root stands in its place (the SubTree element is no node of its own).
  void subtree(const Step& s, const std::string& id, std::vector<Step>& stack) {
    auto it = trees_.find(id);
    if (it == trees_.end()) {
      refuse(s.e, "no <BehaviorTree ID=\"" + id + "\"> for this <SubTree>");
      return refused_node(s, stack);
    }
    if (std::find(expanding_.begin(), expanding_.end(), id) != expanding_.end()) {
      std::string cycle;
      for (auto at = std::find(expanding_.begin(), expanding_.end(), id); at != expanding_.end(); ++at)
        cycle += *at + " -> ";
      refuse(s.e, "a cycle of subtrees: " + cycle + id);
      return refused_node(s, stack);
    }
    if (expanding_.size() >= limits_.max_depth)  // a chain of subtrees, each only the next one's SubTree
      throw LimitHit{located(
          limit_exceeded("subtrees nested more than " + std::to_string(limits_.max_depth) + " deep (the depth limit)",
                         s.pointer),
          s.e)};
    --nodes_;
    subtrees_.emplace(s.pointer, id);  // a SubTree whose tree is a SubTree: the outer one names it
    expanding_.push_back(id);
    calls_.push_back(s.e);
    stack.push_back({Step::Kind::end_subtree});
    stack.push_back({Step::Kind::node, first_element(it->second), s.pointer, s.depth, s.name, 0, s.under});
  }

  // How many children a node of kind k takes, in words for the error.
  struct Arity {
    std::size_t least, most;
    const char* want;
  };
  static Arity arity_of(Kind k) {
    if (k == Kind::always_success || k == Kind::always_failure) return {0, 0, "no children"};
    if (base_type(k) == Kind::if_then_else) return {2, 3, "two or three children"};
    if (k == Kind::recovery) return {2, 2, "two children, the action and its recovery,"};
    if (one_child(k)) return {1, 1, "exactly one child"};
    return {1, SIZE_MAX, "at least one child"};
  }

  // What is wrong with `kids` children under a node of kind k, if anything.
  static std::optional<std::string> wrong_arity(Kind k, const std::string& id, std::size_t kids) {
    const Arity a = arity_of(k);
    if (kids >= a.least && kids <= a.most) return std::nullopt;
    return id + " takes " + a.want + ", not " + std::to_string(kids);
  }

  // ParallelAll's max_failures, when given as a number: a count from 1 to the children, a
  // negative one counted from the end (k + 1 + v, as ParallelAllNode::setFailureThreshold()).
  void max_failures(XmlNode e, std::size_t kids) {
    const char* given = attribute(e, "max_failures");
    if (!given || blackboard_value(given)) return;
    const std::optional<long long> v = integer(given);
    const long long resolved = v ? (*v < 0 ? static_cast<long long>(kids) + 1 + *v : *v) : 0;
    if (resolved < 1 || resolved > static_cast<long long>(kids)) {
      refuse(e, std::string("max_failures \"") + given + "\" is no count from 1 to the " + std::to_string(kids) +
                    " children (nor from -" + std::to_string(kids) + " to -1, counted from the end)");
      return;
    }
    doc_.key("max_failures");
    doc_.count(static_cast<std::uint64_t>(resolved));
  }

  // A control or decorator node of kind k (`builtin` when it is one: its ports are checked).
  void inner(const Step& s, const std::string& id, Kind k, const Builtin* builtin, const std::string& name,
             std::vector<Step>& stack) {
    const XmlNode e = s.e;
    if (builtin) check_ports(e, id, *builtin);
    const std::size_t kids = elements(e).size();
    if (std::optional<std::string> wrong = wrong_arity(k, id, kids)) {
      refuse(e, *wrong);
      return refused_node(s, stack);
    }
    open_node(to_string(k), name);
    if (k == Kind::repeat || k == Kind::retry) {  // a declared one is a pass: once
      doc_.key("count");
      doc_.count(
          static_cast<std::uint64_t>(builtin ? count(e, id, k == Kind::repeat ? "num_cycles" : "num_attempts", 1) : 1));
    }
    if (k == Kind::parallel) thresholds(e, kids);
    if (k == Kind::parallel_all) max_failures(e, kids);
    nav2_ports(e, k);
    if (one_child(k)) {
      doc_.key("child");
      stack.push_back({Step::Kind::close_object});
      stack.push_back(
          {Step::Kind::node, first_element(e), s.pointer + "/child", s.depth + 1, "", 0, script::kDecorated});
    } else if (kids > 0) {
      every_child_skips(e, k);
      children(s, first_element(e), k, stack);
    } else {
      doc_.end_object();
    }
  }

  // The ports of Nav2's RecoveryNode (number_of_retries, an int, default 1) and RoundRobin
  // (wrap_around, a bool BehaviorTree.CPP reads as true/false/1/0, default false).
  void nav2_ports(XmlNode e, Kind k) {
    const char* port = k == Kind::recovery ? "number_of_retries" : k == Kind::round_robin ? "wrap_around" : nullptr;
    const char* text = port ? attribute(e, port) : nullptr;
    if (!text) return;
    if (blackboard_value(text))
      return refuse(e, std::string(port) + " holds a blackboard entry, which cbtreq does not read");
    if (k == Kind::round_robin) {
      const std::string_view v = text;
      const bool on = v == "true" || v == "True" || v == "TRUE" || v == "1";
      if (!on && v != "false" && v != "False" && v != "FALSE" && v != "0")
        return refuse(e, std::string("wrap_around must be true or false, not \"") + text + "\"");
      doc_.key("wrap_around");
      doc_.boolean(on);
      return;
    }
    const std::optional<long long> v = integer(text);
    if (!v || *v < 0 || *v > std::numeric_limits<std::int32_t>::max())
      return refuse(e, std::string("number_of_retries must be an integer from 0 to 2147483647, not \"") + text + "\"");
    doc_.key("number_of_retries");
    doc_.count(static_cast<std::uint64_t>(*v));
  }

  // One more node of the document at `pointer`, `depth` levels down, made from element e:
  // within the limits, or the limit's problem.
  void admit(const std::string& pointer, XmlNode e, std::size_t depth) {
    if (nodes_ % kNodesPerLook == 0) look_at_the_clock();
    if (depth > limits_.max_depth)
      throw LimitHit{located(limit_exceeded("the tree is deeper than " + std::to_string(limits_.max_depth) +
                                                " levels (the limit), subtrees expanded",
                                            pointer),
                             e)};
    if (++nodes_ > limits_.max_nodes)
      throw LimitHit{located(limit_exceeded("the tree has more than " + std::to_string(limits_.max_nodes) +
                                                " nodes (the limit), counting every copy of a subtree",
                                            pointer),
                             e)};
    pointer_bytes_ += pointer.size();
    if (pointer_bytes_ > limits_.max_reply_bytes)
      throw LimitHit{
          located(limit_exceeded(pointer_bytes_message(pointer_bytes_, limits_.max_reply_bytes), pointer), e)};
    places_.emplace_back(pointer, place(e));
  }

  // A built-in's attributes: its ports, `name`, the `_`-attributes Groot2 keeps; a port must
  // hold a value, not a blackboard entry.
  void check_ports(XmlNode e, const std::string& id, const Builtin& b) {
    for (const pugi::xml_attribute a : e.attributes()) {
      const std::string_view name = a.name();
      if (name == "name" || name == "ID" || name.front() == '_') continue;
      if (std::find(b.ports.begin(), b.ports.end(), name) == b.ports.end()) {
        refuse(e, id + " has no port '" + std::string(name) + "'");
      } else if (blackboard_value(a.value())) {
        refuse(e, "the port " + std::string(name) + " of " + id + " takes its value from the blackboard (" + a.value() +
                      "): cbtreq needs a number");
      }
    }
  }

  // num_cycles or num_attempts: an integer >= 1 (-1, forever, is no single tick).
  long long count(XmlNode e, const std::string& id, const char* port, long long stand_in) {
    const char* text = attribute(e, port);
    if (!text) {
      refuse(e, id + " needs " + port);
      return stand_in;
    }
    if (blackboard_value(text)) return stand_in;  // check_ports() said so
    const std::optional<long long> v = integer(text);
    if (!v || *v < 1 || *v > 1'000'000) {
      refuse(e, std::string(port) + " must be an integer from 1 to 1000000, not \"" + text + "\"" +
                    (v && *v < 0 ? " (a negative count repeats forever: no single tick)" : ""));
      return stand_in;
    }
    return *v;
  }

  // v4: success_count (default -1: all) and failure_count (default 1), negative ones counted
  // from the end (k + 1 + v); v3: threshold M, failing once M is out of reach.
  void thresholds(XmlNode e, std::size_t k) {
    const auto kids = static_cast<long long>(k);
    auto read = [&](const char* port, long long fallback) -> long long {
      const char* text = attribute(e, port);
      if (!text || blackboard_value(text)) return fallback;
      const std::optional<long long> v = integer(text);
      const long long resolved = v ? (*v < 0 ? kids + 1 + *v : *v) : 0;
      if (!v || resolved < 1 || resolved > kids) {
        refuse(e, std::string(port) + " \"" + text + "\" is no count from 1 to the " + std::to_string(k) +
                      " children (negative counts from the end)");
        return fallback;
      }
      return resolved;
    };
    const bool v3 =
        attribute(e, "threshold") || (v3_ && !attribute(e, "success_count") && !attribute(e, "failure_count"));
    if (v3 && (attribute(e, "success_count") || attribute(e, "failure_count")))
      refuse(e, "threshold (v3) together with success_count or failure_count (v4)");
    const long long success = v3 ? read("threshold", kids) : read("success_count", kids);
    const long long failure = v3 ? kids - success + 1 : read("failure_count", 1);
    doc_.key("success_threshold");
    doc_.count(static_cast<std::uint64_t>(success));
    doc_.key("failure_threshold");
    doc_.count(static_cast<std::uint64_t>(failure));
  }

  // An action or a condition, by its model; a leaf without one is listed (all of them at once).
  void leaf(const Step& s, const std::string& id, std::string_view tag, const std::string& name,
            std::vector<Step>& stack) {
    const XmlNode e = s.e;
    if (first_element(e) && misdeclared_.count(id)) return refused_node(s, stack);  // its declaration said so
    if (first_element(e)) {
      refuse(e, "'" + id + "' has children but is no built-in node: declare what it means with <" +
                    (tag == "Decorator" ? "Decorator" : "Control") + " ID=\"" + id +
                    "\" kind=\"...\"/> in <TreeNodesModel> (or in \"node_kinds\"), kind one of " + declarable_kinds());
      return refused_node(s, stack);
    }
    auto emit = [&](std::string_view type, std::string_view field, std::string_view value) {
      open_node(type, name);
      doc_.key(field);
      doc_.string(value);
      doc_.end_object();
    };
    if (json_actions_.count(id)) return emit("action", "action", id);
    if (auto c = json_conditions_.find(id); c != json_conditions_.end())
      return emit("condition", "condition", c->second);
    if (auto a = actions_.find(id); a != actions_.end()) {
      const std::optional<std::string> action = instance_of(e, id, a->second);
      return action ? emit("action", "action", *action) : refused_leaf();
    }
    if (auto c = conditions_.find(id); c != conditions_.end())
      return emit("condition", "condition", filled(e, id, {c->second}).literals[0]);
    if (tag == "Condition") return emit("condition", "condition", id);
    if (!unmodelled_.count(id)) unmodelled_order_.emplace_back(id, place(e));
    unmodelled_.insert(id);
    refused_leaf();
  }

  // An instance's literals with its ports filled in (its attribute, else the model's default);
  // a 422 at the instance for a port without a value.
  Filled filled(XmlNode e, const std::string& id, const std::vector<std::string>& literals) {
    const auto defaults = port_defaults_.find(id);
    Filled f = fill(literals, [&](const std::string& port) -> std::optional<std::string> {
      if (const char* given = attribute(e, port.c_str())) return port_value(given, port);
      if (defaults != port_defaults_.end())
        if (const auto d = defaults->second.find(port); d != defaults->second.end()) return port_value(d->second, port);
      return std::nullopt;
    });
    if (!f.missing.empty())
      refuse(e, "the model of '" + id + "' names the port {" + f.missing +
                    "}, which this instance does not set and the model gives no default for (<input_port name=\"" +
                    f.missing + "\" default=\"...\"/>)");
    return f;
  }

  // The action an instance of a modelled action ID runs: the ID itself, or for a parametric model
  // the ID with the instance's port values (`Navigate__pantry`), one action per distinct filling;
  // nothing when the instance is refused.
  std::optional<std::string> instance_of(XmlNode e, const std::string& id, const ActionModel& a) {
    if (!a.parametric()) return id;
    std::vector<std::string> literals = a.pre;
    literals.insert(literals.end(), a.post.begin(), a.post.end());
    literals.insert(literals.end(), a.post_fail.begin(), a.post_fail.end());
    Filled f = filled(e, id, literals);
    if (!f.missing.empty()) return std::nullopt;
    std::string name = id;
    for (const std::string& v : f.values) name += "__" + v;
    if (actions_.count(name) || json_actions_.count(name)) {
      refuse(e, "this instance of '" + id + "' would be the action '" + name + "', which is another action's ID");
      return std::nullopt;
    }
    const auto pre_end = f.literals.begin() + static_cast<std::ptrdiff_t>(a.pre.size());
    const auto post_end = pre_end + static_cast<std::ptrdiff_t>(a.post.size());
    ActionModel instance{
        {f.literals.begin(), pre_end}, {pre_end, post_end}, place(e), a.may_fail, {post_end, f.literals.end()}};
    if (instances_.emplace(name, std::move(instance)).second) instance_order_.push_back(name);
    return name;
  }

  // Each leaf without a model, with the modelled ID nearest to its own (a typo, most often).
  void report_unmodelled() {
    std::vector<std::string_view> modelled(json_actions_.begin(), json_actions_.end());
    for (const auto& entry : actions_) modelled.push_back(entry.first);
    for (const auto* ids : {&conditions_, &json_conditions_})
      for (const auto& entry : *ids) modelled.push_back(entry.first);
    std::sort(modelled.begin(), modelled.end());  // the nearest of equals: the same whatever the hashes
    for (const auto& [id, where] : unmodelled_order_) {
      const std::string near = nearest_name(id, modelled);
      refused_.push_back({"",
                          "no model for the leaf '" + id + "'" +
                              (near.empty() ? "" : " (did you mean '" + near + "'?)") + ": give it <Action ID=\"" + id +
                              "\" pre=\"...\" post=\"...\"/> or <Condition ID=\"" + id +
                              "\" literal=\"...\"/> in <TreeNodesModel> (or \"actions\" in JSON)",
                          where});
    }
  }

  // BehaviorTree.CPP's scripts (docs/btcpp.md, "Scripts"), written as the nodes they amount to
  // with keys as conditions: Script an action, ScriptCondition and Precondition conditions
  // under a sequence or fallback, and the scripting attributes as nodes around the node,
  // outermost first (tree_node.cpp's order: _failureIf, _successIf, _skipIf, _while before the
  // tick; _onSuccess or _onFailure, then _post, after a Success or Failure, a pre-condition's
  // too; nothing after a skip):
  //   skip     Fallback(G, X) under a sequence, Sequence(!G, X) under a fallback or at the root,
  //            G = !_failureIf && !_successIf && (_skipIf || !_while || !if of a Precondition
  //            with else="SKIPPED")
  //   failure  Fallback(X, Sequence(onFailure + post, AlwaysFailure))
  //   success  Sequence(X, onSuccess + post)
  //   pre      Sequence(!_failureIf, Fallback(_successIf, X))
  // Each wrapper resumes at X when X returns RUNNING, as BehaviorTree.CPP checks no
  // pre-condition of a RUNNING node; where a parent ticks a finished node again without
  // resetting it (checking none then either), pre-conditions are refused.
  using Term = script::Term;

  static bool precondition_skips(XmlNode e) {
    const char* otherwise = attribute(e, "else");
    return std::string_view(e.name()) == "Precondition" && otherwise && std::string_view(otherwise) == "SKIPPED";
  }
  static bool scripted(XmlNode e) {
    for (const char* a : kPreConditions)
      if (attribute(e, a)) return true;
    for (const char* a : kPostConditions)
      if (attribute(e, a)) return true;
    return precondition_skips(e);
  }

  // Whether a node may return SKIPPED: a pre-condition may skip it, or it is a <SubTree> whose
  // root may.
  bool may_skip(XmlNode e) const {
    for (std::size_t hops = 0; e && hops <= trees_.size(); ++hops) {
      if (attribute(e, "_skipIf") || attribute(e, "_while") || precondition_skips(e)) return true;
      const std::string_view tag = e.name();
      const char* id = attribute(e, "ID");
      const auto tree = id && (tag == "SubTree" || tag == "SubTreePlus") ? trees_.find(id) : trees_.end();
      if (tree == trees_.end()) return false;
      e = first_element(tree->second);
    }
    return false;
  }

  // A Sequence or Fallback whose children may all be skipped is skipped itself when they are.
  void every_child_skips(XmlNode e, Kind k) {
    if (script::under(k, 0, 0).skip == script::Skip::unmodelled) return;
    for (XmlNode c = first_element(e); c; c = next_element(c))
      if (!may_skip(c)) return;
    refuse(e,
           "every child of this node may be skipped (_skipIf, _while): BehaviorTree.CPP then skips the node itself, "
           "which cbtreq does not model");
  }

  // Whether a node's subtree may return RUNNING (v4's pauses), so that a _while is checked again.
  bool may_run(XmlNode top) const {
    if (v3_) return false;
    std::vector<XmlNode> todo{top};
    std::set<std::string> seen;
    while (!todo.empty()) {
      const XmlNode e = todo.back();
      todo.pop_back();
      const std::string_view tag = e.name();
      const std::string id = explicit_form(tag) && attribute(e, "ID") ? attribute(e, "ID") : e.name();
      const char* count = attribute(e, id == "Repeat" ? "num_cycles" : "num_attempts");
      const auto kind = kinds_.find(id);
      if (((id == "Repeat" || id.rfind("RetryUntilSucces", 0) == 0) && !(count && std::string_view(count) == "1")) ||
          ((id == "SequenceWithMemory" || id == "SequenceStar") && elements(e).size() > 1) ||
          (kind != kinds_.end() && kind->second != Kind::repeat && execution_only(kind->second) &&
           kind->second != Kind::if_then_else))
        return true;
      if ((tag == "SubTree" || tag == "SubTreePlus") && seen.insert(id).second)
        if (auto tree = trees_.find(id); tree != trees_.end()) todo.push_back(first_element(tree->second));
      for (XmlNode c = first_element(e); c; c = next_element(c)) todo.push_back(c);
    }
    return false;
  }

  static std::string script_error(const char* attr, std::string_view code, const script::Error& error) {
    return std::string(attr) + "=\"" + std::string(code) + "\": " + error.message + " (column " +
           std::to_string(error.offset + 1) + " of the script)";
  }

  // The condition a key names here: itself in the main tree, through each enclosing <SubTree>'s
  // remapping (`key="{outer}"`, `{=}`, _autoremap, its model's port default) outwards; `@key` is
  // the root blackboard's. A 422 at `e` when the key is local to a subtree or set to a constant.
  bool resolved(XmlNode e, const char* attr, std::string& key) {
    for (std::size_t level = calls_.size(); key[0] != '@' && level-- > 0;) {
      const XmlNode call = calls_[level];
      const bool autoremap = attribute(call, "_autoremap") && script::truth(attribute(call, "_autoremap"));
      const char* given = remapping(call, key, autoremap);
      if (given && std::string_view(given) == "{=}") continue;
      if (given && blackboard_value(given)) {
        key = std::string(given + 1, std::strlen(given) - 2);
        continue;
      }
      if (!given && autoremap && key[0] != '_') continue;
      refuse(e, std::string(attr) + ": the key '" + key + "' " +
                    (given ? std::string("is set to the constant \"") + given + "\" by the <SubTree> at " +
                                 where(place(call)) + ": cbtreq's keys are conditions the tree sets"
                           : "is local to the blackboard of the <SubTree> at " + where(place(call)) +
                                 ": remap it there (" + key + "=\"{" + key + "}\", or _autoremap=\"true\")"));
      return false;
    }
    if (key[0] == '@') key.erase(0, 1);
    return true;
  }

  // What a <SubTree> call gives a key of its tree: its attribute of that name, else (without
  // _autoremap) the default of its model's port; nullptr when neither.
  const char* remapping(XmlNode call, const std::string& key, bool autoremap) const {
    if (key == "ID" || key == "name" || key[0] == '_') return nullptr;  // no ports (IsAllowedPortName)
    if (const char* given = attribute(call, key.c_str())) return given;
    const char* id = attribute(call, "ID");
    const auto defaults = port_defaults_.find(id ? id : "");
    if (autoremap || defaults == port_defaults_.end()) return nullptr;
    const auto port = defaults->second.find(key);
    return port == defaults->second.end() ? nullptr : port->second.c_str();
  }

  // The expression of a condition's script in attribute `attr`, its keys resolved; nothing when
  // there is none or it is refused (a 422 at e).
  std::optional<Term> condition_of(XmlNode e, const char* attr) {
    const char* code = attribute(e, attr);
    if (!code) return std::nullopt;
    script::Condition c = script::parse_condition(code, enums_);
    if (c.error) {
      refuse(e, script_error(attr, code, *c.error));
      return std::nullopt;
    }
    bool ok = true;
    script::for_each_key(c.term, [&](std::string& key) { ok = resolved(e, attr, key) && ok; });
    if (!ok) return std::nullopt;
    script::add_values(c.term, found_);
    note_domains(e);
    if (std::optional<std::string> wrong = script::numeric(c.term, domains(), enums_)) {
      refuse(e, std::string(attr) + "=\"" + code + "\": " + *wrong);
      return std::nullopt;
    }
    return std::move(c.term);
  }

  // Where each key of a finite domain first met a number, and a 422 at a domain past kMaxValues.
  void note_domains(XmlNode e) {
    for (const auto& [key, domain] : found_)
      if (domain_places_.try_emplace(key, place(e)).second || domain.values.size() == script::kMaxValues + 1)
        if (domain.values.size() > script::kMaxValues)
          refuse(e, "the key '" + key + "' is compared with or assigned more than " +
                        std::to_string(script::kMaxValues) + " integers");
  }

  // The finite domains: complete on the second read (read_btcpp()), those found so far on the first.
  const script::Domains& domains() const { return known_ ? *known_ : found_; }

  // The assignments of the scripts in `attrs`, run in that order, keys resolved.
  std::vector<script::Assignment> effects_of(XmlNode e, std::initializer_list<const char*> attrs) {
    std::vector<script::Assignment> out;
    for (const char* attr : attrs)
      if (const char* code = attribute(e, attr)) {
        script::Effects f = script::parse_effects(code, enums_);
        if (f.error) refuse(e, script_error(attr, code, *f.error));
        for (script::Assignment& a : f.assignments) {
          if (!resolved(e, attr, a.key) || (a.expression && !value_resolved(e, attr, code, *a.expression))) continue;
          if (a.number) {
            found_[a.key].values.insert(*a.number);
            found_[a.key].named = found_[a.key].named || a.named;
          }
          note_domains(e);
          if (!a.number && domains().count(a.key))
            refuse(e, std::string(attr) + "=\"" + code + "\": assigns a truth value to the key '" + a.key +
                          "', which holds numbers elsewhere");
          out.push_back(std::move(a));
        }
      }
    return out;
  }

  // An assigned expression with its keys resolved and its numbers written as conditions; a 422
  // at e when it cannot be.
  bool value_resolved(XmlNode e, const char* attr, const char* code, Term& t) {
    bool ok = true;
    script::for_each_key(t, [&](std::string& key) { ok = resolved(e, attr, key) && ok; });
    if (!ok) return false;
    script::add_values(t, found_);
    note_domains(e);
    if (std::optional<std::string> wrong = script::numeric(t, domains(), enums_)) {
      refuse(e, std::string(attr) + "=\"" + code + "\": " + *wrong);
      return false;
    }
    return true;
  }

  // What a script's assignments run, in order: an action for each run of constants, and for
  // `key := E` Fallback(Sequence(E, set key), unset key), E read in the state the statements
  // before it left.
  struct EffectStep {
    std::string action;         // a run of constants: the action making them
    std::optional<Term> value;  // key := value: the actions `set` and `unset`
    std::string set, unset;
  };
  std::vector<EffectStep> effect_steps(XmlNode e, const std::string& role,
                                       const std::vector<script::Assignment>& effects) {
    std::vector<EffectStep> out;
    std::vector<script::Assignment> run;
    auto flush = [&](bool always) {
      if (!run.empty() || always) out.push_back({effect_action(e, role, run), std::nullopt, "", ""});
      run.clear();
    };
    for (const script::Assignment& a : effects) {
      if (!a.expression) {
        run.push_back(a);
        continue;
      }
      flush(false);
      script::Assignment set{a.key, true, std::nullopt, std::nullopt, false, a.offset}, unset = set;
      unset.value = false;
      out.push_back({"", a.expression, effect_action(e, role, {set}), effect_action(e, role, {unset})});
    }
    flush(out.empty());
    return out;
  }

  // The nodes of effect_steps() at `pointer` (`admitted`: that node counted already).
  void effects_node(const std::vector<EffectStep>& steps, const std::string& pointer, std::size_t depth, XmlNode e,
                    const std::string& name, bool admitted) {
    if (!admitted) admit(pointer, e, depth);
    if (steps.size() == 1 && !steps[0].value) return action_node(steps[0].action, name);
    open_parent("sequence", name);
    for (std::size_t i = 0; i < steps.size(); ++i) {
      const std::string at = pointer_join(pointer + "/children", i);
      admit(at, e, depth + 1);
      if (!steps[i].value) {
        action_node(steps[i].action, "");
        continue;
      }
      const std::string test = pointer_join(at + "/children", std::size_t{0});
      open_parent("fallback", "");
      admit(test, e, depth + 2);
      open_parent("sequence", "");
      term(*steps[i].value, true, pointer_join(test + "/children", std::size_t{0}), depth + 3, "", e, false, "code");
      admit(pointer_join(test + "/children", std::size_t{1}), e, depth + 3);
      action_node(steps[i].set, "");
      close_children();
      admit(pointer_join(at + "/children", std::size_t{1}), e, depth + 2);
      action_node(steps[i].unset, "");
      close_children();
    }
    close_children();
  }

  // The action that runs `effects` (each key's last value, in order of first assignment), named
  // after `role` and the element's line: the same name for the same effects of one element (a
  // subtree used twice), another otherwise.
  // The literals `effects` leave: each key's last value, in order of first assignment (a key of
  // a finite domain: its value's condition, and not the others').
  std::vector<std::string> effect_literals(const std::vector<script::Assignment>& effects) const {
    std::vector<std::string> keys;
    std::map<std::string, const script::Assignment*> last;
    for (const script::Assignment& a : effects)
      if (last.insert_or_assign(a.key, &a).second) keys.push_back(a.key);
    std::vector<std::string> post;
    for (const std::string& k : keys) {
      const script::Assignment& a = *last[k];
      const auto domain = domains().find(k);
      if (!a.number) {
        post.push_back(a.value ? k : "!" + k);
      } else if (domain != domains().end()) {  // none on the first read, without the domains
        for (const std::int64_t v : domain->second.values)
          post.push_back((v == *a.number ? "" : "!") + script::value_condition(k, v, domains(), enums_));
      }
    }
    return post;
  }

  std::string effect_action(XmlNode e, const std::string& role, const std::vector<script::Assignment>& effects) {
    const std::vector<std::string> post = effect_literals(effects);
    const XmlPlace at = place(e);
    std::string base;
    for (const char c : role) base += std::isalnum(static_cast<unsigned char>(c)) ? c : '_';
    if (!std::isalpha(static_cast<unsigned char>(base[0]))) base = "Script_" + base;
    base += "_L" + std::to_string(at.line);
    for (int n = 1;; ++n) {
      std::string name = n == 1 ? base : base + "_" + std::to_string(n);
      if (actions_.count(name) || json_actions_.count(name) || instances_.count(name)) continue;
      const auto [it, fresh] = script_actions_.try_emplace(name, ActionModel{{}, post, at});
      if (fresh) script_order_.push_back(name);
      const XmlPlace& had = it->second.place;
      if (fresh || (it->second.post == post && had.line == at.line && had.column == at.column && had.file == at.file))
        return name;
    }
  }

  void action_node(const std::string& action, const std::string& name) {
    open_node("action", name);
    doc_.key("action");
    doc_.string(action);
    doc_.end_object();
  }

  // A term as nodes, its negation when !positive: a key a condition, a constant AlwaysSuccess or
  // AlwaysFailure, && a sequence and || a fallback (or the other way round, negated), a == b
  // (a && b) || (!a && !b). `admitted`: the node at `pointer` is counted already.
  void term(const Term& t, bool positive, const std::string& pointer, std::size_t depth, const std::string& name,
            XmlNode e, bool admitted, const char* why) {
    if (!admitted) admit(pointer, e, depth);
    switch (t.op) {
      case Term::Op::key:
        open_node("condition", name);
        doc_.key("condition");
        doc_.string(positive ? t.key : "!" + t.key);
        doc_.end_object();
        return;
      case Term::Op::constant:
        made_for_[pointer] = why;
        open_node(t.value == positive ? "always_success" : "always_failure", name);
        doc_.end_object();
        return;
      case Term::Op::negation: return term(t.args[0], !positive, pointer, depth, name, e, true, why);
      case Term::Op::equal: return term(script::expanded_equality(t), positive, pointer, depth, name, e, true, why);
      default: {
        open_parent((t.op == Term::Op::conjunction) == positive ? "sequence" : "fallback", name);
        for (std::size_t i = 0; i < t.args.size(); ++i)
          term(t.args[i], positive, pointer_join(pointer + "/children", i), depth + 1, "", e, false, why);
        close_children();
      }
    }
  }

  // One node written around the node of an element: a condition ticked first (when `first`),
  // the node, then what `after` writes.
  struct Layer {
    std::string_view type;
    std::string name;
    std::optional<Term> first;
    bool positive = true;
    const char* why = "";  // the attribute `first` comes from
    std::function<void(const std::string& pointer, std::size_t depth)> after;
  };

  void scripts(const Step& s, const std::string& id, std::vector<Step>& stack) {
    const XmlNode e = s.e;
    const std::string label = attribute(e, "name") ? attribute(e, "name") : id;
    std::optional<Term> failure_if = condition_of(e, "_failureIf"), success_if = condition_of(e, "_successIf");
    const bool checked =
        attribute(e, "_failureIf") || attribute(e, "_successIf") || attribute(e, "_skipIf") || attribute(e, "_while");
    if (checked && s.under.reticked)
      refuse(e,
             "a pre-condition (_failureIf, _successIf, _skipIf, _while) on a child that its parent may tick again "
             "without resetting it (a PipelineSequence's child, the first child of a WhileDoElse or of an "
             "IfThenElse of two children): BehaviorTree.CPP then does not check it, which cbtreq does not model");
    std::vector<Layer> layers;
    if (std::optional<Term> skip = skip_of(s, id)) {
      std::vector<Term> g;
      if (failure_if) g.push_back(script::negation(*failure_if));
      if (success_if) g.push_back(script::negation(*success_if));
      g.push_back(std::move(*skip));
      const bool as_success = s.under.skip == script::Skip::as_success;
      layers.push_back({as_success ? "fallback" : "sequence",
                        label + " (skipped)",
                        script::conjunction(std::move(g)),
                        as_success,
                        "_skipIf/_while",
                        {}});
    }
    post_layers(e, id, label, layers);
    if (failure_if)
      layers.push_back({"sequence", label + " (_failureIf)", std::move(failure_if), false, "_failureIf", {}});
    if (success_if)
      layers.push_back({"fallback", label + " (_successIf)", std::move(success_if), true, "_successIf", {}});
    wrap(s, std::move(layers), stack);
  }

  // When the node is skipped, its _failureIf and _successIf aside: its _skipIf holds, its _while
  // does not, or (a Precondition with else="SKIPPED") its if does not; where its parent takes a
  // skip as cbtreq models it, and its _while is checked once.
  std::optional<Term> skip_of(const Step& s, const std::string& id) {
    const XmlNode e = s.e;
    std::vector<Term> ways;
    if (std::optional<Term> t = condition_of(e, "_skipIf")) ways.push_back(std::move(*t));
    if (std::optional<Term> t = condition_of(e, "_while")) ways.push_back(script::negation(std::move(*t)));
    if (precondition_skips(e))
      if (std::optional<Term> t = condition_of(e, "if")) ways.push_back(script::negation(std::move(*t)));
    if (ways.empty()) return std::nullopt;
    if (attribute(e, "_while") && may_run(e))
      refuse(e, "_while on " + id +
                    ", which may return RUNNING: BehaviorTree.CPP checks it again at each tick and halts the node "
                    "when it fails, which cbtreq does not model");
    if (s.under.skip == script::Skip::unmodelled) {
      refuse(e,
             "a node that may be skipped (_skipIf, _while, else=\"SKIPPED\") under a parent other than Sequence, "
             "ReactiveSequence, Fallback, ReactiveFallback or the root: cbtreq does not model what BehaviorTree.CPP "
             "does with its SKIPPED there");
      return std::nullopt;
    }
    return script::disjunction(std::move(ways));
  }

  // _onFailure then _post after a Failure, _onSuccess then _post after a Success.
  void post_layers(XmlNode e, const std::string& id, const std::string& label, std::vector<Layer>& layers) {
    const bool post = attribute(e, "_post");
    // The script `first` (_onFailure or _onSuccess) then _post, as the steps of an action named by them.
    auto steps_of = [&](const char* first) {
      return effect_steps(e, id + (attribute(e, first) ? first : "") + (post ? "_post" : ""),
                          effects_of(e, {first, "_post"}));
    };
    if (attribute(e, "_onFailure") || post) {
      const std::vector<EffectStep> steps = steps_of("_onFailure");
      layers.push_back({"fallback", label + " (_onFailure)", std::nullopt, true, "",
                        [this, e, steps](const std::string& pointer, std::size_t depth) {
                          admit(pointer, e, depth);
                          open_parent("sequence", "");
                          effects_node(steps, pointer_join(pointer + "/children", std::size_t{0}), depth + 1, e, "",
                                       false);
                          const std::string failing = pointer_join(pointer + "/children", std::size_t{1});
                          admit(failing, e, depth + 1);
                          made_for_[failing] = "_onFailure/_post";
                          open_node("always_failure", "");
                          doc_.end_object();
                          close_children();
                        }});
    }
    if (attribute(e, "_onSuccess") || post) {
      const std::vector<EffectStep> steps = steps_of("_onSuccess");
      layers.push_back({"sequence", label + " (_onSuccess)", std::nullopt, true, "",
                        [this, e, steps](const std::string& pointer, std::size_t depth) {
                          effects_node(steps, pointer, depth, e, "", false);
                        }});
    }
  }

  // The layers written around the element's node, which comes next (its attributes read).
  void wrap(const Step& s, std::vector<Layer> layers, std::vector<Step>& stack) {
    std::string pointer = s.pointer;
    std::size_t depth = s.depth;
    if (layers.empty()) --nodes_;  // nothing around it: the node stands at s.pointer, counted again
    for (std::size_t i = 0; i < layers.size(); ++i) {
      Layer& l = layers[i];
      if (i > 0) admit(pointer, s.e, depth);  // the outermost was, by node()
      open_parent(l.type, l.name);
      std::size_t inner = 0;
      if (l.first)
        term(*l.first, l.positive, pointer_join(pointer + "/children", inner++), depth + 1, "", s.e, false, l.why);
      stack.push_back({Step::Kind::then});
      stack.back().then = [this, after = std::move(l.after), pointer, inner, depth] {
        if (after) after(pointer_join(pointer + "/children", inner + 1), depth + 1);
        close_children();
      };
      pointer = pointer_join(pointer + "/children", inner);
      ++depth;
    }
    stack.push_back({Step::Kind::node, s.e, pointer, depth, s.name, 0, script::kDecorated});
    stack.back().scripted = true;
  }

  // Script: the action that makes its assignments (and succeeds).
  void script(const Step& s, const std::string& name) {
    if (!attribute(s.e, "code")) refuse(s.e, "Script needs code");
    effects_node(effect_steps(s.e, "Script", effects_of(s.e, {"code"})), s.pointer, s.depth, s.e, name, true);
  }

  // ScriptCondition: its code as conditions.
  void script_condition(const Step& s, const std::string& name) {
    if (!attribute(s.e, "code")) refuse(s.e, "ScriptCondition needs code");
    std::optional<Term> t = condition_of(s.e, "code");
    term(t ? *t : Term{}, true, s.pointer, s.depth, name, s.e, true, "code");
  }

  // Precondition: its child when `if` holds, else the status `else` names: Sequence(if, child)
  // for FAILURE (and SKIPPED, whose skip is written around it), Fallback(!if, child) for SUCCESS.
  void precondition(const Step& s, const std::string& name, std::vector<Step>& stack) {
    const XmlNode e = s.e;
    if (std::optional<std::string> wrong = wrong_arity(Kind::inverter, "Precondition", elements(e).size())) {
      refuse(e, *wrong);
      return refused_node(s, stack);
    }
    if (!attribute(e, "if")) refuse(e, "Precondition needs if");
    const std::string_view otherwise = attribute(e, "else") ? attribute(e, "else") : "FAILURE";
    if (otherwise != "FAILURE" && otherwise != "SUCCESS" && otherwise != "SKIPPED")
      refuse(e, "else=\"" + std::string(otherwise) + "\": cbtreq models FAILURE, SUCCESS and SKIPPED");
    const bool success = otherwise == "SUCCESS";
    std::optional<Term> t = condition_of(e, "if");
    open_parent(success ? "fallback" : "sequence", name);
    term(t ? *t : Term{}, !success, pointer_join(s.pointer + "/children", std::size_t{0}), s.depth + 1, "", e, false,
         "if");
    stack.push_back({Step::Kind::close_children});
    stack.push_back({Step::Kind::node, first_element(e), pointer_join(s.pointer + "/children", std::size_t{1}),
                     s.depth + 1, "", 0, script::kDecorated});
  }

  // The wire-format document, as the document reader's events: the JSON's own fields, the
  // actions (the XML's, then the JSON's, which win for one ID), the tree, the main tree's model
  // entry where the JSON says nothing, and the options (the execution semantics unless they
  // name one).
  void document(XmlNode main) {
    doc_.start_object();
    if (extra_.is_object()) {
      for (const auto& [key, value] : extra_.items()) {
        if (key == "assume") {
          assume(value);
        } else if (key != "btcpp_xml" && key != "btcpp_includes" && key != "node_kinds" && key != "actions" &&
                   key != "options" && key != "main_tree" && key != "btcpp_model") {
          doc_.key(key);
          doc_.value(value);
        }
      }
    }
    read_enums();
    doc_.key("tree");
    expanding_.push_back(main_id_);
    expand(first_element(main));
    actions();  // after the tree: its instances of parametric models are actions too
    main_tree_model();
    if (!assumed_ && !domains().empty()) assume(Json::array());
    doc_.key("options");
    const auto given = extra_.is_object() ? extra_.find("options") : extra_.end();
    Json options = given != extra_.end() ? *given : Json::object();
    if (options.is_object() && !options.contains("semantics")) options["semantics"] = "execution";
    if (options.is_object() && !options.contains("btcpp_version")) options["btcpp_version"] = v3_ ? "3" : "4";
    doc_.value(options);
    doc_.end_object();
  }

  void actions() {
    doc_.key("actions");
    const auto json_actions = extra_.is_object() ? extra_.find("actions") : extra_.end();
    if (json_actions != extra_.end() && !json_actions->is_object())
      return doc_.value(*json_actions);  // the document reader says what is wrong at /actions
    doc_.start_object();
    auto xml_action = [&](const std::string& id, const ActionModel& a) {
      doc_.key(id);
      doc_.start_object();
      doc_.key("pre");
      literals(a.pre);
      doc_.key("post");
      literals(a.post);
      if (a.may_fail) {
        doc_.key("may_fail");
        doc_.boolean(true);
      }
      if (!a.post_fail.empty()) {
        doc_.key("post_fail");
        literals(a.post_fail);
      }
      doc_.end_object();
      places_.emplace_back(pointer_join("/actions", id), a.place);
    };
    for (const std::string& id : action_order_)  // the JSON's wins; a parametric model is its instances
      if (!json_actions_.count(id) && !actions_.at(id).parametric()) xml_action(id, actions_.at(id));
    for (const std::string& id : instance_order_) xml_action(id, instances_.at(id));
    for (const std::string& id : script_order_) xml_action(id, script_actions_.at(id));
    if (json_actions != extra_.end())
      for (const auto& [id, a] : json_actions->items()) {
        doc_.key(id);
        doc_.value(a);
      }
    doc_.end_object();
  }

  void literals(const std::vector<std::string>& list) {
    doc_.start_array();
    for (const std::string& l : list) doc_.string(l);
    doc_.end_array();
  }

  // One error per element and message: a subtree expanded many times repeats its errors.
  static void dedupe(std::vector<ProblemError>& errors) {
    std::set<std::tuple<std::string, int, int, std::string>> seen;
    std::vector<ProblemError> out;
    for (ProblemError& e : errors) {
      const XmlPlace at = e.place.value_or(XmlPlace{});
      if (seen.insert({at.file, at.line, at.column, e.detail}).second) out.push_back(std::move(e));
    }
    errors = std::move(out);
  }

  // The main tree's <SubTree> model entry: its declared conditions, goal and assumption, where
  // the JSON says none.
  void main_tree_model() {
    auto it = tree_models_.find(main_id_);
    if (it == tree_models_.end()) return;
    const XmlNode e = it->second;
    auto take = [&](const char* field) {
      const char* text = attribute(e, field);
      if (!text || (extra_.is_object() && extra_.contains(field))) return;
      if (std::string_view(field) == "assume") {
        assume(Json(clauses_of_text(text)));
      } else {
        doc_.key(field);
        literals(literal_list(text));
      }
      places_.emplace_back(std::string("/") + field, place(e));
    };
    take("conditions");
    take("goal");
    take("assume");
  }

  // "assume": the given clauses, and for each finite domain that its key holds exactly one
  // of its values (a clause of them all, and one of two negations per pair).
  void assume(Json clauses) {
    assumed_ = true;
    if (clauses.is_array())
      for (const auto& [key, domain] : domains()) {
        Json all = Json::array();
        for (const std::int64_t v : domain.values) all.push_back(script::value_condition(key, v, domains(), enums_));
        for (std::size_t i = 0; i < all.size(); ++i)
          for (std::size_t j = i + 1; j < all.size(); ++j)
            clauses.push_back(Json::array({"!" + all[i].get<std::string>(), "!" + all[j].get<std::string>()}));
        clauses.push_back(std::move(all));
      }
    doc_.key("assume");
    doc_.value(clauses);
  }

  // The enums of the main tree's model entry: enums="RED=0 GREEN=1 BLUE=2" (BehaviorTree.CPP's
  // registerScriptingEnums(), which an XML file cannot say).
  void read_enums() {
    const auto entry = tree_models_.find(main_id_);
    const char* text = entry == tree_models_.end() ? nullptr : attribute(entry->second, "enums");
    for (const std::string& item : text ? literal_list(text) : std::vector<std::string>{}) {
      const std::size_t eq = item.find('=');
      const std::optional<long long> v = eq == std::string::npos ? std::nullopt : integer(item.substr(eq + 1).c_str());
      const std::string name = item.substr(0, eq);
      if (!v || name.empty() || !std::isalpha(static_cast<unsigned char>(name[0]))) {
        refuse(entry->second, "enums: \"" + item + "\" is no NAME=INTEGER");
        continue;
      }
      const std::int64_t value = v.value_or(0);
      enums_.value[name] = value;
      enums_.name.try_emplace(value, name);
    }
  }

  // Reading the XML spends the request's time budget like its solve (a 504 past it).
  void look_at_the_clock() const {
    if (deadline_.expired())
      throw LimitHit{timeout("the XML was not read within the time budget of " + std::to_string(budget_ms_) + " ms")};
  }

  Problem located(Problem p, XmlNode e) const {
    for (ProblemError& error : p.errors) {
      error.pointer = "";
      error.place = place(e);
    }
    return p;
  }

  const script::Domains* known_;  // the finite domains, all of them on the second read (domains())
  const nlohmann::ordered_json& extra_;
  const Limits& limits_;
  detail::DocumentBuilder doc_;  // the document reader, fed as the tree is expanded
  const std::uint64_t budget_ms_;
  const Deadline deadline_;
  std::unordered_map<std::string, const Json*> include_texts_;  // "btcpp_includes": path -> text
  std::unordered_set<std::string> json_actions_;                // the IDs of "actions"
  std::deque<Source> sources_;  // deque: elements point into the documents, which must not move
  std::unordered_map<const void*, const Source*> source_of_;  // by document node
  std::map<std::string, XmlNode> trees_;
  std::vector<std::string> tree_order_;
  std::string main_name_;  // main_tree_to_execute
  std::string picked_;     // "main_tree", which wins over it
  XmlNode root_;           // the body's <root>
  bool v3_ = false;
  std::set<std::string> included_;    // the paths loaded so far
  std::vector<std::string> loading_;  // the includes being loaded, outermost first
  std::size_t text_bytes_ = 0;        // the XML texts loaded so far, held to the body limit
  std::map<std::string, ActionModel> actions_;
  std::vector<std::string> action_order_;                                    // as <TreeNodesModel> lists them
  std::map<std::string, ActionModel> instances_;                             // the parametric models' actions, by name
  std::vector<std::string> instance_order_;                                  // as the tree first uses them
  std::map<std::string, std::map<std::string, std::string>> port_defaults_;  // ID -> port -> default
  std::map<std::string, std::string> conditions_;                            // condition ID -> the literal it tests
  std::map<std::string, std::string> json_conditions_;                       // those of "node_kinds", which win
  std::map<std::string, std::pair<std::string, XmlPlace>> meanings_;         // ID -> its model, and where
  std::set<std::string> misdeclared_;           // IDs declared with an unknown kind (an error already)
  std::map<std::string, Kind> kinds_;           // declared custom controls and decorators
  std::map<std::string, XmlNode> tree_models_;  // <SubTree ID> entries of <TreeNodesModel>
  std::string main_id_;
  std::set<std::string> unmodelled_;
  std::vector<std::pair<std::string, XmlPlace>> unmodelled_order_;
  std::vector<std::string> expanding_;                 // the subtrees being expanded, outermost first
  std::vector<XmlNode> calls_;                         // their <SubTree> elements
  std::map<std::string, ActionModel> script_actions_;  // the actions scripts run, by name
  std::vector<std::string> script_order_;
  script::Enums enums_;    // the main tree's model entry declares them
  script::Domains found_;  // the finite domains read so far
  std::map<std::string, XmlPlace> domain_places_;
  bool assumed_ = false;                         // "assume" written
  std::map<std::string, std::string> made_for_;  // pointer of a node a script needs -> its attribute
  std::size_t nodes_ = 0;
  std::uint64_t pointer_bytes_ = 0;  // of the nodes admitted so far, held to the reply limit
  std::vector<std::pair<std::string, XmlPlace>> places_;
  std::map<std::string, std::string> subtrees_;
  std::vector<ProblemError> invalid_, refused_;  // 400s and 422s
};

// The keys of finite domains that are conditions of the model too (a key holds either).
std::vector<ProblemError> numbers_as_conditions(const std::map<std::string, XmlPlace>& domains, const Model& m) {
  std::vector<ProblemError> out;
  for (const auto& [key, at] : domains)
    if (std::find(m.conditions.begin(), m.conditions.end(), key) != m.conditions.end())
      out.push_back({"/btcpp_xml",
                     "the key '" + key +
                         "' meets a number here (compared with or assigned an integer) and is a truth value "
                         "elsewhere (a condition of the tree or of a model): a key holds either",
                     at});
  return out;
}

// The errors about nodes written for a script say so.
void name_scripts(std::vector<ProblemError>& errors, const std::map<std::string, std::string>& made_for) {
  for (ProblemError& e : errors)
    if (const auto made = made_for.find(e.pointer); made != made_for.end())
      e.detail = "the " + made->second + " script here is written with AlwaysSuccess or AlwaysFailure: " + e.detail;
}

// The place of the node whose pointer is the longest prefix of `pointer`, if any.
const XmlPlace* place_of(const std::map<std::string, XmlPlace>& places, std::string pointer) {
  for (;;) {
    if (auto it = places.find(pointer); it != places.end()) return &it->second;
    const std::size_t slash = pointer.rfind('/');
    if (slash == std::string::npos || slash == 0) return nullptr;
    pointer.resize(slash);
  }
}

// Errors placed in the XML: at their element's line, or at the node their pointer names.
void located(std::vector<ProblemError>& errors, const std::map<std::string, XmlPlace>& places,
             const std::map<std::string, std::string>& made_for) {
  name_scripts(errors, made_for);
  for (ProblemError& e : errors)
    if (e.place) {
      e.pointer = "/btcpp_xml";
    } else if (const XmlPlace* at = place_of(places, e.pointer)) {
      e.place = *at;
      e.pointer = "/btcpp_xml";
    }
}

// "N errors; first at line L, column C (<Element>): detail", or the detail as it was.
void relocate_detail(Problem& p) {
  if (p.errors.empty() || !p.errors[0].place) return;
  const ProblemError& first = p.errors[0];
  std::string count = std::to_string(p.errors.size()) + (p.errors.size() == 1 ? " error" : " errors");
  p.detail = count + "; first at " + (first.place->file.empty() ? "" : first.place->file + ", ") + "line " +
             std::to_string(first.place->line) + ", column " + std::to_string(first.place->column) +
             (first.place->element.empty() ? "" : " (<" + first.place->element + ">)") + ": " + first.detail;
}

}  // namespace

std::string declarable_kinds() {
  std::string out;
  for (const auto& [name, kind] : kDeclarable) out += (out.empty() ? "" : ", ") + std::string(name);
  return out;
}

std::vector<std::vector<std::string>> clauses_of_text(std::string_view text) {
  std::vector<std::vector<std::string>> out;
  for (const std::string& clause : pieces(text, ";\n")) out.push_back(pieces(clause, "|"));
  return out;
}

// The request an XML text stands for, read and expanded within `budget_ms`.
// Read twice when the scripts name integers: the first read finds the finite domains, which
// every assignment's effect and the assumption need whole from the start.
XmlRead read_btcpp(std::string_view xml, const nlohmann::ordered_json& extra, const Limits& limits,
                   std::uint64_t budget_ms) {
  const auto start = std::chrono::steady_clock::now();
  XmlRead first = XmlReader(extra, limits, budget_ms).read(xml);
  if (first.domains.empty() || (first.problem && !first.read)) return first;
  const auto spent = std::chrono::duration_cast<std::chrono::milliseconds>(std::chrono::steady_clock::now() - start);
  const auto used = static_cast<std::uint64_t>(spent.count());
  const script::Domains domains = std::move(first.domains);
  return XmlReader(extra, limits, budget_ms > used ? budget_ms - used : 1, &domains).read(xml);
}

std::uint64_t time_budget(const nlohmann::ordered_json& extra, const Limits& limits, const Overrides& overrides) {
  const OptionSpec& spec = *find_option("timeout_ms");
  Options o;
  o.timeout_ms = std::min(o.timeout_ms, limits.max_timeout_ms);
  const auto options = extra.is_object() ? extra.find("options") : extra.end();
  if (options != extra.end() && options->is_object())
    if (const auto given = options->find("timeout_ms"); given != options->end() && given->is_number_integer())
      set_option(spec, o, given->dump(), limits);  // a wrong value is the reader's to say
  for (const auto& [name, text] : overrides.values)
    if (name == spec.name) set_option(spec, o, text, limits);
  return o.timeout_ms;
}

std::optional<Parsed> parse_embedded_btcpp(std::string_view body, const Limits& limits, const Overrides& overrides) {
  detail::DomRead doc;
  try {
    doc = detail::read_dom(body, limits);
  } catch (const detail::LimitHit& hit) {
    return Parsed{std::nullopt, hit.problem};
  } catch (const detail::MalformedAt& m) {
    return Parsed{std::nullopt, detail::malformed_problem(body, m)};
  }
  const Json& d = doc.value;
  const auto xml = d.is_object() ? d.find("btcpp_xml") : d.end();
  if (xml == d.end()) return std::nullopt;
  if (doc.repeated) return Parsed{std::nullopt, invalid_document({std::move(*doc.repeated)})};
  if (!xml->is_string())
    return Parsed{std::nullopt,
                  invalid_document({{"/btcpp_xml", "must be the XML text of a BehaviorTree.CPP file (a string)"}})};
  if (d.contains("tree"))
    return Parsed{std::nullopt,
                  invalid_document({{"/tree", "a document with \"btcpp_xml\" takes its tree from the XML"}})};
  const std::size_t bytes = xml->get_ref<const std::string&>().size();
  if (bytes > limits.max_body_bytes)
    return Parsed{std::nullopt, payload_too_large("the XML has " + std::to_string(bytes) + " bytes, more than " +
                                                  std::to_string(limits.max_body_bytes) + " (the limit)")};
  return parse_btcpp(xml->get_ref<const std::string&>(), d, limits, overrides);
}

BtcppBody btcpp_body(const std::string& xml, const std::string& file, const IncludeReader& read,
                     const nlohmann::ordered_json& fields, const std::string& model) {
  nlohmann::ordered_json body = {{"btcpp_xml", xml}};
  for (const auto& [key, value] : fields.items()) body[key] = value;
  nlohmann::ordered_json files = nlohmann::ordered_json::object();
  if (!model.empty()) {
    std::string error;
    std::optional<std::string> text = read(model, error);
    if (!text) return {"", bad_request("cannot read the model file \"" + model + "\": " + error)};
    files[model] = *text;
    body["btcpp_model"] = model;
  }
  std::vector<std::pair<std::string, std::string>> pending{{file, xml}};             // (file, its text)
  if (!model.empty()) pending.emplace_back(model, files[model].get<std::string>());  // its includes too
  while (!pending.empty()) {
    const auto [from, text] = std::move(pending.back());
    pending.pop_back();
    pugi::xml_document doc;
    if (!doc.load_buffer(text.data(), text.size(), pugi::parse_default, pugi::encoding_utf8)) continue;  // said later
    for (XmlNode e = first_element(doc).child("include"); e; e = e.next_sibling("include")) {
      const char* path = attribute(e, "path");
      if (!path || files.contains(path)) continue;
      if (files.size() >= static_cast<std::size_t>(kMaxIncludes))
        return {"", bad_request("more than " + std::to_string(kMaxIncludes) + " files included")};
      const std::filesystem::path written(path);
      const std::string resolved =
          written.is_absolute() ? written.string() : (std::filesystem::path(from).parent_path() / written).string();
      std::string error;
      std::optional<std::string> included = read(resolved, error);
      if (!included) return {"", bad_request(from + ": cannot include \"" + path + "\": " + error)};
      files[path] = *included;
      pending.emplace_back(resolved, std::move(*included));
    }
  }
  if (!files.empty()) body["btcpp_includes"] = std::move(files);
  return {body.dump(-1, ' ', false, nlohmann::ordered_json::error_handler_t::replace), std::nullopt};
}

std::optional<std::pair<std::string, std::string>> model_file(const nlohmann::ordered_json& doc,
                                                              std::optional<Problem>& problem) {
  const auto name = doc.is_object() ? doc.find("btcpp_model") : doc.end();
  if (name == doc.end()) return std::nullopt;
  const auto files = doc.find("btcpp_includes");
  const nlohmann::ordered_json* text = nullptr;
  if (name->is_string() && files != doc.end() && files->is_object())
    if (const auto file = files->find(name->get_ref<const std::string&>()); file != files->end()) text = &*file;
  if (!text || !text->is_string()) {
    problem = invalid_document(
        {{"/btcpp_model", "must name the model file among \"btcpp_includes\" (a path there, whose text is a file)"}});
    return std::nullopt;
  }
  return std::pair<std::string, std::string>{name->get<std::string>(), text->get<std::string>()};
}

Parsed parse_btcpp(std::string_view xml, const nlohmann::ordered_json& extra, const Limits& limits,
                   const Overrides& overrides) {
  const std::string pointer = "/btcpp_xml";
  XmlRead d = read_btcpp(xml, extra, limits, time_budget(extra, limits, overrides));
  std::map<std::string, XmlPlace> places;  // the last place given a pointer: a subtree's node over its <SubTree>
  for (auto& [pointer_of, at] : d.places) places[pointer_of] = std::move(at);
  auto locate = [&](std::vector<ProblemError>& errors) { located(errors, places, d.made_for); };
  if (d.problem) {  // a 422 of the XML's carries the document's own errors too: all at once
    if (d.read && d.problem->status == 422) {
      std::vector<ProblemError> errors = std::move(d.problem->errors);
      for (auto* more : {&d.read->schema, &d.read->model})
        std::move(more->begin(), more->end(), std::back_inserter(errors));
      d.problem = model_check_failed(std::move(errors));
    }
    locate(d.problem->errors);
    relocate_detail(*d.problem);
    return {std::nullopt, std::move(*d.problem)};
  }
  Parsed p = detail::finish_request(std::move(*d.read), limits, overrides);
  if (p.request)
    if (std::vector<ProblemError> both = numbers_as_conditions(d.domain_places, p.request->model); !both.empty())
      return {std::nullopt, model_check_failed(std::move(both))};
  if (!p.request) {
    locate(p.problem.errors);
    relocate_detail(p.problem);
    return p;
  }
  for (auto& [pointer_of, at] : places)
    if (!pointer_of.starts_with("/tree")) p.request->model_places.emplace(pointer_of, at);
  const std::vector<std::string> pointers = node_pointers(p.request->model);
  p.request->node_lines.assign(pointers.size(), 0);
  p.request->node_columns.assign(pointers.size(), 0);
  for (std::size_t id = 0; id < pointers.size(); ++id) {
    const auto it = places.find(pointers[id]);
    if (it == places.end()) continue;
    p.request->node_lines[id] = it->second.line;
    p.request->node_columns[id] = it->second.column;
    if (it->second.file.empty()) continue;
    p.request->node_files.resize(pointers.size());
    p.request->node_files[id] = it->second.file;
  }
  for (std::size_t id = 0; id < pointers.size() && !d.subtrees.empty(); ++id)
    if (const auto it = d.subtrees.find(pointers[id]); it != d.subtrees.end()) {
      p.request->node_subtrees.resize(pointers.size());
      p.request->node_subtrees[id] = it->second;
    }
  return p;
}

}  // namespace cbt::api
