#pragma once
// The subcommands of `nanoplan`, each returning the exit status of the contract.

#include <nanoplan/matching/hungarian.hpp>

#include <string>

namespace nanoplan::cli {

/// `nanoplan assign`: exit 0 ok, 2 infeasible.
int run_assign(const std::string& path);

}  // namespace nanoplan::cli
