// The model skeleton of a BehaviorTree.CPP file (`cbtreq model`, POST /model; docs/btcpp.md,
// "From your tree to an answer"): a <TreeNodesModel> entry for every node ID the file's trees use
// that has no model yet, for the user to fill in. Each action gets `pre="" post=""`, each
// condition `literal="<ID>"`, each custom control or decorator `kind=""` (Nav2's RecoveryNode,
// PipelineSequence and RoundRobin their exact kinds), with the ports the instances set (or a
// palette entry's ports and description, copied as they are) and a comment saying how often and
// on which lines the ID is used. A model file given beside the tree is kept as it is, the new
// entries added at the end of its last <TreeNodesModel>.
#pragma once

#include <cstddef>
#include <optional>
#include <string>
#include <string_view>

#include "api/problem.hpp"
#include "api/request.hpp"

namespace cbt::api {

struct Skeleton {
  std::string xml;        // the model file: the given one with the entries added, or a new one
  std::size_t added = 0;  // entries added
  std::optional<Problem> problem;
};

// The skeleton for a document {"btcpp_xml": tree, "btcpp_includes": {path: text},
// "btcpp_model": the text of a model file to extend} (what an XML body or the command line
// sends); a problem when it cannot be read. Node IDs the document's "actions" or "node_kinds"
// model count as modelled.
Skeleton model_skeleton(std::string_view body, const Limits& limits);

// `cbtreq export` of XML: the tree's file as it is (IDs, names, ports, custom nodes, includes),
// with the entries of its model that live elsewhere (the model file, "actions", "node_kinds",
// the main tree's "goal", "assume", "conditions") added to its last <TreeNodesModel>, so that
// the file alone reads as the same model. A problem when the document is one, or when an
// entry of the file itself says otherwise than what wins over it; nothing for a document
// without "btcpp_xml".
std::optional<Skeleton> model_written_in(std::string_view body, const Limits& limits);

}  // namespace cbt::api
