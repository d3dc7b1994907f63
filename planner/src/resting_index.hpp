#pragma once
// Private to the planner: where objects rest, indexed for "which of them lie near this path",
// and the one sweep for "does this push disturb a resting object" (the contract's rule 3).

#include "context.hpp"

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <vector>

namespace nanoplan::pipeline {

/// Points with caller ids, sorted by x, for "which of these lie near this box" queries.
class PointIndex {
 public:
  /// Adds a point; call finish() before querying.
  void add(const Point& p, int id) { items_.push_back({p, id}); }
  /// Sorts the points (by x, then id, so that equal inputs give equal orders) and bins them.
  void finish() {
    std::sort(items_.begin(), items_.end(), [](const Item& a, const Item& b) {
      return a.p.x < b.p.x || (a.p.x == b.p.x && a.id < b.id);
    });
    bin();
  }
  /// Calls f(id) for every point within the widened `margin` of box `b`, in index order.
  template <class F>
  void near(const Box& b, double margin, F&& f) const {
    const double m = widened_margin(b, margin);
    auto it = std::lower_bound(items_.begin(), items_.end(), b.min.x - m,
                               [](const Item& a, double x) { return a.p.x < x; });
    for (; it != items_.end() && it->p.x <= b.max.x + m; ++it)
      if (it->p.y >= b.min.y - m && it->p.y <= b.max.y + m) f(it->id);
  }
  /// As near(bounding_box(path), margin, f), without the points only the box holds: the same
  /// ids in the same order, of those in the cells within the widened margin of the path's
  /// segments (a superset of the points within `margin` of the path). A long diagonal push's box
  /// holds a good part of the scene, its corridor a few points.
  template <class F>
  void near_path(const Polyline& path, double margin, F&& f) const {
    const Box b = bounding_box(path);
    if (path.empty() || cells_.empty()) return near(b, margin, f);
    const double m = widened_margin(b, margin);
    thread_local std::vector<std::size_t> hits;
    thread_local std::vector<std::uint32_t> stamp;
    thread_local std::uint32_t epoch = 0;
    if (stamp.size() < items_.size()) stamp.assign(items_.size(), 0), epoch = 0;
    if (++epoch == 0) std::fill(stamp.begin(), stamp.end(), 0), epoch = 1;
    hits.clear();
    for (std::size_t k = 0; k + 1 < std::max<std::size_t>(path.size(), 2); ++k)
      for_each_cell_near_segment(path[k], path[std::min(k + 1, path.size() - 1)], m,
                                 [&](std::size_t cell) {
                                   for (std::size_t i = start_[cell]; i < start_[cell + 1]; ++i) {
                                     const std::size_t at = cells_[i];
                                     if (stamp[at] != epoch) stamp[at] = epoch, hits.push_back(at);
                                   }
                                 });
    std::sort(hits.begin(), hits.end());  // places in items_: the order near() scans them in
    std::vector<std::size_t> found;
    found.swap(hits);  // f may query an index itself
    for (std::size_t at : found) {
      const Point& q = items_[at].p;
      if (q.x >= b.min.x - m && q.x <= b.max.x + m && q.y >= b.min.y - m && q.y <= b.max.y + m)
        f(items_[at].id);
    }
    found.swap(hits);  // its storage for the next query
  }

 private:
  struct Item {
    Point p;
    int id;
  };
  // A uniform grid of the items' places in items_, about four points a cell.
  void bin();
  // Calls f(cell) for every cell holding a point within (the widened) `m` of segment ac,
  // and some more: row by row, the segment's x-range over the row's y-range widened by m.
  template <class F>
  void for_each_cell_near_segment(const Point& a, const Point& c, double m, F&& f) const {
    const double hair =
        1e-9 * cell_ + 1e-12 * (std::fabs(a.x) + std::fabs(a.y) + std::fabs(c.x) + std::fabs(c.y)) +
        m * 1e-9;
    const double lo_y = std::min(a.y, c.y), hi_y = std::max(a.y, c.y);
    const long r0 = row(lo_y - m - hair), r1 = row(hi_y + m + hair);
    const double dx = c.x - a.x, dy = c.y - a.y;
    for (long r = r0; r <= r1; ++r) {
      // Points of the row lie within m of the segment only where its y is within m of theirs.
      const double ya = std::max(lo_y, y0_ + static_cast<double>(r) * cell_ - m - hair);
      const double yb = std::min(hi_y, y0_ + static_cast<double>(r + 1) * cell_ + m + hair);
      double xa = std::min(a.x, c.x), xb = std::max(a.x, c.x);
      if (dy != 0 && ya <= yb) {
        const double ta = (ya - a.y) / dy, tb = (yb - a.y) / dy;
        xa = a.x + ta * dx, xb = a.x + tb * dx;
        if (xa > xb) std::swap(xa, xb);
        const double slack = hair * (1 + std::fabs(dx / dy));
        xa = std::max(xa - slack, std::min(a.x, c.x)),
        xb = std::min(xb + slack, std::max(a.x, c.x));
      }
      const long c0 = column(xa - m - hair), c1 = column(xb + m + hair);
      for (long col = c0; col <= c1; ++col) f(static_cast<std::size_t>(r * nx_ + col));
    }
  }
  long column(double x) const;
  long row(double y) const;

  std::vector<Item> items_;
  double x0_ = 0, y0_ = 0, cell_ = 1;
  long nx_ = 0, ny_ = 0;
  std::vector<std::size_t> start_, cells_;  // cell c holds items_[cells_[start_[c]..start_[c+1])]
};

inline void PointIndex::bin() {
  start_.clear(), cells_.clear(), nx_ = ny_ = 0;
  const std::size_t n = items_.size();
  if (n == 0) return;
  double y1 = items_[0].p.y;
  x0_ = items_.front().p.x, y0_ = y1;  // sorted by x
  for (const Item& it : items_) y0_ = std::min(y0_, it.p.y), y1 = std::max(y1, it.p.y);
  const double w = items_.back().p.x - x0_, h = y1 - y0_;
  if (!std::isfinite(w) || !std::isfinite(h)) return;  // no grid: near_path() scans the box
  const double count = static_cast<double>(n);
  cell_ = std::max(std::sqrt(4 / count) * std::sqrt(w) * std::sqrt(h), std::max(w, h) / count);
  if (!(cell_ > 0) || !std::isfinite(cell_)) cell_ = std::max({w, h, 1.0});
  nx_ = std::max(1L, static_cast<long>(std::min(w / cell_, 4 * count)) + 1);
  ny_ = std::max(1L, static_cast<long>(std::min(h / cell_, 4 * count)) + 1);
  start_.assign(static_cast<std::size_t>(nx_ * ny_) + 1, 0);
  std::vector<std::size_t> cell_of(n);
  for (std::size_t i = 0; i < n; ++i) {
    cell_of[i] = static_cast<std::size_t>(row(items_[i].p.y) * nx_ + column(items_[i].p.x));
    ++start_[cell_of[i] + 1];
  }
  for (std::size_t c = 1; c < start_.size(); ++c) start_[c] += start_[c - 1];
  cells_.resize(n);
  std::vector<std::size_t> fill(start_.begin(), start_.end() - 1);
  for (std::size_t i = 0; i < n; ++i) cells_[fill[cell_of[i]]++] = i;
}

inline long PointIndex::column(double x) const {
  const double t = (x - x0_) / cell_;
  if (!(t > 0)) return 0;  // also NaN
  return t >= static_cast<double>(nx_ - 1) ? nx_ - 1 : static_cast<long>(t);
}

inline long PointIndex::row(double y) const {
  const double t = (y - y0_) / cell_;
  if (!(t > 0)) return 0;
  return t >= static_cast<double>(ny_ - 1) ? ny_ - 1 : static_cast<long>(t);
}

/// The objects at rest (never moved so far), indexed by where they rest.
class RestingObjects {
 public:
  /// Indexes every object whose `moving` flag is 0.
  RestingObjects(const Context& ctx, const std::vector<char>& moving) : ctx_(ctx) {
    const Scene& s = ctx.scene();
    for (size_t i = 0; i < s.objects.size(); ++i)
      if (!moving[i]) index_.add(s.objects[i].at, static_cast<int>(i));
    index_.finish();
    max_interference_ = max_interference_distance(s);
  }
  /// Exactly: does pushing object `pushed` along `path` disturb a resting object?
  bool disturbed_by(int pushed, const Polyline& path) const {
    bool hit = false;
    index_.near_path(path, max_interference_, [&](int u) {
      if (!hit &&
          geometry::disturbs(ctx_.scene().objects[u].at, path, ctx_.interference(pushed, u)))
        hit = true;
    });
    return hit;
  }

 private:
  const Context& ctx_;
  PointIndex index_;
  double max_interference_ = 0;
};

}  // namespace nanoplan::pipeline
