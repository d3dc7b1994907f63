#pragma once
// One degenerate scene through the whole pipeline, in process: generated, written and read back
// (so it is a scene the reader accepts), planned, verified.

#include <nanoplan/io/json.hpp>
#include <nanoplan/planner/planner.hpp>
#include <nanoplan/scenes/degenerate.hpp>
#include <nanoplan/verify/verify.hpp>

#include <chrono>
#include <ctime>
#include <string>

namespace nanoplan::soak {

/// What happened to one seed.
struct Outcome {
  bool rejected = false;  ///< the reader refused the generated scene (not a failure)
  std::string problem;    ///< empty unless the planner threw or the verifier rejected its plan
  double ms = 0;          ///< planning time, wall clock
  double cpu_ms = 0;      ///< planning time, processor (what "over 10 s" is judged on)
};

/// The classes of a bit mask (bit k: Degeneracy k), as degenerate_fuzzer reads its input.
inline std::vector<Degeneracy> classes_of(std::uint32_t mask) {
  std::vector<Degeneracy> classes;
  for (size_t k = 0; k < degeneracy_names().size(); ++k)
    if (mask >> k & 1u) classes.push_back(static_cast<Degeneracy>(k));
  return classes;
}

/// The smallest arc angle the bounded runs (the test suite, the fuzz smoke run) plan with. Below
/// it, scenes with large clearances get corner fans of thousands of vertices, and the visibility
/// graph's search, quadratic in its nodes, takes minutes (issue 14's shortest-path work); the
/// long soak run keeps the generator's angles and reports such scenes as over 10 s.
inline constexpr double kBoundedArcAngle = 5;

/// Plans and verifies the degenerate scene of `seed` (with the classes of `mask`, or those the
/// seed picks when it is 0); `bounded` raises the arc angle to kBoundedArcAngle.
inline Outcome run_seed(std::uint64_t seed, std::uint32_t mask = 0, bool bounded = false) {
  Outcome out;
  Scene scene;
  try {
    const Scene made = mask ? degenerate_scene(seed, classes_of(mask)) : degenerate_scene(seed);
    scene = io::parse_scene(io::write_scene(made), "degenerate");
  } catch (const InputError&) {
    out.rejected = true;
    return out;
  }
  scene.options.prm_max_samples = std::min(scene.options.prm_max_samples, 200);
  if (bounded)
    scene.options.max_arc_angle_deg = std::max(scene.options.max_arc_angle_deg, kBoundedArcAngle);
  const auto t = std::chrono::steady_clock::now();
  const std::clock_t cpu = std::clock();
  Plan plan;
  try {
    plan = plan_scene(scene, scene.options);
  } catch (const std::exception& e) {
    out.problem = std::string("planner threw: ") + e.what();
    return out;
  }
  out.ms = std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - t).count();
  // The soak shares the machine with other work; processor time does not grow with that load.
  out.cpu_ms = 1000.0 * static_cast<double>(std::clock() - cpu) / CLOCKS_PER_SEC;
  const verify::Report report = verify::verify_plan(scene, plan);
  if (!report.valid) out.problem = "invalid plan: " + report.violations.front();
  return out;
}

}  // namespace nanoplan::soak
