#pragma once
/// \file Less travel than the nearest-next order, every precedence arc kept: exact dynamic
/// programming over subsets for a few pushes, Or-opt local search above, both deterministic.

#include <nanoplan/sequencing/travel.hpp>

#include <cstdint>
#include <functional>
#include <optional>
#include <vector>

namespace nanoplan::sequencing {

/// Settings of improve_order; the defaults are what the planner uses.
struct ImproveOptions {
  long work_per_push = 2000;  ///< budget of candidate moves evaluated, per push (not a time)
  int max_chain = 3;          ///< longest run of consecutive pushes one Or-opt move carries
  int neighbours = 8;         ///< nearest pushes tried as new neighbours of a moved chain
  int exact_up_to = 12;       ///< up to this many pushes (at most 16) the order is exact
  int kick_run = 10;          ///< longest run of pushes a random double-bridge kick swaps, >= 1
  std::uint64_t seed = 1;     ///< seed of the kicks (the same seed gives the same order)
  /// Called with the order after every change to it, kept or undone later (for tests); may
  /// be empty.
  std::function<void(const std::vector<int>& order)> after_move;
};

/// What improve_order did.
struct ImproveResult {
  std::vector<int> order;  ///< the improved order: every arc kept, travel never above the input's
  double travel = 0;       ///< its travel
  long moves = 0;          ///< moves kept
  long work = 0;           ///< work spent (candidate moves evaluated)
  bool exact = false;      ///< the order is a least-travel one (dynamic programming)
};

/// Improves `order` (a topological order of problem.precedence) by Or-opt moves, each carrying
/// a chain of up to max_chain consecutive pushes to where its ends meet their nearest pushes,
/// kept when it lowers the travel and keeps every arc; or solves exactly up to exact_up_to.
/// \pre check_travel_problem(problem) passes and keeps_precedence(problem.precedence, order)
/// (std::invalid_argument otherwise).
ImproveResult improve_order(const TravelProblem& problem, std::vector<int> order,
                            const ImproveOptions& options = {});

/// A least-travel order keeping every arc, by dynamic programming over subsets (2^n n^2 steps);
/// nullopt when the arcs have a cycle. \pre check_travel_problem(problem) passes and
/// problem.precedence.nodes <= 16 (std::invalid_argument otherwise).
std::optional<std::vector<int>> exact_order(const TravelProblem& problem);

}  // namespace nanoplan::sequencing
