#include "context.hpp"

namespace nanoplan::pipeline {
namespace {

geometry::CSpace build_cspace(const Scene& scene, const PlannerOptions& options, double& ms) {
  const auto t = Clock::now();
  geometry::CSpace cs(obstacle_shapes(scene), cspace_options(scene, options));
  ms = ms_since(t);
  return cs;
}

}  // namespace

double ms_since(Clock::time_point t) {
  return std::chrono::duration<double, std::milli>(Clock::now() - t).count();
}

Context::Context(const Scene& scene, const PlannerOptions& options, Progress& progress)
    : scene_(scene),
      options_(options),
      progress_(progress),
      cspace_(build_cspace(scene, options, counters_.cspace_ms)) {}

const geometry::VisibilityGraph& Context::graph() {
  if (!graph_) {
    const auto t = Clock::now();
    graph_.emplace(cspace_);
    counters_.graph_ms += ms_since(t);
  }
  return *graph_;
}

bool Context::safe(const Point& a, const Point& b) {
  ++counters_.safe_queries;
  return cspace_.segment_is_safe(a, b);
}

double Context::cost_of(const Polyline& path) const {
  return cost_of_length(path_length(path), path.size() > 2 ? path.size() - 2 : 0);
}

double Context::straight_cost(const Point& from, const Point& to) const {
  return cost_of_length(distance(from, to), 0);
}

double Context::cost_of_length(double len, size_t turns) const {
  switch (options_.cost) {
    case CostKind::SquaredLength:
      return len * len;
    case CostKind::LengthPlusTurns:
      return len + options_.turn_penalty * static_cast<double>(turns);
    case CostKind::Length:
      break;
  }
  return len;
}

double Context::interference(int pushed, int resting) const {
  return interference_distance(scene_, scene_.objects[pushed].type, scene_.objects[resting].type);
}

double Context::interference(const std::string& a, const std::string& b) const {
  return interference_distance(scene_, a, b);
}

std::optional<Polyline> Context::find_path(const Point& from, const Point& to) {
  if (safe(from, to)) return Polyline{from, to};
  auto found = graph().shortest_paths(to, {from}, 1);
  if (!found[0]) return std::nullopt;
  return found[0]->path;
}

std::optional<Polyline> Context::find_path_avoiding(
    const Point& from, const Point& to, const std::vector<std::pair<Point, double>>& avoid) {
  std::vector<geometry::ObstacleShape> discs;
  for (const auto& [at, radius] : avoid) discs.push_back({{at}, radius});
  geometry::CSpace around = cspace_.with_extra_obstacles(discs);
  if (around.segment_is_safe(from, to)) return Polyline{from, to};
  auto found = geometry::VisibilityGraph(around).shortest_paths(to, {from}, 1);
  if (!found[0]) return std::nullopt;
  return found[0]->path;
}

}  // namespace nanoplan::pipeline
