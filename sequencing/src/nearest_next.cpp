// The nearest-next order for straight travel, with the ready pushes' starts in a uniform grid:
// a pick looks at the cells around the tip instead of at every ready push.
#include "topological_walk.hpp"

#include <nanoplan/sequencing/travel.hpp>

#include <algorithm>
#include <cmath>
#include <limits>

namespace nanoplan::sequencing {
namespace {

using matching::Site;

class GridReady {
 public:
  GridReady(const TravelProblem& p, const std::vector<int>& rank) : p_(p), rank_(rank) {
    const int n = static_cast<int>(p.starts.size());
    double x0 = std::numeric_limits<double>::infinity(), x1 = -x0, y0 = x0, y1 = -x0;
    for (const Site& s : p.starts)
      x0 = std::min(x0, s.x), x1 = std::max(x1, s.x), y0 = std::min(y0, s.y),
      y1 = std::max(y1, s.y);
    const double w = x1 - x0, h = y1 - y0;
    // About one start a cell; long thin boxes get at most n + 1 cells along them.
    cell_ = std::max(std::sqrt(w / n * h), std::max(w, h) / n);
    if (n > 0 && cell_ > 0 && std::isfinite(cell_)) {
      x0_ = x0, y0_ = y0;
      nx_ = 1 + index(w / cell_, n), ny_ = 1 + index(h / cell_, n);
    } else {
      cell_ = 1;  // one cell: every pick scans it
    }
    cells_.resize(static_cast<size_t>(nx_) * static_cast<size_t>(ny_));
    cell_of_.assign(static_cast<size_t>(n), 0), slot_.assign(static_cast<size_t>(n), -1);
    list_pos_.assign(static_cast<size_t>(n), -1);
  }

  void add(int j) {
    const Site& s = p_.starts[static_cast<size_t>(j)];
    const size_t c = cell(column(s.x), row(s.y));
    cell_of_[static_cast<size_t>(j)] = c;
    slot_[static_cast<size_t>(j)] = static_cast<int>(cells_[c].size());
    cells_[c].push_back(j);
    list_pos_[static_cast<size_t>(j)] = static_cast<int>(list_.size());
    list_.push_back(j);
  }
  bool empty() const { return list_.empty(); }

  // The ready push least (travel from `last`'s end, rank), which is what the scan picks: the
  // ranks are distinct, so the order in which pushes are looked at does not matter.
  int take_after(int last) {
    const Site* from = last >= 0        ? &p_.ends[static_cast<size_t>(last)]
                       : p_.robot_start ? &*p_.robot_start
                                        : nullptr;
    const int best = from ? nearest(*from) : lowest_rank();
    remove(best);
    return best;
  }

 private:
  // floor(v) clamped to [0, n - 1], in double before the conversion (v may be huge or NaN).
  static int index(double v, int n) {
    v = std::floor(v);
    return !(v >= 0) ? 0 : v >= n - 1 ? n - 1 : static_cast<int>(v);
  }
  int column(double x) const { return nx_ == 1 ? 0 : index((x - x0_) / cell_, nx_); }
  int row(double y) const { return ny_ == 1 ? 0 : index((y - y0_) / cell_, ny_); }
  size_t cell(int cx, int cy) const {
    return static_cast<size_t>(cy) * static_cast<size_t>(nx_) + static_cast<size_t>(cx);
  }
  // As the planner's travel (the model's distance): std::hypot.
  double travel(const Site& from, int j) const {
    const Site& s = p_.starts[static_cast<size_t>(j)];
    return std::hypot(from.x - s.x, from.y - s.y);
  }

  struct Best {
    int node = -1;
    double cost = std::numeric_limits<double>::infinity();
  };
  void consider(const Site& from, int j, Best& b) const {
    const double c = travel(from, j);
    if (b.node < 0 || c < b.cost || (c == b.cost && rank_[j] < rank_[b.node])) b = {j, c};
  }

  int lowest_rank() const {
    int best = list_.front();
    for (int j : list_)
      if (rank_[j] < rank_[best]) best = j;
    return best;
  }

  // Rings of cells around `from`'s cell (clamped into the grid), nearest first: every start in
  // ring k lies at least (k - 1) cell sides from `from` along one axis (a start's cell and the
  // tip's are found alike, and clamping a site into the grid only hides how far beyond it lies).
  // Rounding in finding a cell is far below a side where the quotient is at most n (elsewhere
  // the site is clamped), hence the small margin. When the rings would have looked at more cells
  // than there are ready pushes, the list is scanned instead.
  int nearest(const Site& from) const {
    const int cx = column(from.x), cy = row(from.y);
    const int last_ring = std::max({cx, nx_ - 1 - cx, cy, ny_ - 1 - cy});
    Best b;
    for (int k = 0; k <= last_ring; ++k) {
      if (b.node >= 0 && (k - 1) * cell_ * (1 - 1e-6) > b.cost) break;
      const int xa = std::max(0, cx - k), xb = std::min(nx_ - 1, cx + k);
      const int ya = std::max(0, cy - k), yb = std::min(ny_ - 1, cy + k);
      const size_t looked = static_cast<size_t>(xb - xa + 1) * static_cast<size_t>(yb - ya + 1);
      if (looked > list_.size() + 8) return scanned(from);
      auto look = [&](int x, int y) {
        for (int j : cells_[cell(x, y)]) consider(from, j, b);
      };
      for (int y = ya; y <= yb; ++y) {
        if (y == cy - k || y == cy + k) {
          for (int x = xa; x <= xb; ++x) look(x, y);
        } else {
          if (cx - k >= 0) look(cx - k, y);
          if (cx + k < nx_) look(cx + k, y);
        }
      }
    }
    return b.node;
  }

  int scanned(const Site& from) const {
    Best b;
    for (int j : list_) consider(from, j, b);
    return b.node;
  }

  void remove(int j) {
    auto& c = cells_[cell_of_[static_cast<size_t>(j)]];
    const int at = slot_[static_cast<size_t>(j)];
    c[static_cast<size_t>(at)] = c.back(), slot_[static_cast<size_t>(c.back())] = at;
    c.pop_back();
    const int pos = list_pos_[static_cast<size_t>(j)];
    list_[static_cast<size_t>(pos)] = list_.back(),
    list_pos_[static_cast<size_t>(list_.back())] = pos;
    list_.pop_back();
  }

  const TravelProblem& p_;
  const std::vector<int>& rank_;
  double x0_ = 0, y0_ = 0, cell_ = 1;
  int nx_ = 1, ny_ = 1;
  std::vector<std::vector<int>> cells_;
  std::vector<size_t> cell_of_;
  std::vector<int> slot_, list_, list_pos_;
};

}  // namespace

OrderResult order_nearest_next(const TravelProblem& problem, const std::vector<int>& rank) {
  check_travel_problem(problem);
  check_ranks(rank, problem.precedence.nodes);
  GridReady ready(problem, rank);
  return topological_walk(problem.precedence, ready);
}

}  // namespace nanoplan::sequencing
