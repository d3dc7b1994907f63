#pragma once
// Private: the flattened C-space every query runs over. No CGAL type here either, so that the
// construction (CGAL Boolean operations) and the queries (filtered predicates) can live in
// separate translation units.

#include <nanoplan/geometry/cspace.hpp>
#include <nanoplan/model/polygon.hpp>

#include <algorithm>
#include <cmath>
#include <cstdint>

namespace nanoplan::geometry {

/// orient() where the doubles cannot decide: CGAL's filtered exact predicate.
int orient_exactly(const Point& a, const Point& b, const Point& c);

/// Exact orientation of (a, b, c): +1 left turn, -1 right turn, 0 collinear. The static filter
/// (which decides most calls) is inline: the safe-segment queries make millions, and the call
/// itself cost them 8 % (BM_SafeSegmentQueries at 1,000 obstacles: 0.50 -> 0.46 s).
inline int orient(const Point& a, const Point& b, const Point& c) {
  if (const int certain = certain_orientation(a, b, c)) return certain;
  return orient_exactly(a, b, c);
}

/// Exactly: are the closed segments ab and pq (either may be a point) at least c > 0 apart?
bool keeps_clearance(const Point& a, const Point& b, const Point& p, const Point& q, double c);

/// Is c within the closed bounding box of segment ab? With orient(a, b, c) == 0 this means c lies
/// on the closed segment.
inline bool in_box(const Point& a, const Point& b, const Point& c) {
  return std::min(a.x, b.x) <= c.x && c.x <= std::max(a.x, b.x) && std::min(a.y, b.y) <= c.y &&
         c.y <= std::max(a.y, b.y);
}

struct CSpace::Impl {
  std::vector<Region> regions;
  std::optional<Box> workspace;
  double max_arc = 0;    // radians
  double band = 0;       // CSpaceOptions::margin
  double magnitude = 0;  // largest obstacle coordinate, for the rounding margin
  int obstacle_count = 0;

  // Every ring of every region flattened: vertex g belongs to ring ring_of[g]; edge g runs from
  // vertex g to the next vertex of its ring. Interior is on the left of every edge.
  struct Ring {
    std::uint32_t begin = 0, count = 0;
    int region = -1;
  };
  std::vector<Point> pts;
  std::vector<Ring> rings;
  std::vector<std::uint32_t> ring_of;
  std::vector<std::vector<std::uint32_t>> region_rings;
  std::vector<Box> region_box;

  // Uniform grid: edges by the cells their bounding box overlaps, regions likewise (CSR).
  double gx0 = 0, gy0 = 0, cell = 1;
  int nx = 0, ny = 0;
  std::vector<std::uint32_t> edge_cell_start, edge_cell_items;
  std::vector<std::uint32_t> region_cell_start, region_cell_items;

  std::uint32_t next(std::uint32_t g) const {
    const Ring& r = rings[ring_of[g]];
    return g + 1 == r.begin + r.count ? r.begin : g + 1;
  }
  std::uint32_t prev(std::uint32_t g) const {
    const Ring& r = rings[ring_of[g]];
    return g == r.begin ? r.begin + r.count - 1 : g - 1;
  }

  // Monotone in its argument, clamped in double before the conversion so nothing overflows.
  static int to_cell(double v, int n) {
    v = std::floor(v);
    return v < 0 ? 0 : v >= n ? n - 1 : static_cast<int>(v);
  }
  int cell_x(double x) const { return to_cell((x - gx0) / cell, nx); }
  int cell_y(double y) const { return to_cell((y - gy0) / cell, ny); }

  void build_index();
  bool point_strictly_inside(const Point& p, int region) const;
  bool edge_blocks(std::uint32_t g, const Point& p, const Point& q) const;
  // What decides segment_is_safe: kNoBlocker when pq is safe, kNotFree when an endpoint is not
  // free, otherwise a boundary edge that pq enters the interior through.
  static constexpr std::uint32_t kNoBlocker = UINT32_MAX, kNotFree = UINT32_MAX - 1;
  std::uint32_t segment_blocker(const Point& p, const Point& q) const;
  // point_is_free without the workspace test.
  bool point_free(const Point& p) const;
  bool inside_workspace(const Point& p) const {
    return !workspace || (p.x >= workspace->min.x && p.x <= workspace->max.x &&
                          p.y >= workspace->min.y && p.y <= workspace->max.y);
  }
  // Calls f(cell) for every grid cell the segment may touch, row by row, until f returns false.
  template <class F>
  void for_each_cell_on_segment(const Point& p, const Point& q, F&& f) const;
};

/// Calls f(r, i, u, v, w) for every vertex v = ring[i] of every region ring (numbered r over
/// each region's outer ring then its holes) that turns strictly left between its nearest distinct
/// neighbours u and w and lies in no region's interior: where a shortest path may turn (the
/// reduced visibility graph's nodes, the mesh's corners). Rounding can repeat a vertex, so equal
/// neighbours are skipped rather than read as a straight angle.
template <class F>
void for_each_convex_free_vertex(const CSpace& cs, F&& f) {
  int r = 0;
  auto visit = [&](const std::vector<Point>& ring) {
    const size_t n = ring.size();
    for (size_t i = 0; i < n; ++i) {
      const Point& v = ring[i];
      size_t a = (i + n - 1) % n, b = (i + 1) % n;
      while (a != i && ring[a] == v) a = (a + n - 1) % n;
      while (b != i && ring[b] == v) b = (b + 1) % n;
      if (a == i) continue;  // every vertex of the ring is v
      if (orient(ring[a], v, ring[b]) > 0 && cs.point_is_free(v)) f(r, i, ring[a], v, ring[b]);
    }
    ++r;
  };
  for (const Region& region : cs.regions()) {
    visit(region.outer);
    for (const auto& h : region.holes) visit(h);
  }
}

}  // namespace nanoplan::geometry
