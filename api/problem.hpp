// RFC 9457 problem documents. Each `type` is a stable id (urn:cbtreq:problem:<id>), listed with
// its status in README.md; `errors` carries one JSON Pointer and sentence per error.
#pragma once

#include <optional>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

namespace cbt::api {

// Where in an XML body (BehaviorTree.CPP's format) an error is: line and column from 1, the
// element's name, and the included file it is in ("" for the body itself).
struct XmlPlace {
  int line = 0;
  int column = 0;
  std::string element;
  std::string file;
};

struct ProblemError {
  ProblemError() = default;
  ProblemError(std::string at, std::string what) : pointer(std::move(at)), detail(std::move(what)) {}
  ProblemError(std::string at, std::string what, XmlPlace where)
      : pointer(std::move(at)), detail(std::move(what)), place(std::move(where)) {}
  std::string pointer;  // into the request body; "" is the whole document
  std::string detail;
  std::optional<XmlPlace> place;  // XML input only
};

struct Problem {
  std::string id;  // e.g. "invalid-document"; type is "urn:cbtreq:problem:" + id
  std::string title;
  int status = 500;
  std::string detail;
  std::vector<ProblemError> errors;
};

// The problem kinds, one constructor each, so that id, title and status never drift apart.
Problem malformed_json(std::string detail);                       // 400
Problem malformed_xml(std::string detail, XmlPlace place);        // 400
Problem invalid_document(std::vector<ProblemError> errors);       // 400
Problem model_check_failed(std::vector<ProblemError> errors);     // 422
Problem limit_exceeded(std::string detail, std::string pointer);  // 422
Problem result_too_large(std::string detail);                     // 422
// A result_too_large detail: the reply would be `bytes` bytes, more than `limit`.
std::string reply_too_large_message(std::uint64_t bytes, std::uint64_t limit);
Problem unsatisfiable_assumption(std::string detail, std::string pointer);  // 422
Problem timeout(std::string detail);                                        // 504
Problem payload_too_large(std::string detail);                              // 413
Problem internal_error(std::string detail);                                 // 500

// HTTP-level problems: the request could not be read or routed, or the service takes no work.
Problem bad_request(std::string detail);                                          // 400
Problem not_found();                                                              // 404
Problem not_found(const std::string& detail);                                     // 404, saying why
Problem method_not_allowed(const std::string& path, const std::string& allowed);  // 405
Problem request_timeout();                                                        // 408
Problem length_required();                                                        // 411
Problem expectation_failed();                                                     // 417
Problem uri_too_long();                                                           // 414
Problem unsupported_media_type(const std::string& type);                          // 415
Problem unsupported_encoding(std::string detail);                                 // 415, a Content-Encoding
Problem headers_too_large(std::size_t limit);                                     // 431
Problem not_implemented(std::string detail);                                      // 501
Problem overloaded();                                                             // 503
Problem replies_held();                                                           // 503, reply memory
Problem too_many_connections();                                                   // 503
Problem shutting_down();                                                          // 503
Problem http_error(int status);                                                   // any other status httplib sets

nlohmann::ordered_json to_json(const Problem& p);
std::string to_body(const Problem& p);  // the JSON text, newline-terminated

}  // namespace cbt::api
