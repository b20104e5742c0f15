// cbtreq_gen: prints a generated CBT as a request document, for load tests and experiments.
//   cbtreq_gen random NODES CONDITIONS SEED [MAY_FAIL_PERCENT] | chain K | answers K | wide NODES CONDITIONS | deep
//   DEPTH CONDITIONS
//              | overwrites K M [actions|parallels|partial [action|sequence|fallback|parallel]]
#include <iostream>
#include <string>

#include "api/document_writer.hpp"
#include "bench/generators.hpp"

using cbt::Model;

int main(int argc, char** argv) {
  std::string family = argc > 1 ? argv[1] : "";
  auto arg = [&](int i, std::size_t dflt) { return argc > i ? std::stoul(argv[i]) : dflt; };
  Model m;
  if (family == "random") {
    cbt::bench::RandomParams p = cbt::bench::load_params(arg(2, 300), arg(3, 16));
    p.may_fail_share = static_cast<double>(arg(5, 0)) / 100;  // drawn after the tree: R nominal is the same
    m = cbt::bench::random_tree(static_cast<std::uint32_t>(arg(4, 1)), p);
  } else if (family == "chain") {
    m = cbt::bench::fallback_chain(arg(2, 8));
  } else if (family == "answers") {
    m = cbt::bench::large_answer(arg(2, 2000));
  } else if (family == "wide") {
    m = cbt::bench::wide_tree(arg(2, 1000), arg(3, 64), 1);
  } else if (family == "overwrites") {
    const std::string writers = argc > 4 ? argv[4] : "actions", over = argc > 5 ? argv[5] : "action";
    using cbt::bench::Overwriter, cbt::bench::Writers;
    m = cbt::bench::overwritten_writes(arg(2, 13), arg(3, 17),
                                       writers == "parallels" ? Writers::parallels
                                       : writers == "partial" ? Writers::partial_runs
                                                              : Writers::actions,
                                       over == "sequence"   ? Overwriter::sequence
                                       : over == "fallback" ? Overwriter::fallback
                                       : over == "parallel" ? Overwriter::parallel
                                                            : Overwriter::action);
  } else if (family == "deep") {
    m = cbt::bench::deep_tree(arg(2, 100), arg(3, 64));
  } else {
    std::cerr << "usage: cbtreq_gen random NODES CONDITIONS SEED [MAY_FAIL_PERCENT] | chain K | answers K | wide NODES "
                 "CONDITIONS | deep "
                 "DEPTH CONDITIONS | overwrites K M [actions|parallels|partial [action|sequence|fallback|parallel]]\n";
    return 2;
  }
  std::cout << cbt::api::to_document(m).dump() << "\n";
}
