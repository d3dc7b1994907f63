// The closed loop around the planner: `moves` (the tip's trajectory), `apply` (the scene after
// some steps) and `replan` (plan again from re-imaged positions). Each checks the plan against
// the scene first, as `verify` does, and writes nothing when anything fails.
#include "commands.hpp"

#include <nanoplan/io/json.hpp>
#include <nanoplan/io/moves.hpp>
#include <nanoplan/io/tables.hpp>
#include <nanoplan/model/measure.hpp>
#include <nanoplan/planner/moves.hpp>
#include <nanoplan/planner/planner.hpp>
#include <nanoplan/verify/verify.hpp>

#include <iostream>
#include <map>

namespace nanoplan::cli {
namespace {

// The scene and a plan that verifies against it, or the violations on stdout and exit 3.
std::optional<std::pair<Scene, Plan>> checked(const std::string& scene_path,
                                              const std::string& plan_path, int& status) {
  Scene scene = io::read_scene_file(scene_path);
  Plan plan = io::read_plan_file(plan_path);
  const verify::Report r = verify::verify_plan(scene, plan);
  if (!r.valid) {
    for (const auto& v : r.violations) std::cout << v << "\n";
    std::cerr << "nanoplan: " << io::input_name(plan_path) << ": not a valid plan of "
              << io::input_name(scene_path) << " (" << r.violations.size() << " violations)\n";
    status = 3;
    return std::nullopt;
  }
  return std::make_pair(std::move(scene), std::move(plan));
}

void write_or_print(const std::string& path, const std::string& text) {
  if (path.empty())
    std::cout << text;
  else
    io::write_text_file_atomically(path, text);
}

size_t steps_option(const Plan& plan, long k, const char* flag) {
  if (k < 0) return plan.steps.size();
  if (static_cast<size_t>(k) > plan.steps.size())
    throw InputError(
        "", flag,
        "the plan has " + std::to_string(plan.steps.size()) + " steps, not " + std::to_string(k));
  return static_cast<size_t>(k);
}

}  // namespace

int run_moves(const std::string& scene_path, const std::string& plan_path, const std::string& out,
              const std::string& csv) {
  int status = 0;
  auto sp = checked(scene_path, plan_path, status);
  if (!sp) return status;
  const auto& [scene, plan] = *sp;
  if (!scene.tip.timed())
    throw InputError(io::input_name(scene_path), "robot",
                     "moves needs the tip model: robot.push_speed and robot.travel_speed");
  const std::vector<TipMove> moves = tip_moves(scene, plan.steps);
  for (const std::string& w : landing_problems(scene, plan.steps, moves))
    std::cerr << "nanoplan: warning: " << w << "\n";
  const std::string json = io::write_moves_json(scene, plan.steps, moves);
  const std::string table = csv.empty() ? "" : io::write_moves_csv(plan.steps, moves);
  if (!csv.empty()) io::write_text_file_atomically(csv, table);
  write_or_print(out, json);
  return 0;
}

int run_apply(const std::string& scene_path, const std::string& plan_path, long steps,
              const std::string& out) {
  int status = 0;
  auto sp = checked(scene_path, plan_path, status);
  if (!sp) return status;
  const auto& [scene, plan] = *sp;
  write_or_print(
      out, io::write_scene(scene_after(scene, plan.steps, steps_option(plan, steps, "--steps"))));
  return 0;
}

// The old plan's pushes still to do whose object re-imaging found where the plan left it (within
// the placement tolerance): each becomes a kept push from the observed position along the rest
// of its old path, which the planner takes where it is still valid. An object with more than one
// step left (a buffer move, then its destination) is planned afresh.
std::vector<KeptPush> pushes_to_keep(const Scene& expected, const Scene& next, const Plan& plan,
                                     size_t done) {
  std::map<std::string, int> steps_left, object_at, destination_at;
  for (size_t k = done; k < plan.steps.size(); ++k) ++steps_left[plan.steps[k].object];
  for (size_t i = 0; i < next.objects.size(); ++i)
    object_at[next.objects[i].id] = static_cast<int>(i);
  for (size_t d = 0; d < next.destinations.size(); ++d)
    destination_at[next.destinations[d].id] = static_cast<int>(d);
  std::map<std::string, Point> was;
  for (const Object& o : expected.objects) was[o.id] = o.at;
  std::vector<KeptPush> kept;
  for (size_t k = done; k < plan.steps.size(); ++k) {
    const Step& s = plan.steps[k];
    const auto o = object_at.find(s.object);
    const auto d = s.destination ? destination_at.find(*s.destination) : destination_at.end();
    if (d == destination_at.end() || steps_left[s.object] != 1 || o == object_at.end() ||
        !was.count(s.object))
      continue;
    const Point& now = next.objects[o->second].at;
    if (!(distance(now, was[s.object]) <= next.placement_tolerance) ||
        !(s.path.front() == was[s.object]))
      continue;
    KeptPush push{o->second, d->second, s.path};
    push.path.front() = now;
    kept.push_back(std::move(push));
  }
  return kept;
}

int run_replan(const ReplanArgs& a) {
  int status = 0;
  auto sp = checked(a.scene, a.plan, status);
  if (!sp) return status;
  const auto& [scene, plan] = *sp;
  const size_t done = steps_option(plan, a.done, "--done");
  Scene next = scene_after(scene, plan.steps, done);
  const Scene expected = next;
  if (!a.observed.empty()) {
    const io::Observed seen =
        io::read_observed(io::read_text_file(a.observed), io::input_name(a.observed), a.table);
    next = reimaged(next, seen.objects, seen.named);
  }
  if (a.tolerance) next.placement_tolerance = *a.tolerance;
  // The scene it plans is one the reader accepts (ids, limits), read from the very text it
  // writes, as `verify` will read it.
  const std::string scene_text = io::write_scene(next);
  next = io::parse_scene(scene_text, "<re-imaged scene>");
  const Plan again =
      plan_scene_keeping(next, next.options, pushes_to_keep(expected, next, plan, done));
  const std::string text = io::write_plan(again);
  io::write_text_file_atomically(a.scene_out, scene_text);
  write_or_print(a.out, text);
  return again.status == PlanStatus::Ok ? 0 : 2;
}

}  // namespace nanoplan::cli
