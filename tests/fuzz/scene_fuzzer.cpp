// libFuzzer target: the scene reader, then (for small scenes) the whole planner, then the
// independent verifier on its plan. Bad input must be an InputError; an invalid plan, a crash, a
// hang or a sanitizer report is a failure.
#include <nanoplan/io/json.hpp>
#include <nanoplan/planner/planner.hpp>
#include <nanoplan/verify/verify.hpp>

#include <cstdio>
#include <cstdlib>
#include <string>

extern "C" int LLVMFuzzerTestOneInput(const unsigned char* data, size_t size) {
  if (size > 16384) return 0;  // bounded input keeps every run short
  nanoplan::Scene scene;
  try {
    scene =
        nanoplan::io::parse_scene(std::string(reinterpret_cast<const char*>(data), size), "fuzz");
  } catch (const nanoplan::InputError&) {
    return 0;  // bad input, reported as such: fine
  }
  size_t vertices = 0;
  for (const auto& o : scene.obstacles) vertices += o.polygon.size();
  if (scene.objects.size() + scene.destinations.size() > 40 || vertices > 80) return 0;
  nanoplan::PlannerOptions options = scene.options;
  options.prm_max_samples = std::min(options.prm_max_samples, 200);
  nanoplan::Plan plan = nanoplan::plan_scene(scene, options);
  auto report = nanoplan::verify::verify_plan(scene, plan);
  if (!report.valid) {
    for (const auto& v : report.violations) std::fprintf(stderr, "violation: %s\n", v.c_str());
    std::abort();
  }
  return 0;
}
