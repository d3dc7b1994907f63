// The `nanoplan` command: plan, verify, render, view, generate, assign, scene, moves, apply, replan
// (docs/FORMATS.md). Every error of the user's making is one line on stderr and exit 1, with
// nothing written.
#include "commands.hpp"

#include <nanoplan/io/json.hpp>
#include <nanoplan/io/tables.hpp>
#include <nanoplan/model/names.hpp>
#include <nanoplan/model/options.hpp>
#include <nanoplan/model/warnings.hpp>
#include <nanoplan/planner/planner.hpp>
#include <nanoplan/render/svg.hpp>
#include <nanoplan/scenes/generate.hpp>
#include <nanoplan/verify/verify.hpp>

#include <CLI/CLI.hpp>

#include <iostream>
#include <map>

namespace {

using namespace nanoplan;

// Messages echo ids and values from the files: keep them on one line whatever those hold.
std::string one_line(std::string text) {
  for (char& c : text)
    if (c == '\n' || c == '\r') c = ' ';
  return text;
}

int run_plan(const std::string& scene_path, const std::string& out, const std::string& svg,
             const render::ViewOptions& view, const std::map<std::string, std::string>& overrides,
             bool progress) {
  Scene scene = io::read_scene_file(scene_path);
  for (const std::string& w : scene_warnings(scene))
    std::cerr << "nanoplan: warning: " << w << "\n";
  PlannerOptions options = scene.options;
  for (const auto& [name, value] : overrides)
    set_planner_option(options, name, value, "<command line>", "--" + name);
  scene.options = options;
  ProgressFn say;
  if (progress) say = [](const std::string& m) { std::cerr << "nanoplan: " << m << "\n"; };
  Plan plan = plan_scene(scene, options, say);
  std::string text = io::write_plan(plan);
  std::string picture;
  if (!svg.empty())
    picture = render::render_svg(
        scene, geometry::CSpace(obstacle_shapes(scene), cspace_options(scene, options)).regions(),
        &plan, {view, nullptr});
  // Written only once everything succeeded.
  if (!svg.empty()) io::write_text_file_atomically(svg, picture);
  if (out.empty())
    std::cout << text;
  else
    io::write_text_file_atomically(out, text);
  return plan.status == PlanStatus::Ok ? 0 : 2;
}

int run_verify(const std::string& scene_path, const std::string& plan_path, double tolerance) {
  Scene scene = io::read_scene_file(scene_path);
  Plan plan = io::read_plan_file(plan_path);
  verify::VerifyOptions vo = verify::default_verify_options();
  vo.tolerance = tolerance;
  verify::Report r = verify::verify_plan(scene, plan, vo);
  for (const auto& v : r.violations) std::cout << v << "\n";
  if (r.valid)
    std::cout << "valid: " << plan.steps.size() << " steps, status " << to_string(plan.status)
              << (tolerance > 0 ? ", tolerance " + std::to_string(tolerance)
                                : std::string(", exact"))
              << "\n";
  return r.valid ? 0 : 3;
}

}  // namespace

int main(int argc, char** argv) {
  CLI::App app{"nanoplan: plans the assembly of 2-D particle patterns by pushing", "nanoplan"};
  app.require_subcommand(1);
  app.set_version_flag("--version", "nanoplan 0.1.0");

  std::string scene, plan_file, out, svg, stage, layout_out;
  std::map<std::string, std::string> overrides;
  bool progress = false;
  auto* plan = app.add_subcommand(
      "plan", "Plan a scene; writes the plan JSON (exit 0 ok, 2 infeasible, 1 bad input)");
  plan->add_option("scene", scene, "Scene JSON (nanoplan-scene/1)")->required();
  plan->add_option("-o,--output", out, "Plan JSON to write (default: standard output)");
  plan->add_option("--svg", svg, "Also draw the plan as SVG");
  nanoplan::cli::PictureArgs pictures;
  auto add_view_options = [&pictures](CLI::App* cmd) {
    auto* vp = cmd->add_option("--viewport", pictures.viewport,
                               "Show only x0,y0,x1,y1 (scene coordinates)");
    cmd->add_option("--zoom", pictures.zoom,
                    "Frame everything (all) or the destinations' pattern (destinations)")
        ->excludes(vp);
  };
  add_view_options(plan);
  plan->add_flag("--progress", progress, "Report stages on standard error");
  for (const std::string& n : planner_option_names())
    plan->add_option_function<std::string>(
        "--" + n, [n, &overrides](const std::string& v) { overrides[n] = v; },
        planner_option_help(n));

  double tolerance = 0;
  auto* verify = app.add_subcommand(
      "verify", "Check a plan against a scene, exactly (exit 0 valid, 3 invalid, 1 bad input)");
  verify->add_option("scene", scene, "Scene JSON")->required();
  verify->add_option("plan", plan_file, "Plan JSON")->required();
  verify->add_option("--tolerance", tolerance, "Accept positions within T and distances short by T")
      ->check(CLI::NonNegativeNumber);

  auto* render = app.add_subcommand("render", "Draw a scene and optionally its plan as SVG");
  render->add_option("scene", scene, "Scene JSON")->required();
  render->add_option("plan", plan_file, "Plan JSON");
  render->add_option("-o,--output", out, "SVG file to write")->required();
  render->add_option("--stage", stage,
                     "Run the planner and draw a stage: initial, direct, extended, final or all");
  add_view_options(render);

  auto* view = app.add_subcommand(
      "view", "Write a self-contained HTML page that plays a plan step by step (open #step=K)");
  view->add_option("scene", scene, "Scene JSON")->required();
  view->add_option("plan", plan_file, "Plan JSON")->required();
  view->add_option("-o,--output", out, "HTML file to write")->required();

  GenerateOptions go = default_generate_options();
  auto* generate = app.add_subcommand("generate", "Make a reproducible random scene");
  generate->add_option("--objects", go.objects, "Number of objects");
  generate->add_option("--destinations", go.destinations,
                       "Number of destinations (default: as many as objects)");
  generate->add_option("--obstacles", go.obstacles, "Number of obstacles (default: the layout's)");
  generate->add_option("--layout", go.layout,
                       "uniform, lattice, cups, corridor, wires, discs, array or degenerate");
  generate->add_option("--seed", go.seed, "Random seed");
  generate->add_option("--size", go.size, "Side of the square scene (default: from the counts)");
  generate->add_option("--radius", go.radius, "Object radius");
  generate->add_option("--clearance-min", go.clearance_min, "Smallest obstacle clearance");
  generate->add_option("--clearance-max", go.clearance_max, "Largest obstacle clearance");
  generate->add_option("--density", go.density, "discs layout: fraction of the workspace covered");
  generate->add_option("--grid", go.grid, "array layout: traps per side (30)");
  generate->add_option("--load", go.load, "array layout: probability a trap holds an atom (0.5)");
  generate->add_option(
      "--block", go.block,
      "array layout: side of the centred target block (0: 10 % more atoms than sites)");
  generate->add_option("--spacing", go.spacing, "array layout: trap spacing (0: four radii)");
  generate->add_option("--interference", go.interference,
                       "array layout: interference distance (0: the spacing)");
  generate->add_option("-o,--output", layout_out, "Scene JSON to write (default: standard output)");

  std::string matrix;
  auto* assign = app.add_subcommand(
      "assign", "Solve a rectangular assignment problem (exit 0 ok, 2 infeasible)");
  assign->add_option("matrix", matrix, "First line 'rows cols', then the rows; inf = forbidden")
      ->required();

  io::TableOptions to = io::default_table_options();
  std::string objects_csv, destinations_csv, obstacles_file, scene_out;
  double image_height = 0, interference = 0;
  auto* table = app.add_subcommand(
      "scene", "Build a scene from CSV tables (Gwyddion, ImageJ) and an obstacle file");
  table->add_option("--objects", objects_csv, "CSV of the particles (header row; '-': stdin)")
      ->required();
  table->add_option("--destinations", destinations_csv, "CSV of the destinations")->required();
  table->add_option("--obstacles", obstacles_file,
                    "JSON array of {id, clearance, polygon} or CSV rows obstacle,x,y[,clearance]");
  table->add_option("--x", to.x_column, "Header of the x column (default x)");
  table->add_option("--y", to.y_column, "Header of the y column (default y)");
  table->add_option("--id", to.id_column, "Header of the id column, if any (default id)");
  table->add_option("--type", to.type_column, "Header of the type column, if any (default type)");
  table->add_option("--scale", to.scale, "Multiply every coordinate by this (a unit change)");
  table->add_option("--image-height", image_height,
                    "Image coordinates with y down: y becomes this minus y (before scaling)");
  table->add_option("--clearance", to.clearance, "Clearance of obstacles that give none");
  table->add_option("--radius", to.radius, "The scene's object radius");
  table->add_option("--interference", interference, "A fixed interference distance");
  table->add_option("--units", to.units, "The scene's unit name (default nm)");
  table->add_option("--push-speed", to.tip.push_speed, "robot: push speed, length per second");
  table->add_option("--travel-speed", to.tip.travel_speed,
                    "robot: lifted speed, length per second");
  table->add_option("--tip-radius", to.tip.tip_radius, "robot: tip radius");
  table->add_option("--land-s", to.tip.land_s, "robot: seconds to land the tip");
  table->add_option("--lift-s", to.tip.lift_s, "robot: seconds to lift it");
  table->add_option("--reapproach-deg", to.tip.reapproach_deg,
                    "robot: corners turning more than this are re-approached (30)");
  table->add_option("-o,--output", scene_out, "Scene JSON to write (default: standard output)");

  std::string moves_csv;
  auto* moves = app.add_subcommand(
      "moves",
      "The tip's trajectory of a plan, with its execution time (needs the robot's speeds)");
  moves->add_option("scene", scene, "Scene JSON with robot.push_speed and robot.travel_speed")
      ->required();
  moves->add_option("plan", plan_file, "Plan JSON")->required();
  moves->add_option("-o,--output", out, "Moves JSON to write (default: standard output)");
  moves->add_option("--csv", moves_csv, "Also write the moves as CSV");

  long apply_steps = -1;
  auto* apply = app.add_subcommand("apply", "The scene after the first K steps of a plan");
  apply->add_option("scene", scene, "Scene JSON")->required();
  apply->add_option("plan", plan_file, "Plan JSON")->required();
  apply->add_option("--steps", apply_steps, "Steps carried out (default: all)")
      ->check(CLI::NonNegativeNumber);
  apply->add_option("-o,--output", out, "Scene JSON to write (default: standard output)");

  nanoplan::cli::ReplanArgs ra;
  double replan_tolerance = 0;
  auto* replan = app.add_subcommand(
      "replan", "Plan again after K steps, from re-imaged positions (exit 0 ok, 2 infeasible)");
  replan->add_option("scene", ra.scene, "Scene JSON")->required();
  replan->add_option("plan", ra.plan, "Plan JSON being carried out")->required();
  replan->add_option("--done", ra.done, "Steps carried out before re-imaging")
      ->required()
      ->check(CLI::NonNegativeNumber);
  replan->add_option("--observed", ra.observed,
                     "Re-imaged positions: {\"objects\": [...]} JSON or a CSV as for `scene`");
  replan
      ->add_option("--tolerance", replan_tolerance,
                   "placement_tolerance of the new scene: objects this close stay")
      ->check(CLI::NonNegativeNumber);
  replan->add_option("--x", ra.table.x_column, "CSV: header of the x column (default x)");
  replan->add_option("--y", ra.table.y_column, "CSV: header of the y column (default y)");
  replan->add_option("--id", ra.table.id_column, "CSV: header of the id column (default id)");
  replan->add_option("--scale", ra.table.scale, "CSV: multiply every coordinate by this");
  replan->add_option("--image-height", image_height, "CSV: image coordinates, y down");
  replan->add_option("-o,--output", ra.out, "Plan JSON to write (default: standard output)");
  replan->add_option("--scene-out", ra.scene_out, "The re-imaged scene it planned, to write")
      ->required();

  try {
    app.parse(argc, argv);
  } catch (const CLI::CallForHelp& e) {
    return app.exit(e);
  } catch (const CLI::CallForAllHelp& e) {
    return app.exit(e);
  } catch (const CLI::CallForVersion& e) {
    return app.exit(e);
  } catch (const CLI::ParseError& e) {
    std::cerr << "nanoplan: " << one_line(e.what()) << " (see nanoplan --help)\n";
    return 1;
  }
  try {
    if (*plan)
      return run_plan(scene, out, svg,
                      nanoplan::cli::view_options(pictures.viewport, pictures.zoom), overrides,
                      progress);
    if (*verify) return run_verify(scene, plan_file, tolerance);
    pictures.scene = scene, pictures.plan = plan_file, pictures.out = out, pictures.stage = stage;
    if (*render) return nanoplan::cli::run_render(pictures);
    if (*view) return nanoplan::cli::run_view(pictures);
    if (*generate) {
      std::string text = io::write_scene(generate_scene(go));
      if (layout_out.empty())
        std::cout << text;
      else
        io::write_text_file_atomically(layout_out, text);
      return 0;
    }
    if (*assign) return nanoplan::cli::run_assign(matrix);
    if (*moves) return nanoplan::cli::run_moves(scene, plan_file, out, moves_csv);
    if (*apply) return nanoplan::cli::run_apply(scene, plan_file, apply_steps, out);
    if (*replan) {
      if (replan->count("--tolerance")) ra.tolerance = replan_tolerance;
      if (replan->count("--image-height")) ra.table.image_height = image_height;
      return nanoplan::cli::run_replan(ra);
    }
    if (*table) {
      if (table->count("--image-height")) to.image_height = image_height;
      if (table->count("--interference")) to.interference = interference;
      const Scene built = io::scene_from_tables(
          io::read_text_file(objects_csv), io::input_name(objects_csv),
          io::read_text_file(destinations_csv), io::input_name(destinations_csv),
          obstacles_file.empty() ? "" : io::read_text_file(obstacles_file),
          io::input_name(obstacles_file), to);
      const std::string text = io::write_scene(built);
      if (scene_out.empty())
        std::cout << text;
      else
        io::write_text_file_atomically(scene_out, text);
      return 0;
    }
  } catch (const InputError& e) {
    std::cerr << "nanoplan: " << one_line(e.what()) << "\n";
    return 1;
  } catch (const std::bad_alloc&) {
    std::cerr << "nanoplan: internal error: out of memory\n";
    return 4;
  } catch (const std::exception& e) {
    // Not the user's input: a broken invariant or a failed resource. Nothing was written.
    std::cerr << "nanoplan: internal error: " << one_line(e.what()) << "\n";
    return 4;
  } catch (...) {
    std::cerr << "nanoplan: internal error: unknown exception\n";
    return 4;
  }
  return 1;
}
