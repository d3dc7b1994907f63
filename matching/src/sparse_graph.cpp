#include "sparse_graph.hpp"

#include "coarse_start.hpp"

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <future>
#include <stdexcept>

namespace nanoplan::matching {
namespace {

constexpr std::size_t kAddPerRow = 16;  // violated pairs a row takes per check, most violated first
constexpr unsigned kDoublingsAtMost = 4;  // a row truncated k rounds running takes 16 * 2^k
constexpr std::size_t kSortFirst = 64;    // violations a probing row sorts before the rest

struct Box {
  double x, y, extent;  // lower corner and the larger side
};
Box union_box(const Layout& layout) {
  double lo_x = HUGE_VAL, lo_y = HUGE_VAL, hi_x = -HUGE_VAL, hi_y = -HUGE_VAL;
  for (const auto* sites : {&layout.objects, &layout.destinations})
    for (const Site& s : *sites)
      lo_x = std::min(lo_x, s.x), lo_y = std::min(lo_y, s.y), hi_x = std::max(hi_x, s.x),
      hi_y = std::max(hi_y, s.y);
  return Box{lo_x, lo_y, std::max(hi_x - lo_x, hi_y - lo_y)};
}

// Rounding of the duals, which are sums of many costs: a pair counts as violated only beyond it.
double tolerance(double u, double v, double bound) {
  return 1e-12 * (std::fabs(u) + std::fabs(v) + std::fabs(bound));
}

// Moves every site by the union box's corner and scales by the power of two that brings the
// box's extent near 1, so that squared distances neither overflow nor underflow. Returns the
// factor and how far (in normalised units) a moved site or a cell boundary may be off.
std::pair<double, double> normalise(Layout& layout) {
  const auto [lo_x, lo_y, extent] = union_box(layout);
  int exponent = 0;
  if (extent > 0) std::frexp(extent, &exponent);
  const double factor = std::ldexp(1.0, -std::clamp(exponent, -1000, 1000));
  double largest = 0;
  for (auto* sites : {&layout.objects, &layout.destinations})
    for (Site& s : *sites) {
      largest = std::max({largest, std::fabs(s.x), std::fabs(s.y)});
      s = Site{(s.x - lo_x) * factor, (s.y - lo_y) * factor};
    }
  // A shift past twice the box's extent sends every query beyond its sites; clamped there, so
  // that a tiny box's large factor cannot overflow it.
  const auto scaled = [factor](double d) { return std::clamp(d * factor, -2.0, 2.0); };
  layout.shift = Site{scaled(layout.shift.x), scaled(layout.shift.y)};
  return {factor, 4 * std::ldexp(largest, -52) * factor + 1e-15};
}

// The largest bound of any pair: growth of the union box's diagonal, rounded up.
double largest_bound(const Layout& layout) {
  const double diagonal = std::sqrt(2.0) * union_box(layout).extent * (1 + 1e-9);
  return layout.growth == BoundGrowth::Quadratic ? diagonal * diagonal : diagonal;
}

}  // namespace

bool SparseGraph::usable(int objects, int destinations, const Layout& layout) {
  return layout.candidates > 0 && layout.objects.size() == static_cast<std::size_t>(objects) &&
         layout.destinations.size() == static_cast<std::size_t>(destinations) &&
         SiteGrid::usable(layout.objects) && SiteGrid::usable(layout.destinations) &&
         std::isfinite(union_box(layout).extent) && std::isfinite(layout.shift.x) &&
         std::isfinite(layout.shift.y);
}

SparseGraph::SparseGraph(int objects, int destinations, BipartiteGraph::LowerBound bound,
                         Layout layout)
    : bound_(std::move(bound)),
      largest_bound_(largest_bound(layout)),
      layout_(layout),  // a copy: the boxes of the grid's cells need the sites as they were
      scale_and_slack_(normalise(layout_)),
      objects_grid_(layout_.objects),
      solver_(static_cast<std::size_t>(destinations), static_cast<std::size_t>(objects),
              AssignmentMode::Maximum) {
  if (!usable(objects, destinations, layout_))
    throw std::invalid_argument("SparseGraph: layout does not match the graph");
  box_sites(layout.objects);
  solver_.reserve_cost(largest_bound_);
  guide_ = coarse_guide(layout, false);
  if (guide_.empty()) {
    const CoarseStart start = coarse_start(layout_, bound_, largest_bound_);
    if (start.nearest_miss) guide_ = coarse_guide(layout, true);
    if (guide_.empty()) {
      add_candidate_rows(solver_, layout_, objects_grid_, bound_,
                         static_cast<std::size_t>(layout_.candidates));
      if (!start.potentials.empty()) solver_.start_from(start.potentials);
      return;
    }
  }
  add_guided_rows(guide_);
  solver_.start_from(guide_);
}

std::vector<double> SparseGraph::coarse_guide(const Layout& original, bool balanced) const {
  const std::size_t objects = layout_.objects.size(), destinations = layout_.destinations.size();
  if (!layout_.guided || destinations < kGuideFrom ||
      (!balanced && objects <= destinations + destinations / 16))
    return {};
  const std::vector<int> objs = coarse_sample(layout_.objects);
  const std::vector<int> dests = coarse_sample(layout_.destinations);
  const Layout coarse = sampled_layout(original, objs, dests);
  const int no = static_cast<int>(objs.size()), nd = static_cast<int>(dests.size());
  if (!usable(no, nd, coarse)) return {};
  const BipartiteGraph::LowerBound coarse_bound = [&](int o, int d) {
    return bound_(objs[static_cast<std::size_t>(o)], dests[static_cast<std::size_t>(d)]);
  };
  SparseGraph graph(no, nd, coarse_bound, coarse);  // guided in turn when large enough
  const Assignment a = graph.solve([](int, std::vector<int>&) {});
  if (!duals_guide(a, largest_bound_)) return {};
  // Spread in this graph's normalised units (the copy's graph normalised its own sites).
  std::vector<Site> sampled;
  for (int o : objs) sampled.push_back(layout_.objects[static_cast<std::size_t>(o)]);
  return spread_potentials(layout_.objects, sampled, a.col_potential);
}

void SparseGraph::add_guided_rows(const std::vector<double>& v) {
  MaxPotentials max_v;
  max_potentials(v, max_v);
  const std::size_t k = std::max(kGuidedCandidates, static_cast<std::size_t>(layout_.candidates));
  // Per row, the k least (key, object) pairs of all: a max-heap of k filled walking outward
  // from the row's destination, each block and cell skipped once it cannot beat the heap's
  // largest, the walk ended once no farther cell can. The nearest k objects' keys first, then
  // every object that undercut the largest of them, collected and sorted, took 86 us a row
  // (lattice 5,000's three guided graphs: 357 ms; 181 ms so).
  std::vector<std::pair<double, int>> heap;
  for (std::size_t d = 0; d < layout_.destinations.size(); ++d) {
    const int r = static_cast<int>(d);
    const Site& q = layout_.destinations[d];
    const auto key = [&](int c) { return bound_(c, r) - v[static_cast<std::size_t>(c)]; };
    heap.clear();
    // No key at or above `bar` can enter: one step above the heap's largest (a tie broken by
    // index can), nothing while it is not full.
    const auto bar = [&] {
      return heap.size() < k ? HUGE_VAL : std::nextafter(heap.front().first, HUGE_VAL);
    };
    objects_grid_.for_each_cell_outward(
        q, kBlock, [&] { return reach(bar() + max_v.all); },
        [&](std::size_t block, double dist) { return dist < reach(bar() + max_v.block[block]); },
        [&](std::size_t cell, double dist) {
          if (!(dist < reach(bar() + max_v.cell[cell]))) return;
          for (const int* it = objects_grid_.begin(cell); it != objects_grid_.end(cell); ++it) {
            const std::pair<double, int> e{key(*it), *it};
            if (heap.size() < k) {
              heap.push_back(e), std::push_heap(heap.begin(), heap.end());
            } else if (e < heap.front()) {
              std::pop_heap(heap.begin(), heap.end());
              heap.back() = e, std::push_heap(heap.begin(), heap.end());
            }
          }
        });
    std::sort_heap(heap.begin(), heap.end());
    std::vector<std::pair<int, double>> edges;
    for (const auto& [kc, c] : heap) edges.push_back({c, bound_(c, r)});
    solver_.set_row(d, std::move(edges));
  }
}

void SparseGraph::box_sites(const std::vector<Site>& objects) {
  const SiteBox none{{HUGE_VAL, HUGE_VAL}, {-HUGE_VAL, -HUGE_VAL}};
  cell_box_.assign(objects_grid_.cells(), none);
  block_box_.assign(objects_grid_.blocks(kBlock), none);
  const auto widen = [](SiteBox& b, const Site& p) {
    b.min = {std::min(b.min.x, p.x), std::min(b.min.y, p.y)};
    b.max = {std::max(b.max.x, p.x), std::max(b.max.y, p.y)};
  };
  for (std::size_t c = 0; c < objects.size(); ++c) {
    const std::size_t cell = objects_grid_.cell_of_site(static_cast<int>(c));
    widen(cell_box_[cell], objects[c]);
    widen(block_box_[objects_grid_.block_of_cell(cell, kBlock)], objects[c]);
  }
}

double SparseGraph::reach(double cost) const {
  if (!(cost > 0)) return 0;
  const double d = layout_.growth == BoundGrowth::Quadratic ? std::sqrt(cost) : cost;
  // Rounded up beyond the bound's own rounding, plus the rounding of the normalised sites.
  return d * scale_and_slack_.first * (1 + 1e-9) + scale_and_slack_.second;
}

void SparseGraph::max_potentials(const std::vector<double>& col_potential,
                                 MaxPotentials& out) const {
  out.cell.assign(objects_grid_.cells(), -HUGE_VAL);
  out.block.assign(objects_grid_.blocks(kBlock), -HUGE_VAL);
  out.all = -HUGE_VAL;
  for (std::size_t c = 0; c < col_potential.size(); ++c) {
    double& m = out.cell[objects_grid_.cell_of_site(static_cast<int>(c))];
    m = std::max(m, col_potential[c]);
    out.all = std::max(out.all, col_potential[c]);
  }
  for (std::size_t cell = 0; cell < out.cell.size(); ++cell) {
    double& m = out.block[objects_grid_.block_of_cell(cell, kBlock)];
    m = std::max(m, out.cell[cell]);
  }
}

void SparseGraph::violations_of_row(int r, const Assignment& a, const MaxPotentials& max_v,
                                    const TestedOf& tested, const Tests& tests,
                                    std::vector<int>& marks, RowCheck& check) const {
  const std::function<bool(int, int)>& probe = tests.probe;
  std::vector<std::pair<double, int>>& out = check.violated;
  out.clear(), check.probed.clear();
  // The row's tested objects marked once, each pair then told apart by one read: a row behind
  // cups' walls holds thousands of tested pairs, and a search among them for every pair near
  // enough took a tenth of cups 10,000.
  check.tested.clear();
  tested(r, check.tested);
  for (const int c : check.tested) marks[static_cast<std::size_t>(c)] = r;
  const double u = a.row_potential[static_cast<std::size_t>(r)];
  const Site q = layout_.destinations[static_cast<std::size_t>(r)];
  // The solver's cost of (r, c): the row's edges sorted once, when a pair first asks (a row
  // the certificate grew holds thousands, and most rows never ask).
  std::vector<SparseAssignment::RowEdge>& edges = check.solver_edges;
  bool sorted = false;
  const auto solver_cost = [&](int c) {
    if (!sorted) {
      edges.clear();
      solver_.for_each_edge(static_cast<std::size_t>(r), [&](std::size_t col, double x) {
        edges.push_back({static_cast<int>(col), x});
      });
      std::sort(edges.begin(), edges.end(),
                [](const auto& x, const auto& y) { return x.col < y.col; });
      sorted = true;
    }
    const auto it = std::lower_bound(edges.begin(), edges.end(), c,
                                     [](const auto& e, int col) { return e.col < col; });
    return it != edges.end() && it->col == c ? it->cost : kForbidden;
  };
  // A column can violate only within reach(u + v): the largest v of all sets the radius, the
  // largest of a block or a cell prunes it (most columns' potentials lie far below the largest).
  // A block or cell hidden from the destination holds no open pair: behind a wall, rows whose
  // potentials reach every object would otherwise probe thousands (cups).
  // Only rows that reach many blocks ask (Layout::hidden_from_blocks).
  int blocks_near = 0;
  const auto hidden = [&](const SiteBox& box) {
    return blocks_near >= layout_.hidden_from_blocks && tests.hidden && tests.hidden(r, box);
  };
  const auto near_enough = [&](std::size_t block, double d) {
    if (!(d < reach(u + max_v.block[block]))) return false;
    ++blocks_near;
    return !hidden(block_box_[block]);
  };
  objects_grid_.for_each_cell_near(
      q, reach(u + max_v.all), kBlock, near_enough, [&](std::size_t cell, double d) {
        if (!(d < reach(u + max_v.cell[cell]))) return;
        int cell_hidden = -1;  // asked when the cell's first violation comes: most have none
        for (const int* it = objects_grid_.begin(cell); it != objects_grid_.end(cell); ++it) {
          const int c = *it;
          const double v = a.col_potential[static_cast<std::size_t>(c)];
          const Site& p = layout_.objects[static_cast<std::size_t>(c)];
          const double dx = p.x - q.x, dy = p.y - q.y, radius = reach(u + v);
          if (dx * dx + dy * dy >= radius * radius) continue;     // its bound is at least u + v
          if (marks[static_cast<std::size_t>(c)] == r) continue;  // tested
          const double lb = bound_(c, r);
          const double reduced = lb - u - v;
          if (!(reduced < -tolerance(u, v, lb))) continue;
          if (solver_cost(c) == lb) continue;
          if (cell_hidden < 0) cell_hidden = hidden(cell_box_[cell]);
          if (cell_hidden) return;
          out.push_back({reduced, c});
        }
      });
  const std::size_t share = check.share;
  if (!probe) {
    check.more = out.size() > share;
    if (!check.more) return;
    std::partial_sort(out.begin(), out.begin() + static_cast<std::ptrdiff_t>(share), out.end());
    out.resize(share);
    return;
  }
  // Most violated first; a refused pair does not count against the row's share, so that a row
  // whose near pairs are mostly blocked does not come back round after round for a few more.
  // The first few most violated chosen and sorted, the rest sorted only when the probes reach
  // it: the order is total (no object twice), so the pairs come in the order a full sort gives,
  // and a row that takes its share among the first few (lattice: most) sorts no more.
  std::size_t kept = 0, next = 0, ready = 0;
  for (; next < out.size() && kept < share; ++next) {
    if (next == ready) {
      const auto from = out.begin() + static_cast<std::ptrdiff_t>(next);
      if (next == 0 && out.size() > kSortFirst) {
        std::nth_element(from, from + kSortFirst, out.end());
        std::sort(from, from + kSortFirst);
        ready = kSortFirst;
      } else {
        std::sort(from, out.end());
        ready = out.size();
      }
    }
    const bool open = probe(out[next].second, r);
    check.probed.push_back({out[next].second, open});
    if (open) out[kept++] = out[next];
  }
  check.more = next < out.size();
  out.resize(kept);
}

void SparseGraph::check_rows(const std::vector<std::size_t>& rows, const Assignment& a,
                             const MaxPotentials& max_v, const TestedOf& tested, const Tests& tests,
                             std::vector<RowCheck>& out) const {
  out.resize(rows.size());
  for (std::size_t i = 0; i < rows.size(); ++i)
    out[i].share = kAddPerRow << std::min<unsigned>(truncations_[rows[i]], kDoublingsAtMost);
  // Rows are independent while nothing changes: each reads its own pairs' states and tests its
  // own pairs, so a second thread gives the same checks (in cups most of the time is here).
  // Blocks of rows in turn: balanced when the destinations' order follows their place, and
  // each thread writes its own stretch of whatever is kept per row.
  constexpr std::size_t kRowsForThreads = 256, kRowsInTurn = 16;
  const std::size_t threads = layout_.threads > 1 && rows.size() >= kRowsForThreads ? 2 : 1;
  auto check = [&](std::size_t thread) {
    std::vector<int> marks(layout_.objects.size(), -1);  // rows differ: no mark is stale
    for (std::size_t b = thread * kRowsInTurn; b < rows.size(); b += threads * kRowsInTurn)
      for (std::size_t i = b; i < std::min(rows.size(), b + kRowsInTurn); ++i)
        violations_of_row(static_cast<int>(rows[i]), a, max_v, tested, tests, marks, out[i]);
  };
  if (threads == 1) return check(0);
  auto second = std::async(std::launch::async, check, 1);
  check(0);
  second.get();
}

Assignment SparseGraph::solve(const TestedOf& tested) {
  return solve(tested, {}, {});
}

Assignment SparseGraph::solve(const TestedOf& tested, const std::function<bool(int, int)>& probe,
                              const RecordTests& record, const HiddenFrom& hidden) {
  const Tests tests{probe, hidden};
  truncations_.resize(solver_.rows(), 0);
  std::vector<RowCheck> checks;
  MaxPotentials max_v;
  std::vector<std::size_t> truncated;  // rows that had more violations than they took
  while (true) {
    Assignment a = solver_.solve();
    ++rounds_;
    // Only rows whose potential rose can have new violations; the rest were checked before.
    std::vector<std::size_t> rows = solver_.raised_rows();
    rows.insert(rows.end(), truncated.begin(), truncated.end());
    std::sort(rows.begin(), rows.end());
    rows.erase(std::unique(rows.begin(), rows.end()), rows.end());
    truncated.clear();
    solver_.mark_row_potentials();
    max_potentials(a.col_potential, max_v);
    std::size_t added = 0;
    // A chunk of rows at a time, so that the lists of a few thousand violations a row (cups)
    // are not all held at once.
    constexpr std::size_t kChunk = 256;
    std::vector<std::size_t> chunk;
    for (std::size_t first = 0; first < rows.size(); first += kChunk) {
      chunk.assign(
          rows.begin() + static_cast<std::ptrdiff_t>(first),
          rows.begin() + static_cast<std::ptrdiff_t>(std::min(rows.size(), first + kChunk)));
      check_rows(chunk, a, max_v, tested, tests, checks);
      for (std::size_t i = 0; i < chunk.size(); ++i) {
        const std::size_t r = chunk[i];
        const int row = static_cast<int>(r);
        if (!checks[i].probed.empty()) record(row, checks[i].probed);
        if (checks[i].more) truncated.push_back(r);
        truncations_[r] =
            checks[i].more
                ? static_cast<unsigned char>(std::min<unsigned>(truncations_[r] + 1, 255))
                : 0;
        std::vector<std::pair<int, double>> bounds;
        for (const auto& [reduced, c] : checks[i].violated) bounds.emplace_back(c, bound_(c, row));
        solver_.set_costs(r, bounds);
        added += checks[i].violated.size();
      }
    }
    added_ += added;
    if (added == 0 && truncated.empty()) return a;  // (refused pairs leave the solver as it was)
  }
}

void SparseGraph::extend_candidates(int destination, std::size_t count,
                                    const std::function<bool(int, int)>& untested) {
  const auto r = static_cast<std::size_t>(destination);
  std::vector<int> have;  // the row's columns, sorted: a lookup each, not a scan of the row
  solver_.for_each_edge(r, [&](std::size_t c, double) { have.push_back(static_cast<int>(c)); });
  std::sort(have.begin(), have.end());
  std::vector<std::pair<int, double>> bounds;
  for (int o : objects_grid_.nearest(layout_.destinations[r], have.size() + count))
    if (!std::binary_search(have.begin(), have.end(), o) && untested(o, destination))
      bounds.emplace_back(o, bound_(o, destination));
  solver_.set_costs(r, bounds);
}

CertificateStats SparseGraph::stats() const {
  return CertificateStats{rounds_, added_, solver_.edges()};
}

}  // namespace nanoplan::matching
