// The sparse twin of hungarian.cpp: the same potentials, slack rows and dummy columns (see the
// comment on IncrementalAssignment::State there for the invariants), with Dijkstra over an indexed
// binary heap of the columns a search has reached instead of a scan of all of them.
#include "free_rows.hpp"

#include <nanoplan/matching/sparse.hpp>

#include <algorithm>
#include <cmath>
#include <limits>
#include <stdexcept>

namespace nanoplan::matching {

struct SparseAssignment::State {
  static constexpr int kSlack = -2;
  // level_free_columns: from this many free rows (and a quarter of all), with this many edges
  // new since the last solve per free row.
  static constexpr std::size_t kLevelFromRows = 256, kLevelFromEdges = 512;
  // restart_if_slow: from this many edges read per edge of the graph, with an auction of at most
  // this many times the searches' reads, in at most this many phases.
  static constexpr std::size_t kRestartReads = 32, kAuctionReads = 8;
  static constexpr int kAuctionPhases = 40;
  std::size_t n = 0, m = 0;
  bool maximum = false;
  double dummy = 0;  // cost of a row's private 'uncovered' column m + r (Maximum mode)
  double slack = 0;
  bool started = false;
  bool edited = false;
  bool warm = false;  // start_from gave the column potentials
  std::size_t searches = 0, edge_count = 0;
  std::size_t edges_read = 0;  // by the searches of the current solve (restart_if_slow)
  bool restarted = false;      // the current solve has tried the auction
  std::size_t auctions = 0, restarts = 0;
  std::size_t fresh_edges = 0;  // edges added since the last solve (level_free_columns)
  std::vector<std::vector<RowEdge>> adj;
  // The potentials apart: most relaxations read a column's potential only, to find it beyond
  // the sink bound (lattice 5,000's first guided solve: 87 % of them), and those of every column
  // stay in cache where the rest would not.
  std::vector<double> v;
  // Everything else a search touches per column, together: one cache line per visit.
  struct Column {
    double dist = 0;         // reduced distance in the current search
    unsigned reached = 0;    // search stamp: dist valid
    unsigned finalized = 0;  // search stamp: dist final
    int pred = -1;           // row the search reached it from (kSlack: the slack rows)
    int row_of = -1;         // matched row, or -1
  };
  std::vector<Column> col;
  std::vector<double> u, u_mark;
  std::vector<int> col_of, finals, scanned, parked;
  std::vector<int> edge_at;  // set_costs: each column's place in the row being edited, else -1
  unsigned stamp = 0;
  // The current search's least distance of a column that would end it, and whether only free
  // columns below the slack level do (see augment).
  double sink_bound = 0;
  bool sinks_below_slack = false;

  // The search's frontier: reached, not yet final columns in an indexed binary heap (one entry
  // per column, its key lowered in place), least (dist, taken, index) on top: ties go to free
  // columns first, then to the lower index.
  std::vector<int> heap, heap_pos;  // heap_pos[j]: j's place in heap, -1 when not in it
  bool before(int a, int b) const {
    const Column &x = col[static_cast<std::size_t>(a)], &y = col[static_cast<std::size_t>(b)];
    if (x.dist != y.dist) return x.dist < y.dist;
    const bool xt = x.row_of >= 0, yt = y.row_of >= 0;
    if (xt != yt) return yt;
    return a < b;
  }
  void sift_up(std::size_t k) {
    const int j = heap[k];
    while (k > 0) {
      const std::size_t parent = (k - 1) / 2;
      if (!before(j, heap[parent])) break;
      heap[k] = heap[parent];
      heap_pos[static_cast<std::size_t>(heap[k])] = static_cast<int>(k);
      k = parent;
    }
    heap[k] = j;
    heap_pos[static_cast<std::size_t>(j)] = static_cast<int>(k);
  }
  void sift_down(std::size_t k) {
    const int j = heap[k];
    const std::size_t size = heap.size();
    while (true) {
      std::size_t child = 2 * k + 1;
      if (child >= size) break;
      if (child + 1 < size && before(heap[child + 1], heap[child])) ++child;
      if (!before(heap[child], j)) break;
      heap[k] = heap[child];
      heap_pos[static_cast<std::size_t>(heap[k])] = static_cast<int>(k);
      k = child;
    }
    heap[k] = j;
    heap_pos[static_cast<std::size_t>(j)] = static_cast<int>(k);
  }

  std::size_t total() const { return col.size(); }
  double col_v(std::size_t j) const { return v[j]; }
  // The cost of edge (r, j), kForbidden when absent (assignment_of asks for the matched ones).
  double matched_cost(std::size_t r, std::size_t j) const {
    for (const RowEdge& e : adj[r])
      if (e.col == static_cast<int>(j)) return e.cost;
    return kForbidden;
  }

  // Each row's potential the least reduced cost c - v of its edges (v = 0 unless start_from
  // gave it), and the column of that edge unless another row took it first.
  void greedy_start() {
    for (std::size_t r = 0; r < n; ++r) {
      double best = maximum ? dummy - v[m + r] : kForbidden;
      int arg = maximum ? static_cast<int>(m + r) : -1;
      for (const RowEdge& e : adj[r]) {
        const double h = e.cost - v[e.col];
        if (h < best || (h == best && e.col < arg)) best = h, arg = e.col;
      }
      if (arg < 0) continue;
      u[r] = best;
      if (col[arg].row_of < 0) col[arg].row_of = static_cast<int>(r), col_of[r] = arg;
    }
  }

  // Jonker and Volgenant's augmenting row reduction, run on the free rows after greedy_start: a
  // free row takes the column of its least reduced cost c - v, whose v drops by the gap to the
  // second least (so the row's potential is that second value and stays feasible), and the row it
  // displaces tries next. Each step scans one row, where a search would scan many; the rows still
  // free afterwards are left to augment(). Potentials stay feasible and matched edges tight.
  void reduce_rows() {
    std::vector<int> todo;
    for (std::size_t r = 0; r < n; ++r)
      if (col_of[r] < 0) todo.push_back(static_cast<int>(r));
    for (int pass = 0; pass < 2 && !todo.empty(); ++pass) {
      std::vector<int> next;
      std::size_t budget = 4 * todo.size() + 16;  // displacements may cycle on ties: bounded
      for (std::size_t q = 0; q < todo.size(); ++q) {
        const int i = todo[q];
        if (col_of[i] >= 0) continue;
        double best = kForbidden, second = kForbidden;
        int j1 = -1, j2 = -1;
        auto consider = [&](int j, double c) {
          const double h = c - v[j];
          if (h < best)
            second = best, j2 = j1, best = h, j1 = j;
          else if (h < second)
            second = h, j2 = j;
        };
        for (const RowEdge& e : adj[i]) consider(e.col, e.cost);
        if (maximum) consider(static_cast<int>(m + i), dummy);
        if (j1 < 0) continue;
        if (best < second && second != kForbidden) {
          v[j1] -= second - best;
          u[i] = second;
        } else {
          if (best == second && col[j1].row_of >= 0 && j2 >= 0 && col[j2].row_of < 0) j1 = j2;
          u[i] = best;
        }
        const int prev = col[j1].row_of;
        col[j1].row_of = i, col_of[i] = j1;
        if (prev >= 0) {
          col_of[prev] = -1;
          if (budget > 0)
            --budget, todo.push_back(prev);
          else
            next.push_back(prev);
        }
      }
      todo.swap(next);
    }
  }

  // After a solve from start_from's potentials: a column no row took may sit below the slack
  // level, where the slack rows do not hold it. Each is raised to that level, and each row whose
  // edge to it would then undercut the row's potential lowers it and is freed, as change_cost
  // does; the next augmentation restores the optimum with the invariants of a warm re-solve.
  void park_free_columns() {
    std::vector<char> raised(total(), 0);
    bool any = false;
    for (std::size_t j = 0; j < total(); ++j)
      if (col[j].row_of < 0 && v[j] < slack) v[j] = slack, raised[j] = 1, any = true;
    if (!any) return;
    auto loosen = [&](std::size_t r, double cost) {
      if (u[r] + slack > cost) u[r] = cost - slack, unmatch(r);
    };
    for (std::size_t r = 0; r < n; ++r) {
      for (const RowEdge& e : adj[r])
        if (raised[static_cast<std::size_t>(e.col)]) loosen(r, e.cost);
      if (maximum && raised[m + r]) loosen(r, dummy);
    }
  }

  // Many rows free at once, each given many edges since the last solve (FindPaths' rows, which
  // reach every object; not rows grown a few edges a round by a certificate, as the travel
  // bound's are, whose searches it made longer):
  // their cheapest columns are the same few when the costs are nearly a sum of a row's and a
  // column's part (paths through one gap), and with the free columns at one level each search
  // finalises every matched column cheaper than the first free one, a third of all rows in the
  // corridor. Each free column is lowered by the amount its least reduced cost from a free row
  // falls short of the largest such: those costs are then equal, and a search meets a free
  // column at once. Only potentials fall, so all stays feasible; a column left free below the
  // slack level is parked after the solve (park_free_columns). True when it changed one.
  bool level_free_columns() {
    std::size_t free_rows = 0;
    for (std::size_t r = 0; r < n; ++r) free_rows += col_of[r] < 0;
    if (free_rows < std::max<std::size_t>(kLevelFromRows, n / 4) ||
        fresh_edges < free_rows * kLevelFromEdges)
      return false;
    std::vector<double> least(m, std::numeric_limits<double>::infinity());
    for (std::size_t r = 0; r < n; ++r) {
      if (col_of[r] >= 0) continue;
      for (const RowEdge& e : adj[r]) {
        const Column& c = col[static_cast<std::size_t>(e.col)];
        if (c.row_of < 0) least[e.col] = std::min(least[e.col], e.cost - u[r] - v[e.col]);
      }
    }
    double highest = -std::numeric_limits<double>::infinity();
    for (double h : least)
      if (std::isfinite(h)) highest = std::max(highest, h);
    bool changed = false;
    for (std::size_t j = 0; j < m; ++j)
      if (std::isfinite(least[j]) && least[j] < highest) v[j] -= highest - least[j], changed = true;
    if (changed) edited = true;
    return changed;
  }

  void unmatch(std::size_t r) {
    const int j = col_of[r];
    if (j < 0) return;
    col_of[r] = -1, col[j].row_of = -1;
    edited = true;
  }

  void change_cost(std::size_t r, std::size_t j, double value) {
    if (!started) return;
    if (col_of[r] == static_cast<int>(j)) unmatch(r);
    if (value != kForbidden && u[r] + v[j] > value) {
      u[r] = value - v[j];
      unmatch(r);
    }
  }

  // A column reached farther than a column that ends the search (a sink) would leave the heap
  // only after that sink: the search never finalises it, so it need not enter the heap. If a
  // later row reaches it nearer, it enters then with that distance and row, as it would have.
  // Only columns at or below sink_bound are inserted; ties still enter, so the pop order of
  // every column that is finalised, hence the search, is unchanged.
  void relax(int j, double d, int from) {
    if (d > sink_bound) return;
    Column& c = col[static_cast<std::size_t>(j)];
    if (c.finalized == stamp) return;
    if (c.reached == stamp) {
      if (!(d < c.dist)) return;
      c.dist = d, c.pred = from;
      sift_up(static_cast<std::size_t>(heap_pos[static_cast<std::size_t>(j)]));
    } else {
      c.reached = stamp, c.dist = d, c.pred = from;
      heap.push_back(j);
      sift_up(heap.size() - 1);
    }
    if (c.row_of < 0 && (!sinks_below_slack || v[j] < slack)) sink_bound = d;
  }

  void scan_row(std::size_t i, double min_val) {
    scanned.push_back(static_cast<int>(i));
    edges_read += adj[i].size();
    const double base = min_val - u[i];
    for (const RowEdge& e : adj[i]) relax(e.col, base + e.cost - v[e.col], static_cast<int>(i));
    if (maximum) relax(static_cast<int>(m + i), base + dummy - v[m + i], static_cast<int>(i));
  }

  // The next final column of the search, or -1 when the heap is empty.
  int pop_final() {
    if (heap.empty()) return -1;
    const int top = heap.front();
    heap_pos[static_cast<std::size_t>(top)] = -1;
    heap.front() = heap.back();
    heap.pop_back();
    if (!heap.empty()) sift_down(0);
    col[static_cast<std::size_t>(top)].finalized = stamp;
    finals.push_back(top);
    return top;
  }

  // One Dijkstra from row `start` over reduced costs, its potential update and augmentation.
  bool augment(std::size_t start, bool slack_rows_busy) {
    ++searches;
    if (++stamp == 0) {  // wrapped: clear the stamps once
      for (Column& c : col) c.reached = c.finalized = 0;
      stamp = 1;
    }
    for (int j : heap) heap_pos[static_cast<std::size_t>(j)] = -1;  // a search that gave up
    heap.clear();
    if (heap_pos.size() != total()) heap_pos.assign(total(), -1);
    finals.clear(), scanned.clear();
    sink_bound = std::numeric_limits<double>::infinity();
    sinks_below_slack = slack_rows_busy;
    double min_val = 0, slack_at = 0;
    int slack_entry = -1, sink = -1;
    scan_row(start, 0);
    while (sink < 0) {
      const int j = pop_final();
      if (j < 0) return false;  // potentials untouched: still valid
      min_val = col[j].dist;
      if (col[j].row_of >= 0) {
        scan_row(static_cast<std::size_t>(col[j].row_of), min_val);
      } else if (!slack_rows_busy || v[j] < slack) {
        sink = j;
      } else if (slack_entry < 0) {
        // A parked column: continue through the slack rows, which reach every column. The other
        // parked columns they reach (at this same distance: their v is the slack level) are
        // dead ends, neither sinks nor matched; they only follow the slack level, below. Left
        // out of the heap: with every row covered by few columns the dummies are parked, and
        // each such search would otherwise pop all of them.
        slack_entry = j, slack_at = min_val;
        parked.clear();
        for (std::size_t jj = 0; jj < total(); ++jj)
          if (col[jj].row_of < 0 && !(v[jj] < slack))
            parked.push_back(static_cast<int>(jj));
          else
            relax(static_cast<int>(jj), min_val + slack - v[jj], kSlack);
      }
    }
    u[start] += min_val;
    for (int r : scanned)
      if (static_cast<std::size_t>(r) != start) u[r] += min_val - col[col_of[r]].dist;
    if (slack_entry >= 0) slack -= min_val - slack_at;
    for (int j : finals) v[j] -= min_val - col[j].dist;
    for (int j = sink;;) {
      int r = col[j].pred;
      if (r == kSlack) {
        col[j].row_of = -1;
        j = slack_entry;
        r = col[j].pred;
      }
      col[j].row_of = r;
      const int prev = col_of[r];
      col_of[r] = j;
      if (static_cast<std::size_t>(r) == start) break;
      j = prev;
    }
    // A free column the slack rows reached is parked: its v equals the new slack level, which
    // rounding may have missed by an ulp. Snap it, or it would count as truly free and steer
    // later searches away from the columns that really are.
    if (slack_entry >= 0) {
      for (int jj : finals)
        if (col[jj].row_of < 0 && col[jj].pred == kSlack) v[jj] = slack;
      for (int jj : parked)
        if (col[jj].row_of < 0) v[jj] = slack;
    }
    return true;
  }

  // Bertsekas' auction with epsilon scaling over the current edges: column prices that leave
  // every row within epsilon (finally 1e-9 of the largest cost over n) of its cheapest column,
  // each bid a scan of one row. In Maximum mode a row's dummy costs at most twice the largest
  // cost here: at its true height, rows short of candidates bid prices up to it, millions of
  // bids (cups 5,000); the searches from the prices repair such rows. Empty when it would read
  // more than `budget` edges or run out of phases (a row nothing can take, a long price war), or
  // a price leaves the doubles.
  std::vector<double> auction_prices(std::size_t budget) const {
    double largest = 0;
    for (std::size_t r = 0; r < n; ++r)
      for (const RowEdge& e : adj[r]) largest = std::max(largest, std::fabs(e.cost));
    if (!(largest > 0) || !std::isfinite(2 * largest)) return {};
    const double own = maximum ? std::min(dummy, 2 * largest) : kForbidden;
    const double last = largest * 1e-9 / static_cast<double>(n);
    std::vector<double> price(total(), 0);
    std::vector<int> owner(total(), -1), queue;
    double eps = largest / 4;
    for (int phase = 0; phase < kAuctionPhases; ++phase, eps = std::max(eps / 6, last)) {
      std::fill(owner.begin(), owner.end(), -1);
      queue.resize(n);
      for (std::size_t r = 0; r < n; ++r) queue[r] = static_cast<int>(r);
      for (std::size_t q = 0; q < queue.size(); ++q) {
        const int r = queue[q];
        const std::size_t row_reads = adj[static_cast<std::size_t>(r)].size() + 1;
        if (row_reads > budget) return {};
        budget -= row_reads;
        double best = kForbidden, second = kForbidden;
        int arg = -1;
        const auto consider = [&](int j, double c) {
          const double h = c + price[static_cast<std::size_t>(j)];
          if (h < best)
            second = best, best = h, arg = j;
          else if (h < second)
            second = h;
        };
        for (const RowEdge& e : adj[static_cast<std::size_t>(r)]) consider(e.col, e.cost);
        if (maximum) consider(static_cast<int>(m) + r, own);
        if (arg < 0) return {};
        double& p = price[static_cast<std::size_t>(arg)];
        p += (second == kForbidden ? 0 : second - best) + eps;
        if (!std::isfinite(p)) return {};
        const int prev = owner[static_cast<std::size_t>(arg)];
        owner[static_cast<std::size_t>(arg)] = r;
        if (prev >= 0) queue.push_back(prev);
      }
      if (eps <= last) {
        price.resize(m);
        return price;
      }
    }
    return {};
  }

  // Long augmenting paths (a corridor's squared costs, paths through one gap: 914,000 rows
  // scanned by 1,852 searches, 3.4 s) are a poor start, not a hard optimum: from auction prices
  // the searches stay short (the same solve: 3 searches, 0.5 s with the auction). So when the
  // searches of a solve have read 32 times the graph's edges while more than half the rows they
  // began with are still free, and those were a quarter of all at least (a restart drops every
  // row's match: cups 5,000's last 200 searches are long, but the prices leave 668 rows to
  // search), the matching is dropped once and the rows start again from the prices, as from
  // start_from's potentials; the optimum over the edges is the same. False when
  // the auction gave up or its start would leave more rows free than there are now (the
  // searches then go on as they were).
  bool restart_if_slow(std::size_t free_rows, std::size_t free_at_start, std::size_t read_before) {
    const std::size_t read = edges_read - read_before;
    if (restarted || read <= kRestartReads * edge_count || 2 * free_rows <= free_at_start ||
        4 * free_at_start < n)
      return false;
    restarted = true;
    ++auctions;
    const std::vector<double> price = auction_prices(kAuctionReads * read);
    if (price.empty()) return false;
    const Snapshot before = snapshot();
    for (std::size_t j = 0; j < total(); ++j) col[j].row_of = -1, v[j] = j < m ? -price[j] : 0;
    std::fill(u.begin(), u.end(), 0), std::fill(col_of.begin(), col_of.end(), -1);
    slack = 0, edited = false;
    greedy_start();
    reduce_rows();
    std::size_t left = 0;
    for (std::size_t r = 0; r < n; ++r) left += col_of[r] < 0;
    if (left < free_rows) return ++restarts, true;
    restore(before);  // the prices leave more to search than the searches did (cups)
    return false;
  }

  // What a restart replaces, to put back when it would not pay.
  struct Snapshot {
    std::vector<double> u, v;
    std::vector<int> col_of, row_of;
    double slack = 0;
    bool edited = false;
  };
  Snapshot snapshot() const {
    Snapshot out{u, v, col_of, std::vector<int>(total()), slack, edited};
    for (std::size_t j = 0; j < total(); ++j) out.row_of[j] = col[j].row_of;
    return out;
  }
  void restore(const Snapshot& k) {
    u = k.u, v = k.v, col_of = k.col_of, slack = k.slack, edited = k.edited;
    for (std::size_t j = 0; j < total(); ++j) col[j].row_of = k.row_of[j];
  }

  // augment_free_rows, watched by restart_if_slow; after a restart the columns left below the
  // slack level are parked and the rows that frees searched, as after start_from.
  bool augment_rows() {
    std::size_t free_at_start = 0;
    for (std::size_t r = 0; r < n; ++r) free_at_start += col_of[r] < 0;
    const std::size_t read_before = edges_read;
    bool restart = false;
    const bool covered = augment_free_rows(*this, [&](std::size_t free_rows) {
      return restart = restart_if_slow(free_rows, free_at_start, read_before);
    });
    if (!restart) return covered;
    const bool all = augment_free_rows(*this);
    park_free_columns();
    u_mark.clear();  // every potential moved: every row counts as raised
    return all && augment_free_rows(*this);
  }

  std::size_t count_truly_free() const {
    std::size_t k = 0;
    for (std::size_t j = 0; j < total(); ++j) k += col[j].row_of < 0 && v[j] < slack;
    return k;
  }
};

SparseAssignment::SparseAssignment(std::size_t rows, std::size_t cols, AssignmentMode mode)
    : state_(std::make_unique<State>()) {
  if (mode == AssignmentMode::Full && rows > cols)
    throw std::invalid_argument("SparseAssignment in Full mode needs rows <= cols");
  State& s = *state_;
  s.n = rows, s.m = cols;
  s.maximum = mode == AssignmentMode::Maximum;
  s.dummy = 0;  // set by the first nonzero cost (or reserve_cost), else 1 at the first solve
  s.adj.resize(rows);
  const std::size_t total = cols + (s.maximum ? rows : 0);
  s.col.assign(total, State::Column{});
  s.v.assign(total, 0);
  s.u.assign(rows, 0), s.col_of.assign(rows, -1);
}

SparseAssignment::~SparseAssignment() = default;
SparseAssignment::SparseAssignment(SparseAssignment&&) noexcept = default;
SparseAssignment& SparseAssignment::operator=(SparseAssignment&&) noexcept = default;

std::size_t SparseAssignment::rows() const {
  return state_->n;
}
std::size_t SparseAssignment::cols() const {
  return state_->m;
}
std::size_t SparseAssignment::edges() const {
  return state_->edge_count;
}
std::size_t SparseAssignment::searches() const {
  return state_->searches;
}
std::pair<std::size_t, std::size_t> SparseAssignment::auction_restarts() const {
  return {state_->auctions, state_->restarts};
}
const std::vector<SparseAssignment::RowEdge>& SparseAssignment::row_edges(std::size_t r) const {
  return state_->adj.at(r);
}

void SparseAssignment::reserve_cost(double largest) {
  State& s = *state_;
  // Keep the dummy above any saving a matching could make: raise it (and re-settle) if needed.
  // Relative to the costs, not by an absolute margin: costs of 1e-200 must not drown in it.
  const double need = 2 * std::fabs(largest) * static_cast<double>(s.n + 1);
  if (!s.maximum || !(need > 0) || need < s.dummy) return;
  s.dummy = std::min(std::numeric_limits<double>::max(), 2 * need);
  if (s.started)
    for (std::size_t r = 0; r < s.n; ++r) s.change_cost(r, s.m + r, s.dummy);
}

void SparseAssignment::start_from(const std::vector<double>& col_potentials) {
  State& s = *state_;
  if (s.started || col_potentials.size() != s.m)
    throw std::invalid_argument(
        "SparseAssignment::start_from: solved already, or not one per column");
  for (double v : col_potentials)
    if (!std::isfinite(v) || v > 0)
      throw std::invalid_argument(
          "SparseAssignment::start_from: a potential is not finite and <= 0");
  for (std::size_t j = 0; j < s.m; ++j) s.v[j] = col_potentials[j];
  s.warm = true;
}

void SparseAssignment::mark_row_potentials() {
  state_->u_mark = state_->u;
}

std::vector<std::size_t> SparseAssignment::raised_rows() const {
  const State& s = *state_;
  std::vector<std::size_t> out;
  for (std::size_t r = 0; r < s.n; ++r)
    if (s.u_mark.empty() || s.u[r] > s.u_mark[r]) out.push_back(r);
  return out;
}

double SparseAssignment::cost(std::size_t r, std::size_t c) const {
  if (r >= state_->n) throw std::out_of_range("SparseAssignment: row out of range");
  return state_->matched_cost(r, c);
}

void SparseAssignment::set_cost(std::size_t r, std::size_t c, double value) {
  State& s = *state_;
  if (r >= s.n || c >= s.m) throw std::invalid_argument("SparseAssignment: edge out of range");
  if (std::isnan(value) || value == -kForbidden) throw std::invalid_argument("cost is NaN or -inf");
  if (value != kForbidden) reserve_cost(value);
  auto& row = s.adj[r];
  auto it = std::find_if(row.begin(), row.end(),
                         [c](const RowEdge& e) { return e.col == static_cast<int>(c); });
  if (it == row.end()) {
    if (value == kForbidden) return;
    row.push_back(RowEdge{static_cast<int>(c), value});
    ++s.edge_count, ++s.fresh_edges;
  } else {
    if (it->cost == value) return;
    if (value == kForbidden) {
      row.erase(it);
      --s.edge_count;
    } else {
      it->cost = value;
    }
  }
  s.change_cost(r, c, value);
}

void SparseAssignment::set_costs(std::size_t r, const std::vector<std::pair<int, double>>& costs) {
  State& s = *state_;
  if (r >= s.n) throw std::invalid_argument("SparseAssignment: edge out of range");
  std::vector<int>& at = s.edge_at;  // a column's place in the row, -1 absent, -2 in `costs`
  if (at.size() != s.m) at.assign(s.m, -1);
  bool valid = true;
  for (const auto& [c, value] : costs) {
    valid = valid && c >= 0 && static_cast<std::size_t>(c) < s.m && !std::isnan(value) &&
            value != -kForbidden && at[static_cast<std::size_t>(c)] == -1;
    if (!valid) break;
    at[static_cast<std::size_t>(c)] = -2;
  }
  for (const auto& [c, value] : costs)
    if (c >= 0 && static_cast<std::size_t>(c) < s.m) at[static_cast<std::size_t>(c)] = -1;
  if (!valid)
    throw std::invalid_argument(
        "SparseAssignment::set_costs: column out of range or twice, cost NaN or -inf");
  // Each edit as set_cost makes it: the dummy raised by each cost in turn, an edge re-costed in
  // place, appended, or erased (marked, then the row compacted in order). change_cost only
  // lowers u[r] and unmatches, so calling it for each changed edge after the row's edits leaves
  // the state that calling it after each edit leaves.
  auto& row = s.adj[r];
  for (std::size_t k = 0; k < row.size(); ++k) at[static_cast<std::size_t>(row[k].col)] = int(k);
  std::vector<std::pair<int, double>> changed;
  bool erased = false;
  for (const auto& [c, value] : costs) {
    if (value != kForbidden) reserve_cost(value);
    const int k = at[static_cast<std::size_t>(c)];
    if (k < 0) {
      if (value == kForbidden) continue;
      row.push_back(RowEdge{c, value});
      ++s.edge_count, ++s.fresh_edges;
    } else {
      RowEdge& e = row[static_cast<std::size_t>(k)];
      if (e.cost == value) continue;
      e.cost = value;  // kForbidden marks it for erasing
      if (value == kForbidden) erased = true, --s.edge_count;
    }
    changed.emplace_back(c, value);
  }
  for (const RowEdge& e : row) at[static_cast<std::size_t>(e.col)] = -1;
  if (erased)
    row.erase(std::remove_if(row.begin(), row.end(),
                             [](const RowEdge& e) { return e.cost == kForbidden; }),
              row.end());
  for (const auto& [c, value] : changed) s.change_cost(r, static_cast<std::size_t>(c), value);
}

void SparseAssignment::set_row(std::size_t r, std::vector<std::pair<int, double>> edges) {
  State& s = *state_;
  if (r >= s.n || !s.adj[r].empty() || s.started)
    throw std::invalid_argument("SparseAssignment::set_row: not an empty row before solving");
  std::stable_sort(edges.begin(), edges.end(),
                   [](const auto& a, const auto& b) { return a.first < b.first; });
  double largest = 0;
  auto& row = s.adj[r];
  row.reserve(edges.size());
  for (const auto& [c, cost] : edges) {
    if (c < 0 || static_cast<std::size_t>(c) >= s.m || std::isnan(cost) || cost == -kForbidden)
      throw std::invalid_argument(
          "SparseAssignment::set_row: column out of range, cost NaN or -inf");
    if (cost == kForbidden || (!row.empty() && row.back().col == c)) continue;  // as set_cost
    row.push_back(RowEdge{c, cost});
    largest = std::max(largest, std::fabs(cost));
  }
  s.edge_count += row.size();
  reserve_cost(largest);
}

Assignment SparseAssignment::solve() {
  State& s = *state_;
  const bool again = s.started;
  s.edges_read = 0, s.restarted = false;
  if (!s.started) {
    s.started = true;
    if (s.dummy == 0) s.dummy = 1;  // every cost is 0
    s.greedy_start();
    s.reduce_rows();
    if (s.warm) {  // parked also when a row stays uncovered: later edits may cover it
      s.warm = false;
      const bool covered = s.augment_rows();
      s.park_free_columns();
      if (!covered) return empty_assignment(s.n, s.m, AssignmentStatus::Infeasible);
    }
  }
  if (again && s.level_free_columns()) {
    // A column left free below the slack level is parked, the rows that then undercut it
    // searched again; parking raises potentials, so every row counts as raised.
    const bool covered = s.augment_rows();
    s.park_free_columns();
    s.u_mark.clear();
    if (!covered) return empty_assignment(s.n, s.m, AssignmentStatus::Infeasible);
  }
  s.fresh_edges = 0;
  if (!s.augment_rows()) return empty_assignment(s.n, s.m, AssignmentStatus::Infeasible);
  return assignment_of(s);
}

}  // namespace nanoplan::matching
