// Reroutes around the objects at rest: in the C-space with all of them as discs, or in one cut
// to a push's surroundings (see reroute.hpp).
#include "reroute.hpp"

#include <algorithm>
#include <cmath>

namespace nanoplan::pipeline {

std::vector<geometry::ObstacleShape> resting_discs(const Context& ctx,
                                                   const std::vector<char>& moved,
                                                   const std::string& type, const Box* window) {
  const Scene& s = ctx.scene();
  size_t farthest = s.objects.size();
  double reach = -1;
  for (size_t i = 0; i < s.objects.size(); ++i) {
    const double r = std::max(std::fabs(s.objects[i].at.x), std::fabs(s.objects[i].at.y));
    if (!moved[i] && r > reach) farthest = i, reach = r;
  }
  std::vector<geometry::ObstacleShape> discs;
  for (size_t i = 0; i < s.objects.size(); ++i) {
    const Point& at = s.objects[i].at;
    const bool inside = !window || i == farthest ||
                        (at.x >= window->min.x && at.x <= window->max.x && at.y >= window->min.y &&
                         at.y <= window->max.y);
    // At an interference distance of 0 nothing is disturbed: no disc (nor could a point
    // obstacle have clearance 0).
    const double limit = ctx.interference(type, s.objects[i].type);
    if (!moved[i] && inside && limit > 0) discs.push_back({{at}, limit});
  }
  return discs;
}

std::optional<Polyline> reroute(Context& ctx, const MatchedPush& p, const RestingObjects& resting,
                                const Around& around) {
  const Scene& s = ctx.scene();
  auto found =
      around.graph.shortest_paths(s.destinations[p.destination].at, {s.objects[p.object].at}, 1);
  if (!found[0] || resting.disturbed_by(p.object, found[0]->path)) return std::nullopt;
  return found[0]->path;
}

// A C-space holding only what lies near the way from `from` to `to`: the regions whose box
// meets a window and the discs whose region could. A path no longer than L between the two
// stays within L / 2 of their midpoint; the window reaches that far and a disc's largest extent
// (twice its radius) farther. So when the path found is no longer than the L its window was
// built for, it meets nothing left out, and (the local free space holding the whole one) it is
// as short as the search over everything would find; no path in the local space means none at
// all. Whatever was left out, `exact` checks the path against everything. Windows grow twice at
// most; one whose discs `discs_in` refuses (too many of them) is left to the caller.
LocalReroute search_in_window(const Context& ctx, const Point& from, const Point& to,
                              double max_radius, const DiscsInWindow& discs_in,
                              const std::function<bool(const Polyline&)>& exact) {
  const Point mid{(from.x + to.x) / 2, (from.y + to.y) / 2};
  // A disc's region reaches at most twice its radius from its centre (a triangle at the coarsest
  // arc bound), so the window reaches that much farther.
  const double slack = 4 * max_radius;
  double reach = 2 * std::hypot(to.x - from.x, to.y - from.y) + slack;
  for (int attempt = 0; attempt < 3; ++attempt) {
    const double half = (reach + slack) / 2 * (1 + 1e-9);
    const Box window{{mid.x - half, mid.y - half}, {mid.x + half, mid.y + half}};
    const auto discs = discs_in(window);
    if (!discs) return {};
    const Around local(ctx.cspace().restricted_to(window).with_extra_obstacles(*discs));
    auto found = local.graph.shortest_paths(to, {from}, 1);
    if (!found[0]) return {true, std::nullopt};
    if (found[0]->length <= reach && exact(found[0]->path)) return {true, found[0]->path};
    reach = 1.25 * found[0]->length;
  }
  return {};
}

LocalReroute reroute_locally(Context& ctx, const MatchedPush& p, const RestingObjects& resting,
                             const std::vector<char>& moved, size_t all_discs) {
  const Scene& s = ctx.scene();
  const auto discs_in = [&](const Box& window) -> std::optional<Discs> {
    auto discs = resting_discs(ctx, moved, s.objects[p.object].type, &window);
    if (2 * discs.size() > all_discs) return std::nullopt;  // the full C-space is built once
    return discs;
  };
  LocalReroute r = search_in_window(
      ctx, s.objects[p.object].at, s.destinations[p.destination].at, max_interference_distance(s),
      discs_in, [&](const Polyline& path) { return ctx.cspace().path_is_safe(path); });
  if (r.path && resting.disturbed_by(p.object, *r.path)) r.path.reset();
  return r;
}

std::optional<Polyline> find_path_avoiding(Context& ctx, const Point& from, const Point& to,
                                           const std::vector<std::pair<Point, double>>& avoid) {
  Discs discs;
  double max_radius = 0;
  size_t farthest = 0;  // kept in every window: the C-space's magnitude (its rounding) as with all
  const auto extent = [](const Point& p) { return std::max(std::fabs(p.x), std::fabs(p.y)); };
  for (const auto& [at, radius] : avoid) {
    if (!(radius > 0)) continue;  // a limit of 0 keeps nothing away
    if (!discs.empty() && extent(at) > extent(discs[farthest].polygon[0])) farthest = discs.size();
    discs.push_back({{at}, radius}), max_radius = std::max(max_radius, radius);
  }
  const geometry::CSpace around = ctx.cspace().with_extra_obstacles(discs);
  if (around.segment_is_safe(from, to)) return Polyline{from, to};
  const auto discs_in = [&](const Box& w) -> std::optional<Discs> {
    Discs in;
    for (size_t k = 0; k < discs.size(); ++k) {
      const Point& at = discs[k].polygon[0];
      if (k == farthest ||
          (at.x >= w.min.x && at.x <= w.max.x && at.y >= w.min.y && at.y <= w.max.y))
        in.push_back(discs[k]);
    }
    return in;
  };
  const LocalReroute local =
      search_in_window(ctx, from, to, max_radius, discs_in,
                       [&](const Polyline& path) { return around.path_is_safe(path); });
  if (local.decided) return local.path;
  auto found = geometry::VisibilityGraph(around).shortest_paths(to, {from}, 1);
  if (!found[0]) return std::nullopt;
  return found[0]->path;
}

}  // namespace nanoplan::pipeline
