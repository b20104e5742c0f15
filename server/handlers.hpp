// One handler per operation, shared by the HTTP routes and the CLI subcommands so that both
// return the same body for the same input: bytes -> api -> core -> api -> bytes.
#pragma once

#include <functional>
#include <optional>
#include <string>
#include <string_view>

#include "api/request.hpp"
#include "server/cache.hpp"

namespace cbt::server {

struct Reply {
  int status = 200;
  std::string content_type = "application/json";
  std::string body;
  std::string engine;        // for the access log; empty when no solve ran
  std::int64_t cubes = -1;   // idem
  std::string summary;       // one readable line for a problem (the CLI prints it on stderr)
  std::string cache;         // "hit" or "miss" when a result cache was asked; empty otherwise
};

// What the CLI flags --engine and --timeout-ms override in a document's options.
struct Overrides {
  std::optional<Engine> engine;
  std::optional<std::uint64_t> timeout_ms;
};

// With a cache, a request whose canonical form was solved before gets the kept body, and a
// new 200 answer is kept.
Reply handle_requirements(std::string_view body, const api::Limits& limits, const Overrides& o = {},
                          ResultCache* cache = nullptr);
Reply handle_encode(std::string_view body, const api::Limits& limits);
Reply handle_validate(std::string_view body, const api::Limits& limits);

// Runs `work` in a forked child and returns its reply, or a timeout problem (with
// `timeout_detail`) when it has not answered within budget_ms + 1 s, killing it.
Reply run_in_child(const std::function<Reply()>& work, std::uint64_t budget_ms, const std::string& timeout_detail);

// The CLI exit code of a reply: 0 success, 2 invalid input, 3 time budget, 1 internal error.
int exit_code(const Reply& r);

}  // namespace cbt::server
