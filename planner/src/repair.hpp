#pragma once
// Stage 4, repair: objects that no push moves are obstacles for every path (the contract's
// rule 3), which the assignment did not know. A bounded loop reroutes or forbids the pushes that
// pass them too closely and re-assigns; what still disturbs one afterwards is dropped.

#include "assignment.hpp"

#include <optional>
#include <vector>

namespace nanoplan::pipeline {

/// The pushes that survive the repair, and why the dropped ones' destinations stay empty.
struct Repaired {
  std::vector<MatchedPush> pushes;             ///< none disturbs an object that never moves
  std::vector<std::optional<Reason>> dropped;  ///< per destination: gave_up when dropped
  long rounds = 0;                             ///< repair rounds run
};

/// Reroutes (visibility finder only) or bans pushes that disturb never-moved objects and
/// re-assigns, for at most `repair_rounds` rounds; then drops, to a fixed point, every push that
/// still disturbs a resting object.
Repaired repair(Context& ctx, std::vector<TypeProblem>& problems);

}  // namespace nanoplan::pipeline
