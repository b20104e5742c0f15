// The operations on pair sets the summaries are built from (core/summaries/plans_summary.hpp has the
// meaning of a pair). Each keeps the union of the pairs' relations, so what a set denotes
// never changes; reduction only makes it smaller:
//  - merge (x & v, e1) with (x & !v, e2) into (x, e) when e1 and e2 agree off v and the two
//    together leave v as it was, set it, or clear it (not when they negate it);
//  - drop pairs whose r is a superset of another's with the same e, and duplicates.
// Every operation counts the words it touches and looks at the deadline every kCheckWords;
// each gives up (nullopt) when a set passes the limit of the current phase.
#pragma once

#include <cstdint>
#include <functional>
#include <optional>
#include <vector>

#include "core/model/deadline.hpp"
#include "core/model/requirements.hpp"
#include "core/summaries/pair_set.hpp"
#include "core/tuning.hpp"

namespace cbt {

class PairAlgebra {
 public:
  PairAlgebra(std::size_t words, const Deadline& deadline, Stats& stats)
      : w_(words), deadline_(deadline), stats_(stats) {}
  std::size_t words() const { return w_; }
  // The most pairs a reduced set may hold in the current phase; a set being built may hold
  // kRawFactor times that before it is reduced.
  void set_limit(std::size_t pairs) { limit_ = pairs; }
  // Calls `then` once, when `words` more words of work have been counted (at the next look at
  // the clock); it may throw to stop the work.
  void after_work(std::size_t words, std::function<void()> then) {
    due_at_ = work_ + words;
    due_ = std::move(then);
  }

  // Drops from e what r already demands and what `live` (a bit set of W words) does not hold.
  void normalize(Word* row, const Word* live) const;
  // (a ; b) for every pair of a and b, normalized against `live`, reduced.
  std::optional<PairSet> compose(const PairSet& a, const PairSet& b, const Word* live);
  // s with its effects cut down to the variables that `after` reads, reduced: composed in
  // front of `after` it means the same, and pairs that differed only in effects nothing reads
  // any more merge.
  std::optional<PairSet> projected(const PairSet& s, const PairSet& after);
  // s with its effects cut down to the variables of `read` (a bit set of W words), reduced.
  std::optional<PairSet> restricted(const PairSet& s, const Word* read);
  // Adds the pairs of `from` to `into`; false when `into` is then too_big().
  bool absorb(PairSet& into, const PairSet& from);
  // s reduced, or nullopt when it holds more than the limit even so.
  std::optional<PairSet> reduced(PairSet s);
  // Whether a set being built is past the raw limit (or kMaxSummaryBytes).
  bool too_big(const PairSet& s) const;
  // A row of 4W zero words to build a pair in, valid until the next call (a leaf's pairs).
  Word* blank_row() {
    blank_.assign(4 * w_, 0);
    return blank_.data();
  }
  // Counts `words` of work; every kCheckWords of them, throws TimeoutError past the deadline.
  void tick(std::size_t words);
  void check_deadline() const { deadline_.throw_if_expired(); }
  const Deadline& deadline() const { return deadline_; }

 private:
  bool merge(PairSet& s);
  std::size_t merge_once(PairSet& s, std::size_t i);  // the merged row, or npos
  std::size_t partner(const PairSet& s, const Word* x, std::size_t k, Word v);
  void drop_subsumed(PairSet& s);
  const std::vector<std::size_t>& by_effect(const PairSet& s);  // in order_, until the next call
  void drop_subsumed_directly(PairSet& s, const std::vector<std::size_t>& group);
  void drop_subsumed_indexed(PairSet& s, const std::vector<std::size_t>& group);
  bool inside(const PairSet& s, std::size_t small, std::size_t big);

  std::size_t w_;
  const Deadline& deadline_;
  Stats& stats_;
  std::size_t limit_ = 0;
  std::size_t due_at_ = 0;  // after_work()'s
  std::function<void()> due_;
  std::size_t work_ = 0, next_check_ = 0;               // words touched, and when to look at the clock next
  std::vector<Word> partner_;                           // merge's scratch row
  std::vector<Word> row_;                               // compose's and merge_once's row being built
  std::vector<Word> blank_;                             // blank_row()'s
  std::vector<std::size_t> work_rows_, order_, group_;  // merge's and drop_subsumed's scratch lists
  struct Tally {
    Word key = 0;
    std::size_t rows = 0;
  };
  Tally& tally(const Word* r);
  std::vector<Tally> same_vars_;  // merge: live rows by the variables of r (open addressing)
  std::vector<int> sizes_;        // drop_subsumed: literals of each row's r
  // drop_subsumed's index, kept between calls: literal -> uses in a group, the r's filed under it.
  std::vector<std::uint32_t> frequency_;
  std::vector<std::vector<Word>> filed_;
};

}  // namespace cbt
