// SMT-LIB2 output of the paper form. Every variable is declared with a quoted symbol
// (c:Name@t for a condition, a:Name@t for an action; dummy actions are named (check c),
// (check !c) and (noop), which no user name can spell), and every assertion is named after
// its family so that a solver's unsat core points back at the formula it came from.
#include <sstream>

#include "core/encode.hpp"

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

}  // namespace

std::string to_smtlib(const Encoding& e, const Deadline& deadline, std::size_t max_bytes) {
  Z3_set_ast_print_mode(e.ctx(), Z3_PRINT_SMTLIB2_COMPLIANT);
  std::ostringstream out;
  out << "; cbtreq encoding of a conditioned behavior tree (paper form)\n"
      << "; horizon N = " << e.horizon() << "; conditions at steps 0.." << e.horizon() << ", actions at steps 0.."
      << (e.horizon() == 0 ? 0 : e.horizon() - 1) << "\n"
      << "; initial requirements R = exists (every variable but the c:*@0) . (all assertions)\n"
      << "(set-option :produce-unsat-cores true)\n(set-logic QF_UF)\n";
  std::size_t lines = 0;
  for (const z3::expr& v : e.declared()) {
    out << "(declare-const " << v << " Bool)\n";
    check_progress(out, deadline, max_bytes, lines);
  }
  for (const Family& f : e.families()) {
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

}  // namespace cbt
