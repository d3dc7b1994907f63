#pragma once
// A uniform grid over points, about two per cell: nearest-neighbour and cell-by-cell range
// queries for the certified sparse assignment.

#include <nanoplan/matching/bipartite.hpp>

#include <algorithm>
#include <cstddef>
#include <vector>

namespace nanoplan::matching {

class SiteGrid {
 public:
  /// \pre every coordinate and the extent of the sites are finite (SiteGrid::usable).
  explicit SiteGrid(const std::vector<Site>& sites);
  /// True when the sites' bounding box has a finite extent (no grid otherwise).
  static bool usable(const std::vector<Site>& sites);

  /// The k sites nearest to q (fewer when there are fewer), nearest first, ties by index.
  /// Distances are compared squared: exact only while those neither overflow nor underflow
  /// (the sparse graph normalises its sites to the unit box for that).
  std::vector<int> nearest(Site q, std::size_t k) const;

  /// Number of cells.
  std::size_t cells() const { return start_.size() - 1; }
  /// The sites of cell `cell`, as a range into one array.
  const int* begin(std::size_t cell) const { return order_.data() + start_[cell]; }
  const int* end(std::size_t cell) const { return order_.data() + start_[cell + 1]; }
  /// The cell a site is in.
  std::size_t cell_of_site(int site) const { return site_cell_[static_cast<std::size_t>(site)]; }

  /// Calls f(cell, distance from q to the cell) for every cell within distance `radius` of q
  /// (a conservative superset: cells of the bounding square that are not farther than radius).
  template <class F>
  void for_each_cell_near(Site q, double radius, F&& f) const {
    for_each_cell_near(
        q, radius, 1, [](std::size_t, double) { return true; }, f);
  }

  /// Number of blocks of `side` x `side` cells (the last row and column of blocks may be short).
  std::size_t blocks(long side) const {
    return static_cast<std::size_t>(((nx_ + side - 1) / side) * ((ny_ + side - 1) / side));
  }
  /// The block of `side` x `side` cells a cell is in.
  std::size_t block_of_cell(std::size_t cell, long side) const {
    const long cx = static_cast<long>(cell) % nx_, cy = static_cast<long>(cell) / nx_;
    return static_cast<std::size_t>((cy / side) * ((nx_ + side - 1) / side) + cx / side);
  }

  /// As for_each_cell_near, block by block: a block for which keep(block, distance from q to the
  /// block) is false is skipped whole. A search whose radius is set by an outlier visits a few
  /// blocks where it would visit hundreds of cells.
  template <class Keep, class F>
  void for_each_cell_near(Site q, double radius, long side, Keep&& keep, F&& f) const {
    if (!(radius > 0)) return;
    const long x0 = clamp_x((q.x - radius - x0_) / cell_),
               x1 = clamp_x((q.x + radius - x0_) / cell_);
    const long y0 = clamp_y((q.y - radius - y0_) / cell_),
               y1 = clamp_y((q.y + radius - y0_) / cell_);
    const long bnx = (nx_ + side - 1) / side;
    for (long by = y0 / side; by <= y1 / side; ++by)
      for (long bx = x0 / side; bx <= x1 / side; ++bx) {
        const long bx1 = std::min(nx_ - 1, bx * side + side - 1),
                   by1 = std::min(ny_ - 1, by * side + side - 1);
        const double d = distance_to_cells(q, bx * side, bx1, by * side, by1);
        if (!(d < radius) || !keep(static_cast<std::size_t>(by * bnx + bx), d)) continue;
        for (long cy = std::max(y0, by * side); cy <= std::min(y1, by1); ++cy)
          for (long cx = std::max(x0, bx * side); cx <= std::min(x1, bx1); ++cx) {
            const double dc = distance_to_cells(q, cx, cx, cy, cy);
            if (dc < radius) f(static_cast<std::size_t>(cy * nx_ + cx), dc);
          }
      }
  }

  /// Block by block outward from q's block, ring by ring of blocks, while `radius()` (which may
  /// shrink as the search goes, never grow) reaches them: f(cell, distance) for every cell of a
  /// kept block nearer to q than radius(), keep(block, distance) deciding as in
  /// for_each_cell_near. A search that tightens as it finds better sites stops where it must,
  /// without a radius known beforehand.
  template <class Radius, class Keep, class F>
  void for_each_cell_outward(Site q, long side, Radius&& radius, Keep&& keep, F&& f) const {
    const long bnx = (nx_ + side - 1) / side, bny = (ny_ + side - 1) / side;
    const long bqx = clamp_x((q.x - x0_) / cell_) / side, bqy = clamp_y((q.y - y0_) / cell_) / side;
    const long rings = std::max({bqx, bnx - 1 - bqx, bqy, bny - 1 - bqy});
    const auto visit = [&](long bx, long by) {
      const long cx0 = bx * side, cx1 = std::min(nx_ - 1, cx0 + side - 1);
      const long cy0 = by * side, cy1 = std::min(ny_ - 1, cy0 + side - 1);
      const double d = distance_to_cells(q, cx0, cx1, cy0, cy1);
      if (!(d < radius()) || !keep(static_cast<std::size_t>(by * bnx + bx), d)) return;
      for (long cy = cy0; cy <= cy1; ++cy)
        for (long cx = cx0; cx <= cx1; ++cx) {
          const double dc = distance_to_cells(q, cx, cx, cy, cy);
          if (dc < radius()) f(static_cast<std::size_t>(cy * nx_ + cx), dc);
        }
    };
    for (long s = 0; s <= rings; ++s) {
      // Every later ring lies outside the square of the blocks visited so far.
      if (s > 0 && !(outside_distance(q, std::max(0L, (bqx - s + 1) * side),
                                      std::min(nx_ - 1, (bqx + s) * side - 1),
                                      std::max(0L, (bqy - s + 1) * side),
                                      std::min(ny_ - 1, (bqy + s) * side - 1)) < radius()))
        return;
      for (long by = std::max(0L, bqy - s); by <= std::min(bny - 1, bqy + s); ++by) {
        if (by == bqy - s || by == bqy + s) {  // the ring's top or bottom row: every block
          for (long bx = std::max(0L, bqx - s); bx <= std::min(bnx - 1, bqx + s); ++bx)
            visit(bx, by);
          continue;
        }
        if (bqx - s >= 0) visit(bqx - s, by);  // else its two ends
        if (bqx + s < bnx) visit(bqx + s, by);
      }
    }
  }

 private:
  long clamp_x(double t) const;
  long clamp_y(double t) const;
  // From q to the cells [cx0, cx1] x [cy0, cy1] (0 inside).
  double distance_to_cells(Site q, long cx0, long cx1, long cy0, long cy1) const;
  // A lower bound on the distance from q to every cell outside the square of s rings around
  // (qx, qy), q's clamped cell; infinite when that square covers the grid.
  double unvisited_distance(Site q, long qx, long qy, long s) const;
  // A lower bound on the distance from q to every cell outside cells [cx0, cx1] x [cy0, cy1];
  // infinite when they cover the grid.
  double outside_distance(Site q, long cx0, long cx1, long cy0, long cy1) const;

  double x0_ = 0, y0_ = 0, cell_ = 1;
  long nx_ = 1, ny_ = 1;
  std::vector<int> start_, order_;
  std::vector<std::size_t> site_cell_;
  const std::vector<Site>* sites_;
};

}  // namespace nanoplan::matching
