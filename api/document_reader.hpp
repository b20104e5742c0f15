// The reading half of parse_request (api/request.cpp): request text -> Model and Options in one
// pass over the JSON parser's events (api/json_events.hpp), with no document tree in between.
// Internal to cbtapi.
#pragma once

#include <string>
#include <string_view>
#include <vector>

#include "api/request.hpp"

namespace cbt::api::detail {

// A limit passed while reading: the read stops at once (a 422).
struct LimitHit {
  Problem problem;
};

// How deep a document may nest (a tree node takes two levels: its object and its children), and
// the limit's problem at `pointer`.
std::size_t max_levels(const Limits& limits);
LimitHit too_deep(const Limits& limits, std::string pointer);

// Thrown when the document's root has a "btcpp_xml" member: it is read as an XML request
// (api/btcpp_xml.hpp), whose fields beside the XML the reader does not know.
struct CarriesXml {};

// A syntax error: the JSON Pointer of the value being read, the offending byte's offset + 1,
// what is wrong.
struct MalformedAt {
  std::string pointer;
  std::size_t position;
  std::string message;
};

// The problem of a syntax error in `body`: "line L, column C: what" (a 400).
Problem malformed_problem(std::string_view body, const MalformedAt& m);

// The request as far as the document describes one, and what is wrong with it: schema errors
// (a 400) and model errors found while reading (a 422 when there is no schema error).
struct DocumentRead {
  Request request;
  std::vector<ProblemError> schema, model;
  // A condition named in "initial_state" (with its value) or in a clause of "assume" (with
  // its sign), resolved once every condition is known.
  struct ConditionRef {
    std::string name;
    bool value;
    std::string pointer;
  };
  bool state_given = false;
  std::vector<ConditionRef> state;
  struct ClauseRead {
    std::string pointer;
    std::size_t items = 0;  // values in the array, literals or not
    std::vector<ConditionRef> literals;
  };
  std::vector<ClauseRead> assume;
};

// Reads `body`; throws LimitHit or MalformedAt. Errors are in document order, a node's own
// errors before those of its children; unknown actions come after the other model errors.
DocumentRead read_document(std::string_view body, const Limits& limits);

}  // namespace cbt::api::detail
