#include "server/handlers.hpp"

#include <algorithm>

#include "api/response.hpp"

namespace cbt::server {
namespace {

Reply problem_reply(const api::Problem& p) {
  return {p.status, "application/problem+json", api::to_body(p), {}, -1, p.title + ": " + p.detail};
}

}  // namespace

Reply handle_requirements(std::string_view body, const api::Limits& limits, const Overrides& o) try {
  api::Parsed parsed = api::parse_request(body, limits);
  if (!parsed.request) return problem_reply(parsed.problem);
  api::Request& req = *parsed.request;
  if (o.engine) req.options.engine = *o.engine;
  if (o.timeout_ms) req.options.timeout_ms = std::min(*o.timeout_ms, limits.max_timeout_ms);
  Result res = solve(req.model, req.options);
  if (res.status != Status::solved) {
    Reply r = problem_reply(api::problem_for(res));
    r.engine = to_string(req.options.engine);
    return r;
  }
  return {200, "application/json", api::render_requirements(req, res).dump(2) + "\n",
          std::string(to_string(req.options.engine)),
          static_cast<std::int64_t>(res.requirements.dnf.size()), {}};
} catch (const std::exception& e) {
  return problem_reply(api::internal_error(e.what()));
}

Reply handle_encode(std::string_view body, const api::Limits& limits) try {
  api::Parsed parsed = api::parse_request(body, limits);
  if (!parsed.request) return problem_reply(parsed.problem);
  SmtlibResult smt = encode_smtlib(parsed.request->model);
  if (!smt.ok) return problem_reply(api::result_too_large("cannot encode: " + smt.message));
  return {200, "text/plain; charset=utf-8", std::move(smt.script), {}, -1, {}};
} catch (const std::exception& e) {
  return problem_reply(api::internal_error(e.what()));
}

Reply handle_validate(std::string_view body, const api::Limits& limits) try {
  api::Parsed parsed = api::parse_request(body, limits);
  if (!parsed.request) return problem_reply(parsed.problem);
  const Model& m = parsed.request->model;
  nlohmann::ordered_json out;
  out["valid"] = true;
  out["conditions"] = m.conditions;
  out["actions"] = nlohmann::ordered_json::array();
  for (const Action& a : m.actions) out["actions"].push_back(a.name);
  out["horizon"] = node_lengths(m)[0];
  out["nodes"] = m.nodes.size();
  return {200, "application/json", out.dump(2) + "\n", {}, -1, {}};
} catch (const std::exception& e) {
  return problem_reply(api::internal_error(e.what()));
}

int exit_code(const Reply& r) {
  if (r.status < 300) return 0;
  if (r.status == 504) return 3;
  if (r.status >= 500) return 1;
  return 2;
}

}  // namespace cbt::server
