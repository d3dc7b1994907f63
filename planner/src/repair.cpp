#include "repair.hpp"

#include "resting_index.hpp"

#include <map>
#include <memory>

namespace nanoplan::pipeline {
namespace {

std::vector<char> moved_objects(const Scene& s, const std::vector<MatchedPush>& pushes,
                                const std::vector<char>* dropped = nullptr) {
  std::vector<char> moved(s.objects.size(), 0);
  for (size_t i = 0; i < pushes.size(); ++i)
    if (!dropped || !(*dropped)[i]) moved[pushes[i].object] = 1;
  return moved;
}

// The C-space with every never-moved object as a disc of its interference distance, and its
// path finder, built once per pushed type and round (a mesh costs far more than one search).
struct Around {
  geometry::CSpace space;
  geometry::VisibilityGraph graph;
  explicit Around(geometry::CSpace cs) : space(std::move(cs)), graph(space) {}
};

// A path around the never-moved objects, or none when the search finds none or its path still
// disturbs one of them.
std::optional<Polyline> reroute(Context& ctx, const MatchedPush& p, const RestingObjects& resting,
                                const Around& around) {
  const Scene& s = ctx.scene();
  auto found =
      around.graph.shortest_paths(s.destinations[p.destination].at, {s.objects[p.object].at}, 1);
  if (!found[0] || resting.disturbed_by(p.object, found[0]->path)) return std::nullopt;
  return found[0]->path;
}

// The C-spaces around the resting objects, per pushed type, and which objects moved when they
// were built: a round whose moved objects are the same reuses them (often every round after the
// first, when re-assignment only trades destinations among the objects already moving).
struct AroundCache {
  std::vector<char> moved;
  std::map<std::string, std::unique_ptr<Around>> by_type;
};

// One round: pushes that disturb a never-moved object are rerouted around it or banned.
bool repair_round(Context& ctx, std::vector<TypeProblem>& problems, int round, AroundCache& cache) {
  const Scene& s = ctx.scene();
  const std::vector<MatchedPush> pushes = matched_pushes(ctx, problems);
  const std::vector<char> moved = moved_objects(s, pushes);
  const RestingObjects resting(ctx, moved);
  const bool may_reroute = round < ctx.options().repair_rounds &&
                           ctx.options().path_finder == PathFinderKind::Visibility;
  if (cache.moved != moved) cache.by_type.clear(), cache.moved = moved;
  auto& around = cache.by_type;
  bool changed = false;
  for (const MatchedPush& p : pushes) {
    if (!resting.disturbed_by(p.object, p.path)) continue;
    changed = true;
    TypeProblem& tp = problems[p.problem];
    const int c = tp.match[p.row];
    std::optional<Polyline> path;
    if (may_reroute) {
      const std::string& type = s.objects[p.object].type;
      auto& space = around[type];
      if (!space) {
        std::vector<geometry::ObstacleShape> discs;
        for (size_t i = 0; i < s.objects.size(); ++i)
          if (!moved[i])
            discs.push_back({{s.objects[i].at}, ctx.interference(type, s.objects[i].type)});
        space = std::make_unique<Around>(ctx.cspace().with_extra_obstacles(discs));
      }
      path = reroute(ctx, p, resting, *space);
    }
    if (!path) {
      tp.graph.ban(c, p.row);
      continue;
    }
    const bool detour = push_kind(*path) == StepKind::Detour;
    tp.graph.open({c, p.row, ctx.cost_of(*path), detour ? static_cast<int>(tp.paths.size()) : -1});
    if (detour) tp.paths.push_back(*path);
    ++ctx.counters().reroutes;
  }
  return changed;
}

}  // namespace

Repaired repair(Context& ctx, std::vector<TypeProblem>& problems) {
  Repaired out;
  AroundCache cache;
  for (; out.rounds <= ctx.options().repair_rounds; ++out.rounds) {
    ctx.progress().tick("round " + std::to_string(out.rounds + 1));
    if (!repair_round(ctx, problems, static_cast<int>(out.rounds), cache)) break;
    for (auto& tp : problems) assign_type(ctx, tp, nullptr);
  }
  // Dropping a push leaves its object resting, which may disturb another: repeat to a fixed point.
  const Scene& s = ctx.scene();
  std::vector<MatchedPush> pushes = matched_pushes(ctx, problems);
  std::vector<char> dropped(pushes.size(), 0);
  out.dropped.assign(s.destinations.size(), std::nullopt);
  for (bool again = true; again;) {
    again = false;
    const RestingObjects resting(ctx, moved_objects(s, pushes, &dropped));
    for (size_t i = 0; i < pushes.size(); ++i)
      if (!dropped[i] && resting.disturbed_by(pushes[i].object, pushes[i].path))
        dropped[i] = 1, out.dropped[pushes[i].destination] = Reason::GaveUp, again = true;
  }
  for (size_t i = 0; i < pushes.size(); ++i)
    if (!dropped[i]) out.pushes.push_back(std::move(pushes[i]));
  return out;
}

}  // namespace nanoplan::pipeline
