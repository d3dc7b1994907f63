#pragma once
// Private to the scene generators: their one random source.

#include <cstdint>
#include <random>

namespace nanoplan {

// Own uniform draw: the standard distributions may differ between library versions, and a
// scene must be byte-for-byte reproducible.
class Rng {
 public:
  explicit Rng(std::uint64_t seed) : g_(seed) {}
  double uniform() { return static_cast<double>(g_() >> 11) * 0x1.0p-53; }
  double uniform(double lo, double hi) { return lo + (hi - lo) * uniform(); }
  int below(int n) { return static_cast<int>(uniform() * n); }

 private:
  std::mt19937_64 g_;
};

}  // namespace nanoplan
