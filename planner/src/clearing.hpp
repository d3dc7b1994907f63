#pragma once
// Clearing moves for a finished plan: objects that no step moves and that lie on no destination
// (surplus objects, objects of another type) but keep pushes off the ways the obstacles alone
// would allow, each pushed once to a roomy spot off those ways, so that the scene can be planned
// again without them in the way.

#include "context.hpp"
#include "eligibility.hpp"

#include <optional>
#include <vector>

namespace nanoplan::pipeline {

/// The clearing pushes (`buffer`, no destination) and the scene as they leave it.
struct Clearing {
  std::vector<Push> pushes;  ///< valid in their order on the scene, each disturbing nothing
  Scene cleared;             ///< the scene with the cleared objects where their pushes end
};

/// For the plan `done` (pushes in its order) that leaves the destinations `empty` empty: the
/// objects it never moves, not placed on a destination of their type, that lie on its ways (they
/// come closer than the interference distance to the path around the obstacles alone of a push
/// that detours, or from the nearest object the plan leaves to an empty destination), pushed to
/// the nearest spot that keeps the interference distance from every object, destination and
/// such way; or nothing when no object blocks a way, or none that does has such a spot.
std::optional<Clearing> clearing_moves(Context& ctx, const Eligibility& eligibility,
                                       const std::vector<Push>& done,
                                       const std::vector<int>& empty);

}  // namespace nanoplan::pipeline
