#pragma once
// A uniform grid over points, about two per cell: nearest-neighbour and cell-by-cell range
// queries for the certified sparse assignment.

#include <nanoplan/matching/bipartite.hpp>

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
    if (!(radius > 0)) return;
    const long x0 = clamp_x((q.x - radius - x0_) / cell_),
               x1 = clamp_x((q.x + radius - x0_) / cell_);
    const long y0 = clamp_y((q.y - radius - y0_) / cell_),
               y1 = clamp_y((q.y + radius - y0_) / cell_);
    for (long cy = y0; cy <= y1; ++cy)
      for (long cx = x0; cx <= x1; ++cx) {
        const double d = distance_to_cell(q, cx, cy);
        if (d < radius) f(static_cast<std::size_t>(cy * nx_ + cx), d);
      }
  }

 private:
  long clamp_x(double t) const;
  long clamp_y(double t) const;
  double distance_to_cell(Site q, long cx, long cy) const;

  double x0_ = 0, y0_ = 0, cell_ = 1;
  long nx_ = 1, ny_ = 1;
  std::vector<int> start_, order_;
  std::vector<std::size_t> site_cell_;
  const std::vector<Site>* sites_;
};

}  // namespace nanoplan::matching
