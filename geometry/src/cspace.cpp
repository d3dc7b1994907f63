// C-space construction: per-obstacle offsets with tangent-segment corners, joined exactly with
// CGAL's Boolean set operations (Epeck) where the obstacle is not convex, then rounded outward
// to doubles and certified exactly. Also the exact distance helpers (rule 3 of the contract).
#include "cspace_impl.hpp"

#include <nanoplan/geometry/polygon.hpp>
#include <nanoplan/model/measure.hpp>

#include <CGAL/Boolean_set_operations_2.h>
#include <CGAL/Exact_predicates_exact_constructions_kernel.h>
#include <CGAL/Gmpq.h>
#include <CGAL/Interval_nt.h>
#include <CGAL/Polygon_2.h>
#include <CGAL/Polygon_set_2.h>
#include <CGAL/Polygon_with_holes_2.h>

#include <algorithm>
#include <cmath>
#include <exception>
#include <future>
#include <optional>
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
// Rings never repeat a vertex: at clearances far below the coordinates' resolution consecutive
// tangent points round to the same double, and a zero-length edge would read as a straight angle.
void push_unique(std::vector<Point>& ring, const Point& p) {
  if (ring.empty() || ring.back() != p) ring.push_back(p);
}

void close_ring(std::vector<Point>& ring) {
  while (ring.size() > 1 && ring.front() == ring.back()) ring.pop_back();
}

// How a corner's arc becomes segments. Without a band: tangent segments spanning at most
// max_arc each, so the region reaches c / cos(max_arc / 2) beyond the corner. With a band (the
// margin option; c is then the clearance plus the band): chords of the circle of radius c, as few
// as keep the clearance plus a quarter of the band from the corner, wherever those are no more
// than max_arc would give (in a band too thin for that, the tangent segments stay).
//
// An arc far below the scene's resolution needs no such fineness: where tangent segments of up to
// 120 degrees stay within `fine` (2^-40 of the scene magnitude) of the circle, they are used, so
// that an offset of a few ulps does not become thousands of vertices on the ulp grid.
struct Arcs {
  double max_arc = 0;  // radians
  double band = 0;
  double fine = 0;  // deviation from the circle that no tangent segment needs to go below

  // The angle one tangent segment of the circle of radius c may span: max_arc, or more where
  // even that stays within `fine` of the circle (c / cos(step / 2) - c <= fine).
  double tangent_step(double c) const {
    const double wide = 2 * std::min(kPi / 3, std::acos(c / (c + fine)));
    return std::max(max_arc, wide);
  }

  // The angle one chord of the circle of radius c may span, or 0 where tangents are used.
  double chord_step(double c) const {
    if (!(band > 0)) return 0;
    const double step = 2 * std::acos(std::min(1.0, (c - 0.75 * band) / c));
    return step >= max_arc ? step : 0;
  }
};

void corner_fan(const Point& v, double a_in, double turn, double c, const Arcs& arcs, double margin,
                std::vector<Point>& out) {
  if (const double step = arcs.chord_step(c)) {  // between q_in and q_out, on the circle
    const int k = std::max(1, static_cast<int>(std::ceil(turn / step - 1e-12)));
    for (int j = 1; j < k; ++j) push_unique(out, along(v, a_in + j * turn / k, c + margin));
    return;
  }
  int k = std::max(1, static_cast<int>(std::ceil(turn / arcs.tangent_step(c) - 1e-12)));
  std::vector<double> tangents{a_in};
  for (int j = 1; j <= k; ++j) tangents.push_back(a_in + (j - 0.5) * turn / k);
  tangents.push_back(a_in + turn);
  for (size_t j = 0; j + 1 < tangents.size(); ++j) {
    double half = 0.5 * (tangents[j + 1] - tangents[j]);
    push_unique(out, along(v, tangents[j] + half, c / std::cos(half) + margin));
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

// Convex obstacles (points and segments included) need no Boolean operation: the offset chain
// is itself the region.
std::vector<Region> convex_region(const std::vector<Point>& poly, double c, const Arcs& arcs,
                                  double margin) {
  Region r;
  if (poly.size() == 1) {
    const double step = arcs.chord_step(c);
    const int k = std::max(
        3, static_cast<int>(std::ceil(2 * kPi / (step ? step : arcs.tangent_step(c)) - 1e-12)));
    const double half = kPi / k, radius = step ? c : c / std::cos(half);
    for (int j = 0; j < k; ++j) push_unique(r.outer, along(poly[0], 2 * half * j, radius + margin));
    close_ring(r.outer);
    return {r};
  }
  auto ks = corners(poly, c, margin);
  for (size_t i = 0; i < poly.size(); ++i) {
    push_unique(r.outer, ks[i].q_in);
    if (ks[i].turn_sign > 0) corner_fan(poly[i], ks[i].a_in, ks[i].turn, c, arcs, margin, r.outer);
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

// Thrown inside the construction when one way of building a region fails; the caller falls
// back to a more conservative way (never out of the geometry module).
struct RoundingFailed {};

bool finite(const Point& p) {
  return std::isfinite(p.x) && std::isfinite(p.y);
}

// A constructed union vertex is rational but in general not a double: move it to a nearby
// double strictly right of both edges that meet there (outside the region, whose interior is on
// the left), which only grows the region. Directions tried in turn: the bisector, the sum of the
// two edges' right normals (robust at nearly straight corners, where the bisector cancels), and
// each right normal; steps grow from `margin` by 4 each time. Exact predicates decide.
Point round_outward(const EPoint& a, const EPoint& v, const EPoint& b, double margin) {
  const Point approx{CGAL::to_double(v.x()), CGAL::to_double(v.y())};
  if (EK::FT(approx.x) == v.x() && EK::FT(approx.y) == v.y()) return approx;
  const Point pa{CGAL::to_double(a.x()), CGAL::to_double(a.y())};
  const Point pb{CGAL::to_double(b.x()), CGAL::to_double(b.y())};
  const double ax = pa.x - approx.x, ay = pa.y - approx.y, bx = pb.x - approx.x,
               by = pb.y - approx.y;
  const double la = std::hypot(ax, ay), lb = std::hypot(bx, by);
  std::vector<Point> directions;
  auto add = [&](double x, double y) {
    const double l = std::hypot(x, y);
    if (l > 0 && std::isfinite(l)) directions.push_back({x / l, y / l});
  };
  if (la > 0 && lb > 0) {
    const double flip = CGAL::orientation(a, v, b) != CGAL::RIGHT_TURN ? -1 : 1;
    add(flip * (ax / la + bx / lb), flip * (ay / la + by / lb));
    add(-ay / la + by / lb, ax / la - bx / lb);  // right normals of a->v and v->b, summed
  }
  if (la > 0) add(-ay / la, ax / la);
  if (lb > 0) add(by / lb, -bx / lb);
  for (const Point& d : directions)
    for (double step = margin; step < margin * 1e12; step *= 4) {
      const Point cand{approx.x + step * d.x, approx.y + step * d.y};
      if (!finite(cand)) break;
      const EPoint ec = ep(cand);
      if (CGAL::orientation(a, v, ec) == CGAL::RIGHT_TURN &&
          CGAL::orientation(v, b, ec) == CGAL::RIGHT_TURN)
        return cand;
    }
  throw RoundingFailed{};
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

// Is the ring simple because it is a fan around its first vertex v: every other vertex strictly
// on one side of the line from v to the second, each strictly further round than the one before?
// Then its edges lie in disjoint sectors of a half-turn around v. A corner's fan and an edge's
// rectangle are such fans unless rounding bent them, and this costs two orientations a vertex
// against the general test's sweep.
bool fan_around_first(const std::vector<Point>& pts) {
  const Point &v = pts[0], &first = pts[1];
  const int side = orient(v, first, pts[2]);
  if (side == 0) return false;
  for (size_t k = 2; k < pts.size(); ++k)
    if (orient(v, first, pts[k]) != side || orient(v, pts[k - 1], pts[k]) != side) return false;
  return true;
}

// A piece of the union (an edge's rectangle, a corner's fan) without repeated vertices, or
// nothing when it has no area. CGAL's join needs simple pieces; a piece that rounding made
// self-crossing (offsets far below the coordinates' resolution) sends the construction to its
// fallback.
std::optional<std::vector<Point>> piece(std::vector<Point> pts) {
  pts = drop_repeated_vertices(pts);
  bool flat = true;
  for (size_t i = 2; i < pts.size() && flat; ++i) flat = orient(pts[0], pts[1], pts[i]) == 0;
  if (pts.size() < 3 || flat) return std::nullopt;  // no area: nothing to add
  if (!fan_around_first(pts) && !polygon_simplicity_problem(pts).empty()) throw RoundingFailed{};
  return pts;
}

// Adds the corner's fan and the next edge's rectangle, as one piece where that is exactly
// simple: the join then has one overlapping side fewer to decide exactly. They share the side
// from the vertex v to q_out; when every other vertex of the fan lies strictly right of it and
// every other vertex of the rectangle strictly left, they meet in that side only.
void add_fan_and_rectangle(std::vector<EPolygon>& pieces, const std::vector<Point>& fan_points,
                           const std::vector<Point>& rectangle_points) {
  const auto fan = piece(fan_points), rectangle = piece(rectangle_points);
  if (fan && rectangle && rectangle->size() == 4 && fan->size() >= 3) {
    const Point &v = rectangle->at(0), &q_out = rectangle->at(1);
    bool apart = fan->front() == v && fan->back() == q_out &&
                 orient(v, q_out, (*rectangle)[2]) > 0 && orient(v, q_out, (*rectangle)[3]) > 0;
    for (size_t k = 1; apart && k + 1 < fan->size(); ++k) apart = orient(v, q_out, (*fan)[k]) < 0;
    if (apart) {
      std::vector<Point> merged = *fan;
      merged.push_back((*rectangle)[2]), merged.push_back((*rectangle)[3]);
      pieces.push_back(make_polygon(merged));
      return;
    }
  }
  if (fan) pieces.push_back(make_polygon(*fan));
  if (rectangle) pieces.push_back(make_polygon(*rectangle));
}

std::vector<Region> union_region(const std::vector<Point>& poly, double c, const Arcs& arcs,
                                 double margin) {
  const size_t m = poly.size();
  auto ks = corners(poly, c, margin);
  std::vector<EPolygon> pieces;
  pieces.push_back(make_polygon(poly));
  for (size_t i = 0; i < m; ++i) {
    size_t j = (i + 1) % m;
    const std::vector<Point> rectangle{poly[i], ks[i].q_out, ks[j].q_in, poly[j]};
    if (ks[i].turn_sign <= 0) {
      if (auto r = piece(rectangle)) pieces.push_back(make_polygon(*r));
      continue;
    }
    std::vector<Point> fan{poly[i], ks[i].q_in};
    corner_fan(poly[i], ks[i].a_in, ks[i].turn, c, arcs, margin, fan);
    push_unique(fan, ks[i].q_out);
    add_fan_and_rectangle(pieces, fan, rectangle);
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

// A filter before the exact distance: true when the closed segments ab and pq (either may be a
// point) certainly lie at least `c` apart. That they do not meet is decided exactly; then their
// distance is the least of the four endpoint-to-segment distances, and in doubles it must clear
// `c` by a millionfold more than its rounding error (a few ulps of the magnitudes involved).
bool clearly_apart(const Point& a, const Point& b, const Point& p, const Point& q, double c) {
  if (orient(a, b, p) * orient(a, b, q) <= 0 && orient(p, q, a) * orient(p, q, b) <= 0)
    return false;  // they may meet (or are collinear): the exact test decides
  const double d = std::min({distance_to_segment(a, p, q), distance_to_segment(b, p, q),
                             distance_to_segment(p, a, b), distance_to_segment(q, a, b)});
  const double magnitude =
      std::max({std::fabs(a.x), std::fabs(a.y), std::fabs(b.x), std::fabs(b.y), std::fabs(p.x),
                std::fabs(p.y), std::fabs(q.x), std::fabs(q.y), c});
  return d > c + 1e-9 * magnitude;
}

// Is the point p at least sqrt(c2) from the closed segment ab (a == b allowed)? Written without
// a branch on where p projects: the distance is at least c exactly when both endpoints are, and
// either the line is or p projects outside the open segment. That matters because the offset's
// vertices project onto the obstacle's vertices by construction, so the projection's side is
// as uncertain in interval arithmetic as it can be, while every other comparison is clear.
// NT is an interval type (comparisons are CGAL::Uncertain<bool>) or an exact one (bool).
// Conjunction and disjunction in both logics: three-valued for intervals, plain for exact bools.
CGAL::Uncertain<bool> both(CGAL::Uncertain<bool> x, CGAL::Uncertain<bool> y) {
  return x & y;
}
CGAL::Uncertain<bool> either(CGAL::Uncertain<bool> x, CGAL::Uncertain<bool> y) {
  return x | y;
}
bool both(bool x, bool y) {
  return x && y;
}
bool either(bool x, bool y) {
  return x || y;
}

template <class NT>
auto point_keeps(const Point& p, const Point& a, const Point& b, const NT& c2) {
  const NT dx = NT(b.x) - NT(a.x), dy = NT(b.y) - NT(a.y);
  const NT ex = NT(p.x) - NT(a.x), ey = NT(p.y) - NT(a.y);
  const NT fx = NT(p.x) - NT(b.x), fy = NT(p.y) - NT(b.y);
  const NT along = dx * ex + dy * ey, length2 = dx * dx + dy * dy, cross = dx * ey - dy * ex;
  return both(both(ex * ex + ey * ey >= c2, fx * fx + fy * fy >= c2),
              either(cross * cross >= c2 * length2, either(along <= NT(0), along >= length2)));
}

// Are the closed segments ab and pq, which do not meet, at least sqrt(c2) apart? Then their
// distance is the least of the four endpoint-to-segment distances.
template <class NT>
auto segments_keep(const Point& a, const Point& b, const Point& p, const Point& q, const NT& c2) {
  return both(both(point_keeps(a, p, q, c2), point_keeps(b, p, q, c2)),
              both(point_keeps(p, a, b, c2), point_keeps(q, a, b, c2)));
}

}  // namespace

// Interval arithmetic decides almost always; GMP rationals when it cannot.
bool keeps_clearance(const Point& a, const Point& b, const Point& p, const Point& q, double c) {
  if (segments_touch(a, b, p, q)) return false;
  {
    using Interval = CGAL::Interval_nt<false>;
    CGAL::Protect_FPU_rounding<true> upward;
    const CGAL::Uncertain<bool> keep = segments_keep(a, b, p, q, Interval(c) * Interval(c));
    if (CGAL::is_certain(keep)) return CGAL::get_certain(keep);
  }
  return segments_keep(a, b, p, q, CGAL::Gmpq(c) * CGAL::Gmpq(c));
}

namespace {

// Exact certificate: every boundary edge of the region keeps at least the clearance from the
// obstacle, so (the obstacle being inside) the region contains the whole open offset.
bool certified(const std::vector<Region>& regions, const std::vector<Point>& poly, double c) {
  // The obstacle's edges as boxes; a point obstacle is one degenerate box.
  std::vector<Box> obstacle_boxes;
  const size_t m = poly.size();
  for (size_t i = 0; m >= 2 && i < (m == 2 ? 1 : m); ++i) {
    const Point& a = poly[i];
    const Point& b = poly[(i + 1) % m];
    obstacle_boxes.push_back(
        Box{{std::min(a.x, b.x), std::min(a.y, b.y)}, {std::max(a.x, b.x), std::max(a.y, b.y)}});
  }
  if (m == 1) obstacle_boxes.push_back(Box{poly[0], poly[0]});
  auto check_ring = [&](const std::vector<Point>& ring) {
    for (size_t i = 0; i < ring.size(); ++i) {
      const Point& a = ring[i];
      const Point& b = ring[(i + 1) % ring.size()];
      for (size_t e = 0; e < obstacle_boxes.size(); ++e) {
        const Box& bx = obstacle_boxes[e];
        if (std::min(a.x, b.x) - bx.max.x > 2 * c || bx.min.x - std::max(a.x, b.x) > 2 * c ||
            std::min(a.y, b.y) - bx.max.y > 2 * c || bx.min.y - std::max(a.y, b.y) > 2 * c)
          continue;  // farther than 2c apart even after rounding of these subtractions
        const Point& p = m == 1 ? poly[0] : poly[e];
        const Point& q = m == 1 ? poly[0] : poly[(e + 1) % m];
        if (!clearly_apart(a, b, p, q, c) && !keeps_clearance(a, b, p, q, c)) return false;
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

// The convex hull of a polygon (exact orientation; collinear points dropped), counter-clockwise.
std::vector<Point> convex_hull(std::vector<Point> pts) {
  std::sort(pts.begin(), pts.end(),
            [](const Point& a, const Point& b) { return a.x < b.x || (a.x == b.x && a.y < b.y); });
  pts.erase(std::unique(pts.begin(), pts.end()), pts.end());
  if (pts.size() < 3) return pts;
  std::vector<Point> hull(2 * pts.size());
  size_t k = 0;
  for (size_t i = 0; i < pts.size(); ++i) {
    while (k >= 2 && orient(hull[k - 2], hull[k - 1], pts[i]) <= 0) --k;
    hull[k++] = pts[i];
  }
  for (size_t i = pts.size() - 1, t = k + 1; i-- > 0;) {
    while (k >= t && orient(hull[k - 2], hull[k - 1], pts[i]) <= 0) --k;
    hull[k++] = pts[i];
  }
  hull.resize(k - 1);
  return hull;
}

// When the exact offset of a non-convex polygon cannot be rounded and certified (nearly
// collinear vertices, micro-edges, notches far below the scene's resolution), the region of its
// convex hull, whose construction needs no Boolean operation and no rounding of constructed
// vertices. It contains the polygon's offset, so every path it allows is safe; it forbids the
// polygon's notches too. Its margin grows until the certificate holds, which it does once the
// margin dominates every rounding (the loop is bounded: the last margin is the clearance itself).
std::vector<Region> fallback_regions(const ObstacleShape& o, const Arcs& arcs, double margin) {
  const std::vector<Point> hull = convex_hull(o.polygon);
  const double c = o.clearance + arcs.band;
  for (int attempt = 0; attempt < 40; ++attempt, margin *= 4) {
    const double m = attempt == 39 ? std::max(margin, c) : margin;
    std::vector<Region> regions = convex_region(hull, c, arcs, m);
    if (!certified(regions, o.polygon, o.clearance)) continue;
    for (Region& r : regions) r.hull = true;
    return regions;
  }
  throw std::logic_error(
      "C-space invariant: the convex fallback region of an obstacle could not "
      "be certified");
}

}  // namespace

namespace {
// The regions of one obstacle: its offset by the clearance plus the band, certified against the
// clearance alone.
std::vector<Region> obstacle_regions(const ObstacleShape& o, const Arcs& arcs, double magnitude,
                                     int index) {
  std::vector<Region> regions;
  const double c = o.clearance + arcs.band;
  if (c == 0) {
    if (o.polygon.size() < 3)
      throw std::invalid_argument("clearance 0 needs a polygon of 3+ vertices");
    regions.push_back(Region{o.polygon, {}, -1});
  } else {
    // The margin covers double rounding at the scene's magnitude, not at the clearance's: eight
    // ulps of it to start with, grown until the exact certificate holds, but never beyond the
    // contract's allowance of 1e-9 of the magnitude; past that, the convex-hull fallback.
    const double first = (magnitude + c) * std::ldexp(1.0, -49);
    const double allowance = 1e-9 * (magnitude + c);
    bool ok = false;
    for (double margin = first; margin <= allowance && !ok; margin *= 256) {
      try {
        regions = is_convex(o.polygon) ? convex_region(o.polygon, c, arcs, margin)
                                       : union_region(o.polygon, c, arcs, margin);
        ok = certified(regions, o.polygon, o.clearance);
      } catch (const RoundingFailed&) {
        ok = false;
      }
    }
    if (!ok) regions = fallback_regions(o, arcs, first);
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

Arcs arcs_of(const CSpace::Impl& cs) {
  return Arcs{cs.max_arc, cs.band, std::ldexp(cs.magnitude, -40)};
}

// Appends the regions of `obstacles` (numbered from `first`) to `cs.regions`, in obstacle order.
// Obstacles are independent and each builds its own CGAL objects (CGAL keeps distinct objects
// apart across threads), so a second thread takes every other one; the regions and a failure
// are kept per obstacle, so the result, or the first obstacle's exception, is the one-thread one.
void add_obstacle_regions(CSpace::Impl& cs, const std::vector<ObstacleShape>& obstacles,
                          int first) {
  const size_t n = obstacles.size();
  std::vector<std::vector<Region>> regions(n);
  std::vector<std::exception_ptr> failed(n);
  const Arcs arcs = arcs_of(cs);
  auto build = [&](size_t from, size_t step) {
    for (size_t i = from; i < n; i += step) try {
        regions[i] =
            obstacle_regions(obstacles[i], arcs, cs.magnitude, first + static_cast<int>(i));
      } catch (...) {
        failed[i] = std::current_exception();
      }
  };
  constexpr size_t kObstaclesForThreads = 8;  // below, a thread costs more than it saves
  if (n < kObstaclesForThreads) {
    build(0, 1);
  } else {
    auto second = std::async(std::launch::async, build, 1, 2);
    build(0, 2);
    second.get();
  }
  for (size_t i = 0; i < n; ++i) {
    if (failed[i]) std::rethrow_exception(failed[i]);
    for (auto& r : regions[i]) cs.regions.push_back(std::move(r));
  }
}
}  // namespace

CSpace::CSpace(std::unique_ptr<Impl> impl) : impl_(std::move(impl)) {}

CSpace::CSpace(const std::vector<ObstacleShape>& given, const CSpaceOptions& options)
    : impl_(std::make_unique<Impl>()) {
  if (!(options.max_arc_angle_deg >= 0.1 && options.max_arc_angle_deg <= 180))
    throw std::invalid_argument("CSpace: max_arc_angle_deg must be in [0.1, 180]");
  if (!(options.margin >= 0 && options.margin <= 1e15))
    throw std::invalid_argument("CSpace: margin must be finite, >= 0 and at most 1e15");
  const std::vector<ObstacleShape> obstacles = checked_shapes(given);
  impl_->workspace = options.workspace;
  impl_->max_arc = options.max_arc_angle_deg * kPi / 180.0;
  impl_->band = options.margin;
  impl_->magnitude = max_coordinate(obstacles, 0);
  impl_->obstacle_count = static_cast<int>(obstacles.size());
  add_obstacle_regions(*impl_, obstacles, 0);
  impl_->build_index();
}

CSpace CSpace::with_extra_obstacles(const std::vector<ObstacleShape>& given) const {
  const std::vector<ObstacleShape> extra = checked_shapes(given);
  auto m = std::make_unique<Impl>();
  m->workspace = impl_->workspace;
  m->max_arc = impl_->max_arc;
  m->band = impl_->band;
  m->magnitude = max_coordinate(extra, impl_->magnitude);
  m->regions = impl_->regions;
  m->obstacle_count = impl_->obstacle_count + static_cast<int>(extra.size());
  add_obstacle_regions(*m, extra, impl_->obstacle_count);
  m->build_index();
  return CSpace(std::move(m));
}

CSpace CSpace::restricted_to(const Box& window) const {
  auto m = std::make_unique<Impl>();
  m->workspace = impl_->workspace;
  m->max_arc = impl_->max_arc;
  m->band = impl_->band;
  m->magnitude = impl_->magnitude;
  m->obstacle_count = impl_->obstacle_count;
  for (size_t i = 0; i < impl_->regions.size(); ++i) {
    const Box& b = impl_->region_box[i];
    if (b.min.x <= window.max.x && window.min.x <= b.max.x && b.min.y <= window.max.y &&
        window.min.y <= b.max.y)
      m->regions.push_back(impl_->regions[i]);
  }
  m->build_index();
  return CSpace(std::move(m));
}

namespace {

// Does `o` keep at least sqrt(c2) from every segment of `path` (a one-point path: from its
// point)? NT as for point_keeps.
template <class NT>
auto keeps_from_path(const Point& o, const Polyline& path, const NT& c2) {
  auto keep = point_keeps(o, path[0], path[path.size() > 1], c2);
  for (size_t i = 2; i < path.size(); ++i)
    keep = both(keep, point_keeps(o, path[i - 1], path[i], c2));
  return keep;
}

// The least of two squared distances: an interval's own min, or the exact one.
CGAL::Interval_nt<false> least(const CGAL::Interval_nt<false>& a,
                               const CGAL::Interval_nt<false>& b) {
  return CGAL::min(a, b);
}
CGAL::Gmpq least(const CGAL::Gmpq& a, const CGAL::Gmpq& b) {
  return a < b ? a : b;
}

// Is `o` closer to `path` than sqrt(c2), c2 made by square(limit) and, for disturbs, cut to
// o's squared distance from the path's first point? Intervals decide almost always (a resting
// object is rarely within rounding of the interference distance); GMP rationals when they
// cannot.
template <class Limit>
bool closer_to_path(const Point& o, const Polyline& path, Limit&& limit2) {
  {
    using Interval = CGAL::Interval_nt<false>;
    CGAL::Protect_FPU_rounding<true> upward;
    const CGAL::Uncertain<bool> keep = keeps_from_path(o, path, limit2(Interval()));
    if (CGAL::is_certain(keep)) return !CGAL::get_certain(keep);
  }
  return !keeps_from_path(o, path, limit2(CGAL::Gmpq()));
}

}  // namespace

bool closer_than(const Point& o, const Polyline& path, double limit) {
  return closer_to_path(o, path, [&](auto zero) {
    using NT = decltype(zero);
    return NT(limit) * NT(limit);
  });
}

bool disturbs(const Point& o, const Polyline& path, double limit) {
  return closer_to_path(o, path, [&](auto zero) {
    using NT = decltype(zero);
    const NT dx = NT(o.x) - NT(path.front().x), dy = NT(o.y) - NT(path.front().y);
    return least(NT(limit) * NT(limit), dx * dx + dy * dy);
  });
}

}  // namespace nanoplan::geometry
