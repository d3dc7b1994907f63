#include "context.hpp"

#include <algorithm>
#include <cmath>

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
      cspace_(build_cspace(scene, options, counters_.cspace_ms)) {
  // Nearly every scene with obstacles searches detours (the uncovered, cycle exchanges), and
  // the assignment before them keeps the second core idle most of the time (reference scene:
  // the graph's 9 ms off the plan). With few objects, or fewer objects than obstacles, the plan
  // may be shorter than the build, and where it needs no detour the wait at the end would be
  // the only effect.
  constexpr std::size_t kGraphAheadFrom = 256;
  if (!cspace_.regions().empty() &&
      scene.objects.size() >= std::max(kGraphAheadFrom, scene.obstacles.size()))
    graph_ahead_ =
        std::async(std::launch::async, [this] { return geometry::VisibilityGraph(cspace_); });
}

Context::~Context() {
  if (graph_ahead_.valid()) try {
      graph_ahead_.get();
    } catch (...) {  // nothing asked for the graph: its failure changes nothing
    }
}

const geometry::VisibilityGraph& Context::graph() {
  if (!graph_) {
    const auto t = Clock::now();
    if (graph_ahead_.valid())
      graph_.emplace(graph_ahead_.get());
    else
      graph_.emplace(cspace_);
    counters_.graph_ms += ms_since(t);
  }
  return *graph_;
}

const geometry::VisibilityGraph* Context::margin_graph() {
  if (!(options_.margin > 0)) return nullptr;
  if (!margin_graph_) {
    auto t = Clock::now();
    geometry::CSpaceOptions co = cspace_options(scene_, options_);
    co.margin = options_.margin;
    margin_cspace_.emplace(obstacle_shapes(scene_), co);
    counters_.cspace_ms += ms_since(t);
    t = Clock::now();
    margin_graph_.emplace(*margin_cspace_);
    counters_.graph_ms += ms_since(t);
  }
  return &*margin_graph_;
}

std::optional<geometry::FoundPath> Context::with_margin(std::optional<geometry::FoundPath> band,
                                                        std::optional<geometry::FoundPath> plain,
                                                        double margin) {
  if (!band || !plain) return band ? band : plain;
  // A path m farther out along the same route is longer by m per radian it turns, and by a few
  // m where it leaves and rejoins the ends; a longer one took another route (around the far side
  // of a wall whose gap only the clearance fits through).
  double turning = 0;
  const Polyline& p = plain->path;
  for (size_t k = 1; k + 1 < p.size(); ++k) {
    const double a = std::atan2(p[k].y - p[k - 1].y, p[k].x - p[k - 1].x);
    const double b = std::atan2(p[k + 1].y - p[k].y, p[k + 1].x - p[k].x);
    turning += std::fabs(std::remainder(b - a, 2 * kPi));
  }
  return band->length <= plain->length + margin * (turning + 4) ? band : plain;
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
  if (const auto* band = margin_graph())
    found[0] = with_margin(band->shortest_paths(to, {from}, 1)[0], found[0], options_.margin);
  if (!found[0]) return std::nullopt;
  return found[0]->path;
}

}  // namespace nanoplan::pipeline
