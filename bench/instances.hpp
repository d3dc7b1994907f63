#pragma once
// Benchmark instances shared by the Google Benchmark binaries and the peer comparison script,
// so that nanoplan and scipy are timed on the very same numbers.

#include <nanoplan/matching/hungarian.hpp>

#include <cstdint>
#include <string>

namespace nanoplan::bench {

/// Assignment instance families: uniform Euclidean, clustered, lattice target, 30 % forbidden.
enum class Family { Uniform, Clustered, Lattice, Forbidden30 };

/// Name of a family as used on the command line and in tables.
const char* family_name(Family f);

/// A rows x cols instance of a family (rows <= cols: destinations x objects), seeded.
matching::CostMatrix assignment_instance(Family f, std::size_t rows, std::size_t cols,
                                         std::uint64_t seed);

/// Writes an instance in the `nanoplan assign` matrix format.
std::string matrix_text(const matching::CostMatrix& m);

}  // namespace nanoplan::bench
