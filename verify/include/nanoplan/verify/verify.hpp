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

/// The verdict: valid when no rule is broken; one line per violation otherwise.
struct Report {
  bool valid = true;                    ///< no violation
  std::vector<std::string> violations;  ///< one line each: step, object, what, by how much
};

/// Replays `plan` on `scene` and checks rules 1-6 of the contract (infeasible plans included).
Report verify_plan(const Scene& scene, const Plan& plan,
                   const VerifyOptions& options = default_verify_options());

}  // namespace nanoplan::verify
