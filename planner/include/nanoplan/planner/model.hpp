#pragma once
/// \file The scene and plan model of the contract (FORMATS.md): plain values, no behaviour.

#include <nanoplan/geometry/types.hpp>

#include <cstdint>
#include <optional>
#include <stdexcept>
#include <string>
#include <utility>
#include <vector>

namespace nanoplan {

using geometry::Point;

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

/// Planner options; get defaults from default_planner_options().
struct PlannerOptions {
  double max_arc_angle_deg;    ///< in (0, 180]: angular span of each tangent segment at corners
  AssignmentMode assignment;   ///< paper (direct first) or geodesic
  PathFinderKind path_finder;  ///< visibility graph or PRM
  std::uint64_t seed;          ///< seed for everything random
  int prm_max_samples;         ///< PRM: samples per destination before giving up
  double prm_growth;           ///< PRM: factor by which the sampling neighbourhood grows
  int repair_rounds;           ///< bound on the never-moved-object repair loop
  bool resolve_cycles;         ///< break precedence cycles (exchange, reroute, buffer)
  CostKind cost;               ///< length, squared length, or length plus a penalty per turn
  double turn_penalty;         ///< added per turn of a detour when cost is LengthPlusTurns
};

/// The documented defaults of every planner option.
inline PlannerOptions default_planner_options() {
  return PlannerOptions{22.5,
                        AssignmentMode::Paper,
                        PathFinderKind::Visibility,
                        1,
                        4000,
                        1.6,
                        8,
                        true,
                        CostKind::Length,
                        0.0};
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
};

/// An immovable obstacle: polygon normalised (repeats dropped, counter-clockwise) and clearance.
struct Obstacle {
  std::string id;              ///< unique among obstacles
  double clearance = 0;        ///< minimum safe distance
  std::vector<Point> polygon;  ///< 1 = point, 2 = segment, 3+ = simple polygon (CCW)
};

/// The closed rectangle every path point must stay inside.
struct Workspace {
  Point min;  ///< lower-left corner
  Point max;  ///< upper-right corner
};

/// A whole scene (`nanoplan-scene/1`).
struct Scene {
  std::string units = "nm";               ///< informational length unit
  double object_radius = 1;               ///< radius of types without their own
  std::optional<double> interference;     ///< fixed interference distance, else contact distance
  std::vector<ObjectType> types;          ///< declared types
  std::vector<Object> objects;            ///< movable objects
  std::vector<Destination> destinations;  ///< target centres
  std::vector<Obstacle> obstacles;        ///< immovable obstacles
  std::optional<Point> robot_start;       ///< where the tip starts
  std::optional<Workspace> workspace;     ///< bounds of every path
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

/// A whole plan (`nanoplan-plan/1`).
struct Plan {
  PlanStatus status = PlanStatus::Ok;                        ///< ok or infeasible
  std::string message;                                       ///< why, in plain words
  std::vector<std::string> unreachable;                      ///< destinations left unfilled
  std::vector<std::pair<std::string, std::string>> reasons;  ///< destination -> reason code
  std::vector<std::string> stuck;                            ///< objects whose centre is forbidden
  std::vector<Step> steps;                                   ///< in execution order
  Cost cost;                                                 ///< costs
  std::vector<std::pair<std::string, double>> stats;         ///< counts and per-stage milliseconds
};

/// Name of a step kind as written in JSON.
const char* to_string(StepKind kind);
/// Name of a plan status as written in JSON.
const char* to_string(PlanStatus status);

/// The plan's travel and push costs recomputed from its steps and the scene's robot start.
Cost compute_cost(const Scene& scene, const std::vector<Step>& steps);

}  // namespace nanoplan
