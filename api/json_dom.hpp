// A JSON text -> an nlohmann::ordered_json, read by the request's own parser
// (api/json_events.hpp): the DOM of the fields that come with an XML text ("btcpp_xml").
// Invariants: one pass, no recursion, linear in the text (members are appended, never looked
// up: nlohmann's ordered_map finds each key by a linear scan, 131k keys took 15-20 s); a key
// repeated in one object is reported, not overwritten; nesting is bounded before a container
// opens. Internal to cbtapi.
#pragma once

#include <cstddef>
#include <optional>
#include <string>
#include <string_view>

#include <nlohmann/json.hpp>

#include "api/problem.hpp"
#include "api/request.hpp"

namespace cbt::api::detail {

struct DomRead {
  nlohmann::ordered_json value;
  std::optional<ProblemError> repeated;  // the first key met twice in one object, at its pointer
};

// Reads `text`; throws MalformedAt on a syntax error and LimitHit past the nesting the document
// reader allows (api/document_reader.hpp).
DomRead read_dom(std::string_view text, const Limits& limits);

// Appends a member to an object without looking for the key (the caller knows it is new).
void append_member(nlohmann::ordered_json& object, std::string key, nlohmann::ordered_json value);

}  // namespace cbt::api::detail
