// The C-space certificate's distance predicate (interval filter, then GMP) against a plain GMP
// rational computation of the squared distance, on segments built the way the construction
// builds them: offset edges a few ulps either side of the clearance, endpoints projecting onto
// the obstacle's vertices, points, crossings, tiny and huge magnitudes.
#include "cspace_impl.hpp"
#include "support/exact_distance.hpp"

#include <nanoplan/geometry/cspace.hpp>

#include <gtest/gtest.h>

#include <cmath>
#include <random>

using nanoplan::Point;
using nanoplan::geometry::keeps_clearance;

namespace {

using namespace nanoplan::test;

bool apart_by_brute_force(const Point& a, const Point& b, const Point& p, const Point& r,
                          double c) {
  return sqdist_segments(exact(a), exact(b), exact(p), exact(r)) >= mpq_class(c) * mpq_class(c);
}

Point nudge(Point p, int ulps) {
  for (int k = 0; k < std::abs(ulps); ++k)
    p = {std::nextafter(p.x, ulps > 0 ? 1e300 : -1e300),
         std::nextafter(p.y, ulps > 0 ? 1e300 : -1e300)};
  return p;
}

}  // namespace

TEST(Clearance, AgreesWithExactDistancesOnOffsetEdgesPointsAndCrossings) {
  std::mt19937_64 rng(11);
  std::uniform_real_distribution<double> u(-1, 1);
  int apart = 0, near = 0, exact_ties = 0;
  for (int k = 0; k < 40000; ++k) {
    const double scale = std::ldexp(1.0, static_cast<int>(rng() % 200) - 100);
    const Point p{u(rng) * scale, u(rng) * scale};
    Point r{u(rng) * scale, u(rng) * scale};
    if (k % 11 == 0) r = p;  // a point obstacle
    const double c = std::fabs(u(rng)) * scale + 1e-300;
    const double len = std::hypot(r.x - p.x, r.y - p.y);
    Point a, b;
    const int kind = k % 5;
    if (kind <= 2 && len > 0) {  // the edge offset by c, as the construction builds it
      const double nx = -(r.y - p.y) / len, ny = (r.x - p.x) / len;
      a = {p.x + c * nx, p.y + c * ny}, b = {r.x + c * nx, r.y + c * ny};
      const int ulps = static_cast<int>(rng() % 9) - 4;
      a = nudge(a, ulps), b = nudge(b, kind == 1 ? -ulps : ulps);
      if (kind == 2) b = a;           // an offset vertex alone
    } else if (kind == 3 && k % 2) {  // exact ties: integer points at an integer distance
      a = {3, 4}, b = {std::round(u(rng) * 8), 4}, r = {0, 0};
      const Point pts[] = {{0, 0}, {-2, 0}, {1, 0}};
      const Point& o = pts[rng() % 3];
      const bool hit = apart_by_brute_force(a, b, o, r, 4) != apart_by_brute_force(a, b, o, r, 4.5);
      exact_ties += hit;
      EXPECT_EQ(keeps_clearance(a, b, o, r, 4), apart_by_brute_force(a, b, o, r, 4)) << k;
      continue;
    } else {  // anywhere: crossings, far apart, touching
      a = {u(rng) * scale, u(rng) * scale}, b = {u(rng) * scale, u(rng) * scale};
      if (k % 3 == 0) b = r;  // sharing an endpoint
    }
    const bool want = apart_by_brute_force(a, b, p, r, c);
    ASSERT_EQ(keeps_clearance(a, b, p, r, c), want) << k;
    ASSERT_EQ(keeps_clearance(p, r, a, b, c), want) << k;  // symmetric
    (want ? apart : near)++;
  }
  EXPECT_GT(apart, 5000);
  EXPECT_GT(near, 5000);
  EXPECT_GT(exact_ties, 100);
}

namespace {

// Rule 3 by the plain formula: the least squared distance from o to the path's segments
// against min(limit, |o - first point|) squared.
bool disturbs_by_brute_force(const Point& o, const nanoplan::Polyline& path, double limit) {
  const Q q = exact(o);
  mpq_class best = sqdist_point_segment(q, exact(path[0]), exact(path[0]));
  const mpq_class from_start = best;
  for (size_t i = 1; i < path.size(); ++i)
    best = std::min(best, sqdist_point_segment(q, exact(path[i - 1]), exact(path[i])));
  const mpq_class limit2 = mpq_class(limit) * mpq_class(limit);
  return best < std::min(limit2, from_start);
}

bool closer_by_brute_force(const Point& o, const nanoplan::Polyline& path, double limit) {
  mpq_class best = sqdist_point_segment(exact(o), exact(path[0]), exact(path[0]));
  for (size_t i = 1; i < path.size(); ++i)
    best = std::min(best, sqdist_point_segment(exact(o), exact(path[i - 1]), exact(path[i])));
  return best < mpq_class(limit) * mpq_class(limit);
}

}  // namespace

// disturbs and closer_than (interval filter, then GMP) on resting objects placed at the limit
// from a path's segment or vertex, a few ulps either way, on integer ties, and behind the start.
TEST(Clearance, DisturbsAndCloserThanAgreeWithExactDistancesAtTheLimit) {
  using nanoplan::geometry::closer_than;
  using nanoplan::geometry::disturbs;
  std::mt19937_64 rng(23);
  std::uniform_real_distribution<double> u(-1, 1);
  int yes = 0, no = 0, ties = 0;
  for (int k = 0; k < 40000; ++k) {
    const double scale = std::ldexp(1.0, static_cast<int>(rng() % 160) - 80);
    nanoplan::Polyline path;
    for (size_t n = 1 + rng() % 4; path.size() < n;)
      path.push_back({u(rng) * scale, u(rng) * scale});
    if (k % 13 == 0 && path.size() > 1) path[1] = path[0];  // a repeated vertex
    double limit = std::fabs(u(rng)) * scale;
    Point o{u(rng) * scale, u(rng) * scale};
    const size_t s = rng() % path.size();
    const Point& a = path[s];
    const Point& b = path[std::min(s + 1, path.size() - 1)];
    const double len = std::hypot(b.x - a.x, b.y - a.y);
    if (k % 4 == 0 && len > 0) {  // beside the segment, at the limit
      const double t = u(rng) * 0.6 + 0.5;
      o = {a.x + t * (b.x - a.x) - limit * (b.y - a.y) / len,
           a.y + t * (b.y - a.y) + limit * (b.x - a.x) / len};
    } else if (k % 4 == 1) {  // around a vertex, at the limit
      const double angle = u(rng) * M_PI;
      o = {a.x + limit * std::cos(angle), a.y + limit * std::sin(angle)};
    } else if (k % 4 == 2) {  // integer ties: (3, 4) is 5 from the origin, 4 from the x axis
      path = {{0, 0}, {std::round(u(rng) * 8), 0}};
      o = {3, 4}, limit = (rng() % 2) ? 4.0 : 5.0;
      ties += disturbs_by_brute_force(o, path, limit) != disturbs_by_brute_force(o, path, 4.5);
    }
    if (k % 4 != 2) o = nudge(o, static_cast<int>(rng() % 9) - 4);
    const bool want = disturbs_by_brute_force(o, path, limit);
    ASSERT_EQ(disturbs(o, path, limit), want) << k;
    ASSERT_EQ(closer_than(o, path, limit), closer_by_brute_force(o, path, limit)) << k;
    (want ? yes : no)++;
  }
  EXPECT_GT(yes, 3000);
  EXPECT_GT(no, 3000);
  EXPECT_GT(ties, 100);
}
