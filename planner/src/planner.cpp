// The paper's Planning(O, P, D), stage by stage. Two departures keep its results but not its
// cost: straight pushes are tested lazily (direct_assignment.cpp), and an explicit bounded repair
// loop keeps never-moved objects undisturbed (repair.cpp). Precedence cycles, the paper's
// FAILURE, are resolved where a change of destinations, paths or a buffer move allows (cycles.cpp).
#include "assignment.hpp"
#include "chains.hpp"
#include "clearing.hpp"
#include "context.hpp"
#include "eligibility.hpp"
#include "lattice.hpp"
#include "repair.hpp"
#include "report.hpp"
#include "sequence.hpp"

#include <nanoplan/model/names.hpp>

#include <algorithm>
#include <iomanip>
#include <map>
#include <optional>
#include <sstream>

namespace nanoplan {
namespace {

using namespace pipeline;

// Runs one stage; what escapes it (other than a precondition the caller broke) becomes a
// PlanningError naming the stage.
template <class F>
auto stage(Progress& progress, const char* name, F&& f) -> decltype(f()) {
  progress.start(name);
  try {
    return f();
  } catch (const std::invalid_argument&) {
    throw;
  } catch (const std::bad_alloc&) {
    throw PlanningError(name, "out of memory");
  } catch (const PlanningError&) {
    throw;
  } catch (const std::exception& e) {
    throw PlanningError(name, e.what());
  }
}

std::string assignment_counts(const Context& ctx) {
  const Counters& n = ctx.counters();
  std::string s = std::to_string(n.assignment_solves) + " solves, " +
                  std::to_string(n.safe_queries) + " safe-segment queries";
  if (n.path_searches > 0) s += ", " + std::to_string(n.path_searches) + " path searches";
  if (n.answers_read > 0) s += ", " + std::to_string(n.answers_read) + " read from the plan before";
  return s;
}

// A push of an object already on its destination moves nothing: it leaves the plan, and the
// destination counts as filled where the object rests. Only the fallback, which frees objects in
// place, assigns such pushes; a push that would disturb the resting object was in a cycle with
// it, so none is left in the order.
bool moves_nothing(const Scene& s, const Push& p) {
  // The push's own path, not the object's start: a buffer move's return also ends there.
  if (p.destination < 0) return false;
  const Point& d = s.destinations[p.destination].at;
  return std::all_of(p.path.begin(), p.path.end(), [&](const Point& q) { return q == d; });
}

void drop_pushes_in_place(const Scene& s, SequenceResult& seq, Eligibility& eligibility) {
  auto in_place = [&](const Push& p) {
    if (!moves_nothing(s, p)) return false;
    eligibility.placed[p.destination] = p.object;
    return true;
  };
  seq.pushes.erase(std::remove_if(seq.pushes.begin(), seq.pushes.end(), in_place),
                   seq.pushes.end());
  seq.unplaced.erase(std::remove_if(seq.unplaced.begin(), seq.unplaced.end(), in_place),
                     seq.unplaced.end());
}

// Does plan a fill more than plan b, level by level (destination priorities, the highest first:
// lexicographic), that is: fewer empty destinations at the first level where they differ?
bool fills_more(const Scene& s, const Plan& a, const Plan& b) {
  std::map<std::string, long> level;
  for (const Destination& d : s.destinations) level[d.id] = d.priority;
  std::map<long, long, std::greater<long>> empty;  // level -> a's empty minus b's
  for (const std::string& id : a.unreachable) ++empty[level.at(id)];
  for (const std::string& id : b.unreachable) --empty[level.at(id)];
  for (const auto& [l, difference] : empty)
    if (difference != 0) return difference < 0;
  return false;
}

// Pushes of objects that started on a destination of their type.
long moved_in_place(const std::vector<Push>& pushes, const Eligibility& in_place) {
  std::vector<char> placed;
  for (int o : in_place.placed)
    if (o >= 0) placed.resize(std::max(placed.size(), size_t(o) + 1)), placed[o] = 1;
  return std::count_if(pushes.begin(), pushes.end(), [&](const Push& p) {
    return size_t(p.object) < placed.size() && placed[p.object];
  });
}

// A plan whose order may still wait for its improvement: the stages after the sequencing do not
// depend on the order, and a first plan that the squared fallback replaces never needs it (a
// lattice of 2,000 objects: 419 pushes improved for nothing). Whatever reads the order or the
// travel settles the plan first.
struct Planned {
  PlanStages stages;
  std::optional<OrderToImprove> later;  // with the sequence it reorders
  SequenceResult sequence;
};

// A plan whose order is final (the chains', the trap grid's).
Planned settled(PlanStages stages) {
  return Planned{std::move(stages), std::nullopt, {}};
}

// "travel 1088.2, 26.3 % above its lower bound".
std::string travel_line(const Plan& plan) {
  std::ostringstream line;
  line << std::fixed << std::setprecision(1) << "travel " << plan.cost.travel;
  if (plan.stats.travel_gap)
    line << ", " << 100 * *plan.stats.travel_gap << " % above its lower bound";
  return line.str();
}

// The plan's order improved (when it waits), its steps, costs and order statistics again.
void settle(Context& ctx, Planned& p, Progress& said) {
  if (!p.later) return;
  const auto t = Clock::now();
  stage(said, "order", [&] { improve_order_of(ctx, *p.later, p.sequence); });
  const Scene& scene = ctx.scene();
  std::vector<Push>& pushes = p.sequence.pushes;
  pushes.erase(std::remove_if(pushes.begin(), pushes.end(),
                              [&](const Push& x) { return moves_nothing(scene, x); }),
               pushes.end());
  Plan& plan = p.stages.plan;
  report_order(scene, p.sequence, plan);
  plan.stats.sequencing_ms += ms_since(t);
  said.end(travel_line(plan));
  p.later.reset();
}

// Assignment to report on one eligibility; `in_place` is the first plan's, which names the
// objects that started on a destination of their type.
Planned plan_with(Context& ctx, Eligibility eligibility, const Eligibility& in_place,
                  Progress& said, Clock::time_point start) {
  const Scene& scene = ctx.scene();
  Planned planned_out;
  PlanStages& out = planned_out.stages;
  OrderToImprove& later = planned_out.later.emplace();
  // BipartiteGraph, Assignment, FindPaths for the uncovered, ExtendBipartiteGraph, Assignment:
  // one problem per object type.
  std::vector<TypeProblem> problems = stage(said, "assignment", [&] {
    const auto t = Clock::now();
    std::vector<TypeProblem> tps = type_problems(ctx, eligibility);
    ctx.counters().assign_ms += ms_since(t);  // a sparse graph finds its candidates here
    for (TypeProblem& tp : tps) assign_type(ctx, tp, &out.direct);
    return tps;
  });
  said.end(assignment_counts(ctx));

  // Objects that never move are obstacles for every push.
  const Repaired repaired = stage(said, "repair", [&] { return repair(ctx, problems); });
  said.end(std::to_string(repaired.rounds) + " rounds, " + std::to_string(repaired.pushes.size()) +
           " pushes kept");
  std::vector<Push> planned;
  double assigned_push_length = 0;
  for (const MatchedPush& p : repaired.pushes) {
    planned.push_back({p.object, p.destination, p.path});
    assigned_push_length += path_length(p.path);
  }
  out.extended = steps_of(scene, planned);

  // PrecedenceGraph, its cycles resolved, and the nearest-next topological sort.
  const auto t = Clock::now();
  SequenceResult sequence =
      stage(said, "sequencing", [&] { return sequence_pushes(ctx, std::move(planned), later); });
  drop_pushes_in_place(scene, sequence, eligibility);
  const double sequencing_ms = ms_since(t);
  said.end(std::to_string(sequence.pushes.size()) + " pushes ordered, " +
           std::to_string(sequence.exchanges + sequence.reroutes + sequence.buffer_moves) +
           " cycle changes");

  out.plan = stage(said, "report", [&] {
    return report(ctx,
                  {eligibility, problems, repaired, sequence, assigned_push_length, sequencing_ms},
                  start);
  });
  out.plan.stats.moved_in_place = moved_in_place(sequence.pushes, in_place);
  said.end(std::string("plan ") + to_string(out.plan.status));
  keep_searches(ctx, problems);  // the squared fallback plans this scene again
  planned_out.sequence = std::move(sequence);
  return planned_out;
}

// A plan's steps as pushes (scene indices), in its order.
std::vector<Push> pushes_of(const Scene& scene, const Plan& plan) {
  std::map<std::string, int> object_of, destination_of;
  for (size_t i = 0; i < scene.objects.size(); ++i) object_of[scene.objects[i].id] = int(i);
  for (size_t d = 0; d < scene.destinations.size(); ++d)
    destination_of[scene.destinations[d].id] = int(d);
  std::vector<Push> done;
  for (const Step& st : plan.steps)
    done.push_back({object_of.at(st.object),
                    st.destination ? destination_of.at(*st.destination) : -1, st.path});
  return done;
}

// The chains fallback's plan: every push straight and already in execution order (chains.cpp),
// after the pushes `done` (valid in their order; `first` counts how they were made). With a
// placement tolerance the objects in place are done and no chain moves them.
PlanStages complete_by_chains(Context& ctx, const Eligibility& eligibility,
                              const std::vector<Push>& done, const PlanStats& first, Progress& said,
                              Clock::time_point start) {
  const Scene& scene = ctx.scene();
  PlanStages out;
  const auto t = Clock::now();
  const ChainFill fill = stage(said, "chains", [&] {
    return fill_by_chains(ctx, eligibility, !(scene.placement_tolerance > 0), done);
  });
  said.end(std::to_string(fill.searches) + " searches, " + std::to_string(fill.pushes.size()) +
           " pushes, " + std::to_string(fill.chain_pushes) + " off a destination, " +
           std::to_string(fill.buffer_moves) + " clearing moves");
  Repaired repaired;
  repaired.dropped = fill.reason;
  SequenceResult sequence;
  sequence.pushes = fill.pushes;
  // The replayed plan's own cycle changes; the chains' clearing moves are counted apart.
  sequence.buffer_moves = static_cast<int>(first.buffer_moves);
  sequence.exchanges = static_cast<int>(first.exchanges);
  sequence.initial_fvs = static_cast<int>(first.initial_fvs);
  double push_length = 0;
  for (const Push& p : sequence.pushes) push_length += path_length(p.path);
  out.extended = steps_of(scene, sequence.pushes);
  const double chains_ms = ms_since(t);
  // Only the objects in place that no step moves still fill their destination where they are
  // (a squared plan replayed under the chains may have shifted them).
  Eligibility at_end = eligibility;
  std::vector<char> pushed(scene.objects.size(), 0);
  for (const Push& p : sequence.pushes) pushed[p.object] = 1;
  for (int& o : at_end.placed)
    if (o >= 0 && pushed[o]) o = -1;
  out.plan = stage(said, "report", [&] {
    // The type problems only name why a destination stays empty (too few objects, ...); built
    // only when one does (their cost bounds fill a matrix of every pair).
    const std::vector<TypeProblem> problems =
        fill.empty > 0 ? type_problems(ctx, at_end) : std::vector<TypeProblem>{};
    return report(ctx, {at_end, problems, repaired, sequence, push_length, chains_ms}, start);
  });
  out.plan.stats.moved_in_place = moved_in_place(sequence.pushes, eligibility);
  out.plan.stats.clearing_moves = fill.buffer_moves + first.clearing_moves;
  said.end(std::string("plan ") + to_string(out.plan.status));
  return out;
}

// The fallback runs when destinations stay empty and planning again could change something: by
// chains for every reason but forbidden and crowded; with squared length (and objects in place
// free to move, without a placement tolerance) on a cycle or a planner limit, unless the first
// plan was exactly that.
bool wants_fallback(FallbackKind kind, const PlannerOptions& o, const Eligibility& e,
                    const Plan& plan, double tolerance) {
  if (kind == FallbackKind::None || plan.status == PlanStatus::Ok) return false;
  const bool blocked = std::any_of(plan.reasons.begin(), plan.reasons.end(), [](const auto& r) {
    return r.second == Reason::Cycle || r.second == Reason::GaveUp;
  });
  // Chains also move objects in place and clear crowding ones: any destination left empty can
  // gain, except where it is forbidden or crowded.
  if (kind == FallbackKind::Chains)
    return std::any_of(plan.reasons.begin(), plan.reasons.end(), [](const auto& r) {
      return r.second != Reason::Forbidden && r.second != Reason::Crowded;
    });
  const bool any_placed =
      std::any_of(e.placed.begin(), e.placed.end(), [](int object) { return object >= 0; });
  return blocked && (o.cost != CostKind::SquaredLength || (any_placed && !(tolerance > 0)));
}

// The squared fallback's plan: squared length, and the objects in place free to move unless a
// placement tolerance declares them done (a re-imaged scene).
Planned plan_squared(Context& ctx, const Eligibility& eligibility, Progress& said,
                     Clock::time_point start) {
  ctx.set_cost(CostKind::SquaredLength);
  Eligibility released = eligibility;
  released.kept.clear();
  if (!(ctx.scene().placement_tolerance > 0)) released.placed.assign(released.placed.size(), -1);
  return plan_with(ctx, released, eligibility, said, start);
}

// Runs one fallback on a plan that left destinations empty; keeps its plan when it fills more
// (level by level, see fills_more), and then says so.
bool fall_back(FallbackKind kind, Context& ctx, const Eligibility& eligibility, Planned& planned,
               Progress& said, Clock::time_point start) {
  const Scene& scene = ctx.scene();
  PlanStages& out = planned.stages;
  if (!wants_fallback(kind, ctx.options(), eligibility, out.plan, scene.placement_tolerance))
    return false;
  const bool chains = kind == FallbackKind::Chains;
  if (chains) settle(ctx, planned, said);  // the chains replay the plan in its order
  said.note(std::string("fallback: ") + std::to_string(out.plan.unreachable.size()) +
            " destinations empty; " +
            (chains ? "filling them by shifting chains"
                    : std::string("planning again with squared length") +
                          (scene.placement_tolerance > 0 ? "" : ", objects in place free")));
  Planned second = chains ? settled(complete_by_chains(ctx, eligibility, pushes_of(scene, out.plan),
                                                       out.plan.stats, said, start))
                          : plan_squared(ctx, eligibility, said, start);
  const bool keep = fills_more(scene, second.stages.plan, out.plan);
  const long runs = out.plan.stats.fallback_runs + 1;
  if (keep) planned = std::move(second);
  out.plan.stats.fallback_runs = runs, out.plan.stats.fallback_kept |= keep;
  said.note(std::string("fallback: ") + (keep ? "kept" : "not kept") + ", " +
            std::to_string(out.plan.unreachable.size()) + " destinations empty");
  return keep;
}

// With kept pushes, the plan that keeps them; where it is not ok, the scene is planned afresh
// too and the plan that fills more wins (the kept one on a tie).
Planned plan_keeping(Context& ctx, const Eligibility& eligibility, Progress& said,
                     Clock::time_point start) {
  Planned out = plan_with(ctx, eligibility, eligibility, said, start);
  const Plan& plan = out.stages.plan;
  if (eligibility.kept.empty() || plan.status == PlanStatus::Ok) return out;
  said.note("kept pushes: the plan is " + std::string(to_string(plan.status)) +
            "; planning afresh");
  Eligibility afresh = eligibility;
  afresh.kept.clear();
  Planned second = plan_with(ctx, afresh, afresh, said, start);
  if (fills_more(ctx.scene(), second.stages.plan, plan)) out = std::move(second);
  return out;
}

// The plan as `run` returns it: the whole call's time, and the C-space it worked on.
PlanStages finish(Planned planned, Context& ctx, Progress& said, Clock::time_point start) {
  settle(ctx, planned, said);
  PlanStages& out = planned.stages;
  out.plan.stats.planning_ms = ms_since(start);
  out.cspace = ctx.cspace().regions();
  return std::move(out);
}

PlanStages run(const Scene& scene, const PlannerOptions& options, const ProgressFn& progress,
               const std::vector<KeptPush>& kept = {}, bool clear = true);

// Clearing moves (clearing.cpp) for a plan that is not ok, or whose pushes detour around objects
// that never move: the scene is planned again (with `options`, before any fallback changed the
// cost) with those objects pushed aside first, and that plan, the clearing steps first, is kept
// when it fills more, or as much at a cost (push + travel) at least 10 % lower.
void clear_and_replan(Context& ctx, const Eligibility& eligibility, const PlannerOptions& options,
                      const ProgressFn& progress, Progress& said, Planned& planned) {
  const Scene& scene = ctx.scene();
  settle(ctx, planned, said);  // its order and cost are compared
  PlanStages& out = planned.stages;
  const bool ok = out.plan.status == PlanStatus::Ok;
  if (options.fallback != FallbackKind::Chains || (ok && out.plan.stats.reroutes == 0)) return;
  const std::optional<Clearing> c = stage(said, "clearing", [&] {
    std::map<std::string, int> destination_of;
    for (size_t d = 0; d < scene.destinations.size(); ++d)
      destination_of[scene.destinations[d].id] = int(d);
    // Where an object in the way could be why (not too few, ...; cycles are the sequencing's,
    // see resolve_cycles).
    std::vector<int> empty;
    for (const auto& [id, why] : out.plan.reasons)
      if (why == Reason::GaveUp || why == Reason::Disconnected)
        empty.push_back(destination_of.at(id));
    return clearing_moves(ctx, eligibility, pushes_of(scene, out.plan), empty);
  });
  said.end(c ? std::to_string(c->pushes.size()) + " pushed aside; planning again"
             : std::string("nothing to push aside"));
  if (!c) return;
  PlanStages again = run(c->cleared, options, progress, {}, false);
  Plan& p = again.plan;
  std::vector<Step> steps = steps_of(scene, c->pushes);
  steps.insert(steps.end(), p.steps.begin(), p.steps.end());
  p.steps = std::move(steps);
  p.cost = compute_cost(scene, p.steps);
  p.stats.pushes = static_cast<long>(p.steps.size());
  p.stats.clearing_moves += static_cast<long>(c->pushes.size());
  // The bound was of the second plan's steps alone.
  p.stats.travel_lower_bound.reset(), p.stats.travel_gap.reset();
  if (scene.tip.timed()) p.stats.execution_s = execution_time(scene, p.steps).total_s;
  const bool keep = fills_more(scene, p, out.plan) ||
                    (!fills_more(scene, out.plan, p) && p.cost.total <= 0.9 * out.plan.cost.total);
  said.note(std::string("clearing: ") + (keep ? "kept" : "not kept") + ", cost " +
            std::to_string(p.cost.total) + " against " + std::to_string(out.plan.cost.total));
  if (keep) out = std::move(again);
}

PlanStages run(const Scene& scene, const PlannerOptions& options, const ProgressFn& progress,
               const std::vector<KeptPush>& kept, bool clear) {
  const auto start = Clock::now();
  options.validate();
  Progress said(progress);
  std::optional<Context> built;  // the C-space of the obstacles
  stage(said, "c-space", [&] { built.emplace(scene, options, said); });
  Context& ctx = *built;
  said.end(std::to_string(ctx.cspace().regions().size()) + " regions, " +
           std::to_string(ctx.cspace().edge_count()) + " edges");
  const Eligibility eligibility = stage(said, "eligibility", [&] {
    Eligibility e = find_eligibility(ctx);
    std::vector<Push> candidates;
    for (const KeptPush& k : kept) candidates.push_back({k.object, k.destination, k.path});
    keep_valid_pushes(ctx, candidates, e);
    return e;
  });
  said.end(kept.empty() ? ""
                        : std::to_string(eligibility.kept.size()) + " of " +
                              std::to_string(kept.size()) + " pushes kept");

  // A trap grid: moves along the grid, the chains for what they leave; kept when ok, else only
  // when it fills more than the general pipeline's plan.
  std::optional<PlanStages> on_grid;
  if (options.lattice && kept.empty()) {
    std::optional<LatticePlan> grid =
        stage(said, "lattice", [&] { return plan_lattice(ctx, eligibility); });
    said.end(grid ? std::to_string(grid->pushes.size()) + " pushes " +
                        (grid->moves == LatticeMoves::Corridors ? "between the rows"
                                                                : "compacting columns and rows")
                  : std::string("not a trap grid"));
    if (grid) {
      on_grid = complete_by_chains(ctx, eligibility, grid->pushes, PlanStats{}, said, start);
      on_grid->plan.stats.lattice_pushes = static_cast<long>(grid->pushes.size());
      if (on_grid->plan.status == PlanStatus::Ok)
        return finish(settled(std::move(*on_grid)), ctx, said, start);
    }
  }
  Planned out = plan_keeping(ctx, eligibility, said, start);
  // A first plan left with a few holes is completed by chains (objects in place stay unless a
  // chain needs them). Then squared length (dense arrays, many holes: each object moved once,
  // where chains would push the same atoms on for every hole behind them); where destinations
  // still stay empty, chains complete the better plan.
  // (Chains never run twice on one plan: what they could not fill there, they cannot.)
  const bool chains = options.fallback == FallbackKind::Chains;
  bool completed = false;
  if (chains &&
      out.stages.plan.unreachable.size() <= std::max<size_t>(8, scene.destinations.size() / 20))
    fall_back(FallbackKind::Chains, ctx, eligibility, out, said, start), completed = true;
  if (options.fallback != FallbackKind::None &&
      fall_back(FallbackKind::Squared, ctx, eligibility, out, said, start))
    completed = false;
  if (chains && !completed) fall_back(FallbackKind::Chains, ctx, eligibility, out, said, start);
  if (on_grid && fills_more(scene, on_grid->plan, out.stages.plan))
    out = settled(std::move(*on_grid));
  if (clear && kept.empty()) clear_and_replan(ctx, eligibility, options, progress, said, out);
  return finish(std::move(out), ctx, said, start);
}

}  // namespace

std::vector<geometry::ObstacleShape> obstacle_shapes(const Scene& scene) {
  std::vector<geometry::ObstacleShape> shapes;
  for (const auto& o : scene.obstacles) shapes.push_back({o.polygon, o.clearance});
  return shapes;
}

geometry::CSpaceOptions cspace_options(const Scene& scene, const PlannerOptions& options) {
  geometry::CSpaceOptions co;
  co.max_arc_angle_deg = options.max_arc_angle_deg;
  co.workspace = scene.workspace;
  return co;
}

Plan plan_scene(const Scene& scene, const PlannerOptions& options, const ProgressFn& progress) {
  return run(scene, options, progress).plan;
}

Plan plan_scene(const Scene& scene) {
  return plan_scene(scene, scene.options);
}

Plan plan_scene_keeping(const Scene& scene, const PlannerOptions& options,
                        const std::vector<KeptPush>& kept, const ProgressFn& progress) {
  return run(scene, options, progress, kept).plan;
}

PlanStages plan_stages(const Scene& scene, const PlannerOptions& options) {
  return run(scene, options, {});
}

}  // namespace nanoplan
