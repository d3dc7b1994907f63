#pragma once
/// \file Paths around obstacles: exact shortest paths (the paper's FindPaths) over a navigation
/// mesh of the free space, the reduced visibility graph they are checked against, and the paper's
/// probabilistic-roadmap alternative.

#include <nanoplan/geometry/cspace.hpp>

#include <cstdint>
#include <memory>
#include <optional>
#include <vector>

namespace nanoplan::geometry {

/// A shortest path found from one source to one target.
struct FoundPath {
  int target = -1;    ///< index into the targets given
  Polyline path;      ///< from the target to the source, every segment exactly safe
  double length = 0;  ///< Euclidean length of `path`
};

class VisibilityGraph;

/// Targets located once in a graph's mesh, for many shortest_paths calls from different sources
/// to the same targets (FindPaths searches from every destination to the same objects).
class TargetSet {
 public:
  /// The targets, in the order given to VisibilityGraph::prepare (none for a default set).
  const std::vector<Point>& points() const;

  struct Impl;  ///< private

 private:
  friend class VisibilityGraph;
  std::shared_ptr<const Impl> impl_;
};

/// Shortest paths among the regions of a C-space. Their turning points are the nodes of the
/// reduced visibility graph (free convex region vertices, segments tangent at both ends); they
/// are found by an any-angle search over a constrained triangulation of the free space (in the
/// manner of Polyanya), whose visibility decisions are exact orientations. Where the mesh cannot
/// answer with certainty (a point beyond it, a face it could not classify, a path that fails
/// segment_is_safe where crossing boundaries made it round a vertex) the graph itself is searched,
/// its edges found lazily.
class VisibilityGraph {
 public:
  /// Collects the nodes and builds the mesh. \pre `cspace` outlives the graph.
  explicit VisibilityGraph(const CSpace& cspace);
  ~VisibilityGraph();
  VisibilityGraph(VisibilityGraph&&) noexcept;

  /// Number of nodes (free convex region vertices).
  std::size_t node_count() const;
  /// Node positions.
  const std::vector<Point>& nodes() const;

  /// Shortest safe paths from `source` to each of `targets` (Dijkstra, the paper's FindPaths);
  /// `std::nullopt` for a target it cannot reach. Stops once `max_targets` targets are settled.
  std::vector<std::optional<FoundPath>> shortest_paths(const Point& source,
                                                       const std::vector<Point>& targets,
                                                       std::size_t max_targets = SIZE_MAX) const;

  /// `targets` located for the shortest_paths calls below; valid while the graph lives.
  TargetSet prepare(std::vector<Point> targets) const;
  /// shortest_paths(source, targets.points(), max_targets), without locating the targets again.
  /// \pre `targets` came from this graph's prepare() (std::invalid_argument otherwise).
  std::vector<std::optional<FoundPath>> shortest_paths(const Point& source,
                                                       const TargetSet& targets,
                                                       std::size_t max_targets = SIZE_MAX) const;

  /// The same answer from the lazily searched reduced visibility graph alone: the fallback, and
  /// the oracle of the mesh search. Quadratic in the nodes per search.
  std::vector<std::optional<FoundPath>> shortest_paths_by_graph(
      const Point& source, const std::vector<Point>& targets,
      std::size_t max_targets = SIZE_MAX) const;
  /// True when the navigation mesh answers queries (false: only the graph does).
  bool has_mesh() const;
  /// How many shortest_paths calls so far the graph answered because the mesh could not.
  std::size_t graph_fallbacks() const;

  /// All edges between nodes (eager construction of the whole reduced graph, for benchmarks and
  /// tests); each pair of node indices once, i < j.
  std::vector<std::pair<int, int>> all_edges() const;

  struct Impl;  ///< private

 private:
  std::unique_ptr<Impl> impl_;
};

/// The naive shortest path: every region vertex is a node and every pair is tested (the oracle
/// for the reduced graph). Quadratic; for small scenes.
std::optional<Polyline> naive_shortest_path(const CSpace& cspace, const Point& from,
                                            const Point& to);

/// Options of the probabilistic roadmap path finder, at their documented defaults.
struct PrmOptions {
  std::uint64_t seed = 1;  ///< random seed
  int max_samples = 4000;  ///< samples before giving up
  double growth = 1.6;     ///< factor by which the sampling radius grows each round
  double initial_radius =
      0;  ///< first sampling radius (0: a tenth of the nearest target's distance)
};

/// The documented PRM defaults.
inline PrmOptions default_prm_options() {
  return PrmOptions{};
}

/// PRM search from `source` to the nearest reachable target through random samples thrown in a
/// disc around the source that grows until a chain of safe segments connects; reproducible for
/// a seed. Not shortest. Returns no path when `max_samples` are used up.
std::optional<FoundPath> prm_path(const CSpace& cspace, const Point& source,
                                  const std::vector<Point>& targets, const PrmOptions& options);

}  // namespace nanoplan::geometry
