#pragma once
/// \file Minimum-cost assignment over a sparse set of edges: the shortest-augmenting-path method
/// of hungarian.hpp with a heap over the edges each row has, instead of a scan of every column.
/// Memory and time grow with the edges, not with rows x columns.

#include <nanoplan/matching/hungarian.hpp>

#include <cstddef>
#include <memory>
#include <utility>
#include <vector>

namespace nanoplan::matching {

/// A warm assignment solver over the edges it is given; an absent edge does not exist. Same
/// modes, statuses and certificate as IncrementalAssignment: after solve(), u_r + v_c <= cost on
/// every edge, tight on the matched ones, v <= 0 on every column and 0 on the free ones.
/// \pre rows <= cols in Full mode (Maximum mode takes any shape).
class SparseAssignment {
 public:
  /// A rows x cols problem with no edges yet.
  SparseAssignment(std::size_t rows, std::size_t cols, AssignmentMode mode);
  ~SparseAssignment();
  SparseAssignment(SparseAssignment&&) noexcept;
  SparseAssignment& operator=(SparseAssignment&&) noexcept;
  /// Number of rows.
  std::size_t rows() const;
  /// Number of columns.
  std::size_t cols() const;
  /// The cost of edge (r, c); kForbidden when the edge is absent.
  double cost(std::size_t r, std::size_t c) const;
  /// Adds edge (r, c) or changes its cost; kForbidden removes it. The next solve() repairs the
  /// optimum, searching again only the rows the change freed.
  /// \pre r < rows(), c < cols(), value is not NaN or -inf (std::invalid_argument otherwise).
  void set_cost(std::size_t r, std::size_t c, double value);
  /// As set_cost(r, c, cost) for each (c, cost) in turn, in time linear in the row's edges and
  /// the new ones rather than their product (a FindPaths row reaches every column).
  /// \pre as set_cost's, for each; no column twice (std::invalid_argument otherwise).
  void set_costs(std::size_t r, const std::vector<std::pair<int, double>>& costs);
  /// Gives an empty row its edges at once, as set_cost of each would (kForbidden: no edge; the
  /// first of equal columns kept), without set_cost's search of the row per edge.
  /// \pre r < rows(), row r has no edge, the solver has not solved yet; every column < cols(),
  /// no cost NaN or -inf (std::invalid_argument otherwise).
  void set_row(std::size_t r, std::vector<std::pair<int, double>> edges);
  /// Costs up to `largest` in absolute value may come (Maximum mode): the 'uncovered' cost is
  /// kept above any saving they could make, so that the assignment stays maximum.
  void reserve_cost(double largest);
  /// Calls f(c, cost) for every edge of row r.
  template <class F>
  void for_each_edge(std::size_t r, F&& f) const {
    for (const auto& e : row_edges(r)) f(static_cast<std::size_t>(e.col), e.cost);
  }
  /// Before the first solve, the column potentials to start from: the optimum is the same, but
  /// near the optimal duals (a coarser copy of the problem's) its searches stay short.
  /// \pre not solved yet; one per column, each finite and <= 0 (std::invalid_argument otherwise).
  void start_from(const std::vector<double>& col_potentials);
  /// Augments every free row and returns the optimal assignment over the current edges. A solve
  /// whose searches grow long may start its rows again once from auction prices: same optimum.
  Assignment solve();
  /// Remembers the row potentials, for raised_rows().
  void mark_row_potentials();
  /// The rows whose potential rose since mark_row_potentials() (all rows before the first mark,
  /// and after a solve that raised a column potential): column potentials only fall otherwise,
  /// so these are the only rows whose u_r + v_c rose for some c.
  std::vector<std::size_t> raised_rows() const;
  /// Number of edges.
  std::size_t edges() const;
  /// Number of shortest-path searches run so far (for statistics).
  std::size_t searches() const;
  /// Number of solves that ran the auction so far, and of those that restarted from its prices.
  std::pair<std::size_t, std::size_t> auction_restarts() const;

  /// One edge of a row.
  struct RowEdge {
    int col;      ///< column index
    double cost;  ///< edge cost
  };

 private:
  const std::vector<RowEdge>& row_edges(std::size_t r) const;
  struct State;
  std::unique_ptr<State> state_;
};

}  // namespace nanoplan::matching
