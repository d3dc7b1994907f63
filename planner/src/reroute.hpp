#pragma once
// Private to the planner: paths for pushes that would disturb an object at rest (the contract's
// rule 3), around those objects as discs of their interference distance.

#include "assignment.hpp"
#include "resting_index.hpp"

#include <nanoplan/geometry/paths.hpp>

#include <functional>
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

/// Discs as obstacles.
using Discs = std::vector<geometry::ObstacleShape>;
/// The discs a window holds for a local search, or none when the search should not be local.
using DiscsInWindow = std::function<std::optional<Discs>(const Box& window)>;

/// A shortest path from `from` to `to` in the C-space cut to a window around them, with the
/// discs `discs_in` gives for the window (of radius at most `max_radius`): when decided, the
/// answer of the search over the whole C-space with every disc, which `exact` checks a path
/// against, at the cost of a small mesh.
LocalReroute search_in_window(const Context& ctx, const Point& from, const Point& to,
                              double max_radius, const DiscsInWindow& discs_in,
                              const std::function<bool(const Polyline&)>& exact);

/// The reroute in a C-space cut to the push's surroundings: when decided, the same answer as
/// reroute() over every resting object (`all_discs` of them), at the cost of a small mesh.
LocalReroute reroute_locally(Context& ctx, const MatchedPush& p, const RestingObjects& resting,
                             const std::vector<char>& moved, size_t all_discs);

/// A safe path from `from` to `to` that keeps each avoided point farther than its radius (discs
/// for this path only): straight when that is safe, else the shortest detour, searched first in
/// a window around the two (search_in_window) and over the whole C-space when that is undecided.
std::optional<Polyline> find_path_avoiding(Context& ctx, const Point& from, const Point& to,
                                           const std::vector<std::pair<Point, double>>& avoid);

}  // namespace nanoplan::pipeline
