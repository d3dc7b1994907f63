#pragma once
// Stage 1, eligibility: which objects can be pushed at all and which destinations can be filled
// at all, before any assignment.

#include "context.hpp"

#include <optional>
#include <vector>

namespace nanoplan::pipeline {

/// Objects whose centre is forbidden, and destinations ruled out with their reason.
struct Eligibility {
  std::vector<int> placed;  ///< per destination: the object already exactly on it, or -1
  std::vector<char> stuck;  ///< per object: its centre is forbidden
  std::vector<std::optional<Reason>> ruled_out;  ///< per destination: forbidden or crowded
  std::vector<Push> kept;  ///< pushes of an earlier plan kept as they are (not re-assigned)
};

/// Stuck objects; objects already exactly on a destination of their type (placed: they stay,
/// and fill it); forbidden destinations; crowded ones (filling the later of two destinations
/// closer than the interference distance would disturb the earlier).
Eligibility find_eligibility(const Context& ctx);

/// The pushes of `candidates` that `eligibility` lets stand, into `eligibility.kept`: object
/// usable and not placed, destination of its type, open and not placed, the path from the
/// object's position to the destination's exactly safe, each object and destination once.
void keep_valid_pushes(const Context& ctx, const std::vector<Push>& candidates,
                       Eligibility& eligibility);

}  // namespace nanoplan::pipeline
