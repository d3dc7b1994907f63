#pragma once
// Test oracle: squared distances between points, segments and polygons of double coordinates as
// GMP rationals, by the plainest formulas (no filter, no shared code with what is tested).

#include <nanoplan/model/point.hpp>

#include <gmpxx.h>

#include <algorithm>
#include <vector>

namespace nanoplan::test {

/// A point as two exact rationals.
struct Q {
  mpq_class x, y;
};

/// The point's exact coordinates.
inline Q exact(const Point& p) {
  return {mpq_class(p.x), mpq_class(p.y)};
}

/// Sign of the cross product (b - a) x (c - a).
inline int side(const Q& a, const Q& b, const Q& c) {
  return sgn((b.x - a.x) * (c.y - a.y) - (b.y - a.y) * (c.x - a.x));
}

/// Does c lie on the closed segment ab?
inline bool on_segment(const Q& a, const Q& b, const Q& c) {
  return side(a, b, c) == 0 && std::min(a.x, b.x) <= c.x && c.x <= std::max(a.x, b.x) &&
         std::min(a.y, b.y) <= c.y && c.y <= std::max(a.y, b.y);
}

/// Squared distance from o to the closed segment ab (a == b allowed).
inline mpq_class sqdist_point_segment(const Q& o, const Q& a, const Q& b) {
  const mpq_class dx = b.x - a.x, dy = b.y - a.y, len2 = dx * dx + dy * dy;
  mpq_class t = len2 == 0 ? mpq_class(0) : ((o.x - a.x) * dx + (o.y - a.y) * dy) / len2;
  t = std::clamp(t, mpq_class(0), mpq_class(1));
  const mpq_class ex = a.x + t * dx - o.x, ey = a.y + t * dy - o.y;
  return ex * ex + ey * ey;
}

/// Squared distance between the closed segments ab and pr: 0 when they meet, else the least of
/// the four endpoint-to-segment distances.
inline mpq_class sqdist_segments(const Q& a, const Q& b, const Q& p, const Q& r) {
  const bool cross = side(a, b, p) * side(a, b, r) < 0 && side(p, r, a) * side(p, r, b) < 0;
  if (cross || on_segment(a, b, p) || on_segment(a, b, r) || on_segment(p, r, a) ||
      on_segment(p, r, b))
    return 0;
  return std::min({sqdist_point_segment(a, p, r), sqdist_point_segment(b, p, r),
                   sqdist_point_segment(p, a, b), sqdist_point_segment(r, a, b)});
}

/// Is o strictly inside the simple polygon (crossing parity; o not on its boundary)?
inline bool strictly_inside(const Q& o, const std::vector<Q>& poly) {
  bool inside = false;
  for (size_t i = 0; i < poly.size(); ++i) {
    const Q &a = poly[i], &b = poly[(i + 1) % poly.size()];
    if ((a.y > o.y) != (b.y > o.y) && a.x + (o.y - a.y) * (b.x - a.x) / (b.y - a.y) > o.x)
      inside = !inside;
  }
  return inside;
}

/// Squared distance from the closed segment ab to the obstacle (a point, a segment, or a filled
/// simple polygon): 0 when the segment meets or lies in it.
inline mpq_class sqdist_segment_obstacle(const Point& a, const Point& b,
                                         const std::vector<Point>& obstacle) {
  const Q qa = exact(a), qb = exact(b);
  std::vector<Q> poly;
  for (const Point& p : obstacle) poly.push_back(exact(p));
  const size_t n = poly.size();
  mpq_class best = sqdist_segments(qa, qb, poly[0], poly[n > 1 ? 1 : 0]);
  for (size_t e = 1; n >= 3 && e < n; ++e)
    best = std::min(best, sqdist_segments(qa, qb, poly[e], poly[(e + 1) % n]));
  if (n >= 3 && best > 0 && strictly_inside(qa, poly)) return 0;
  return best;
}

}  // namespace nanoplan::test
