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

/// Throws InputError (naming `plan_name` and the first step that disagrees) unless the plan's
/// steps name objects and destinations of `scene` and each starts where its object then is:
/// a plan of another scene is refused before anything is drawn.
void check_plan_of_scene(const Scene& scene, const Plan& plan, const std::string& plan_name);

/// Draws one stage of the pipeline or all four side by side, running the planner's stages.
std::string render_stages_svg(const Scene& scene, Stage stage);

}  // namespace nanoplan::render
