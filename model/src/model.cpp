#include <nanoplan/model/measure.hpp>
#include <nanoplan/model/model.hpp>

#include <algorithm>
#include <cmath>
#include <map>
#include <optional>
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

Point behind_along(const Point& at, const Point& a, const Point& b, double behind) {
  const double len = distance(a, b);
  if (!(len > 0)) return at;
  return Point{at.x - behind * (b.x - a.x) / len, at.y - behind * (b.y - a.y) / len};
}

// The turn at b between a -> b and b -> c, in degrees.
double turn_deg(const Point& a, const Point& b, const Point& c) {
  const double ux = b.x - a.x, uy = b.y - a.y, vx = c.x - b.x, vy = c.y - b.y;
  return std::atan2(std::fabs(ux * vy - uy * vx), ux * vx + uy * vy) * 180 / kPi;
}

// The moves of one step: land, then per segment a push, with a turn or a re-approach (lift,
// travel, land) at each corner, then lift. The tip sits `behind` the centre, against the
// segment being pushed.
void push_moves(const Polyline& path, int step, double behind, const TipModel& m,
                std::vector<TipMove>& out) {
  std::vector<Point> q;
  for (const Point& p : path)
    if (q.empty() || p != q.back()) q.push_back(p);
  const Point land = q.size() > 1 ? behind_along(q[0], q[0], q[1], behind) : q[0];
  out.push_back({TipMoveKind::Land, step, land, land, m.land_s});
  for (size_t i = 1; i < q.size(); ++i) {
    const Point from = behind_along(q[i - 1], q[i - 1], q[i], behind);
    const Point to = behind_along(q[i], q[i - 1], q[i], behind);
    out.push_back({TipMoveKind::Push, step, from, to, distance(q[i - 1], q[i]) / m.push_speed});
    if (i + 1 == q.size()) break;
    const Point next = behind_along(q[i], q[i], q[i + 1], behind);
    if (turn_deg(q[i - 1], q[i], q[i + 1]) <= m.reapproach_deg) {
      out.push_back({TipMoveKind::Turn, step, to, next, 0});
      continue;
    }
    out.push_back({TipMoveKind::Lift, step, to, to, m.lift_s});
    out.push_back({TipMoveKind::Travel, step, to, next, distance(to, next) / m.travel_speed});
    out.push_back({TipMoveKind::Land, step, next, next, m.land_s});
  }
  const Point lift = out.back().to;
  out.push_back({TipMoveKind::Lift, step, lift, lift, m.lift_s});
}

}  // namespace

std::vector<TipMove> tip_moves(const Scene& scene, const std::vector<Step>& steps) {
  const TipModel& m = scene.tip;
  if (!m.timed()) throw std::invalid_argument("tip moves: the scene has no time model");
  std::map<std::string, double> radius;
  for (const auto& o : scene.objects) radius[o.id] = type_radius(scene, o.type);
  std::vector<TipMove> out;
  std::optional<Point> tip = scene.robot_start;
  for (size_t k = 0; k < steps.size(); ++k) {
    const Step& s = steps[k];
    if (s.path.empty()) continue;
    const auto r = radius.find(s.object);
    if (r == radius.end())
      throw std::invalid_argument("tip moves: a step of unknown object \"" + s.object + "\"");
    const double behind = r->second + m.tip_radius;
    const Point land = tip_landing_and_lift(s.path, behind).first;
    if (tip)
      out.push_back(
          {TipMoveKind::Travel, int(k), *tip, land, distance(*tip, land) / m.travel_speed});
    push_moves(s.path, static_cast<int>(k), behind, m, out);
    tip = out.back().to;
  }
  return out;
}

ExecutionTime execution_time(const Scene& scene, const std::vector<Step>& steps) {
  ExecutionTime t;
  int step = -1;
  for (const TipMove& mv : tip_moves(scene, steps)) {
    switch (mv.kind) {
      case TipMoveKind::Push:
      case TipMoveKind::Turn:
        t.push_s += mv.seconds;
        break;
      case TipMoveKind::Travel:
        t.travel_s += mv.seconds;
        break;
      case TipMoveKind::Land:
        t.reapproaches += mv.step == step;  // a second landing in a step re-approaches a corner
        step = mv.step;
        t.landings_s += mv.seconds;
        break;
      case TipMoveKind::Lift:
        t.landings_s += mv.seconds;
        break;
    }
  }
  t.total_s = t.push_s + t.travel_s + t.landings_s;
  return t;
}

Scene scene_after(const Scene& scene, const std::vector<Step>& steps, std::size_t count) {
  if (count > steps.size())
    throw std::invalid_argument("scene_after: " + std::to_string(count) + " steps of " +
                                std::to_string(steps.size()));
  std::map<std::string, size_t> index;
  for (size_t i = 0; i < scene.objects.size(); ++i) index[scene.objects[i].id] = i;
  Scene after = scene;
  for (size_t k = 0; k < count; ++k) {
    const auto it = index.find(steps[k].object);
    if (it == index.end() || steps[k].path.empty())
      throw std::invalid_argument("scene_after: step " + std::to_string(k) +
                                  " moves no object of the scene");
    after.objects[it->second].at = steps[k].path.back();
  }
  return after;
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
