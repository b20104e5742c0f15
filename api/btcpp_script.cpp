#include "api/btcpp_script.hpp"

#include <cctype>
#include <charconv>
#include <climits>
#include <cstdint>
#include <utility>

namespace cbt::api::script {

namespace {

struct Token {
  enum class Kind { identifier, boolean, number, string, op, semicolon, left, right, end, bad };
  Kind kind = Kind::end;
  std::string_view text;
  std::size_t offset = 0;
};

bool ident_start(char c) { return std::isalpha(static_cast<unsigned char>(c)) || c == '_' || c == '@'; }
bool ident_char(char c) { return std::isalnum(static_cast<unsigned char>(c)) || c == '_'; }

// The operators of BehaviorTree.CPP's tokenizer, two characters before one.
constexpr std::string_view kOperators[] = {"..", "&&", "||", "==", "!=", "<=", ">=", ":=", "+=", "-=", "*=", "/=", "+",
                                           "-",  "*",  "/",  "&",  "|",  "^",  "~",  "!",  "<",  ">",  "=",  "?",  ":"};

// The number, key, true or false that starts at byte i.
Token word_at(std::string_view code, std::size_t i) {
  const bool number = std::isdigit(static_cast<unsigned char>(code[i]));
  std::size_t to = i + 1;
  while (to < code.size() && (ident_char(code[to]) || (number && code[to] == '.'))) ++to;
  const std::string_view word = code.substr(i, to - i);
  if (number) return {Token::Kind::number, word, i};
  return {word == "true" || word == "false" ? Token::Kind::boolean : Token::Kind::identifier, word, i};
}

// The token that starts at byte i (not a space) of the code.
Token token_at(std::string_view code, std::size_t i) {
  const char c = code[i];
  auto until = [&](Token::Kind k, std::size_t to) { return Token{k, code.substr(i, to - i), i}; };
  if (c == '\'') {
    const std::size_t close = code.find('\'', i + 1);
    return close == std::string_view::npos ? until(Token::Kind::bad, code.size())
                                           : until(Token::Kind::string, close + 1);
  }
  if (std::isdigit(static_cast<unsigned char>(c)) || ident_start(c)) return word_at(code, i);
  if (c == ';' || c == '(' || c == ')')
    return until(c == ';' ? Token::Kind::semicolon : c == '(' ? Token::Kind::left : Token::Kind::right, i + 1);
  for (std::string_view op : kOperators)
    if (code.substr(i, op.size()) == op) return until(Token::Kind::op, i + op.size());
  return until(Token::Kind::bad, i + 1);
}

std::vector<Token> tokens_of(std::string_view code) {
  std::vector<Token> out;
  for (std::size_t i = 0; i < code.size();) {
    if (code[i] == ' ' || code[i] == '\t' || code[i] == '\n' || code[i] == '\r') {
      ++i;
      continue;
    }
    out.push_back(token_at(code, i));
    i += out.back().text.size();
  }
  out.push_back({Token::Kind::end, {}, code.size()});
  return out;
}

// BehaviorTree.CPP's binding powers (ScriptParser::leftBP).
constexpr int kAssignmentBP = 2;
constexpr int kComparisonBP = 10;
constexpr int kPrefixBP = 20;

int left_bp(const Token& t) {
  if (t.kind != Token::Kind::op) return -1;
  static constexpr std::pair<std::string_view, int> kPowers[] = {{":=", kAssignmentBP},
                                                                 {"=", kAssignmentBP},
                                                                 {"+=", kAssignmentBP},
                                                                 {"-=", kAssignmentBP},
                                                                 {"*=", kAssignmentBP},
                                                                 {"/=", kAssignmentBP},
                                                                 {"?", 4},
                                                                 {"||", 6},
                                                                 {"&&", 8},
                                                                 {"==", kComparisonBP},
                                                                 {"!=", kComparisonBP},
                                                                 {"<", kComparisonBP},
                                                                 {">", kComparisonBP},
                                                                 {"<=", kComparisonBP},
                                                                 {">=", kComparisonBP},
                                                                 {"|", 12},
                                                                 {"^", 12},
                                                                 {"&", 14},
                                                                 {"+", 16},
                                                                 {"-", 16},
                                                                 {"..", 16},
                                                                 {"*", 18},
                                                                 {"/", 18}};
  for (const auto& [op, bp] : kPowers)
    if (t.text == op) return bp;
  return -1;
}

// Why an operator is outside the language, in words.
std::string unmodelled(std::string_view op) {
  const std::string quoted = "`" + std::string(op) + "`";
  if (op == "<" || op == ">" || op == "<=" || op == ">=") return quoted + " compares by order";
  if (op == "?" || op == ":") return quoted + " is the ternary operator";
  if (op == "|" || op == "&" || op == "^" || op == "~") return quoted + " is a bitwise operator";
  if (op == "+=" || op == "-=" || op == "*=" || op == "/=") return quoted + " is a compound assignment";
  return quoted + " is arithmetic";
}

constexpr const char* kWhy =
    ", which cbtreq does not model (a key is true or false, or one of the integers the tree names)";

struct Failed {
  Error error;
};

Term made(Term::Op op, std::vector<Term> args) {
  Term t;
  t.op = op;
  t.args = std::move(args);
  return t;
}

class Parser {
 public:
  Parser(std::string_view code, const Enums& enums) : tokens_(tokens_of(code)), enums_(enums) {}

  // The statements: each a term, or an assignment (`assigned` set, the term its value).
  struct Statement {
    Term term;
    std::optional<Assignment> assigned;
  };
  std::vector<Statement> statements() {
    std::vector<Statement> out;
    while (peek().kind != Token::Kind::end) {
      out.push_back(statement());
      while (peek().kind == Token::Kind::semicolon) advance();
    }
    if (out.empty()) fail(peek(), "the script is empty");
    return out;
  }

  [[noreturn]] static void fail(const Token& at, std::string message) { throw Failed{{at.offset, std::move(message)}}; }

 private:
  const Token& peek() const { return tokens_[at_]; }
  const Token& advance() {
    const Token& t = tokens_[at_];
    if (t.kind != Token::Kind::end) ++at_;
    return t;
  }
  static bool assignment(const Token& t) { return left_bp(t) == kAssignmentBP; }

  Statement statement() {
    const Token& first = peek();
    Statement s{expression(kAssignmentBP + 1, 0), std::nullopt};
    if (!assignment(peek())) return s;
    const Token& op = advance();
    if (op.text != ":=" && op.text != "=") fail(op, unmodelled(op.text) + kWhy);
    if (s.term.op != Term::Op::key) fail(op, "the left of `" + std::string(op.text) + "` must be a key");
    Term rhs = expression(kAssignmentBP + 1, 0);
    if (assignment(peek())) fail(peek(), "a chain of assignments");
    s.assigned = Assignment{s.term.key, rhs.value, std::nullopt, std::nullopt, false, first.offset};
    if (rhs.op == Term::Op::integer) {
      s.assigned->number = rhs.number;
      s.assigned->named = !rhs.key.empty();
    } else if (rhs.op != Term::Op::constant) {
      s.assigned->expression = rhs;
    }
    s.term = std::move(rhs);
    return s;
  }

  // BehaviorTree.CPP's Pratt loop (ScriptParser::parseExpr), stopping at what the language lacks.
  Term expression(int min_bp, std::size_t depth) {
    if (depth >= kMaxDepth) fail(peek(), "the expression is nested more than " + std::to_string(kMaxDepth) + " deep");
    Term left = prefix(depth);
    for (;;) {
      const Token& t = peek();
      const int bp = left_bp(t);
      if (bp < 0 || bp < min_bp || assignment(t)) return left;
      if (t.text == "&&" || t.text == "||") {
        advance();
        Term right = expression(bp + 1, depth + 1);
        left =
            folded(t.text == "&&" ? Term::Op::conjunction : Term::Op::disjunction, std::move(left), std::move(right));
      } else if (t.text == "==" || t.text == "!=") {
        left = comparisons(std::move(left), depth);
      } else {
        fail(t, unmodelled(t.text) + kWhy);
      }
    }
  }

  // `a == b != c`: a == b && b != c, as ExprComparison evaluates a chain.
  Term comparisons(Term first, std::size_t depth) {
    std::vector<Term> pairs;
    Term left = std::move(first);
    while (peek().text == "==" || peek().text == "!=") {
      const Token& op = peek();
      if (op.kind != Token::Kind::op) break;
      advance();
      if (op.text != "==" && op.text != "!=") fail(op, unmodelled(op.text) + kWhy);
      Term right = expression(kComparisonBP + 1, depth + 1);
      Term equal = made(Term::Op::equal, {left, right});
      pairs.push_back(op.text == "==" ? std::move(equal) : made(Term::Op::negation, {std::move(equal)}));
      left = std::move(right);
    }
    if (peek().kind == Token::Kind::op && left_bp(peek()) == kComparisonBP)
      fail(peek(), unmodelled(peek().text) + kWhy);
    return pairs.size() == 1 ? std::move(pairs[0]) : made(Term::Op::conjunction, std::move(pairs));
  }

  // `a && b && c` as one conjunction of three.
  static Term folded(Term::Op op, Term left, Term right) {
    if (left.op != op) left = made(op, {std::move(left)});
    if (right.op == op)
      for (Term& t : right.args) left.args.push_back(std::move(t));
    else
      left.args.push_back(std::move(right));
    return left;
  }

  Term prefix(std::size_t depth) {
    const Token& t = advance();
    switch (t.kind) {
      case Token::Kind::identifier: {
        Term k;
        k.op = Term::Op::key;
        k.key = std::string(t.text);
        if (k.key == "@") fail(t, "`@` names no key");
        if (const auto e = enums_.value.find(k.key); e != enums_.value.end()) {
          Term v = integer(e->second);
          v.key = k.key;
          return v;
        }
        return k;
      }
      case Token::Kind::boolean: {
        Term c;
        c.value = t.text == "true";
        return c;
      }
      case Token::Kind::left: {
        Term inner = expression(0, depth + 1);
        if (assignment(peek())) fail(peek(), "an assignment inside an expression");
        if (peek().kind != Token::Kind::right) fail(peek(), "expected `)`");
        advance();
        return inner;
      }
      case Token::Kind::op:
        if (t.text == "!" || t.text == "-") return signed_operand(t, depth);
        fail(t, unmodelled(t.text) + kWhy);
      case Token::Kind::number: return integer(number(t));
      case Token::Kind::string: fail(t, "the string " + std::string(t.text) + kWhy);
      case Token::Kind::bad:
        fail(t, "`" + std::string(t.text.substr(0, 1)) + "` is no part of BehaviorTree.CPP's scripts");
      default:
        fail(t, t.kind == Token::Kind::end ? "the script ends where an operand is expected"
                                           : "`" + std::string(t.text) + "` where an operand is expected");
    }
  }

  // `!x` (of a constant, a constant: `x := !true`) and `-v` of an integer.
  Term signed_operand(const Token& t, std::size_t depth) {
    const Token& at = peek();
    Term operand = expression(kPrefixBP, depth + 1);
    if (t.text == "-") {
      if (operand.op != Term::Op::integer || operand.number == INT64_MIN)
        fail(at, "`-` is arithmetic" + std::string(kWhy));
      operand.number = -operand.number;
      return operand;
    }
    if (operand.op == Term::Op::integer) fail(t, "`!` of a number" + std::string(kWhy));
    if (operand.op != Term::Op::constant) return made(Term::Op::negation, {std::move(operand)});
    operand.value = !operand.value;
    return operand;
  }

  static Term integer(std::int64_t v) {
    Term t;
    t.op = Term::Op::integer;
    t.number = v;
    return t;
  }

  // An integer token's value (decimal or 0x hex, as BehaviorTree.CPP reads it); a real is refused.
  static std::int64_t number(const Token& t) {
    const bool hex = t.text.size() > 2 && t.text[0] == '0' && (t.text[1] == 'x' || t.text[1] == 'X');
    const std::string_view digits = hex ? t.text.substr(2) : t.text;
    std::int64_t v = 0;
    const auto [end, ec] = std::from_chars(digits.data(), digits.data() + digits.size(), v, hex ? 16 : 10);
    if (ec == std::errc::result_out_of_range) fail(t, "the number " + std::string(t.text) + " is out of range");
    if (ec != std::errc() || end != digits.data() + digits.size())
      fail(t, "the number " + std::string(t.text) + " (not an integer)" + kWhy);
    return v;
  }

  std::vector<Token> tokens_;
  std::size_t at_ = 0;
  const Enums& enums_;
};

}  // namespace

Condition parse_condition(std::string_view code, const Enums& enums) {
  Condition out;
  try {
    Parser p(code, enums);
    std::vector<Parser::Statement> statements = p.statements();
    for (const Parser::Statement& s : statements)
      if (s.assigned)
        return {{},
                Error{s.assigned->offset, "`" + s.assigned->key +
                                              "` is assigned in a condition, which must change nothing (use a "
                                              "Script or _onSuccess for that)"}};
    out.term = std::move(statements.back().term);
  } catch (const Failed& f) {
    out.error = f.error;
  }
  return out;
}

Effects parse_effects(std::string_view code, const Enums& enums) {
  Effects out;
  try {
    Parser p(code, enums);
    for (Parser::Statement& s : p.statements())
      if (s.assigned) out.assignments.push_back(std::move(*s.assigned));
  } catch (const Failed& f) {
    out.error = f.error;
  }
  return out;
}

Term negation(Term t) { return made(Term::Op::negation, {std::move(t)}); }

Term conjunction(std::vector<Term> ts) {
  return ts.size() == 1 ? std::move(ts[0]) : made(Term::Op::conjunction, std::move(ts));
}

Term disjunction(std::vector<Term> ts) {
  return ts.size() == 1 ? std::move(ts[0]) : made(Term::Op::disjunction, std::move(ts));
}

Term expanded_equality(const Term& equal) {
  const Term& a = equal.args[0];
  const Term& b = equal.args[1];
  if (b.op == Term::Op::constant) return b.value ? a : negation(a);
  if (a.op == Term::Op::constant) return a.value ? b : negation(b);
  return disjunction({conjunction({a, b}), conjunction({negation(a), negation(b)})});
}

bool truth(std::string_view text) { return text == "true" || text == "True" || text == "TRUE" || text == "1"; }

void add_values(const Term& t, Domains& d) {
  if (t.op == Term::Op::equal)
    for (int side = 0; side < 2; ++side)
      if (t.args[side].op == Term::Op::key && t.args[1 - side].op == Term::Op::integer) {
        Domain& domain = d[t.args[side].key];
        domain.values.insert(t.args[1 - side].number);
        domain.named = domain.named || !t.args[1 - side].key.empty();
      }
  for (const Term& a : t.args) add_values(a, d);
}

std::string value_condition(const std::string& key, std::int64_t v, const Domains& d, const Enums& enums) {
  const auto domain = d.find(key);
  if (const auto name = enums.name.find(v); name != enums.name.end() && domain != d.end() && domain->second.named)
    return key + "_is_" + name->second;
  return key + "_is_" + (v < 0 ? "m" + std::to_string(-static_cast<std::uint64_t>(v)) : std::to_string(v));
}

namespace {

Term key_term(std::string name) {
  Term t;
  t.op = Term::Op::key;
  t.key = std::move(name);
  return t;
}

// Whether a side of a comparison is a number: an integer, or a key of a domain.
bool number_side(const Term& t, const Domains& d) {
  return t.op == Term::Op::integer || (t.op == Term::Op::key && d.count(t.key));
}

// a == b of two numbers, as a term over the value conditions.
Term numbers_equal(const Term& a, const Term& b, const Domains& d, const Enums& enums) {
  if (a.op == Term::Op::integer && b.op == Term::Op::integer) {
    Term c;
    c.value = a.number == b.number;
    return c;
  }
  if (b.op == Term::Op::integer) return key_term(value_condition(a.key, b.number, d, enums));
  if (a.op == Term::Op::integer) return key_term(value_condition(b.key, a.number, d, enums));
  std::vector<Term> common;
  for (std::int64_t v : d.at(a.key).values)
    if (d.at(b.key).values.count(v))
      common.push_back(
          conjunction({key_term(value_condition(a.key, v, d, enums)), key_term(value_condition(b.key, v, d, enums))}));
  if (!common.empty()) return disjunction(std::move(common));
  Term never;
  never.value = false;
  return never;
}

}  // namespace

std::optional<std::string> numeric(Term& t, const Domains& d, const Enums& enums) {
  if (t.op == Term::Op::integer) return "the number " + std::to_string(t.number) + " is used as a truth value";
  if (t.op == Term::Op::key && d.count(t.key))
    return "the key '" + t.key + "' holds a number (it is compared with or assigned one) and is used as a truth value";
  if (t.op == Term::Op::equal) {
    const bool a = number_side(t.args[0], d), b = number_side(t.args[1], d);
    if (a != b) return "a number is compared with a truth value";
    if (a) {
      t = numbers_equal(t.args[0], t.args[1], d, enums);
      return std::nullopt;
    }
  }
  for (Term& arg : t.args)
    if (std::optional<std::string> wrong = numeric(arg, d, enums)) return wrong;
  return std::nullopt;
}

Under under(NodeType parent, long long index, std::size_t children) {
  switch (parent) {
    case NodeType::sequence:
    case NodeType::reactive_sequence: return {Skip::as_success, false};
    case NodeType::fallback:
    case NodeType::reactive_fallback: return {Skip::as_failure, false};
    case NodeType::pipeline_sequence: return {Skip::unmodelled, true};
    case NodeType::while_do_else: return {Skip::unmodelled, index == 0};
    case NodeType::if_then_else: return {Skip::unmodelled, index == 0 && children == 2};
    default: return kDecorated;
  }
}

void for_each_key(Term& t, const std::function<void(std::string& key)>& f) {
  if (t.op == Term::Op::key) return f(t.key);
  for (Term& a : t.args) for_each_key(a, f);
}

}  // namespace cbt::api::script
