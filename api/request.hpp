// The wire format of a request (docs/input-format.md, "Input format"): bytes -> a checked Model and
// Options, or a problem document with every error of the document, each with its JSON Pointer.
#pragma once

#include <cstdint>
#include <map>
#include <optional>
#include <string>
#include <string_view>
#include <vector>

#include "api/problem.hpp"
#include "core/core.hpp"

namespace cbt::api {

// Every limit of a request, with its default; the server's flags set them.
struct Limits {
  std::size_t max_body_bytes = 1 << 20;     // bytes of the request body (413 above)
  std::size_t max_nodes = 100'000;          // nodes in the tree
  std::size_t max_depth = 1'000;            // levels of the tree (the root is level 1)
  std::size_t max_conditions = 10'000;      // distinct condition names
  std::uint32_t max_horizon = 10'000;       // N, the length of the root
  std::uint64_t max_cubes = 100'000;        // ceiling for options.max_cubes
  std::uint64_t max_timeout_ms = 60'000;    // ceiling for options.timeout_ms
  std::uint64_t max_witnesses = 10'000;     // ceiling for options.max_witnesses
  std::size_t max_reply_bytes = 32u << 20;  // bytes of a reply (422 above), and of the tree's node pointers
};

// A finding about the document that does not stop the answer (docs/input-format.md,
// "Warnings"); options.strict makes each an error at its pointer.
struct Warning {
  std::string code;  // "undeclared-condition", "similar-names"
  std::string pointer;
  std::string detail;
  std::string suggestion;  // the name most likely meant; "" when none is near
};

struct Request {
  Model model;
  Options options;
  std::vector<std::string> node_names;     // by NodeId; "" for a node without a name
  std::optional<Cube> initial_state;       // "initial_state": the partial state to check
  std::size_t declared_conditions = 0;     // "conditions" declares CondIds 0..this-1, in its order
  std::vector<int> node_lines;             // by NodeId, the line of its XML element (XML input only)
  std::vector<int> node_columns;           // by NodeId, its column: nodes of one element (a subtree
                                           // used twice) share line, column and file
  std::vector<std::string> node_files;     // by NodeId, the included file of that line ("": the body),
                                           // empty when every node is in the body
  std::vector<std::string> node_subtrees;  // by NodeId, XML: the ID of the <SubTree> whose tree it is
                                           // the root of ("": none), empty when there is none
  // XML input: where the model's other parts came from, by pointer ("/actions/Go" -> its
  // <TreeNodesModel> entry, "/conditions", "/goal", "/assume" -> the main tree's <SubTree> entry)
  std::map<std::string, XmlPlace> model_places;
  // At most kMostWarnings, in the order of the names' first use (section by section, as the
  // conditions are numbered), each at that use.
  std::vector<Warning> warnings;
  std::size_t warnings_left_out = 0;
};

inline constexpr std::size_t kMostWarnings = 100;

// Either a request that passed the schema and the model checks, or the problem.
struct Parsed {
  std::optional<Request> request;
  Problem problem;  // meaningful when !request
};

// Parses and checks a document. `overrides` (the command line's or the server's flags) replace
// the document's options before the checks that depend on them (the semantics). Options above
// the limits' ceilings are lowered to them.
struct Overrides;
Parsed parse_request(std::string_view body, const Limits& limits, const Overrides& overrides);
Parsed parse_request(std::string_view body, const Limits& limits);  // no overrides

// The JSON Pointer of every node of a parsed request's model, by NodeId ("/tree",
// "/tree/children/0", "/tree/child", ...).
std::vector<std::string> node_pointers(const Model& model);
// The deepest node whose pointer is `pointer` or a prefix of it ("/tree/children/1/condition":
// the second child of the root), nullopt for a pointer outside "/tree". Linear in its segments.
std::optional<NodeId> node_at(const Model& model, std::string_view pointer);
// The 422's words for a tree whose pointers pass the reply limit; pointers_too_large() says
// them when the model's do, and is empty otherwise.
std::string pointer_bytes_message(std::uint64_t bytes, std::size_t limit);
std::string pointers_too_large(const Model& model, std::size_t limit);
// The bytes of all of them together, without building them (linear in the nodes): a deep and
// wide tree's pointers alone can be far larger than its document.
std::uint64_t node_pointer_bytes(const Model& model);
std::vector<std::uint64_t> node_pointer_lengths(const Model& model);  // by NodeId

// Everything a solved response depends on, as one string: every option but timeout_ms,
// conditions in order, actions with their literals, the nodes, the goal, the assumption,
// whether there is an initial_state and what it is, and, when runs or findings are shown
// (initial_state, explain, diagnose), each node's name and XML line. Two requests with the same
// canonical form get the same body, stats aside (whitespace, key order and timeout_ms do not
// matter, nor names and lines where no run shows them); the result cache keys on it.
std::string canonical_form(const Request& req);

}  // namespace cbt::api
