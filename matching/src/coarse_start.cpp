#include "coarse_start.hpp"

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <utility>

namespace nanoplan::matching {
namespace {

constexpr std::size_t kCoarseFrom = 512;  // fewer sites: the solve is short anyway
// (from 2,048, as first chosen, to 512: uniform 2,000 + 2,000 + 200 obstacles, assignment
// 151 -> 133 ms; cups 1,000, 78 -> 73 ms; uniform 600 unchanged)
constexpr std::size_t kStride = 4;     // one site in kStride makes the coarser copy
constexpr std::size_t kSmoothing = 4;  // sampled objects whose potentials an object averages

// The place of cell (x, y) of a 2^16 x 2^16 grid along the Hilbert curve through it.
std::uint64_t hilbert_index(std::uint32_t x, std::uint32_t y) {
  constexpr std::uint32_t side = 1u << 16;
  std::uint64_t index = 0;
  for (std::uint32_t half = side / 2; half > 0; half /= 2) {
    const std::uint32_t rx = (x & half) ? 1 : 0, ry = (y & half) ? 1 : 0;
    index += static_cast<std::uint64_t>(half) * half * ((3 * rx) ^ ry);
    if (ry == 0) {  // the quadrant's curve is turned: turn the point with it
      if (rx == 1) x = side - 1 - x, y = side - 1 - y;
      std::swap(x, y);
    }
  }
  return index;
}

// The sites' indices in Hilbert-curve order (ties by index). \pre sites within [0, 1].
std::vector<int> curve_order(const std::vector<Site>& sites) {
  auto cell = [](double t) {
    return static_cast<std::uint32_t>(std::clamp(t * 65536.0, 0.0, 65535.0));
  };
  std::vector<std::pair<std::uint64_t, int>> keyed(sites.size());
  for (std::size_t i = 0; i < sites.size(); ++i)
    keyed[i] = {hilbert_index(cell(sites[i].x), cell(sites[i].y)), static_cast<int>(i)};
  std::sort(keyed.begin(), keyed.end());
  std::vector<int> order(sites.size());
  for (std::size_t i = 0; i < keyed.size(); ++i) order[i] = keyed[i].second;
  return order;
}

// The middle site of each group of kStride consecutive ones along the order.
std::vector<int> sample_of(const std::vector<int>& order) {
  std::vector<int> sample;
  for (std::size_t i = kStride / 2; i < order.size(); i += kStride) sample.push_back(order[i]);
  return sample;
}

}  // namespace

void add_candidate_rows(SparseAssignment& solver, const Layout& layout,
                        const SiteGrid& objects_grid, const BipartiteGraph::LowerBound& bound,
                        std::size_t k) {
  // Each row's candidates gathered first and handed over whole: a destination near many objects
  // (ten destinations among 200,000 objects) would otherwise search its long row per edge.
  const std::size_t destinations = layout.destinations.size();
  std::vector<std::vector<int>> near(destinations);
  const Site shift = layout.shift;
  for (std::size_t d = 0; d < destinations; ++d) {
    const Site& q = layout.destinations[d];
    near[d] = objects_grid.nearest(Site{q.x + shift.x, q.y + shift.y}, k);
  }
  if (layout.both_ways) {
    const SiteGrid destinations_grid(layout.destinations);
    for (std::size_t o = 0; o < layout.objects.size(); ++o)
      for (int d : destinations_grid.nearest(
               Site{layout.objects[o].x - shift.x, layout.objects[o].y - shift.y}, k))
        near[static_cast<std::size_t>(d)].push_back(static_cast<int>(o));
  }
  for (std::size_t d = 0; d < destinations; ++d) {
    std::vector<std::pair<int, double>> edges;
    for (int o : near[d]) edges.push_back({o, bound(o, static_cast<int>(d))});
    solver.set_row(d, std::move(edges));
  }
}

std::vector<int> coarse_sample(const std::vector<Site>& sites) {
  return sample_of(curve_order(sites));
}

Layout sampled_layout(const Layout& layout, const std::vector<int>& objects,
                      const std::vector<int>& destinations) {
  Layout sampled = layout;
  sampled.objects.clear(), sampled.destinations.clear();
  for (int o : objects) sampled.objects.push_back(layout.objects[static_cast<std::size_t>(o)]);
  for (int d : destinations)
    sampled.destinations.push_back(layout.destinations[static_cast<std::size_t>(d)]);
  return sampled;
}

bool duals_guide(const Assignment& a, double largest_bound) {
  // Duals of the 'uncovered' cost's scale say where rows stay uncovered, not the costs' shape.
  return a.status == AssignmentStatus::Ok &&
         std::all_of(a.col_potential.begin(), a.col_potential.end(), [&](double v) {
           return std::isfinite(v) && v <= 0 && v >= -4 * largest_bound;
         });
}

std::vector<double> spread_potentials(const std::vector<Site>& objects,
                                      const std::vector<Site>& sampled,
                                      const std::vector<double>& sampled_potentials) {
  // Each sampled object's potential also carries its own partner's place in the coarse copy:
  // the mean of the nearest few keeps the shape and halves that noise (10,000 x 10,000 uniform
  // points: 420,000 columns visited from the nearest one's potential, 315,000 from four).
  const SiteGrid grid(sampled);
  std::vector<double> v(objects.size(), 0);
  for (std::size_t o = 0; o < objects.size(); ++o) {
    const std::vector<int> near = grid.nearest(objects[o], kSmoothing);
    double sum = 0;
    for (int c : near) sum += sampled_potentials[static_cast<std::size_t>(c)];
    v[o] = std::min(0.0, sum / static_cast<double>(near.size()));
  }
  return v;
}

CoarseStart coarse_start(const Layout& layout, const BipartiteGraph::LowerBound& bound,
                         double largest_bound) {
  const std::size_t objects = layout.objects.size(), destinations = layout.destinations.size();
  const std::size_t fewer = std::min(objects, destinations);
  if (fewer < kCoarseFrom || std::max(objects, destinations) - fewer > fewer / 16) return {};
  const std::vector<int> objs = coarse_sample(layout.objects);
  const std::vector<int> dests = coarse_sample(layout.destinations);
  const Layout coarse = sampled_layout(layout, objs, dests);
  const BipartiteGraph::LowerBound coarse_bound = [&](int o, int d) {
    return bound(objs[static_cast<std::size_t>(o)], dests[static_cast<std::size_t>(d)]);
  };
  SparseAssignment solver(dests.size(), objs.size(), AssignmentMode::Maximum);
  solver.reserve_cost(largest_bound);
  const SiteGrid grid(coarse.objects);
  const auto k = static_cast<std::size_t>(std::max(1, coarse.candidates));
  add_candidate_rows(solver, coarse, grid, coarse_bound, k);
  const CoarseStart inner = coarse_start(coarse, coarse_bound, largest_bound);
  if (!inner.potentials.empty()) solver.start_from(inner.potentials);
  const Assignment a = solver.solve();
  CoarseStart out;
  // Where partners lie near, the nearest candidates cover every row (cups and uniform scenes,
  // the corridor's travel bound with its shift: at most one row of a copy); where a block of
  // traps is filled from around it, many rows' nearest objects are other rows' partners (the
  // travel bound of lattice 5,000: 28 of the copy's 416 rows uncovered; 10,000: 191 of 833).
  std::size_t uncovered = 0;
  for (const int c : a.col_of_row) uncovered += c < 0;
  out.nearest_miss = 64 * uncovered >= dests.size();
  if (duals_guide(a, largest_bound))
    out.potentials = spread_potentials(layout.objects, coarse.objects, a.col_potential);
  return out;
}

}  // namespace nanoplan::matching
