// SMT-LIB2 output of the paper form and of the execution circuit. Every variable is declared with a quoted symbol
// (c:Name@t for a condition, a:Name@t for an action; dummy actions are named (check c),
// (check !c) and (noop), which no user name can spell), and every assertion is named after
// its family so that a solver's unsat core points back at the formula it came from.
#include <sstream>

#include "core/encode/encoding.hpp"
#include "core/encode/execution.hpp"

namespace cbt {

namespace {

// Writing stops as soon as the script is too large or too late, checked every few lines so
// that neither a huge reply nor a long print goes unnoticed.
void check_progress(std::ostringstream& out, const Deadline& deadline, std::size_t max_bytes, std::size_t& lines,
                    bool now = false) {
  if (++lines % 256 != 0 && !now) return;
  deadline.throw_if_expired();
  const auto written = static_cast<std::size_t>(out.tellp());
  if (written > max_bytes)
    throw TooLargeError("the SMT-LIB2 script would be larger than " + std::to_string(max_bytes) + " bytes (" +
                        std::to_string(written) + " bytes written before stopping)");
}

// The script: a header of comment lines, the declarations, every family's named assertions.
std::string write_script(z3::context& ctx, const std::string& header, const std::vector<z3::expr>& declared,
                         const std::deque<Family>& families, const Deadline& deadline, std::size_t max_bytes) {
  Z3_set_ast_print_mode(ctx, Z3_PRINT_SMTLIB2_COMPLIANT);
  std::ostringstream out;
  out << header << "(set-option :produce-unsat-cores true)\n(set-logic QF_UF)\n";
  std::size_t lines = 0;
  for (const z3::expr& v : declared) {
    out << "(declare-const " << v << " Bool)\n";
    check_progress(out, deadline, max_bytes, lines);
  }
  for (const Family& f : families) {
    out << "; " << f.name << ": " << f.description << "\n";
    for (unsigned k = 0; k < f.terms.size(); ++k) {
      std::string label = f.name + ":" + (k < f.labels.size() ? f.labels[k] : std::to_string(k));
      out << "(assert (! " << f.terms[k] << " :named |" << label << "|))\n";
      check_progress(out, deadline, max_bytes, lines);
    }
  }
  out << "(check-sat)\n";
  check_progress(out, deadline, max_bytes, lines, true);
  return out.str();
}

}  // namespace

std::string to_smtlib(const Encoding& e, const Deadline& deadline, std::size_t max_bytes) {
  std::ostringstream header;
  header << "; cbtreq encoding of a conditioned behavior tree (paper form)\n"
         << "; horizon N = " << e.horizon() << "; conditions at steps 0.." << e.horizon() << ", actions at steps 0.."
         << (e.horizon() == 0 ? 0 : e.horizon() - 1) << "\n"
         << "; initial requirements R = exists (every variable but the c:*@0) . (all assertions)\n";
  return write_script(e.ctx(), header.str(), e.declared(), e.families(), deadline, max_bytes);
}

std::string to_smtlib(const ExecutionEncoding& e, const Deadline& deadline, std::size_t max_bytes) {
  z3::context& ctx = e.initial.ctx();
  std::vector<z3::expr> declared;
  for (const z3::expr_vector* v : {&e.initial, &e.defined})
    for (unsigned k = 0; k < v->size(); ++k) declared.push_back((*v)[static_cast<int>(k)]);
  std::deque<Family> families;
  families.push_back({"definitions", "each d<i> is the value of one intermediate term of the tick", {}, e.definitions});
  z3::expr_vector target(ctx);
  target.push_back(e.target);
  families.push_back({"target", "the root's tick returns Success and the goal holds in the final state", {}, target});
  const std::string header =
      "; cbtreq encoding of a conditioned behavior tree (execution semantics: one tick, as a circuit)\n"
      "; c:*@0 are the initial conditions; every d<i> is defined by one equality, so each initial state\n"
      "; has exactly one model of the definitions\n"
      "; initial requirements R_exec = exists (every d<i>) . (all assertions)\n";
  return write_script(ctx, header, declared, families, deadline, max_bytes);
}

}  // namespace cbt
