#include "api/response.hpp"

#include <cmath>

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

}  // namespace

std::string render_literal(Lit l, const Model& m) { return (l.positive ? "" : "!") + m.conditions[l.cond]; }

std::string render_formula(const Formula& f, const Model& m) {
  std::string out;
  render(f, m, false, out);
  return out;
}

nlohmann::ordered_json render_requirements(const Request& req, const Result& res) {
  const Model& m = req.model;
  nlohmann::ordered_json dnf = nlohmann::ordered_json::array();
  for (const Cube& cube : res.requirements.dnf) {
    nlohmann::ordered_json c = nlohmann::ordered_json::array();
    for (Lit l : cube) c.push_back(render_literal(l, m));
    dnf.push_back(std::move(c));
  }
  nlohmann::ordered_json out;
  out["requirements"] = {{"formula", render_formula(res.requirements.formula, m)},
                         {"dnf", std::move(dnf)},
                         {"satisfiable", res.requirements.satisfiable},
                         {"valid", res.requirements.valid}};
  out["conditions"] = m.conditions;
  out["horizon"] = res.horizon;
  out["engine"] = std::string(to_string(req.options.engine));
  out["semantics"] = std::string(to_string(req.options.semantics));
  out["stats"] = {{"method", std::string(to_string(res.stats.path))},
                  {"time_ms", std::round(res.stats.time_ms * 1000) / 1000},
                  {"solver_checks", res.stats.solver_checks},
                  {"cover_checks", res.stats.cover_checks},
                  {"cubes_before_minimization", res.stats.cubes_found},
                  {"cubes_after_minimization", res.stats.cubes_final},
                  {"encoding_variables", res.stats.encoding_variables},
                  {"encoding_assertions", res.stats.encoding_assertions},
                  {"summary_pairs", res.stats.summary_pairs}};
  return out;
}

Problem problem_for(const Result& res) {
  if (res.status == Status::timeout) return timeout(res.message);
  return result_too_large(res.message);
}

nlohmann::ordered_json validation_document(const Request& request) {
  const Model& m = request.model;
  nlohmann::ordered_json out;
  out["valid"] = true;
  out["conditions"] = m.conditions;
  out["actions"] = nlohmann::ordered_json::array();
  for (const Action& a : m.actions) out["actions"].push_back(a.name);
  out["horizon"] = node_lengths(m)[0];
  out["nodes"] = m.nodes.size();
  return out;
}

}  // namespace cbt::api
