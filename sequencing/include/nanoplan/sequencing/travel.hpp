#pragma once
/// \file The tip's travel between pushes as a problem of its own: where each push starts and
/// ends, the precedence arcs every order keeps, and a lower bound on the travel of any order.

#include <nanoplan/matching/bipartite.hpp>
#include <nanoplan/sequencing/precedence.hpp>

#include <cmath>
#include <optional>
#include <vector>

namespace nanoplan::sequencing {

/// Pushes as the tip's travel sees them: after push i it lifts at `ends[i]` and moves straight
/// to the start of the next push.
struct TravelProblem {
  std::vector<matching::Site> starts;         ///< where push i begins
  std::vector<matching::Site> ends;           ///< where push i ends
  std::optional<matching::Site> robot_start;  ///< where the tip is first (none: free first move)
  PrecedenceGraph precedence;                 ///< arcs every order keeps (nodes = pushes)
};

/// Throws std::invalid_argument unless there are as many starts and ends as precedence nodes,
/// every site is finite and every arc joins two of the nodes.
void check_travel_problem(const TravelProblem& problem);

/// Straight distance between two sites (sqrt, not hypot: sites stay below 1e15 in magnitude).
inline double site_distance(const matching::Site& a, const matching::Site& b) {
  const double dx = a.x - b.x, dy = a.y - b.y;
  return std::sqrt(dx * dx + dy * dy);
}

/// Straight travel from the end of push `from` (-1: the robot start) to the start of push `to`.
/// Inline: it is the order improver's inner loop.
inline double travel_between(const TravelProblem& problem, int from, int to) {
  if (from >= 0) return site_distance(problem.ends[from], problem.starts[to]);
  return problem.robot_start ? site_distance(*problem.robot_start, problem.starts[to]) : 0.0;
}

/// Total travel of `order` (from the robot start when there is one).
double travel_of(const TravelProblem& problem, const std::vector<int>& order);

/// True when `order` holds every node of `graph` exactly once and keeps every arc (false when
/// an arc names no node).
bool keeps_precedence(const PrecedenceGraph& graph, const std::vector<int>& order);

/// order_nearest_next (precedence.hpp) for straight travel between the problem's sites, measured
/// as the model's `distance` (std::hypot), from the robot start when there is one: the same
/// order, with the ready pushes' starts in a grid so that a pick looks near the tip.
/// \pre check_travel_problem(problem) passes and `rank` holds one distinct rank per push
/// (both checked: std::invalid_argument).
OrderResult order_nearest_next(const TravelProblem& problem, const std::vector<int>& rank);

/// How travel_lower_bound solves its assignment.
struct TravelBoundOptions {
  int dense_up_to = 500;  ///< pushes up to which the dense solver runs; the sparse one above
  /// nearest push ends per start the sparse solver starts from (fewer: more certificate rounds;
  /// cups 5,000, whose ends lie far from its starts: 32 -> 10 rounds, sequencing 3.8 -> 3.1 s;
  /// uniform 10,000 + 1,000 obstacles: 4 -> 3 rounds, sequencing 1.07 -> 1.30 s). At least 1.
  int candidates = 96;
};

/// A lower bound on the travel of every order of the pushes, precedence or not: each push's
/// start has a distinct predecessor (the robot start or another push's end), so any order's
/// travel is at least the least-cost assignment of predecessors to starts. Dense: exact over
/// that assignment, a free first move when there is no robot start. Sparse (certified over
/// every pair): without a robot start, the tip is placed at the centre of the starts' box and
/// the farthest start from there is subtracted, which keeps the bound valid.
/// \pre check_travel_problem(problem) passes; options.candidates >= 1 (std::invalid_argument).
double travel_lower_bound(const TravelProblem& problem, const TravelBoundOptions& options = {});

}  // namespace nanoplan::sequencing
