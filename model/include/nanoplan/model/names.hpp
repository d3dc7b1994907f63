#pragma once
/// \file The contract's names for the model's closed sets of values, in one table each: the JSON
/// reader and writer, the command line, the SVG legend and the Python module all use these.

#include <nanoplan/model/model.hpp>

#include <functional>
#include <optional>
#include <string>

namespace nanoplan {

/// `direct`, `detour` or `buffer`.
const char* to_string(StepKind kind);
/// `ok` or `infeasible`.
const char* to_string(PlanStatus status);
/// `forbidden`, `disconnected`, `too_few`, `crowded`, `cycle` or `gave_up`.
const char* to_string(Reason reason);
/// `paper` or `geodesic`.
const char* to_string(AssignmentMode mode);
/// `length`, `squared` or `turns`.
const char* to_string(CostKind cost);
/// `visibility` or `prm`.
const char* to_string(PathFinderKind finder);
/// The contract's name of a solver kind.
const char* to_string(SolverKind solver);
/// `improved` or `nearest_next`.
const char* to_string(OrderKind order);
/// `squared` or `none`.
const char* to_string(FallbackKind fallback);
/// `travel`, `land`, `push`, `turn` or `lift`.
const char* to_string(TipMoveKind kind);

/// The step kind of that name, if any.
std::optional<StepKind> parse_step_kind(const std::string& name);
/// The plan status of that name, if any.
std::optional<PlanStatus> parse_plan_status(const std::string& name);
/// The reason of that name, if any.
std::optional<Reason> parse_reason(const std::string& name);

/// Calls `f(name, value, is_count)` for every stat of `stats` in the contract's order (the
/// optional ones, `extra_push_length`, `travel_lower_bound` and `travel_gap`, only when set).
void for_each_stat(const PlanStats& stats,
                   const std::function<void(const char* name, double value, bool is_count)>& f);
/// Sets the stat `name` from a JSON number; false (nothing changed) for a name it does not know.
bool set_stat(PlanStats& stats, const std::string& name, double value);

}  // namespace nanoplan
