// `nanoplan assign MATRIX.txt`: a bare rectangular assignment problem, as FORMATS.md describes.
#include "commands.hpp"

#include <nanoplan/io/json.hpp>
#include <nanoplan/io/matrix.hpp>
#include <nanoplan/matching/hungarian.hpp>

#include <nlohmann/json.hpp>

#include <chrono>
#include <cmath>
#include <cstdlib>
#include <iostream>

namespace nanoplan::cli {

int run_assign(const std::string& path) {
  matching::CostMatrix m = io::parse_matrix(io::read_text_file(path), io::input_name(path));
  auto t0 = std::chrono::steady_clock::now();
  matching::Assignment a = matching::solve_assignment(m, matching::AssignmentMode::Full);
  double seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  nlohmann::json out;
  if (a.status != matching::AssignmentStatus::Ok) {
    out["status"] = "infeasible";
    std::cout << out.dump() << "\n";
    return 2;
  }
  out["status"] = "ok";
  out["cost"] = a.cost;
  out["assignment"] = a.col_of_row;
  out["solve_seconds"] = seconds;
  std::cout << out.dump() << "\n";
  return 0;
}

}  // namespace nanoplan::cli
