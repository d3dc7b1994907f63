// Differential tests: the indexed query against brute force, the reduced visibility graph
// against the naive all-pairs graph, and answers unchanged by translation and rotation.
#include "support/exact_distance.hpp"

#include <nanoplan/geometry/cspace.hpp>
#include <nanoplan/geometry/paths.hpp>
#include <nanoplan/scenes/degenerate.hpp>
#include <nanoplan/scenes/generate.hpp>

#include <gmpxx.h>
#include <gtest/gtest.h>

#include <array>
#include <cstdio>

#include <random>

using namespace nanoplan;
using namespace nanoplan::geometry;

namespace {
Scene scene(const char* layout, int objects, int obstacles, std::uint64_t seed) {
  GenerateOptions g = default_generate_options();
  g.layout = layout, g.objects = objects, g.obstacles = obstacles, g.seed = seed;
  return generate_scene(g);
}

std::vector<ObstacleShape> obstacle_shapes(const Scene& s) {
  std::vector<ObstacleShape> shapes;
  for (const auto& o : s.obstacles) shapes.push_back({o.polygon, o.clearance});
  return shapes;
}
}  // namespace

TEST(Oracle, IndexedQueryAgreesWithBruteForceOnRandomSegments) {
  Scene s = scene("uniform", 40, 30, 7);
  CSpace cs(obstacle_shapes(s), default_cspace_options());
  std::mt19937_64 rng(11);
  std::uniform_real_distribution<double> u(-50, 900);
  int blocked = 0;
  for (int i = 0; i < 100000; ++i) {
    Point p{u(rng), u(rng)}, q{u(rng), u(rng)};
    bool fast = cs.segment_is_safe(p, q);
    ASSERT_EQ(fast, cs.segment_is_safe_brute_force(p, q))
        << p.x << "," << p.y << " " << q.x << "," << q.y;
    blocked += !fast;
  }
  EXPECT_GT(blocked, 10000);  // the scene is not trivially empty
  EXPECT_LT(blocked, 95000);
}

// The hinted query gives the plain query's answer: many segments from a few points (where the
// hint's edges decide most blocked ones), and a hint carried over from another C-space.
TEST(Oracle, HintedQueryAgreesWithThePlainOne) {
  Scene s = scene("uniform", 40, 60, 9);
  CSpace cs(obstacle_shapes(s), default_cspace_options());
  CSpace other(obstacle_shapes(scene("uniform", 40, 60, 10)), default_cspace_options());
  std::mt19937_64 rng(12);
  std::uniform_real_distribution<double> u(-50, 1200);
  int blocked = 0, remembered = 0;
  for (int source = 0; source < 40; ++source) {
    const Point p{u(rng), u(rng)};
    BlockingHint hint, foreign;
    for (int i = 0; i < 500; ++i) {
      const Point q{u(rng), u(rng)};
      const bool plain = cs.segment_is_safe(p, q);
      ASSERT_EQ(plain, cs.segment_is_safe(p, q, hint))
          << p.x << "," << p.y << " " << q.x << "," << q.y;
      ASSERT_EQ(other.segment_is_safe(p, q), other.segment_is_safe(p, q, foreign));
      ASSERT_EQ(plain, cs.segment_is_safe(q, p, foreign));  // cs with other's edges in the hint
      if (i % 50 == 0) {
        ASSERT_EQ(plain, cs.segment_is_safe_brute_force(p, q));
      }
      blocked += !plain;
    }
    remembered += hint.count;
  }
  EXPECT_GT(blocked, 2000);
  EXPECT_LT(blocked, 18000);
  EXPECT_GT(remembered, 40);  // blocked segments left their edges in the hints
}

// A C-space cut to a window answers like the whole one for segments inside the window (the
// planner's local reroutes rely on it), never blocks what the whole one lets through, and holds
// fewer regions than the whole one.
TEST(Oracle, RestrictedCSpaceAgreesInsideItsWindow) {
  Scene s = scene("uniform", 40, 30, 7);
  CSpace cs(obstacle_shapes(s), default_cspace_options());
  std::mt19937_64 rng(13);
  std::uniform_real_distribution<double> u(-50, 900), side(20, 300);
  int inside_blocked = 0, outside_differs = 0;
  for (int w = 0; w < 40; ++w) {
    const Point lo{u(rng), u(rng)};
    const Box window{lo, {lo.x + side(rng), lo.y + side(rng)}};
    const CSpace near = cs.restricted_to(window);
    EXPECT_LT(near.regions().size(), cs.regions().size());
    std::uniform_real_distribution<double> in_x(window.min.x, window.max.x),
        in_y(window.min.y, window.max.y);
    for (int i = 0; i < 2000; ++i) {
      const Point p{in_x(rng), in_y(rng)}, q{in_x(rng), in_y(rng)};
      const bool safe = cs.segment_is_safe(p, q);
      ASSERT_EQ(near.segment_is_safe(p, q), safe) << w << " " << i;
      ASSERT_EQ(near.point_is_free(p), cs.point_is_free(p)) << w << " " << i;
      inside_blocked += !safe;
      const Point far{u(rng), u(rng)};
      const bool whole = cs.segment_is_safe(p, far), cut = near.segment_is_safe(p, far);
      ASSERT_TRUE(cut || !whole) << w << " " << i;
      outside_differs += cut != whole;
    }
  }
  EXPECT_GT(inside_blocked, 5000);
  EXPECT_GT(outside_differs, 1000);
}

TEST(Oracle, IndexedQueryAgreesWithBruteForceOnAdversarialSegments) {
  // Endpoints on region vertices, on region edges, and on the lines through them.
  Scene s = scene("uniform", 20, 25, 3);
  s.obstacles.push_back(Obstacle{"grid", 0, {{100, 100}, {110, 100}, {110, 110}, {100, 110}}});
  s.obstacles.push_back(Obstacle{"grid2", 0, {{110, 100}, {120, 100}, {120, 110}, {110, 110}}});
  CSpace cs(obstacle_shapes(s), default_cspace_options());
  std::vector<Point> special;
  for (const auto& r : cs.regions()) {
    for (size_t i = 0; i < r.outer.size(); ++i) {
      const Point &a = r.outer[i], &b = r.outer[(i + 1) % r.outer.size()];
      special.push_back(a);
      special.push_back(
          Point{(a.x + b.x) / 2, (a.y + b.y) / 2});            // on (or a rounding off) the edge
      special.push_back(Point{2 * b.x - a.x, 2 * b.y - a.y});  // on the edge's line, beyond
    }
  }
  std::mt19937_64 rng(5);
  for (int i = 0; i < 10000; ++i) {
    const Point& p = special[rng() % special.size()];
    const Point& q = special[rng() % special.size()];
    ASSERT_EQ(cs.segment_is_safe(p, q), cs.segment_is_safe_brute_force(p, q))
        << p.x << "," << p.y << " " << q.x << "," << q.y;
  }
}

namespace {
// Exact point-in-region by crossing parity over every ring, with GMP rationals: strictly inside
// (on an edge counts as outside, as in the contract).
int exact_orient(const Point& a, const Point& b, const Point& c) {
  const mpq_class d = (mpq_class(b.x) - a.x) * (mpq_class(c.y) - a.y) -
                      (mpq_class(b.y) - a.y) * (mpq_class(c.x) - a.x);
  return sgn(d);
}
bool exactly_free(const CSpace& cs, const Point& p) {
  for (const Region& r : cs.regions()) {
    double x0 = INFINITY, y0 = INFINITY, x1 = -INFINITY, y1 = -INFINITY;
    for (const Point& v : r.outer)
      x0 = std::min(x0, v.x), y0 = std::min(y0, v.y), x1 = std::max(x1, v.x),
      y1 = std::max(y1, v.y);
    if (p.x < x0 || p.x > x1 || p.y < y0 || p.y > y1) continue;  // outside its box: not inside
    bool inside = false;
    std::vector<const std::vector<Point>*> rings{&r.outer};
    for (const auto& h : r.holes) rings.push_back(&h);
    for (const auto* ring : rings)
      for (size_t i = 0; i < ring->size(); ++i) {
        const Point &a = (*ring)[i], &c = (*ring)[(i + 1) % ring->size()];
        const int o = exact_orient(a, c, p);
        if (o == 0 && std::min(a.x, c.x) <= p.x && p.x <= std::max(a.x, c.x) &&
            std::min(a.y, c.y) <= p.y && p.y <= std::max(a.y, c.y))
          return true;  // on the boundary: free
        if ((a.y > p.y) != (c.y > p.y) && ((c.y > a.y && o > 0) || (c.y < a.y && o < 0)))
          inside = !inside;
      }
    if (inside) return false;
  }
  return true;
}
}  // namespace

// The point query, which walks a large region's grid row instead of its whole ring, against
// exact parity over every ring: random points, region vertices and edge midpoints.
TEST(Oracle, PointQueryAgreesWithExactParityOnLargeRegions) {
  Scene s = scene("cups", 10, 8, 4);
  s.obstacles.push_back(Obstacle{"dot", 7, {{300, 300}}});
  CSpaceOptions co;
  co.max_arc_angle_deg = 1;  // hundreds of edges per region: the grid path
  const CSpace cs(obstacle_shapes(s), co);
  size_t largest = 0;
  std::vector<Point> special;
  for (const Region& r : cs.regions()) {
    largest = std::max(largest, r.outer.size());
    for (size_t i = 0; i < r.outer.size(); ++i) {
      const Point &a = r.outer[i], &b = r.outer[(i + 1) % r.outer.size()];
      special.push_back(a), special.push_back(Point{(a.x + b.x) / 2, (a.y + b.y) / 2});
    }
  }
  ASSERT_GT(largest, 200u);
  std::mt19937_64 rng(8);
  std::uniform_real_distribution<double> u(-50, 900);
  int inside = 0;
  for (int i = 0; i < 6000; ++i) {
    const Point p = i % 2 ? Point{u(rng), u(rng)} : special[rng() % special.size()];
    const bool free = cs.point_is_free(p);
    ASSERT_EQ(free, exactly_free(cs, p)) << p.x << "," << p.y;
    inside += !free;
  }
  EXPECT_GT(inside, 300);
}

TEST(Oracle, ReducedVisibilityGraphFindsTheNaiveShortestPaths) {
  for (std::uint64_t seed = 1; seed <= 4; ++seed) {
    Scene s = scene(seed % 2 ? "uniform" : "cups", 6, 6, seed);
    CSpace cs(obstacle_shapes(s), default_cspace_options());
    VisibilityGraph g(cs);
    std::vector<Point> targets;
    for (const auto& o : s.objects) targets.push_back(o.at);
    for (const auto& d : s.destinations) {
      auto found = g.shortest_paths(d.at, targets);
      for (size_t k = 0; k < targets.size(); ++k) {
        auto naive = naive_shortest_path(cs, targets[k], d.at);
        ASSERT_EQ(found[k].has_value(), naive.has_value());
        if (!naive) continue;
        EXPECT_NEAR(found[k]->length, path_length(*naive), 1e-9 * (1 + found[k]->length))
            << "seed " << seed;
        EXPECT_TRUE(cs.path_is_safe(found[k]->path));
        EXPECT_EQ(found[k]->path.front(), targets[k]);
        EXPECT_EQ(found[k]->path.back(), d.at);
      }
    }
  }
}

TEST(Oracle, AnswersSurviveIntegerTranslationAndQuarterTurns) {
  Scene s = scene("uniform", 20, 12, 9);
  auto shapes = obstacle_shapes(s);
  CSpace base(shapes, default_cspace_options());
  auto moved = shapes;
  for (auto& sh : moved)
    for (auto& p : sh.polygon) p = Point{-p.y + 1024, p.x - 2048};  // exact in doubles
  CSpace turned(moved, default_cspace_options());
  std::mt19937_64 rng(2);
  std::uniform_real_distribution<double> u(0, 800);
  int differ = 0;
  for (int i = 0; i < 20000; ++i) {
    Point p{std::round(u(rng) * 8) / 8, std::round(u(rng) * 8) / 8},
        q{std::round(u(rng) * 8) / 8, std::round(u(rng) * 8) / 8};
    auto t = [](const Point& a) { return Point{-a.y + 1024, a.x - 2048}; };
    differ += base.segment_is_safe(p, q) != turned.segment_is_safe(t(p), t(q));
  }
  // The tangent-segment approximation is rebuilt from rotated normals; rounding may differ by an
  // ulp near a boundary, never more than a handful of grazing segments in 20000.
  EXPECT_LE(differ, 5);
}

TEST(Prm, FindsASafePathThroughTheCorridorReproducibly) {
  Scene s = scene("corridor", 6, -1, 4);
  CSpace cs(obstacle_shapes(s), default_cspace_options());
  std::vector<Point> targets;
  for (const auto& o : s.objects) targets.push_back(o.at);
  PrmOptions po = default_prm_options();
  auto a = prm_path(cs, s.destinations[0].at, targets, po);
  auto b = prm_path(cs, s.destinations[0].at, targets, po);
  ASSERT_TRUE(a.has_value());
  ASSERT_TRUE(b.has_value());
  EXPECT_TRUE(cs.path_is_safe(a->path));
  EXPECT_EQ(a->path.size(), b->path.size());
  EXPECT_EQ(a->length, b->length);
  po.max_samples = 1;
  po.initial_radius = 1e-3;
  EXPECT_FALSE(prm_path(cs, s.destinations[0].at, targets, po).has_value());  // gives up
}

namespace {

// Exact squared distance from p to the obstacle (0 inside a polygon), in GMP rationals.
mpq_class exact_sqdist(const Point& p, const std::vector<Point>& poly) {
  auto sq = [](const mpq_class& v) { return mpq_class(v * v); };
  const mpq_class px(p.x), py(p.y);
  auto to_segment = [&](const Point& a, const Point& b) {
    const mpq_class ax(a.x), ay(a.y), dx = mpq_class(b.x) - ax, dy = mpq_class(b.y) - ay;
    const mpq_class len2 = dx * dx + dy * dy;
    mpq_class t = len2 == 0 ? mpq_class(0) : mpq_class(((px - ax) * dx + (py - ay) * dy) / len2);
    if (t < 0) t = 0;
    if (t > 1) t = 1;
    return mpq_class(sq(px - ax - t * dx) + sq(py - ay - t * dy));
  };
  const size_t n = poly.size();
  if (n == 1) return to_segment(poly[0], poly[0]);
  mpq_class best = to_segment(poly[0], poly[1 % n]);
  for (size_t i = 1; i < (n == 2 ? 1 : n); ++i) {
    const mpq_class d = to_segment(poly[i], poly[(i + 1) % n]);
    if (d < best) best = d;
  }
  if (n >= 3) {  // crossing number, exactly
    bool inside = false;
    for (size_t i = 0; i < n; ++i) {
      const Point &a = poly[i], &b = poly[(i + 1) % n];
      if ((a.y > p.y) != (b.y > p.y)) {
        const mpq_class x =
            mpq_class(a.x) + (py - a.y) * (mpq_class(b.x) - a.x) / (mpq_class(b.y) - a.y);
        if (x > px) inside = !inside;
      }
    }
    if (inside) return 0;
  }
  return best;
}

// The convex hull by Andrew's monotone chain, orientations in rationals.
std::vector<Point> exact_hull(std::vector<Point> pts) {
  auto cross = [](const Point& o, const Point& a, const Point& b) {
    return sgn((mpq_class(a.x) - o.x) * (mpq_class(b.y) - o.y) -
               (mpq_class(a.y) - o.y) * (mpq_class(b.x) - o.x));
  };
  std::sort(pts.begin(), pts.end(),
            [](const Point& a, const Point& b) { return a.x < b.x || (a.x == b.x && a.y < b.y); });
  std::vector<Point> h;
  for (int pass = 0; pass < 2; ++pass) {
    const size_t base = h.size();
    for (const Point& p : pts) {
      while (h.size() >= base + 2 && cross(h[h.size() - 2], h.back(), p) <= 0) h.pop_back();
      h.push_back(p);
    }
    h.pop_back();
    std::reverse(pts.begin(), pts.end());
  }
  return h;
}

}  // namespace

// The C-space against the exact offset, one obstacle at a time: no point closer than the clearance
// is free; every point farther than the arc bound (c / cos(half the arc angle)) plus a relative
// 1e-9 of the magnitude is free, unless the region is the documented convex-hull fallback; every
// region vertex lies between the two. Degenerate and random polygons alike.
TEST(Oracle, EveryRegionContainsTheExactOffsetAndStaysWithinTheArcBound) {
  std::mt19937_64 rng(17);
  std::uniform_real_distribution<double> unit(0, 1);
  int inner = 0, outer = 0, vertices = 0, obstacles = 0, hulls = 0;
#if defined(__SANITIZE_ADDRESS__)
  const std::uint64_t seeds = 40;  // the sanitizer build is about ten times slower
#else
  const std::uint64_t seeds = 250;
#endif
  for (std::uint64_t seed = 1; seed <= seeds; ++seed) {
    const Scene s = degenerate_scene(seed);
    for (const Obstacle& o : s.obstacles) {
      if (!(o.clearance > 1e-200)) continue;  // subnormal clearances: no room to sample
      CSpaceOptions co;
      co.max_arc_angle_deg = s.options.max_arc_angle_deg;
      const CSpace cs({{o.polygon, o.clearance}}, co);
      ++obstacles;
      bool hull = false;
      for (const Region& r : cs.regions()) hull = hull || r.hull;
      hulls += hull;
      double mag = 0;
      for (const Point& v : o.polygon) mag = std::max({mag, std::fabs(v.x), std::fabs(v.y)});
      const double half = co.max_arc_angle_deg * kPi / 360;
      const double bound = o.clearance / std::cos(half) + 1e-9 * mag + 4 * o.clearance * 1e-15;
      const mpq_class c2 = mpq_class(o.clearance) * o.clearance, b2 = mpq_class(bound) * bound;
      for (int k = 0; k < 60; ++k) {
        const size_t i = static_cast<size_t>(rng() % o.polygon.size());
        const Point a = o.polygon[i], b = o.polygon[(i + 1) % o.polygon.size()];
        const double t = unit(rng), ang = 2 * kPi * unit(rng), r = o.clearance * 1.6 * unit(rng);
        const Point p{a.x + t * (b.x - a.x) + r * std::cos(ang),
                      a.y + t * (b.y - a.y) + r * std::sin(ang)};
        const mpq_class d2 = exact_sqdist(p, o.polygon);
        if (d2 < c2) {
          ASSERT_FALSE(cs.point_is_free(p))
              << "seed " << seed << ": a point closer than the clearance is free";
          ++inner;
        } else if (d2 > b2 && !hull) {
          ASSERT_TRUE(cs.point_is_free(p)) << "seed " << seed << " obstacle " << o.id
                                           << ": a point beyond the arc bound is forbidden";
          ++outer;
        }
      }
      const std::vector<Point> hull_ring = exact_hull(o.polygon);
      for (const Region& r : cs.regions())
        for (size_t k = 0, stride = std::max<size_t>(1, r.outer.size() / 100); k < r.outer.size();
             k += stride) {
          const Point& v = r.outer[k];
          const mpq_class d2 = exact_sqdist(v, o.polygon);
          ASSERT_GE(d2, c2) << "seed " << seed << ": a region vertex inside the clearance";
          // The exact construction stays within the arc bound of the obstacle, the fallback
          // within the arc bound of its convex hull.
          ASSERT_LE(hull ? exact_sqdist(v, hull_ring) : d2, b2)
              << "seed " << seed << " obstacle " << o.id << (hull ? " (hull)" : "")
              << ": a region vertex beyond the arc bound";
          ++vertices;
        }
    }
  }
  EXPECT_GT(inner, int(seeds) * 10);
  EXPECT_GT(outer, int(seeds) * 2);
  EXPECT_GT(vertices, int(seeds) * 20);
  EXPECT_LT(hulls, obstacles / 10);  // the fallback stays the exception
  std::printf("%d obstacles (%d hull fallbacks), %d inner, %d outer points, %d vertices\n",
              obstacles, hulls, inner, outer, vertices);
}

// The margin option's regions: still certified against the clearance (no point closer is free,
// no edge inside it), reaching the margin beyond it (every edge at least clearance + margin/4
// away, up to rounding), within the band's bound (points beyond clearance + margin, or the
// tangent bound where the band is too thin for chords, are free), and with fewer vertices than
// the plain offset.
TEST(Oracle, MarginRegionsKeepTheClearanceAndStayInTheirBand) {
  std::mt19937_64 rng(29);
  std::uniform_real_distribution<double> unit(0, 1);
  int inner = 0, outer = 0, vertices = 0, hulls = 0;
  size_t plain_vertices = 0, band_vertices = 0;
  const std::uint64_t seeds = 60;
  for (std::uint64_t seed = 1; seed <= seeds; ++seed) {
    const Scene s = degenerate_scene(seed);
    for (const Obstacle& o : s.obstacles) {
      if (!(o.clearance > 1e-200)) continue;
      double mag = 0;
      for (const Point& v : o.polygon) mag = std::max({mag, std::fabs(v.x), std::fabs(v.y)});
      const double m = o.clearance * std::array<double, 4>{0.01, 0.2, 0.5, 3}[seed % 4];
      CSpaceOptions co;
      const CSpace plain({{o.polygon, o.clearance}}, co);
      co.margin = m;
      const CSpace cs({{o.polygon, o.clearance}}, co);
      bool hull = false;
      for (const Region& r : cs.regions()) hull = hull || r.hull, band_vertices += r.outer.size();
      for (const Region& r : plain.regions()) plain_vertices += r.outer.size();
      hulls += hull;
      const double c = o.clearance, slack = 1e-9 * mag + 4 * (c + m) * 1e-15;
      const double bound = (c + m) / std::cos(kPi / 16) + slack;  // tangents at 22.5 degrees
      const mpq_class c2 = mpq_class(c) * c, b2 = mpq_class(bound) * bound;
      const mpq_class near = mpq_class(std::max(0.0, c + m / 4 - slack));
      for (int k = 0; k < 60; ++k) {
        const size_t i = static_cast<size_t>(rng() % o.polygon.size());
        const Point a = o.polygon[i], b = o.polygon[(i + 1) % o.polygon.size()];
        const double t = unit(rng), ang = 2 * kPi * unit(rng), r = (c + m) * 1.4 * unit(rng);
        const Point p{a.x + t * (b.x - a.x) + r * std::cos(ang),
                      a.y + t * (b.y - a.y) + r * std::sin(ang)};
        const mpq_class d2 = exact_sqdist(p, o.polygon);
        if (d2 < c2) {
          ASSERT_FALSE(cs.point_is_free(p)) << "seed " << seed << ": closer than the clearance";
          ++inner;
        } else if (d2 > b2 && !hull) {
          ASSERT_TRUE(cs.point_is_free(p)) << "seed " << seed << ": beyond the band is forbidden";
          ++outer;
        }
      }
      for (const Region& r : cs.regions())
        for (size_t k = 0; k < r.outer.size(); ++k) {
          const Point &v = r.outer[k], &w = r.outer[(k + 1) % r.outer.size()];
          const mpq_class d2 = test::sqdist_segment_obstacle(v, w, o.polygon);
          ASSERT_GE(d2, c2) << "seed " << seed << ": a region edge inside the clearance";
          if (!hull) {
            ASSERT_GE(d2, near * near) << "seed " << seed << ": an edge short of the margin";
          }
          ++vertices;
        }
    }
  }
  EXPECT_GT(inner, int(seeds) * 10);
  EXPECT_GT(outer, int(seeds) * 2);
  EXPECT_GT(vertices, int(seeds) * 20);
  EXPECT_LT(hulls, vertices / 100);
  EXPECT_LT(band_vertices, plain_vertices);
}

// A box the shadows hide holds no point a safe segment reaches: its corners, random points in
// it and on its sides, and the scene's own objects in it, each against the brute-force query.
// Shadows from the scene's destinations (as the planner asks) and from region vertices (paths
// along the boundary); boxes around objects, around pairs of them, of zero width, and random.
TEST(Oracle, HiddenBoxesHoldNoSafeSegment) {
  std::mt19937_64 rng(31);
  std::uniform_real_distribution<double> unit(0, 1);
  long hidden = 0, boxes = 0, checked = 0;
  auto check_scene = [&](const Scene& s, const std::string& name) {
    std::vector<ObstacleShape> shapes;
    for (const auto& o : s.obstacles) shapes.push_back({o.polygon, o.clearance});
    CSpaceOptions co;
    co.max_arc_angle_deg = std::max(s.options.max_arc_angle_deg, 5.0);
    co.workspace = s.workspace;
    const CSpace cs(shapes, co);
    std::vector<Point> sources;
    for (const auto& d : s.destinations) sources.push_back(d.at);
    for (const Region& r : cs.regions())
      for (size_t k = 0; k < r.outer.size(); k += 7) sources.push_back(r.outer[k]);
    std::vector<Point> sites;
    for (const auto& o : s.objects) sites.push_back(o.at);
    for (size_t i = 0; i < sources.size() && i < 60; ++i) {
      const Point from = sources[i];
      const Shadows shadows = cs.shadows_near(from);
      ASSERT_GE(shadows.count, 0);
      ASSERT_TRUE(shadows.from == from);
      for (int b = 0; b < 40 && !sites.empty(); ++b) {
        const Point p = sites[rng() % sites.size()], q = sites[rng() % sites.size()];
        const double w = (unit(rng) < 0.3 ? 0 : unit(rng)) * (std::fabs(p.x - from.x) + 1e-300);
        Box box{{std::min(p.x, q.x), std::min(p.y, q.y)}, {std::max(p.x, q.x), std::max(p.y, q.y)}};
        if (b % 2) box = Box{{p.x - w, p.y}, {p.x + w, p.y + w}};
        ++boxes;
        const Box inverted{box.max, box.min}, endless{box.min, {HUGE_VAL, box.max.y}};
        if (box.min.x < box.max.x && box.min.y < box.max.y) {
          ASSERT_FALSE(cs.box_is_hidden(shadows, inverted)) << name;
        }
        ASSERT_FALSE(cs.box_is_hidden(shadows, endless)) << name;
        if (!cs.box_is_hidden(shadows, box)) continue;
        ++hidden;
        std::vector<Point> inside = {
            box.min, box.max, {box.min.x, box.max.y}, {box.max.x, box.min.y}};
        for (int k = 0; k < 12; ++k) {
          const double tx = unit(rng), ty = k % 3 == 0 ? 0 : unit(rng);
          inside.push_back(
              {box.min.x + tx * (box.max.x - box.min.x), box.min.y + ty * (box.max.y - box.min.y)});
        }
        for (const Point& o : sites)
          if (o.x >= box.min.x && o.x <= box.max.x && o.y >= box.min.y && o.y <= box.max.y)
            inside.push_back(o);
        for (const Point& x : inside) {
          const bool in_box =
              x.x >= box.min.x && x.x <= box.max.x && x.y >= box.min.y && x.y <= box.max.y;
          if (!in_box) continue;  // rounding of the interpolation
          ASSERT_FALSE(cs.segment_is_safe_brute_force(x, from))
              << name << ": a safe segment into a hidden box, from " << from.x << "," << from.y
              << " to " << x.x << "," << x.y;
          ++checked;
        }
      }
    }
  };
  for (const char* layout : {"cups", "corridor", "uniform"})
    for (std::uint64_t seed : {3, 4}) {
      GenerateOptions g = default_generate_options();
      g.layout = layout, g.objects = 300, g.obstacles = layout == std::string("uniform") ? 40 : 30;
      g.seed = seed;
      check_scene(generate_scene(g), std::string(layout) + " " + std::to_string(seed));
    }
  for (std::uint64_t seed = 1; seed <= 60; ++seed)
    check_scene(degenerate_scene(seed), "degenerate " + std::to_string(seed));
  EXPECT_GT(hidden, boxes / 20);  // the shadows do hide boxes
  EXPECT_GT(checked, hidden * 4);
  std::printf("%ld of %ld boxes hidden, %ld points checked\n", hidden, boxes, checked);
}
