// Degenerate scenes. A base polygon (rectangle, star or comb) at a random scale and translation,
// then degenerations applied one by one, each kept only when the polygon stays simple (so the
// reader accepts the scene); objects and destinations on the degenerate features.
#include <nanoplan/model/measure.hpp>
#include <nanoplan/model/polygon.hpp>
#include <nanoplan/scenes/degenerate.hpp>

#include "rng.hpp"

#include <algorithm>
#include <cmath>

namespace nanoplan {
namespace {

constexpr double kLimit = 1e15;  // the contract's largest magnitude

class Maker {
 public:
  Maker(std::uint64_t seed, const std::vector<Degeneracy>& classes)
      : rng_(seed * 0x9E3779B97F4A7C15ull + 7), classes_(classes) {
    const bool extreme = has(Degeneracy::ExtremeScale);
    scale_ = extreme ? std::pow(10.0, rng_.uniform(-9, 12)) : 10 * (1 + rng_.below(10));
    const double reach = extreme ? std::min(kLimit / 4, scale_ * std::pow(10.0, rng_.below(7))) : 0;
    origin_ =
        Point{std::round(rng_.uniform(-reach, reach)), std::round(rng_.uniform(-reach, reach))};
  }

  Scene make() {
    Scene s;
    s.object_radius = scale_ * (has(Degeneracy::ExtremeScale) && rng_.below(3) == 0 ? 1e-6 : 0.02);
    const int obstacles = 1 + rng_.below(3);
    for (int i = 0; i < obstacles; ++i) add_polygon_obstacle(s);
    if (has(Degeneracy::Touching)) add_touching(s);
    if (has(Degeneracy::PointsSegments)) add_points_and_segments(s);
    add_objects_and_destinations(s);
    if (has(Degeneracy::ExtremeOptions)) extreme_options(s);
    return s;
  }

 private:
  bool has(Degeneracy d) const {
    return std::find(classes_.begin(), classes_.end(), d) != classes_.end();
  }
  Point at(double x, double y) const { return {origin_.x + x * scale_, origin_.y + y * scale_}; }

  double clearance() {
    const int pick = rng_.below(has(Degeneracy::ExtremeScale) ? 6 : 4);
    switch (pick) {
      case 0:
        return 0.05 * scale_;
      case 1:
        return 0.2 * scale_;
      case 2:
        return 0;  // clearance 0: the polygon itself
      case 3:
        return 0.01 * scale_;
      case 4:
        return 1e-310;  // subnormal
      default:
        return scale_ * 1e-12;
    }
  }

  std::vector<Point> base_polygon(double cx, double cy) {
    switch (rng_.below(3)) {
      case 0: {  // rectangle
        const double w = 1 + rng_.below(4), h = 1 + rng_.below(4);
        return {at(cx, cy), at(cx + w, cy), at(cx + w, cy + h), at(cx, cy + h)};
      }
      case 1: {  // star
        std::vector<Point> p;
        const int n = 5 + rng_.below(5);
        for (int i = 0; i < 2 * n; ++i) {
          const double ang = kPi * i / n, r = i % 2 ? 0.6 : 1.5;
          p.push_back(at(cx + r * std::cos(ang), cy + r * std::sin(ang)));
        }
        return p;
      }
      default: {  // comb: teeth up from a bar
        std::vector<Point> p{at(cx, cy), at(cx + 5, cy)};
        for (int t = 4; t >= 0; --t) {
          p.push_back(at(cx + t + 1, cy + 3));
          p.push_back(at(cx + t + 0.5, cy + 3));
          p.push_back(at(cx + t + 0.5, cy + 1));
          if (t > 0) p.push_back(at(cx + t, cy + 1));
        }
        p.push_back(at(cx, cy + 3));
        return p;
      }
    }
  }

  // One degeneration of edge i of `p` (or vertex i), or nothing when it does not apply.
  void degenerate(std::vector<Point>& p, Degeneracy d) {
    const size_t n = p.size(), i = static_cast<size_t>(rng_.below(static_cast<int>(n)));
    const Point a = p[i], b = p[(i + 1) % n];
    const Point m{(a.x + b.x) / 2, (a.y + b.y) / 2};
    const double len = std::hypot(b.x - a.x, b.y - a.y);
    const Point normal{(b.y - a.y) / len, -(b.x - a.x) / len};  // outward for CCW rings
    auto insert = [&](std::vector<Point> pts) {
      p.insert(p.begin() + i + 1, pts.begin(), pts.end());
    };
    switch (d) {
      case Degeneracy::NearCollinear: {
        const double rel = std::pow(10.0, -rng_.uniform(6, 16)) * (rng_.below(2) ? 1 : -1);
        insert({{m.x + rel * len * normal.x, m.y + rel * len * normal.y}});
        break;
      }
      case Degeneracy::Midpoint: {
        Point q = m;
        for (int k = rng_.below(3); k > 0; --k)
          q.x = std::nextafter(q.x, rng_.below(2) ? kLimit : -kLimit);
        insert({q});
        break;
      }
      case Degeneracy::CollinearRun: {
        std::vector<Point> run;
        const int k = 2 + rng_.below(4);
        for (int j = 1; j <= k; ++j) {
          const double t = double(j) / (k + 1);
          run.push_back({a.x + t * (b.x - a.x), a.y + t * (b.y - a.y)});
        }
        insert(run);
        break;
      }
      case Degeneracy::MicroEdge: {
        const double e = 1e-12 * std::max(len, std::fabs(a.x) + std::fabs(a.y));
        insert({{a.x + e * (b.x - a.x) / len, a.y + e * (b.y - a.y) / len}});
        break;
      }
      case Degeneracy::Notch:
      case Degeneracy::Spike: {
        const double depth =
            len * std::pow(10.0, -rng_.uniform(0, 3)) * (d == Degeneracy::Notch ? -1 : 1);
        const double half = len * std::pow(10.0, -rng_.uniform(2, 9));
        const Point dir{(b.x - a.x) / len, (b.y - a.y) / len};
        insert({{m.x - half * dir.x, m.y - half * dir.y},
                {m.x + depth * normal.x, m.y + depth * normal.y},
                {m.x + half * dir.x, m.y + half * dir.y}});
        break;
      }
      default:
        break;
    }
  }

  void add_polygon_obstacle(Scene& s) {
    const double cx = 6.0 * static_cast<double>(s.obstacles.size()), cy = rng_.below(3);
    std::vector<Point> p = base_polygon(cx, cy);
    if (!is_counter_clockwise(p)) std::reverse(p.begin(), p.end());
    for (int k = 0; k < 8; ++k) {
      const Degeneracy d =
          classes_[static_cast<size_t>(rng_.below(static_cast<int>(classes_.size())))];
      std::vector<Point> trial = p;
      degenerate(trial, d);
      trial = drop_repeated_vertices(trial);
      if (trial.size() >= 3 && polygon_simplicity_problem(trial).empty()) p = trial;
    }
    if (rng_.below(2)) std::reverse(p.begin(), p.end());  // either orientation
    s.obstacles.push_back({"w" + std::to_string(s.obstacles.size()), clearance(), p});
  }

  void add_touching(Scene& s) {
    const Obstacle& first = s.obstacles.front();
    const std::vector<Point>& q = first.polygon;
    const size_t i = static_cast<size_t>(rng_.below(static_cast<int>(q.size())));
    const Point a = q[i], b = q[(i + 1) % q.size()];
    // A triangle on the far side of one of its edges (sharing it), or overlapping it.
    const double len = std::hypot(b.x - a.x, b.y - a.y);
    const double side = is_counter_clockwise(q) ? 1 : -1, over = rng_.below(2) ? 1 : -0.3;
    const Point apex{(a.x + b.x) / 2 + side * over * (b.y - a.y) / len * 0.5 * scale_,
                     (a.y + b.y) / 2 - side * over * (b.x - a.x) / len * 0.5 * scale_};
    std::vector<Point> tri{b, a, apex};
    if (polygon_simplicity_problem(tri).empty())
      s.obstacles.push_back({"t" + std::to_string(s.obstacles.size()), clearance(), tri});
  }

  void add_points_and_segments(Scene& s) {
    const double c = std::max(0.05 * scale_, 1e-300);
    s.obstacles.push_back({"p" + std::to_string(s.obstacles.size()), c, {at(-2, 1)}});
    s.obstacles.push_back({"s" + std::to_string(s.obstacles.size()), c, {at(-3, -1), at(-3, 3)}});
    const Point v = s.obstacles.front().polygon.front();  // a segment ending on a vertex
    s.obstacles.push_back({"s" + std::to_string(s.obstacles.size()), c, {v, at(-1, -2)}});
  }

  void add_objects_and_destinations(Scene& s) {
    const int n = rng_.below(6), d = rng_.below(6);
    auto point = [&]() -> Point {
      if (has(Degeneracy::ClearanceEdge) && rng_.below(2)) {
        const Obstacle& o =
            s.obstacles[static_cast<size_t>(rng_.below(static_cast<int>(s.obstacles.size())))];
        const Point v =
            o.polygon[static_cast<size_t>(rng_.below(static_cast<int>(o.polygon.size())))];
        const int dir = rng_.below(4);  // exactly the clearance away along an axis, or on it
        const double c = o.clearance;
        return {v.x + (dir == 0 ? c : dir == 1 ? -c : 0), v.y + (dir == 2 ? c : dir == 3 ? -c : 0)};
      }
      return at(rng_.uniform(-4, 20), rng_.uniform(-4, 8));
    };
    for (int i = 0; i < n; ++i) s.objects.push_back({"o" + std::to_string(i), point(), "default"});
    for (int i = 0; i < d; ++i) {
      Point q = point();
      if (has(Degeneracy::ClearanceEdge) && !s.objects.empty() && rng_.below(3) == 0)
        q = s.objects[static_cast<size_t>(rng_.below(static_cast<int>(s.objects.size())))].at;
      bool coincident = false;  // two destinations at one point are bad input: skip those
      for (const auto& other : s.destinations) coincident = coincident || other.at == q;
      if (!coincident) s.destinations.push_back({"d" + std::to_string(i), q, "default"});
    }
    if (has(Degeneracy::ClearanceEdge) && s.objects.size() >= 2 && rng_.below(2))
      s.objects[1].at = s.objects[0].at;  // identical objects
  }

  void extreme_options(Scene& s) {
    const double arcs[] = {0.1, 1, 22.5, 90, 180};
    s.options.max_arc_angle_deg = arcs[rng_.below(5)];
    s.options.cost = static_cast<CostKind>(rng_.below(3));
    s.options.turn_penalty = scale_ * rng_.below(3);
    s.options.assignment = rng_.below(2) ? AssignmentMode::Paper : AssignmentMode::Geodesic;
    s.options.resolve_cycles = rng_.below(4) != 0;
    s.options.repair_rounds = rng_.below(3);
    if (rng_.below(3) == 0) s.interference = rng_.below(2) ? 0 : scale_ * 0.5;
  }

  Rng rng_;
  std::vector<Degeneracy> classes_;
  double scale_;
  Point origin_;
};

}  // namespace

const std::vector<std::string>& degeneracy_names() {
  static const std::vector<std::string> names{"near_collinear", "midpoint",        "collinear_run",
                                              "micro_edge",     "notch",           "spike",
                                              "touching",       "points_segments", "clearance_edge",
                                              "extreme_scale",  "extreme_options"};
  return names;
}

Scene degenerate_scene(std::uint64_t seed, const std::vector<Degeneracy>& classes) {
  std::vector<Degeneracy> use = classes;
  if (use.empty()) use.push_back(Degeneracy::NearCollinear);
  return Maker(seed, use).make();
}

Scene degenerate_scene(std::uint64_t seed) {
  Rng pick(seed);
  std::vector<Degeneracy> classes;
  for (size_t k = 0; k < degeneracy_names().size(); ++k)
    if (pick.below(3) == 0) classes.push_back(static_cast<Degeneracy>(k));
  if (classes.empty()) classes.push_back(static_cast<Degeneracy>(pick.below(5)));
  return degenerate_scene(seed, classes);
}

}  // namespace nanoplan
