// BehaviorTree.CPP v4's scripting language (src/script_parser.cpp), the part cbtreq maps
// exactly (docs/btcpp.md, "Scripts"): a blackboard key is a condition, true or false; an
// expression is keys, `true`, `false`, `!`, `&&`, `||`, `==`, `!=` and parentheses, with
// BehaviorTree.CPP's binding powers (`||` < `&&` < `==`/`!=` < `!`) and its chained
// comparisons (`a == b != c` is `a == b && b != c`); a script is statements separated by
// optional `;`, each an expression or an assignment `key := value` / `key = value`.
// Beyond truth values, integers (decimal, hex, negated) and the names of declared enums: a key
// compared with (==, !=) or assigned only integers is a finite domain, the values the tree
// names (numeric(), value_condition()). Anything else (reals, strings, arithmetic, ordering,
// the ternary, compound assignments) is an error naming what and where, never a guess.
#pragma once

#include <cstddef>
#include <cstdint>
#include <functional>
#include <map>
#include <optional>
#include <set>
#include <string>
#include <string_view>
#include <vector>

#include "core/model/model.hpp"

namespace cbt::api::script {

// A Boolean expression. Its depth is at most kMaxDepth, so walking it recursively is safe.
struct Term {
  enum class Op { key, constant, integer, negation, conjunction, disjunction, equal };
  Op op = Op::constant;
  std::string key;          // Op::key: as written (`@door` names the root blackboard's `door`)
  bool value = true;        // Op::constant
  std::int64_t number = 0;  // Op::integer (key: the enum's name when it is written as one)
  std::vector<Term> args;   // one for negation, two or more for the others
};

// The enums a document declares (BehaviorTree.CPP's registerScriptingEnums(), which XML cannot
// say): name -> value, and the first name of each value.
struct Enums {
  std::map<std::string, std::int64_t> value;
  std::map<std::int64_t, std::string> name;
};

inline constexpr std::size_t kMaxDepth = 64;  // nesting of a script's expression

struct Assignment {
  std::string key;
  bool value = true;                   // a truth value, or
  std::optional<std::int64_t> number;  // an integer, or
  std::optional<Term> expression;      // the value of a Boolean expression (`a := b && !c`)
  bool named = false;                  // the integer written as an enum's name
  std::size_t offset = 0;              // of the key in the code
};

// What is wrong, at a byte of the code.
struct Error {
  std::size_t offset = 0;
  std::string message;
};

// A condition's script (ScriptCondition's code, Precondition's if, _failureIf, _successIf,
// _skipIf, _while): statements without assignments, whose value is the last one's.
struct Condition {
  Term term;
  std::optional<Error> error;
};
Condition parse_condition(std::string_view code, const Enums& enums);

// An action's script (Script's code, _onSuccess, _onFailure, _post): its assignments in order,
// each of a constant or of a Boolean expression (a statement that assigns nothing changes
// nothing, but must be in the language too).
struct Effects {
  std::vector<Assignment> assignments;
  std::optional<Error> error;
};
Effects parse_effects(std::string_view code, const Enums& enums);

// The finite domains: for each key compared with an integer or assigned one, the values the
// tree names for it. The states give such a key exactly one of them (an assumption the
// answer carries), each value a condition of its own.
struct Domain {
  std::set<std::int64_t> values;
  bool named = false;  // the key meets an enum's name: its conditions take the names
};
using Domains = std::map<std::string, Domain>;
inline constexpr std::size_t kMaxValues = 64;  // of one key's domain
void add_values(const Term& t, Domains& d);
// The condition that a key of `d` holds a value: `color_is_BLUE` (a key that meets an enum's
// name), `A_is_1`, `A_is_m1`.
std::string value_condition(const std::string& key, std::int64_t v, const Domains& d, const Enums& enums);
// The term with numbers written as conditions: key == v as value_condition(), key == other as
// the disjunction over their common values, v == w as a constant; an error when a number meets
// a truth value (a numeric key or an integer used as a condition, compared with one).
std::optional<std::string> numeric(Term& t, const Domains& d, const Enums& enums);

// Terms made of others: !t, the conjunction and disjunction of one or more (the one itself),
// and a == b as (a && b) || (!a && !b) (a == true as a, a == false as !a).
Term negation(Term t);
Term conjunction(std::vector<Term> ts);
Term disjunction(std::vector<Term> ts);
Term expanded_equality(const Term& equal);

// A Boolean port value as BehaviorTree.CPP's convertFromString<bool> reads it (true, True,
// TRUE, 1).
bool truth(std::string_view text);

// How a parent takes a child's SKIPPED, BehaviorTree.CPP's status of a node that a
// pre-condition skipped (it changed nothing): Sequence and ReactiveSequence pass over it as
// over a success, Fallback, ReactiveFallback and the root (whose SKIPPED is no success) as over
// a failure; the others in ways cbtreq does not model (SequenceWithMemory does not pause after
// it, the decorators return it, a parent of skipped children only is skipped itself).
enum class Skip { as_success, as_failure, unmodelled };
struct Under {
  Skip skip = Skip::as_failure;
  // The parent may tick the child again without resetting it (PipelineSequence each child,
  // WhileDoElse its condition, an IfThenElse of two children its condition once it failed),
  // and BehaviorTree.CPP then skips the child's pre-conditions.
  bool reticked = false;
};
Under under(NodeType parent, long long index, std::size_t children);
inline constexpr Under kDecorated{Skip::unmodelled, false};  // under a decorator or a script's wrapper

// Calls `f` on every key of a term, which it may rename.
void for_each_key(Term& t, const std::function<void(std::string& key)>& f);

}  // namespace cbt::api::script
