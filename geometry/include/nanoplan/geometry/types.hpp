#pragma once
/// \file Plain value types shared by every nanoplan module: no CGAL type ever appears here.

#include <vector>

namespace nanoplan::geometry {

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

/// A polygonal obstacle with its clearance (1 vertex = point, 2 = segment, 3+ = simple polygon).
struct ObstacleShape {
  std::vector<Point> polygon;  ///< vertices, counter-clockwise once normalised
  double clearance = 0;        ///< minimum allowed distance of a pushed centre from the polygon
};

}  // namespace nanoplan::geometry
