#pragma once
// Private to the planner: what every stage of the pipeline reads (the scene, the options, the
// C-space) and the counters and clocks they add to for the plan's stats.

#include "detour_store.hpp"

#include <nanoplan/geometry/paths.hpp>
#include <nanoplan/planner/planner.hpp>

#include <chrono>
#include <cstdint>
#include <functional>
#include <future>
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

/// Progress lines for the caller: every stage as it starts and ends, and counts within long
/// stages at most four times a second.
class Progress {
 public:
  explicit Progress(const ProgressFn& fn) : fn_(fn) {}
  /// A stage starts (always reported).
  void start(const char* stage) {
    stage_ = stage, began_ = Clock::now();
    say(std::string(stage) + ": started");
  }
  /// The stage ends (always reported), with what it did.
  void end(const std::string& summary) {
    say(stage_ + ": done in " + std::to_string(static_cast<long>(ms_since(began_))) + " ms" +
        (summary.empty() ? "" : ", " + summary));
  }
  /// Counts within the current stage, dropped when the last line is under 0.25 s old.
  void tick(const std::string& counts) {
    if (!fn_ || Clock::now() - last_ < std::chrono::milliseconds(250)) return;
    say(stage_ + ": " + counts);
  }
  /// A line of its own between stages.
  void note(const std::string& line) { say(line); }
  /// True when somebody listens.
  bool wanted() const { return bool(fn_); }

 private:
  void say(const std::string& line) {
    if (!fn_) return;
    fn_(line);
    last_ = Clock::now();
  }
  ProgressFn fn_;
  std::string stage_;
  Clock::time_point began_{}, last_{};
};

/// The counters and stage clocks that end up in the plan's stats.
struct Counters {
  long safe_queries = 0, assignment_solves = 0, reroutes = 0, path_searches = 0;
  long answers_read = 0;  // FindPaths rows answered from an earlier plan instead of searched
  double cspace_ms = 0, graph_ms = 0, assign_ms = 0, direct_ms = 0, paths_ms = 0;
};

/// One FindPaths answer, two bytes an object: of_object[c] is 0 where the search did not reach
/// object c, else 1 + the place of its path's handle in `handles` (-1: the straight segment).
/// A destination's paths share few handles; a row with more than 65,535 is not kept.
struct RowAnswer {
  std::vector<int> handles;
  std::vector<std::uint16_t> of_object;
  std::vector<int> unsearched;  ///< objects the search stopped short of (see search_further)
};

/// One object type's FindPaths answers, kept past the plan that searched them: a later plan of
/// the scene (the squared fallback, a plan afresh without kept pushes) over the same objects
/// reads them instead of searching again, since which objects a destination reaches, and
/// along which shortest paths, does not depend on the cost.
struct KeptSearches {
  std::string type;
  std::vector<int> objs;  ///< the problem's objects (scene indices), which the answers index
  std::vector<std::pair<int, RowAnswer>> rows;  ///< (destination scene index, its answer)
  DetourStore detours;                          ///< the paths behind the handles
};

/// The scene with its C-space, built once; the visibility graph is built ahead on a second
/// thread, or on first use.
class Context {
 public:
  /// Builds the C-space of the scene's obstacles (timed as cspace_ms), then starts building the
  /// visibility graph on a second thread when the scene has enough objects for the planning
  /// to outlast it: 256, and no fewer than obstacles (the C-space's queries are const and may
  /// run on several threads).
  Context(const Scene& scene, const PlannerOptions& options, Progress& progress);
  /// Waits for the graph built ahead, if any (its exception, if any, is dropped: nobody asked).
  ~Context();
  Context(const Context&) = delete;
  Context& operator=(const Context&) = delete;

  const Scene& scene() const { return scene_; }
  const PlannerOptions& options() const { return options_; }
  /// Plans from here on minimise `cost` per push (the fallback's second plan).
  void set_cost(CostKind cost) { options_.cost = cost; }
  const geometry::CSpace& cspace() const { return cspace_; }
  /// The reduced visibility graph of the C-space (on the first call built or waited for, and
  /// what the calling thread spent timed).
  const geometry::VisibilityGraph& graph();
  /// With the margin option, the visibility graph of the C-space whose regions reach the margin
  /// beyond each clearance (built, and timed, on the first call); null without a margin.
  /// Detours are searched there and in graph(); with_margin() picks one.
  const geometry::VisibilityGraph* margin_graph();
  /// The detour the margin option takes for one pair: the margin C-space's path where it follows
  /// the plain path's route farther out (no longer than the plain path plus the margin times its
  /// turning in radians plus four margins), else the plain one.
  static std::optional<geometry::FoundPath> with_margin(std::optional<geometry::FoundPath> band,
                                                        std::optional<geometry::FoundPath> plain,
                                                        double margin);
  /// Nodes of the visibility graph, 0 while graph() was never called (built ahead or not).
  std::size_t graph_nodes() const { return graph_ ? graph_->node_count() : 0; }
  Counters& counters() { return counters_; }
  const Counters& counters() const { return counters_; }

  /// Progress reports.
  Progress& progress() const { return progress_; }
  /// The exact safe-segment query, counted.
  bool safe(const Point& a, const Point& b);
  /// The pluggable push cost. Its value on the straight segment is a lower bound of its value
  /// on every safe path between the same points, which keeps the lazy edge tests exact.
  double cost_of(const Polyline& path) const;
  /// cost_of(Polyline{from, to}), without building the polyline.
  double straight_cost(const Point& from, const Point& to) const;
  /// Interference distance between a pushed object and a resting one (scene indices).
  double interference(int pushed, int resting) const;
  /// Interference distance between a pushed object of type `a` and a resting one of type `b`.
  double interference(const std::string& a, const std::string& b) const;
  /// A safe path from `from` to `to`: straight when that is safe, else the shortest detour.
  std::optional<Polyline> find_path(const Point& from, const Point& to);
  /// FindPaths answers of earlier plans of this scene, one entry per object type.
  std::vector<KeptSearches>& kept_searches() { return kept_searches_; }

 private:
  double cost_of_length(double len, size_t turns) const;

  const Scene& scene_;
  PlannerOptions options_;
  Progress& progress_;
  Counters counters_;
  geometry::CSpace cspace_;
  std::optional<geometry::VisibilityGraph> graph_;
  std::future<geometry::VisibilityGraph> graph_ahead_;  // valid until graph() takes it
  std::optional<geometry::CSpace> margin_cspace_;
  std::optional<geometry::VisibilityGraph> margin_graph_;
  std::vector<KeptSearches> kept_searches_;
};

}  // namespace nanoplan::pipeline
