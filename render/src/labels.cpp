// Label placement: a uniform grid of placed boxes keeps each candidate's overlap test local, so
// placing thousands of labels stays near-linear.
#include "labels.hpp"

#include <algorithm>
#include <cmath>
#include <unordered_map>

namespace nanoplan::render {

bool overlap(const LabelBox& a, const LabelBox& b) {
  return std::fabs(a.cx - b.cx) * 2 < a.w + b.w && std::fabs(a.cy - b.cy) * 2 < a.h + b.h;
}

namespace {

class PlacedBoxes {
 public:
  explicit PlacedBoxes(double cell) : cell_(cell) {}

  bool free(const LabelBox& b) const {
    bool clear = true;
    cells(b, [&](long long key) {
      auto it = grid_.find(key);
      if (it == grid_.end()) return;
      for (int i : it->second) clear = clear && !overlap(boxes_[i], b);
    });
    return clear;
  }

  void add(const LabelBox& b) {
    const int id = static_cast<int>(boxes_.size());
    boxes_.push_back(b);
    cells(b, [&](long long key) { grid_[key].push_back(id); });
  }

 private:
  template <class F>
  void cells(const LabelBox& b, F&& f) const {
    const long long x0 = static_cast<long long>(std::floor((b.cx - b.w / 2) / cell_));
    const long long x1 = static_cast<long long>(std::floor((b.cx + b.w / 2) / cell_));
    const long long y0 = static_cast<long long>(std::floor((b.cy - b.h / 2) / cell_));
    const long long y1 = static_cast<long long>(std::floor((b.cy + b.h / 2) / cell_));
    for (long long x = x0; x <= x1; ++x)
      for (long long y = y0; y <= y1; ++y) f(x * 1000003LL + y);
  }

  double cell_;
  std::vector<LabelBox> boxes_;
  std::unordered_map<long long, std::vector<int>> grid_;
};

}  // namespace

std::vector<std::optional<LabelBox>> place_labels(const std::vector<Point>& anchors,
                                                  const std::vector<double>& widths, double height,
                                                  double w, double h) {
  std::vector<std::optional<LabelBox>> out(anchors.size());
  const double widest = widths.empty() ? height : *std::max_element(widths.begin(), widths.end());
  PlacedBoxes placed(std::max(widest, height) * 2);
  // Offsets in units of the label's height: on the anchor, above, below, the sides, corners.
  const double around[9][2] = {{0, 0},  {0, -1},  {0, 1}, {1, 0}, {-1, 0},
                               {1, -1}, {-1, -1}, {1, 1}, {-1, 1}};
  for (size_t i = 0; i < anchors.size(); ++i) {
    // Pixel coordinates of labels are bounded by the drawing, so the grid keys cannot overflow;
    // anchors far outside it are simply not placed.
    if (!(std::fabs(anchors[i].x) < 1e7 && std::fabs(anchors[i].y) < 1e7)) continue;
    for (const auto& o : around) {
      const LabelBox b{anchors[i].x + o[0] * (widths[i] / 2 + height / 2),
                       anchors[i].y + o[1] * height, widths[i], height};
      if (b.cx - b.w / 2 < 0 || b.cx + b.w / 2 > w || b.cy - b.h / 2 < 0 || b.cy + b.h / 2 > h)
        continue;
      if (!placed.free(b)) continue;
      placed.add(b);
      out[i] = b;
      break;
    }
  }
  return out;
}

}  // namespace nanoplan::render
