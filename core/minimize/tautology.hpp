// Whether a disjunction of cubes holds in every state, by Shannon expansion as two-level logic
// minimizers decide it: while the rows are not trivially a tautology (an empty row) or
// trivially not one (no row), drop the rows of unate variables (a variable v occurring only
// positively: F|!v, the rows without v, implies F|v, so F is a tautology iff the rows without
// v are; likewise for !v), and split on the variable in most rows. The splits are a worklist,
// not recursion, so no input size costs stack.
#pragma once

#include <cstdint>
#include <vector>

#include "core/minimize/cube_matrix.hpp"
#include "core/model/deadline.hpp"

namespace cbt {

class TautologyCheck {
 public:
  // For matrices of `words` words; looks at the deadline every 256 branches.
  TautologyCheck(std::size_t words, const Deadline& deadline) : w_(words), deadline_(deadline) {}
  // Whether the disjunction of f's rows is true in every state. When it is not and `witness`
  // is given, *witness becomes a cube (2W words) that no row meets: the path to the branch
  // that ran out of rows, with each unate variable set against its rows.
  bool holds(const CubeMatrix& f, std::vector<Word>* witness = nullptr);
  std::uint64_t calls() const { return calls_; }

 private:
  struct Branch {
    CubeMatrix m;            // empty for the first branch, which reads the caller's matrix
    std::vector<Word> path;  // the literals fixed on the way here
  };
  // The variable (0..64W-1) in most rows of m.
  std::size_t split_variable(const CubeMatrix& m);

  std::size_t w_;
  const Deadline& deadline_;
  std::uint64_t calls_ = 0, branches_ = 0;
  std::vector<std::uint32_t> in_rows_;  // split_variable's counts, kept between calls
};

}  // namespace cbt
