// What the command line reads and writes: a document from a file or standard input (with the
// includes of BehaviorTree.CPP XML), and a handler's reply on standard output with its exit
// code. Usage errors are one line on standard error.
#pragma once

#include <optional>
#include <string>
#include <vector>

#include "api/request.hpp"
#include "server/handlers.hpp"

namespace cbt::server {

// Exit codes (README.md, docs/cli.md): what every command but lint returns.
inline constexpr int kExitOk = 0, kExitInternal = 1, kExitInvalid = 2, kExitTimeout = 3;

// "cbtreq: MESSAGE (see cbtreq COMMAND --help)" on standard error; kExitInvalid.
int usage_error(const std::string& message, const std::string& command);

// The file a document command reads: FILE ("-": standard input) and its format ("json",
// "btcpp", or "" for by the extension: BehaviorTree.CPP XML for a FILE.xml).
struct DocumentFile {
  std::string path;
  std::string format;
  std::string main_tree;  // --main-tree: the <BehaviorTree> of an XML file to read
  std::string model;      // cbtreq model's MODEL: a model file to extend
};

// The document's text, the JSON the handlers read (an XML file with its includes becomes the
// body that carries it, api/btcpp_xml.hpp); or nothing, with `exit` the code after the problem
// document or message was written.
// With `artifact`, a problem is given as emit_artifact() gives it (render, encode, export).
std::optional<std::string> load_document(const DocumentFile& file, const api::Limits& limits, int& exit,
                                         bool artifact = false);

// The clauses of --assume: a FILE's text when `value` names one, else `value` itself; nothing
// (with `error`) for a file that cannot be read.
std::optional<std::string> assume_text(const std::string& value, std::string& error);

// Prints the body (and a problem's summary on standard error); a failed write (a full disk, a
// closed pipe) is an error, not a success. Returns the reply's exit code.
int emit(const Reply& r);

// emit() for render, encode and export, whose output is a file (SVG, DOT, SMT-LIB2, XML): a
// problem goes to standard error whole, and standard output stays empty, so that `> tree.svg`
// never holds a problem document.
int emit_artifact(const Reply& r);

// How `cbtreq lint` reports: which findings, in which format, and when it fails.
struct LintReport {
  std::string format = "text";      // text, json or sarif
  std::vector<std::string> ignore;  // codes left out
  std::string fail_on = "warning";  // error, warning or never: the least severity that exits 1
  bool shared_model = false;        // also unused entries of a model in another file
};
// cbtreq lint's output: the findings reported, one per line, FILE: POINTER (or FILE:LINE for
// XML, the included file's name where the line is in one): CODE: REASON, or the reply's JSON
// with the findings reported, or a SARIF log; a problem as emit() gives it. Exit 1 when a finding reported is at least
// as severe as fail_on, else 0; a problem's code, 4 for an internal one.
int emit_findings(const Reply& r, const std::string& file, const LintReport& report);

}  // namespace cbt::server
