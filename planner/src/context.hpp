#pragma once
// Private to the planner: what every stage of the pipeline reads (the scene, the options, the
// C-space) and the counters and clocks they add to for the plan's stats.

#include <nanoplan/geometry/paths.hpp>
#include <nanoplan/planner/planner.hpp>

#include <chrono>
#include <optional>
#include <string>
#include <vector>

namespace nanoplan::pipeline {

using Clock = std::chrono::steady_clock;

/// Milliseconds since `t`.
double ms_since(Clock::time_point t);

/// One push between stages: scene indices (`destination` -1 marks a buffer move) and the pushed
/// centre's path; the report turns pushes into the model's Steps (ids).
struct Push {
  int object = -1;
  int destination = -1;
  Polyline path;
};

/// The counters and stage clocks that end up in the plan's stats.
struct Counters {
  long safe_queries = 0, assignment_solves = 0, reroutes = 0;
  double cspace_ms = 0, graph_ms = 0, assign_ms = 0, direct_ms = 0, paths_ms = 0;
};

/// The scene with its C-space, built once; the visibility graph is built on first use.
class Context {
 public:
  /// Builds the C-space of the scene's obstacles (timed as cspace_ms).
  Context(const Scene& scene, const PlannerOptions& options, const ProgressFn& progress);

  const Scene& scene() const { return scene_; }
  const PlannerOptions& options() const { return options_; }
  const geometry::CSpace& cspace() const { return cspace_; }
  /// The reduced visibility graph of the C-space (built, and timed, on the first call).
  const geometry::VisibilityGraph& graph();
  /// Nodes of the visibility graph, 0 while graph() was never called.
  std::size_t graph_nodes() const { return graph_ ? graph_->node_count() : 0; }
  Counters& counters() { return counters_; }
  const Counters& counters() const { return counters_; }

  /// One progress line, when the caller asked for them.
  void say(const std::string& line) const;
  /// The exact safe-segment query, counted.
  bool safe(const Point& a, const Point& b);
  /// The pluggable push cost. Its value on the straight segment is a lower bound of its value
  /// on every safe path between the same points, which keeps the lazy edge tests exact.
  double cost_of(const Polyline& path) const;
  /// Interference distance between a pushed object and a resting one (scene indices).
  double interference(int pushed, int resting) const;
  /// Interference distance between a pushed object of type `a` and a resting one of type `b`.
  double interference(const std::string& a, const std::string& b) const;
  /// A safe path from `from` to `to`: straight when that is safe, else the shortest detour.
  std::optional<Polyline> find_path(const Point& from, const Point& to);
  /// A safe path that keeps each avoided point farther than its radius (discs for this path).
  std::optional<Polyline> find_path_avoiding(const Point& from, const Point& to,
                                             const std::vector<std::pair<Point, double>>& avoid);

 private:
  const Scene& scene_;
  const PlannerOptions& options_;
  ProgressFn progress_;
  Counters counters_;
  geometry::CSpace cspace_;
  std::optional<geometry::VisibilityGraph> graph_;
};

}  // namespace nanoplan::pipeline
