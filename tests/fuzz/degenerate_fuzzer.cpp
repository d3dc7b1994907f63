// libFuzzer target, structure-aware: the input chooses a seed and the classes of a degenerate
// scene (nanoplan::degenerate_scene), so every input is a scene the reader accepts; it is planned
// and its plan verified. A crash, a hang, a sanitizer report, an exception or an invalid plan is a
// failure.
#include "../degenerate/soak.hpp"

#include <nanoplan/planner/planner.hpp>
#include <nanoplan/scenes/degenerate.hpp>
#include <nanoplan/verify/verify.hpp>

#include <cstdio>
#include <cstdlib>
#include <cstring>

extern "C" int LLVMFuzzerTestOneInput(const unsigned char* data, size_t size) {
  std::uint64_t seed = 0;
  std::uint32_t mask = 0;
  std::memcpy(&seed, data, std::min<size_t>(size, 8));
  if (size > 8) std::memcpy(&mask, data + 8, std::min<size_t>(size - 8, 4));
  const std::vector<nanoplan::Degeneracy> classes = nanoplan::soak::classes_of(mask);
  const nanoplan::Scene scene = classes.empty() ? nanoplan::degenerate_scene(seed)
                                                : nanoplan::degenerate_scene(seed, classes);
  nanoplan::PlannerOptions options = scene.options;
  options.prm_max_samples = std::min(options.prm_max_samples, 200);
  options.max_arc_angle_deg = std::max(options.max_arc_angle_deg, nanoplan::soak::kBoundedArcAngle);
  const nanoplan::Plan plan = nanoplan::plan_scene(scene, options);  // an exception aborts
  const auto report = nanoplan::verify::verify_plan(scene, plan);
  if (!report.valid) {
    for (const auto& v : report.violations) std::fprintf(stderr, "violation: %s\n", v.c_str());
    std::abort();
  }
  return 0;
}
