#pragma once
/// \file The step-through viewer: one self-contained HTML page that plays a plan.

#include <nanoplan/planner/planner.hpp>
#include <nanoplan/verify/verify.hpp>

#include <string>
#include <vector>

namespace nanoplan::render {

/// Options of the viewer page, at their defaults.
struct ViewerOptions {
  std::string title = "nanoplan";              ///< the page's title
  const verify::Report* violations = nullptr;  ///< when given, each violation is marked
};

/// One HTML file with everything inline (no network, no other file): a canvas that plays the
/// plan step by step (state after each step, the current push and the tip's travel to it),
/// play/pause, a step slider, keys, zoom and pan, hover for ids, the cost so far; `#step=K`
/// opens it at step K, and `&dump=1` writes the positions into `<pre id="state">`.
/// \pre `plan` is a plan of `scene` (see check_plan_of_scene).
std::string render_viewer_html(const Scene& scene, const std::vector<geometry::Region>& cspace,
                               const Plan& plan, const ViewerOptions& options = ViewerOptions{});

}  // namespace nanoplan::render
