#pragma once
/// \file Structure-aware degenerate scenes: the geometry that polygons traced from microscope
/// images are full of, for robustness tests, fuzzing and long soak runs.

#include <nanoplan/model/model.hpp>

#include <cstdint>
#include <string>
#include <vector>

namespace nanoplan {

/// The classes of degeneracy a scene can be built from.
enum class Degeneracy {
  NearCollinear,   ///< a vertex 1 ulp to 1e-6 (relative) off the line of its neighbours
  Midpoint,        ///< the double midpoint of an edge inserted (on the edge or a hair off it)
  CollinearRun,    ///< several exactly collinear vertices along an edge
  MicroEdge,       ///< a vertex split into two a relative 1e-12 apart
  Notch,           ///< a thin notch or dent cut into an edge
  Spike,           ///< a thin spike out of an edge
  Touching,        ///< obstacles sharing an edge or a vertex, or overlapping
  PointsSegments,  ///< point and segment obstacles
  ClearanceEdge,   ///< objects and destinations exactly at clearance distance, or coincident
  ExtremeScale,    ///< coordinates from 1e-9 to 1e14 in size, far translations, tiny clearances
  ExtremeOptions   ///< extreme planner options (arc angles 0.1 and 180, other costs, no cycles)
};

/// Names of the classes, in enum order (`near_collinear`, `midpoint`, ...).
const std::vector<std::string>& degeneracy_names();

/// A reproducible degenerate scene: a few obstacles, objects and destinations built from the
/// classes `seed` picks (a scene the reader accepts: simple polygons, magnitudes below 1e15).
Scene degenerate_scene(std::uint64_t seed);

/// The same with the classes given.
Scene degenerate_scene(std::uint64_t seed, const std::vector<Degeneracy>& classes);

}  // namespace nanoplan
