#pragma once
/// \file The configuration space: one closed polygonal region per obstacle (its offset by the
/// clearance, corners replaced by tangent segments), and exact queries against it.

#include <nanoplan/geometry/types.hpp>
#include <nanoplan/model/measure.hpp>

#include <cstdint>
#include <memory>
#include <optional>
#include <vector>

namespace nanoplan::geometry {

/// Options of the C-space construction, at their documented defaults.
struct CSpaceOptions {
  double max_arc_angle_deg = 22.5;  ///< in [0.1, 180]: largest arc spanned by one tangent segment
  std::optional<Box> workspace;     ///< closed rectangle every free point lies in, if any
  /// >= 0: every region reaches this much beyond its clearance along the obstacle's edges, and its
  /// corners are chords of that circle, as few as keep the clearance plus a quarter of the margin
  /// (where a band this thin would need more than max_arc_angle_deg gives, tangent segments).
  /// The certificate is against the clearance alone. 0: the plain offset.
  double margin = 0;
};

/// The documented defaults: 22.5 degree tangent segments, no workspace.
inline CSpaceOptions default_cspace_options() {
  return CSpaceOptions{};
}

/// One connected piece of an obstacle's C-space region: a polygon with holes whose double
/// vertices are exact. The outer ring runs counter-clockwise and holes clockwise, so the
/// region's interior is always on the left of an edge.
struct Region {
  std::vector<Point> outer;               ///< outer boundary, counter-clockwise
  std::vector<std::vector<Point>> holes;  ///< holes, clockwise
  int obstacle = -1;                      ///< index of the obstacle it belongs to
  /// True when this is the offset of the obstacle's convex hull: the conservative fallback for
  /// nearly degenerate input whose exact offset could not be rounded to doubles (its notches
  /// are forbidden too); false for the exact construction within the arc bound.
  bool hull = false;
};

/// The boundary edges that blocked a caller's recent segments, tried first by the hinted
/// segment_is_safe: many segments from one point end in the same few shadows.
struct BlockingHint {
  static constexpr int kEdges = 8;   ///< edges remembered, most recent first
  std::uint32_t edges[kEdges] = {};  ///< their indices in the C-space's boundary
  int count = 0;                     ///< how many are set
};

/// Boundary edges near a point that hide much of the plane from it (CSpace::shadows_near).
struct Shadows {
  static constexpr int kEdges = 12;  ///< edges kept, the widest seen from the point first
  Point from;                        ///< the point they hide things from
  std::uint32_t edges[kEdges] = {};  ///< their indices in the C-space's boundary
  signed char side[kEdges] = {};     ///< the orientation of (edge, point): 1 left, -1 right
  int count = -1;                    ///< how many are set; -1 until shadows_near fills it
};

/// Builds and queries the C-space of a set of obstacles. Immutable once built; queries are
/// const and may run from several threads.
class CSpace {
 public:
  /// Builds the regions. Polygons may run either way (repeated vertices are dropped).
  /// \pre checked, std::invalid_argument otherwise: every polygon simple with at least one vertex;
  /// coordinates and clearances finite, at most 1e15 in magnitude; clearance >= 0, and > 0 for
  /// points and segments; max_arc_angle_deg in [0.1, 180].
  CSpace(const std::vector<ObstacleShape>& obstacles, const CSpaceOptions& options);
  ~CSpace();
  CSpace(CSpace&&) noexcept;
  CSpace& operator=(CSpace&&) noexcept;

  /// The regions, obstacle by obstacle.
  const std::vector<Region>& regions() const;
  /// The workspace the C-space was built with.
  const std::optional<Box>& workspace() const;

  /// True when no point of the closed segment pq enters the interior of a region or leaves the
  /// workspace: exact orientation predicates, candidate edges from a uniform grid.
  bool segment_is_safe(const Point& p, const Point& q) const;
  /// segment_is_safe(p, q), the same answer whatever the hint holds, faster when it holds an
  /// edge that blocks pq (tried first); remembers the edge that blocked pq.
  bool segment_is_safe(const Point& p, const Point& q, BlockingHint& hint) const;
  /// The boundary edges near `from` (within a few cells of the index) that span the widest
  /// angles seen from it, for box_is_hidden.
  Shadows shadows_near(const Point& from) const;
  /// True when no segment from `shadows.from` to a point of the closed box is safe, shown by
  /// one of the edges of `shadows` that every such segment properly crosses (false proves
  /// nothing): many points are then known blocked at once, none of them queried. False for a
  /// box with a non-finite coordinate or its least corner above its greatest.
  /// \pre `shadows` came from this C-space's shadows_near (edge indices out of range are skipped).
  bool box_is_hidden(const Shadows& shadows, const Box& box) const;
  /// The same answer from every edge of every region, without the index (the test oracle).
  bool segment_is_safe_brute_force(const Point& p, const Point& q) const;
  /// True when every segment of the polyline is safe.
  bool path_is_safe(const Polyline& path) const;
  /// True when the point is in no region's interior and inside the workspace.
  bool point_is_free(const Point& p) const;

  /// A copy of this C-space with `extra` obstacles added (their regions numbered after the
  /// existing obstacles); the existing regions are reused, not rebuilt. \pre as the constructor's.
  CSpace with_extra_obstacles(const std::vector<ObstacleShape>& extra) const;

  /// A copy holding only the regions whose bounding box meets the closed `window`: its free
  /// space contains this one's, and a segment inside the window is safe in both or in neither.
  /// Nothing is rebuilt but the index.
  CSpace restricted_to(const Box& window) const;

  /// Number of region boundary edges (for statistics).
  std::size_t edge_count() const;

  struct Impl;  ///< private; defined in the geometry sources

 private:
  explicit CSpace(std::unique_ptr<Impl> impl);
  std::unique_ptr<Impl> impl_;
};

/// Exactly: does `o` lie closer to `path` than min(`limit`, |o - path.front()|)? This is the
/// contract's rule 3 (a resting object disturbed by a push). \pre path is not empty.
bool disturbs(const Point& o, const Polyline& path, double limit);

/// Exactly: is the distance from `o` to `path` strictly less than `limit`?
bool closer_than(const Point& o, const Polyline& path, double limit);

}  // namespace nanoplan::geometry
