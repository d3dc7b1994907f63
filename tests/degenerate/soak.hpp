#pragma once
// One degenerate scene through the whole pipeline, in process: generated, written and read back
// (so it is a scene the reader accepts), planned, verified.

#include <nanoplan/io/json.hpp>
#include <nanoplan/planner/planner.hpp>
#include <nanoplan/scenes/degenerate.hpp>
#include <nanoplan/verify/verify.hpp>

#include <chrono>
#include <string>

namespace nanoplan::soak {

/// What happened to one seed.
struct Outcome {
  bool rejected = false;  ///< the reader refused the generated scene (not a failure)
  std::string problem;    ///< empty unless the planner threw or the verifier rejected its plan
  double ms = 0;          ///< planning time
};

/// Plans and verifies the degenerate scene of `seed`.
inline Outcome run_seed(std::uint64_t seed) {
  Outcome out;
  Scene scene;
  try {
    scene = io::parse_scene(io::write_scene(degenerate_scene(seed)), "degenerate");
  } catch (const InputError&) {
    out.rejected = true;
    return out;
  }
  scene.options.prm_max_samples = std::min(scene.options.prm_max_samples, 200);
  const auto t = std::chrono::steady_clock::now();
  Plan plan;
  try {
    plan = plan_scene(scene, scene.options);
  } catch (const std::exception& e) {
    out.problem = std::string("planner threw: ") + e.what();
    return out;
  }
  out.ms = std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - t).count();
  const verify::Report report = verify::verify_plan(scene, plan);
  if (!report.valid) out.problem = "invalid plan: " + report.violations.front();
  return out;
}

}  // namespace nanoplan::soak
