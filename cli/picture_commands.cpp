// The pictures: `render` (SVG) and `view` (the HTML viewer). A plan of another scene is refused;
// a plan the verifier rejects is drawn with each violation marked, and said so on stderr.
#include "commands.hpp"

#include <nanoplan/io/json.hpp>
#include <nanoplan/planner/planner.hpp>
#include <nanoplan/render/svg.hpp>
#include <nanoplan/render/viewer.hpp>
#include <nanoplan/verify/verify.hpp>

#include <iostream>

namespace nanoplan::cli {
namespace {

std::vector<geometry::Region> regions_of(const Scene& scene) {
  return geometry::CSpace(obstacle_shapes(scene), cspace_options(scene, scene.options)).regions();
}

// The plan, checked to belong to the scene, and the verifier's report on it.
std::pair<Plan, verify::Report> plan_of(const Scene& scene, const std::string& scene_path,
                                        const std::string& plan_path) {
  Plan plan = io::read_plan_file(plan_path);
  render::check_plan_of_scene(scene, plan, io::input_name(plan_path));
  verify::Report report = verify::verify_plan(scene, plan);
  if (!report.valid)
    std::cerr << "nanoplan: warning: " << io::input_name(plan_path) << " is not a valid plan of "
              << io::input_name(scene_path) << " (" << report.violations.size()
              << " violations, marked on the picture; see nanoplan verify)\n";
  return {std::move(plan), std::move(report)};
}

}  // namespace

render::ViewOptions view_options(const std::string& viewport, const std::string& zoom) {
  render::ViewOptions v;
  if (!viewport.empty()) v.viewport = render::parse_viewport(viewport);
  if (!zoom.empty()) v.zoom = render::parse_zoom(zoom);
  return v;
}

int run_render(const PictureArgs& a) {
  const Scene scene = io::read_scene_file(a.scene);
  const render::ViewOptions view = view_options(a.viewport, a.zoom);
  std::string picture;
  if (!a.stage.empty()) {
    picture = render::render_stages_svg(scene, render::parse_stage(a.stage), view);
  } else if (a.plan.empty()) {
    picture = render::render_svg(scene, regions_of(scene), nullptr, {view, nullptr});
  } else {
    const auto [plan, report] = plan_of(scene, a.scene, a.plan);
    picture = render::render_svg(scene, regions_of(scene), &plan,
                                 {view, report.valid ? nullptr : &report});
  }
  io::write_text_file_atomically(a.out, picture);
  return 0;
}

int run_view(const PictureArgs& a) {
  const Scene scene = io::read_scene_file(a.scene);
  const auto [plan, report] = plan_of(scene, a.scene, a.plan);
  render::ViewerOptions options;
  options.title = "nanoplan: " + io::input_name(a.plan);
  options.violations = report.valid ? nullptr : &report;
  io::write_text_file_atomically(
      a.out, render::render_viewer_html(scene, regions_of(scene), plan, options));
  return 0;
}

}  // namespace nanoplan::cli
