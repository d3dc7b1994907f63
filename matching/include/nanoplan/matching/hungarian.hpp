#pragma once
/// \file Minimum-cost assignment by the shortest-augmenting-path Hungarian method with row and
/// column potentials, written here: rectangular, forbidden entries, deterministic.

#include <cstddef>
#include <limits>
#include <memory>
#include <vector>

namespace nanoplan::matching {

/// Marks a forbidden entry of a cost matrix.
inline constexpr double kForbidden = std::numeric_limits<double>::infinity();

/// A dense rows x cols cost matrix, row-major; kForbidden marks an edge that does not exist.
struct CostMatrix {
  std::size_t rows = 0;      ///< number of rows
  std::size_t cols = 0;      ///< number of columns
  std::vector<double> cost;  ///< rows * cols entries, row-major
  /// Entry (r, c).
  double at(std::size_t r, std::size_t c) const { return cost[r * cols + c]; }
  /// Mutable entry (r, c).
  double& at(std::size_t r, std::size_t c) { return cost[r * cols + c]; }
};

/// Full: cover the smaller side or report infeasible. Maximum: as many rows as possible, at
/// least cost among the maximum matchings.
enum class AssignmentMode { Full, Maximum };

/// Outcome of a solve.
enum class AssignmentStatus { Ok, Infeasible };

/// An optimal assignment with its optimality certificate.
struct Assignment {
  AssignmentStatus status = AssignmentStatus::Ok;  ///< infeasible only in Full mode
  double cost = 0;                                 ///< sum of the costs of the matched entries
  std::vector<int> col_of_row;                     ///< column per row, -1 when unmatched
  std::vector<int> row_of_col;                     ///< row per column, -1 when unmatched
  std::vector<double>
      row_potential;  ///< u: u_r + v_c <= cost(r, c) on allowed edges, tight on matched
  std::vector<double> col_potential;  ///< v
  std::size_t matched = 0;            ///< number of matched rows
};

/// A solver that keeps its potentials between solves, so that after a few costs change only the
/// rows that lost their edge are searched again (the planner's lazy edge checking).
/// \pre rows <= cols in Full mode (Maximum mode takes any shape).
class IncrementalAssignment {
 public:
  /// Takes the costs; nothing is solved yet.
  IncrementalAssignment(CostMatrix costs, AssignmentMode mode);
  ~IncrementalAssignment();
  IncrementalAssignment(IncrementalAssignment&&) noexcept;
  IncrementalAssignment& operator=(IncrementalAssignment&&) noexcept;
  /// Current cost of (r, c).
  double cost(std::size_t r, std::size_t c) const;
  /// Changes one cost (kForbidden removes the edge); the next solve() repairs the optimum.
  void set_cost(std::size_t r, std::size_t c, double value);
  /// Augments every free row and returns the optimal assignment for the current costs.
  Assignment solve();
  /// Number of shortest-path searches run so far (for statistics).
  std::size_t searches() const;

 private:
  friend Assignment solve_assignment(const CostMatrix&, AssignmentMode);
  IncrementalAssignment(const CostMatrix* borrowed, AssignmentMode mode);  // no copy until an edit
  IncrementalAssignment(CostMatrix costs, AssignmentMode mode, const CostMatrix* borrowed);
  struct State;
  std::unique_ptr<State> state_;
};

/// Solves the assignment problem. Ties are broken by index, so equal inputs give equal outputs.
/// \pre entries are finite or kForbidden (+inf); NaN or -inf throw std::invalid_argument.
/// In Maximum mode the potentials certify the problem with a dummy 'uncovered' column per row.
Assignment solve_assignment(const CostMatrix& costs, AssignmentMode mode = AssignmentMode::Full);

}  // namespace nanoplan::matching
