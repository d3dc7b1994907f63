// Builds a scene in code, plans it, checks the plan with the independent verifier.
#include <nanoplan/io/json.hpp>
#include <nanoplan/model/names.hpp>
#include <nanoplan/planner/planner.hpp>
#include <nanoplan/verify/verify.hpp>

#include <cstdio>

int main() {
  using namespace nanoplan;
  Scene scene;
  scene.object_radius = 2;
  scene.obstacles.push_back(Obstacle{"wall", 3, {{40, 0}, {50, 0}, {50, 60}, {40, 60}}});
  for (int i = 0; i < 6; ++i) {
    scene.objects.push_back(Object{"o" + std::to_string(i), {10.0, 10.0 * i}, "default"});
    scene.destinations.push_back(
        Destination{"d" + std::to_string(i), {80.0, 8.0 * i + 5}, "default"});
  }
  Plan plan = plan_scene(scene);
  verify::Report report = verify::verify_plan(scene, plan);
  std::printf("plan %s, %s: %zu steps, push %.3f, travel %.3f\n", to_string(plan.status),
              report.valid ? "verified" : "INVALID", plan.steps.size(), plan.cost.push,
              plan.cost.travel);
  std::printf("%s", io::write_plan(plan).substr(0, 120).c_str());
  std::printf("...\n");
  return plan.status == PlanStatus::Ok && report.valid ? 0 : 1;
}
