// Stage 7 and the sequencing stage as a whole: build the precedence graph, resolve its cycles,
// then the paper's topological order that picks the ready push nearest the tip.
#include "sequence.hpp"

#include "cycles.hpp"
#include "precedence.hpp"

#include <algorithm>
#include <tuple>

namespace nanoplan::pipeline {
namespace {

// Tie-break ranks by destination id, then object id (buffer moves last), so that the order does
// not depend on the scene's orientation.
std::vector<int> ranks(const Scene& s, const std::vector<Push>& pushes) {
  std::vector<int> idx(pushes.size()), rank(pushes.size());
  for (size_t i = 0; i < idx.size(); ++i) idx[i] = static_cast<int>(i);
  auto key = [&](int i) {
    const auto& p = pushes[i];
    return std::make_tuple(
        p.destination < 0 ? std::string("\x7f") : s.destinations[p.destination].id,
        s.objects[p.object].id, i);
  };
  std::sort(idx.begin(), idx.end(), [&](int a, int b) { return key(a) < key(b); });
  for (size_t k = 0; k < idx.size(); ++k) rank[idx[k]] = static_cast<int>(k);
  return rank;
}

}  // namespace

SequenceResult sequence_pushes(Context& ctx, std::vector<Push> pushes) {
  const Scene& s = ctx.scene();
  const PrecedenceBuilder builder(ctx);
  SequenceResult res;
  PushGraph g = builder.build(pushes);
  for (const auto& comp : sequencing::cyclic_components(g.pg))
    res.initial_fvs += static_cast<int>(sequencing::feedback_vertex_set(g.pg, comp).size());
  if (ctx.options().resolve_cycles) resolve_cycles(ctx, builder, pushes, g, res);

  auto travel = [&](int from, int to) {
    const Point& a = from < 0 ? *s.robot_start : pushes[from].path.back();
    return distance(a, pushes[to].path.front());
  };
  const auto ordered =
      sequencing::order_nearest_next(g.pg, travel, ranks(s, pushes), s.robot_start.has_value());
  res.arcs = g.pg.arcs.size();
  res.ok = ordered.ok;
  std::vector<char> placed(pushes.size(), 0);
  for (int i : ordered.order) placed[i] = 1, res.pushes.push_back(pushes[i]);
  for (size_t i = 0; i < pushes.size(); ++i)
    if (!placed[i]) res.unplaced.push_back(pushes[i]);
  for (int i : ordered.cycle) res.cycle_objects.push_back(pushes[i].object);
  return res;
}

}  // namespace nanoplan::pipeline
