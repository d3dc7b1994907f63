#pragma once
/// \file The plain geometric values every module shares; no CGAL type ever appears here.

#include <vector>

namespace nanoplan {

/// A point in the plane; its double coordinates are taken as exact rationals by every predicate.
struct Point {
  double x = 0;  ///< abscissa
  double y = 0;  ///< ordinate
};

/// Exact equality of coordinates (no tolerance).
inline bool operator==(const Point& a, const Point& b) {
  return a.x == b.x && a.y == b.y;
}
/// Exact inequality of coordinates.
inline bool operator!=(const Point& a, const Point& b) {
  return !(a == b);
}

/// A polyline: consecutive points joined by straight segments.
using Polyline = std::vector<Point>;

/// A closed axis-aligned rectangle.
struct Box {
  Point min;  ///< lower-left corner
  Point max;  ///< upper-right corner
};

}  // namespace nanoplan
