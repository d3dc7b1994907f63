// Stage 7 and the sequencing stage as a whole: build the precedence graph, resolve its cycles,
// then the paper's topological order that picks the ready push nearest the tip, improved by
// local search that keeps every arc (sequencing/improve.hpp).
#include "sequence.hpp"

#include "cycles.hpp"
#include "precedence.hpp"

#include <nanoplan/sequencing/improve.hpp>

#include <algorithm>
#include <future>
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

// The ordered pushes as a travel problem: node k is push order[k], with the arcs among them.
// Its sites are the pushes' ends, or with `tip_sites` where the tip lands and lifts.
sequencing::TravelProblem travel_problem(const Scene& s, const std::vector<Push>& pushes,
                                         const std::vector<int>& order,
                                         const sequencing::PrecedenceGraph& pg, bool tip_sites) {
  auto site = [](const Point& p) { return matching::Site{p.x, p.y}; };
  sequencing::TravelProblem tp;
  std::vector<int> local(pushes.size(), -1);
  for (size_t k = 0; k < order.size(); ++k) {
    const Push& p = pushes[order[k]];
    local[order[k]] = static_cast<int>(k);
    auto [land, lift] = std::make_pair(p.path.front(), p.path.back());
    if (tip_sites)
      std::tie(land, lift) =
          tip_landing_and_lift(p.path, type_radius(s, s.objects[p.object].type) + s.tip.tip_radius);
    tp.starts.push_back(site(land));
    tp.ends.push_back(site(lift));
  }
  if (s.robot_start) tp.robot_start = site(*s.robot_start);
  tp.precedence.nodes = static_cast<int>(order.size());
  for (auto [a, b] : pg.arcs)
    if (local[a] >= 0 && local[b] >= 0) tp.precedence.arcs.push_back({local[a], local[b]});
  return tp;
}

// Improves `order` (a topological order of the pushes it holds) when the options ask, and
// bounds the travel of any order of those pushes. With a time model the improver minimises the
// tip's lifted travel between landing and lift points: push time and landings do not depend on
// the order, so that is the execution time. The bound stays on the pushes' ends (cost.travel).
std::vector<int> improved(Context& ctx, const std::vector<Push>& pushes, std::vector<int> order,
                          const sequencing::PrecedenceGraph& pg, SequenceResult& res) {
  const auto t = Clock::now();
  const PlannerOptions& o = ctx.options();
  const Scene& s = ctx.scene();
  const sequencing::TravelProblem tp = travel_problem(s, pushes, order, pg, false);
  // The bound does not depend on the order: a second core finds it while this one improves the
  // order (10,000 pushes: 1.5 s and 0.45 s); both only read `tp`. A few pushes are not worth a
  // thread.
  constexpr size_t kThreadFrom = 256;
  auto bound = std::async(pushes.size() >= kThreadFrom ? std::launch::async : std::launch::deferred,
                          [&tp] { return sequencing::travel_lower_bound(tp); });
  if (o.order == OrderKind::Improved && o.order_work > 0) {
    const sequencing::TravelProblem timed =
        s.tip.timed() ? travel_problem(s, pushes, order, pg, true) : sequencing::TravelProblem{};
    if (ctx.progress().wanted()) ctx.progress().tick("improving the order");
    sequencing::ImproveOptions io;
    io.work_per_push = o.order_work;
    io.seed = o.seed;
    std::vector<int> identity(order.size());
    for (size_t k = 0; k < order.size(); ++k) identity[k] = static_cast<int>(k);
    std::vector<int> better;
    for (int k : sequencing::improve_order(s.tip.timed() ? timed : tp, identity, io).order)
      better.push_back(order[k]);
    order.swap(better);
  }
  res.order_ms = ms_since(t);
  res.travel_bound = bound.get();
  return order;
}

}  // namespace

SequenceResult sequence_pushes(Context& ctx, std::vector<Push> pushes, OrderToImprove& later) {
  const Scene& s = ctx.scene();
  const PrecedenceBuilder builder(ctx);
  SequenceResult res;
  PushGraph g = builder.build(pushes);
  for (const auto& comp : sequencing::cyclic_components(g.pg))
    res.initial_fvs += static_cast<int>(sequencing::feedback_vertex_set(g.pg, comp).size());
  if (ctx.options().resolve_cycles) resolve_cycles(ctx, builder, pushes, g, res);

  std::vector<int> every(pushes.size());
  for (size_t i = 0; i < every.size(); ++i) every[i] = static_cast<int>(i);
  const auto ordered = sequencing::order_nearest_next(travel_problem(s, pushes, every, g.pg, false),
                                                      ranks(s, pushes));
  res.arcs = g.pg.arcs.size();
  res.ok = ordered.ok;
  std::vector<char> placed(pushes.size(), 0);
  for (int i : ordered.order) placed[i] = 1, res.pushes.push_back(pushes[i]);
  for (size_t i = 0; i < pushes.size(); ++i)
    if (!placed[i]) res.unplaced.push_back(pushes[i]);
  for (int i : ordered.cycle) res.cycle_objects.push_back(pushes[i].object);
  later = OrderToImprove{std::move(pushes), ordered.order, std::move(g.pg)};
  return res;
}

void improve_order_of(Context& ctx, const OrderToImprove& later, SequenceResult& res) {
  res.pushes.clear();
  for (int i : improved(ctx, later.pushes, later.order, later.pg, res))
    res.pushes.push_back(later.pushes[i]);
}

}  // namespace nanoplan::pipeline
