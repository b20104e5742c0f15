// SMT-LIB2 output of the paper form. Every variable is declared with a quoted symbol
// (c:Name@t for a condition, a:Name@t for an action; dummy actions are named (check c),
// (check !c) and (noop), which no user name can spell), and every assertion is named after
// its family so that a solver's unsat core points back at the formula it came from.
#include <sstream>

#include "core/encode.hpp"

namespace cbt {

std::string to_smtlib(const Encoding& e) {
  Z3_set_ast_print_mode(e.ctx(), Z3_PRINT_SMTLIB2_COMPLIANT);
  std::ostringstream out;
  out << "; cbtreq encoding of a conditioned behavior tree (paper form)\n"
      << "; horizon N = " << e.horizon() << "; conditions at steps 0.." << e.horizon()
      << ", actions at steps 0.." << (e.horizon() == 0 ? 0 : e.horizon() - 1) << "\n"
      << "; initial requirements R = exists (every variable but the c:*@0) . (all assertions)\n"
      << "(set-option :produce-unsat-cores true)\n(set-logic QF_UF)\n";
  for (const z3::expr& v : e.declared()) out << "(declare-const " << v << " Bool)\n";
  for (const Family& f : e.families()) {
    out << "; " << f.name << ": " << f.description << "\n";
    for (unsigned k = 0; k < f.terms.size(); ++k) {
      std::string label = f.name + ":" + (k < f.labels.size() ? f.labels[k] : std::to_string(k));
      out << "(assert (! " << f.terms[k] << " :named |" << label << "|))\n";
    }
  }
  out << "(check-sat)\n";
  return out.str();
}

}  // namespace cbt
