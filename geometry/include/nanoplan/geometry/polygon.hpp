#pragma once
/// \file The exact input-polygon predicates, which live in the model (the scene reader uses
/// them without the geometry kernel); named here too for embedders of the kernel.

#include <nanoplan/geometry/types.hpp>
#include <nanoplan/model/polygon.hpp>

namespace nanoplan::geometry {

using nanoplan::drop_repeated_vertices;      ///< consecutive repeats dropped
using nanoplan::is_counter_clockwise;        ///< exact orientation of a ring
using nanoplan::polygon_simplicity_problem;  ///< why a ring is not simple, or empty

}  // namespace nanoplan::geometry
