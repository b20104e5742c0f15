// The reading half of parse_request (api/request.cpp): request text -> Model and Options in one
// pass over the JSON parser's events (api/json_events.hpp), with no document tree in between.
// Internal to cbtapi.
#pragma once

#include <cstdint>
#include <memory>
#include <optional>
#include <string>
#include <string_view>
#include <vector>

#include <nlohmann/json.hpp>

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

// The reader fed with events from elsewhere than a JSON text (the XML reader's document, built
// as it is read): the same checks, errors and Model as read_document(). Throws LimitHit.
class DocumentBuilder {
 public:
  explicit DocumentBuilder(const Limits& limits);
  ~DocumentBuilder();
  DocumentBuilder(const DocumentBuilder&) = delete;
  DocumentBuilder& operator=(const DocumentBuilder&) = delete;

  void null();
  void boolean(bool v);
  void count(std::uint64_t n);
  void string(std::string_view v);
  void start_object();
  void key(std::string_view k);
  void end_object();
  void start_array();
  void end_array();
  // A value of a DOM, as the events its text would give (without recursion).
  void value(const nlohmann::ordered_json& v);

  DocumentRead finish();

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

// The document's "initial_state" or "assume" replaced by the ones given outside it
// (Overrides): the document's own and its errors dropped, the literals read at the pointers the
// field would give them ("/initial_state/Door", "/assume/0/1").
void replace_state(DocumentRead& read, const std::vector<std::string>& literals);
void replace_assume(DocumentRead& read, const std::vector<std::vector<std::string>>& clauses);

// The request a read describes, with the checks that need the whole model and the overrides
// applied (api/request.cpp), or its problem.
Parsed finish_request(DocumentRead read, const Limits& limits, const Overrides& overrides);

// What is wrong with a literal's text ("Door" or "!Door"), in the reader's words, or nothing:
// for literals the XML reader checks where no document field holds them (a model entry that
// no node uses).
std::optional<std::string> literal_problem(std::string_view text);

// Reads `body`; throws LimitHit or MalformedAt. Errors are in document order, a node's own
// errors before those of its children; unknown actions come after the other model errors.
DocumentRead read_document(std::string_view body, const Limits& limits);

}  // namespace cbt::api::detail
