#pragma once
/// \file Double-precision measures of points and polylines: distances, lengths, boxes. They
/// estimate and rank; no geometric decision (is this safe, does this disturb) is taken with them.

#include <nanoplan/model/point.hpp>

#include <algorithm>
#include <cmath>

namespace nanoplan {

/// pi, for angles.
inline constexpr double kPi = 3.14159265358979323846;

/// Euclidean distance of two points.
inline double distance(const Point& a, const Point& b) {
  return std::hypot(a.x - b.x, a.y - b.y);
}

/// Euclidean distance from `o` to the closed segment ab.
inline double distance_to_segment(const Point& o, const Point& a, const Point& b) {
  const double dx = b.x - a.x, dy = b.y - a.y, len2 = dx * dx + dy * dy;
  const double t =
      len2 > 0 ? std::clamp(((o.x - a.x) * dx + (o.y - a.y) * dy) / len2, 0.0, 1.0) : 0.0;
  return std::hypot(o.x - a.x - t * dx, o.y - a.y - t * dy);
}

/// Euclidean distance from `o` to a polyline (to its only point when it has one).
/// \pre path is not empty.
inline double distance_to_polyline(const Point& o, const Polyline& path) {
  if (path.size() == 1) return distance(o, path[0]);
  double best = INFINITY;
  for (size_t i = 1; i < path.size(); ++i)
    best = std::min(best, distance_to_segment(o, path[i - 1], path[i]));
  return best;
}

/// Sum of the segment lengths of a polyline.
inline double path_length(const Polyline& path) {
  double len = 0;
  for (size_t i = 1; i < path.size(); ++i) len += distance(path[i - 1], path[i]);
  return len;
}

/// The empty box, which `grow` widens to the first point it is given.
inline Box empty_box() {
  return Box{{INFINITY, INFINITY}, {-INFINITY, -INFINITY}};
}

/// Widens `box` to contain `p`.
inline void grow(Box& box, const Point& p) {
  box.min.x = std::min(box.min.x, p.x), box.min.y = std::min(box.min.y, p.y);
  box.max.x = std::max(box.max.x, p.x), box.max.y = std::max(box.max.y, p.y);
}

/// The bounding box of some points (the empty box for none).
inline Box bounding_box(const std::vector<Point>& points) {
  Box b = empty_box();
  for (const Point& p : points) grow(b, p);
  return b;
}

/// `margin` widened by a relative hair of the box's magnitude, so that a candidate filter in
/// doubles around `b` never drops a point that lies within `margin` exactly; callers then decide
/// exactly.
inline double widened_margin(const Box& b, double margin) {
  return margin * (1 + 1e-9) +
         1e-12 *
             (std::fabs(b.min.x) + std::fabs(b.max.x) + std::fabs(b.min.y) + std::fabs(b.max.y)) +
         1e-300;
}

/// Is `q` within (the widened) `margin` of the closed box `b` in both axes?
inline bool near_box(const Box& b, const Point& q, double margin) {
  const double m = widened_margin(b, margin);
  return q.x >= b.min.x - m && q.x <= b.max.x + m && q.y >= b.min.y - m && q.y <= b.max.y + m;
}

}  // namespace nanoplan
