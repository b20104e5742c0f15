// The allsat engine under the execution semantics: projected model enumeration over the execution
// circuit (core/encode/execution.hpp), each model's run shrunk to a prime of R_exec.
//
// The run from a model's initial state is the only one from it, and tick_from() tells which
// initial literals it read: every state that agrees on them runs the same way, so they are a
// cube of R_exec. Such cubes follow the tick's decisions (a fallback's k-th child succeeding
// reads the k-1 failures before it), so there can be exponentially many of them where R has
// few primes; the cube is therefore shrunk to a prime implicant against !target first.
// `goal` stands for the target: enumeration assumes it, the shrinking its negation. The
// blocking clauses only remove states of R, so they never take part in a core against !goal.
//
// With Model::choices (the outcomes' forms, core/semantics/outcome_form.hpp) a model is a state
// and a choice of outcomes: its state is shrunk with the choices held fixed, to a cube from
// which those choices succeed, inside the projection (R, the possible outcomes'). A tick takes
// no choices, so the tests evaluate the circuit itself under them (core/encode/circuit_values.hpp):
// ternary over the cube for inside, states near the model's and random ones for outside; no
// neighbours are tried.
#include <algorithm>
#include <functional>
#include <optional>
#include <random>

#include "core/encode/circuit_values.hpp"
#include "core/encode/execution.hpp"
#include "core/engines/circuit_sat.hpp"
#include "core/internal.hpp"
#include "core/semantics/ternary_tick.hpp"
#include "core/semantics/tick.hpp"
#include "core/summaries/bits.hpp"

namespace cbt {
namespace {

// The execution circuit of a model (core/encode/execution.hpp) as clauses in CaDiCaL
// (core/engines/circuit_sat.hpp), the target a tick that succeeds and ends in the goal. The
// stats give the size of the encoding with all its definitions, as the qe engine and `cbtreq
// encode` see it.
struct ExecutionCircuit {
  ExecutionCircuit(z3::context& ctx, const Model& m, Stats& stats)
      : encoding(encode_execution(ctx, m)), gates(encoding), sat(gates) {
    stats.encoding_variables = m.conditions.size() + encoding.defined.size() + encoding.choices.size() + 1;
    stats.encoding_assertions = encoding.definitions.size() + 1;
  }
  ExecutionEncoding encoding;
  CircuitGates gates;
  CircuitSat sat;
};

// The refuter of prime_implicant() on the circuit: the cube's literals and `refuted` (the
// target's negation, and the choices of a run) assumed; `learn` is told of each state a check
// finds outside R.
Refuter circuit_refuter(CircuitSat& sat, const std::vector<int>& refuted, std::size_t conditions,
                        const Deadline& deadline, Stats& stats,
                        std::function<void(const std::vector<bool>& outside)> learn = {}) {
  return [&sat, refuted, conditions, &deadline, &stats, learn = std::move(learn)](
             const Cube& cube, std::size_t skip) -> std::optional<Cube> {
    std::vector<int> assumptions;
    for (std::size_t i = 0; i < cube.size(); ++i)
      if (i != skip) assumptions.push_back(sat.literal(cube[i]));
    assumptions.insert(assumptions.end(), refuted.begin(), refuted.end());
    ++stats.solver_checks;
    if (sat.solve(assumptions, deadline)) {
      if (learn) {
        std::vector<bool> state(conditions);
        for (CondId c = 0; c < conditions; ++c) state[c] = sat.value(sat.literal({c, true}));
        learn(state);
      }
      return std::nullopt;
    }
    Cube out;
    for (std::size_t i = 0; i < cube.size(); ++i)
      if (i != skip && sat.failed(sat.literal(cube[i]))) out.push_back(cube[i]);
    return out;
  };
}

// The outside test of prime_implicant() under the execution semantics: it looks for a state of
// rest & !dropped from which the tick does not reach the target. A failing tick read only some
// initial literals, and every state that agrees on them fails the same way, so each failing
// run found is kept as a cube of such states, its own and those of the states outside R that
// the shrinking's solver checks found (learn); a half that meets one of them needs no tick at
// all. Else it tries the start state of the run being shrunk with `dropped` flipped, then
// states whose other conditions are drawn at random (a fixed seed: the same document gives the
// same answer). A tick costs a pass over the tree, far less than a solver check, and most
// literals of a core are needed.
class FailingTickSearch {
 public:
  FailingTickSearch(const Model& m, const std::vector<bool>& run_start)
      : m_(m), run_start_(run_start), w_(words_for(m.conditions.size())), state_(m.conditions.size()), half_(2 * w_) {}

  bool operator()(const Cube& rest, Lit dropped) {
    std::fill(half_.begin(), half_.end(), 0);
    for (Lit l : rest) set_bit(half_.data(), literal(l));
    set_bit(half_.data(), literal(dropped.negated()));
    for (std::size_t f = 0; f < failing_.size(); f += 2 * w_)
      if (!clash(failing_.data() + f, half_.data(), w_)) return true;
    for (std::size_t k = 0; k < kExecutionTicks; ++k) {
      if (k == 0)
        state_ = run_start_;
      else
        for (std::size_t c = 0; c < state_.size(); ++c) state_[c] = rng_() & 1;
      for (Lit l : rest) state_[l.cond] = l.positive;
      state_[dropped.cond] = !dropped.positive;
      if (keep_if_failing()) return true;
    }
    return false;
  }

  // A state outside R a solver check found: its run's cube joins the failing ones.
  void learn(const std::vector<bool>& outside) {
    state_ = outside;
    if (!keep_if_failing()) throw std::logic_error("a state outside R_exec whose tick succeeds");
  }

 private:
  std::size_t literal(Lit l) const { return (l.positive ? 0 : 64 * w_) + l.cond; }

  // Whether the tick from state_ fails; if so, the cube of its run is kept (up to kMostFailing).
  bool keep_if_failing() {
    const TickRun run = tick_from(m_, state_);
    if (run.success) return false;
    if (failing_.size() < kMostFailing * 2 * w_) {
      failing_.resize(failing_.size() + 2 * w_, 0);
      for (Lit l : run.read) set_bit(failing_.data() + failing_.size() - 2 * w_, literal(l));
    }
    return true;
  }

  const Model& m_;
  const std::vector<bool>& run_start_;
  std::size_t w_;
  std::vector<bool> state_;
  std::vector<Word> half_;     // rest & !dropped, a bit cube of 2W words (core/summaries/bits.hpp)
  std::vector<Word> failing_;  // failing cubes, 2W words each
  std::mt19937_64 rng_{1};
};

// The primes of R_exec around a successful run the solver found: the prime from its start,
// then the primes from states next to each prime found (its run's start with one literal of
// it flipped) whose tick succeeds and which no prime found so far holds, breadth first. A
// solver check for a new model costs as much as a check of the shrinking; a tick, far less.
// Where R has many primes, most lie next to others (docs/design.md, "Measured choices"). The primes
// come one at a time, so that the enumeration can stop between any two.
class NeighbourRuns {
 public:
  using Shrink = std::function<Cube(const Cube& read)>;  // a prime of R_exec inside a run's cube
  // `start` is where each run's start state is put before its cube is shrunk (the failing-tick
  // search starts there).
  NeighbourRuns(const Model& m, std::vector<bool>& start, const Deadline& deadline, Shrink shrink)
      : m_(m),
        start_(start),
        deadline_(deadline),
        shrink_(std::move(shrink)),
        w_(words_for(m.conditions.size())),
        state_(2 * w_) {}

  // The prime from `state` (a state whose tick succeeds); the primes around it follow from next().
  Cube first(const std::vector<bool>& state) {
    starts_.assign(1, state);
    queue_.clear();
    next_ = 0;
    start_ = state;
    const TickRun run = tick_from(m_, start_);
    if (!run.success) throw std::logic_error("a model of the execution circuit is a failing tick");
    return shrink_and_keep(run.read);
  }

  // The next prime around those found since first(), or nullopt when there is none.
  std::optional<Cube> next() {
    while (next_ < queue_.size()) {
      deadline_.throw_if_expired();
      const Neighbour n = queue_[next_++];
      start_ = starts_[n.of];
      start_[n.flipped] = !start_[n.flipped];
      if (covered(start_)) continue;
      const TickRun near = tick_from(m_, start_);
      if (!near.success) continue;
      starts_.push_back(start_);
      return shrink_and_keep(near.read);
    }
    return std::nullopt;
  }

 private:
  struct Neighbour {
    std::size_t of;  // in starts_
    CondId flipped;
  };

  // The prime in the run's cube, kept, and its neighbours queued (from the last start).
  Cube shrink_and_keep(const Cube& read) {
    Cube prime = shrink_(read);
    cubes_.resize(cubes_.size() + 2 * w_, 0);
    for (Lit l : prime) {
      set_bit(cubes_.data() + cubes_.size() - 2 * w_, (l.positive ? 0 : 64 * w_) + l.cond);
      queue_.push_back({starts_.size() - 1, l.cond});
    }
    return prime;
  }
  // Whether a cube found so far holds the state: none of its literals is false there.
  bool covered(const std::vector<bool>& state) {
    std::fill(state_.begin(), state_.end(), 0);
    for (CondId c = 0; c < state.size(); ++c) set_bit(state_.data(), (state[c] ? 64 * w_ : 0) + c);
    for (std::size_t f = 0; f < cubes_.size(); f += 2 * w_)
      if (!meets(cubes_.data() + f, state_.data(), 2 * w_)) return true;
    return false;
  }

  const Model& m_;
  std::vector<bool>& start_;
  const Deadline& deadline_;
  Shrink shrink_;
  std::size_t w_;
  std::vector<std::vector<bool>> starts_;  // of the primes since first(), in the order found
  std::vector<Neighbour> queue_;
  std::size_t next_ = 0;     // in queue_
  std::vector<Word> cubes_;  // every prime found, 2W words each (core/summaries/bits.hpp)
  std::vector<Word> state_;  // covered()'s: the false literals of a state
};

}  // namespace

struct ExecutionEnumeration::Search {
  Search(z3::context& ctx, const Model& model, const Deadline& d, std::uint64_t most, Stats& st)
      : deadline(d),
        max_cubes(most),
        stats(st),
        circuit(ctx, model, st),
        start(model.conditions.size()),
        fails(model, start),
        ternary(model),
        tests{std::ref(fails), [this](const Cube& c) { return ternary.surely_succeeds(c); }},
        refute(circuit_refuter(circuit.sat, {-circuit.sat.target()}, model.conditions.size(), d, st,
                               [this](const std::vector<bool>& outside) { fails.learn(outside); })),
        around(model, start, d, [this](const Cube& read) { return prime_implicant(refute, read, tests); }),
        counted(model.conditions.size(), false) {
    for (CondId c : model.failure_counter) counted[c] = true;
    if (choices()) values.emplace(circuit.gates);
  }

  // Until R_exec is complete or `steps` more solver checks and primes have been taken.
  bool run(std::uint64_t steps) {
    const std::uint64_t until = taken() + std::min(steps, ~std::uint64_t(0) - taken());
    CircuitSat& sat = circuit.sat;
    while (!complete) {
      if (taken() >= until) return false;
      deadline.throw_if_expired();
      std::optional<Cube> prime = choices() ? std::nullopt : around.next();
      if (!prime) {
        ++stats.solver_checks;
        if (!sat.solve({sat.target()}, deadline)) {
          complete = true;
          break;
        }
        for (CondId c = 0; c < start.size(); ++c) start[c] = sat.value(sat.literal({c, true}));
        prime = choices() ? chosen_prime() : around.first(start);
      }
      keep(std::move(*prime));
    }
    return true;
  }

  std::uint64_t taken() const { return stats.solver_checks + cubes.size(); }

  bool choices() const { return circuit.encoding.choices.size() > 0; }

  // Under Model::choices: the start state of the model found (the counter left out: it starts
  // at 0), shrunk against !goal with its choices assumed, the circuit's values answering the
  // tests.
  Cube chosen_prime() {
    CircuitSat& sat = circuit.sat;
    Cube state;
    for (CondId c = 0; c < start.size(); ++c)
      if (!counted[c]) state.push_back({c, start[c]});
    std::vector<int> refuted{-sat.target()};
    std::vector<bool> chosen(circuit.encoding.choices.size());
    for (std::size_t i = 0; i < chosen.size(); ++i) {
      chosen[i] = sat.value(sat.choice(i));
      refuted.push_back(chosen[i] ? sat.choice(i) : -sat.choice(i));
    }
    std::vector<Lanes> lanes(start.size());
    const auto fix = [&](const Cube& cube) {
      for (Lit l : cube) lanes[l.cond] = l.positive ? Lanes{~Word(0), 0} : Lanes{0, ~Word(0)};
    };
    const ImplicantTests under_choices{
        [&](const Cube& rest, Lit dropped) {           // outside: a state of rest & !dropped that fails
          for (CondId c = 0; c < lanes.size(); ++c) {  // lane 0 the model's state, the others random
            const Word random = rng() & ~Word(1);
            lanes[c] = start[c] ? Lanes{random | 1, ~random & ~Word(1)} : Lanes{random, ~random};
          }
          fix(rest);
          fix({dropped.negated()});
          return values->target(lanes, chosen).zero != 0;
        },
        [&](const Cube& cube) {  // inside: every state of the cube succeeds
          std::fill(lanes.begin(), lanes.end(), Lanes{});
          fix(cube);
          return (values->target(lanes, chosen).one & 1) != 0;
        }};
    return prime_implicant(circuit_refuter(sat, refuted, start.size(), deadline, stats), state, under_choices);
  }

  void keep(Cube prime) {
    if (prime.empty()) {  // R is true
      cubes.assign(1, Cube{});
      complete = true;
      return;
    }
    if (cubes.size() >= max_cubes) throw too_many_cubes(max_cubes);
    std::vector<int> blocking;
    for (Lit l : prime) blocking.push_back(-circuit.sat.literal(l));
    circuit.sat.add_clause(blocking);
    cubes.push_back(std::move(prime));
    found_cubes(stats, cubes.size());
  }

  const Deadline& deadline;
  std::uint64_t max_cubes;
  Stats& stats;
  ExecutionCircuit circuit;
  std::vector<bool> start;
  FailingTickSearch fails;
  TernaryTick ternary;
  const ImplicantTests tests;
  const Refuter refute;  // against the target's negation
  NeighbourRuns around;
  std::vector<bool> counted;            // by CondId: a condition of the failure counter
  std::optional<CircuitValues> values;  // under Model::choices
  std::mt19937_64 rng{1};               // the same document gives the same answer
  std::vector<Cube> cubes;
  bool complete = false;
};

ExecutionEnumeration::ExecutionEnumeration(z3::context& ctx, const Model& model, const Deadline& deadline,
                                           std::uint64_t max_cubes, Stats& stats)
    : search_(std::make_unique<Search>(ctx, model, deadline, max_cubes, stats)) {}
ExecutionEnumeration::~ExecutionEnumeration() = default;
bool ExecutionEnumeration::run(std::uint64_t steps) { return search_->run(steps); }
bool ExecutionEnumeration::complete() const { return search_->complete; }
std::vector<Cube> ExecutionEnumeration::take() { return std::move(search_->cubes); }

std::vector<Cube> enumerate_allsat_execution(z3::context& ctx, const Model& m, const Deadline& deadline,
                                             std::uint64_t max_cubes, Stats& stats) {
  ExecutionEnumeration enumeration(ctx, m, deadline, max_cubes, stats);
  enumeration.run(~std::uint64_t(0));
  return enumeration.take();
}

}  // namespace cbt
