// The model's exact polygon predicates against brute force in GMP rationals: orientation on
// nearly collinear triples, and simplicity (every pair of edges) on random, star-shaped and
// degenerate rings with collinear runs, shared vertices and one-ulp dents.
#include <nanoplan/model/polygon.hpp>

#include <gmpxx.h>
#include <gtest/gtest.h>

#include <cmath>
#include <random>

using namespace nanoplan;

namespace {

int exact_sign(const Point& a, const Point& b, const Point& c) {
  mpq_class d = (mpq_class(b.x) - a.x) * (mpq_class(c.y) - a.y) -
                (mpq_class(b.y) - a.y) * (mpq_class(c.x) - a.x);
  return sgn(d);
}

bool on_segment(const Point& a, const Point& b, const Point& c) {
  return exact_sign(a, b, c) == 0 && std::min(a.x, b.x) <= c.x && c.x <= std::max(a.x, b.x) &&
         std::min(a.y, b.y) <= c.y && c.y <= std::max(a.y, b.y);
}

bool touch(const Point& a, const Point& b, const Point& c, const Point& d) {
  int o1 = exact_sign(a, b, c), o2 = exact_sign(a, b, d), o3 = exact_sign(c, d, a),
      o4 = exact_sign(c, d, b);
  if (o1 * o2 < 0 && o3 * o4 < 0) return true;
  return on_segment(a, b, c) || on_segment(a, b, d) || on_segment(c, d, a) || on_segment(c, d, b);
}

// Simple: not all collinear, no spike, no two non-adjacent edges sharing a point.
bool brute_force_simple(const std::vector<Point>& p) {
  const size_t n = p.size();
  bool collinear = true;
  for (size_t i = 2; i < n; ++i) collinear = collinear && exact_sign(p[0], p[1], p[i]) == 0;
  if (collinear) return false;
  for (size_t i = 0; i < n; ++i) {
    const Point &u = p[(i + n - 1) % n], &v = p[i], &w = p[(i + 1) % n];
    if (exact_sign(u, v, w) == 0 && on_segment(v, w, u)) return false;  // doubles back
    if (exact_sign(u, v, w) == 0 && on_segment(u, v, w)) return false;
  }
  for (size_t i = 0; i < n; ++i)
    for (size_t j = i + 2; j < n; ++j) {
      if (i == 0 && j == n - 1) continue;
      if (touch(p[i], p[(i + 1) % n], p[j], p[(j + 1) % n])) return false;
    }
  return true;
}

}  // namespace

TEST(Polygon, OrientationIsExactOnNearlyCollinearTriples) {
  std::mt19937_64 rng(5);
  std::uniform_real_distribution<double> u(-1e3, 1e3);
  int exactly_collinear = 0;
  for (int k = 0; k < 20000; ++k) {
    Point a{u(rng), u(rng)}, b{u(rng), u(rng)};
    double t = std::uniform_real_distribution<double>(-2, 3)(rng);
    Point c{a.x + t * (b.x - a.x), a.y + t * (b.y - a.y)};  // on the line, up to rounding
    for (int s = 0; s < k % 4; ++s) c.x = std::nextafter(c.x, s % 2 ? 1e300 : -1e300);
    if (k % 7 == 0)
      a = Point{a.x * 1e-300, a.y * 1e-300}, b = Point{0, 0}, c = Point{c.x * 1e-300, 0};
    if (k % 5 == 1) {  // exactly collinear: integer points, c = a + 3 (b - a)
      a = Point{std::round(a.x), std::round(a.y)}, b = Point{std::round(b.x), std::round(b.y)};
      c = Point{a.x + 3 * (b.x - a.x), a.y + 3 * (b.y - a.y)};
    }
    const int want = exact_sign(a, b, c);
    exactly_collinear += want == 0;
    ASSERT_EQ(orientation(a, b, c), want) << k;
    ASSERT_EQ(orientation(b, c, a), want) << k;
  }
  EXPECT_GT(exactly_collinear, 3000);
}

TEST(Polygon, SimplicityAgreesWithBruteForceOnRandomAndDegenerateRings) {
  std::mt19937_64 rng(7);
  int simple = 0, not_simple = 0, large = 0;  // large: past the pairwise test, in the grid
  for (int k = 0; k < 3000; ++k) {
    const int n = 3 + static_cast<int>(rng() % (k % 8 < 4 ? 9 : 40));
    std::vector<Point> p;
    const int kind = k % 4;
    for (int i = 0; i < n; ++i) {
      if (kind == 0) {  // random points on a small integer grid: collisions and collinearity
        p.push_back({double(rng() % 5), double(rng() % 5)});
      } else {  // star-shaped around the origin, angles sorted: simple unless degenerate
        double ang = 2 * 3.14159265358979 * (i + 0.3 * double(rng() % 100) / 100) / n;
        double r = kind == 3 ? double(1 + rng() % 2) : 1 + double(rng() % 1000) / 500;
        p.push_back({r * std::cos(ang), r * std::sin(ang)});
      }
    }
    if (kind == 2) {  // an inserted midpoint, a hair off the edge, or a vertex moved onto another
      size_t i = rng() % p.size();
      Point a = p[i], b = p[(i + 1) % p.size()];
      Point m{(a.x + b.x) / 2, (a.y + b.y) / 2};
      if (rng() % 2) m.x = std::nextafter(m.x, rng() % 2 ? 1e9 : -1e9);
      p.insert(p.begin() + static_cast<long>(i) + 1, m);
    }
    if (kind == 3 && p.size() > 4) p[2] = p[0];
    p = drop_repeated_vertices(p);
    if (p.size() < 3) continue;
    const bool want = brute_force_simple(p);
    ASSERT_EQ(polygon_simplicity_problem(p).empty(), want) << "ring " << k;
    (want ? simple : not_simple)++;
    large += want && p.size() > 16;
    if (want) {
      std::vector<Point> r(p.rbegin(), p.rend());
      EXPECT_NE(is_counter_clockwise(p), is_counter_clockwise(r)) << k;
    }
  }
  EXPECT_GT(simple, 500);
  EXPECT_GT(not_simple, 500);
  EXPECT_GT(large, 300);
}

TEST(Polygon, AHugeSelfCrossingRingIsNamedQuickly) {
  std::vector<Point> zigzag;
  for (int i = 0; i < 200000; ++i) zigzag.push_back({double(i % 2 ? i : -i), double(i % 3)});
  EXPECT_NE(polygon_simplicity_problem(zigzag).find("touch or cross"), std::string::npos);
  std::vector<Point> circle;  // and a huge simple one
  for (int i = 0; i < 100000; ++i)
    circle.push_back(
        {std::cos(2 * 3.14159265358979 * i / 100000), std::sin(2 * 3.14159265358979 * i / 100000)});
  EXPECT_EQ(polygon_simplicity_problem(circle), "");
  EXPECT_TRUE(is_counter_clockwise(circle));
}
