#pragma once
/// \file Reproducible random scenes for tests and benchmarks (`nanoplan generate`).

#include <nanoplan/planner/model.hpp>

#include <cstdint>
#include <string>

namespace nanoplan {

/// Parameters of a generated scene; get defaults from default_generate_options().
struct GenerateOptions {
  std::string layout;    ///< uniform, lattice, cups, corridor, wires or discs
  int objects;           ///< number of objects
  int destinations;      ///< number of destinations (-1: as many as objects)
  int obstacles;         ///< number of obstacles (-1: the layout's default)
  std::uint64_t seed;    ///< random seed: same seed, same scene, same bytes
  double size;           ///< side of the square scene (0: chosen from the counts)
  double radius;         ///< object radius
  double clearance_min;  ///< smallest obstacle clearance
  double clearance_max;  ///< largest obstacle clearance
  double density;        ///< discs layout: fraction of the workspace the discs cover
};

/// The documented defaults: uniform, 50 objects and destinations, 10 obstacles, seed 1.
inline GenerateOptions default_generate_options() {
  return GenerateOptions{"uniform", 50, -1, -1, 1, 0, 2.0, 2.0, 5.0, 0.2};
}

/// Builds a scene; objects and destinations lie in free space with room to spare.
/// Throws InputError for options out of range.
Scene generate_scene(const GenerateOptions& options);

}  // namespace nanoplan
