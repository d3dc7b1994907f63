#pragma once
// Private to the planner: turning a set of pushes into an order, resolving precedence cycles by
// exchanging destinations and by buffer moves. Geometry decides the arcs; the abstract
// sequencing module orders them.

#include <nanoplan/geometry/cspace.hpp>
#include <nanoplan/planner/model.hpp>

#include <functional>
#include <optional>
#include <vector>

namespace nanoplan::detail {

/// One push of the plan: `destination` -1 marks a buffer move.
struct PlannedPush {
  int object = -1;
  int destination = -1;
  geometry::Polyline path;
};

/// What the sequencer needs from the planner.
struct SequenceContext {
  const Scene* scene = nullptr;
  const geometry::CSpace* cspace = nullptr;
  /// A safe path from `from` to `to` (straight when possible), or none.
  std::function<std::optional<geometry::Polyline>(const Point& from, const Point& to)> find_path;
  /// A safe path from `from` to `to` that keeps each avoided point farther than its radius (the
  /// points become discs for this path only), or none.
  std::function<std::optional<geometry::Polyline>(const Point& from, const Point& to,
                                                  const std::vector<std::pair<Point, double>>& avoid)>
      find_path_avoiding;
  bool resolve_cycles = true;
};

/// The ordered plan, or the best valid prefix when a cycle survives.
struct SequenceResult {
  std::vector<PlannedPush> pushes;    ///< in execution order (only the ordered ones when !ok)
  std::vector<PlannedPush> unplaced;  ///< pushes left out by a surviving cycle
  std::vector<int> cycle_objects;     ///< objects of the pushes on the surviving cycle
  bool ok = true;
  int initial_fvs = 0;   ///< feedback vertex set size of the graph as first built
  int exchanges = 0;     ///< destination swaps kept
  int reroutes = 0;      ///< pushes sent around the resting places they disturbed
  int buffer_moves = 0;  ///< temporary moves added
  std::size_t arcs = 0;  ///< precedence arcs of the final graph
};

/// Orders `pushes` (each object at most once on entry) with the nearest-next rule, resolving
/// cycles first when the context allows.
SequenceResult sequence_pushes(const SequenceContext& ctx, std::vector<PlannedPush> pushes);

}  // namespace nanoplan::detail
