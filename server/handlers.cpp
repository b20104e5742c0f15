#include "server/handlers.hpp"

#include <algorithm>
#include <cmath>

#include "api/btcpp_model.hpp"
#include "api/btcpp_xml.hpp"
#include "api/document_writer.hpp"
#include "api/response.hpp"
#include "core/model/deadline.hpp"
#include "server/qe_child.hpp"

namespace cbt::server {
namespace {

using Clock = std::chrono::steady_clock;

std::uint64_t elapsed_ms(Clock::time_point since) {
  return static_cast<std::uint64_t>(
      std::chrono::duration_cast<std::chrono::milliseconds>(Clock::now() - since).count());
}

// A 200 of `body`.
Reply text_reply(std::string content_type, std::string body) {
  Reply r;
  r.content_type = std::move(content_type);
  r.body = std::move(body);
  return r;
}

// What remains of the budget; nothing when it is spent (the caller answers 504).
std::optional<std::uint64_t> remaining_ms(std::uint64_t budget_ms, Clock::time_point received) {
  std::uint64_t spent = elapsed_ms(received);
  if (spent >= budget_ms) return std::nullopt;
  return budget_ms - spent;
}

// Parses and checks, the overrides applied; an exception (out of memory) is an internal-error
// answer, never thrown on.
Prepared parsed(std::string_view body, const api::Limits& limits, const Overrides& o, Clock::time_point received) {
  Prepared p;
  p.body = body;
  p.received = received;
  p.overrides = o;
  p.max_reply_bytes = limits.max_reply_bytes;
  try {
    api::Parsed parsed = api::parse_request(body, limits, o);
    if (parsed.request)
      p.request = std::move(*parsed.request);
    else
      p.answer = problem_reply(parsed.problem);
  } catch (const std::exception& e) {
    p.answer = problem_reply(api::internal_error(e.what()));
  }
  return p;
}

Reply ruled_out_reply() {
  return problem_reply(api::unsatisfiable_assumption(
      "\"assume\" rules out every state that agrees with \"initial_state\"", "/initial_state"));
}

// A solve in this thread, on the thread's kept Z3 workspace.
Reply unsolved_reply(const api::Request& req, Status status, std::string message) {
  Result res;
  res.status = status;
  res.message = std::move(message);
  Reply r = problem_reply(api::problem_for(res));
  r.engine = to_string(req.options.engine);
  return r;
}

// The 422 of runs or plans whose reply would pass the limit, found before they are rendered.
std::optional<Reply> too_large_to_show(std::uint64_t bytes, std::size_t limit) {
  if (bytes <= limit) return std::nullopt;
  return problem_reply(api::result_too_large(api::reply_too_large_message(bytes, limit)));
}

// The 200 of a JSON document, the document kept beside its text when `keep`.
Reply json_reply(nlohmann::ordered_json doc, const api::Request& req, std::size_t cubes, bool keep) {
  Reply r;
  r.body = doc.dump(2) + "\n";
  r.engine = to_string(req.options.engine);
  r.cubes = static_cast<std::int64_t>(cubes);
  if (keep) r.document = std::make_shared<const nlohmann::ordered_json>(std::move(doc));
  return r;
}

Reply compare_reply(const api::Request& req, Workspace& workspace, bool keep) {
  Comparison c = compare(req.model, req.options, workspace);
  if (c.status != Status::solved) return unsolved_reply(req, c.status, std::move(c.message));
  const std::size_t cubes = c.plans.requirements.dnf.size() + c.execution.requirements.dnf.size();
  return json_reply(api::render_comparison(req, c), req, cubes, keep);
}

// What explain and initial_state add to the answer `doc`: the witnesses of R's cubes and the
// check of the state, each measured before it is rendered, within `deadline` (throws
// TimeoutError). A refusal (too large, the state ruled out) instead, if any.
class Explanations {
 public:
  Explanations(const api::Request& req, const Requirements& r, const Deadline& deadline, Workspace& workspace,
               std::size_t max_reply_bytes)
      : req_(req), r_(r), dnf_(r.dnf), deadline_(deadline), workspace_(workspace), max_reply_bytes_(max_reply_bytes) {}

  std::optional<Reply> witnesses(nlohmann::ordered_json& doc) const {
    const Options& o = req_.options;
    if (!o.explain) return std::nullopt;
    if (r_.circuit) {
      doc["witnesses_missing"] = "R is a circuit, without the cubes whose runs explain would list";
      return std::nullopt;
    }
    if (o.semantics == Semantics::plans) {
      const PlanWitnesses w = plan_witnesses(req_.model, dnf_, o.max_witnesses, deadline_, workspace_);
      if (auto refused = too_large_to_show(api::reply_bytes(req_, w), max_reply_bytes_)) return refused;
      doc["witnesses"] = api::render_plan_witnesses(req_, w);
      doc["witnesses_left_out"] = w.cubes_left_out;
      return std::nullopt;
    }
    const Witnesses w = cbt::witnesses(req_.model, dnf_, o.max_witnesses, deadline_, o);
    if (auto refused = too_large_to_show(api::reply_bytes(req_, w), max_reply_bytes_)) return refused;
    doc["witnesses"] = api::render_witnesses(req_, w);
    doc["witnesses_left_out"] = w.cubes_left_out;
    return std::nullopt;
  }

  // Under the robust outcomes: the fragile states, with a combination that breaks each cube.
  std::optional<Reply> fragile(nlohmann::ordered_json& doc, const std::optional<Requirements>& fragile) const {
    if (!fragile) return std::nullopt;
    const FailureSchedules s =
        failure_schedules(req_.model, fragile->dnf, req_.options, req_.options.max_witnesses, deadline_);
    if (auto refused = too_large_to_show(api::reply_bytes(req_, s), max_reply_bytes_)) return refused;
    doc["fragile"] = api::render_fragile(req_, *fragile, s);
    return std::nullopt;
  }

  std::optional<Reply> check(nlohmann::ordered_json& doc) const {
    if (!req_.initial_state) return std::nullopt;
    const Options& o = req_.options;
    if (o.semantics == Semantics::plans) {
      const PlanCheck c =
          check_state_plans(req_.model, *req_.initial_state, dnf_, o.max_witnesses, deadline_, workspace_);
      if (c.ruled_out) return ruled_out_reply();
      if (auto refused = too_large_to_show(api::reply_bytes(req_, c), max_reply_bytes_)) return refused;
      doc["check"] = api::render_plan_check(req_, c);
      return std::nullopt;
    }
    const StateCheck c = check_state(req_.model, *req_.initial_state, r_, o.max_witnesses, deadline_, o);
    if (c.ruled_out) return ruled_out_reply();
    if (auto refused = too_large_to_show(api::reply_bytes(req_, c), max_reply_bytes_)) return refused;
    doc["check"] = api::render_check(req_, c);
    return std::nullopt;
  }

 private:
  const api::Request& req_;
  const Requirements& r_;
  const std::vector<Cube>& dnf_;
  const Deadline& deadline_;
  Workspace& workspace_;
  std::size_t max_reply_bytes_;
};

Reply solve_reply(const api::Request& req, Workspace& workspace, std::size_t max_reply_bytes, bool keep) {
  if (req.options.semantics == Semantics::compare) return compare_reply(req, workspace, keep);
  Result res = solve(req.model, req.options, workspace);
  if (res.status != Status::solved) return unsolved_reply(req, res.status, std::move(res.message));
  nlohmann::ordered_json doc = api::render_requirements(req, res);
  // What the solve left of the budget (at least a millisecond: the deadline then decides).
  const auto left = static_cast<std::int64_t>(req.options.timeout_ms) - static_cast<std::int64_t>(res.stats.time_ms);
  const Deadline deadline{std::chrono::milliseconds(std::max<std::int64_t>(left, 1))};
  try {
    const Explanations explanations(req, res.requirements, deadline, workspace, max_reply_bytes);
    if (std::optional<Reply> refused = explanations.witnesses(doc)) return *refused;
    deadline.throw_if_expired();
    if (std::optional<Reply> refused = explanations.fragile(doc, res.fragile)) return *refused;
    deadline.throw_if_expired();
    if (std::optional<Reply> refused = explanations.check(doc)) return *refused;
    deadline.throw_if_expired();
  } catch (const TimeoutError&) {
    return unsolved_reply(req, Status::timeout, "the runs to show did not end within the time budget");
  }
  if (req.options.diagnose) {
    Options rest = req.options;
    rest.timeout_ms = deadline.left_ms();
    const Diagnosis d = diagnose(req.model, rest, workspace);
    if (d.status != Status::solved) return unsolved_reply(req, d.status, d.message);
    doc["diagnostics"] = api::render_diagnostics(req, d.findings);
  }
  if (req.options.failure_profile) {
    Options rest = req.options;
    rest.timeout_ms = deadline.left_ms();
    const FailureProfile p = failure_profile(req.model, rest, workspace);
    if (p.status != Status::solved) return unsolved_reply(req, p.status, p.message);
    doc["k_profile"] = api::render_failure_profile(p);
  }
  Reply r = json_reply(std::move(doc), req, res.requirements.dnf.size(), keep);
  if (deadline.expired())
    return unsolved_reply(req, Status::timeout, "the answer was not written within the time budget");
  return r;
}

}  // namespace

Reply problem_reply(const api::Problem& p) {
  Reply r = text_reply("application/problem+json", api::to_body(p));
  r.status = p.status;
  r.summary = p.title + ": " + p.detail;
  return r;
}

Reply bounded(Reply r, std::size_t limit) {
  if (r.body.size() <= limit) return r;
  Reply refused = problem_reply(api::result_too_large(api::reply_too_large_message(r.body.size(), limit)));
  refused.engine = std::move(r.engine);
  return refused;
}

Prepared prepare_requirements(std::string_view body, const api::Limits& limits, const Overrides& o, ResultCache* cache,
                              Clock::time_point received) try {
  Prepared p = parsed(body, limits, o, received);
  if (p.answer) return p;
  api::Request& req = p.request;
  if (cache) {
    p.cache_key = api::canonical_form(req);
    if (auto kept = cache->find(p.cache_key)) {
      p.answer = text_reply("application/json", std::move(kept->body));
      p.answer->engine = to_string(req.options.engine);
      p.answer->cubes = kept->cubes;
      p.answer->cache = "hit";
    }
  }
  return p;
} catch (const std::exception& e) {
  Prepared p;
  p.answer = problem_reply(api::internal_error(e.what()));
  return p;
}

Reply solve_requirements(Prepared& p, const api::Limits& limits, Workspace& workspace, ResultCache* cache) try {
  api::Request& req = p.request;
  const std::uint64_t budget = req.options.timeout_ms;
  Reply r;
  if (auto left = remaining_ms(budget, p.received); !left) {
    r = problem_reply(api::timeout(budget_message(budget)));
    r.engine = to_string(req.options.engine);
  } else if (req.options.engine != Engine::qe) {
    req.options.timeout_ms = *left;
    r = solve_reply(req, workspace, p.max_reply_bytes, p.keep_document);
  } else {
    Overrides effective = p.overrides;
    effective.set("engine", "qe");
    effective.set("timeout_ms", std::to_string(*left));
    r = solve_in_child(p.body, limits, effective, *left, budget_message(budget));
    if (r.engine.empty()) r.engine = "qe";
  }
  req.options.timeout_ms = budget;
  if (r.status == 504) {  // the message names the budget asked for, not what was left of it
    std::string engine = std::move(r.engine);
    r = problem_reply(api::timeout(budget_message(budget)));
    r.engine = std::move(engine);
  }
  r = bounded(std::move(r), p.max_reply_bytes);
  if (cache) {
    r.cache = "miss";
    if (r.status == 200) cache->insert(p.cache_key, {r.body, r.cubes});
  }
  return r;
} catch (const std::exception& e) {
  return problem_reply(api::internal_error(e.what()));
}

Reply handle_requirements(std::string_view body, const api::Limits& limits, const Overrides& o, ResultCache* cache) {
  Prepared p = prepare_requirements(body, limits, o, cache);
  if (p.answer) return std::move(*p.answer);
  Workspace workspace;
  return solve_requirements(p, limits, workspace, cache);
}

Reply solve_here(const api::Request& req, std::size_t max_reply_bytes) {
  Workspace workspace;
  return solve_reply(req, workspace, max_reply_bytes, false);
}

Prepared prepare_check(std::string_view body, const api::Limits& limits, const Overrides& o,
                       Clock::time_point received) {
  Prepared p = parsed(body, limits, o, received);
  if (!p.answer && !p.request.initial_state)
    p.answer = problem_reply(api::invalid_document(
        {{"/initial_state", "missing required field 'initial_state' (the state POST /check checks)"}}));
  return p;
}

// The request's options with timeout_ms what is left of its budget since it arrived; none
// when it is spent.
std::optional<Options> options_left(const Prepared& p) {
  const auto left = remaining_ms(p.request.options.timeout_ms, p.received);
  if (!left) return std::nullopt;
  Options o = p.request.options;
  o.timeout_ms = *left;
  return o;
}

// A 504 naming the budget the request asked for.
Reply timeout_reply(const api::Request& req) {
  return problem_reply(api::timeout(budget_message(req.options.timeout_ms)));
}

// POST /check under the plans semantics: R, then the check against it (there are no runs to
// tick, and a plan from each state would be a search per state).
Reply check_plans(const api::Request& req, const Options& options, Workspace& workspace, std::size_t max_reply_bytes) {
  const Deadline deadline{std::chrono::milliseconds(options.timeout_ms)};
  const Result r = solve(req.model, options, workspace);
  if (r.status == Status::timeout) return timeout_reply(req);
  if (r.status != Status::solved) return unsolved_reply(req, r.status, r.message);
  try {
    const PlanCheck c = check_state_plans(req.model, *req.initial_state, r.requirements.dnf, options.max_witnesses,
                                          deadline, workspace);
    if (c.ruled_out) return ruled_out_reply();
    if (auto refused = too_large_to_show(api::reply_bytes(req, c), max_reply_bytes)) return *refused;
    const auto doc = api::render_standalone_check(req, api::render_plan_check(req, c), "requirements", std::nullopt,
                                                  deadline.elapsed_ms());
    return text_reply("application/json", doc.dump(2) + "\n");
  } catch (const TimeoutError&) {
    return timeout_reply(req);
  }
}

Reply check(Prepared& p, Workspace& workspace) try {
  const api::Request& req = p.request;
  std::optional<Options> options = options_left(p);
  if (!options) return timeout_reply(req);
  options->engine = Engine::allsat;  // qe runs in a child process, for /requirements only
  if (req.options.semantics == Semantics::plans)
    return bounded(check_plans(req, *options, workspace, p.max_reply_bytes), p.max_reply_bytes);
  const StandaloneCheck c = check_state_alone(req.model, *req.initial_state, *options, workspace);
  if (c.status == Status::timeout) return timeout_reply(req);
  if (c.status != Status::solved) return unsolved_reply(req, c.status, c.message);
  if (c.check.ruled_out) return ruled_out_reply();
  if (auto refused = too_large_to_show(api::reply_bytes(req, c.check), p.max_reply_bytes)) return *refused;
  const auto doc = api::render_standalone_check(req, api::render_check(req, c.check),
                                                c.solved_r ? "requirements" : "runs", c.runs, c.time_ms);
  return bounded(text_reply("application/json", doc.dump(2) + "\n"), p.max_reply_bytes);
} catch (const std::exception& e) {
  return problem_reply(api::internal_error(e.what()));
}

Reply handle_check(std::string_view body, const api::Limits& limits, const Overrides& o) {
  Prepared p = prepare_check(body, limits, o);
  if (p.answer) return std::move(*p.answer);
  Workspace workspace;
  return check(p, workspace);
}

Reply lint(Prepared& p, Workspace& workspace) try {
  const api::Request& req = p.request;
  if (std::string too_large = api::pointers_too_large(req.model, p.max_reply_bytes); !too_large.empty())
    return problem_reply(api::limit_exceeded(std::move(too_large), "/tree"));
  const std::optional<Options> options = options_left(p);
  if (!options) return timeout_reply(req);
  const Diagnosis d = diagnose(req.model, *options, workspace);
  if (d.status == Status::timeout) return timeout_reply(req);
  if (d.status != Status::solved) return unsolved_reply(req, d.status, d.message);
  nlohmann::ordered_json doc;
  // the document's warnings first, as findings of their own codes
  doc["diagnostics"] = nlohmann::ordered_json::array();
  for (const api::Warning& w : req.warnings) doc["diagnostics"].push_back(api::warning_object(req, w, "reason"));
  for (auto& f : api::render_diagnostics(req, d.findings)) doc["diagnostics"].push_back(std::move(f));
  doc["semantics"] = std::string(to_string(req.options.semantics));
  doc["stats"] = {{"time_ms", std::round(d.time_ms * 1000) / 1000}};
  if (req.warnings_left_out) doc["warnings_left_out"] = req.warnings_left_out;
  Reply r = json_reply(std::move(doc), req, 0, true);
  r.engine.clear();  // no solve ran
  r.cubes = -1;
  r.findings = static_cast<std::int64_t>(d.findings.size() + req.warnings.size());
  return bounded(std::move(r), p.max_reply_bytes);
} catch (const std::exception& e) {
  return problem_reply(api::internal_error(e.what()));
}

Reply handle_lint(std::string_view body, const api::Limits& limits, const Overrides& given) {
  Overrides o = given;
  o.values.clear();
  o.set("semantics", "execution");  // whatever the document says, unless `given` names one
  for (const auto& [name, text] : given.values) o.set(name, text);
  Prepared p = parsed(body, limits, o, Clock::now());
  if (p.answer) return std::move(*p.answer);
  Workspace workspace;
  return lint(p, workspace);
}

Prepared prepare_encode(std::string_view body, const api::Limits& limits, const Overrides& o,
                        Clock::time_point received) {
  return parsed(body, limits, o, received);
}

Reply encode(const Prepared& p) try {
  const std::uint64_t budget = p.request.options.timeout_ms;
  auto left = remaining_ms(budget, p.received);
  if (!left) return problem_reply(api::timeout(budget_message(budget)));
  SmtlibResult smt = encode_smtlib(p.request.model, *left, kMaxEncodeBytes, p.request.options.semantics);
  if (smt.unmodelled) return problem_reply(api::not_implemented("cannot encode: " + smt.message));
  switch (smt.status) {
    case Status::solved: return text_reply("text/plain; charset=utf-8", std::move(smt.script));
    case Status::timeout:
      return problem_reply(
          api::timeout("the encoding was not written within the time budget of " + std::to_string(budget) + " ms"));
    case Status::unsatisfiable_assumption:  // encode_smtlib() does not read the assumption
    case Status::too_large: break;
  }
  return problem_reply(api::result_too_large("cannot encode: " + smt.message));
} catch (const std::exception& e) {
  return problem_reply(api::internal_error(e.what()));
}

Reply handle_encode(std::string_view body, const api::Limits& limits, const Overrides& o) {
  Prepared p = prepare_encode(body, limits, o);
  if (p.answer) return std::move(*p.answer);
  return encode(p);
}

std::optional<ExportFormat> export_format(std::string_view name) {
  if (name == "btcpp") return ExportFormat::btcpp;
  if (name == "json") return ExportFormat::json;
  return std::nullopt;
}

Reply handle_export(std::string_view body, const api::Limits& limits, ExportFormat format) try {
  if (format == ExportFormat::btcpp)
    if (std::optional<api::Skeleton> s = api::model_written_in(body, limits)) {  // XML: its file, with the model
      if (s->problem) return problem_reply(*s->problem);
      return bounded(text_reply("application/xml", std::move(s->xml)), limits.max_reply_bytes);
    }
  api::Parsed parsed = api::parse_request(body, limits);
  if (!parsed.request) return problem_reply(parsed.problem);
  if (format == ExportFormat::json) {
    const nlohmann::ordered_json doc = api::to_document(*parsed.request);
    if (const std::uint64_t bytes = api::indented_bytes(doc) + 1; bytes > limits.max_reply_bytes)
      return problem_reply(api::result_too_large(api::reply_too_large_message(bytes, limits.max_reply_bytes)));
    return text_reply("application/json", doc.dump(2) + "\n");
  }
  return bounded(text_reply("application/xml", api::to_btcpp(*parsed.request)), limits.max_reply_bytes);
} catch (const std::exception& e) {
  return problem_reply(api::internal_error(e.what()));
}

Reply handle_model(std::string_view body, const api::Limits& limits) try {
  api::Skeleton s = api::model_skeleton(body, limits);
  if (s.problem) return problem_reply(*s.problem);
  Reply r = bounded(text_reply("application/xml", std::move(s.xml)), limits.max_reply_bytes);
  if (r.status == 200)
    r.summary = s.added == 0 ? "every node ID the trees use has a model"
                             : std::to_string(s.added) + (s.added == 1 ? " entry" : " entries") +
                                   " to fill in (pre, post, literal or kind)";
  return r;
} catch (const std::exception& e) {
  return problem_reply(api::internal_error(e.what()));
}

Prepared prepare_validate(std::string_view body, const api::Limits& limits, const Overrides& o,
                          Clock::time_point received) {
  return parsed(body, limits, o, received);
}

Reply validate(const Prepared& p) try {
  // measured before it is built: a deep tree's reply grows with nodes x depth
  if (const std::uint64_t bytes = api::validation_document_bytes(p.request); bytes > p.max_reply_bytes)
    return problem_reply(api::result_too_large(api::reply_too_large_message(bytes, p.max_reply_bytes)));
  return bounded(text_reply("application/json", api::validation_document(p.request).dump(2) + "\n"), p.max_reply_bytes);
} catch (const std::exception& e) {
  return problem_reply(api::internal_error(e.what()));
}

Reply handle_validate(std::string_view body, const api::Limits& limits, const Overrides& o) {
  Prepared p = prepare_validate(body, limits, o);
  if (p.answer) return std::move(*p.answer);
  return validate(p);
}

Reply handle_render(std::string_view body, const api::Limits& limits, const Overrides& o,
                    const api::PictureRequest& picture) try {
  Overrides asked = o;
  if (picture.cube) asked.set("explain", "true");
  Prepared p = prepare_requirements(body, limits, asked);
  if (p.answer) return std::move(*p.answer);
  p.keep_document = true;
  Workspace workspace;
  Reply answer = solve_requirements(p, limits, workspace);
  if (answer.status != 200) return answer;
  if (!answer.document)  // a qe child's answer comes as text
    answer.document = std::make_shared<const nlohmann::ordered_json>(nlohmann::ordered_json::parse(answer.body));
  try {
    std::string text = api::render_picture(api::drawn_tree(p.request), *answer.document, picture);
    return text_reply(picture.format == api::PictureFormat::dot ? "text/vnd.graphviz" : "image/svg+xml",
                      std::move(text));
  } catch (const std::invalid_argument& e) {
    return problem_reply(api::bad_request(e.what()));
  }
} catch (const std::exception& e) {
  return problem_reply(api::internal_error(e.what()));
}

int exit_code(const Reply& r) {
  if (r.status < 300) return 0;
  if (r.status == 504) return 3;
  if (r.status >= 500 && r.status != 501) return 1;  // a 501 asks for what is not built: usage
  return 2;
}

}  // namespace cbt::server
