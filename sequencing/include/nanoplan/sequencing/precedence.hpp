#pragma once
/// \file Sequencing (the paper's section 6), kept abstract: nodes, arcs and a travel-cost
/// function, no geometry.

#include <functional>
#include <utility>
#include <vector>

namespace nanoplan::sequencing {

/// Nodes 0..nodes-1 (pushes); an arc (i, j) means i must come before j.
struct PrecedenceGraph {
  int nodes = 0;                          ///< number of nodes
  std::vector<std::pair<int, int>> arcs;  ///< precedence arcs, duplicates allowed
};

/// Travel cost of the inactive move from the end of push `from` (-1: the robot start) to the
/// start of push `to`.
using TravelCost = std::function<double(int from, int to)>;

/// An order, or the nodes of a cycle that prevents one.
struct OrderResult {
  bool ok = false;         ///< a topological order exists
  std::vector<int> order;  ///< every node once, every arc respected (when ok)
  std::vector<int> cycle;  ///< a cycle, in arc order (when not ok)
};

/// Topological order that picks, among the ready nodes, the one nearest the tip (the paper's
/// heuristic); ties, and the first pick when `has_start` is false, go to the lowest `rank`.
/// \pre rank.size() == graph.nodes and ranks are distinct.
OrderResult order_nearest_next(const PrecedenceGraph& graph, const TravelCost& travel,
                               const std::vector<int>& rank, bool has_start);

/// The strongly connected components with more than one node (each sorted), in a fixed order.
std::vector<std::vector<int>> cyclic_components(const PrecedenceGraph& graph);

/// The node pairs (i, j), i < j, with arcs both ways (two-cycles), each once, in increasing order.
std::vector<std::pair<int, int>> two_cycles(const PrecedenceGraph& graph);

/// A smallest set of nodes of `component` whose removal leaves it acyclic: exact (dynamic
/// programming over subsets) up to `exact_limit` nodes, greedy above.
std::vector<int> feedback_vertex_set(const PrecedenceGraph& graph,
                                     const std::vector<int>& component, int exact_limit = 16);

/// Total travel of an order under `travel` (from the robot start when `has_start`).
double order_travel(const std::vector<int>& order, const TravelCost& travel, bool has_start);

}  // namespace nanoplan::sequencing
