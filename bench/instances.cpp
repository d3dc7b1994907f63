#include "instances.hpp"

#include <cmath>
#include <cstdio>
#include <random>
#include <string>

namespace nanoplan::bench {
namespace {
struct Rng {
  std::mt19937_64 g;
  double uniform() { return static_cast<double>(g() >> 11) * 0x1.0p-53; }
};
}  // namespace

const char* family_name(Family f) {
  switch (f) {
    case Family::Uniform:
      return "uniform";
    case Family::Clustered:
      return "clustered";
    case Family::Lattice:
      return "lattice";
    case Family::Forbidden30:
      return "forbidden30";
  }
  return "?";
}

matching::CostMatrix assignment_instance(Family f, std::size_t rows, std::size_t cols,
                                         std::uint64_t seed) {
  Rng rng{std::mt19937_64(seed)};
  std::vector<double> dx(rows), dy(rows), ox(cols), oy(cols);
  const double side = 1000;
  if (f == Family::Lattice) {
    // Destinations on a central grid; objects on random sites of a larger grid at 50 % fill.
    std::size_t g = static_cast<std::size_t>(std::ceil(std::sqrt(double(rows))));
    for (std::size_t k = 0; k < rows; ++k) dx[k] = 400 + (k % g) * 4.0, dy[k] = 400 + (k / g) * 4.0;
    std::size_t big = static_cast<std::size_t>(std::ceil(std::sqrt(2.0 * cols)));
    std::vector<std::size_t> sites(big * big);
    for (std::size_t i = 0; i < sites.size(); ++i) sites[i] = i;
    for (std::size_t i = 0; i < cols; ++i) {
      std::size_t j = i + static_cast<std::size_t>(rng.uniform() * (sites.size() - i));
      std::swap(sites[i], sites[j]);
      ox[i] = (sites[i] % big) * side / big, oy[i] = (sites[i] / big) * side / big;
    }
  } else if (f == Family::Clustered) {
    const int clusters = 8;
    std::vector<double> cx(clusters), cy(clusters);
    for (int c = 0; c < clusters; ++c) cx[c] = rng.uniform() * side, cy[c] = rng.uniform() * side;
    auto place = [&](double& x, double& y) {
      int c = static_cast<int>(rng.uniform() * clusters);
      double r = 60 * std::sqrt(rng.uniform()), a = 6.283185307179586 * rng.uniform();
      x = cx[c] + r * std::cos(a), y = cy[c] + r * std::sin(a);
    };
    for (std::size_t k = 0; k < rows; ++k) place(dx[k], dy[k]);
    for (std::size_t k = 0; k < cols; ++k) place(ox[k], oy[k]);
  } else {
    for (std::size_t k = 0; k < rows; ++k)
      dx[k] = rng.uniform() * side, dy[k] = rng.uniform() * side;
    for (std::size_t k = 0; k < cols; ++k)
      ox[k] = rng.uniform() * side, oy[k] = rng.uniform() * side;
  }
  matching::CostMatrix m{rows, cols, std::vector<double>(rows * cols)};
  for (std::size_t r = 0; r < rows; ++r)
    for (std::size_t c = 0; c < cols; ++c) {
      double v = std::hypot(dx[r] - ox[c], dy[r] - oy[c]);
      if (f == Family::Forbidden30 && rng.uniform() < 0.3) v = matching::kForbidden;
      m.at(r, c) = v;
    }
  return m;
}

std::string matrix_text(const matching::CostMatrix& m) {
  std::string s = std::to_string(m.rows) + " " + std::to_string(m.cols) + "\n";
  char buf[40];
  for (std::size_t r = 0; r < m.rows; ++r) {
    for (std::size_t c = 0; c < m.cols; ++c) {
      double v = m.at(r, c);
      if (std::isinf(v))
        s += "inf";
      else {
        std::snprintf(buf, sizeof buf, "%.17g", v);
        s += buf;
      }
      s += c + 1 < m.cols ? ' ' : '\n';
    }
  }
  return s;
}

}  // namespace nanoplan::bench
