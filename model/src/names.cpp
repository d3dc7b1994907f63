// The contract's names, one table per closed set of values.
#include <nanoplan/model/names.hpp>

#include <cmath>

namespace nanoplan {
namespace {

template <class Enum, size_t N>
const char* name_of(const std::pair<Enum, const char*> (&table)[N], Enum value) {
  for (const auto& [v, name] : table)
    if (v == value) return name;
  return table[0].second;  // unreachable for a valid enum value
}

template <class Enum, size_t N>
std::optional<Enum> value_of(const std::pair<Enum, const char*> (&table)[N],
                             const std::string& name) {
  for (const auto& [v, n] : table)
    if (name == n) return v;
  return std::nullopt;
}

const std::pair<StepKind, const char*> kStepKinds[] = {
    {StepKind::Direct, "direct"}, {StepKind::Detour, "detour"}, {StepKind::Buffer, "buffer"}};
const std::pair<PlanStatus, const char*> kStatuses[] = {{PlanStatus::Ok, "ok"},
                                                        {PlanStatus::Infeasible, "infeasible"}};
const std::pair<Reason, const char*> kReasons[] = {
    {Reason::Forbidden, "forbidden"}, {Reason::Disconnected, "disconnected"},
    {Reason::TooFew, "too_few"},      {Reason::Crowded, "crowded"},
    {Reason::Cycle, "cycle"},         {Reason::GaveUp, "gave_up"},
    {Reason::Occupied, "occupied"}};
const std::pair<AssignmentMode, const char*> kAssignments[] = {
    {AssignmentMode::Paper, "paper"}, {AssignmentMode::Geodesic, "geodesic"}};
const std::pair<CostKind, const char*> kCosts[] = {{CostKind::Length, "length"},
                                                   {CostKind::SquaredLength, "squared"},
                                                   {CostKind::LengthPlusTurns, "turns"}};
const std::pair<PathFinderKind, const char*> kFinders[] = {
    {PathFinderKind::Visibility, "visibility"}, {PathFinderKind::Prm, "prm"}};
const std::pair<SolverKind, const char*> kSolvers[] = {
    {SolverKind::Auto, "auto"}, {SolverKind::Dense, "dense"}, {SolverKind::Sparse, "sparse"}};
const std::pair<OrderKind, const char*> kOrders[] = {{OrderKind::Improved, "improved"},
                                                     {OrderKind::NearestNext, "nearest_next"}};

const std::pair<FallbackKind, const char*> kFallbacks[] = {{FallbackKind::None, "none"},
                                                           {FallbackKind::Squared, "squared"},
                                                           {FallbackKind::Chains, "chains"}};
const std::pair<TipMoveKind, const char*> kTipMoves[] = {{TipMoveKind::Travel, "travel"},
                                                         {TipMoveKind::Land, "land"},
                                                         {TipMoveKind::Push, "push"},
                                                         {TipMoveKind::Turn, "turn"},
                                                         {TipMoveKind::Lift, "lift"}};

struct CountStat {
  const char* name;
  long PlanStats::*field;
};
struct TimeStat {
  const char* name;
  double PlanStats::*field;
};
const CountStat kCounts[] = {{"objects", &PlanStats::objects},
                             {"destinations", &PlanStats::destinations},
                             {"obstacles", &PlanStats::obstacles},
                             {"pushes", &PlanStats::pushes},
                             {"detours", &PlanStats::detours},
                             {"stuck", &PlanStats::stuck},
                             {"precedence_arcs", &PlanStats::precedence_arcs},
                             {"buffer_moves", &PlanStats::buffer_moves},
                             {"exchanges", &PlanStats::exchanges},
                             {"initial_fvs", &PlanStats::initial_fvs},
                             {"cspace_edges", &PlanStats::cspace_edges},
                             {"visibility_nodes", &PlanStats::visibility_nodes},
                             {"safe_queries", &PlanStats::safe_queries},
                             {"assignment_solves", &PlanStats::assignment_solves},
                             {"repair_rounds", &PlanStats::repair_rounds},
                             {"reroutes", &PlanStats::reroutes},
                             {"moved_in_place", &PlanStats::moved_in_place},
                             {"fallback_runs", &PlanStats::fallback_runs},
                             {"fallback_kept", &PlanStats::fallback_kept},
                             {"clearing_moves", &PlanStats::clearing_moves},
                             {"lattice_pushes", &PlanStats::lattice_pushes}};
const TimeStat kTimes[] = {
    {"cspace_ms", &PlanStats::cspace_ms},         {"direct_graph_ms", &PlanStats::direct_graph_ms},
    {"assignment_ms", &PlanStats::assignment_ms}, {"path_finding_ms", &PlanStats::path_finding_ms},
    {"sequencing_ms", &PlanStats::sequencing_ms}, {"order_ms", &PlanStats::order_ms},
    {"planning_ms", &PlanStats::planning_ms}};
// The stats a plan has only sometimes.
const std::pair<const char*, std::optional<double> PlanStats::*> kOptional[] = {
    {"extra_push_length", &PlanStats::extra_push_length},
    {"travel_lower_bound", &PlanStats::travel_lower_bound},
    {"travel_gap", &PlanStats::travel_gap},
    {"execution_s", &PlanStats::execution_s}};

}  // namespace

const char* to_string(StepKind kind) {
  return name_of(kStepKinds, kind);
}
const char* to_string(PlanStatus status) {
  return name_of(kStatuses, status);
}
const char* to_string(Reason reason) {
  return name_of(kReasons, reason);
}
const char* to_string(AssignmentMode mode) {
  return name_of(kAssignments, mode);
}
const char* to_string(CostKind cost) {
  return name_of(kCosts, cost);
}
const char* to_string(PathFinderKind finder) {
  return name_of(kFinders, finder);
}

const char* to_string(SolverKind solver) {
  return name_of(kSolvers, solver);
}
const char* to_string(FallbackKind fallback) {
  return name_of(kFallbacks, fallback);
}
const char* to_string(TipMoveKind kind) {
  return name_of(kTipMoves, kind);
}
const char* to_string(OrderKind order) {
  return name_of(kOrders, order);
}

std::optional<StepKind> parse_step_kind(const std::string& name) {
  return value_of(kStepKinds, name);
}
std::optional<PlanStatus> parse_plan_status(const std::string& name) {
  return value_of(kStatuses, name);
}
std::optional<Reason> parse_reason(const std::string& name) {
  return value_of(kReasons, name);
}

void for_each_stat(const PlanStats& stats,
                   const std::function<void(const char*, double, bool)>& f) {
  for (const CountStat& c : kCounts) f(c.name, static_cast<double>(stats.*c.field), true);
  for (const TimeStat& t : kTimes) f(t.name, stats.*t.field, false);
  for (const auto& [name, field] : kOptional)
    if (stats.*field) f(name, *(stats.*field), false);
}

bool set_stat(PlanStats& stats, const std::string& name, double value) {
  for (const CountStat& c : kCounts)
    if (name == c.name) {
      if (!(std::fabs(value) < 9e18)) return false;  // no count that size: not ours
      return stats.*c.field = static_cast<long>(value), true;
    }
  for (const TimeStat& t : kTimes)
    if (name == t.name) return stats.*t.field = value, true;
  for (const auto& [optional_name, field] : kOptional)
    if (name == optional_name) return stats.*field = value, true;
  return false;
}

}  // namespace nanoplan
