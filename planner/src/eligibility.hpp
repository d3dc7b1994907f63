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
};

/// Stuck objects; objects already exactly on a destination of their type (placed: they stay,
/// and fill it); forbidden destinations; crowded ones (filling the later of two destinations
/// closer than the interference distance would disturb the earlier).
Eligibility find_eligibility(const Context& ctx);

}  // namespace nanoplan::pipeline
