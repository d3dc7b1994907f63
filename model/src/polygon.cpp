// Exact polygon predicates without a geometry kernel: each orientation is first judged in
// doubles with a proven error bound and, when that cannot decide, in GMP integers (every double
// is an integer times a power of two). Simplicity is a sweep over the edges by x.
#include <nanoplan/model/measure.hpp>
#include <nanoplan/model/polygon.hpp>

#include <gmp.h>

#include <algorithm>
#include <cmath>
#include <limits>

namespace nanoplan {
namespace {

// Every double is an integer times a power of two, so six coordinates scaled by the smallest of
// their powers are integers and the orientation determinant is an integer polynomial: GMP
// integers decide it exactly, with no rational's gcd. The scratch integers are kept per thread.
struct Scratch {
  mpz_t v[8];
  Scratch() {
    for (auto& z : v) mpz_init(z);
  }
  ~Scratch() {
    for (auto& z : v) mpz_clear(z);
  }
  Scratch(const Scratch&) = delete;
  Scratch& operator=(const Scratch&) = delete;
};

// The exponent of x's last mantissa bit (x = M * 2^e with M a 53-bit integer); 0 gives INT_MAX.
int low_exponent(double x) {
  if (x == 0) return std::numeric_limits<int>::max();
  int e = 0;
  std::frexp(x, &e);
  return e - 53;
}

// out = x / 2^low, an integer because low is at most x's low exponent.
void scaled(mpz_t out, double x, int low) {
  if (x == 0) return mpz_set_ui(out, 0);
  int e = 0;
  const double m = std::frexp(x, &e);
  mpz_set_d(out, std::ldexp(m, 53));
  mpz_mul_2exp(out, out, static_cast<mp_bitcnt_t>(e - 53 - low));
}

int exact_orientation(const Point& a, const Point& b, const Point& c) {
  thread_local Scratch s;
  const double x[6] = {a.x, a.y, b.x, b.y, c.x, c.y};
  int low = std::numeric_limits<int>::max();
  for (double v : x) low = std::min(low, low_exponent(v));
  if (low == std::numeric_limits<int>::max()) return 0;  // all six are zero
  for (int k = 0; k < 6; ++k) scaled(s.v[k], x[k], low);
  mpz_sub(s.v[2], s.v[2], s.v[0]), mpz_sub(s.v[3], s.v[3], s.v[1]);  // b - a
  mpz_sub(s.v[4], s.v[4], s.v[0]), mpz_sub(s.v[5], s.v[5], s.v[1]);  // c - a
  mpz_mul(s.v[6], s.v[2], s.v[5]), mpz_mul(s.v[7], s.v[3], s.v[4]);
  const int cmp = mpz_cmp(s.v[6], s.v[7]);
  return cmp > 0 ? 1 : cmp < 0 ? -1 : 0;
}

bool in_box(const Point& a, const Point& b, const Point& c) {
  return std::min(a.x, b.x) <= c.x && c.x <= std::max(a.x, b.x) && std::min(a.y, b.y) <= c.y &&
         c.y <= std::max(a.y, b.y);
}

// A uniform grid over the polygon's box; every edge is entered in each cell its segment may
// cross (a conservative raster: each row's x-range widened by whole cells beyond the rounding of
// the double arithmetic), so two edges that share a point share a cell.
class EdgeGrid {
 public:
  explicit EdgeGrid(const std::vector<Point>& poly) {
    Box b = bounding_box(poly);
    x0_ = b.min.x, y0_ = b.min.y;
    const double w = b.max.x - b.min.x, h = b.max.y - b.min.y;
    const int g = std::clamp(static_cast<int>(std::ceil(std::sqrt(double(poly.size())))), 1, 2048);
    nx_ = w > 0 ? g : 1, ny_ = h > 0 ? g : 1;
    cw_ = w > 0 ? w / nx_ : 1, ch_ = h > 0 ? h / ny_ : 1;
    const double mag =
        std::max({std::fabs(b.min.x), std::fabs(b.max.x), std::fabs(b.min.y), std::fabs(b.max.y)});
    const double err = 8e-16 * mag + 1e-300;  // a few ulps of the largest coordinate
    mx_ = 1 + static_cast<int>(std::min<double>(nx_, std::ceil(err / cw_)));
    my_ = 1 + static_cast<int>(std::min<double>(ny_, std::ceil(err / ch_)));
    cells_.resize(static_cast<size_t>(nx_) * ny_);
  }

  // Calls f(cell) for every cell the segment ab may cross.
  template <class F>
  void cells_of(const Point& a, const Point& b, F&& f) const {
    const int r0 = std::max(0, row(std::min(a.y, b.y)) - my_);
    const int r1 = std::min(ny_ - 1, row(std::max(a.y, b.y)) + my_);
    for (int r = r0; r <= r1; ++r) {
      double lo = std::min(a.x, b.x), hi = std::max(a.x, b.x);
      if (a.y != b.y) {  // the segment's x-range within this row's band
        const double yb = std::clamp(y0_ + r * ch_, std::min(a.y, b.y), std::max(a.y, b.y));
        const double yt = std::clamp(y0_ + (r + 1) * ch_, std::min(a.y, b.y), std::max(a.y, b.y));
        const double xb = a.x + (yb - a.y) * (b.x - a.x) / (b.y - a.y);
        const double xt = a.x + (yt - a.y) * (b.x - a.x) / (b.y - a.y);
        lo = std::max(lo, std::min(xb, xt)), hi = std::min(hi, std::max(xb, xt));
      }
      const int c0 = std::max(0, col(lo) - mx_), c1 = std::min(nx_ - 1, col(hi) + mx_);
      for (int c = c0; c <= c1; ++c) f(static_cast<size_t>(r) * nx_ + c);
    }
  }
  std::vector<int>& cell(size_t k) { return cells_[k]; }

 private:
  int col(double x) const {
    return static_cast<int>(std::clamp(std::floor((x - x0_) / cw_), 0.0, double(nx_ - 1)));
  }
  int row(double y) const {
    return static_cast<int>(std::clamp(std::floor((y - y0_) / ch_), 0.0, double(ny_ - 1)));
  }
  double x0_, y0_, cw_, ch_;
  int nx_, ny_, mx_, my_;
  std::vector<std::vector<int>> cells_;
};

// The first pair of non-adjacent edges that touch, entering edges in order into the grid and
// testing each against the earlier edges of its cells (each pair once).
std::string touching_edges(const std::vector<Point>& poly) {
  const int n = static_cast<int>(poly.size());
  auto touch = [&](int f, int e) {
    return "edge " + std::to_string(f) + " and edge " + std::to_string(e) + " touch or cross";
  };
  if (n <= 16) {  // every pair: cheaper than the grid's allocations (the C-space's pieces)
    for (int e = 2; e < n; ++e)
      for (int f = e == n - 1 ? 1 : 0; f + 1 < e; ++f)
        if (segments_touch(poly[f], poly[f + 1], poly[e], poly[(e + 1) % n])) return touch(f, e);
    return "";
  }
  EdgeGrid grid(poly);
  std::vector<int> tested_with(poly.size(), -1);
  for (int e = 0; e < n; ++e) {
    const Point &a = poly[e], &b = poly[(e + 1) % n];
    int other = -1;
    grid.cells_of(a, b, [&](size_t k) {
      auto& occupants = grid.cell(k);
      for (int f : occupants) {
        if (other >= 0 || tested_with[f] == e) continue;
        tested_with[f] = e;
        if (f == e - 1 || (e == n - 1 && f == 0)) continue;  // adjacent: they share a vertex
        if (segments_touch(poly[f], poly[(f + 1) % n], a, b)) other = f;
      }
      occupants.push_back(e);
    });
    if (other >= 0) return touch(other, e);
  }
  return "";
}

}  // namespace

bool segments_touch(const Point& a, const Point& b, const Point& c, const Point& d) {
  const int o1 = orientation(a, b, c), o2 = orientation(a, b, d), o3 = orientation(c, d, a),
            o4 = orientation(c, d, b);
  if (o1 * o2 < 0 && o3 * o4 < 0) return true;
  return (o1 == 0 && in_box(a, b, c)) || (o2 == 0 && in_box(a, b, d)) ||
         (o3 == 0 && in_box(c, d, a)) || (o4 == 0 && in_box(c, d, b));
}

int orientation(const Point& a, const Point& b, const Point& c) {
  const int certain = certain_orientation(a, b, c);
  return certain != 0 ? certain : exact_orientation(a, b, c);
}

std::vector<Point> drop_repeated_vertices(const std::vector<Point>& polygon) {
  std::vector<Point> out;
  for (const Point& p : polygon)
    if (out.empty() || out.back() != p) out.push_back(p);
  while (out.size() > 1 && out.front() == out.back()) out.pop_back();
  return out;
}

bool is_counter_clockwise(const std::vector<Point>& polygon) {
  if (polygon.size() < 3) return true;
  // The lowest-then-leftmost vertex is convex in a simple polygon: its turn is the orientation.
  size_t k = 0;
  for (size_t i = 1; i < polygon.size(); ++i)
    if (polygon[i].y < polygon[k].y ||
        (polygon[i].y == polygon[k].y && polygon[i].x < polygon[k].x))
      k = i;
  const size_t n = polygon.size();
  return orientation(polygon[(k + n - 1) % n], polygon[k], polygon[(k + 1) % n]) > 0;
}

std::string polygon_simplicity_problem(const std::vector<Point>& poly) {
  const size_t n = poly.size();
  bool all_collinear = true;
  for (size_t i = 2; i < n && all_collinear; ++i)
    all_collinear = orientation(poly[0], poly[1], poly[i]) == 0;
  if (all_collinear) return "all vertices are collinear (the boundary doubles back on itself)";
  // Spikes: the boundary turns back along itself at a vertex. For collinear u, v, w the signs of
  // the coordinate differences are exact, so the sign of the dot product is too.
  for (size_t i = 0; i < n; ++i) {
    const Point &u = poly[(i + n - 1) % n], &v = poly[i], &w = poly[(i + 1) % n];
    if (orientation(u, v, w) == 0 && (w.x - v.x) * (u.x - v.x) + (w.y - v.y) * (u.y - v.y) > 0)
      return "spike at vertex " + std::to_string(i) + ": the boundary doubles back on itself";
  }
  return touching_edges(poly);
}

}  // namespace nanoplan
