#pragma once
// The subcommands of `nanoplan`, each returning the exit status of the contract.

#include <nanoplan/io/tables.hpp>
#include <nanoplan/matching/hungarian.hpp>
#include <nanoplan/render/svg.hpp>

#include <optional>
#include <string>

namespace nanoplan::cli {

/// `nanoplan assign`: exit 0 ok, 2 infeasible.
int run_assign(const std::string& path);

/// `nanoplan moves`: the tip's trajectory of a valid plan as JSON (and CSV); exit 0, 3 invalid.
int run_moves(const std::string& scene, const std::string& plan, const std::string& out,
              const std::string& csv);

/// `nanoplan apply`: the scene after the first `steps` steps (-1: all); exit 0, 3 invalid.
int run_apply(const std::string& scene, const std::string& plan, long steps,
              const std::string& out);

/// What `nanoplan replan` takes.
struct ReplanArgs {
  std::string scene, plan;          ///< the scene and the plan being executed
  long done = 0;                    ///< steps carried out
  std::string observed;             ///< re-imaged positions (JSON or CSV), or empty
  io::TableOptions table;           ///< how to read a CSV of them
  std::optional<double> tolerance;  ///< the new scene's placement_tolerance
  std::string out, scene_out;       ///< the new plan (empty: stdout) and the scene it plans
};

/// What `nanoplan render` and `nanoplan view` take.
struct PictureArgs {
  std::string scene, plan;     ///< the scene, and the plan (may be empty for render)
  std::string out;             ///< the file to write
  std::string stage;           ///< render only: the figure-1 stage to draw, or empty
  std::string viewport, zoom;  ///< `--viewport x0,y0,x1,y1`, `--zoom all|destinations`
};

/// The view of `--viewport` and `--zoom` (either may be empty); throws InputError when bad.
render::ViewOptions view_options(const std::string& viewport, const std::string& zoom);

/// `nanoplan render`: the SVG of a scene, a plan (violations marked) or a stage; exit 0.
int run_render(const PictureArgs& args);

/// `nanoplan view`: the self-contained HTML viewer of a plan; exit 0.
int run_view(const PictureArgs& args);

/// `nanoplan replan`: plans again from the state after `done` steps; exit 0 ok, 2 infeasible,
/// 3 when the plan is not valid for the scene.
int run_replan(const ReplanArgs& args);

}  // namespace nanoplan::cli
