#include "repair.hpp"

#include "reroute.hpp"

#include <algorithm>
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

// The C-spaces around the resting objects, per pushed type, and which objects moved when they
// were built: a round whose moved objects are the same reuses them (often every round after the
// first, when re-assignment only trades destinations among the objects already moving).
struct AroundCache {
  std::vector<char> moved;
  std::map<std::string, std::unique_ptr<Around>> by_type;
  int local_reroutes = 0;  // in all rounds: past a few, one full C-space costs less
};

// Local C-spaces cost a fraction of the full one each; past this many, the full one is cheaper.
constexpr int kLocalReroutes = 8;
// Reroutes tried before a round where most pushes disturb judges them hopeless: the local ones,
// before the C-space around every resting disc is built.
constexpr size_t kRerouteSample = kLocalReroutes;

// What one round found: pushes that disturbed a never-moved object, of how many, and how many of
// those a reroute kept.
struct RoundCounts {
  size_t disturbing = 0, pushes = 0, rerouted = 0;
};

// One round: pushes that disturb a never-moved object are rerouted around it or banned.
RoundCounts repair_round(Context& ctx, std::vector<TypeProblem>& problems, int round,
                         AroundCache& cache) {
  const Scene& s = ctx.scene();
  const std::vector<MatchedPush> pushes = matched_pushes(ctx, problems);
  const std::vector<char> moved = moved_objects(s, pushes);
  const RestingObjects resting(ctx, moved);
  const bool may_reroute = round < ctx.options().repair_rounds &&
                           ctx.options().path_finder == PathFinderKind::Visibility;
  if (cache.moved != moved) cache.by_type.clear(), cache.moved = moved;
  const size_t resting_count = static_cast<size_t>(std::count(moved.begin(), moved.end(), 0));
  auto& around = cache.by_type;
  std::vector<const MatchedPush*> disturbing;
  for (const MatchedPush& p : pushes)
    if (resting.disturbed_by(p.object, p.path)) disturbing.push_back(&p);
  RoundCounts counts{disturbing.size(), pushes.size(), 0};
  // Where most pushes disturb, reroutes stop once the first kRerouteSample tried kept under a
  // tenth (a dense array's placed atoms leave no way round); the rest are banned.
  const bool most = 2 * disturbing.size() >= pushes.size();
  size_t tried = 0;
  for (const MatchedPush* q : disturbing) {
    const MatchedPush& p = *q;
    TypeProblem& tp = problems[p.problem];
    const int c = tp.match[p.row];
    std::optional<Polyline> path;
    const bool hopeless = most && tried >= kRerouteSample && 10 * counts.rerouted < tried;
    if (may_reroute && !hopeless) {
      ++tried;
      const std::string& type = s.objects[p.object].type;
      auto& space = around[type];
      LocalReroute local;
      if (!space && cache.local_reroutes < kLocalReroutes) {
        ++cache.local_reroutes;
        local = reroute_locally(ctx, p, resting, moved, resting_count);
      }
      if (local.decided) {
        path = local.path;
      } else {
        if (!space)
          space = std::make_unique<Around>(
              ctx.cspace().with_extra_obstacles(resting_discs(ctx, moved, type)));
        path = reroute(ctx, p, resting, *space);
      }
    }
    if (!path) {
      tp.graph.ban(c, p.row);
      continue;
    }
    const bool detour = push_kind(*path) == StepKind::Detour;
    const int handle = detour ? tp.detours.add(*path, ctx.scene().objects[tp.objs[c]].at,
                                               ctx.scene().destinations[tp.dests[p.row]].at)
                              : -1;
    tp.graph.open({c, p.row, ctx.cost_of(*path), handle});
    ++ctx.counters().reroutes, ++counts.rerouted;
  }
  return counts;
}

}  // namespace

Repaired repair(Context& ctx, std::vector<TypeProblem>& problems) {
  Repaired out;
  AroundCache cache;
  size_t before = 0;
  for (; out.rounds <= ctx.options().repair_rounds; ++out.rounds) {
    ctx.progress().tick("round " + std::to_string(out.rounds + 1));
    const RoundCounts n = repair_round(ctx, problems, static_cast<int>(out.rounds), cache);
    if (n.disturbing == 0) break;
    for (auto& tp : problems) assign_type(ctx, tp, nullptr);
    // Hopeless: most pushes pass objects that never move (a dense array whose placed atoms close
    // every way in), and reroutes kept under a tenth of them or the round before freed under a
    // tenth. More rounds would only drop the same pushes later; the fallback plans such scenes.
    const bool most = 2 * n.disturbing >= n.pushes;
    if (most &&
        (10 * n.rerouted < n.disturbing || (out.rounds > 0 && 10 * n.disturbing >= 9 * before))) {
      ++out.rounds;
      break;
    }
    before = n.disturbing;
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
