#pragma once
/// \file The paper's bipartite graph of objects (L) and destinations (R): direct edges where a
/// straight push is safe, detour edges added later (ExtendBipartiteGraph), then Assignment.

#include <nanoplan/matching/hungarian.hpp>

#include <functional>
#include <vector>

namespace nanoplan::matching {

/// One edge: pushing `object` to `destination` costs `cost` along path number `path`.
struct Edge {
  int object = -1;       ///< index into the graph's objects
  int destination = -1;  ///< index into the graph's destinations
  double cost = 0;       ///< cost of the push
  int path = -1;         ///< caller's handle of the path (e.g. -1 = straight segment)
};

/// A matched edge of an assignment.
struct Match {
  int object = -1;       ///< object index
  int destination = -1;  ///< destination index
  double cost = 0;       ///< edge cost
  int path = -1;         ///< the edge's path handle
};

/// Objects and destinations of one type with their candidate edges; parallel edges keep the
/// cheapest.
class BipartiteGraph {
 public:
  /// An empty graph with `objects` left nodes and `destinations` right nodes.
  BipartiteGraph(int objects, int destinations);

  /// The paper's BipartiteGraph: an edge for every pair whose straight push `is_safe`, costed by
  /// `cost`. Quadratic in calls; the planner uses lazy checking instead for large scenes.
  static BipartiteGraph direct(int objects, int destinations,
                               const std::function<bool(int, int)>& is_safe,
                               const std::function<double(int, int)>& cost);

  /// Adds an edge, or lowers the cost of an existing one.
  void add(const Edge& edge);
  /// The paper's ExtendBipartiteGraph: adds every edge of `edges`.
  void extend(const std::vector<Edge>& edges);
  /// Removes the edge between `object` and `destination`, if any.
  void remove(int object, int destination);
  /// The edge between the two, or nullptr.
  const Edge* find(int object, int destination) const;

  /// The paper's Assignment: a minimum-cost assignment covering as many destinations as
  /// possible (Maximum) or all of them (Full, else empty with `Infeasible`).
  std::vector<Match> assign(AssignmentMode mode, AssignmentStatus* status = nullptr) const;

  /// Number of left nodes.
  int objects() const { return objects_; }
  /// Number of right nodes.
  int destinations() const { return destinations_; }

 private:
  int objects_, destinations_;
  std::vector<Edge> dense_;  // destinations x objects; path == -2 marks no edge
};

}  // namespace nanoplan::matching
