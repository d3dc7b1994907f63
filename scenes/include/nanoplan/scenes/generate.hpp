#pragma once
/// \file Reproducible random scenes for tests and benchmarks (`nanoplan generate`).

#include <nanoplan/model/model.hpp>

#include <cstdint>
#include <string>

namespace nanoplan {

/// Parameters of a generated scene, at their documented defaults.
struct GenerateOptions {
  std::string layout = "uniform";  ///< uniform, lattice, cups, corridor, wires, discs or array
  int objects = 50;                ///< number of objects
  int destinations = -1;           ///< number of destinations (-1: as many as objects)
  int obstacles = -1;              ///< number of obstacles (-1: the layout's default)
  std::uint64_t seed = 1;          ///< random seed: same seed, same scene, same bytes
  double size = 0;                 ///< side of the square scene (0: chosen from the counts)
  double radius = 2.0;             ///< object radius
  double clearance_min = 2.0;      ///< smallest obstacle clearance
  double clearance_max = 5.0;      ///< largest obstacle clearance
  double density = 0.2;            ///< discs layout: fraction of the workspace the discs cover
  int grid = 30;                   ///< array layout: traps per side of the square trap grid
  double load = 0.5;               ///< array layout: probability that a trap holds an atom
  int block = 0;  ///< array layout: side of the centred target block (0: the largest with 10 % more
                  ///< atoms expected than sites)
  double spacing = 0;       ///< array layout: trap spacing (0: four object radii)
  double interference = 0;  ///< array layout: the scene's interference distance (0: the spacing)
};

/// The documented defaults: uniform, 50 objects and destinations, 10 obstacles, seed 1.
inline GenerateOptions default_generate_options() {
  return GenerateOptions{};
}

/// Builds a scene; objects and destinations lie in free space with room to spare.
/// Throws InputError for options out of range.
Scene generate_scene(const GenerateOptions& options);

}  // namespace nanoplan
