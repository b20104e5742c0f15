// libFuzzer harness: reader, model checks and solve with a small budget, then the rendered
// answer (both answers and their differences under "semantics": "compare"). Every accepted
// document must be solved (or time out, or be too large) and render to
// valid JSON whose DNF agrees with its formula on a few states.
#include <cstddef>
#include <cstdint>
#include <string_view>

#include <nlohmann/json.hpp>

#include "api/request.hpp"
#include "api/response.hpp"
#include "core/core.hpp"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  const std::string_view body(reinterpret_cast<const char*>(data), size);
  cbt::api::Limits limits;
  limits.max_nodes = 200;
  limits.max_depth = 16;
  limits.max_conditions = 24;
  limits.max_horizon = 64;
  cbt::api::Parsed parsed = cbt::api::parse_request(body, limits);
  if (!parsed.request) return 0;
  cbt::api::Request& req = *parsed.request;
  req.options.engine = cbt::Engine::allsat;  // qe runs in a child process, out of reach here
  req.options.timeout_ms = 50;
  req.options.max_cubes = 2'000;
  if (req.options.semantics == cbt::Semantics::compare) {
    cbt::Workspace ws;
    const cbt::Comparison c = cbt::compare(req.model, req.options, ws);
    if (c.status == cbt::Status::solved && !nlohmann::json::accept(cbt::api::render_comparison(req, c).dump()))
      __builtin_trap();
    return 0;
  }
  cbt::Result res = cbt::solve(req.model, req.options);
  if (res.status != cbt::Status::solved) {
    if (!nlohmann::json::accept(cbt::api::to_body(cbt::api::problem_for(res)))) __builtin_trap();
    return 0;
  }
  const std::string out = cbt::api::render_requirements(req, res).dump();
  if (!nlohmann::json::accept(out)) __builtin_trap();
  const std::size_t n = req.model.conditions.size();
  for (std::uint64_t s = 0; s < 16; ++s) {
    std::vector<bool> state(n);
    for (std::size_t c = 0; c < n; ++c) state[c] = ((s * 0x9e3779b97f4a7c15ULL) >> (c % 64)) & 1;
    if (cbt::evaluate(res.requirements.formula, state) != cbt::evaluate(res.requirements.dnf, state)) __builtin_trap();
  }
  return 0;
}
