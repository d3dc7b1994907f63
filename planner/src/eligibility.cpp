#include "eligibility.hpp"

#include "resting_index.hpp"

#include <cmath>
#include <map>

namespace nanoplan::pipeline {

namespace {

// With a placement tolerance, a destination still empty takes the nearest free object of its
// type closer than the tolerance (the exact test decides; distances in doubles only choose).
void place_objects_within_tolerance(const Scene& s, Eligibility& out) {
  std::vector<char> taken(s.objects.size(), 0);
  for (int o : out.placed)
    if (o >= 0) taken[o] = 1;
  PointIndex objects;
  for (size_t i = 0; i < s.objects.size(); ++i) objects.add(s.objects[i].at, static_cast<int>(i));
  objects.finish();
  const double tol = s.placement_tolerance;
  for (size_t d = 0; d < s.destinations.size(); ++d) {
    if (out.placed[d] >= 0) continue;
    const Destination& dest = s.destinations[d];
    int best = -1;
    double best_d = INFINITY;
    objects.near(Box{dest.at, dest.at}, tol, [&](int i) {
      const Object& o = s.objects[i];
      if (taken[i] || out.stuck[i] || o.type != dest.type) return;
      if (!geometry::closer_than(o.at, {dest.at}, tol)) return;
      const double g = std::hypot(o.at.x - dest.at.x, o.at.y - dest.at.y);
      if (g < best_d || (g == best_d && i < best)) best_d = g, best = i;
    });
    if (best >= 0) out.placed[d] = best, taken[best] = 1;
  }
}

// An object exactly on a destination of its type fills it where it is: pushing it there would be
// a zero-length step, and pushing another there would leave two. The lowest index wins a tie.
void place_objects_already_there(const Scene& s, Eligibility& out) {
  out.placed.assign(s.destinations.size(), -1);
  std::map<std::pair<double, double>, int> destination_at;
  for (size_t d = 0; d < s.destinations.size(); ++d)
    destination_at[{s.destinations[d].at.x, s.destinations[d].at.y}] = static_cast<int>(d);
  for (size_t i = 0; i < s.objects.size(); ++i) {
    auto it = destination_at.find({s.objects[i].at.x, s.objects[i].at.y});
    if (it == destination_at.end() || out.stuck[i]) continue;
    const int d = it->second;
    if (out.placed[d] < 0 && s.destinations[d].type == s.objects[i].type)
      out.placed[d] = static_cast<int>(i);
  }
  if (s.placement_tolerance > 0) place_objects_within_tolerance(s, out);
}

}  // namespace

Eligibility find_eligibility(const Context& ctx) {
  const Scene& s = ctx.scene();
  Eligibility out;
  out.stuck.assign(s.objects.size(), 0);
  for (size_t i = 0; i < s.objects.size(); ++i)
    out.stuck[i] = !ctx.cspace().point_is_free(s.objects[i].at);
  out.ruled_out.assign(s.destinations.size(), std::nullopt);
  for (size_t d = 0; d < s.destinations.size(); ++d)
    if (!ctx.cspace().point_is_free(s.destinations[d].at)) out.ruled_out[d] = Reason::Forbidden;
  place_objects_already_there(s, out);
  PointIndex kept;
  for (size_t d = 0; d < s.destinations.size(); ++d)
    kept.add(s.destinations[d].at, static_cast<int>(d));
  kept.finish();
  const double max_i = max_interference_distance(s);
  for (size_t d = 0; d < s.destinations.size(); ++d) {
    if (out.ruled_out[d]) continue;
    const Destination& dest = s.destinations[d];
    kept.near(Box{dest.at, dest.at}, max_i, [&](int e) {
      if (static_cast<size_t>(e) >= d || out.ruled_out[e] || out.ruled_out[d]) return;
      const Destination& other = s.destinations[e];
      const double limit = std::max(ctx.interference(dest.type, other.type),
                                    ctx.interference(other.type, dest.type));
      if (geometry::closer_than(other.at, {dest.at}, limit)) out.ruled_out[d] = Reason::Crowded;
    });
  }
  return out;
}

void keep_valid_pushes(const Context& ctx, const std::vector<Push>& candidates,
                       Eligibility& eligibility) {
  const Scene& s = ctx.scene();
  std::vector<char> object_used(s.objects.size(), 0), destination_used(s.destinations.size(), 0);
  for (int o : eligibility.placed)
    if (o >= 0) object_used[o] = 1;
  for (const Push& p : candidates) {
    const bool indices = p.object >= 0 && static_cast<size_t>(p.object) < s.objects.size() &&
                         p.destination >= 0 &&
                         static_cast<size_t>(p.destination) < s.destinations.size();
    if (!indices || p.path.size() < 2 || object_used[p.object] || destination_used[p.destination])
      continue;
    const Object& o = s.objects[p.object];
    const Destination& d = s.destinations[p.destination];
    if (eligibility.stuck[p.object] || eligibility.ruled_out[p.destination] ||
        eligibility.placed[p.destination] >= 0 || o.type != d.type)
      continue;
    if (!(p.path.front() == o.at) || !(p.path.back() == d.at) || !ctx.cspace().path_is_safe(p.path))
      continue;
    object_used[p.object] = destination_used[p.destination] = 1;
    eligibility.kept.push_back(p);
  }
}

}  // namespace nanoplan::pipeline
