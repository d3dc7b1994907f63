#include <nanoplan/model/measure.hpp>
#include <nanoplan/model/model.hpp>

#include <algorithm>
#include <cmath>
#include <map>
#include <stdexcept>

namespace nanoplan {

double type_radius(const Scene& scene, const std::string& type) {
  for (const auto& t : scene.types)
    if (t.name == type) return t.radius;
  return scene.object_radius;
}

double interference_distance(const Scene& scene, const std::string& a, const std::string& b) {
  if (scene.interference) return *scene.interference;
  return type_radius(scene, a) + type_radius(scene, b);
}

double max_interference_distance(const Scene& scene) {
  std::vector<std::string> names{"default"};
  for (const auto& t : scene.types) names.push_back(t.name);
  double m = 0;
  for (const auto& a : names)
    for (const auto& b : names) m = std::max(m, interference_distance(scene, a, b));
  return m;
}

std::pair<Point, Point> tip_landing_and_lift(const Polyline& path, double behind) {
  if (path.empty()) return {};
  auto back_from = [&](const Point& at, const Point& toward_a, const Point& toward_b) {
    const double len = distance(toward_a, toward_b);
    if (!(len > 0)) return at;
    return Point{at.x - behind * (toward_b.x - toward_a.x) / len,
                 at.y - behind * (toward_b.y - toward_a.y) / len};
  };
  Point land = path.front(), lift = path.back();
  for (size_t i = 1; i < path.size(); ++i)
    if (path[i] != path[i - 1]) {
      land = back_from(path.front(), path[i - 1], path[i]);
      break;
    }
  for (size_t i = path.size(); i-- > 1;)
    if (path[i] != path[i - 1]) {
      lift = back_from(path.back(), path[i - 1], path[i]);
      break;
    }
  return {land, lift};
}

namespace {

// The corners of `path` turning more than `limit_deg`: at each the tip lifts, moves from behind
// the incoming direction to behind the outgoing one (a chord of the circle of radius `behind`)
// and lands again.
void add_reapproaches(const Polyline& path, double behind, const TipModel& m, ExecutionTime& t) {
  std::vector<Point> distinct;
  for (const Point& q : path)
    if (distinct.empty() || q != distinct.back()) distinct.push_back(q);
  for (size_t i = 1; i + 1 < distinct.size(); ++i) {
    const Point &a = distinct[i - 1], &b = distinct[i], &c = distinct[i + 1];
    const double ux = b.x - a.x, uy = b.y - a.y, vx = c.x - b.x, vy = c.y - b.y;
    const double turn = std::atan2(std::fabs(ux * vy - uy * vx), ux * vx + uy * vy);
    if (turn * 180 / kPi <= m.reapproach_deg) continue;
    ++t.reapproaches;
    t.travel_s += 2 * behind * std::sin(turn / 2) / m.travel_speed;
    t.landings_s += m.lift_s + m.land_s;
  }
}

}  // namespace

ExecutionTime execution_time(const Scene& scene, const std::vector<Step>& steps) {
  const TipModel& m = scene.tip;
  if (!m.timed()) throw std::invalid_argument("execution_time: the scene has no time model");
  std::map<std::string, double> radius;
  for (const auto& o : scene.objects) radius[o.id] = type_radius(scene, o.type);
  ExecutionTime t;
  std::optional<Point> tip = scene.robot_start;
  for (const Step& s : steps) {
    if (s.path.empty()) continue;
    const auto r = radius.find(s.object);
    if (r == radius.end())
      throw std::invalid_argument("execution_time: a step of unknown object \"" + s.object + "\"");
    const double behind = r->second + m.tip_radius;
    const auto [land, lift] = tip_landing_and_lift(s.path, behind);
    if (tip) t.travel_s += distance(*tip, land) / m.travel_speed;
    t.push_s += path_length(s.path) / m.push_speed;
    t.landings_s += m.land_s + m.lift_s;
    add_reapproaches(s.path, behind, m, t);
    tip = lift;
  }
  t.total_s = t.push_s + t.travel_s + t.landings_s;
  return t;
}

Cost compute_cost(const Scene& scene, const std::vector<Step>& steps) {
  Cost c;
  std::optional<Point> tip = scene.robot_start;
  for (const auto& s : steps) {
    if (s.path.empty()) continue;
    if (tip) c.travel += distance(*tip, s.path.front());
    for (size_t i = 1; i < s.path.size(); ++i) c.push += distance(s.path[i - 1], s.path[i]);
    tip = s.path.back();
  }
  c.total = c.push + c.travel;
  return c;
}

}  // namespace nanoplan
