// A request as the JSON document it stands for (docs/input-format.md): `cbtreq export --format
// json`, POST /export?format=json, the playground's "document: JSON" of an XML tree. The
// writing half of the reader (api/document_reader.hpp): parse_request() of the document gives
// the same model (conditions in the same order), options, initial state and warnings.
//
// What JSON has no place for is left behind: an XML document's lines, its subtrees (written
// expanded, in place), ports, node IDs other than the actions' names and the literals of
// conditions; a node's "name" is kept.
#pragma once

#include <cstdint>

#include <nlohmann/json.hpp>

#include "api/request.hpp"

namespace cbt::api {

// "conditions" (the declared ones, when the request declares any), "actions" (in the model's
// order), "tree" (without recursion), "goal", "assume", "initial_state", and "options" holding
// each option whose value is not its default.
nlohmann::ordered_json to_document(const Request& req);

// The document of a model alone: every condition declared, no options.
nlohmann::ordered_json to_document(const Model& model);

// The bytes of j.dump(2), without writing it: a deep tree's indentation grows with nodes x
// depth, far past the compact text, so a reply is measured before it is indented.
std::uint64_t indented_bytes(const nlohmann::ordered_json& j);

}  // namespace cbt::api
