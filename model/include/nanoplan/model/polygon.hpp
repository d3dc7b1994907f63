#pragma once
/// \file Exact predicates on input polygons (the scene reader's rules), decided on the double
/// coordinates as exact rationals: a floating-point filter with an exact fallback.

#include <nanoplan/model/point.hpp>

#include <cmath>
#include <string>
#include <vector>

namespace nanoplan {

/// Exactly: +1 when c lies left of the directed line ab, -1 right, 0 on it.
int orientation(const Point& a, const Point& b, const Point& c);

/// The orientation's sign where doubles prove it (Shewchuk's bound on the rounded determinant),
/// 0 where they cannot, near underflow included: a filter in front of an exact predicate.
inline int certain_orientation(const Point& a, const Point& b, const Point& c) {
  const double l = (b.x - a.x) * (c.y - a.y), r = (b.y - a.y) * (c.x - a.x), det = l - r;
  const double sum = std::fabs(l) + std::fabs(r), bound = 3.3306690738754716e-16 * sum;
  if (sum < 1e-280) return 0;  // near underflow the bound fails
  return det > bound ? 1 : -det > bound ? -1 : 0;
}

/// Exactly: do the closed segments ab and cd share a point? Either may be a single point.
bool segments_touch(const Point& a, const Point& b, const Point& c, const Point& d);

/// Why a polygon is not simple (two non-adjacent edges touch, a spike doubles the boundary back,
/// all vertices are collinear), or empty when it is.
/// \pre consecutive repeated vertices (and a repeated closing vertex) were already dropped and
///      the polygon has at least 3 vertices.
std::string polygon_simplicity_problem(const std::vector<Point>& polygon);

/// True when the vertices run counter-clockwise (exact signed area; collinear rings: false).
bool is_counter_clockwise(const std::vector<Point>& polygon);

/// Drops consecutive repeated vertices and a repeated closing vertex.
std::vector<Point> drop_repeated_vertices(const std::vector<Point>& polygon);

}  // namespace nanoplan
