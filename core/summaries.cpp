// Per-node summaries: R composed up the tree, without a solver, while the behaviours stay few.
//
// The summary of a node is a set of pairs (r, e), one per class of its plans: r is the cube
// over the state where the node starts from which such a plan runs (its weakest
// precondition), e the literals it leaves written when it ends. The node's plans from a state
// s are exactly the pairs with s |= r, each ending in s overridden by e. Then
//   action a        {(pre(a), post(a))}
//   condition l     {(l, {})}
//   parallel        {(union of pres, union of posts)}, or {} when the pres clash
//   fallback        the union of its children's summaries (NoOp padding changes no state)
//   sequence        the children composed left to right: (r1, e1) ; (r2, e2) is
//                   (r1 & (r2 without what e1 wrote), e1 overridden by e2), dropped when r2
//                   contradicts e1 or r1
// and R is the disjunction of the r of the root composed with (goal, {}).
//
// Invariants of every pair, which keep summaries small without changing what they denote:
//  - e holds no literal of r: writing what r already demands changes no state;
//  - e mentions only variables that some node after this one may read (its live-out set:
//    the reads of later siblings of every enclosing sequence, and the goal), so effects that
//    nobody looks at do not split pairs.
// Reduction merges (x & v, e1) with (x & !v, e2) into (x, e) when e1 and e2 agree off v and
// the two together leave v as it was, set it, or clear it (not when they negate it), drops
// pairs whose r is a superset of another's with the same e, and removes duplicates. Each step
// keeps the union of the pairs' relations, so R stays exact.
//
// A node whose summary would pass kNodeLimit pairs gets none, and neither do its ancestors.
// Their requirements are then carried backwards from the goal instead (requirements()): what
// must hold before a node is a set of cubes, the pairs' r with e empty, which is usually far
// smaller than the node's summary because effects no longer tell plans apart. Only when such a
// set passes the caller's limit does the caller fall back to enumeration (and when the
// summaries kept for the walk would hold more than kMaxHeldBytes).
#include <algorithm>
#include <bit>
#include <optional>
#include <unordered_map>

#include "core/internal.hpp"

namespace cbt {
namespace {

using Word = std::uint64_t;

// A set of pairs as rows of 4W words: r positive, r negative, e positive, e negative.
// Rows are appended, erased by a flag, and found by content through open addressing.
class PairSet {
 public:
  explicit PairSet(std::size_t w) : w_(w) {}
  std::size_t words() const { return w_; }
  std::size_t rows() const { return alive_.size(); }
  std::size_t live() const { return live_; }
  bool alive(std::size_t i) const { return alive_[i]; }
  const Word* row(std::size_t i) const { return &bits_[i * 4 * w_]; }

  static constexpr std::size_t npos = ~std::size_t(0);

  std::size_t find(const Word* r) const {
    if (slots_.empty()) return npos;
    const std::uint64_t key = hash(r);
    for (std::size_t h = key & mask();; h = (h + 1) & mask()) {
      std::uint32_t s = slots_[h];
      if (s == 0) return npos;
      if (hashes_[s - 1] == key && alive_[s - 1] && std::equal(r, r + 4 * w_, row(s - 1))) return s - 1;
    }
  }
  // Adds the row unless an equal live row exists; true when added.
  bool insert(const Word* r) {
    if (find(r) != npos) return false;
    if (2 * (rows() + 1) > slots_.size()) rehash();
    bits_.insert(bits_.end(), r, r + 4 * w_);
    hashes_.push_back(hash(r));
    alive_.push_back(true);
    ++live_;
    place(rows() - 1);
    return true;
  }
  void erase(std::size_t i) {
    if (alive_[i]) --live_;
    alive_[i] = false;
  }
  std::size_t bytes() const {
    return (bits_.capacity() + hashes_.capacity()) * sizeof(Word) + slots_.capacity() * 4 + alive_.capacity() / 8;
  }

 private:
  std::size_t mask() const { return slots_.size() - 1; }
  // Every word is mixed in fully (splitmix64's finalizer): rows differ in a bit or two of a
  // wide row, and a multiply alone leaves high bits out of the slot index.
  std::uint64_t hash(const Word* r) const {
    Word h = 0x9e3779b97f4a7c15ULL;
    for (std::size_t k = 0; k < 4 * w_; ++k) {
      if (!r[k]) continue;
      h ^= r[k] + k;
      h = (h ^ (h >> 30)) * 0xbf58476d1ce4e5b9ULL;
      h = (h ^ (h >> 27)) * 0x94d049bb133111ebULL;
      h ^= h >> 31;
    }
    return h;
  }
  void place(std::size_t i) {
    std::size_t h = hashes_[i] & mask();
    while (slots_[h] != 0) h = (h + 1) & mask();
    slots_[h] = static_cast<std::uint32_t>(i + 1);
  }
  void rehash() {
    slots_.assign(std::max<std::size_t>(16, 2 * std::bit_ceil(2 * (rows() + 1))), 0);
    for (std::size_t i = 0; i < rows(); ++i) place(i);
  }

  std::size_t w_;
  std::vector<Word> bits_;
  std::vector<std::uint64_t> hashes_;  // of each row
  std::vector<bool> alive_;
  std::vector<std::uint32_t> slots_;  // row index + 1, 0 empty
  std::size_t live_ = 0;
};

class Summarizer {
 public:
  Summarizer(const Model& m, const Deadline& deadline, std::size_t limit, Stats& stats)
      : m_(m), deadline_(deadline), walk_limit_(limit), stats_(stats) {}

  // The cubes of R, or nullopt when a summary or a requirement set outgrows the limit.
  std::optional<std::vector<Cube>> run() {
    index_variables();
    if (m_.nodes.size() * w_ > kMaxLivenessWords) return std::nullopt;
    compute_live_out();
    std::vector<std::optional<PairSet>> summary(m_.nodes.size());
    limit_ = std::min(walk_limit_, kNodeLimit);
    std::size_t held = 0;  // bytes of the summaries kept: the children of nodes that got none
    for (std::size_t id = m_.nodes.size(); id-- > 0;) {
      deadline_.throw_if_expired();  // a node's summary is small work, but there may be 100,000
      const Node& node = m_.nodes[id];
      bool children_summarized = std::all_of(node.children.begin(), node.children.end(),
                                             [&](NodeId c) { return summary[c].has_value(); });
      if (!children_summarized) continue;
      summary[id] = summarize(static_cast<NodeId>(id), summary);
      if (!summary[id]) continue;
      held += summary[id]->bytes();
      for (NodeId c : node.children) {
        held -= summary[c]->bytes();
        summary[c].reset();
      }
      if (held > kMaxHeldBytes) return std::nullopt;
    }
    PairSet goal(w_);
    std::vector<Word> g(4 * w_, 0);
    if (!set_lits(g.data(), 0, m_.goal)) return std::vector<Cube>{};
    goal.insert(g.data());
    limit_ = walk_limit_;
    std::optional<PairSet> root = requirements(summary, std::move(goal));
    if (!root) return std::nullopt;
    std::vector<Cube> cubes;
    for (std::size_t i = 0; i < root->rows(); ++i)
      if (root->alive(i)) cubes.push_back(cube_of(root->row(i)));
    return cubes;
  }

 private:
  // Liveness needs two bit rows per node; past this many words the summaries are not tried.
  static constexpr std::size_t kMaxLivenessWords = 4'000'000;

  void index_variables() {
    auto add = [&](Lit l) {
      if (bit_.try_emplace(l.cond, static_cast<std::uint32_t>(cond_.size())).second) cond_.push_back(l.cond);
    };
    for (const Node& n : m_.nodes) {
      if (n.type == NodeType::condition) add(n.lit);
      if (n.type != NodeType::action) continue;
      for (Lit l : m_.actions[n.action].pre) add(l);
      for (Lit l : m_.actions[n.action].post) add(l);
    }
    for (Lit l : m_.goal) add(l);
    w_ = std::max<std::size_t>(1, (cond_.size() + 63) / 64);
  }

  // Sets the literals into the positive/negative words at `at`; false when they clash.
  bool set_lits(Word* row, std::size_t at, const std::vector<Lit>& lits) const {
    for (Lit l : lits) {
      std::uint32_t b = bit_.at(l.cond);
      Word m = Word(1) << (b % 64);
      row[at + (l.positive ? 0 : w_) + b / 64] |= m;
      if (row[at + b / 64] & row[at + w_ + b / 64] & m) return false;
    }
    return true;
  }

  Cube cube_of(const Word* r) const {
    Cube c;
    for (std::size_t k = 0; k < 2 * w_; ++k)
      for (Word x = r[k]; x; x &= x - 1)
        c.push_back({cond_[64 * (k % w_) + static_cast<std::size_t>(std::countr_zero(x))], k < w_});
    std::sort(c.begin(), c.end());
    return c;
  }

  // reads[n]: every variable a plan of n may read; live_[n]: what may be read after n ends.
  void compute_live_out() {
    const std::size_t n = m_.nodes.size();
    std::vector<Word> reads(n * w_, 0);
    auto mark = [&](std::vector<Word>& v, std::size_t node, Lit l) {
      std::uint32_t b = bit_.at(l.cond);
      v[node * w_ + b / 64] |= Word(1) << (b % 64);
    };
    for (std::size_t id = n; id-- > 0;) {
      const Node& node = m_.nodes[id];
      if (node.type == NodeType::condition) mark(reads, id, node.lit);
      if (node.type == NodeType::action)
        for (Lit l : m_.actions[node.action].pre) mark(reads, id, l);
      for (NodeId c : node.children)
        for (std::size_t k = 0; k < w_; ++k) reads[id * w_ + k] |= reads[c * w_ + k];
    }
    live_.assign(n * w_, 0);
    for (Lit l : m_.goal) mark(live_, 0, l);
    std::vector<Word> after(w_);
    for (std::size_t id = 0; id < n; ++id) {
      const Node& node = m_.nodes[id];
      std::copy_n(&live_[id * w_], w_, after.begin());
      for (std::size_t j = node.children.size(); j-- > 0;) {
        NodeId c = node.children[j];
        std::copy_n(after.begin(), w_, &live_[c * w_]);
        if (node.type == NodeType::sequence)
          for (std::size_t k = 0; k < w_; ++k) after[k] |= reads[c * w_ + k];
      }
    }
  }

  // Drops from e what r already demands and what nobody reads later.
  void normalize(Word* row, const Word* live) const {
    for (std::size_t k = 0; k < w_; ++k) {
      row[2 * w_ + k] &= ~row[k] & live[k];
      row[3 * w_ + k] &= ~row[w_ + k] & live[k];
    }
  }

  std::optional<PairSet> summarize(NodeId id, std::vector<std::optional<PairSet>>& summary) {
    const Node& node = m_.nodes[id];
    const Word* live = &live_[id * w_];
    std::vector<Word> row(4 * w_, 0);
    PairSet out(w_);
    switch (node.type) {
      case NodeType::action:
      case NodeType::condition:
      case NodeType::parallel: {
        std::vector<NodeId> leaves = node.type == NodeType::parallel ? node.children : std::vector<NodeId>{id};
        bool runs = true;
        for (NodeId leaf : leaves) {
          const Node& l = m_.nodes[leaf];
          if (l.type == NodeType::condition) runs = runs && set_lits(row.data(), 0, {l.lit});
          else runs = runs && set_lits(row.data(), 0, m_.actions[l.action].pre) &&
                      set_lits(row.data(), 2 * w_, m_.actions[l.action].post);
        }
        if (runs) {
          normalize(row.data(), live);
          out.insert(row.data());
        }
        return out;
      }
      case NodeType::fallback:
        for (NodeId c : node.children) {
          const PairSet& s = *summary[c];
          for (std::size_t i = 0; i < s.rows(); ++i) {
            tick(8 * w_);
            if (s.alive(i)) out.insert(s.row(i));
          }
          if (unreduced_too_big(out)) return std::nullopt;
        }
        return reduced(std::move(out));
      case NodeType::sequence: {
        std::optional<PairSet> acc = summary[node.children[0]];  // a copy: kept for requirements() if this fails
        for (std::size_t j = 1; j < node.children.size() && acc; ++j) {
          NodeId c = node.children[j];
          acc = compose(*acc, *summary[c], &live_[c * w_]);
        }
        return acc;
      }
    }
    return std::nullopt;
  }

  // What the state must satisfy before the root so that the rest ends in `goal`: the
  // requirements are carried backwards from the goal (a set of pairs with empty effects),
  // through a summarized node by composing its summary in front of them, through a sequence
  // child by child from the last, through a fallback as the union over its children. Only
  // the nodes whose summary outgrew the limit (and their ancestors) are walked this way, on an
  // explicit stack because trees may be deep.
  std::optional<PairSet> requirements(const std::vector<std::optional<PairSet>>& summary, PairSet goal) {
    struct Frame {
      NodeId id;
      PairSet after;  // what must hold when the node ends (fallback) or the rest of it begins (sequence)
      PairSet acc;
      std::size_t done = 0;
    };
    std::vector<Word> none(w_, 0);
    std::vector<Frame> stack;
    std::optional<PairSet> result;
    auto enter = [&](NodeId id, PairSet after) {
      if (summary[id]) {
        std::optional<PairSet> s = projected(*summary[id], after);
        result = s ? compose(*s, after, none.data()) : std::nullopt;
      } else if (m_.nodes[id].type == NodeType::sequence) {
        stack.push_back({id, PairSet(w_), std::move(after)});
      } else {
        stack.push_back({id, std::move(after), PairSet(w_)});
      }
    };
    enter(0, std::move(goal));
    while (!stack.empty()) {
      Frame& f = stack.back();
      const Node& node = m_.nodes[f.id];
      const bool sequence = node.type == NodeType::sequence;
      if (f.done > 0) {
        if (!result) return std::nullopt;
        if (sequence) {
          f.acc = std::move(*result);
        } else {
          for (std::size_t i = 0; i < result->rows(); ++i)
            if (result->alive(i)) f.acc.insert(result->row(i));
          if (unreduced_too_big(f.acc)) return std::nullopt;
        }
      }
      if (f.done == node.children.size()) {
        result = sequence ? std::optional<PairSet>(std::move(f.acc)) : reduced(std::move(f.acc));
        stack.pop_back();
        continue;
      }
      const std::size_t j = f.done++;
      if (sequence) enter(node.children[node.children.size() - 1 - j], std::move(f.acc));
      else enter(node.children[j], f.after);
    }
    return result;
  }

  // The summary s with its effects cut down to the variables that `after` reads, reduced:
  // composed in front of `after` it means the same, and pairs that differed only in effects
  // nothing reads any more merge.
  std::optional<PairSet> projected(const PairSet& s, const PairSet& after) {
    std::vector<Word> read(w_, 0), row(4 * w_);
    for (std::size_t i = 0; i < after.rows(); ++i) {
      tick(2 * w_);
      if (after.alive(i))
        for (std::size_t k = 0; k < w_; ++k) read[k] |= after.row(i)[k] | after.row(i)[w_ + k];
    }
    PairSet out(w_);
    for (std::size_t i = 0; i < s.rows(); ++i) {
      tick(12 * w_);
      if (!s.alive(i)) continue;
      std::copy_n(s.row(i), 4 * w_, row.begin());
      normalize(row.data(), read.data());
      out.insert(row.data());
    }
    return reduced(std::move(out));
  }

  // (a ; b) for every pair of a and b, normalized against `live`, reduced.
  std::optional<PairSet> compose(const PairSet& a, const PairSet& b, const Word* live) {
    PairSet out(w_);
    std::vector<Word> row(4 * w_);
    const std::size_t w = w_;
    for (std::size_t i = 0; i < a.rows(); ++i) {
      if (!a.alive(i)) continue;
      const Word* x = a.row(i);
      for (std::size_t j = 0; j < b.rows(); ++j) {
        if (!b.alive(j)) continue;
        tick(4 * w_);
        const Word* y = b.row(j);
        bool runs = true;
        for (std::size_t k = 0; k < w && runs; ++k) {
          Word written = x[2 * w + k] | x[3 * w + k];
          runs = !((y[k] & x[3 * w + k]) | (y[w + k] & x[2 * w + k]));
          Word rp = y[k] & ~written, rn = y[w + k] & ~written;
          runs = runs && !((x[k] & rn) | (x[w + k] & rp));
          Word overwritten = y[2 * w + k] | y[3 * w + k];
          row[k] = x[k] | rp;
          row[w + k] = x[w + k] | rn;
          row[2 * w + k] = (x[2 * w + k] & ~overwritten) | y[2 * w + k];
          row[3 * w + k] = (x[3 * w + k] & ~overwritten) | y[3 * w + k];
        }
        if (!runs) continue;
        normalize(row.data(), live);
        out.insert(row.data());
        if (unreduced_too_big(out)) return std::nullopt;
      }
    }
    return reduced(std::move(out));
  }

  // Counts `words` of work and looks at the deadline every kCheckWords of them: a step's cost
  // grows with the row width (4W words), so counting steps alone let checks drift 100 ms apart
  // on wide rows.
  void tick(std::size_t words) {
    work_ += words;
    if (work_ < next_check_) return;
    next_check_ = work_ + kCheckWords;
    deadline_.throw_if_expired();
  }
  static constexpr std::size_t kCheckWords = std::size_t(1) << 14;

  bool unreduced_too_big(const PairSet& s) const {
    return s.live() > kRawFactor * limit_ || s.live() * 4 * w_ * sizeof(Word) > kMaxSummaryBytes;
  }

  std::optional<PairSet> reduced(PairSet s) {
    drop_subsumed(s);
    merge(s);
    drop_subsumed(s);
    stats_.summary_pairs = std::max<std::uint64_t>(stats_.summary_pairs, s.live());
    if (s.live() > limit_) return std::nullopt;
    PairSet out(w_);
    for (std::size_t i = 0; i < s.rows(); ++i) {
      tick(8 * w_);
      if (s.alive(i)) out.insert(s.row(i));
    }
    return out;
  }

  // Merges (x & v, e1) with (x & !v, e2) as the header describes, until no pair merges.
  void merge(PairSet& s) {
    std::vector<std::size_t> work;
    for (std::size_t i = 0; i < s.rows(); ++i) work.push_back(i);
    const std::size_t w = w_;
    std::vector<Word> partner(4 * w), merged(4 * w);
    while (!work.empty()) {
      std::size_t i = work.back();
      work.pop_back();
      if (!s.alive(i)) continue;
      const Word* x = s.row(i);
      for (std::size_t k = 0; k < 2 * w && s.alive(i); ++k) {
        // v occurs in r with the polarity of word k; P/N: the offsets of that polarity and the other.
        const std::size_t rP = k < w ? 0 : w, rN = w - rP, word = k % w;
        for (Word bits = x[k]; bits && s.alive(i); bits &= bits - 1) {
          tick(12 * w);  // a copy and up to two lookups of a row
          Word v = bits & (~bits + 1);
          std::copy_n(x, 4 * w, partner.begin());
          partner[rP + word] ^= v;
          partner[rN + word] |= v;
          std::size_t j = PairSet::npos;
          if (x[2 * w + rN + word] & v) {  // e1 sets v to the other polarity: e2 must leave it
            partner[2 * w + rN + word] ^= v;
            j = s.find(partner.data());
          } else {  // e1 leaves v: e2 leaves it (identity) or sets this polarity (constant)
            j = s.find(partner.data());
            if (j == PairSet::npos) {
              partner[2 * w + rP + word] |= v;
              j = s.find(partner.data());
            }
          }
          if (j == PairSet::npos || j == i) continue;
          const Word* y = s.row(j);
          for (std::size_t q = 0; q < 4 * w; ++q) merged[q] = x[q] | y[q];
          merged[rN + word] &= ~v;
          merged[rP + word] &= ~v;
          s.erase(i);
          s.erase(j);
          if (s.insert(merged.data())) work.push_back(s.rows() - 1);
        }
      }
    }
  }

  // Drops a pair when another with the same e has an r that is a subset of its r. Within a
  // group of equal e, pairs are visited from the smallest r up. In a large group each pair
  // kept is filed under the literal of its r that is rarest in the group, so a pair is compared
  // only with kept pairs filed under one of its own literals; a small group compares directly.
  void drop_subsumed(PairSet& s) {
    const std::size_t w = w_;
    std::vector<std::size_t> order;
    for (std::size_t i = 0; i < s.rows(); ++i)
      if (s.alive(i)) order.push_back(i);
    std::vector<int> sizes(s.rows());
    for (std::size_t i : order)
      for (std::size_t k = 0; k < 2 * w; ++k) sizes[i] += std::popcount(s.row(i)[k]);
    std::sort(order.begin(), order.end(), [&](std::size_t a, std::size_t b) {
      tick(2 * w);
      const Word *x = s.row(a) + 2 * w, *y = s.row(b) + 2 * w;
      auto order = std::lexicographical_compare_three_way(x, x + 2 * w, y, y + 2 * w);
      return order != 0 ? order < 0 : sizes[a] < sizes[b];
    });
    auto inside = [&](std::size_t small, std::size_t big) {
      tick(2 * w);
      const Word *x = s.row(big), *y = s.row(small);
      for (std::size_t q = 0; q < 2 * w; ++q)
        if (y[q] & ~x[q]) return false;
      return true;
    };
    for (std::size_t g = 0; g < order.size();) {
      std::size_t end = g + 1;
      while (end < order.size() && std::equal(s.row(order[g]) + 2 * w, s.row(order[g]) + 4 * w, s.row(order[end]) + 2 * w))
        ++end;
      if (end - g <= kDirectGroup) {
        for (std::size_t a = g + 1; a < end; ++a)
          for (std::size_t b = g; b < a && s.alive(order[a]); ++b)
            if (s.alive(order[b]) && inside(order[b], order[a])) s.erase(order[a]);
        g = end;
        continue;
      }
      frequency_.assign(2 * w * 64, 0);
      filed_.resize(2 * w * 64);
      for (std::size_t a = g; a < end; ++a)
        for_each_literal(s.row(order[a]), [&](std::size_t l) { ++frequency_[l]; });
      std::vector<std::size_t> used;
      for (std::size_t a = g; a < end; ++a) {
        const std::size_t i = order[a];
        bool covered = false;
        for_each_literal(s.row(i), [&](std::size_t l) {
          for (std::size_t k = 0; k < filed_[l].size() && !covered; ++k) covered = inside(filed_[l][k], i);
        });
        if (covered) {
          s.erase(i);
          continue;
        }
        std::size_t rarest = 0;
        std::uint32_t fewest = ~std::uint32_t(0);
        for_each_literal(s.row(i), [&](std::size_t l) {
          if (frequency_[l] < fewest) fewest = frequency_[l], rarest = l;
        });
        if (sizes[i] == 0) {  // an r of no literal: every later pair of the group is inside it
          for (std::size_t b = a + 1; b < end; ++b) s.erase(order[b]);
          break;
        }
        if (filed_[rarest].empty()) used.push_back(rarest);
        filed_[rarest].push_back(static_cast<std::uint32_t>(i));
      }
      for (std::size_t l : used) filed_[l].clear();
      g = end;
    }
  }

  // Calls f(l) for each literal of r, l = 64 * (word of r) + bit.
  template <class F>
  void for_each_literal(const Word* r, F f) const {
    for (std::size_t k = 0; k < 2 * w_; ++k)
      for (Word x = r[k]; x; x &= x - 1) f(64 * k + static_cast<std::size_t>(std::countr_zero(x)));
  }

  // A set being built may hold this many times the limit before it is reduced, and never more
  // bytes than kMaxSummaryBytes (rows are 4W words, so many conditions mean fewer pairs); past
  // that it is given up.
  static constexpr std::size_t kRawFactor = 4;
  static constexpr std::size_t kMaxSummaryBytes = std::size_t(64) << 20;
  // A node's own summary is given up past this many pairs (or the caller's limit if lower),
  // well before the walk's sets are: a summary holds every context's effects, the walk only
  // the requirements of one, so past this size the walk is the cheaper way (1,000-node random
  // trees over 64 conditions whose R is false: 250-470 ms composing summaries of 30,000-60,000
  // pairs, 15-80 ms walking).
  static constexpr std::size_t kNodeLimit = 4096;
  // The summaries kept at once: each is bounded, but the children of every node that got none
  // stay until the walk, and a long spine of such nodes could hold many.
  static constexpr std::size_t kMaxHeldBytes = std::size_t(256) << 20;
  // drop_subsumed compares groups of equal e up to this size pair by pair.
  static constexpr std::size_t kDirectGroup = 16;

  const Model& m_;
  const Deadline& deadline_;
  std::size_t walk_limit_;  // the most rows of a set of requirements in the walk
  std::size_t limit_ = 0;   // the most rows of any set in the current phase
  Stats& stats_;
  std::unordered_map<CondId, std::uint32_t> bit_;  // condition -> bit
  std::vector<CondId> cond_;                       // bit -> condition
  std::size_t w_ = 1;
  std::vector<Word> live_;
  std::size_t work_ = 0, next_check_ = 0;  // words touched, and when to look at the clock next
  // drop_subsumed's index, kept between calls: literal -> uses in a group, pairs filed under it.
  std::vector<std::uint32_t> frequency_;
  std::vector<std::vector<std::uint32_t>> filed_;
};

}  // namespace

std::optional<std::vector<Cube>> summarize(const Model& model, const Deadline& deadline, std::size_t limit,
                                           Stats& stats) {
  return Summarizer(model, deadline, limit, stats).run();
}

}  // namespace cbt
