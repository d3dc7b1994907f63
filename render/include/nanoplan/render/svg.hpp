#pragma once
/// \file SVG pictures of scenes and plans, kept outside the planning core.

#include <nanoplan/planner/planner.hpp>
#include <nanoplan/verify/verify.hpp>

#include <optional>
#include <string>

namespace nanoplan::render {

/// Which panel of the paper's figure 1 to draw.
enum class Stage { Initial, Direct, Extended, Final, All };

/// Parses `initial|direct|extended|final|all`; throws InputError otherwise.
Stage parse_stage(const std::string& name);

/// What a picture frames when no viewport is given.
enum class Zoom {
  All,           ///< everything in the scene
  Destinations,  ///< the pattern: the destinations' bounding box plus a margin
};

/// Parses `all|destinations`; throws InputError otherwise.
Zoom parse_zoom(const std::string& name);

/// Returns `box` when its corners are finite with x0 < x1 and y0 < y1; throws InputError naming
/// `flag` otherwise.
Box checked_viewport(const Box& box, const std::string& flag = "--viewport");

/// Parses `x0,y0,x1,y1` into a checked viewport; throws InputError naming `flag` otherwise.
Box parse_viewport(const std::string& text, const std::string& flag = "--viewport");

/// The part of the scene a picture shows, at its defaults (everything).
struct ViewOptions {
  std::optional<Box> viewport;  ///< scene coordinates shown, when given (it wins over `zoom`)
  Zoom zoom = Zoom::All;        ///< what is framed without a viewport
};

/// Options of `render_svg`, at their defaults.
struct SvgOptions {
  ViewOptions view;                            ///< what is shown
  const verify::Report* violations = nullptr;  ///< when given, each violation is marked
};

/// Draws the scene, its C-space regions and (when given) the plan: obstacles filled, regions
/// outlined, objects, destinations, pushes by kind with arrowheads and step numbers placed
/// without overlap (the order by colour where numbers are left out), dashed travel, stuck and
/// unreachable marked; axis ticks in the scene's units, a legend and a scale bar beside it.
std::string render_svg(const Scene& scene, const std::vector<geometry::Region>& cspace,
                       const Plan* plan, const SvgOptions& options = SvgOptions{});

/// Throws InputError (naming `plan_name` and the first step that disagrees) unless the plan's
/// steps name objects and destinations of `scene` and each starts where its object then is:
/// a plan of another scene is refused before anything is drawn.
void check_plan_of_scene(const Scene& scene, const Plan& plan, const std::string& plan_name);

/// Draws one stage of the pipeline or all four side by side, running the planner's stages.
std::string render_stages_svg(const Scene& scene, Stage stage,
                              const ViewOptions& view = ViewOptions{});

}  // namespace nanoplan::render
