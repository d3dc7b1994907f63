#pragma once
// The last stage, the report: the plan's steps in order, why each unfilled destination is
// unfilled, the message that says so in words, and the stats.

#include "assignment.hpp"
#include "eligibility.hpp"
#include "repair.hpp"
#include "sequence.hpp"

namespace nanoplan::pipeline {

/// Everything the earlier stages found, as the report reads it.
struct Findings {
  const Eligibility& eligibility;
  const std::vector<TypeProblem>& problems;
  const Repaired& repaired;
  const SequenceResult& sequence;
  double assigned_push_length = 0;  ///< push length before cycle resolution changed anything
  double sequencing_ms = 0;
};

/// Steps of `pushes` in their order.
std::vector<Step> steps_of(const Scene& scene, const std::vector<Push>& pushes);

/// The plan's steps, costs and order statistics (travel bound and gap, order_ms, execution
/// time) for `sequence`'s pushes in their order; the rest of the report does not depend on it.
void report_order(const Scene& scene, const SequenceResult& sequence, Plan& plan);

/// The plan: steps, reasons, message, stuck objects, status, costs and stats (planning_ms runs
/// up to this call, from `start`).
Plan report(const Context& ctx, const Findings& found, Clock::time_point start);

}  // namespace nanoplan::pipeline
