#include "eligibility.hpp"

#include "resting_index.hpp"

namespace nanoplan::pipeline {

Eligibility find_eligibility(const Context& ctx) {
  const Scene& s = ctx.scene();
  Eligibility out;
  out.stuck.assign(s.objects.size(), 0);
  for (size_t i = 0; i < s.objects.size(); ++i)
    out.stuck[i] = !ctx.cspace().point_is_free(s.objects[i].at);
  out.ruled_out.assign(s.destinations.size(), std::nullopt);
  for (size_t d = 0; d < s.destinations.size(); ++d)
    if (!ctx.cspace().point_is_free(s.destinations[d].at)) out.ruled_out[d] = Reason::Forbidden;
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

}  // namespace nanoplan::pipeline
