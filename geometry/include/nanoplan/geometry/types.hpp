#pragma once
/// \file The geometry kernel's plain value types (the model's points, plus obstacle shapes): no
/// CGAL type ever appears here.

#include <nanoplan/model/point.hpp>

#include <vector>

namespace nanoplan::geometry {

using nanoplan::Box;       ///< a closed axis-aligned rectangle (the model's)
using nanoplan::Point;     ///< a point with exact double coordinates (the model's)
using nanoplan::Polyline;  ///< consecutive points joined by segments (the model's)

/// A polygonal obstacle with its clearance (1 vertex = point, 2 = segment, 3+ = simple polygon).
struct ObstacleShape {
  std::vector<Point> polygon;  ///< vertices, counter-clockwise once normalised
  double clearance = 0;        ///< minimum allowed distance of a pushed centre from the polygon
};

}  // namespace nanoplan::geometry
