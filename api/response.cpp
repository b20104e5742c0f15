#include "api/response.hpp"
#include "api/why.hpp"

#include <algorithm>
#include <cmath>
#include <map>
#include <set>
#include <tuple>

#include "api/json_pointer.hpp"

namespace cbt::api {
namespace {

void render(const Formula& f, const Model& m, bool inside_conjunction, std::string& out) {
  switch (f.kind) {
    case Formula::Kind::constant: out += f.value ? "true" : "false"; return;
    case Formula::Kind::literal: out += render_literal(f.lit, m); return;
    case Formula::Kind::conjunction:
    case Formula::Kind::disjunction: {
      bool conj = f.kind == Formula::Kind::conjunction;
      bool parens = !conj && inside_conjunction;
      if (parens) out += "(";
      for (std::size_t i = 0; i < f.children.size(); ++i) {
        if (i) out += conj ? " & " : " | ";
        render(f.children[i], m, conj, out);
      }
      if (parens) out += ")";
    }
  }
}

const char* circuit_op(Circuit::Op op) {
  switch (op) {
    case Circuit::Op::var: return "var";
    case Circuit::Op::constant_false: return "false";
    case Circuit::Op::constant_true: return "true";
    case Circuit::Op::negation: return "not";
    case Circuit::Op::conjunction: return "and";
    case Circuit::Op::disjunction: return "or";
  }
  return "false";
}

}  // namespace

std::string render_literal(Lit l, const Model& m) { return (l.positive ? "" : "!") + m.conditions[l.cond]; }

std::string render_formula(const Formula& f, const Model& m) {
  std::string out;
  render(f, m, false, out);
  return out;
}

nlohmann::ordered_json literal_array(const std::vector<Lit>& lits, const Model& m) {
  nlohmann::ordered_json out = nlohmann::ordered_json::array();
  for (Lit l : lits) out.push_back(render_literal(l, m));
  return out;
}

std::string circuit_smtlib(const Circuit& c, const Model& m) {
  // A node's term: a leaf in place, an inner node by its let-bound name $i (no condition
  // name holds a '$'); the inner nodes bound a level at a time, a node's level one past its
  // arguments' highest.
  const auto term = [&](std::uint32_t i) -> std::string {
    const Circuit::Node& n = c.nodes[i];
    if (n.op == Circuit::Op::var) return "|" + m.conditions[n.var] + "|";
    if (n.op == Circuit::Op::constant_false || n.op == Circuit::Op::constant_true) return circuit_op(n.op);
    return "$" + std::to_string(i);
  };
  std::vector<std::size_t> level(c.nodes.size(), 0);
  std::vector<std::vector<std::uint32_t>> at;
  for (std::uint32_t i = 0; i < c.nodes.size(); ++i) {
    if (c.nodes[i].args.empty()) continue;
    for (std::uint32_t a : c.nodes[i].args) level[i] = std::max(level[i], level[a] + 1);
    if (at.size() < level[i]) at.resize(level[i]);
    at[level[i] - 1].push_back(i);
  }
  std::string out;
  for (const std::vector<std::uint32_t>& nodes : at) {
    out += "(let (";
    for (std::uint32_t i : nodes) {
      out += "(" + term(i) + " (" + circuit_op(c.nodes[i].op);
      for (std::uint32_t a : c.nodes[i].args) out += " " + term(a);
      out += ")) ";
    }
    out.back() = ')';
    out += " ";
  }
  out += term(static_cast<std::uint32_t>(c.nodes.size() - 1));
  out.append(at.size(), ')');
  return out;
}

nlohmann::ordered_json circuit_object(const Circuit& c, const Model& m) {
  nlohmann::ordered_json nodes = nlohmann::ordered_json::array();
  for (const Circuit::Node& n : c.nodes) {
    nlohmann::ordered_json node = {{"op", circuit_op(n.op)}};
    if (n.op == Circuit::Op::var) node["name"] = m.conditions[n.var];
    if (!n.args.empty()) node["args"] = n.args;
    nodes.push_back(std::move(node));
  }
  return {{"nodes", std::move(nodes)}, {"smtlib", circuit_smtlib(c, m)}};
}

namespace {

// A partial state: its conditions' values by name.
nlohmann::ordered_json cube_object(const Cube& cube, const Model& m) {
  nlohmann::ordered_json out = nlohmann::ordered_json::object();
  for (Lit l : cube) out[m.conditions[l.cond]] = l.positive;
  return out;
}

// A failing state's nearest fixes, each with what its state enables (under `key`: its run
// or its plan, rendered by `render`).
template <typename Witness, typename Render>
void add_fixes(nlohmann::ordered_json& out, const Fixes& f, const std::vector<Witness>& enabled, const char* key,
               const Model& m, Render render) {
  nlohmann::ordered_json list = nlohmann::ordered_json::array();
  for (std::size_t i = 0; i < f.fixes.size(); ++i) {
    nlohmann::ordered_json fix;
    fix["changes"] = literal_array(f.fixes[i].changes, m);
    fix["state"] = cube_object(f.fixes[i].state, m);
    fix[key] = render(enabled[i]);
    list.push_back(std::move(fix));
  }
  out["nearest_fixes"] = std::move(list);
  out["more_fixes"] = f.more;
  if (f.stopped) out["fixes_search_stopped"] = f.size;
}

nlohmann::ordered_json state_object(const std::vector<bool>& state, const Model& m) {
  nlohmann::ordered_json out = nlohmann::ordered_json::object();
  for (CondId c = 0; c < m.conditions.size(); ++c) out[m.conditions[c]] = static_cast<bool>(state[c]);
  return out;
}

// Cubes (or clauses) as arrays of literals.
nlohmann::ordered_json dnf_array(const std::vector<Cube>& dnf, const Model& m) {
  nlohmann::ordered_json out = nlohmann::ordered_json::array();
  for (const Cube& cube : dnf) {
    nlohmann::ordered_json c = nlohmann::ordered_json::array();
    for (Lit l : cube) c.push_back(render_literal(l, m));
    out.push_back(std::move(c));
  }
  return out;
}

nlohmann::ordered_json requirements_object(const Requirements& r, const Model& m) {
  if (!r.circuit)
    return {{"formula", render_formula(r.formula, m)},
            {"dnf", dnf_array(r.dnf, m)},
            {"satisfiable", r.satisfiable},
            {"valid", r.valid}};
  return {{"formula", "R is requirements.circuit (" + std::to_string(r.circuit->nodes.size()) +
                          " nodes): its DNF needs more cubes than max_cubes"},
          {"circuit", circuit_object(*r.circuit, m)},
          {"dnf_complete", false},
          {"satisfiable", r.satisfiable},
          {"valid", r.valid}};
}

nlohmann::ordered_json stats_object(const Stats& s) {
  return {{"method", std::string(to_string(s.path))},
          {"time_ms", std::round(s.time_ms * 1000) / 1000},
          {"solver_checks", s.solver_checks},
          {"cover_checks", s.cover_checks},
          {"cubes_before_minimization", s.cubes_found},
          {"cubes_after_minimization", s.cubes_final},
          {"encoding_variables", s.encoding_variables},
          {"encoding_assertions", s.encoding_assertions},
          {"summary_pairs", s.summary_pairs}};
}

// A difference of the two answers, with one state in it, or null for the example when it is
// empty.
nlohmann::ordered_json difference_object(const Difference& d, const Model& m) {
  nlohmann::ordered_json example = nullptr;
  if (d.example) example = state_object(*d.example, m);
  return {{"formula", render_formula(d.formula, m)}, {"dnf", dnf_array(d.dnf, m)}, {"example", std::move(example)}};
}

// The assumption as read (clauses sorted, repeats and clauses true everywhere left out), when
// there is one: R is then answered up to it.
void add_assumption(const Model& m, nlohmann::ordered_json& out) {
  if (!m.assume.empty()) out["assume"] = dnf_array(m.assume, m);
}

}  // namespace

nlohmann::ordered_json render_requirements(const Request& req, const Result& res) {
  const Model& m = req.model;
  nlohmann::ordered_json out;
  out["requirements"] = requirements_object(res.requirements, m);
  add_assumption(m, out);
  out["conditions"] = m.conditions;
  out["horizon"] = res.horizon;
  out["engine"] = std::string(to_string(req.options.engine));
  out["semantics"] = std::string(to_string(req.options.semantics));
  if (req.options.outcomes != OutcomeMode::nominal) {
    out["outcomes"] = std::string(to_string(req.options.outcomes));
    out["max_failures"] = req.options.max_failures ? nlohmann::ordered_json(*req.options.max_failures)
                                                   : nlohmann::ordered_json("unbounded");
  }
  out["stats"] = stats_object(res.stats);
  if (req.options.outcomes != OutcomeMode::nominal) out["stats"]["most_failures"] = res.stats.most_failures;
  add_warnings(req, out);
  return out;
}

nlohmann::ordered_json render_comparison(const Request& req, const Comparison& c) {
  const Model& m = req.model;
  nlohmann::ordered_json out;
  out["plans"] = requirements_object(c.plans.requirements, m);
  out["execution"] = requirements_object(c.execution.requirements, m);
  out["only_plans"] = difference_object(c.only_plans, m);
  out["only_execution"] = difference_object(c.only_execution, m);
  add_assumption(m, out);
  out["conditions"] = m.conditions;
  out["horizon"] = {{"plans", c.plans.horizon}, {"execution", c.execution.horizon}};
  out["engine"] = std::string(to_string(req.options.engine));
  out["semantics"] = "compare";
  out["stats"] = {{"time_ms", std::round(c.time_ms * 1000) / 1000},
                  {"plans", stats_object(c.plans.stats)},
                  {"execution", stats_object(c.execution.stats)}};
  add_warnings(req, out);
  return out;
}

namespace {

// Where a node's element is in the XML: file, line and column; a place of its own for a node
// without one (JSON input).
std::tuple<std::string, int, int> place_of(const Request& req, NodeId id) {
  const int line = id < req.node_lines.size() ? req.node_lines[id] : 0;
  if (line <= 0) return {std::string(), -1, int(id)};
  return {id < req.node_files.size() ? req.node_files[id] : "", line,
          id < req.node_columns.size() ? req.node_columns[id] : 0};
}

// The nodes that are copies of one node of the XML (a subtree used more than once): by NodeId,
// its element (numbered from 0 in preorder of first copies) and which copy it is (from 0, in
// preorder); by element, how many copies. The nodes made for one element (a script's
// conditions, the wrappers of its attributes) share its place and hang below the first of
// them: they are one expansion, and the k-th node of an expansion is a copy of the k-th node
// of another. Without XML, every node is its own element.
struct Copies {
  std::vector<std::size_t> element, index, count;
  explicit Copies(const Request& req) {
    const std::size_t n = req.model.nodes.size();
    std::vector<NodeId> first(n);  // the first node of each node's expansion
    std::vector<int> made(n, 0);   // by first node: the nodes of its expansion so far
    std::map<std::pair<std::tuple<std::string, int, int>, int>, std::size_t> of;
    element.resize(n);
    index.resize(n);
    for (NodeId id = 0; id < n; ++id) first[id] = id;
    for (NodeId id = 0; id < n; ++id) {  // NodeIds are in preorder: a parent before its children
      const auto place = place_of(req, id);
      for (NodeId c : req.model.nodes[id].children)
        if (place_of(req, c) == place) first[c] = first[id];
      const auto [at, fresh] = of.try_emplace({place, made[first[id]]++}, count.size());
      if (fresh) count.push_back(0);
      element[id] = at->second;
      index[id] = count[at->second]++;
    }
  }
};

// What answers name nodes by: their pointers, and which copy of its element each is.
struct Names {
  std::vector<std::string> pointers;
  Copies copies;
  explicit Names(const Request& req) : pointers(node_pointers(req.model)), copies(req) {}
};

// A node as answers name it: its pointer, its XML line (XML input), its name when it has one,
// and, for a node of a subtree used more than once, which copy it is (from 1) of how many.
void name_node(nlohmann::ordered_json& j, NodeId id, const Request& req, const Names& names) {
  j["pointer"] = names.pointers[id];
  if (!req.node_lines.empty() && req.node_lines[id] > 0) j["line"] = req.node_lines[id];
  if (!req.node_files.empty() && !req.node_files[id].empty()) j["file"] = req.node_files[id];
  if (!req.node_names[id].empty()) j["name"] = req.node_names[id];
  if (const std::size_t n = names.copies.count[names.copies.element[id]]; n > 1) {
    j["copy"] = names.copies.index[id] + 1;
    j["copies"] = n;
  }
}

// A run's combination of outcomes: the ticks that failed by theirs, in order.
nlohmann::ordered_json chosen_failures(const TracedRun& run, const Request& req, const Names& names) {
  nlohmann::ordered_json out = nlohmann::ordered_json::array();
  for (std::size_t i = 0; i < run.trace.size(); ++i)
    if (run.trace[i].chosen_failure) {
      nlohmann::ordered_json f = {{"step", i + 1}};
      name_node(f, run.trace[i].node, req, names);
      f["action"] = req.model.actions[req.model.nodes[run.trace[i].node].action].name;
      out.push_back(std::move(f));
    }
  return out;
}

// A run: the states that take it, what it returned, and the nodes ticked in order.
nlohmann::ordered_json run_object(const TracedRun& run, const Request& req, const Names& names) {
  const Model& m = req.model;
  nlohmann::ordered_json trace = nlohmann::ordered_json::array();
  const bool reticked = !run.trace.empty() && run.trace.back().root_tick > 0;
  for (const TickStep& step : run.trace) {
    nlohmann::ordered_json s;
    name_node(s, step.node, req, names);
    s["type"] = std::string(to_string(m.nodes[step.node].type));
    if (m.nodes[step.node].type == NodeType::action) s["action"] = m.actions[m.nodes[step.node].action].name;
    s["status"] = step.status == TickStatus::running ? "running" : step.success() ? "success" : "failure";
    if (reticked) s["tick"] = step.root_tick + 1;
    if (step.retry > 0) s["retry"] = step.retry;
    if (step.chosen_failure) s["failed_by_outcome"] = true;
    if (step.false_literal) s["false_literal"] = render_literal(*step.false_literal, m);
    trace.push_back(std::move(s));
  }
  nlohmann::ordered_json states = nlohmann::ordered_json::array();
  for (Lit l : run.states) states.push_back(render_literal(l, m));
  nlohmann::ordered_json out;
  out["states"] = std::move(states);
  out["result"] = run.success ? "success" : run.never_returns ? "never_returns" : "failure";
  if (run.false_goal) out["false_goal"] = render_literal(*run.false_goal, m);
  if (run.failures > 0) out["failures"] = chosen_failures(run, req, names);
  out["trace"] = std::move(trace);
  return out;
}

// Why a failing run fails, node by node (api/why.hpp): each reason with its depth, its step
// (from 1), the node as answers name it, and the sentence.
nlohmann::ordered_json why_array(const TracedRun& run, const Request& req, const Names& names) {
  nlohmann::ordered_json out = nlohmann::ordered_json::array();
  for (const FailureReason& r : failure_reasons(req.model, run)) {
    nlohmann::ordered_json j = {{"depth", r.depth}, {"step", r.step + 1}};
    name_node(j, run.trace[r.step].node, req, names);
    j["text"] = reason_text(r, run, req);
    out.push_back(std::move(j));
  }
  return out;
}

}  // namespace

namespace {

// The start of a check object: the state as given, and the verdict.
nlohmann::ordered_json check_head(const Request& req, bool holds) {
  nlohmann::ordered_json given = nlohmann::ordered_json::object();
  for (Lit l : *req.initial_state) given[req.model.conditions[l.cond]] = l.positive;
  nlohmann::ordered_json out;
  out["state"] = std::move(given);
  out["holds"] = holds;
  return out;
}

}  // namespace

nlohmann::ordered_json render_check(const Request& req, const StateCheck& check) {
  const Model& m = req.model;
  const Names names(req);
  nlohmann::ordered_json out = check_head(req, check.holds);
  if (check.holds) {
    out["runs"] = nlohmann::ordered_json::array();
    for (const TracedRun& run : check.runs) out["runs"].push_back(run_object(run, req, names));
    out["more_runs"] = check.more_runs;
  } else {
    out["counterexample"] = state_object(check.counterexample, m);
    out["run"] = run_object(*check.failing_run, req, names);
    out["why"] = why_array(*check.failing_run, req, names);
    if (!check.fixes_missing.empty())
      out["nearest_fixes_missing"] = check.fixes_missing;
    else
      add_fixes(out, check.fixes, check.fix_runs, "run", m,
                [&](const TracedRun& run) { return run_object(run, req, names); });
  }
  return out;
}

namespace {

// Where a finding about no node points: the action's definition, the condition's declaration (or
// the first action that mentions it), the goal (or the tree, without one).
std::string finding_pointer(const Request& req, const Finding& f) {
  const Model& m = req.model;
  switch (f.code) {
    case Finding::Code::unused_action:
    case Finding::Code::single_point_of_failure: return pointer_join("/actions", m.actions[f.item].name);
    case Finding::Code::unused_condition: {
      if (f.item < req.declared_conditions) return pointer_join("/conditions", f.item);
      auto mentions = [&](const std::vector<Lit>& lits) {
        return std::any_of(lits.begin(), lits.end(), [&](Lit l) { return l.cond == f.item; });
      };
      for (const Action& a : m.actions)
        if (mentions(a.pre) || mentions(a.post)) return pointer_join("/actions", a.name);
      return "/conditions";
    }
    default: return m.goal.empty() ? "/tree" : "/goal";
  }
}

// The XML place of a model pointer, or of the field it is in ("/conditions/2": "/conditions").
const XmlPlace* model_place(const Request& req, std::string pointer) {
  while (!pointer.empty()) {
    if (const auto at = req.model_places.find(pointer); at != req.model_places.end()) return &at->second;
    pointer.resize(pointer.rfind('/'));
  }
  return nullptr;
}

// A finding about no node: where in the model it points, and the XML line of that part.
void name_model_part(nlohmann::ordered_json& d, const Request& req, const Finding& f) {
  d["pointer"] = finding_pointer(req, f);
  if (const XmlPlace* at = model_place(req, d["pointer"].get<std::string>())) {
    d["line"] = at->line;
    if (!at->file.empty()) d["file"] = at->file;
  }
}

}  // namespace

nlohmann::ordered_json warning_object(const Request& req, const Warning& w, const char* text_key) {
  nlohmann::ordered_json item = {{"code", w.code}, {"pointer", w.pointer}, {text_key, w.detail}};
  if (!w.suggestion.empty()) item["suggestion"] = w.suggestion;
  if (const XmlPlace* at = model_place(req, w.pointer)) {  // XML: the model entry's line
    item["line"] = at->line;
    if (!at->file.empty()) item["file"] = at->file;
  } else if (const std::optional<NodeId> id = node_at(req.model, w.pointer);
             id && *id < req.node_lines.size() && req.node_lines[*id] > 0) {  // XML: the node's element
    item["line"] = req.node_lines[*id];
    if (*id < req.node_files.size() && !req.node_files[*id].empty()) item["file"] = req.node_files[*id];
  }
  return item;
}

void add_warnings(const Request& req, nlohmann::ordered_json& out) {
  if (req.warnings.empty()) return;
  nlohmann::ordered_json list = nlohmann::ordered_json::array();
  for (const Warning& w : req.warnings) list.push_back(warning_object(req, w));
  out["warnings"] = std::move(list);
  if (req.warnings_left_out) out["warnings_left_out"] = req.warnings_left_out;
}

nlohmann::ordered_json render_failure_profile(const FailureProfile& profile) {
  // a count is written as an integer where a double holds it exactly
  const auto count = [](double states) {
    return states < 9007199254740992.0 ? nlohmann::ordered_json(static_cast<std::uint64_t>(states))
                                       : nlohmann::ordered_json(states);
  };
  nlohmann::ordered_json steps = nlohmann::ordered_json::array();
  for (const ProfileStep& s : profile.steps)
    steps.push_back({{"max_failures", s.max_failures}, {"states", count(s.states)}, {"fraction", s.fraction}});
  return {{"steps", std::move(steps)},
          {"unbounded", {{"states", count(profile.unbounded.states)}, {"fraction", profile.unbounded.fraction}}},
          {"settled", profile.settled}};
}

nlohmann::ordered_json render_diagnostics(const Request& req, const std::vector<Finding>& findings) {
  const Names names(req);
  const Copies& copies = names.copies;
  std::map<std::pair<Finding::Code, std::size_t>, std::size_t> found;  // (code, element) -> copies with it
  for (const Finding& f : findings)
    if (f.node) ++found[{f.code, copies.element[*f.node]}];
  std::set<std::pair<Finding::Code, std::size_t>> said;  // those reported once for every copy
  nlohmann::ordered_json out = nlohmann::ordered_json::array();
  for (const Finding& f : findings) {
    nlohmann::ordered_json d;
    if (f.node) {
      const std::size_t element = copies.element[*f.node];
      const std::size_t n = copies.count[element];
      const bool every = n > 1 && found[{f.code, element}] == n;
      if (every && !said.insert({f.code, element}).second) continue;
      name_node(d, *f.node, req, names);
      if (every) d.erase("copy");
    } else {
      name_model_part(d, req, f);
    }
    d["code"] = std::string(to_string(f.code));
    d["reason"] = f.reason;
    out.push_back(std::move(d));
  }
  return out;
}

namespace {

// A leaf as a plan shows it: pointer, name, type, action or condition.
nlohmann::ordered_json leaf_object(NodeId id, const Request& req, const Names& names) {
  const Model& m = req.model;
  nlohmann::ordered_json n;
  name_node(n, id, req, names);
  const Node& node = m.nodes[id];
  n["type"] = std::string(to_string(node.type));
  if (node.type == NodeType::action)
    n["action"] = m.actions[node.action].name;
  else
    n["condition"] = render_literal(node.lit, m);
  return n;
}

// A plan: its states and its steps, a NoOp or the leaves executed there.
nlohmann::ordered_json plan_object(const PlanWitness& p, const Request& req, const Names& names) {
  nlohmann::ordered_json steps = nlohmann::ordered_json::array();
  for (const std::vector<NodeId>& step : p.steps) {
    if (step.empty()) {
      steps.push_back({{"noop", true}});
      continue;
    }
    nlohmann::ordered_json nodes = nlohmann::ordered_json::array();
    for (NodeId id : step) nodes.push_back(leaf_object(id, req, names));
    steps.push_back({{"nodes", std::move(nodes)}});
  }
  nlohmann::ordered_json states = nlohmann::ordered_json::array();
  for (Lit l : p.states) states.push_back(render_literal(l, req.model));
  return {{"states", std::move(states)}, {"plan", std::move(steps)}};
}

// How one top-level alternative fails from the counterexample.
nlohmann::ordered_json failure_object(const PlanFailure& f, const Request& req, const Names& names) {
  nlohmann::ordered_json out;
  name_node(out, f.alternative, req, names);
  if (!f.explained) {
    out["explained"] = false;  // its plans branch past what the search follows
  } else if (f.false_goal) {
    out["false_goal"] = render_literal(*f.false_goal, req.model);
  } else if (f.leaf) {
    nlohmann::ordered_json at = leaf_object(*f.leaf, req, names);
    at["step"] = f.step;
    at["false_literal"] = render_literal(*f.false_literal, req.model);
    out["fails_at"] = std::move(at);
  }
  return out;
}

// The witnesses of each cube, an array per cube, each witness as `render` gives it.
template <typename Witness, typename Render>
nlohmann::ordered_json per_cube(const std::vector<std::vector<Witness>>& lists, const Request& req, Render render) {
  const Names names(req);
  nlohmann::ordered_json out = nlohmann::ordered_json::array();
  for (const std::vector<Witness>& witnesses : lists) {
    nlohmann::ordered_json list = nlohmann::ordered_json::array();
    for (const Witness& w : witnesses) list.push_back(render(w, req, names));
    out.push_back(std::move(list));
  }
  return out;
}

}  // namespace

nlohmann::ordered_json render_plan_witnesses(const Request& req, const PlanWitnesses& w) {
  return per_cube(w.plans, req, plan_object);
}

nlohmann::ordered_json render_plan_check(const Request& req, const PlanCheck& check) {
  const Model& m = req.model;
  const Names names(req);
  nlohmann::ordered_json out = check_head(req, check.holds);
  if (check.holds) {
    out["plans"] = nlohmann::ordered_json::array();
    for (const PlanWitness& p : check.plans) out["plans"].push_back(plan_object(p, req, names));
    out["more_plans"] = check.more_plans;
    return out;
  }
  out["counterexample"] = state_object(check.counterexample, m);
  out["alternatives"] = nlohmann::ordered_json::array();
  out["why"] = nlohmann::ordered_json::array();
  for (const PlanFailure& f : check.alternatives) {
    out["alternatives"].push_back(failure_object(f, req, names));
    nlohmann::ordered_json why = {{"depth", 0}};
    name_node(why, f.alternative, req, names);
    why["text"] = plan_failure_text(f, req);
    out["why"].push_back(std::move(why));
  }
  add_fixes(out, check.fixes, check.fix_plans, "plan", m,
            [&](const PlanWitness& p) { return plan_object(p, req, names); });
  return out;
}

nlohmann::ordered_json render_standalone_check(const Request& req, nlohmann::ordered_json check,
                                               std::string_view method, std::optional<std::uint64_t> runs_ticked,
                                               double time_ms) {
  nlohmann::ordered_json out;
  out["check"] = std::move(check);
  add_assumption(req.model, out);
  out["conditions"] = req.model.conditions;
  out["semantics"] = std::string(to_string(req.options.semantics));
  out["stats"] = {{"method", std::string(method)}, {"time_ms", std::round(time_ms * 1000) / 1000}};
  if (runs_ticked) out["stats"]["runs_ticked"] = *runs_ticked;
  add_warnings(req, out);
  return out;
}

nlohmann::ordered_json render_witnesses(const Request& req, const Witnesses& w) {
  return per_cube(w.runs, req, run_object);
}

nlohmann::ordered_json render_fragile(const Request& req, const Requirements& fragile, const FailureSchedules& s) {
  nlohmann::ordered_json out = requirements_object(fragile, req.model);
  const Names names(req);
  nlohmann::ordered_json runs = nlohmann::ordered_json::array();
  for (const TracedRun& run : s.runs) runs.push_back(run_object(run, req, names));
  out["schedules"] = std::move(runs);
  out["schedules_left_out"] = s.cubes_left_out;
  return out;
}

namespace {

// What one step naming `node` costs at most beyond its node's pointer and name: the other
// fields, their keys and the indentation of their lines (steps sit at a fixed depth).
constexpr std::uint64_t kStepBytes = 224;

// By NodeId: the bytes of a step that names the node.
std::vector<std::uint64_t> step_bytes(const Request& req) {
  std::vector<std::uint64_t> out = node_pointer_lengths(req.model);
  for (NodeId id = 0; id < out.size(); ++id) {
    const Node& n = req.model.nodes[id];
    out[id] += kStepBytes + (id < req.node_names.size() ? req.node_names[id].size() : 0);
    if (n.type == NodeType::action) out[id] += req.model.actions[n.action].name.size();
  }
  return out;
}

std::uint64_t states_bytes(const Cube& states, const Model& m) {
  std::uint64_t total = 16;
  for (Lit l : states) total += m.conditions[l.cond].size() + 12;
  return total;
}

std::uint64_t run_bytes(const TracedRun& run, const Model& m, const std::vector<std::uint64_t>& step) {
  std::uint64_t total = states_bytes(run.states, m) + 64;
  for (const TickStep& s : run.trace) total += step[s.node];
  return total;
}

std::uint64_t plan_bytes(const PlanWitness& p, const Model& m, const std::vector<std::uint64_t>& step) {
  std::uint64_t total = states_bytes(p.states, m) + 64;
  for (const std::vector<NodeId>& at : p.steps) {
    total += 32;
    for (NodeId id : at) total += step[id];
  }
  return total;
}

}  // namespace

namespace {

// The sum of `cost` over `items`.
template <typename Items, typename Cost>
std::uint64_t total_of(const Items& items, Cost cost) {
  std::uint64_t total = 0;
  for (const auto& item : items) total += cost(item);
  return total;
}

}  // namespace

std::uint64_t reply_bytes(const Request& req, const Witnesses& w) {
  const std::vector<std::uint64_t> step = step_bytes(req);
  auto run = [&](const TracedRun& r) { return run_bytes(r, req.model, step); };
  return total_of(w.runs, [&](const std::vector<TracedRun>& runs) { return total_of(runs, run); });
}

std::uint64_t reply_bytes(const Request& req, const PlanWitnesses& w) {
  const std::vector<std::uint64_t> step = step_bytes(req);
  auto plan = [&](const PlanWitness& p) { return plan_bytes(p, req.model, step); };
  return total_of(w.plans, [&](const std::vector<PlanWitness>& plans) { return total_of(plans, plan); });
}

std::uint64_t reply_bytes(const Request& req, const StateCheck& c) {
  const std::vector<std::uint64_t> step = step_bytes(req);
  auto run = [&](const TracedRun& r) { return run_bytes(r, req.model, step); };
  return total_of(c.runs, run) + (c.failing_run ? run(*c.failing_run) : 0) + total_of(c.fix_runs, run);
}

std::uint64_t reply_bytes(const Request& req, const FailureSchedules& s) {
  const std::vector<std::uint64_t> step = step_bytes(req);
  return total_of(s.runs, [&](const TracedRun& r) { return 2 * run_bytes(r, req.model, step); });
}

std::uint64_t reply_bytes(const Request& req, const PlanCheck& c) {
  const std::vector<std::uint64_t> step = step_bytes(req);
  auto plan = [&](const PlanWitness& p) { return plan_bytes(p, req.model, step); };
  return total_of(c.plans, plan) + total_of(c.fix_plans, plan) +
         total_of(c.alternatives, [&](const PlanFailure& f) { return 2 * step[f.alternative]; });
}

Problem problem_for(const Result& res) {
  if (res.status == Status::timeout) return timeout(res.message);
  if (res.status == Status::unsatisfiable_assumption) return unsatisfiable_assumption(res.message, "/assume");
  return result_too_large(res.message);
}

namespace {

// One node of the drawn tree: what it is, where it is (pointer, XML line), what an action
// needs and does; without its children.
nlohmann::ordered_json drawn_node(NodeId id, const Request& req, const Names& names) {
  const Model& m = req.model;
  const Node& n = m.nodes[id];
  nlohmann::ordered_json j;
  name_node(j, id, req, names);
  j.update(node_fields(m, n));
  if (!req.node_subtrees.empty() && !req.node_subtrees[id].empty()) j["subtree"] = req.node_subtrees[id];
  if (n.type == NodeType::action) {
    const Action& a = m.actions[n.action];
    j["pre"] = literal_array(a.pre, m);
    j["post"] = literal_array(a.post, m);
    if (a.may_fail) j["may_fail"] = true;
    if (!a.post_fail.empty()) j["post_fail"] = literal_array(a.post_fail, m);
  }
  return j;
}

}  // namespace

nlohmann::ordered_json node_fields(const Model& m, const Node& n) {
  nlohmann::ordered_json j = {{"type", std::string(to_string(n.type))}};
  if (n.type == NodeType::action) j["action"] = m.actions[n.action].name;
  if (n.type == NodeType::condition) j["condition"] = render_literal(n.lit, m);
  if (n.type == NodeType::repeat || n.type == NodeType::retry) j["count"] = n.count;
  if (n.type == NodeType::recovery) j["number_of_retries"] = n.count;
  if (n.type == NodeType::round_robin) j["wrap_around"] = n.wrap_around;
  if (n.success_threshold) j["success_threshold"] = n.success_threshold;
  if (n.failure_threshold)
    j[n.type == NodeType::parallel_all ? "max_failures" : "failure_threshold"] = n.failure_threshold;
  return j;
}

nlohmann::ordered_json drawn_tree(const Request& req) {
  const Model& m = req.model;
  const Names names(req);
  // Without recursion (a tree may be as deep as the depth limit): children have larger ids
  // than their parent, so building from the last node up finds every child complete.
  std::vector<nlohmann::ordered_json> built(m.nodes.size());
  for (std::size_t i = m.nodes.size(); i-- > 0;) {
    const auto id = static_cast<NodeId>(i);
    built[i] = drawn_node(id, req, names);
    if (m.nodes[i].children.empty()) continue;
    nlohmann::ordered_json children = nlohmann::ordered_json::array();
    for (NodeId c : m.nodes[i].children) children.push_back(std::move(built[c]));
    built[i]["children"] = std::move(children);
  }
  return built.empty() ? nlohmann::ordered_json() : std::move(built[0]);
}

std::uint64_t validation_document_bytes(const Request& request) {
  const Model& m = request.model;
  std::uint64_t total = node_pointer_bytes(m) + 200;
  for (const std::string& c : m.conditions) total += c.size() + 8;
  for (const Action& a : m.actions) total += a.name.size() + 8;
  std::vector<std::uint64_t> depth(m.nodes.size(), 0);
  for (NodeId id = 0; id < m.nodes.size(); ++id) {
    const Node& n = m.nodes[id];
    for (NodeId c : n.children) depth[c] = depth[id] + 1;
    // the members' lines (pointer, type and one more, each literal of pre and post) at an
    // indent of 4 + 4 x depth, and the two braces
    std::uint64_t lines = 3, text = 24 + (id < request.node_names.size() ? request.node_names[id].size() : 0);
    if (id < request.node_subtrees.size() && !request.node_subtrees[id].empty())
      text += request.node_subtrees[id].size() + 16;  // its "subtree" line
    if (n.type == NodeType::action) {
      const Action& a = m.actions[n.action];
      lines += 2 + a.pre.size() + a.post.size();
      for (const std::vector<Lit>* lits : {&a.pre, &a.post})
        for (Lit l : *lits) text += m.conditions[l.cond].size() + 4;
    }
    total += lines * (4 + 4 * depth[id]) + 2 * (2 + 4 * depth[id]) + text;
  }
  return total;
}

nlohmann::ordered_json validation_document(const Request& request) {
  const Model& m = request.model;
  nlohmann::ordered_json out;
  out["valid"] = true;
  out["conditions"] = m.conditions;
  out["actions"] = nlohmann::ordered_json::array();
  for (const Action& a : m.actions) out["actions"].push_back(a.name);
  out["horizon"] = horizon_of(m, request.options.semantics);
  out["nodes"] = m.nodes.size();
  out["semantics"] = std::string(to_string(request.options.semantics));
  out["outcomes"] = std::string(to_string(request.options.outcomes));
  out["tree"] = drawn_tree(request);
  add_warnings(request, out);
  return out;
}

}  // namespace cbt::api
