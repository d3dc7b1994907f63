// Stage 3: FindPaths for the destinations the direct assignment left uncovered (the visibility
// graph with Dijkstra, one search from the destination to every object, or the paper's PRM),
// ExtendBipartiteGraph with the paths found, and the Assignment again.
#include "assignment.hpp"

#include <algorithm>
#include <cstdint>
#include <limits>

namespace nanoplan::pipeline {
namespace {

// An open edge for a found path: straight when it is one segment, else a stored detour.
void add_found(Context& ctx, TypeProblem& tp, int c, int r, const Polyline& path) {
  if (tp.graph.banned(c, r)) return;  // the repair loop ruled this pair out for good
  if (push_kind(path) == StepKind::Direct) {
    const Scene& s = ctx.scene();
    tp.graph.open(
        {c, r, ctx.cost_of({s.objects[tp.objs[c]].at, s.destinations[tp.dests[r]].at}), -1});
    return;
  }
  tp.graph.open({c, r, ctx.cost_of(path), static_cast<int>(tp.paths.size())});
  tp.paths.push_back(path);
}

void find_paths_prm(Context& ctx, TypeProblem& tp, int r, const std::vector<char>* taken) {
  const Scene& s = ctx.scene();
  const PlannerOptions& o = ctx.options();
  geometry::PrmOptions po;
  po.seed = o.seed * 1000003u + static_cast<std::uint64_t>(tp.dests[r]);
  po.max_samples = o.prm_max_samples, po.growth = o.prm_growth;
  // Only objects whose edge is still open are worth connecting to.
  std::vector<int> open;
  std::vector<Point> open_points;
  for (size_t c = 0; c < tp.objs.size(); ++c)
    if (!tp.graph.banned(static_cast<int>(c), r) && !(taken && (*taken)[c]))
      open.push_back(static_cast<int>(c)), open_points.push_back(s.objects[tp.objs[c]].at);
  auto found = geometry::prm_path(ctx.cspace(), s.destinations[tp.dests[r]].at, open_points, po);
  if (found)
    add_found(ctx, tp, open[found->target], r, found->path);
  else
    tp.gave_up[r] = 1;
}

// The paper's FindPaths reaches every object, each search combing all the free space (10,000
// objects among 1,000 obstacles: half a second a destination). The assignment only needs the
// paths that can undercut its duals, and a search settles objects by path length, so a sparse
// graph searches the nearest few and extend_cut_searches goes farther where the duals ask.
// Costs other than the length, the margin's second search and geodesic mode search everything.
constexpr std::size_t kFirstSearchLimit = 64, kSearchGrowth = 8;

std::size_t search_limit(const Context& ctx, const TypeProblem& tp, int r) {
  const PlannerOptions& o = ctx.options();
  const bool cut = tp.graph.sparse() && o.assignment != AssignmentMode::Geodesic &&
                   (o.cost == CostKind::Length || o.cost == CostKind::LengthPlusTurns) &&
                   !(o.margin > 0);
  if (!cut) return SIZE_MAX;
  const std::size_t last = tp.reach.empty() ? 0 : tp.reach[static_cast<size_t>(r)].limit;
  if (last == 0) return kFirstSearchLimit;
  return last > SIZE_MAX / kSearchGrowth ? SIZE_MAX : last * kSearchGrowth;
}

// With a margin, each detour comes from its C-space where that path keeps the clearance's route
// (Context::with_margin), else from the clearance's C-space.
void find_paths_visibility(Context& ctx, TypeProblem& tp, int r) {
  const Scene& s = ctx.scene();
  const Point& from = s.destinations[tp.dests[r]].at;
  std::vector<Point> targets;
  for (int o : tp.objs) targets.push_back(s.objects[o].at);
  const std::size_t limit = search_limit(ctx, tp, r);
  auto found = ctx.graph().shortest_paths(from, targets, limit);
  if (const auto* band = ctx.margin_graph()) {
    auto wide = band->shortest_paths(from, targets);
    for (size_t c = 0; c < found.size(); ++c)
      found[c] =
          Context::with_margin(std::move(wide[c]), std::move(found[c]), ctx.options().margin);
  }
  std::size_t reached = 0;
  double farthest = 0;
  for (const auto& f : found)
    if (f) ++reached, farthest = std::max(farthest, f->length);
  // Fewer than the limit: the search ran out of free space, so the rest are unreachable.
  const bool cut = reached >= limit;
  for (size_t c = 0; c < found.size(); ++c)
    if (found[c])
      add_found(ctx, tp, static_cast<int>(c), r, found[c]->path);
    else if (!cut)
      tp.graph.forbid(static_cast<int>(c), r);
  if (limit == SIZE_MAX) return;
  if (tp.reach.empty()) tp.reach.resize(tp.dests.size());
  // Every path not found is at least as long as the farthest found one, up to the rounding of
  // its length and the little that pulling a rounded path taut takes off.
  tp.reach[static_cast<size_t>(r)] =
      DetourReach{limit, cut ? farthest * (1 - 0x1p-20) : std::numeric_limits<double>::infinity()};
}

size_t covered(const TypeProblem& tp) {
  size_t k = 0;
  for (int c : tp.match) k += c >= 0;
  return k;
}

// The PRM finds one path per destination, so several may have found the same object: search
// again for those still uncovered, among the objects nobody took, while that covers more.
void search_again_for_the_uncovered(Context& ctx, TypeProblem& tp) {
  for (size_t round = 0; round < tp.match.size(); ++round) {
    std::vector<char> taken(tp.objs.size(), 0);
    for (int c : tp.match)
      if (c >= 0) taken[c] = 1;
    bool again = false;
    for (size_t r = 0; r < tp.match.size(); ++r)
      if (tp.match[r] < 0 && !tp.gave_up[r])
        find_paths(ctx, tp, static_cast<int>(r), &taken), again = true;
    if (!again) return;
    const size_t before = covered(tp);
    assign_with_lazy_edges(ctx, tp, false);
    if (covered(tp) <= before) return;
  }
}

}  // namespace

void find_paths(Context& ctx, TypeProblem& tp, int r, const std::vector<char>* taken) {
  const auto t = Clock::now();
  tp.searched[r] = 1;
  if (ctx.options().path_finder == PathFinderKind::Prm)
    find_paths_prm(ctx, tp, r, taken);
  else
    find_paths_visibility(ctx, tp, r);
  ctx.counters().paths_ms += ms_since(t);
  ++ctx.counters().path_searches;
  if (ctx.progress().wanted())
    ctx.progress().tick(std::to_string(ctx.counters().path_searches) + " path searches");
}

namespace {

// Could an object FindPaths did not reach from row r lower the assignment? Its push costs at
// least the longer of the row's radius and its straight distance (a path is never shorter), and
// it can only help where that undercuts u_r + v_c. Edges the graph holds open are the solver's
// own to weigh, and banned ones are never used.
bool may_undercut(const Context& ctx, const TypeProblem& tp, const matching::Assignment& a,
                  size_t r) {
  const double radius = tp.reach[r].radius, u = a.row_potential[r];
  const Point& q = ctx.scene().destinations[tp.dests[r]].at;
  for (size_t c = 0; c < tp.objs.size(); ++c) {
    const double need = u + a.col_potential[c];
    if (!(need > radius)) continue;
    const int o = static_cast<int>(c), row = static_cast<int>(r);
    if (tp.graph.banned(o, row) || tp.graph.state(o, row) == matching::EdgeState::Open) continue;
    if (distance(ctx.scene().objects[tp.objs[c]].at, q) < need) return true;
  }
  return false;
}

}  // namespace

bool extend_cut_searches(Context& ctx, TypeProblem& tp, const matching::Assignment& a) {
  bool searched = false;
  for (size_t r = 0; r < tp.reach.size(); ++r)
    if (tp.reach[r].radius < std::numeric_limits<double>::infinity() && may_undercut(ctx, tp, a, r))
      find_paths(ctx, tp, static_cast<int>(r)), searched = true;
  return searched;
}

void assign_type(Context& ctx, TypeProblem& tp, std::vector<Step>* direct) {
  const bool geodesic = ctx.options().assignment == AssignmentMode::Geodesic;
  assign_with_lazy_edges(ctx, tp, geodesic);
  if (direct)
    for (size_t r = 0; r < tp.match.size(); ++r)
      if (tp.match[r] >= 0) {
        Polyline path = push_path(ctx, tp, static_cast<int>(r));
        direct->push_back(Step{ctx.scene().objects[tp.objs[tp.match[r]]].id,
                               ctx.scene().destinations[tp.dests[r]].id, push_kind(path), path});
      }
  if (geodesic) return;
  bool searched_any = false;
  for (size_t r = 0; r < tp.match.size(); ++r)
    if (tp.match[r] < 0 && !tp.searched[r])
      find_paths(ctx, tp, static_cast<int>(r)), searched_any = true;
  if (searched_any) assign_with_lazy_edges(ctx, tp, false);
  if (ctx.options().path_finder == PathFinderKind::Prm) search_again_for_the_uncovered(ctx, tp);
}

Polyline push_path(const Context& ctx, const TypeProblem& tp, int r) {
  const int c = tp.match[r];
  const auto edge = tp.graph.find(c, r);
  if (edge && edge->path >= 0) return tp.paths[edge->path];
  return {ctx.scene().objects[tp.objs[c]].at, ctx.scene().destinations[tp.dests[r]].at};
}

std::vector<MatchedPush> matched_pushes(const Context& ctx,
                                        const std::vector<TypeProblem>& problems) {
  std::vector<MatchedPush> pushes;
  for (size_t p = 0; p < problems.size(); ++p) {
    const TypeProblem& tp = problems[p];
    for (size_t r = 0; r < tp.match.size(); ++r)
      if (tp.match[r] >= 0)
        pushes.push_back(MatchedPush{
            {tp.objs[tp.match[r]], tp.dests[r], push_path(ctx, tp, static_cast<int>(r))},
            static_cast<int>(p),
            static_cast<int>(r)});
  }
  return pushes;
}

}  // namespace nanoplan::pipeline
