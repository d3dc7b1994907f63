#pragma once
/// \file The independent plan verifier: replays a plan against its scene with every validity
/// rule of FORMATS.md in exact rational arithmetic. Shares only the model with the planner.

#include <nanoplan/model/model.hpp>

#include <string>
#include <vector>

namespace nanoplan::verify {

/// Verifier options, at their defaults (exact).
struct VerifyOptions {
  double tolerance = 0;  ///< 0: exact; T > 0: positions within T, distances may fall short by T
};

/// Exact verification, no tolerance.
inline VerifyOptions default_verify_options() {
  return VerifyOptions{};
}

/// What a violation is about, which says how a picture marks it.
enum class ViolationPlace {
  Plan,         ///< the plan as a whole (costs, status, unknown ids in lists)
  Step,         ///< one step as a whole (its ends, kind or ids)
  Segment,      ///< one segment of a step's path, from `a` to `b`
  Disturbed,    ///< a resting object at `a`, disturbed by a step
  Destination,  ///< a destination at `a`, left empty, filled twice or with the wrong type
};

/// The place's name: `plan`, `step`, `segment`, `disturbed` or `destination`.
const char* to_string(ViolationPlace place);

/// Where one violation lies in the scene, so that pictures can mark it.
struct ViolationMark {
  ViolationPlace place = ViolationPlace::Plan;  ///< what the fields below describe
  int step = -1;                                ///< the step, or -1 for the final state
  Point a{}, b{};                               ///< the segment, or the point at `a`
  std::string id;                               ///< the disturbed object or the destination
};

/// The verdict: valid when no rule is broken; one line per violation otherwise.
struct Report {
  bool valid = true;                    ///< no violation
  std::vector<std::string> violations;  ///< one line each: step, object, what, by how much
  std::vector<ViolationMark> marks;     ///< one per violation, in the same order
};

/// Replays `plan` on `scene` and checks rules 1-6 of the contract (infeasible plans included).
Report verify_plan(const Scene& scene, const Plan& plan,
                   const VerifyOptions& options = default_verify_options());

}  // namespace nanoplan::verify
