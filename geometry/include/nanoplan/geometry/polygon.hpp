#pragma once
/// \file Exact predicates on input polygons, used by the scene reader.

#include <nanoplan/geometry/types.hpp>

#include <string>

namespace nanoplan::geometry {

/// Why a polygon is not simple, or empty when it is.
/// \pre consecutive repeated vertices (and a repeated closing vertex) were already dropped and
///      the polygon has at least 3 vertices.
std::string polygon_simplicity_problem(const std::vector<Point>& polygon);

/// True when the vertices run counter-clockwise (exact signed area sign; collinear rings = false).
bool is_counter_clockwise(const std::vector<Point>& polygon);

/// Drops consecutive repeated vertices and a repeated closing vertex.
std::vector<Point> drop_repeated_vertices(const std::vector<Point>& polygon);

}  // namespace nanoplan::geometry
