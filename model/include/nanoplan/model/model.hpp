#pragma once
/// \file The scene and plan model of the contract (docs/FORMATS.md): plain values, no behaviour
/// beyond checking themselves. The bottom of the module stack: everything else builds on it.

#include <nanoplan/model/point.hpp>

#include <cstdint>
#include <optional>
#include <stdexcept>
#include <string>
#include <utility>
#include <vector>

namespace nanoplan {

/// Bad input (tier 1 of the error model): carries the file, the JSON path and the problem.
class InputError : public std::runtime_error {
 public:
  /// Builds the one-line message `file: path: problem`.
  InputError(std::string file, std::string path, std::string problem)
      : std::runtime_error(compose(file, path, problem)),
        file_(std::move(file)),
        path_(std::move(path)),
        problem_(std::move(problem)) {}
  /// The file that held the bad input (may be empty for in-memory input).
  const std::string& file() const { return file_; }
  /// The JSON path of the offending field, e.g. `obstacles[3].polygon[2]`.
  const std::string& path() const { return path_; }
  /// What is wrong, in plain words.
  const std::string& problem() const { return problem_; }

 private:
  static std::string compose(const std::string& f, const std::string& p, const std::string& m) {
    std::string s = f.empty() ? std::string("<input>") : f;
    if (!p.empty()) s += ": " + p;
    return s + ": " + m;
  }
  std::string file_, path_, problem_;
};

/// Which assignment strategy the planner uses.
enum class AssignmentMode { Paper, Geodesic };
/// How a push is costed in the assignment.
enum class CostKind { Length, SquaredLength, LengthPlusTurns };
/// Which path finder produces detours.
enum class PathFinderKind { Visibility, Prm };
/// Which solver assigns objects to destinations (the optimum is the same).
enum class SolverKind { Auto, Dense, Sparse };
/// What the planner does when destinations stay empty on a precedence cycle or a planner limit.
enum class FallbackKind { None, Squared, Chains };
/// How the pushes are ordered once the precedence graph is acyclic.
enum class OrderKind {
  Improved,    ///< the nearest-next order improved by local search (exact for a few pushes)
  NearestNext  ///< the paper's nearest-next topological order
};

/// Planner options; every member starts at its documented default (docs/FORMATS.md).
struct PlannerOptions {
  double max_arc_angle_deg = 22.5;  ///< in [0.1, 180]: angular span of each corner tangent segment
  AssignmentMode assignment = AssignmentMode::Paper;        ///< paper (direct first) or geodesic
  PathFinderKind path_finder = PathFinderKind::Visibility;  ///< visibility graph or PRM
  std::uint64_t seed = 1;                                   ///< seed for everything random
  int prm_max_samples = 4000;  ///< PRM: samples per destination before giving up, in [1, 1e7]
  double prm_growth = 1.6;     ///< PRM: factor the sampling neighbourhood grows by, in (1, 100]
  int repair_rounds = 8;       ///< bound on the never-moved-object repair loop, in [0, 1000]
  bool resolve_cycles = true;  ///< break precedence cycles (exchange, reroute, buffer)
  CostKind cost = CostKind::Length;  ///< length, squared length, or length plus turn penalties
  double turn_penalty = 0.0;         ///< added per detour turn when cost is LengthPlusTurns, >= 0
  SolverKind solver = SolverKind::Auto;   ///< dense, sparse (certified), or auto (by size)
  OrderKind order = OrderKind::Improved;  ///< improved or the paper's nearest-next
  int order_work = 2000;  ///< order improver's work budget per push, in [0, 1e6] (0: none)
  FallbackKind fallback =
      FallbackKind::Chains;  ///< replan a blocked plan, then complete it by chains
  double margin = 0;  ///< >= 0: detours keep this much more than the clearance where there is room
  bool lattice =
      true;  ///< plan a trap grid (objects and a full block of sites on one grid) by grid moves
  /// FindPaths' first search from a destination settles this many nearest objects, later ones
  /// only those the optimum could use; in [0, 1e9] (0: every object at once)
  int find_paths_nearest = 256;

  /// Throws std::invalid_argument naming the first field out of its range.
  void validate() const;
};

/// The documented defaults of every planner option (the same as a default-constructed struct).
inline PlannerOptions default_planner_options() {
  return PlannerOptions{};
}

/// An object type with its radius.
struct ObjectType {
  std::string name;   ///< unique name
  double radius = 1;  ///< radius of objects of this type
};

/// A movable object at its current centre.
struct Object {
  std::string id;                ///< unique among objects
  Point at;                      ///< current centre
  std::string type = "default";  ///< type name
};

/// A target centre.
struct Destination {
  std::string id;                ///< unique among destinations
  Point at;                      ///< target centre
  std::string type = "default";  ///< type name
  /// Fill order where objects are too few: higher levels first (lexicographic), then cost.
  long priority = 0;
};

/// An immovable obstacle: polygon normalised (repeats dropped, counter-clockwise) and clearance.
struct Obstacle {
  std::string id;              ///< unique among obstacles
  double clearance = 0;        ///< minimum safe distance
  std::vector<Point> polygon;  ///< 1 = point, 2 = segment, 3+ = simple polygon (CCW)
};

/// How the tip moves, for the execution-time estimate (the scene's `robot` fields beside
/// `start`; docs/FORMATS.md, Execution time). Without both speeds there is no time model.
struct TipModel {
  double tip_radius = 0;       ///< the tip sits object radius + tip_radius behind the centre
  double push_speed = 0;       ///< length per second while pushing (0: no time model)
  double travel_speed = 0;     ///< length per second while lifted (0: no time model)
  double land_s = 0;           ///< seconds to land the tip
  double lift_s = 0;           ///< seconds to lift it
  double reapproach_deg = 30;  ///< a corner turning more than this is re-approached, [0, 180]
  /// True when both speeds are given: plans report `execution_s` and order for time.
  bool timed() const { return push_speed > 0 && travel_speed > 0; }
};

/// The closed rectangle every path point must stay inside.
using Workspace = Box;

/// A whole scene (`nanoplan-scene/1`).
struct Scene {
  std::string units = "nm";            ///< informational length unit
  double object_radius = 1;            ///< radius of types without their own
  std::optional<double> interference;  ///< fixed interference distance, else contact distance
  double placement_tolerance =
      0;  ///< an object closer than this to a destination of its type is placed there
  std::vector<ObjectType> types;                       ///< declared types
  std::vector<Object> objects;                         ///< movable objects
  std::vector<Destination> destinations;               ///< target centres
  std::vector<Obstacle> obstacles;                     ///< immovable obstacles
  std::optional<Point> robot_start;                    ///< where the tip starts
  TipModel tip;                                        ///< the `robot` fields beside `start`
  std::optional<Workspace> workspace;                  ///< bounds of every path
  PlannerOptions options = default_planner_options();  ///< options from the scene's `options`
  std::string extra_json;  ///< the top-level `extra` object, verbatim, or empty
};

/// Radius of objects of `type` in `scene` (its declared radius, else `object_radius`).
double type_radius(const Scene& scene, const std::string& type);

/// The interference distance between a pushed object of type `a` and a resting one of type `b`.
double interference_distance(const Scene& scene, const std::string& a, const std::string& b);

/// The largest interference distance between any two types of the scene (declared or default).
double max_interference_distance(const Scene& scene);

/// Plan outcome.
enum class PlanStatus { Ok, Infeasible };
/// What a step does.
enum class StepKind { Direct, Detour, Buffer };
/// Why a destination is left unfilled (the contract's reason codes).
enum class Reason {
  Forbidden,     ///< the destination lies in forbidden space
  Disconnected,  ///< no usable object of its type can reach it
  TooFew,        ///< its type has too few usable objects
  Crowded,       ///< closer than the interference distance to another destination
  Cycle,         ///< its push is on a precedence cycle the planner could not break
  GaveUp,        ///< a planner limit was hit (path search, repair rounds)
  Occupied       ///< another object rests on it (of another type, or a second one)
};

/// The kind of a push along `path` to a destination: one segment is direct, more a detour.
inline StepKind push_kind(const Polyline& path) {
  return path.size() > 2 ? StepKind::Detour : StepKind::Direct;
}

/// One push: the pushed object's centre follows `path`.
struct Step {
  std::string object;                      ///< object id
  std::optional<std::string> destination;  ///< destination id, or none for a buffer move
  StepKind kind = StepKind::Direct;        ///< direct, detour or buffer
  std::vector<Point> path;                 ///< polyline of the pushed centre
};

/// The plan's costs.
struct Cost {
  double push = 0;    ///< sum of path lengths
  double travel = 0;  ///< sum of inactive tip moves
  double total = 0;   ///< push + travel
};

/// What the planner did and how long each stage took (`stats` of the plan; docs/FORMATS.md).
struct PlanStats {
  long objects = 0;            ///< objects in the scene
  long destinations = 0;       ///< destinations in the scene
  long obstacles = 0;          ///< obstacles in the scene
  long pushes = 0;             ///< steps of the plan
  long detours = 0;            ///< steps of kind detour
  long stuck = 0;              ///< objects whose centre is forbidden
  long precedence_arcs = 0;    ///< arcs of the final precedence graph
  long buffer_moves = 0;       ///< temporary moves added to break cycles
  long exchanges = 0;          ///< destination swaps kept to break cycles
  long initial_fvs = 0;        ///< feedback vertex set size of the first precedence graph
  long cspace_edges = 0;       ///< boundary edges of the C-space
  long visibility_nodes = 0;   ///< nodes of the visibility graph (0 when none was built)
  long safe_queries = 0;       ///< exact safe-segment queries of the assignment stages
  long assignment_solves = 0;  ///< (warm) assignment solves
  long repair_rounds = 0;      ///< rounds of the never-moved-object repair loop
  long reroutes = 0;           ///< pushes sent around resting objects (repair and cycles)
  long moved_in_place = 0;     ///< pushes of objects that started on a destination of their type
  long fallback_runs = 0;      ///< fallbacks run (squared, chains)
  long fallback_kept = 0;      ///< 1 when the plan is a fallback's (it filled more)
  long clearing_moves = 0;     ///< chains' moves of crowding objects to a free spot (buffer steps)
  long lattice_pushes = 0;     ///< pushes of the trap-grid stage (moves along the grid)
  double cspace_ms = 0;        ///< building the C-space
  double direct_graph_ms = 0;  ///< testing straight pushes
  double assignment_ms = 0;    ///< solving assignments
  double path_finding_ms = 0;  ///< FindPaths and the visibility graph
  double sequencing_ms = 0;    ///< precedence, cycle resolution and order
  double order_ms = 0;         ///< the order improver (within sequencing_ms)
  double planning_ms = 0;      ///< the whole plan_scene call
  std::optional<double> extra_push_length;   ///< push length cycle resolution added (ok plans)
  std::optional<double> travel_lower_bound;  ///< no order of the plan's pushes travels less
  std::optional<double> travel_gap;          ///< cost.travel / travel_lower_bound - 1 (bound > 0)
  std::optional<double> execution_s;         ///< execution-time estimate (scenes with a time model)
};

/// A whole plan (`nanoplan-plan/1`).
struct Plan {
  PlanStatus status = PlanStatus::Ok;                   ///< ok or infeasible
  std::string message;                                  ///< why, in plain words
  std::vector<std::string> unreachable;                 ///< destinations left unfilled
  std::vector<std::pair<std::string, Reason>> reasons;  ///< destination -> reason
  std::vector<std::string> stuck;                       ///< objects whose centre is forbidden
  std::vector<Step> steps;                              ///< in execution order
  Cost cost;                                            ///< costs
  PlanStats stats;                                      ///< counts and per-stage milliseconds
};

/// Where the tip lands to push along `path` (`behind` before its first non-zero segment) and
/// where it lifts at the end (`behind` after its last); the path's own ends if it has no length.
std::pair<Point, Point> tip_landing_and_lift(const Polyline& path, double behind);

/// The execution-time estimate of a plan's steps (docs/FORMATS.md, Execution time).
struct ExecutionTime {
  double push_s = 0;      ///< pushing, at push_speed
  double travel_s = 0;    ///< lifted moves between pushes and around re-approached corners
  double landings_s = 0;  ///< landing and lifting, once per push and per re-approached corner
  long reapproaches = 0;  ///< corners re-approached
  double total_s = 0;     ///< the sum
};

/// What the tip does in one move of its trajectory.
enum class TipMoveKind {
  Travel,  ///< lifted, straight, at travel_speed
  Land,    ///< lands where it is (land_s)
  Push,    ///< pushes along one segment of a path, at push_speed
  Turn,    ///< swings behind the particle for the next segment at a corner it need not lift at
  Lift     ///< lifts where it is (lift_s)
};

/// One straight move of the tip (docs/FORMATS.md, Tip moves).
struct TipMove {
  TipMoveKind kind = TipMoveKind::Travel;  ///< what it does
  int step = 0;                            ///< index of the plan step it belongs to
  Point from, to;                          ///< where the tip is before and after
  double seconds = 0;                      ///< how long it takes under the tip model
};

/// The tip's trajectory for `steps`: for each step a travel to its landing point (from the
/// previous lift, or robot.start), a landing, pushes along each segment with turns or
/// re-approaches (lift, travel, land) at its corners, and a lift; the time model of
/// docs/FORMATS.md. \pre scene.tip.timed(); every step's object is in the scene (both checked:
/// std::invalid_argument).
std::vector<TipMove> tip_moves(const Scene& scene, const std::vector<Step>& steps);

/// The execution time of `steps` under the scene's tip model: the sums of tip_moves by kind.
/// \pre as tip_moves.
ExecutionTime execution_time(const Scene& scene, const std::vector<Step>& steps);

/// The scene after the first `count` steps: every object moved where they leave it.
/// \pre count <= steps.size(); every step's object is in the scene (std::invalid_argument).
Scene scene_after(const Scene& scene, const std::vector<Step>& steps, std::size_t count);

/// The plan's travel and push costs from its steps and the scene's robot start, in doubles
/// (the planner's own bookkeeping; the verifier recomputes them with certified bounds).
Cost compute_cost(const Scene& scene, const std::vector<Step>& steps);

}  // namespace nanoplan
