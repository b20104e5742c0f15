// One handler per operation, shared by the HTTP routes and the CLI subcommands so that both
// return the same body for the same input: bytes -> api -> core -> api -> bytes. Each operation
// comes in two steps, so that the service gives a solver slot only to the step that needs one:
// prepare (parse, check, look up the cache) and solve or encode.
#pragma once

#include <chrono>
#include <memory>
#include <optional>
#include <string>
#include <string_view>

#include <nlohmann/json.hpp>

#include "api/option_table.hpp"
#include "api/render.hpp"
#include "api/request.hpp"
#include "server/cache.hpp"

namespace cbt::server {

struct Reply {
  int status = 200;
  std::string content_type = "application/json";
  std::string body;
  std::string engine;          // for the access log; empty when no solve ran
  std::int64_t cubes = -1;     // idem
  std::string summary;         // one readable line for a problem (the CLI prints it on stderr)
  std::string cache;           // "hit" or "miss" when a result cache was asked; empty otherwise
  std::int64_t findings = -1;  // lint: the number of findings (the command line's exit code says whether any)
  // The body as a value, when the caller asked to keep it (Prepared::keep_document; lint
  // always): render and lint read it instead of parsing the text just written.
  std::shared_ptr<const nlohmann::ordered_json> document;
};

// Options given on the command line (or by the parent of a qe child) over the document's.
using api::Overrides;

// A request after the steps that need no solver: answered already (a problem, a cache hit),
// or parsed and waiting for a solver. The time budget counts from `received`, so the parse and
// the wait for a slot are spent from it too.
struct Prepared {
  std::optional<Reply> answer;
  api::Request request;
  std::string_view body;
  Overrides overrides;
  std::string cache_key;  // when a cache was asked
  std::chrono::steady_clock::time_point received;
  std::size_t max_reply_bytes = api::Limits{}.max_reply_bytes;  // the limits' bound on the answer
  bool keep_document = false;  // the answer keeps its document (Reply::document) beside its body
};

Reply problem_reply(const api::Problem& p);

// `r`, or the 422 saying its body passes `limit` bytes (api::Limits::max_reply_bytes): every
// answer is bounded, not only the solve that made it.
Reply bounded(Reply r, std::size_t limit);

// Parses and checks a /requirements body, applies the overrides and looks up the cache.
Prepared prepare_requirements(std::string_view body, const api::Limits& limits, const Overrides& o = {},
                              ResultCache* cache = nullptr,
                              std::chrono::steady_clock::time_point received = std::chrono::steady_clock::now());
// Solves a prepared request (Requires: !p.answer) on `workspace` (one user at a time), keeping
// a new 200 answer in the cache.
Reply solve_requirements(Prepared& p, const api::Limits& limits, Workspace& workspace, ResultCache* cache = nullptr);
// Both steps.
Reply handle_requirements(std::string_view body, const api::Limits& limits, const Overrides& o = {},
                          ResultCache* cache = nullptr);

// POST /check: parses a body that must hold initial_state (answer set on error); check()
// decides it from the runs, or from R when they are too many (check_state_alone()), within the
// request's time budget.
Prepared prepare_check(std::string_view body, const api::Limits& limits, const Overrides& o = {},
                       std::chrono::steady_clock::time_point received = std::chrono::steady_clock::now());
Reply check(Prepared& p, Workspace& workspace);
Reply handle_check(std::string_view body, const api::Limits& limits, const Overrides& o = {});

// cbtreq lint: the findings about the tree alone (core/explain/diagnose.hpp) under the execution
// semantics whatever the document says, unless `given` names one: {"diagnostics",
// "semantics", "stats"}; `findings` of the reply is their number.
Reply lint(Prepared& p, Workspace& workspace);
Reply handle_lint(std::string_view body, const api::Limits& limits, const Overrides& given = {});

// The most bytes /encode writes; a larger script is refused (422) with its estimated size.
inline constexpr std::size_t kMaxEncodeBytes = 64u << 20;

// Parses /encode's body (answer set on error); encode() writes the SMT-LIB2 script within
// the request's time budget.
Prepared prepare_encode(std::string_view body, const api::Limits& limits, const Overrides& o = {},
                        std::chrono::steady_clock::time_point received = std::chrono::steady_clock::now());
Reply encode(const Prepared& p);
Reply handle_encode(std::string_view body, const api::Limits& limits, const Overrides& o = {});

// cbtreq export, POST /export: the document as BehaviorTree.CPP v4 XML (an XML body: its file with
// the model written in, api::model_written_in; JSON: api::to_btcpp), or as the JSON document it
// stands for (api::to_document). The format's name is "btcpp" or "json".
enum class ExportFormat { btcpp, json };
std::optional<ExportFormat> export_format(std::string_view name);
Reply handle_export(std::string_view body, const api::Limits& limits, ExportFormat format = ExportFormat::btcpp);

// cbtreq model, POST /model: the <TreeNodesModel> skeleton of a BehaviorTree.CPP file
// (api::model_skeleton) as XML, its summary saying how many entries were added.
Reply handle_model(std::string_view body, const api::Limits& limits);

// POST /validate: parses and checks (answer set on error); validate() writes the tree, within
// the reply limit (measured before the tree is built). The service gives the second step a
// solver slot, as the reply of a large tree is work.
Prepared prepare_validate(std::string_view body, const api::Limits& limits, const Overrides& o = {},
                          std::chrono::steady_clock::time_point received = std::chrono::steady_clock::now());
Reply validate(const Prepared& p);
Reply handle_validate(std::string_view body, const api::Limits& limits, const Overrides& o = {});

// `cbtreq render`: the tree as DOT or SVG with R in a caption (api/render.hpp); a cube's
// witness (explain) or the check of the document's initial_state highlighted.
Reply handle_render(std::string_view body, const api::Limits& limits, const Overrides& o,
                    const api::PictureRequest& picture);

// Solves in this process (the qe child's side of solve_in_child).
Reply solve_here(const api::Request& req, std::size_t max_reply_bytes);

// The CLI exit code of a reply: 0 success, 2 invalid input (or a 501), 3 time budget, 1 internal error.
int exit_code(const Reply& r);

}  // namespace cbt::server
