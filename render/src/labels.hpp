#pragma once
// Private: placing step numbers on a picture so that no two overlap.

#include <nanoplan/model/point.hpp>

#include <optional>
#include <vector>

namespace nanoplan::render {

/// A label's box in pixels, by its centre.
struct LabelBox {
  double cx, cy, w, h;
};

/// Greedy placement in order: each label tries its anchor, then eight positions around it, and
/// takes the first whose box lies inside the w x h area and overlaps no label placed before;
/// none free leaves it out (nullopt). `widths[i]` is label i's width, all of height `height`.
std::vector<std::optional<LabelBox>> place_labels(const std::vector<Point>& anchors,
                                                  const std::vector<double>& widths, double height,
                                                  double w, double h);

/// True when the two boxes share interior points.
bool overlap(const LabelBox& a, const LabelBox& b);

}  // namespace nanoplan::render
