// cbtreq_gen: prints a generated CBT as a request document, for load tests and experiments.
//   cbtreq_gen random NODES CONDITIONS SEED | chain K | answers K | wide NODES CONDITIONS | deep DEPTH CONDITIONS | overwrites K M
#include <iostream>
#include <string>

#include <nlohmann/json.hpp>

#include "bench/generators.hpp"

namespace {

using cbt::Model;
using nlohmann::ordered_json;

std::string literal(const Model& m, cbt::Lit l) { return (l.positive ? "" : "!") + m.conditions[l.cond]; }

ordered_json literals(const Model& m, const std::vector<cbt::Lit>& ls) {
  ordered_json a = ordered_json::array();
  for (cbt::Lit l : ls) a.push_back(literal(m, l));
  return a;
}

// The tree without recursion: nodes are built children first (children have larger ids).
ordered_json to_document(const Model& m) {
  ordered_json doc;
  doc["conditions"] = m.conditions;
  doc["actions"] = ordered_json::object();
  for (const cbt::Action& a : m.actions)
    doc["actions"][a.name] = {{"pre", literals(m, a.pre)}, {"post", literals(m, a.post)}};
  std::vector<ordered_json> node(m.nodes.size());
  static const char* kinds[] = {"action", "condition", "sequence", "fallback", "parallel"};
  for (std::size_t i = m.nodes.size(); i-- > 0;) {
    const cbt::Node& n = m.nodes[i];
    ordered_json j = {{"type", kinds[static_cast<int>(n.type)]}};
    if (n.type == cbt::NodeType::action)
      j["action"] = m.actions[n.action].name;
    else if (n.type == cbt::NodeType::condition)
      j["condition"] = literal(m, n.lit);
    else {
      j["children"] = ordered_json::array();
      for (cbt::NodeId c : n.children) j["children"].push_back(std::move(node[c]));
    }
    node[i] = std::move(j);
  }
  doc["tree"] = std::move(node[0]);
  if (!m.goal.empty()) doc["goal"] = literals(m, m.goal);
  return doc;
}

}  // namespace

int main(int argc, char** argv) {
  std::string family = argc > 1 ? argv[1] : "";
  auto arg = [&](int i, std::size_t dflt) { return argc > i ? std::stoul(argv[i]) : dflt; };
  Model m;
  if (family == "random") {
    cbt::bench::RandomParams p;
    p.nodes = arg(2, 300);
    p.conditions = arg(3, 16);
    p.actions = std::max<std::size_t>(4, p.nodes / 4);
    p.max_children = 4;
    p.parallel_share = 0.5;
    p.maybe_goal = false;
    m = cbt::bench::random_tree(static_cast<std::uint32_t>(arg(4, 1)), p);
  } else if (family == "chain") {
    m = cbt::bench::fallback_chain(arg(2, 8));
  } else if (family == "answers") {
    m = cbt::bench::large_answer(arg(2, 2000));
  } else if (family == "wide") {
    m = cbt::bench::wide_tree(arg(2, 1000), arg(3, 64), 1);
  } else if (family == "overwrites") {
    m = cbt::bench::overwritten_writes(arg(2, 13), arg(3, 17));
  } else if (family == "deep") {
    m = cbt::bench::deep_tree(arg(2, 100), arg(3, 64));
  } else {
    std::cerr << "usage: cbtreq_gen random NODES CONDITIONS SEED | chain K | answers K | wide NODES CONDITIONS | deep "
                 "DEPTH CONDITIONS | overwrites K M\n";
    return 2;
  }
  std::cout << to_document(m).dump() << "\n";
}
