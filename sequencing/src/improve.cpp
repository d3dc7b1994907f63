// Or-opt over a precedence-constrained order, and the exact order of a few pushes.
#include <nanoplan/sequencing/improve.hpp>

// Debian's Boost 1.74 R-tree includes one of Boost's own deprecated headers, which would print a
// note in every build.
#define BOOST_ALLOW_DEPRECATED_HEADERS
#include <boost/geometry.hpp>
#include <boost/geometry/index/rtree.hpp>

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <deque>
#include <limits>
#include <random>
#include <stdexcept>

namespace nanoplan::sequencing {
namespace {

namespace bg = boost::geometry;
namespace bgi = boost::geometry::index;
using matching::Site;
using BoxPoint = bg::model::point<double, 2, bg::cs::cartesian>;

constexpr int kEnd = -2;  // past the last push: moving there costs nothing

// For each i, up to k indices j != i whose `to` site is nearest `from[i]`, nearest first (ties by
// index, so that the lists do not depend on the tree's layout).
std::vector<std::vector<int>> nearest(const std::vector<Site>& from, const std::vector<Site>& to,
                                      int k) {
  std::vector<std::pair<BoxPoint, int>> sites;
  for (size_t j = 0; j < to.size(); ++j)
    sites.push_back({BoxPoint(to[j].x, to[j].y), static_cast<int>(j)});
  const bgi::rtree<std::pair<BoxPoint, int>, bgi::quadratic<16>> tree(sites.begin(), sites.end());
  std::vector<std::vector<int>> out(from.size());
  std::vector<std::pair<BoxPoint, int>> hits;
  for (size_t i = 0; i < from.size(); ++i) {
    hits.clear();
    tree.query(bgi::nearest(BoxPoint(from[i].x, from[i].y), static_cast<unsigned>(k + 1)),
               std::back_inserter(hits));
    std::vector<std::pair<double, int>> ranked;
    for (const auto& [q, j] : hits)
      if (j != static_cast<int>(i))
        ranked.push_back({std::hypot(q.get<0>() - from[i].x, q.get<1>() - from[i].y), j});
    std::sort(ranked.begin(), ranked.end());
    for (size_t r = 0; r < ranked.size() && r < static_cast<size_t>(k); ++r)
      out[i].push_back(ranked[r].second);
  }
  return out;
}

// Successor and predecessor lists of a precedence graph, self-arcs and repeats dropped.
void adjacency(const PrecedenceGraph& g, std::vector<std::vector<int>>& succ,
               std::vector<std::vector<int>>& pred) {
  succ.assign(g.nodes, {}), pred.assign(g.nodes, {});
  for (auto [a, b] : g.arcs)
    if (a != b) succ[a].push_back(b), pred[b].push_back(a);
  for (auto* lists : {&succ, &pred})
    for (auto& l : *lists) {
      std::sort(l.begin(), l.end());
      l.erase(std::unique(l.begin(), l.end()), l.end());
    }
}

// Or-opt: a chain of consecutive pushes moves to where its first push's start meets a nearby
// push's end, or its last push's end a nearby push's start. A chain may move only between its
// latest predecessor outside it and its earliest successor outside it, which keeps every arc.
// Once no such move is left, iterated local search: two adjacent runs of pushes swap places (a
// "double bridge" that keeps every push's direction, as the asymmetric travel needs), Or-opt
// descends again, and the result stays only when it travels less; else every change is undone.
class LocalSearch {
 public:
  LocalSearch(const TravelProblem& p, std::vector<int> order, const ImproveOptions& o)
      : p_(p),
        o_(o),
        n_(static_cast<int>(order.size())),
        order_(std::move(order)),
        pos_(n_),
        rng_(o.seed) {
    for (int k = 0; k < n_; ++k) pos_[order_[k]] = k;
    adjacency(p.precedence, succ_, pred_);
    const int k = std::max(1, o.neighbours);
    near_before_ = nearest(p.starts, p.ends, k);
    near_after_ = nearest(p.ends, p.starts, k);
    before_cost_ = costs_to_nearest(near_before_, true);
    after_cost_ = costs_to_nearest(near_after_, false);
    links_.resize(static_cast<size_t>(n_) + 1);
    for (int at_k = -1; at_k < n_; ++at_k) set_link(at_k);
    budget_ = o.work_per_push * static_cast<long>(n_);
    total_ = travel_of(p, order_);
    eps_ = 1e-12 * total_;
  }

  ImproveResult run() {
    queued_.assign(n_, 1);
    for (int x : order_) queue_.push_back(x);
    descend();
    while (work_ < budget_ && n_ >= 3) {
      const double before = total_;
      undo_.clear();
      if (kick()) descend();
      if (total_ < before - eps_) continue;
      undo();
      total_ = before;
    }
    ImproveResult r;
    r.order = std::move(order_), r.moves = moves_, r.work = work_;
    r.travel = travel_of(p_, r.order);
    return r;
  }

 private:
  double cost(int a, int b) const { return b == kEnd ? 0.0 : travel_between(p_, a, b); }
  int at(int k) const { return k < 0 ? -1 : k >= n_ ? kEnd : order_[k]; }

  // cost(at(k), at(k + 1)), kept for k in [-1, n): the travel the order runs now, which every
  // move's gain subtracts (a third of the improver's distances).
  double link(int k) const { return links_[static_cast<size_t>(k + 1)]; }
  void set_link(int k) { links_[static_cast<size_t>(k + 1)] = cost(at(k), at(k + 1)); }

  // For each x, the travel between x and each of its `near` pushes: from them to x when
  // `into`, else from x to them (a move that joins x to a near push needs it, and knows it).
  std::vector<std::vector<double>> costs_to_nearest(const std::vector<std::vector<int>>& near,
                                                    bool into) const {
    std::vector<std::vector<double>> out(near.size());
    for (size_t x = 0; x < near.size(); ++x)
      for (int y : near[x])
        out[x].push_back(into ? cost(y, static_cast<int>(x)) : cost(static_cast<int>(x), y));
    return out;
  }

  // Or-opt until no chain of any woken push moves, or the budget is spent.
  void descend() {
    while (!queue_.empty() && work_ < budget_) {
      const int x = queue_.front();
      queue_.pop_front();
      queued_[x] = 0;
      for (int len = 1; len <= o_.max_chain; ++len) {
        const int k = pos_[x];
        if (k + len <= n_ && improve_chain(k, k + len - 1)) break;  // x heads the chain
        if (len > 1 && k - len + 1 >= 0 && improve_chain(k - len + 1, k)) break;  // x ends it
      }
    }
    while (!queue_.empty()) queued_[queue_.front()] = 0, queue_.pop_front();
  }

  // Moves the chain at positions [i, j] to its best place, when that lowers the travel.
  bool improve_chain(int i, int j) {
    const int first = order_[i], last = order_[j];
    const double removed = link(i - 1) + link(j) - cost(at(i - 1), at(j + 1));
    int lo = -1, hi = n_;  // the chain may go after position lo at the earliest, before hi
    for (int k = i; k <= j; ++k) {
      for (int y : pred_[order_[k]])
        if (pos_[y] < i) lo = std::max(lo, pos_[y]);
      for (int y : succ_[order_[k]])
        if (pos_[y] > j) hi = std::min(hi, pos_[y]);
    }
    double best_gain = eps_;
    int best_after = kEnd;
    // The chain may go between positions after and after + 1 where the arcs let it; `into` and
    // `out` are the travel to its first push and from its last there.
    const auto allowed = [&](int after) {
      return !(after >= i - 1 && after <= j) && after >= lo && after < hi;
    };
    const auto consider = [&](int after, double into, double out) {
      ++work_;
      const double gain = removed - (into + out - link(after));
      if (gain > best_gain) best_gain = gain, best_after = after;
    };
    for (size_t k = 0; k < near_before_[first].size(); ++k) {
      const int after = pos_[near_before_[first][k]];
      if (allowed(after)) consider(after, before_cost_[first][k], cost(last, at(after + 1)));
    }
    for (size_t k = 0; k < near_after_[last].size(); ++k) {
      const int after = pos_[near_after_[last][k]] - 1;
      if (allowed(after)) consider(after, cost(at(after), first), after_cost_[last][k]);
    }
    if (allowed(-1)) consider(-1, cost(-1, first), cost(last, at(0)));
    if (best_after == kEnd) return false;
    total_ -= best_gain;
    if (best_after < i)
      swap_runs(best_after + 1, i, j + 1);
    else
      swap_runs(i, j + 1, best_after + 1);
    ++moves_;
    return true;
  }

  // Swaps two adjacent random runs of pushes, when no arc runs from the first to the second.
  bool kick() {
    ++work_;
    const auto draw = [&](long range) { return static_cast<int>(rng_() % range); };
    const int a = draw(n_ - 1), b = std::min(n_ - 1, a + 1 + draw(o_.kick_run));
    const int c = std::min(n_, b + 1 + draw(o_.kick_run));
    for (int k = b; k < c; ++k) {
      work_ += static_cast<long>(pred_[order_[k]].size());
      for (int y : pred_[order_[k]])
        if (pos_[y] >= a && pos_[y] < b) return false;
    }
    const double was = link(a - 1) + link(b - 1) + link(c - 1);
    const double now =
        cost(at(a - 1), order_[b]) + cost(order_[c - 1], order_[a]) + cost(order_[b - 1], at(c));
    total_ += now - was;
    swap_runs(a, b, c);
    return true;
  }

  // Positions [lo, mid) and [mid, hi) trade places (std::rotate); logged for undo(), and the
  // pushes whose neighbours changed are woken.
  void swap_runs(int lo, int mid, int hi) {
    rotate(lo, mid, hi);
    undo_.push_back({lo, lo + (hi - mid), hi});
    for (int k : {lo - 1, lo, lo + (hi - mid) - 1, lo + (hi - mid), hi - 1, hi})
      if (k >= 0 && k < n_) wake(order_[k]);
  }

  void rotate(int lo, int mid, int hi) {
    std::rotate(order_.begin() + lo, order_.begin() + mid, order_.begin() + hi);
    for (int k = lo; k < hi; ++k) pos_[order_[k]] = k;
    if (lo < mid && mid < hi) {
      // The links inside each run travel with it: [A's, A to B, B's] becomes [B's, B to A,
      // A's], and the three links at the runs' ends are new.
      const auto link_at = [&](int k) { return links_.begin() + (k + 1); };
      const int moved = hi - mid;  // B's length
      std::rotate(link_at(lo), link_at(mid), link_at(hi - 1));
      std::rotate(link_at(lo + moved - 1), link_at(hi - 2), link_at(hi - 1));
      for (int k : {lo - 1, lo + moved - 1, hi - 1}) set_link(k);
    }
    work_ += (hi - lo) / 16;  // shifting the pushes between is cheap, but not free
    if (o_.after_move) o_.after_move(order_);
  }

  // Takes back every swap since the last kick, newest first.
  void undo() {
    for (auto it = undo_.rbegin(); it != undo_.rend(); ++it) rotate(it->lo, it->mid, it->hi);
    undo_.clear();
  }

  void wake(int x) {
    if (queued_[x]) return;
    queued_[x] = 1;
    queue_.push_back(x);
  }

  struct Rotation {
    int lo, mid, hi;
  };

  const TravelProblem& p_;
  const ImproveOptions& o_;
  const int n_;
  std::vector<int> order_, pos_;
  std::vector<std::vector<int>> succ_, pred_, near_before_, near_after_;
  std::vector<std::vector<double>> before_cost_, after_cost_;  // costs_to_nearest of each
  std::vector<double> links_;                                  // link(k) at k + 1
  std::deque<int> queue_;
  std::vector<char> queued_;
  std::vector<Rotation> undo_;
  std::mt19937_64 rng_;
  long work_ = 0, budget_ = 0, moves_ = 0;
  double total_ = 0, eps_ = 0;
};

}  // namespace

std::optional<std::vector<int>> exact_order(const TravelProblem& p) {
  check_travel_problem(p);
  const int n = p.precedence.nodes;
  if (n > 16) throw std::invalid_argument("exact_order: more than 16 pushes");
  if (n == 0) return std::vector<int>{};
  std::vector<std::uint32_t> pred_mask(n, 0);
  for (auto [a, b] : p.precedence.arcs)
    if (a != b) pred_mask[b] |= 1u << a;
  const std::uint32_t full = (1u << n) - 1;
  const double inf = std::numeric_limits<double>::infinity();
  // best[mask * n + last]: least travel of an order of `mask` that ends with `last`.
  std::vector<double> best(static_cast<size_t>(full + 1) * n, inf);
  std::vector<std::int8_t> before(best.size(), -1);
  for (int j = 0; j < n; ++j)
    if (pred_mask[j] == 0) best[(1u << j) * n + j] = travel_between(p, -1, j);
  for (std::uint32_t mask = 1; mask <= full; ++mask)
    for (int last = 0; last < n; ++last) {
      const double here = best[mask * n + last];
      if (here == inf) continue;
      for (int j = 0; j < n; ++j) {
        if ((mask >> j & 1u) || (pred_mask[j] & ~mask)) continue;
        const size_t to = (mask | 1u << j) * n + j;
        const double c = here + travel_between(p, last, j);
        if (c < best[to]) best[to] = c, before[to] = static_cast<std::int8_t>(last);
      }
    }
  int last = -1;
  for (int j = 0; j < n; ++j)
    if (best[full * n + j] < (last < 0 ? inf : best[full * n + last])) last = j;
  if (last < 0) return std::nullopt;
  std::vector<int> order;
  for (std::uint32_t mask = full; last >= 0;) {
    order.push_back(last);
    const int prev = before[mask * n + last];
    mask &= ~(1u << last);
    last = prev;
  }
  std::reverse(order.begin(), order.end());
  return order;
}

ImproveResult improve_order(const TravelProblem& p, std::vector<int> order,
                            const ImproveOptions& o) {
  check_travel_problem(p);
  if (!keeps_precedence(p.precedence, order))
    throw std::invalid_argument("improve_order: the order is not a topological order");
  const double given = travel_of(p, order);
  ImproveResult r;
  const int n = static_cast<int>(order.size());
  if (n <= std::min(o.exact_up_to, 16)) {
    if (auto exact = exact_order(p)) r.order = std::move(*exact), r.exact = true;
    r.work = n;
  } else {
    r = LocalSearch(p, order, o).run();
  }
  r.travel = r.order.empty() && n > 0 ? given : travel_of(p, r.order);
  if (r.order.size() != order.size()) r.exact = false;     // no order at all: keep the given one
  if (r.order.size() != order.size() || r.travel > given)  // (or it is better by rounding only)
    r.order = std::move(order), r.travel = given;
  return r;
}

}  // namespace nanoplan::sequencing
