#include "site_grid.hpp"

#include <algorithm>
#include <cmath>
#include <utility>

namespace nanoplan::matching {

bool SiteGrid::usable(const std::vector<Site>& sites) {
  double lo_x = 0, hi_x = 0, lo_y = 0, hi_y = 0;
  for (std::size_t i = 0; i < sites.size(); ++i) {
    const Site& s = sites[i];
    if (!std::isfinite(s.x) || !std::isfinite(s.y)) return false;
    if (i == 0 || s.x < lo_x) lo_x = s.x;
    if (i == 0 || s.x > hi_x) hi_x = s.x;
    if (i == 0 || s.y < lo_y) lo_y = s.y;
    if (i == 0 || s.y > hi_y) hi_y = s.y;
  }
  return std::isfinite(hi_x - lo_x) && std::isfinite(hi_y - lo_y);
}

SiteGrid::SiteGrid(const std::vector<Site>& sites) : sites_(&sites) {
  const std::size_t n = sites.size();
  double hi_x = 0, hi_y = 0;
  for (std::size_t i = 0; i < n; ++i) {
    x0_ = i == 0 ? sites[i].x : std::min(x0_, sites[i].x);
    y0_ = i == 0 ? sites[i].y : std::min(y0_, sites[i].y);
    hi_x = i == 0 ? sites[i].x : std::max(hi_x, sites[i].x);
    hi_y = i == 0 ? sites[i].y : std::max(hi_y, sites[i].y);
  }
  const double w = hi_x - x0_, h = hi_y - y0_;
  const double count = static_cast<double>(std::max<std::size_t>(n, 1));
  // About two sites per cell over the box; a line of sites (no area) gets cells along it.
  cell_ = std::max(std::sqrt(2 / count) * std::sqrt(w) * std::sqrt(h), std::max(w, h) / count);
  if (!(cell_ > 0) || !std::isfinite(cell_)) cell_ = std::max({w, h, 1.0});
  nx_ = std::max(1L, static_cast<long>(std::min(w / cell_, 4 * count)) + 1);
  ny_ = std::max(1L, static_cast<long>(std::min(h / cell_, 4 * count)) + 1);
  const std::size_t cells = static_cast<std::size_t>(nx_ * ny_);
  site_cell_.resize(n);
  start_.assign(cells + 1, 0);
  for (std::size_t i = 0; i < n; ++i) {
    const long cx = clamp_x((sites[i].x - x0_) / cell_), cy = clamp_y((sites[i].y - y0_) / cell_);
    site_cell_[i] = static_cast<std::size_t>(cy * nx_ + cx);
    ++start_[site_cell_[i] + 1];
  }
  for (std::size_t c = 0; c < cells; ++c) start_[c + 1] += start_[c];
  order_.resize(n);
  std::vector<int> fill(start_.begin(), start_.end() - 1);
  for (std::size_t i = 0; i < n; ++i)
    order_[static_cast<std::size_t>(fill[site_cell_[i]]++)] = static_cast<int>(i);
}

long SiteGrid::clamp_x(double t) const {
  if (!(t > 0)) return 0;  // also NaN
  return t >= static_cast<double>(nx_ - 1) ? nx_ - 1 : static_cast<long>(t);
}
long SiteGrid::clamp_y(double t) const {
  if (!(t > 0)) return 0;
  return t >= static_cast<double>(ny_ - 1) ? ny_ - 1 : static_cast<long>(t);
}

double SiteGrid::distance_to_cells(Site q, long cx0, long cx1, long cy0, long cy1) const {
  // The outer cells reach to infinity on their open sides (sites are clamped into them).
  const double lx = cx0 == 0 ? -HUGE_VAL : x0_ + static_cast<double>(cx0) * cell_;
  const double hx = cx1 == nx_ - 1 ? HUGE_VAL : x0_ + static_cast<double>(cx1 + 1) * cell_;
  const double ly = cy0 == 0 ? -HUGE_VAL : y0_ + static_cast<double>(cy0) * cell_;
  const double hy = cy1 == ny_ - 1 ? HUGE_VAL : y0_ + static_cast<double>(cy1 + 1) * cell_;
  const double dx = q.x < lx ? lx - q.x : (q.x > hx ? q.x - hx : 0);
  const double dy = q.y < ly ? ly - q.y : (q.y > hy ? q.y - hy : 0);
  return std::sqrt(dx * dx + dy * dy);
}

double SiteGrid::unvisited_distance(Site q, long qx, long qy, long s) const {
  return outside_distance(q, qx - s, qx + s, qy - s, qy + s);
}

double SiteGrid::outside_distance(Site q, long cx0, long cx1, long cy0, long cy1) const {
  // The cells beyond each side of the rectangle, as four blocks of whole rows or columns.
  double d = HUGE_VAL;
  if (cx0 > 0) d = std::min(d, distance_to_cells(q, 0, cx0 - 1, 0, ny_ - 1));
  if (cx1 < nx_ - 1) d = std::min(d, distance_to_cells(q, cx1 + 1, nx_ - 1, 0, ny_ - 1));
  if (cy0 > 0) d = std::min(d, distance_to_cells(q, 0, nx_ - 1, 0, cy0 - 1));
  if (cy1 < ny_ - 1) d = std::min(d, distance_to_cells(q, 0, nx_ - 1, cy1 + 1, ny_ - 1));
  // Less the rounding of the cells' edges, so that no unvisited site is nearer than this.
  return std::max(0.0, d - 1e-9 * cell_);
}

std::vector<int> SiteGrid::nearest(Site q, std::size_t k) const {
  const std::vector<Site>& sites = *sites_;
  k = std::min(k, sites.size());
  // Ring by ring around q's cell, every site met, until the k-th nearest of them is no farther
  // than any cell not visited yet; then the k least (squared distance, index) pairs, in order.
  thread_local std::vector<std::pair<double, int>> met;
  met.clear();
  const long qx = clamp_x((q.x - x0_) / cell_), qy = clamp_y((q.y - y0_) / cell_);
  auto visit = [&](long cx, long cy) {
    if (cx < 0 || cy < 0 || cx >= nx_ || cy >= ny_) return;
    const std::size_t c = static_cast<std::size_t>(cy * nx_ + cx);
    for (const int* it = begin(c); it != end(c); ++it) {
      const Site& s = sites[static_cast<std::size_t>(*it)];
      const double dx = s.x - q.x, dy = s.y - q.y;
      met.push_back({dx * dx + dy * dy, *it});
    }
  };
  const long rings = std::max(nx_, ny_);
  for (long s = 0; s <= rings && k > 0; ++s) {
    for (long cx = qx - s; cx <= qx + s; ++cx) {
      visit(cx, qy - s);
      if (s > 0) visit(cx, qy + s);
    }
    for (long cy = qy - s + 1; cy <= qy + s - 1; ++cy) {
      visit(qx - s, cy);
      visit(qx + s, cy);
    }
    if (met.size() < k) continue;
    // Every cell not visited yet is at least s cells away from q's (clamped) cell, and beyond
    // the visited square's sides: a site far outside the grid (an object far from a lattice's
    // block of destinations) is farther from all of them than the ring count says, and would
    // otherwise visit every cell, ring by ring.
    const double gap = static_cast<double>(s) * cell_, beyond = unvisited_distance(q, qx, qy, s);
    const auto kth = met.begin() + static_cast<std::ptrdiff_t>(k - 1);
    std::nth_element(met.begin(), kth, met.end());
    if (kth->first <= gap * gap || kth->first < beyond * beyond) break;
  }
  const std::size_t keep = std::min(k, met.size());
  std::partial_sort(met.begin(), met.begin() + static_cast<std::ptrdiff_t>(keep), met.end());
  std::vector<int> out(keep);
  for (std::size_t i = 0; i < keep; ++i) out[i] = met[i].second;
  return out;
}

}  // namespace nanoplan::matching
