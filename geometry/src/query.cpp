// Exact queries on the C-space: filtered orientation predicates on the double vertices, which
// CGAL's Epick kernel evaluates exactly. No epsilon decides anything here.
#include "cspace_impl.hpp"

#include <nanoplan/model/polygon.hpp>

#include <CGAL/Exact_predicates_inexact_constructions_kernel.h>

#include <algorithm>
#include <cmath>

namespace nanoplan::geometry {
namespace {
using K = CGAL::Exact_predicates_inexact_constructions_kernel;
K::Point_2 cg(const Point& p) {
  return K::Point_2(p.x, p.y);
}

// Direction from vertex v toward t points strictly into the interior wedge at v, where the ring
// arrives from u and leaves toward w (interior on the left).
bool enters_wedge(const Point& u, const Point& v, const Point& w, const Point& t) {
  int turn = orient(u, v, w);
  int l1 = orient(u, v, t), l2 = orient(v, w, t);
  if (turn > 0) return l1 > 0 && l2 > 0;  // convex: intersection of the two left half-planes
  if (turn < 0) return l1 > 0 || l2 > 0;  // reflex: their union
  return l1 > 0;                          // straight: one half-plane
}
}  // namespace

int orient_exactly(const Point& a, const Point& b, const Point& c) {
  switch (CGAL::orientation(cg(a), cg(b), cg(c))) {
    case CGAL::LEFT_TURN:
      return 1;
    case CGAL::RIGHT_TURN:
      return -1;
    default:
      return 0;
  }
}

void CSpace::Impl::build_index() {
  pts.clear(), rings.clear(), ring_of.clear(), region_rings.assign(regions.size(), {});
  region_box.assign(regions.size(), Box{});
  auto add_ring = [&](const std::vector<Point>& ring, int region) {
    if (ring.size() < 3) return;
    Ring r{static_cast<std::uint32_t>(pts.size()), static_cast<std::uint32_t>(ring.size()), region};
    region_rings[region].push_back(static_cast<std::uint32_t>(rings.size()));
    for (const Point& p : ring) {
      pts.push_back(p);
      ring_of.push_back(static_cast<std::uint32_t>(rings.size()));
    }
    rings.push_back(r);
  };
  for (size_t i = 0; i < regions.size(); ++i) {
    add_ring(regions[i].outer, static_cast<int>(i));
    for (const auto& h : regions[i].holes) add_ring(h, static_cast<int>(i));
    Box b{{INFINITY, INFINITY}, {-INFINITY, -INFINITY}};
    for (const Point& p : regions[i].outer) {
      b.min.x = std::min(b.min.x, p.x), b.min.y = std::min(b.min.y, p.y);
      b.max.x = std::max(b.max.x, p.x), b.max.y = std::max(b.max.y, p.y);
    }
    region_box[i] = b;
  }
  if (pts.empty()) {
    nx = ny = 0;
    return;
  }
  double x0 = INFINITY, y0 = INFINITY, x1 = -INFINITY, y1 = -INFINITY;
  for (const Point& p : pts)
    x0 = std::min(x0, p.x), y0 = std::min(y0, p.y), x1 = std::max(x1, p.x), y1 = std::max(y1, p.y);
  double w = std::max(x1 - x0, 1e-300), h = std::max(y1 - y0, 1e-300);
  // About two edges per cell on average, at most 2^22 cells.
  double target_cells = std::clamp<double>(pts.size() / 2.0, 1.0, 4194304.0);
  cell = std::sqrt(w * h / target_cells);
  if (!(cell > 0) || !std::isfinite(cell)) cell = std::max(w, h);
  cell = std::max(cell, std::max(w, h) / 2048.0);
  nx = std::max(1, static_cast<int>(std::ceil(w / cell)));
  ny = std::max(1, static_cast<int>(std::ceil(h / cell)));
  gx0 = x0, gy0 = y0;
  auto fill = [&](auto&& boxes, size_t count, std::vector<std::uint32_t>& start,
                  std::vector<std::uint32_t>& items) {
    start.assign(static_cast<size_t>(nx) * ny + 1, 0);
    for (int pass = 0; pass < 2; ++pass) {
      for (size_t k = 0; k < count; ++k) {
        Box b = boxes(k);
        for (int cy = cell_y(b.min.y); cy <= cell_y(b.max.y); ++cy)
          for (int cx = cell_x(b.min.x); cx <= cell_x(b.max.x); ++cx) {
            size_t c = static_cast<size_t>(cy) * nx + cx;
            if (pass == 0)
              ++start[c + 1];
            else
              items[start[c]++] = static_cast<std::uint32_t>(k);
          }
      }
      if (pass == 0) {
        for (size_t c = 1; c < start.size(); ++c) start[c] += start[c - 1];
        items.assign(start.back(), 0);
      } else {
        for (size_t c = start.size() - 1; c > 0; --c) start[c] = start[c - 1];
        start[0] = 0;
      }
    }
  };
  fill(
      [&](size_t g) {
        const Point &a = pts[g], &b = pts[next(static_cast<std::uint32_t>(g))];
        return Box{{std::min(a.x, b.x), std::min(a.y, b.y)},
                   {std::max(a.x, b.x), std::max(a.y, b.y)}};
      },
      pts.size(), edge_cell_start, edge_cell_items);
  fill([&](size_t r) { return region_box[r]; }, regions.size(), region_cell_start,
       region_cell_items);
}

template <class F>
void CSpace::Impl::for_each_cell_on_segment(const Point& p, const Point& q, F&& f) const {
  if (nx == 0) return;
  // Row by row, the cells the segment can touch. Each range is widened by a hair far above the
  // rounding of these few operations, so the walk can never drop a candidate; the exact
  // predicates decide.
  const double hair =
      1e-9 * cell + 1e-12 * (std::fabs(p.x) + std::fabs(p.y) + std::fabs(q.x) + std::fabs(q.y));
  double ylo = std::min(p.y, q.y), yhi = std::max(p.y, q.y);
  int r0 = cell_y(ylo - hair), r1 = cell_y(yhi + hair);
  double dy = q.y - p.y, dx = q.x - p.x;
  for (int r = r0; r <= r1; ++r) {
    double xa, xb;
    double ya = std::max(ylo, gy0 + r * cell), yb = std::min(yhi, gy0 + (r + 1) * cell);
    if (dy == 0 || ya > yb) {
      xa = std::min(p.x, q.x), xb = std::max(p.x, q.x);
    } else {
      double ta = (ya - p.y) / dy, tb = (yb - p.y) / dy;
      xa = p.x + ta * dx, xb = p.x + tb * dx;
      if (xa > xb) std::swap(xa, xb);
      // A steep segment's x moves fast with y: widen by what a hair of y is worth in x.
      double slack = hair * (1 + std::fabs(dx / dy));
      xa = std::max(xa - slack, std::min(p.x, q.x) - hair),
      xb = std::min(xb + slack, std::max(p.x, q.x) + hair);
    }
    int c0 = cell_x(xa - hair), c1 = cell_x(xb + hair);
    for (int c = c0; c <= c1; ++c)
      if (!f(static_cast<size_t>(r) * nx + c)) return;
  }
}

bool CSpace::Impl::point_strictly_inside(const Point& p, int region) const {
  const Box& b = region_box[region];
  if (p.x < b.min.x || p.x > b.max.x || p.y < b.min.y || p.y > b.max.y) return false;
  // Crossing parity of a rightward ray, half-open rule on the vertices; a point on any edge
  // is on the boundary and so not strictly inside.
  bool inside = false;
  auto visit = [&](std::uint32_t g) {
    const Point &a = pts[g], &c = pts[next(g)];
    const int o = orient(a, c, p);
    if (o == 0 && in_box(a, c, p)) return false;
    if ((a.y > p.y) != (c.y > p.y)) {
      // The edge straddles the ray's line: p is left of the upward edge iff crossing right.
      const bool upward = c.y > a.y;
      if ((upward && o > 0) || (!upward && o < 0)) inside = !inside;
    }
    return true;
  };
  std::uint32_t edges = 0;
  for (std::uint32_t ring : region_rings[region]) edges += rings[ring].count;
  if (edges <= 64) {
    for (std::uint32_t ring : region_rings[region])
      for (std::uint32_t g = rings[ring].begin; g < rings[ring].begin + rings[ring].count; ++g)
        if (!visit(g)) return false;
    return inside;
  }
  // A large region: only the edges binned in the cells of p's row, from p's cell to the box's
  // right end, can meet the ray (an edge crossing it at x holds that point in its box) or hold p.
  thread_local std::vector<std::uint32_t> stamp;
  thread_local std::uint32_t epoch = 0;
  if (stamp.size() < pts.size()) stamp.assign(pts.size(), 0), epoch = 0;
  if (++epoch == 0) std::fill(stamp.begin(), stamp.end(), 0), epoch = 1;
  const size_t row = static_cast<size_t>(cell_y(p.y)) * nx;
  for (int cx = cell_x(p.x), end = cell_x(b.max.x); cx <= end; ++cx)
    for (std::uint32_t k = edge_cell_start[row + cx]; k < edge_cell_start[row + cx + 1]; ++k) {
      const std::uint32_t g = edge_cell_items[k];
      if (stamp[g] == epoch || rings[ring_of[g]].region != region) continue;
      stamp[g] = epoch;
      if (!visit(g)) return false;
    }
  return inside;
}

// Does edge g (from vertex g to its successor) witness that pq enters the region interior?
bool CSpace::Impl::edge_blocks(std::uint32_t g, const Point& p, const Point& q) const {
  const Point& a = pts[g];
  const Point& b = pts[next(g)];
  int o1 = orient(p, q, a), o2 = orient(p, q, b);
  if (o1 * o2 < 0) {
    int o3 = orient(a, b, p), o4 = orient(a, b, q);
    if (o3 * o4 < 0) return true;  // proper crossing: one side of an edge is interior
  }
  if (o1 == 0 && in_box(p, q, a)) {  // vertex a on the closed segment
    const Point& u = pts[prev(g)];
    if (a != q && enters_wedge(u, a, b, q)) return true;
    if (a != p && enters_wedge(u, a, b, p)) return true;
  }
  // An endpoint of pq in the relative interior of the edge, pq leaving to the interior side.
  int op = orient(a, b, p), oq = orient(a, b, q);
  if (op == 0 && p != a && p != b && in_box(a, b, p) && oq > 0) return true;
  if (oq == 0 && q != a && q != b && in_box(a, b, q) && op > 0) return true;
  return false;
}

CSpace::~CSpace() = default;
CSpace::CSpace(CSpace&&) noexcept = default;
CSpace& CSpace::operator=(CSpace&&) noexcept = default;

const std::vector<Region>& CSpace::regions() const {
  return impl_->regions;
}
const std::optional<Box>& CSpace::workspace() const {
  return impl_->workspace;
}
std::size_t CSpace::edge_count() const {
  return impl_->pts.size();
}

bool CSpace::point_is_free(const Point& p) const {
  return impl_->inside_workspace(p) && impl_->point_free(p);
}

bool CSpace::Impl::point_free(const Point& p) const {
  if (nx == 0) return true;
  // Region boxes were binned with the same monotone cell function, so the one cell that holds p
  // lists every region whose box contains p; outside the grid there is no region at all.
  if (p.x < gx0 || p.y < gy0 || p.x > gx0 + nx * cell || p.y > gy0 + ny * cell) return true;
  size_t c = static_cast<size_t>(cell_y(p.y)) * nx + cell_x(p.x);
  for (std::uint32_t k = region_cell_start[c]; k < region_cell_start[c + 1]; ++k)
    if (point_strictly_inside(p, static_cast<int>(region_cell_items[k]))) return false;
  return true;
}

bool CSpace::segment_is_safe(const Point& p, const Point& q) const {
  return impl_->segment_blocker(p, q) == Impl::kNoBlocker;
}

bool CSpace::segment_is_safe(const Point& p, const Point& q, BlockingHint& hint) const {
  const Impl& m = *impl_;
  // An edge that blocks pq decides it whatever else holds: the full query would meet it too (it
  // shares a point with pq, so it is binned in a cell the walk visits).
  for (int k = 0; k < hint.count; ++k) {
    const std::uint32_t g = hint.edges[k];
    if (g < m.pts.size() && m.edge_blocks(g, p, q)) {
      std::rotate(hint.edges, hint.edges + k, hint.edges + k + 1);  // to the front
      return false;
    }
  }
  const std::uint32_t g = m.segment_blocker(p, q);
  if (g == Impl::kNoBlocker) return true;
  if (g != Impl::kNotFree) {
    hint.count = std::min(hint.count + 1, BlockingHint::kEdges);
    std::copy_backward(hint.edges, hint.edges + hint.count - 1, hint.edges + hint.count);
    hint.edges[0] = g;
  }
  return false;
}

// The points p for which pq properly crosses edge ab (a and b strictly on either side of line
// pq, p and q strictly on either side of line ab) are the open cone from q over ab, beyond ab:
// convex, so a box lies in it when its four corners do.
bool CSpace::box_is_hidden(const Shadows& shadows, const Box& box) const {
  const Impl& m = *impl_;
  const Point& from = shadows.from;
  const bool finite = std::isfinite(box.min.x) && std::isfinite(box.min.y) &&
                      std::isfinite(box.max.x) && std::isfinite(box.max.y);
  if (!finite || box.min.x > box.max.x || box.min.y > box.max.y) return false;  // no box
  const Point corners[4] = {box.min, {box.max.x, box.min.y}, box.max, {box.min.x, box.max.y}};
  for (int k = 0; k < shadows.count; ++k) {
    const std::uint32_t g = shadows.edges[k];
    if (g >= m.pts.size()) continue;
    const Point &a = m.pts[g], &b = m.pts[m.next(g)];
    const int side = shadows.side[k];
    if (side == 0) continue;
    const auto crosses = [&](const Point& p) {
      return orient(a, b, p) == -side && orient(p, from, a) * orient(p, from, b) < 0;
    };
    if (std::all_of(corners, corners + 4, crosses)) return true;
  }
  return false;
}

// Which edges shadow the most matters only for how much box_is_hidden proves, never for what
// it answers: the angles are measured in double.
Shadows CSpace::shadows_near(const Point& from) const {
  constexpr int kRings = 3;  // cells of the index around from's own
  const Impl& m = *impl_;
  Shadows out;
  out.from = from, out.count = 0;
  if (m.nx == 0) return out;
  std::vector<std::uint32_t> near;
  const int cx = m.cell_x(from.x), cy = m.cell_y(from.y);
  for (int y = std::max(0, cy - kRings); y <= std::min(m.ny - 1, cy + kRings); ++y)
    for (int x = std::max(0, cx - kRings); x <= std::min(m.nx - 1, cx + kRings); ++x) {
      const std::size_t c = static_cast<std::size_t>(y) * m.nx + x;
      near.insert(near.end(), m.edge_cell_items.begin() + m.edge_cell_start[c],
                  m.edge_cell_items.begin() + m.edge_cell_start[c + 1]);
    }
  std::sort(near.begin(), near.end());
  near.erase(std::unique(near.begin(), near.end()), near.end());
  std::vector<std::pair<double, std::uint32_t>> spans;
  for (const std::uint32_t g : near) {
    const Point &a = m.pts[g], &b = m.pts[m.next(g)];
    const double ax = a.x - from.x, ay = a.y - from.y, bx = b.x - from.x, by = b.y - from.y;
    const double span = std::atan2(std::fabs(ax * by - ay * bx), ax * bx + ay * by);
    if (span > 0) spans.emplace_back(-span, g);
  }
  const std::size_t keep = std::min<std::size_t>(spans.size(), Shadows::kEdges);
  std::partial_sort(spans.begin(), spans.begin() + static_cast<std::ptrdiff_t>(keep), spans.end());
  for (std::size_t k = 0; k < keep; ++k) {
    const std::uint32_t g = spans[k].second;
    const int side = orient(m.pts[g], m.pts[m.next(g)], from);
    if (side == 0) continue;  // from on the edge's line: no shadow
    out.edges[out.count] = g, out.side[out.count++] = static_cast<signed char>(side);
  }
  return out;
}

std::uint32_t CSpace::Impl::segment_blocker(const Point& p, const Point& q) const {
  if (!inside_workspace(p) || !inside_workspace(q)) return kNotFree;
  if (!point_free(p) || !point_free(q)) return kNotFree;
  if (p == q || nx == 0) return kNoBlocker;
  thread_local std::vector<std::uint32_t> stamp;
  thread_local std::uint32_t epoch = 0;
  if (stamp.size() < pts.size()) stamp.assign(pts.size(), 0), epoch = 0;
  if (++epoch == 0) std::fill(stamp.begin(), stamp.end(), 0), epoch = 1;
  std::uint32_t blocker = kNoBlocker;
  for_each_cell_on_segment(p, q, [&](size_t c) {
    for (std::uint32_t k = edge_cell_start[c]; k < edge_cell_start[c + 1]; ++k) {
      const std::uint32_t g = edge_cell_items[k];
      if (stamp[g] == epoch) continue;
      stamp[g] = epoch;
      if (edge_blocks(g, p, q)) {
        blocker = g;
        return false;
      }
    }
    return true;
  });
  return blocker;
}

bool CSpace::segment_is_safe_brute_force(const Point& p, const Point& q) const {
  const Impl& m = *impl_;
  if (!m.inside_workspace(p) || !m.inside_workspace(q)) return false;
  for (size_t r = 0; r < m.regions.size(); ++r)
    if (m.point_strictly_inside(p, static_cast<int>(r)) ||
        m.point_strictly_inside(q, static_cast<int>(r)))
      return false;
  if (p == q) return true;
  for (std::uint32_t g = 0; g < m.pts.size(); ++g)
    if (m.edge_blocks(g, p, q)) return false;
  return true;
}

bool CSpace::path_is_safe(const Polyline& path) const {
  if (path.size() == 1) return point_is_free(path[0]);
  for (size_t i = 1; i < path.size(); ++i)
    if (!segment_is_safe(path[i - 1], path[i])) return false;
  return !path.empty();
}

}  // namespace nanoplan::geometry
