#pragma once
// What the dense and the sparse solver share around their searches: the loop that augments every
// free row (with the slack rows' 'busy' rule) and the result they hand out. A solver state
// provides n, m, u, slack, col_of, edited, count_truly_free(), augment(row, busy),
// matched_cost(row, col) and col_v(col).

#include <nanoplan/matching/hungarian.hpp>

#include <cstddef>

namespace nanoplan::matching {

/// Nothing matched, every potential 0, with `status`.
inline Assignment empty_assignment(std::size_t rows, std::size_t cols, AssignmentStatus status) {
  Assignment out;
  out.status = status;
  out.col_of_row.assign(rows, -1), out.row_of_col.assign(cols, -1);
  out.row_potential.assign(rows, 0), out.col_potential.assign(cols, 0);
  return out;
}

/// Never stops augment_free_rows early.
struct NeverStop {
  bool operator()(std::size_t /*free_rows*/) const { return false; }
};

/// Augments every free row of `s`; false when one cannot be covered (Full mode). Before each
/// search `stop(free rows left)` may end the loop early, with every invariant kept and the rows
/// left free (true is returned then).
template <class State, class Stop = NeverStop>
bool augment_free_rows(State& s, Stop stop = {}) {
  std::size_t free_rows = 0, truly_free = s.edited ? s.count_truly_free() : 0;
  for (std::size_t r = 0; r < s.n; ++r) free_rows += s.col_of[r] < 0;
  for (std::size_t r = 0; r < s.n; ++r) {
    if (s.col_of[r] >= 0) continue;
    if (stop(free_rows)) return true;
    // With as many truly free columns as free rows, every other free column is held by a slack
    // row; otherwise any free column at the slack level can end a path.
    if (!s.augment(r, truly_free >= free_rows)) return false;
    --free_rows;
    if (truly_free > 0) truly_free = s.count_truly_free();
  }
  s.edited = false;
  return true;
}

/// The matching of `s` over its real columns (a dummy column means uncovered), its cost, and the
/// usual rectangular duals: shifted by the slack level so that free columns sit at 0 and every
/// v <= 0 (the sums u + v are unchanged).
template <class State>
Assignment assignment_of(const State& s) {
  Assignment out = empty_assignment(s.n, s.m, AssignmentStatus::Ok);
  for (std::size_t r = 0; r < s.n; ++r) {
    const int c = s.col_of[r];
    if (c < 0 || static_cast<std::size_t>(c) >= s.m) continue;
    out.col_of_row[r] = c, out.row_of_col[static_cast<std::size_t>(c)] = static_cast<int>(r);
    out.cost += s.matched_cost(r, static_cast<std::size_t>(c));
    ++out.matched;
  }
  for (std::size_t r = 0; r < s.n; ++r) out.row_potential[r] = s.u[r] + s.slack;
  for (std::size_t c = 0; c < s.m; ++c) out.col_potential[c] = s.col_v(c) - s.slack;
  return out;
}

}  // namespace nanoplan::matching
