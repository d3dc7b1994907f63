#pragma once
// Private to the planner: where objects rest, indexed for "which of them lie near this path",
// and the one sweep for "does this push disturb a resting object" (the contract's rule 3).

#include "context.hpp"

#include <algorithm>
#include <vector>

namespace nanoplan::pipeline {

/// Points with caller ids, sorted by x, for "which of these lie near this box" queries.
class PointIndex {
 public:
  /// Adds a point; call finish() before querying.
  void add(const Point& p, int id) { items_.push_back({p, id}); }
  /// Sorts the points (by x, then id, so that equal inputs give equal orders).
  void finish() {
    std::sort(items_.begin(), items_.end(), [](const Item& a, const Item& b) {
      return a.p.x < b.p.x || (a.p.x == b.p.x && a.id < b.id);
    });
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

 private:
  struct Item {
    Point p;
    int id;
  };
  std::vector<Item> items_;
};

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
    index_.near(bounding_box(path), max_interference_, [&](int u) {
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
