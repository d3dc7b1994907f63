#include "report.hpp"

#include <nanoplan/model/names.hpp>

#include <algorithm>
#include <cmath>
#include <map>
#include <sstream>

namespace nanoplan::pipeline {
namespace {

// Why a destination the assignment left uncovered stays empty.
Reason uncovered_reason(const Scene& s, const std::vector<TypeProblem>& problems, size_t d) {
  // The type's problem that holds d (kept pushes have problems of their own).
  const auto tp = std::find_if(problems.begin(), problems.end(), [&](const TypeProblem& p) {
    return p.type == s.destinations[d].type &&
           std::find(p.dests.begin(), p.dests.end(), static_cast<int>(d)) != p.dests.end();
  });
  if (tp == problems.end()) {
    // Left out for a higher priority level (objects too few), or no usable object of its type.
    const bool typed = std::any_of(problems.begin(), problems.end(), [&](const TypeProblem& p) {
      return p.type == s.destinations[d].type && !p.objs.empty();
    });
    return typed ? Reason::TooFew : Reason::Disconnected;
  }
  const int r = static_cast<int>(
      std::find(tp->dests.begin(), tp->dests.end(), static_cast<int>(d)) - tp->dests.begin());
  if (tp->gave_up[r]) return Reason::GaveUp;
  if (tp->objs.size() < tp->dests.size()) return Reason::TooFew;
  return tp->graph.has_candidates(r) ? Reason::TooFew : Reason::Disconnected;
}

// Where every object ends, replaying the pushes.
std::vector<Point> final_positions(const Scene& s, const std::vector<Push>& pushes) {
  std::vector<Point> at;
  for (const auto& o : s.objects) at.push_back(o.at);
  for (const auto& p : pushes) at[p.object] = p.path.back();
  return at;
}

// A destination that does not end with exactly one object of its type (a second object, or one
// of another type, rests on it) is occupied: listed as such, never claimed as filled.
void occupied(const Scene& s, const std::vector<Push>& pushes,
              std::vector<std::optional<Reason>>& reason) {
  // Keyed by the destinations' points only: a million objects are looked up, not inserted.
  std::map<std::pair<double, double>, std::vector<int>> objects_at;
  for (const auto& d : s.destinations) objects_at[{d.at.x, d.at.y}];
  const std::vector<Point> at = final_positions(s, pushes);
  for (size_t i = 0; i < at.size(); ++i) {
    auto it = objects_at.find({at[i].x, at[i].y});
    if (it != objects_at.end()) it->second.push_back(static_cast<int>(i));
  }
  for (size_t d = 0; d < s.destinations.size(); ++d) {
    if (reason[d]) continue;
    auto it = objects_at.find({s.destinations[d].at.x, s.destinations[d].at.y});
    if (it->second.empty()) continue;  // empty: the other rules give the reason
    if (it->second.size() > 1 || s.objects[it->second.front()].type != s.destinations[d].type)
      reason[d] = Reason::Occupied;
  }
}

std::vector<std::optional<Reason>> reasons(const Scene& s, const Findings& found) {
  std::vector<std::optional<Reason>> reason(s.destinations.size());
  // Filled where an object's last push ends (a chain may push an object on again, or empty a
  // destination of a lower priority level), or where a placed object is never pushed.
  std::vector<char> filled(s.destinations.size(), 0);
  std::vector<int> last(s.objects.size(), -2);  // -2: never pushed
  for (const auto& p : found.sequence.pushes) last[p.object] = p.destination;
  for (int d : last)
    if (d >= 0) filled[d] = 1;
  for (size_t d = 0; d < s.destinations.size(); ++d) {
    const int o = found.eligibility.placed[d];
    if (o >= 0 && last[o] == -2 && !found.eligibility.ruled_out[d]) filled[d] = 1;
  }
  for (const auto& p : found.sequence.unplaced)
    if (p.destination >= 0) reason[p.destination] = Reason::Cycle;
  occupied(s, found.sequence.pushes, reason);
  for (size_t d = 0; d < s.destinations.size(); ++d) {
    if (filled[d] || reason[d]) continue;
    if (found.eligibility.ruled_out[d])
      reason[d] = found.eligibility.ruled_out[d];
    else if (found.repaired.dropped[d])
      reason[d] = found.repaired.dropped[d];
    else
      reason[d] = uncovered_reason(s, found.problems, d);
  }
  return reason;
}

// Reasons in the alphabetical order of their names, the order the message lists them in.
struct ByName {
  bool operator()(Reason a, Reason b) const {
    return std::string(to_string(a)) < std::string(to_string(b));
  }
};

// For crowded destinations: the first one's nearest neighbour, their spacing and the
// interference distance it is compared with, so that a lattice finer than the interference says
// so with both numbers.
std::string crowding(const Scene& s, const std::string& id) {
  size_t d = 0;
  while (d < s.destinations.size() && s.destinations[d].id != id) ++d;
  if (d == s.destinations.size()) return "";
  const Destination& a = s.destinations[d];
  size_t best = d;
  double gap = INFINITY;
  for (size_t e = 0; e < s.destinations.size(); ++e) {
    const double g = std::hypot(s.destinations[e].at.x - a.at.x, s.destinations[e].at.y - a.at.y);
    if (e != d && g < gap) gap = g, best = e;
  }
  if (best == d) return "";
  const Destination& b = s.destinations[best];
  const double limit =
      std::max(interference_distance(s, a.type, b.type), interference_distance(s, b.type, a.type));
  std::ostringstream m;
  m << " (" << a.id << " and " << b.id << " are " << gap << " apart; the interference distance is "
    << limit << ")";
  return m.str();
}

// An infeasible plan names its stuck objects: all of them stuck usually means a unit mistake.
std::string stuck_clause(const std::vector<std::string>& stuck) {
  std::ostringstream m;
  m << "; " << stuck.size() << " object" << (stuck.size() > 1 ? "s " : " ");
  for (size_t k = 0; k < stuck.size() && k < 8; ++k) m << (k ? ", " : "") << stuck[k];
  if (stuck.size() > 8) m << ", ...";
  m << (stuck.size() > 1 ? " are" : " is") << " stuck in forbidden space and cannot be pushed";
  return m.str();
}

std::string message(const Scene& s, const std::map<Reason, std::vector<std::string>, ByName>& by,
                    const SequenceResult& seq) {
  static const std::map<Reason, std::string> kWhy{
      {Reason::Forbidden, "lie in forbidden space"},
      {Reason::Disconnected, "cannot be reached by any usable object of their type"},
      {Reason::TooFew, "lack an object: too few usable objects of their type can reach them"},
      {Reason::Crowded, "lie closer than the interference distance to another destination"},
      {Reason::Cycle, "wait on a precedence cycle the planner could not break"},
      {Reason::GaveUp, "hit a planner limit (path search or repair rounds)"},
      {Reason::Occupied, "are occupied by another object that the plan does not move"}};
  std::ostringstream m;
  bool first = true;
  for (const auto& [why, ids] : by) {
    m << (first ? "" : "; ") << ids.size() << " destination" << (ids.size() > 1 ? "s " : " ");
    for (size_t k = 0; k < ids.size() && k < 8; ++k) m << (k ? ", " : "") << ids[k];
    if (ids.size() > 8) m << ", ...";
    m << " " << kWhy.at(why);
    if (why == Reason::Crowded) m << crowding(s, ids[0]);
    first = false;
  }
  if (!seq.ok) {
    m << "; pushes of objects";
    for (int o : seq.cycle_objects) m << " " << s.objects[o].id;
    m << " form a precedence cycle that exchanges and buffer moves did not break";
  }
  return m.str();
}

// The stats that depend on the order of the plan's steps.
void order_stats(const Scene& scene, const SequenceResult& sequence, Plan& plan) {
  PlanStats& st = plan.stats;
  st.order_ms = sequence.order_ms;
  st.travel_lower_bound = sequence.travel_bound;
  // The bound is below every order's travel; rounding alone could put it a hair above.
  st.travel_gap.reset();
  if (sequence.travel_bound > 0)
    st.travel_gap = std::max(0.0, plan.cost.travel / sequence.travel_bound - 1);
  if (scene.tip.timed()) st.execution_s = execution_time(scene, plan.steps).total_s;
}

PlanStats stats_of(const Context& ctx, const Plan& plan, const Findings& found) {
  const Scene& s = ctx.scene();
  const Counters& n = ctx.counters();
  const SequenceResult& seq = found.sequence;
  PlanStats st;
  st.objects = static_cast<long>(s.objects.size());
  st.destinations = static_cast<long>(s.destinations.size());
  st.obstacles = static_cast<long>(s.obstacles.size());
  st.pushes = static_cast<long>(plan.steps.size());
  st.detours = std::count_if(plan.steps.begin(), plan.steps.end(),
                             [](const Step& x) { return x.kind == StepKind::Detour; });
  st.stuck = static_cast<long>(plan.stuck.size());
  st.precedence_arcs = static_cast<long>(seq.arcs), st.buffer_moves = seq.buffer_moves;
  st.exchanges = seq.exchanges, st.initial_fvs = seq.initial_fvs;
  st.cspace_edges = static_cast<long>(ctx.cspace().edge_count());
  st.visibility_nodes = static_cast<long>(ctx.graph_nodes());
  st.safe_queries = n.safe_queries, st.assignment_solves = n.assignment_solves;
  st.repair_rounds = found.repaired.rounds, st.reroutes = n.reroutes + seq.reroutes;
  st.cspace_ms = n.cspace_ms, st.direct_graph_ms = n.direct_ms, st.assignment_ms = n.assign_ms;
  st.path_finding_ms = n.paths_ms + n.graph_ms, st.sequencing_ms = found.sequencing_ms;
  // What resolving cycles cost in push length; only meaningful when every push is in the plan.
  if (plan.status == PlanStatus::Ok)
    st.extra_push_length = plan.cost.push - found.assigned_push_length;
  return st;
}

}  // namespace

std::vector<Step> steps_of(const Scene& scene, const std::vector<Push>& pushes) {
  std::vector<Step> steps;
  for (const auto& p : pushes) {
    Step st{scene.objects[p.object].id, std::nullopt, StepKind::Buffer, p.path};
    if (p.destination >= 0) {
      st.destination = scene.destinations[p.destination].id;
      st.kind = push_kind(p.path);
    }
    steps.push_back(std::move(st));
  }
  return steps;
}

void report_order(const Scene& scene, const SequenceResult& sequence, Plan& plan) {
  plan.steps = steps_of(scene, sequence.pushes);
  plan.cost = compute_cost(scene, plan.steps);
  order_stats(scene, sequence, plan);
}

Plan report(const Context& ctx, const Findings& found, Clock::time_point start) {
  const Scene& s = ctx.scene();
  Plan plan;
  plan.steps = steps_of(s, found.sequence.pushes);
  const auto reason = reasons(s, found);
  std::map<Reason, std::vector<std::string>, ByName> by_reason;
  for (size_t d = 0; d < s.destinations.size(); ++d)
    if (reason[d]) {
      plan.unreachable.push_back(s.destinations[d].id);
      plan.reasons.push_back({s.destinations[d].id, *reason[d]});
      by_reason[*reason[d]].push_back(s.destinations[d].id);
    }
  for (size_t i = 0; i < s.objects.size(); ++i)
    if (found.eligibility.stuck[i]) plan.stuck.push_back(s.objects[i].id);
  plan.status = plan.unreachable.empty() ? PlanStatus::Ok : PlanStatus::Infeasible;
  plan.cost = compute_cost(s, plan.steps);
  if (!plan.unreachable.empty()) plan.message = message(s, by_reason, found.sequence);
  if (!plan.unreachable.empty() && !plan.stuck.empty()) plan.message += stuck_clause(plan.stuck);
  plan.stats = stats_of(ctx, plan, found);
  order_stats(s, found.sequence, plan);
  plan.stats.planning_ms = ms_since(start);
  return plan;
}

}  // namespace nanoplan::pipeline
