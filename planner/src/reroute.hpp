#pragma once
// Private to the planner: paths for pushes that would disturb an object at rest (the contract's
// rule 3), around those objects as discs of their interference distance.

#include "assignment.hpp"
#include "resting_index.hpp"

#include <nanoplan/geometry/paths.hpp>

#include <optional>
#include <string>
#include <vector>

namespace nanoplan::pipeline {

/// The C-space with every never-moved object as a disc of its interference distance, and its
/// path finder, built once per pushed type and round (a mesh costs far more than one search).
struct Around {
  geometry::CSpace space;
  geometry::VisibilityGraph graph;
  explicit Around(geometry::CSpace cs) : space(std::move(cs)), graph(space) {}
};

/// The never-moved objects (moved[i] == 0) as discs of their interference distance with pushes
/// of `type`, in object order; with a window, only those whose centre lies in it, and the one
/// farthest from the origin (so that the C-space's rounding margin is the same as with all).
std::vector<geometry::ObstacleShape> resting_discs(const Context& ctx,
                                                   const std::vector<char>& moved,
                                                   const std::string& type,
                                                   const Box* window = nullptr);

/// A path for the push around the resting objects in `around`, or none when the search finds
/// none or its path still disturbs one of them.
std::optional<Polyline> reroute(Context& ctx, const MatchedPush& p, const RestingObjects& resting,
                                const Around& around);

/// What a local reroute found: a path, proof that none exists, or nothing decided (then the
/// C-space around every resting object decides).
struct LocalReroute {
  bool decided = false;
  std::optional<Polyline> path;
};

/// The reroute in a C-space cut to the push's surroundings: when decided, the same answer as
/// reroute() over every resting object (`all_discs` of them), at the cost of a small mesh.
LocalReroute reroute_locally(Context& ctx, const MatchedPush& p, const RestingObjects& resting,
                             const std::vector<char>& moved, size_t all_discs);

}  // namespace nanoplan::pipeline
