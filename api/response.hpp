// The wire format of answers: the 200 document of /requirements, the problem for a solve that
// stopped early, and the infix rendering of formulas.
#pragma once

#include <optional>
#include <string>
#include <string_view>

#include <nlohmann/json.hpp>

#include "api/problem.hpp"
#include "api/request.hpp"
#include "core/explain/compare.hpp"
#include "core/explain/diagnose.hpp"
#include "core/explain/failure_profile.hpp"
#include "core/explain/fragile.hpp"
#include "core/explain/plan_witness.hpp"
#include "core/explain/state_check.hpp"

namespace cbt::api {

// Infix with `!` over `&` over `|`, parentheses where needed, `true`/`false` for constants.
std::string render_formula(const Formula& f, const Model& model);

// "Name" or "!Name".
std::string render_literal(Lit l, const Model& model);
nlohmann::ordered_json literal_array(const std::vector<Lit>& lits, const Model& model);  // ["A", "!B"]

// R's circuit (Requirements::circuit) as {"nodes": [{"op": "var", "name"} | {"op": "true"} |
// {"op": "false"} | {"op": "not"|"and"|"or", "args": [earlier nodes]}, ...], the root last,
// "smtlib": the same as one SMT-LIB2 term, its inner nodes bound by let a level at a time}.
nlohmann::ordered_json circuit_object(const Circuit& circuit, const Model& model);
std::string circuit_smtlib(const Circuit& circuit, const Model& model);

// The response document of a solved request. Requires: result.status == Status::solved.
nlohmann::ordered_json render_requirements(const Request& request, const Result& result);

// "warnings" (and "warnings_left_out") into `out` when the request has some (Request::warnings).
void add_warnings(const Request& request, nlohmann::ordered_json& out);
// One warning as JSON: code, pointer, its text under `text_key`, suggestion, the XML line.
nlohmann::ordered_json warning_object(const Request& request, const Warning& warning, const char* text_key = "detail");

// The response document of a compared request ("semantics": "compare"): both requirement
// objects, only_plans and only_execution (each a formula, a DNF and an example state or null),
// both horizons and both solves' stats. Requires: comparison.status == Status::solved.
nlohmann::ordered_json render_comparison(const Request& request, const Comparison& comparison);

// A node's own fields in the wire format (README, "Input format"), without its children: type,
// action, condition, count, thresholds.
nlohmann::ordered_json node_fields(const Model& model, const Node& node);

// The tree as the playground draws it: nested nodes with their pointer, name, XML line, type,
// an action's pre and post, a condition's literal, counts and thresholds.
nlohmann::ordered_json drawn_tree(const Request& request);

// The 200 document of /validate: {"valid": true, "conditions", "actions", "horizon", "nodes",
// "semantics", "tree"}.
nlohmann::ordered_json validation_document(const Request& request);
// At least the bytes of validation_document(request).dump(2), found in one pass over the nodes
// without building it: a node's lines are indented by its depth, so a deep tree's reply grows
// with nodes x depth.
std::uint64_t validation_document_bytes(const Request& request);

// The "check" object of a request with "initial_state" (docs/input-format.md, "Checking a state").
nlohmann::ordered_json render_check(const Request& request, const StateCheck& check);

// The "diagnostics" array (docs/input-format.md, "Diagnostics"): each finding with its JSON pointer, the
// node's name when it has one, its code and reason.
nlohmann::ordered_json render_diagnostics(const Request& request, const std::vector<Finding>& findings);

// The "k_profile" object of options.failure_profile (docs/input-format.md, "Outcomes: actions
// that fail"): {"steps": [{"max_failures", "states", "fraction"}], "unbounded": {"states",
// "fraction"}, "settled"}.
nlohmann::ordered_json render_failure_profile(const FailureProfile& profile);

// The "witnesses" array under the plans semantics: element i lists the plans of the DNF's cube
// i, each {"states", "plan"}: its steps, a NoOp or the leaves executed there.
nlohmann::ordered_json render_plan_witnesses(const Request& request, const PlanWitnesses& witnesses);

// The "check" object of a request with "initial_state" under the plans semantics: plans that
// cover the state, or a counterexample and how each top-level alternative fails there.
nlohmann::ordered_json render_plan_check(const Request& request, const PlanCheck& check);

// The answer of POST /check: the check, the conditions, and how it was decided.
// `check` is the rendered check; `method` "runs" or "requirements"; runs_ticked when runs were.
nlohmann::ordered_json render_standalone_check(const Request& request, nlohmann::ordered_json check,
                                               std::string_view method, std::optional<std::uint64_t> runs_ticked,
                                               double time_ms);

// The "witnesses" array of a request with "explain": element i lists the runs of the DNF's cube
// i, for the cubes up to where max_witnesses ran out (the rest are "witnesses_left_out").
nlohmann::ordered_json render_witnesses(const Request& request, const Witnesses& witnesses);

// The "fragile" object of the robust outcomes: the states of nominal R outside R ("formula",
// "dnf"), and for cube i "schedules"[i], a run that fails from states of it, up to where
// max_witnesses ran out (the rest are "schedules_left_out").
nlohmann::ordered_json render_fragile(const Request& request, const Requirements& fragile,
                                      const FailureSchedules& schedules);

// At least the bytes the runs or plans of a witness list or a check take in a reply, found in
// one pass over their steps without rendering them: each step names its node (pointer, name,
// XML line), so a long run over deep nodes with long names is large.
std::uint64_t reply_bytes(const Request& request, const Witnesses& witnesses);
std::uint64_t reply_bytes(const Request& request, const PlanWitnesses& witnesses);
std::uint64_t reply_bytes(const Request& request, const StateCheck& check);
std::uint64_t reply_bytes(const Request& request, const PlanCheck& check);
std::uint64_t reply_bytes(const Request& request, const FailureSchedules& schedules);

// The problem document of a solve that stopped early (timeout: 504, too large: 422).
Problem problem_for(const Result& result);

}  // namespace cbt::api
