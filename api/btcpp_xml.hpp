// BehaviorTree.CPP's XML (v3 and v4) as a request (docs/btcpp.md, "From BehaviorTree.CPP"): the
// XML is read into the request directly, its tree expanded (subtrees in place, without
// recursion) into the events of the wire-format document it stands for, which the document
// reader (api/document_reader.hpp) checks as it checks any JSON text, with no text in between;
// every node and model entry remembers the XML element it came from, so that errors and
// answers name lines instead of pointers nobody wrote.
//
// Mapping under the atomic-action model (each node finishes within its tick): Sequence,
// Fallback and their reactive and memory variants -> the node types of those names (they
// differ in what they do across the root's ticks); Parallel -> parallel with both thresholds
// written out; the decorators, AlwaysSuccess,
// AlwaysFailure, IfThenElse and WhileDoElse -> the node types of the same meaning; Nav2's
// RecoveryNode, PipelineSequence and RoundRobin, declared by kind, -> theirs. A node whose
// meaning depends on time, the blackboard or scripts is refused (422, never approximated), and
// so is a leaf without a model: the model comes from <TreeNodesModel> attributes (`pre`, `post`,
// `literal`, `kind`) or from the JSON fields beside "btcpp_xml" (which win for the same ID).
#pragma once

#include <cstdint>
#include <functional>
#include <optional>
#include <string>
#include <string_view>
#include <utility>
#include <vector>

#include <nlohmann/json.hpp>

#include "api/option_table.hpp"
#include "api/request.hpp"

namespace cbt::api {

// Reads a file; nullopt with `error` set when it cannot.
using IncludeReader = std::function<std::optional<std::string>(const std::string& path, std::string& error)>;

// The time budget of a request whose options are `extra`'s "options" under `overrides`: what
// the solve will have, the default when neither says (lowered to the ceiling).
std::uint64_t time_budget(const nlohmann::ordered_json& extra, const Limits& limits, const Overrides& overrides);

// parse_request() of what an XML text stands for, its errors placed in the XML (with the pointer
// "/btcpp_xml"), and the request's node_lines set; the XML is read within the request's time
// budget.
Parsed parse_btcpp(std::string_view xml, const nlohmann::ordered_json& extra, const Limits& limits,
                   const Overrides& overrides);

// The JSON request that stands for the XML file `file`: {"btcpp_xml": text}, with
// "btcpp_includes" holding every file its <include>s name (a relative path from the including
// file's directory), read by `read`, and the members of `fields` ("main_tree", "btcpp_model"):
// the command line's way in. A problem when an include cannot be read, or past 64 files.
struct BtcppBody {
  std::string body;
  std::optional<Problem> problem;
};
// With `model` (a path), that file is read too and named by "btcpp_model".
BtcppBody btcpp_body(const std::string& xml, const std::string& file, const IncludeReader& read,
                     const nlohmann::ordered_json& fields = nlohmann::ordered_json::object(),
                     const std::string& model = "");

// The model file a document names beside its XML ("btcpp_model": a path among
// "btcpp_includes", read as if the XML included it first), as (path, text); nothing when it
// names none, with `problem` set when the name is wrong.
std::optional<std::pair<std::string, std::string>> model_file(const nlohmann::ordered_json& doc,
                                                              std::optional<Problem>& problem);

// "assume" from text: clauses separated by ';' or newlines, the literals of one by '|'
// ("!Open | !Locked; Key" -> [["!Open", "!Locked"], ["Key"]]).
std::vector<std::vector<std::string>> clauses_of_text(std::string_view text);

// The kinds a custom control or decorator may be declared as, in words ("sequence, fallback, ...").
std::string declarable_kinds();

// Whether `id` is an element name the XML reader gives a meaning of its own (a built-in node,
// a refused one, a structural tag), so that a leaf of that ID needs the explicit form.
bool builtin_id(std::string_view id);

// A request as BehaviorTree.CPP v4 XML (`cbtreq export`): the tree with built-in nodes and
// explicit <Action>/<Condition> leaves, and a <TreeNodesModel> carrying the model (pre, post,
// literal; the declared conditions, goal and assumption on the main tree's <SubTree> entry),
// which parse_btcpp() reads back to the same model.
std::string to_btcpp(const Request& req);

// parse_request()'s way in: the request of a JSON document whose root's "btcpp_xml" holds the
// XML (the other fields beside it), or nullopt for any other body. The document is read by the
// request's own JSON parser (linear, a key repeated in one object a 400, nesting to the depth
// limit). The body limit applies to the XML text (413 past it), not to the JSON around it,
// whose escapes make it longer.
std::optional<Parsed> parse_embedded_btcpp(std::string_view body, const Limits& limits, const Overrides& overrides);

}  // namespace cbt::api
