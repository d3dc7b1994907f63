// C-space construction: per-obstacle offsets with tangent-segment corners, joined exactly with
// CGAL's Boolean set operations (Epeck) where the obstacle is not convex, then rounded outward
// to doubles and certified exactly. Also the exact distance helpers (rule 3 of the contract).
#include "cspace_impl.hpp"

#include <nanoplan/geometry/polygon.hpp>

#include <CGAL/Boolean_set_operations_2.h>
#include <CGAL/Exact_predicates_exact_constructions_kernel.h>
#include <CGAL/Polygon_2.h>
#include <CGAL/Polygon_set_2.h>
#include <CGAL/Polygon_with_holes_2.h>

#include <algorithm>
#include <cmath>
#include <stdexcept>
#include <string>

namespace nanoplan::geometry {
namespace {

using EK = CGAL::Exact_predicates_exact_constructions_kernel;
using EPoint = EK::Point_2;
using ESegment = EK::Segment_2;
using EPolygon = CGAL::Polygon_2<EK>;
using EPolygonWithHoles = CGAL::Polygon_with_holes_2<EK>;

EPoint ep(const Point& p) {
  return EPoint(p.x, p.y);
}

Point along(const Point& v, double angle, double radius) {
  return Point{v.x + radius * std::cos(angle), v.y + radius * std::sin(angle)};
}

double normal_angle(const Point& from, const Point& to) {
  // Outward (right-hand) normal of a counter-clockwise boundary edge.
  return std::atan2(-(to.x - from.x), to.y - from.y);
}

// The vertices that replace the arc at a convex corner v between outward normal angles a_in and
// a_in + turn: the tangent lines at a_in (the incoming offset edge), at k evenly spaced
// mid-angles, and at a_in + turn meet pairwise; radii are pushed out by `margin`.
void corner_fan(const Point& v, double a_in, double turn, double c, double max_arc, double margin,
                std::vector<Point>& out) {
  int k = std::max(1, static_cast<int>(std::ceil(turn / max_arc - 1e-12)));
  std::vector<double> tangents{a_in};
  for (int j = 1; j <= k; ++j) tangents.push_back(a_in + (j - 0.5) * turn / k);
  tangents.push_back(a_in + turn);
  for (size_t j = 0; j + 1 < tangents.size(); ++j) {
    double half = 0.5 * (tangents[j + 1] - tangents[j]);
    out.push_back(along(v, tangents[j] + half, c / std::cos(half) + margin));
  }
}

struct Corner {
  int turn_sign;  // +1 convex, 0 straight, -1 reflex
  double a_in, a_out, turn;
  Point q_in, q_out;  // v pushed out along the incoming and outgoing edge normals
};

std::vector<Corner> corners(const std::vector<Point>& poly, double c, double margin) {
  const size_t m = poly.size();
  std::vector<Corner> out(m);
  for (size_t i = 0; i < m; ++i) {
    const Point &u = poly[(i + m - 1) % m], &v = poly[i], &w = poly[(i + 1) % m];
    Corner& k = out[i];
    k.a_in = normal_angle(u, v);
    k.a_out = normal_angle(v, w);
    k.turn_sign = m == 2 ? 1 : orient(u, v, w);
    k.turn = k.a_out - k.a_in;
    while (k.turn < 0) k.turn += 2 * kPi;
    while (k.turn >= 2 * kPi) k.turn -= 2 * kPi;
    if (m == 2) k.turn = kPi;
    if (k.turn_sign == 0) k.a_out = k.a_in, k.turn = 0;
    k.q_in = along(v, k.a_in, c + margin);
    k.q_out = k.turn_sign == 0 ? k.q_in : along(v, k.a_out, c + margin);
  }
  return out;
}

void push_unique(std::vector<Point>& ring, const Point& p) {
  if (ring.empty() || ring.back() != p) ring.push_back(p);
}

void close_ring(std::vector<Point>& ring) {
  while (ring.size() > 1 && ring.front() == ring.back()) ring.pop_back();
}

// Convex obstacles (points and segments included) need no Boolean operation: the offset chain
// is itself the region.
std::vector<Region> convex_region(const std::vector<Point>& poly, double c, double max_arc,
                                  double margin) {
  Region r;
  if (poly.size() == 1) {
    int k = std::max(3, static_cast<int>(std::ceil(2 * kPi / max_arc - 1e-12)));
    double half = kPi / k;
    for (int j = 0; j < k; ++j)
      r.outer.push_back(along(poly[0], 2 * half * j, c / std::cos(half) + margin));
    return {r};
  }
  auto ks = corners(poly, c, margin);
  for (size_t i = 0; i < poly.size(); ++i) {
    push_unique(r.outer, ks[i].q_in);
    if (ks[i].turn_sign > 0)
      corner_fan(poly[i], ks[i].a_in, ks[i].turn, c, max_arc, margin, r.outer);
    push_unique(r.outer, ks[i].q_out);
  }
  close_ring(r.outer);
  return {r};
}

EPolygon make_polygon(const std::vector<Point>& pts) {
  EPolygon p;
  for (const Point& q : pts) p.push_back(ep(q));
  if (p.is_clockwise_oriented()) p.reverse_orientation();
  return p;
}

// A constructed union vertex is rational but in general not a double: move it to a nearby
// double strictly outside both edges that meet there, which only grows the region.
Point round_outward(const EPoint& a, const EPoint& v, const EPoint& b, double margin) {
  Point approx{CGAL::to_double(v.x()), CGAL::to_double(v.y())};
  if (EK::FT(approx.x) == v.x() && EK::FT(approx.y) == v.y()) return approx;
  double ax = CGAL::to_double(a.x()) - approx.x, ay = CGAL::to_double(a.y()) - approx.y;
  double bx = CGAL::to_double(b.x()) - approx.x, by = CGAL::to_double(b.y()) - approx.y;
  double la = std::hypot(ax, ay), lb = std::hypot(bx, by);
  double ex = ax / la + bx / lb, ey = ay / la + by / lb;
  if (CGAL::orientation(a, v, b) != CGAL::RIGHT_TURN) ex = -ex, ey = -ey;
  double le = std::hypot(ex, ey);
  if (!(le > 1e-12)) ex = ay / la, ey = -ax / la, le = 1;  // straight angle: the right normal
  for (double step = margin; step < margin * 1e12; step *= 4) {
    Point cand{approx.x + step * ex / le, approx.y + step * ey / le};
    EPoint ec = ep(cand);
    if (CGAL::orientation(a, v, ec) == CGAL::RIGHT_TURN &&
        CGAL::orientation(v, b, ec) == CGAL::RIGHT_TURN)
      return cand;
  }
  throw std::logic_error("C-space invariant: no outward rounding found for a union vertex");
}

std::vector<Point> rounded_ring(const EPolygon& poly, double margin) {
  std::vector<EPoint> v(poly.vertices_begin(), poly.vertices_end());
  std::vector<Point> out;
  const size_t n = v.size();
  for (size_t i = 0; i < n; ++i)
    push_unique(out, round_outward(v[(i + n - 1) % n], v[i], v[(i + 1) % n], margin));
  close_ring(out);
  return out;
}

std::vector<Region> union_region(const std::vector<Point>& poly, double c, double max_arc,
                                 double margin) {
  const size_t m = poly.size();
  auto ks = corners(poly, c, margin);
  std::vector<EPolygon> pieces;
  pieces.push_back(make_polygon(poly));
  for (size_t i = 0; i < m; ++i) {
    size_t j = (i + 1) % m;
    pieces.push_back(make_polygon({poly[i], ks[i].q_out, ks[j].q_in, poly[j]}));
    if (ks[i].turn_sign > 0) {
      std::vector<Point> fan{poly[i], ks[i].q_in};
      corner_fan(poly[i], ks[i].a_in, ks[i].turn, c, max_arc, margin, fan);
      push_unique(fan, ks[i].q_out);
      pieces.push_back(make_polygon(fan));
    }
  }
  CGAL::Polygon_set_2<EK> set;
  set.join(pieces.begin(), pieces.end());
  std::vector<EPolygonWithHoles> parts;
  set.polygons_with_holes(std::back_inserter(parts));
  std::vector<Region> out;
  for (const auto& pwh : parts) {
    Region r;
    r.outer = rounded_ring(pwh.outer_boundary(), margin);
    for (auto h = pwh.holes_begin(); h != pwh.holes_end(); ++h)
      r.holes.push_back(rounded_ring(*h, margin));
    out.push_back(std::move(r));
  }
  return out;
}

// Exact certificate: every boundary edge of the region keeps at least the clearance from the
// obstacle, so (the obstacle being inside) the region contains the whole open offset.
bool certified(const std::vector<Region>& regions, const std::vector<Point>& poly, double c) {
  // The obstacle as segments; a point obstacle is the degenerate segment handled apart.
  std::vector<ESegment> obstacle_edges;
  std::vector<Box> obstacle_boxes;
  const size_t m = poly.size();
  for (size_t i = 0; m >= 2 && i < (m == 2 ? 1 : m); ++i) {
    const Point& a = poly[i];
    const Point& b = poly[(i + 1) % m];
    obstacle_edges.emplace_back(ep(a), ep(b));
    obstacle_boxes.push_back(
        Box{{std::min(a.x, b.x), std::min(a.y, b.y)}, {std::max(a.x, b.x), std::max(a.y, b.y)}});
  }
  if (m == 1) obstacle_boxes.push_back(Box{poly[0], poly[0]});
  const EK::FT c2 = EK::FT(c) * EK::FT(c);
  auto check_ring = [&](const std::vector<Point>& ring) {
    for (size_t i = 0; i < ring.size(); ++i) {
      const Point& a = ring[i];
      const Point& b = ring[(i + 1) % ring.size()];
      for (size_t e = 0; e < obstacle_boxes.size(); ++e) {
        const Box& bx = obstacle_boxes[e];
        if (std::min(a.x, b.x) - bx.max.x > 2 * c || bx.min.x - std::max(a.x, b.x) > 2 * c ||
            std::min(a.y, b.y) - bx.max.y > 2 * c || bx.min.y - std::max(a.y, b.y) > 2 * c)
          continue;  // farther than 2c apart even after rounding of these subtractions
        EK::FT d2 = m == 1   ? CGAL::squared_distance(ESegment(ep(a), ep(b)), ep(poly[0]))
                    : a == b ? CGAL::squared_distance(ep(a), obstacle_edges[e])
                             : CGAL::squared_distance(ESegment(ep(a), ep(b)), obstacle_edges[e]);
        if (d2 < c2) return false;
      }
    }
    return true;
  };
  for (const Region& r : regions) {
    if (r.outer.size() < 3 || !check_ring(r.outer)) return false;
    for (const auto& h : r.holes)
      if (!check_ring(h)) return false;
  }
  return true;
}

bool is_convex(const std::vector<Point>& poly) {
  const size_t m = poly.size();
  if (m <= 2) return true;
  for (size_t i = 0; i < m; ++i)
    if (orient(poly[(i + m - 1) % m], poly[i], poly[(i + 1) % m]) < 0) return false;
  return true;
}

}  // namespace

namespace {
std::vector<Region> obstacle_regions(const ObstacleShape& o, double max_arc, double magnitude,
                                     int index) {
  std::vector<Region> regions;
  if (o.clearance == 0) {
    if (o.polygon.size() < 3)
      throw std::invalid_argument("clearance 0 needs a polygon of 3+ vertices");
    regions.push_back(Region{o.polygon, {}, -1});
  } else {
    // The margin covers double rounding at the scene's magnitude, not at the clearance's: eight
    // ulps of it to start with, grown until the exact certificate holds.
    double margin = (magnitude + o.clearance) * std::ldexp(1.0, -49);
    bool ok = false;
    for (int attempt = 0; attempt < 6 && !ok; ++attempt, margin *= 256) {
      regions = is_convex(o.polygon) ? convex_region(o.polygon, o.clearance, max_arc, margin)
                                     : union_region(o.polygon, o.clearance, max_arc, margin);
      ok = certified(regions, o.polygon, o.clearance);
    }
    if (!ok)
      throw std::logic_error("C-space invariant: region of obstacle " + std::to_string(index) +
                             " could not be certified to contain its clearance offset");
  }
  for (auto& r : regions) r.obstacle = index;
  return regions;
}

// The shape as the construction needs it (repeats dropped, counter-clockwise), or
// std::invalid_argument naming what is wrong: the documented preconditions, checked.
ObstacleShape checked_shape(const ObstacleShape& shape, size_t index) {
  auto fail = [index](const std::string& why) {
    throw std::invalid_argument("CSpace: obstacle " + std::to_string(index) + ": " + why);
  };
  if (shape.polygon.empty()) fail("has no vertex");
  for (const Point& p : shape.polygon)
    if (!(std::fabs(p.x) <= 1e15 && std::fabs(p.y) <= 1e15))
      fail("a vertex is not finite or lies beyond 1e15 in magnitude");
  if (!(shape.clearance >= 0 && shape.clearance <= 1e15))
    fail("clearance must be finite, >= 0 and at most 1e15");
  ObstacleShape out{drop_repeated_vertices(shape.polygon), shape.clearance};
  if (out.polygon.size() <= 2 && !(out.clearance > 0))
    fail("a point or segment obstacle needs a clearance > 0");
  if (out.polygon.size() >= 3) {
    const std::string why = polygon_simplicity_problem(out.polygon);
    if (!why.empty()) fail("polygon is not simple: " + why);
    if (!is_counter_clockwise(out.polygon)) std::reverse(out.polygon.begin(), out.polygon.end());
  }
  return out;
}

std::vector<ObstacleShape> checked_shapes(const std::vector<ObstacleShape>& shapes) {
  std::vector<ObstacleShape> out;
  for (size_t i = 0; i < shapes.size(); ++i) out.push_back(checked_shape(shapes[i], i));
  return out;
}

double max_coordinate(const std::vector<ObstacleShape>& obstacles, double start) {
  for (const auto& o : obstacles)
    for (const Point& p : o.polygon) start = std::max({start, std::fabs(p.x), std::fabs(p.y)});
  return start;
}
}  // namespace

CSpace::CSpace(std::unique_ptr<Impl> impl) : impl_(std::move(impl)) {}

CSpace::CSpace(const std::vector<ObstacleShape>& given, const CSpaceOptions& options)
    : impl_(std::make_unique<Impl>()) {
  if (!(options.max_arc_angle_deg > 0 && options.max_arc_angle_deg <= 180))
    throw std::invalid_argument("CSpace: max_arc_angle_deg must be in (0, 180]");
  const std::vector<ObstacleShape> obstacles = checked_shapes(given);
  impl_->workspace = options.workspace;
  impl_->max_arc = options.max_arc_angle_deg * kPi / 180.0;
  impl_->magnitude = max_coordinate(obstacles, 0);
  impl_->obstacle_count = static_cast<int>(obstacles.size());
  for (size_t i = 0; i < obstacles.size(); ++i)
    for (auto& r :
         obstacle_regions(obstacles[i], impl_->max_arc, impl_->magnitude, static_cast<int>(i)))
      impl_->regions.push_back(std::move(r));
  impl_->build_index();
}

CSpace CSpace::with_extra_obstacles(const std::vector<ObstacleShape>& given) const {
  const std::vector<ObstacleShape> extra = checked_shapes(given);
  auto m = std::make_unique<Impl>();
  m->workspace = impl_->workspace;
  m->max_arc = impl_->max_arc;
  m->magnitude = max_coordinate(extra, impl_->magnitude);
  m->regions = impl_->regions;
  m->obstacle_count = impl_->obstacle_count + static_cast<int>(extra.size());
  for (size_t i = 0; i < extra.size(); ++i)
    for (auto& r : obstacle_regions(extra[i], m->max_arc, m->magnitude,
                                    impl_->obstacle_count + static_cast<int>(i)))
      m->regions.push_back(std::move(r));
  m->build_index();
  return CSpace(std::move(m));
}

namespace {
EK::FT squared_distance_to_path(const EPoint& o, const Polyline& path) {
  if (path.size() == 1) return CGAL::squared_distance(o, ep(path[0]));
  EK::FT best = -1;
  for (size_t i = 1; i < path.size(); ++i) {
    EK::FT d = path[i - 1] == path[i]
                   ? CGAL::squared_distance(o, ep(path[i]))
                   : CGAL::squared_distance(o, ESegment(ep(path[i - 1]), ep(path[i])));
    if (best < 0 || d < best) best = d;
  }
  return best;
}
}  // namespace

bool closer_than(const Point& o, const Polyline& path, double limit) {
  return squared_distance_to_path(ep(o), path) < EK::FT(limit) * EK::FT(limit);
}

bool disturbs(const Point& o, const Polyline& path, double limit) {
  EPoint eo = ep(o);
  EK::FT lim2 = EK::FT(limit) * EK::FT(limit);
  EK::FT from_start = CGAL::squared_distance(eo, ep(path.front()));
  return squared_distance_to_path(eo, path) < (from_start < lim2 ? from_start : lim2);
}

}  // namespace nanoplan::geometry
