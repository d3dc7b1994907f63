#pragma once
/// \file SVG pictures of scenes and plans, kept outside the planning core.

#include <nanoplan/planner/planner.hpp>

#include <optional>
#include <string>

namespace nanoplan::render {

/// Which panel of the paper's figure 1 to draw.
enum class Stage { Initial, Direct, Extended, Final, All };

/// Parses `initial|direct|extended|final|all`; throws InputError otherwise.
Stage parse_stage(const std::string& name);

/// Draws the scene, its C-space regions and (when given) the plan: obstacles filled, regions
/// outlined, objects, destinations, pushes by kind with step numbers, dashed travel, stuck and
/// unreachable marked, a legend and a scale bar.
std::string render_svg(const Scene& scene, const std::vector<geometry::Region>& cspace,
                       const Plan* plan);

/// Draws one stage of the pipeline or all four side by side, running the planner's stages.
std::string render_stages_svg(const Scene& scene, Stage stage);

}  // namespace nanoplan::render
