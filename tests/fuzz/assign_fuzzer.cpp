// libFuzzer target: the `nanoplan assign` matrix reader and the Hungarian solver, whose answer
// is checked against its own dual certificate.
#include <nanoplan/io/matrix.hpp>

#include <cmath>
#include <cstdlib>
#include <string>

extern "C" int LLVMFuzzerTestOneInput(const unsigned char* data, size_t size) {
  if (size > 8192) return 0;
  nanoplan::matching::CostMatrix m;
  try {
    m = nanoplan::io::parse_matrix(std::string(reinterpret_cast<const char*>(data), size), "fuzz");
  } catch (const nanoplan::InputError&) {
    return 0;
  }
  if (m.rows * m.cols > 4096) return 0;
  for (double& x : m.cost)
    if (std::isfinite(x) && std::fabs(x) > 1e12)
      x = std::copysign(1e12, x);  // keep duals comparable
  for (auto mode :
       {nanoplan::matching::AssignmentMode::Full, nanoplan::matching::AssignmentMode::Maximum}) {
    if (mode == nanoplan::matching::AssignmentMode::Maximum && m.rows * m.cols == 0) continue;
    auto a = nanoplan::matching::solve_assignment(m, mode);
    if (a.status != nanoplan::matching::AssignmentStatus::Ok ||
        mode == nanoplan::matching::AssignmentMode::Maximum || m.rows > m.cols)
      continue;
    for (size_t r = 0; r < m.rows; ++r)
      for (size_t c = 0; c < m.cols; ++c) {
        double x = m.at(r, c);
        if (x == nanoplan::matching::kForbidden) continue;
        double slack = x - a.row_potential[r] - a.col_potential[c];
        double scale = 1e-9 * (1 + std::fabs(x) + std::fabs(a.row_potential[r]) +
                               std::fabs(a.col_potential[c]));
        if (slack < -scale) std::abort();  // dual infeasible
        if (a.col_of_row[r] == static_cast<int>(c) && slack > scale) std::abort();  // not tight
      }
  }
  return 0;
}
