#pragma once
// The dense-array fallback: destinations filled one at a time, each by a shifting chain (objects
// resting on destinations step over, one destination each, towards the one being filled, and a
// free object takes the last place vacated), the chain that moves the fewest objects that started
// in place first, then the cheapest. Every push is a straight one, tested exactly against where
// the objects rest when it runs, so the pushes come out already in execution order.

#include "context.hpp"
#include "eligibility.hpp"

#include <optional>
#include <vector>

namespace nanoplan::pipeline {

/// What the shifting chains did.
struct ChainFill {
  std::vector<Push> pushes;                   ///< in execution order
  std::vector<std::optional<Reason>> reason;  ///< per destination left empty: gave_up at a limit
  long searches = 0;                          ///< chain searches run (one per empty destination)
  long chain_pushes = 0;                      ///< pushes of objects off a destination
  long buffer_moves = 0;                      ///< clearing moves to a buffer spot
  long empty = 0;                             ///< open destinations still empty at the end
};

/// Fills the open destinations that no object rests on (nearest the pattern's centre first) by
/// shifting chains of straight pushes, from the scene as it is: objects on a destination of their
/// type stay unless a chain moves them; with `move_placed` false, no chain moves them. The pushes
/// `done` (valid in their order) run first; the chains start from where they leave the objects.
ChainFill fill_by_chains(Context& ctx, const Eligibility& eligibility, bool move_placed,
                         const std::vector<Push>& done = {});

}  // namespace nanoplan::pipeline
