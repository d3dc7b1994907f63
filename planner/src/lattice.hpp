#pragma once
// The trap-grid stage: a scene whose objects and destinations sit on one square grid, the
// destinations a full rectangular block, no obstacles, one type, is planned by moves along the
// grid instead of by the general assignment. With the interference distance at most half the
// spacing the ways between the rows are free, and every empty site is filled straight from a
// free object along them (no placed object moves); up to the spacing, columns then rows are
// compacted (each a line of objects shifting along itself, which keeps every push clear).

#include "context.hpp"
#include "eligibility.hpp"

#include <optional>
#include <vector>

namespace nanoplan::pipeline {

/// How the trap-grid stage filled the block.
enum class LatticeMoves {
  Corridors,  ///< interference <= spacing / 2: each free object along the ways between rows
  Compaction  ///< interference <= spacing: columns, then rows, compacted towards the block
};

/// The trap-grid stage's pushes, in execution order, each checked exactly against where the
/// objects rest when it runs; sites the block still lacks are left for the chains.
struct LatticePlan {
  LatticeMoves moves = LatticeMoves::Corridors;
  std::vector<Push> pushes;
};

/// The pushes that fill the block, or nothing when the scene is not such a grid (off the grid,
/// obstacles, several types, fewer objects than sites, interference above the spacing) or a
/// push would not be valid (then the general pipeline plans it).
std::optional<LatticePlan> plan_lattice(Context& ctx, const Eligibility& eligibility);

}  // namespace nanoplan::pipeline
