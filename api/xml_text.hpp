// The XML text helpers of the BehaviorTree.CPP reader (api/btcpp_xml.cpp) and of the model
// skeleton (api/btcpp_model.cpp): elements and attributes of pugixml's tree, and the checks
// that make a text a well-formed document or a problem in words at its line and column.
#pragma once

#include <cstddef>
#include <optional>
#include <string>
#include <string_view>
#include <utility>
#include <vector>

#include <pugixml.hpp>

#include "api/problem.hpp"

namespace cbt::api::xml {

using Node = pugi::xml_node;

// The element children of an element, and the element after one among its siblings.
Node first_element(Node e);
Node next_element(Node e);
std::vector<Node> elements(Node e);

// An attribute's value, or nullptr when the element has none of that name.
const char* attribute(Node e, const char* name);

// Whether a <TreeNodesModel> entry <Action> models its ID: it has pre, post, may_fail or
// post_fail (a palette's entry, with ports only, does not).
bool models_action(Node e);

// The offset of the '>' that ends the tag starting at `at` (quoted attribute values may hold
// '>'), or text.size().
std::size_t tag_end(std::string_view text, std::size_t at);

// The offset of the last end tag </name> of a well-formed text that is markup (not inside a
// comment, CDATA section or processing instruction), or nothing.
std::optional<std::size_t> last_end_tag(std::string_view text, std::string_view name);

// A text as an XML attribute value between double quotes (&, <, > and " escaped), and as the
// text of a comment (no "--" and no final '-', which XML forbids there).
std::string attribute_text(std::string_view value);
std::string comment_text(std::string_view text);

// One XML text (the body, or an included file named `origin`, "" for the body) as sent, its
// parse (pugixml's copy of it), and where its lines start: pugixml keeps the offset of every
// element, from which its line and column follow.
struct Source {
  std::string text;
  std::string origin;
  pugi::xml_document doc;
  std::vector<std::size_t> line_starts;

  Source(std::string t, std::string from);
  // Line and column (from 1) of the byte at `offset`.
  std::pair<int, int> at(std::size_t offset) const;
  // Where an element's start tag begins ('<' is the byte before its name), in this text.
  XmlPlace place(Node e) const;
  // Parses the text: a malformed-xml problem in words (a byte that is not UTF-8, a character
  // reference XML forbids, an end tag that closes another element, an attribute twice, a
  // second top-level element) at its line and column, or nothing.
  std::optional<Problem> parse();
};

}  // namespace cbt::api::xml
