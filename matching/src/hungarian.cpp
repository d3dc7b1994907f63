#include "free_rows.hpp"

#include <nanoplan/matching/hungarian.hpp>

#include <algorithm>
#include <cmath>
#include <stdexcept>

namespace nanoplan::matching {
namespace {

void check_entries(const CostMatrix& m) {
  if (m.cost.size() != m.rows * m.cols) throw std::invalid_argument("cost matrix size mismatch");
  for (double x : m.cost)
    if (std::isnan(x) || x == -kForbidden)
      throw std::invalid_argument("cost matrix holds NaN or -inf");
}

// An uncovered row costs more than any whole matching could save.
double dummy_cost_for(const CostMatrix& m) {
  double sum = 0;
  for (std::size_t r = 0; r < m.rows; ++r) {
    double row_max = 0;
    for (std::size_t c = 0; c < m.cols; ++c)
      if (m.at(r, c) != kForbidden) row_max = std::max(row_max, std::fabs(m.at(r, c)));
    sum += row_max;
  }
  // Relative to the costs, not by an absolute margin: costs of 1e-200 must not drown in it.
  double d = sum > 0 ? 3 * sum : 1;
  return std::isfinite(d) ? d : std::numeric_limits<double>::max();
}

}  // namespace

// Shortest augmenting paths on reduced costs (rows <= columns). In Maximum mode each row r has
// a private 'uncovered' column m + r of cost `dummy`.
//
// Warm re-solves: think of the rectangular problem as square, with one implicit 'slack' row of
// cost 0 to every column for each column that stays free. The slack rows are identical, so they
// share one potential; `slack` is minus that potential. Invariants between solves: reduced costs
// c - u - v >= 0 on every real edge, v <= slack on every column (the slack rows' edges), matched
// edges tight, and a free column with v < slack ('truly free') only while a row is free for it.
// Removing or changing an edge then just frees its row (and column); no other row is touched.
struct IncrementalAssignment::State {
  static constexpr int kSlack = -2;
  std::size_t n = 0, m = 0;
  std::vector<double> owned;  // the costs, when this solver owns them
  const double* c = nullptr;  // the costs read by the searches (owned, or the caller's)
  double dummy = 0;           // <= 0: no dummies
  double slack = 0;
  bool started = false;
  bool edited = false;
  std::size_t searches = 0;
  std::vector<double> u, v;
  // A search's columns still to finalize, in scan order, with their v and path lengths beside
  // them (read in order, not gathered by column); the finalized ones with their lengths.
  std::vector<int> remaining;
  std::vector<double> remaining_v, remaining_short, final_short, scanned_at;
  std::vector<int> row_of, col_of, pred, final_cols, scanned_rows;
  std::vector<char> pooled;  // dummy column already in `remaining` or finalized this search

  double cost(std::size_t r, std::size_t col) const {
    if (col < m) return c[r * m + col];
    return col - m == r ? dummy : kForbidden;
  }
  std::size_t total() const { return v.size(); }
  double matched_cost(std::size_t r, std::size_t col) const { return c[r * m + col]; }
  double col_v(std::size_t col) const { return v[col]; }
  // Truly free columns (free, below the slack level) only come from edits; a cold solve has none.
  std::size_t count_truly_free() const {
    std::size_t k = 0;
    for (std::size_t j = 0; j < total(); ++j) k += row_of[j] < 0 && v[j] < slack;
    return k;
  }

  void greedy_start() {
    for (std::size_t r = 0; r < n; ++r) {
      const double* row = c + r * m;
      double best = dummy > 0 ? dummy : kForbidden;
      int arg = dummy > 0 ? static_cast<int>(m + r) : -1;
      for (std::size_t j = 0; j < m; ++j)
        if (row[j] < best) best = row[j], arg = static_cast<int>(j);
      if (arg < 0) continue;
      u[r] = best;
      if (row_of[arg] < 0) row_of[arg] = static_cast<int>(r), col_of[r] = arg;
    }
  }

  void unmatch(std::size_t r) {
    int j = col_of[r];
    if (j < 0) return;
    col_of[r] = -1, row_of[j] = -1;
    edited = true;  // a freed column may sit below the slack level
  }

  void change_cost(std::size_t r, std::size_t j, double value) {
    if (!started) return;
    if (col_of[r] == static_cast<int>(j)) unmatch(r);
    if (value != kForbidden && u[r] + v[j] > value) {
      u[r] = value - v[j];  // keeps the edge's reduced cost >= 0; the row's own edge loosens
      unmatch(r);
    }
  }

  // The documented hot loop (over a hundred lines on purpose): one Dijkstra over reduced costs
  // from row `start`, its potential update and the augmentation, with the row scan specialised
  // for solves with and without dummy columns so that the inner loop stays branch-free.
  bool augment(std::size_t start, bool slack_rows_busy) {
    ++searches;
    const std::size_t t = total();
    // Real columns only: a row's private dummy column joins when that row is scanned, since no
    // other row reaches it.
    remaining.resize(t), remaining_v.resize(t), remaining_short.resize(t);
    for (std::size_t j = 0; j < m; ++j)
      remaining[j] = static_cast<int>(j);  // lowest index wins ties
    std::copy(v.begin(), v.begin() + static_cast<std::ptrdiff_t>(m), remaining_v.begin());
    std::fill(remaining_short.begin(), remaining_short.begin() + static_cast<std::ptrdiff_t>(m),
              kForbidden);
    std::size_t num_remaining = m, num_final = 0;
    const auto pool = [&](int col) {  // a dummy column joins the scan
      pooled[static_cast<std::size_t>(col)] = 1;
      remaining[num_remaining] = col, remaining_v[num_remaining] = v[static_cast<std::size_t>(col)];
      remaining_short[num_remaining++] = kForbidden;
    };
    if (dummy > 0) std::fill(pooled.begin() + static_cast<std::ptrdiff_t>(m), pooled.end(), 0);
    scanned_rows.clear(), scanned_at.clear();
    double min_val = 0, slack_at = 0;
    int slack_entry = -1;  // the parked column through which the slack rows were reached
    std::size_t i = start;
    bool scan_row = true;
    int sink = -1;
    while (sink < 0) {
      double lowest = kForbidden;
      std::size_t index = t;
      // Ties go to the first free column in scan order, so that paths stay short and results
      // are deterministic.
      bool lowest_free = false;
      if (scan_row) {
        scanned_rows.push_back(static_cast<int>(i)), scanned_at.push_back(min_val);
        const double* row = c + i * m;
        const double base = min_val - u[i];
        if (dummy > 0) {
          if (!pooled[m + i]) pool(static_cast<int>(m + i));
          const int own_dummy = static_cast<int>(m + i);
          for (std::size_t k = 0; k < num_remaining; ++k) {
            const int j = remaining[k];
            const double cij =
                j < static_cast<int>(m) ? row[j] : (j == own_dummy ? dummy : kForbidden);
            double sj = remaining_short[k];
            const double r = base + cij - remaining_v[k];
            if (r < sj) pred[j] = static_cast<int>(i), remaining_short[k] = sj = r;
            if (sj < lowest || (sj == lowest && !lowest_free && row_of[j] < 0))
              lowest = sj, index = k, lowest_free = row_of[j] < 0;
          }
        } else {
          for (std::size_t k = 0; k < num_remaining; ++k) {
            const int j = remaining[k];
            double sj = remaining_short[k];
            const double r = base + row[j] - remaining_v[k];
            if (r < sj) pred[j] = static_cast<int>(i), remaining_short[k] = sj = r;
            if (sj < lowest || (sj == lowest && !lowest_free && row_of[j] < 0))
              lowest = sj, index = k, lowest_free = row_of[j] < 0;
          }
        }
      } else {
        for (std::size_t k = 0; k < num_remaining; ++k) {
          const int j = remaining[k];
          const double sj = remaining_short[k];
          if (sj < lowest || (sj == lowest && !lowest_free && row_of[j] < 0))
            lowest = sj, index = k, lowest_free = row_of[j] < 0;
        }
      }
      if (index == t || lowest == kForbidden) return false;  // potentials untouched: still valid
      min_val = lowest;
      const int j = remaining[index];
      final_cols[num_final] = j, final_short[num_final++] = lowest;
      --num_remaining;
      remaining[index] = remaining[num_remaining], remaining_v[index] = remaining_v[num_remaining];
      remaining_short[index] = remaining_short[num_remaining];
      scan_row = false;
      if (row_of[j] >= 0) {
        i = static_cast<std::size_t>(row_of[j]);
        scan_row = true;
      } else if (!slack_rows_busy || v[j] < slack) {
        sink = j;
      } else if (slack_entry < 0) {
        // A parked column: continue through the slack rows, which reach every column.
        slack_entry = j, slack_at = min_val;
        if (dummy > 0)  // the slack rows reach the dummies of unscanned rows too
          for (std::size_t r = 0; r < n; ++r)
            if (!pooled[m + r]) pool(static_cast<int>(m + r));
        for (std::size_t k = 0; k < num_remaining; ++k) {
          const double r = min_val + slack - remaining_v[k];
          if (r < remaining_short[k]) pred[remaining[k]] = kSlack, remaining_short[k] = r;
        }
      }
    }
    u[start] += min_val;
    for (std::size_t k = 1; k < scanned_rows.size(); ++k)  // each reached at its column's length
      u[scanned_rows[k]] += min_val - scanned_at[k];
    if (slack_entry >= 0) slack -= min_val - slack_at;
    for (std::size_t k = 0; k < num_final; ++k) v[final_cols[k]] -= min_val - final_short[k];
    int j = sink;
    while (true) {
      int r = pred[j];
      if (r == kSlack) {
        // A slack row leaves slack_entry for j: j is now free (parked), and the path goes on
        // from slack_entry. The slack hop may sit anywhere on the path, but only once.
        row_of[j] = -1;
        j = slack_entry;
        r = pred[j];
      }
      row_of[j] = r;
      const int prev = col_of[r];
      col_of[r] = j;
      if (static_cast<std::size_t>(r) == start) break;
      j = prev;
    }
    return true;
  }
};

IncrementalAssignment::IncrementalAssignment(CostMatrix costs, AssignmentMode mode)
    : IncrementalAssignment(std::move(costs), mode, nullptr) {}

IncrementalAssignment::IncrementalAssignment(const CostMatrix* borrowed, AssignmentMode mode)
    : IncrementalAssignment(CostMatrix{}, mode, borrowed) {}

IncrementalAssignment::IncrementalAssignment(CostMatrix costs, AssignmentMode mode,
                                             const CostMatrix* borrowed)
    : state_(std::make_unique<State>()) {
  const CostMatrix& m = borrowed ? *borrowed : costs;
  check_entries(m);
  if (mode == AssignmentMode::Full && m.rows > m.cols)
    throw std::invalid_argument("IncrementalAssignment in Full mode needs rows <= cols");
  State& s = *state_;
  s.n = m.rows, s.m = m.cols;
  s.dummy = mode == AssignmentMode::Maximum ? dummy_cost_for(m) : 0;
  if (borrowed) {
    s.c = borrowed->cost.data();  // read in place until an edit copies it
  } else {
    s.owned = std::move(costs.cost);
    s.c = s.owned.data();
  }
  const std::size_t total = s.m + (s.dummy > 0 ? s.n : 0);
  s.u.assign(s.n, 0), s.v.assign(total, 0);
  s.row_of.assign(total, -1), s.col_of.assign(s.n, -1), s.pred.assign(total, -1);
  s.final_cols.assign(total, 0), s.final_short.assign(total, 0);
  s.pooled.assign(total, 0);
}

IncrementalAssignment::~IncrementalAssignment() = default;
IncrementalAssignment::IncrementalAssignment(IncrementalAssignment&&) noexcept = default;
IncrementalAssignment& IncrementalAssignment::operator=(IncrementalAssignment&&) noexcept = default;
double IncrementalAssignment::cost(std::size_t r, std::size_t c) const {
  return state_->c[r * state_->m + c];
}
std::size_t IncrementalAssignment::searches() const {
  return state_->searches;
}

void IncrementalAssignment::set_cost(std::size_t r, std::size_t c, double value) {
  if (std::isnan(value) || value == -kForbidden) throw std::invalid_argument("cost is NaN or -inf");
  State& s = *state_;
  // Keep the dummy above any saving a matching could make: raise it (and re-settle) if needed.
  if (s.dummy > 0 && value != kForbidden &&
      2 * std::fabs(value) * static_cast<double>(s.n + 1) >= s.dummy) {
    s.dummy = std::min(std::numeric_limits<double>::max(),
                       4 * std::fabs(value) * static_cast<double>(s.n + 1));
    if (s.started)
      for (std::size_t r2 = 0; r2 < s.n; ++r2) s.change_cost(r2, s.m + r2, s.dummy);
  }
  if (s.owned.empty() && s.n * s.m > 0)
    s.owned.assign(s.c, s.c + s.n * s.m), s.c = s.owned.data();  // copy on write
  double& slot = s.owned[r * s.m + c];
  if (slot == value) return;
  slot = value;
  s.change_cost(r, c, value);
}

Assignment IncrementalAssignment::solve() {
  State& s = *state_;
  if (!s.started) {
    s.started = true;
    if (s.m > 0) s.greedy_start();
  }
  if (!augment_free_rows(s)) return empty_assignment(s.n, s.m, AssignmentStatus::Infeasible);
  return assignment_of(s);
}

Assignment solve_assignment(const CostMatrix& costs, AssignmentMode mode) {
  check_entries(costs);
  if (costs.rows == 0 || costs.cols == 0)
    return empty_assignment(costs.rows, costs.cols, AssignmentStatus::Ok);
  // Augment over the smaller side in Full mode; Maximum mode keeps rows as the side to cover.
  if (mode == AssignmentMode::Full && costs.rows > costs.cols) {
    CostMatrix t{costs.cols, costs.rows, std::vector<double>(costs.cost.size())};
    for (std::size_t r = 0; r < costs.rows; ++r)
      for (std::size_t c = 0; c < costs.cols; ++c) t.at(c, r) = costs.at(r, c);
    Assignment a = IncrementalAssignment(std::move(t), mode).solve();
    std::swap(a.col_of_row, a.row_of_col);
    std::swap(a.row_potential, a.col_potential);
    if (a.status != AssignmentStatus::Ok) {
      a.col_of_row.assign(costs.rows, -1), a.row_of_col.assign(costs.cols, -1);
    }
    return a;
  }
  return IncrementalAssignment(&costs, mode).solve();  // reads the caller's matrix, no copy
}

}  // namespace nanoplan::matching
