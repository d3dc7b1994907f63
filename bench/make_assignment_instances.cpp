// Writes assignment instances for the peer comparison: make_assignment_instances FAMILY ROWS COLS
// SEED FILE
#include "instances.hpp"

#include <cstdio>
#include <cstdlib>
#include <fstream>
#include <string>

int main(int argc, char** argv) {
  using namespace nanoplan::bench;
  if (argc != 6) {
    std::fprintf(stderr, "usage: make_assignment_instances FAMILY ROWS COLS SEED FILE\n");
    return 1;
  }
  std::string name = argv[1];
  Family f = Family::Uniform;
  if (name == "clustered")
    f = Family::Clustered;
  else if (name == "lattice")
    f = Family::Lattice;
  else if (name == "forbidden30")
    f = Family::Forbidden30;
  else if (name != "uniform") {
    std::fprintf(stderr, "make_assignment_instances: unknown family %s\n", argv[1]);
    return 1;
  }
  auto m =
      assignment_instance(f, std::strtoull(argv[2], nullptr, 10),
                          std::strtoull(argv[3], nullptr, 10), std::strtoull(argv[4], nullptr, 10));
  std::ofstream(argv[5]) << matrix_text(m);
  return 0;
}
