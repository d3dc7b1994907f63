#include <nanoplan/geometry/cspace.hpp>
#include <nanoplan/geometry/polygon.hpp>
#include <nanoplan/scenes/degenerate.hpp>
#include <nanoplan/scenes/generate.hpp>

#include "rng.hpp"

#include <algorithm>
#include <cmath>
#include <random>
#include <unordered_map>
#include <utility>

namespace nanoplan {
namespace {

// Coordinates rounded to 1/1024: dyadic, short in JSON, exact under translation by integers.
double snap(double v) {
  return std::round(v * 1024.0) / 1024.0;
}
Point snap(Point p) {
  return Point{snap(p.x), snap(p.y)};
}

// A random polygon star-shaped around c: angular gaps stay below 180 degrees, which keeps it
// simple; spikes alternate for the star-shaped (non-convex) ones.
std::vector<Point> blob(Rng& rng, Point c, double r, bool star) {
  for (int attempt = 0;; ++attempt) {
    int n = 3 + rng.below(6);
    if (star) n = std::max(n, 6);
    double offset = rng.uniform(0, 2 * kPi);
    std::vector<Point> poly;
    for (int i = 0; i < n; ++i) {
      double angle = offset + 2 * kPi * (i + rng.uniform(0, 0.45)) / n;
      double rr = star && i % 2 ? r * rng.uniform(0.35, 0.6) : r * rng.uniform(0.8, 1.0);
      poly.push_back(snap(Point{c.x + rr * std::cos(angle), c.y + rr * std::sin(angle)}));
    }
    poly = geometry::drop_repeated_vertices(poly);
    if (rng.uniform() < 0.5) std::reverse(poly.begin(), poly.end());  // either orientation
    if (poly.size() >= 3 && geometry::polygon_simplicity_problem(poly).empty()) return poly;
    if (attempt > 100) return {c};  // a tiny polygon after snapping: a point obstacle instead
  }
}

// Points kept at least `gap` apart (strictly: a point at exactly `gap` is admitted), in cells of
// side `gap`: a new point is compared with the points of the 5 x 5 cells around its own (the
// division that finds a cell may round a point into its neighbour) instead of with every point,
// the same answers as comparing with all (200,000 objects: minutes before).
class SpacedPoints {
 public:
  explicit SpacedPoints(double gap) : gap_(gap) {}
  bool admits(Point p) const {
    if (!(gap_ > 0)) return true;  // nothing is nearer than 0
    const auto [cx, cy] = cell_of(p);
    for (long long dy = -2; dy <= 2; ++dy)
      for (long long dx = -2; dx <= 2; ++dx) {
        const auto it = cells_.find(key(cx + dx, cy + dy));
        if (it == cells_.end()) continue;
        for (const Point& q : it->second)
          if (std::hypot(p.x - q.x, p.y - q.y) < gap_) return false;
      }
    return true;
  }
  void add(Point p) {
    const auto [cx, cy] = cell_of(p);
    cells_[key(cx, cy)].push_back(p);
  }

 private:
  // Cell coordinates clamped far inside the key's range (points beyond 2^40 cells share the
  // border cells, which only makes the comparison wider).
  std::pair<long long, long long> cell_of(Point p) const {
    constexpr double kMost = 1099511627776.0;  // 2^40
    const auto index = [&](double v) {
      return static_cast<long long>(std::clamp(std::floor(v / gap_), -kMost, kMost));
    };
    return {index(p.x), index(p.y)};
  }
  static unsigned long long key(long long x, long long y) {
    return static_cast<unsigned long long>(x) * 0x9E3779B97F4A7C15ull ^
           static_cast<unsigned long long>(y);
  }
  double gap_;
  std::unordered_map<unsigned long long, std::vector<Point>> cells_;
};

struct Builder {
  const GenerateOptions& o;
  Rng rng;
  Scene s;
  std::optional<geometry::CSpace> roomy;  // clearances inflated: room to spare around obstacles

  explicit Builder(const GenerateOptions& opt) : o(opt), rng(opt.seed) {
    s.object_radius = o.radius;
  }

  void add_obstacle(std::vector<Point> poly, double clearance) {
    if (poly.size() >= 3) {
      double area = 0;
      for (size_t i = 0; i < poly.size(); ++i) {
        const Point &a = poly[i], &b = poly[(i + 1) % poly.size()];
        area += a.x * b.y - a.y * b.x;
      }
      if (area < 0) std::reverse(poly.begin(), poly.end());
    }
    s.obstacles.push_back(Obstacle{"w" + std::to_string(s.obstacles.size()), clearance, poly});
  }
  double clearance() { return snap(rng.uniform(o.clearance_min, o.clearance_max)); }

  void freeze_obstacles() {
    std::vector<geometry::ObstacleShape> shapes;
    for (const auto& ob : s.obstacles) shapes.push_back({ob.polygon, ob.clearance + 3 * o.radius});
    geometry::CSpaceOptions co = geometry::default_cspace_options();
    co.max_arc_angle_deg = 45;
    roomy.emplace(shapes, co);
  }

  // Rejection sampling in `box` of a free point at least the gap from every point in `taken`.
  bool place(const geometry::Box& box, SpacedPoints& taken, Point& out) {
    for (int attempt = 0; attempt < 4000; ++attempt) {
      Point p = snap(Point{rng.uniform(box.min.x, box.max.x), rng.uniform(box.min.y, box.max.y)});
      if (roomy && !roomy->point_is_free(p)) continue;
      if (!taken.admits(p)) continue;
      taken.add(p);
      out = p;
      return true;
    }
    return false;
  }

  // `n` objects and `d` destinations in `box`, each kind `gap` apart.
  void scatter_both(int n, int d, const geometry::Box& box, double gap) {
    SpacedPoints obj_taken(gap), dst_taken(gap);
    scatter(true, n, box, obj_taken);
    scatter(false, d, box, dst_taken);
  }

  void scatter(bool objects, int count, const geometry::Box& box, SpacedPoints& taken) {
    for (int i = 0; i < count; ++i) {
      Point p;
      if (!place(box, taken, p))
        throw InputError("", "generate", "could not place all points: the scene is too crowded");
      if (objects)
        s.objects.push_back(Object{"o" + std::to_string(s.objects.size()), p, "default"});
      else
        s.destinations.push_back(
            Destination{"d" + std::to_string(s.destinations.size()), p, "default"});
    }
  }
};

// Random blobs (some non-convex) and objects and destinations scattered among them.
void uniform_layout(Builder& b, const GenerateOptions& o) {
  const int n = o.objects, d = o.destinations < 0 ? o.objects : o.destinations;
  const double r = o.radius, gap = 3 * r;
  const int m = o.obstacles < 0 ? 10 : o.obstacles;
  double size = o.size > 0
                    ? o.size
                    : std::max(200.0, std::sqrt(double(n + d)) * 30 + std::sqrt(double(m)) * 60);
  for (int i = 0; i < m; ++i) {
    Point c{b.rng.uniform(0, size), b.rng.uniform(0, size)};
    b.add_obstacle(blob(b.rng, c, size * b.rng.uniform(0.01, 0.4 / std::sqrt(double(m) + 1)),
                        b.rng.uniform() < 0.35),
                   b.clearance());
  }
  b.freeze_obstacles();
  b.scatter_both(n, d, geometry::Box{{0, 0}, {size, size}}, gap);
}

// Atom-array style: a centred square target grid, objects scattered around it.
void lattice_layout(Builder& b, const GenerateOptions& o) {
  const int n = o.objects, d = o.destinations < 0 ? o.objects : o.destinations;
  const double r = o.radius, gap = 3 * r;
  SpacedPoints obj_taken(gap);
  int side = static_cast<int>(std::ceil(std::sqrt(double(d))));
  double pitch = 4 * r, grid = (side - 1) * pitch;
  double size = o.size > 0 ? o.size : std::max(grid * 3, std::sqrt(double(n)) * 8 * r);
  Point c{size / 2, size / 2};
  const int m = o.obstacles < 0 ? 4 : o.obstacles;
  for (int i = 0; i < m; ++i) {
    double ang = 2 * kPi * (i + 0.5) / std::max(m, 1), rad = grid * 0.9 + 12 * r;
    b.add_obstacle(
        blob(b.rng, Point{c.x + rad * std::cos(ang), c.y + rad * std::sin(ang)}, 3 * r, false),
        b.clearance());
  }
  b.freeze_obstacles();
  for (int k = 0; k < d; ++k)
    b.s.destinations.push_back(Destination{
        "d" + std::to_string(k),
        snap(Point{c.x - grid / 2 + (k % side) * pitch, c.y - grid / 2 + (k / side) * pitch}),
        "default"});
  for (const auto& ds : b.s.destinations) obj_taken.add(ds.at);  // keep objects off the targets
  b.scatter(true, n, geometry::Box{{0, 0}, {size, size}}, obj_taken);
}

// The defect-free-array problem: a square grid of traps, each loaded with probability `load`
// (objects exactly on trap sites), the centred `block` x `block` sites as destinations, no
// obstacles, the interference distance a given fraction of the spacing (default: neighbours
// touch). Destinations are numbered row by row, objects in trap order.
void array_layout(Builder& b, const GenerateOptions& o) {
  const int n = o.grid;
  const double pitch = o.spacing > 0 ? o.spacing : 4 * o.radius;
  int block = o.block;
  if (block <= 0)  // the largest block with 10 % more atoms expected than sites
    block = static_cast<int>(std::floor(std::sqrt(o.load * n * n / 1.1)));
  block = std::clamp(block, 1, n);
  const int first = (n - block) / 2;
  b.s.interference = o.interference > 0 ? o.interference : pitch;
  for (int i = 0; i < n; ++i)
    for (int j = 0; j < n; ++j)
      if (b.rng.uniform() < o.load)
        b.s.objects.push_back(Object{"a" + std::to_string(b.s.objects.size()),
                                     snap(Point{i * pitch, j * pitch}), "default"});
  // Priorities fall from the centre, ring by ring (the rim 0), so that when atoms are too few
  // the holes go to the rim.
  const auto ring = [&](int i, int j) {
    return std::max(std::abs(2 * (i - first) - (block - 1)),
                    std::abs(2 * (j - first) - (block - 1))) /
           2;
  };
  for (int i = first; i < first + block; ++i)
    for (int j = first; j < first + block; ++j)
      b.s.destinations.push_back(Destination{"s" + std::to_string(b.s.destinations.size()),
                                             snap(Point{i * pitch, j * pitch}), "default",
                                             (block - 1) / 2 - ring(i, j)});
}

// Concave cups with objects hidden inside; destinations behind them.
void cups_layout(Builder& b, const GenerateOptions& o) {
  const int n = o.objects, d = o.destinations < 0 ? o.objects : o.destinations;
  const double r = o.radius, gap = 3 * r;
  SpacedPoints obj_taken(gap), dst_taken(gap);
  const int m = o.obstacles < 0 ? std::max(1, std::min(n, 9)) : o.obstacles;
  int side = static_cast<int>(std::ceil(std::sqrt(double(m))));
  double cell = 40 * r, size = o.size > 0 ? o.size : side * cell;
  cell = size / side;
  for (int i = 0; i < m; ++i) {
    double x = (i % side + 0.5) * cell, y = (i / side + 0.5) * cell, w = cell * 0.18,
           t = cell * 0.04;
    double cl = std::min(b.clearance(), t * 0.9);
    b.add_obstacle({snap(Point{x - w, y - w}), snap(Point{x + w, y - w}), snap(Point{x + w, y + w}),
                    snap(Point{x + w - t, y + w}), snap(Point{x + w - t, y - w + t}),
                    snap(Point{x - w + t, y - w + t}), snap(Point{x - w + t, y + w}),
                    snap(Point{x - w, y + w})},
                   cl);
  }
  b.freeze_obstacles();
  for (int i = 0; i < n; ++i) {
    int cup = i % m;
    double x = (cup % side + 0.5) * cell, y = (cup / side + 0.5) * cell, w = cell * 0.18;
    Point p;
    if (!b.place(geometry::Box{{x - w * 0.5, y - w * 0.5}, {x + w * 0.5, y + w * 0.3}}, obj_taken,
                 p) &&
        !b.place(geometry::Box{{0, 0}, {size, size}}, obj_taken, p))
      throw InputError("", "generate", "could not place all objects");
    b.s.objects.push_back(Object{"o" + std::to_string(i), p, "default"});
  }
  for (int i = 0; i < d; ++i) {
    int cup = i % m;
    double x = (cup % side + 0.5) * cell, y = (cup / side + 0.5) * cell, w = cell * 0.18;
    Point p;
    if (!b.place(geometry::Box{{x - w, y - w - cell * 0.2}, {x + w, y - w - cell * 0.1}}, dst_taken,
                 p) &&
        !b.place(geometry::Box{{0, 0}, {size, size}}, dst_taken, p))
      throw InputError("", "generate", "could not place all destinations");
    b.s.destinations.push_back(Destination{"d" + std::to_string(i), p, "default"});
  }
}

// A wall with one gap: objects on one side, destinations on the other.
void corridor_layout(Builder& b, const GenerateOptions& o) {
  const int n = o.objects, d = o.destinations < 0 ? o.objects : o.destinations;
  const double r = o.radius, gap = 3 * r;
  SpacedPoints obj_taken(gap), dst_taken(gap);
  double size = o.size > 0 ? o.size : std::max(300.0, std::sqrt(double(n + d)) * 30);
  double cl = b.clearance(), g = 2 * cl + 6 * r, t = size * 0.02;
  b.add_obstacle({{size / 2 - t, 0},
                  {size / 2 + t, 0},
                  {size / 2 + t, size / 2 - g / 2},
                  {size / 2 - t, size / 2 - g / 2}},
                 cl);
  b.add_obstacle({{size / 2 - t, size / 2 + g / 2},
                  {size / 2 + t, size / 2 + g / 2},
                  {size / 2 + t, size},
                  {size / 2 - t, size}},
                 cl);
  for (auto& ob : b.s.obstacles)
    for (auto& p : ob.polygon) p = snap(p);
  b.freeze_obstacles();
  b.scatter(true, n, geometry::Box{{0, 0}, {size / 2 - t - cl - 2 * r, size}}, obj_taken);
  b.scatter(false, d, geometry::Box{{size / 2 + t + cl + 2 * r, 0}, {size, size}}, dst_taken);
}

// Point and segment obstacles (particles and nanowires).
void wires_layout(Builder& b, const GenerateOptions& o) {
  const int n = o.objects, d = o.destinations < 0 ? o.objects : o.destinations;
  const double r = o.radius, gap = 3 * r;
  const int m = o.obstacles < 0 ? 12 : o.obstacles;
  double size = o.size > 0
                    ? o.size
                    : std::max(200.0, std::sqrt(double(n + d)) * 30 + std::sqrt(double(m)) * 40);
  for (int i = 0; i < m; ++i) {
    Point c = snap(Point{b.rng.uniform(0, size), b.rng.uniform(0, size)});
    if (i % 2 == 0) {
      b.add_obstacle({c}, b.clearance());
    } else {
      double ang = b.rng.uniform(0, kPi), len = size * b.rng.uniform(0.03, 0.12);
      b.add_obstacle({c, snap(Point{c.x + len * std::cos(ang), c.y + len * std::sin(ang)})},
                     b.clearance());
    }
  }
  b.freeze_obstacles();
  b.scatter_both(n, d, geometry::Box{{0, 0}, {size, size}}, gap);
}

// Dense rearrangement: start and goal packings drawn independently in a walled square.
void discs_layout(Builder& b, const GenerateOptions& o) {
  const int n = o.objects, d = o.destinations < 0 ? o.objects : o.destinations;
  const double r = o.radius;
  SpacedPoints obj_taken(2 * r), dst_taken(2 * r);
  double side = std::sqrt(std::max(n, d) * kPi * r * r / o.density);
  side = std::ceil(side);
  b.s.interference = 2 * r;
  b.s.workspace = Workspace{{r, r}, {side - r, side - r}};
  double t = std::max(r, side * 0.01);
  b.add_obstacle({{-t, -t}, {side + t, -t}, {side + t, 0}, {-t, 0}}, 0);
  b.add_obstacle({{-t, side}, {side + t, side}, {side + t, side + t}, {-t, side + t}}, 0);
  b.add_obstacle({{-t, 0}, {0, 0}, {0, side}, {-t, side}}, 0);
  b.add_obstacle({{side, 0}, {side + t, 0}, {side + t, side}, {side, side}}, 0);
  geometry::Box box{{r, r}, {side - r, side - r}};
  b.scatter(true, n, box, obj_taken);
  b.scatter(false, d, box, dst_taken);
}

using Layout = void (*)(Builder&, const GenerateOptions&);
const std::pair<const char*, Layout> kLayouts[] = {
    {"uniform", uniform_layout},
    {"lattice", lattice_layout},
    {"cups", cups_layout},
    {"corridor", corridor_layout},
    {"wires", wires_layout},
    {"discs", discs_layout},
    {"array", array_layout},
    {"degenerate", [](Builder& b, const GenerateOptions& o) { b.s = degenerate_scene(o.seed); }}};

void check(const GenerateOptions& o) {
  if (o.objects < 0 || o.objects > 1000000)
    throw InputError("", "--objects", "must be in [0, 1000000]");
  if (o.destinations < -1 || o.destinations > 1000000)
    throw InputError("", "--destinations", "must be in [0, 1000000]");
  if (o.obstacles < -1 || o.obstacles > 100000)
    throw InputError("", "--obstacles", "must be in [0, 100000]");
  if (!(o.radius > 0)) throw InputError("", "--radius", "must be > 0");
  if (!(o.clearance_min > 0) || o.clearance_max < o.clearance_min)
    throw InputError("", "--clearance-min", "needs 0 < clearance-min <= clearance-max");
  if (!(o.density >= 0.01 && o.density <= 0.45))
    throw InputError("", "--density", "must be in [0.01, 0.45]");
  if (o.grid < 1 || o.grid > 1000) throw InputError("", "--grid", "must be in [1, 1000]");
  if (!(o.load >= 0 && o.load <= 1)) throw InputError("", "--load", "must be in [0, 1]");
  if (o.block < 0 || o.block > o.grid) throw InputError("", "--block", "must be in [0, grid]");
  if (!(o.spacing >= 0 && o.spacing <= 1e12))
    throw InputError("", "--spacing", "must be in [0, 1e12] (0: four radii)");
  if (!(o.interference >= 0 && o.interference <= 1e12))
    throw InputError("", "--interference", "must be in [0, 1e12] (0: the spacing)");
}

}  // namespace

Scene generate_scene(const GenerateOptions& o) {
  check(o);
  for (const auto& [name, layout] : kLayouts)
    if (o.layout == name) {
      Builder b(o);
      layout(b, o);
      return b.s;
    }
  throw InputError("", "--layout",
                   "unknown layout \"" + o.layout +
                       "\" (uniform, lattice, cups, corridor, wires, discs, array, degenerate)");
}

}  // namespace nanoplan
