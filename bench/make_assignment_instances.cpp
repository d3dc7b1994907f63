// Writes one assignment instance for the peer comparison and times nanoplan's solver on it:
//   make_assignment_instances FAMILY ROWS COLS SEED OUT.bin [OUT.txt]
// OUT.bin holds rows, cols (two little-endian int64) then the row-major doubles, for numpy;
// OUT.txt, when asked for, is the `nanoplan assign` format. Prints one JSON line with the
// optimum and the solve times (the solver alone, as `nanoplan assign` reports it).
#include "instances.hpp"

#include <algorithm>
#include <chrono>
#include <cstdint>
#include <cstdio>
#include <cstdlib>
#include <fstream>
#include <string>
#include <vector>

int main(int argc, char** argv) {
  using namespace nanoplan;
  if (argc != 6 && argc != 7) {
    std::fprintf(stderr,
                 "usage: make_assignment_instances FAMILY ROWS COLS SEED OUT.bin [OUT.txt]\n");
    return 1;
  }
  std::string name = argv[1];
  bench::Family f = bench::Family::Uniform;
  if (name == "clustered")
    f = bench::Family::Clustered;
  else if (name == "lattice")
    f = bench::Family::Lattice;
  else if (name == "forbidden30")
    f = bench::Family::Forbidden30;
  else if (name != "uniform") {
    std::fprintf(stderr, "make_assignment_instances: unknown family %s\n", argv[1]);
    return 1;
  }
  auto m = bench::assignment_instance(f, std::strtoull(argv[2], nullptr, 10),
                                      std::strtoull(argv[3], nullptr, 10),
                                      std::strtoull(argv[4], nullptr, 10));
  {
    std::ofstream bin(argv[5], std::ios::binary);
    std::int64_t dims[2] = {static_cast<std::int64_t>(m.rows), static_cast<std::int64_t>(m.cols)};
    bin.write(reinterpret_cast<const char*>(dims), sizeof dims);
    bin.write(reinterpret_cast<const char*>(m.cost.data()),
              static_cast<std::streamsize>(m.cost.size() * sizeof(double)));
  }
  if (argc == 7) std::ofstream(argv[6]) << bench::matrix_text(m);
  std::vector<double> seconds;
  double cost = 0;
  const int reps = m.rows * m.cols >= 25'000'000 ? 1 : 3;
  for (int rep = 0; rep < reps; ++rep) {
    auto t0 = std::chrono::steady_clock::now();
    auto a = matching::solve_assignment(m);
    seconds.push_back(std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count());
    cost = a.status == matching::AssignmentStatus::Ok ? a.cost : -1;
  }
  std::sort(seconds.begin(), seconds.end());
  std::printf("{\"cost\": %.17g, \"seconds\": %.9f}\n", cost, seconds[seconds.size() / 2]);
  return 0;
}
