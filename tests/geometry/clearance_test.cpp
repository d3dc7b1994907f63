// The C-space certificate's distance predicate (interval filter, then GMP) against a plain GMP
// rational computation of the squared distance, on segments built the way the construction
// builds them: offset edges a few ulps either side of the clearance, endpoints projecting onto
// the obstacle's vertices, points, crossings, tiny and huge magnitudes.
#include "cspace_impl.hpp"
#include "support/exact_distance.hpp"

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
