#include "cycles.hpp"

#include "reroute.hpp"

#include <algorithm>
#include <cstdint>
#include <cstring>
#include <limits>
#include <map>
#include <optional>
#include <set>
#include <tuple>

namespace nanoplan::pipeline {
namespace {

// The scene's bounding box: where buffer spots may go when there is no workspace.
Box scene_box(const Scene& s) {
  Box b = empty_box();
  for (const auto& o : s.objects) grow(b, o.at);
  for (const auto& d : s.destinations) grow(b, d.at);
  for (const auto& o : s.obstacles)
    for (const auto& q : o.polygon) grow(b, q);
  return b;
}

class CycleResolver {
 public:
  CycleResolver(Context& ctx, const PrecedenceBuilder& builder, std::vector<Push>& pushes,
                PushGraph& g, SequenceResult& res)
      : ctx_(ctx),
        builder_(builder),
        pushes_(pushes),
        g_(g),
        res_(res),
        // Each trial rebuilds the precedence graph, so the number of trials bounds the time;
        // cycles that survive it are reported, never hidden. An incremental rebuild (one or two
        // pushes changed) counts one unit, a full one twenty.
        budget_(20 * std::max(200, 200000 / std::max<int>(1, static_cast<int>(pushes.size())))) {}

  void run() {
    next_comps_ = sequencing::cyclic_components(g_.pg);
    first_cyclic_ = nodes_on(next_comps_);
    while (builds_ < budget_) {  // each pass keeps one change or ends
      comps_.swap(next_comps_);
      if (comps_.empty()) return;
      cyclic_ = nodes_on(comps_);
      if (hopeless()) {
        say_stopped();
        return;
      }
      if (ctx_.progress().wanted())
        ctx_.progress().tick(std::to_string(cyclic_) + " pushes on cycles, " +
                             std::to_string(res_.exchanges + res_.reroutes + res_.buffer_moves) +
                             " changes kept");
      progress_ = false;
      try_exchanges();
      if (!progress_) try_reroutes();
      if (!progress_) try_buffer_moves();
      if (!progress_) {
        if (hopeless()) say_stopped();  // the pass ended at the stop
        return;
      }
    }
  }

 private:
  // The budget spent, or the pace too slow (hopeless): a pass that keeps nothing may otherwise
  // try every change it has (the corridor of 2,000's length plan: one pass of 3,760 trials,
  // 1.9 s, after the quarter).
  bool out_of_budget() const { return builds_ >= budget_ || hopeless(); }

  void say_stopped() const {
    ctx_.progress().note("sequencing: cycle resolution stopped, " + std::to_string(cyclic_) +
                         " of " + std::to_string(first_cyclic_) + " pushes still on cycles after " +
                         std::to_string(builds_) + " of its " + std::to_string(budget_) + " units");
  }

  // From a sixteenth of the budget on, the pushes taken off cycles fewer than half of what an
  // even pace through the whole budget would have taken off by then (from the quarter, an
  // eighth of them): at that pace the rest of the budget leaves most of them on cycles, and the
  // squared fallback plans such scenes. Lattice 5,000: 1,606 pushes on cycles, 1,556 after 402
  // units of 4,000 and 1,510 after 762; the corridor of 5,000: 4,952, of which 30 came off in
  // 3.3 s, a quarter. The scenes that resolve start far faster: lattice 1,000, 229 of 253 in
  // 211 of its 12,000 units; lattice 2,000, 466 of 605 in 936 of its 6,000.
  bool hopeless() const {
    if (16 * builds_ < budget_) return false;
    const std::int64_t taken_off = first_cyclic_ - cyclic_;
    const std::int64_t spent = std::min(builds_, budget_ / 4);
    return 2 * taken_off * budget_ < spent * first_cyclic_;
  }

  static int nodes_on(const std::vector<std::vector<int>>& comps) {
    int n = 0;
    for (const auto& c : comps) n += static_cast<int>(c.size());
    return n;
  }

  // Keeps a trial's graph when it has fewer pushes on cycles and disturbs no never-moved object.
  // A kept trial's components are the next pass's (the pass itself still walks its own, comps_).
  bool improves(PushGraph& tg) {
    if (!tg.conflicts.empty()) return false;
    auto comps = sequencing::cyclic_components(tg.pg);
    if (nodes_on(comps) >= cyclic_) return false;
    next_comps_ = std::move(comps);
    g_ = std::move(tg);
    return progress_ = true;
  }

  // Judges a whole new push list (its graph built afresh, twenty units of the budget).
  bool accept(std::vector<Push>& trial, int& counter) {
    PushGraph tg = builder_.build(trial);
    builds_ += 20;
    if (!improves(tg)) return false;
    pushes_.swap(trial);
    ++counter;
    return true;
  }

  // Judges new pushes at `changed` (same objects), tried in place: the graph is rebuilt around
  // them (one unit) and the old pushes put back unless it improves. Copying every push for each
  // trial was a third of the resolver's time at 1,666 pushes.
  bool accept_changed(const std::vector<int>& changed, std::vector<Push> replacement,
                      int& counter) {
    for (size_t k = 0; k < changed.size(); ++k) std::swap(pushes_[changed[k]], replacement[k]);
    PushGraph tg = builder_.rebuild(g_, pushes_, changed);
    builds_ += 1;
    if (improves(tg)) return ++counter, true;
    for (size_t k = 0; k < changed.size(); ++k) std::swap(pushes_[changed[k]], replacement[k]);
    return false;
  }

  // Swaps the destinations of pushes i and j, when both go somewhere with objects of one type.
  void try_exchange(int i, int j) {
    const Scene& s = ctx_.scene();
    const Push &a = pushes_[i], &b = pushes_[j];
    if (a.destination < 0 || b.destination < 0 || a.object == b.object) return;
    if (s.objects[a.object].type != s.objects[b.object].type) return;
    // The graph only changes when a trial is kept, and then the pair's destinations differ.
    if (!tried_.insert({std::min(i, j), std::max(i, j), a.destination, b.destination}).second)
      return;  // this very swap was judged already
    auto pa = ctx_.find_path(a.path.front(), b.path.back());
    auto pb = ctx_.find_path(b.path.front(), a.path.back());
    if (!pa || !pb) return;
    accept_changed({i, j}, {Push{a.object, b.destination, *pa}, Push{b.object, a.destination, *pb}},
                   res_.exchanges);
  }

  // The push length an exchange adds, in straight segments (its detours are found only when it
  // is tried). The tip's travel is not weighed: an exchange keeps the same push starts and
  // ends, only paired differently, so the travel bound of every order stays as it was.
  double exchange_cost(int i, int j) const {
    const Polyline &a = pushes_[i].path, &b = pushes_[j].path;
    return distance(a.front(), b.back()) + distance(b.front(), a.back()) -
           distance(a.front(), a.back()) - distance(b.front(), b.back());
  }

  // Tries `pairs` cheapest first, while the budget and `limit` last.
  void try_exchanges_of(std::vector<std::pair<int, int>> pairs, bool limit) {
    std::vector<std::pair<double, std::pair<int, int>>> by_cost;
    for (auto [i, j] : pairs) by_cost.push_back({exchange_cost(i, j), {i, j}});
    std::sort(by_cost.begin(), by_cost.end());
    for (const auto& [cost, pair] : by_cost) {
      if (progress_ || out_of_budget() || (limit && trials_ >= 4000)) break;
      trials_ += limit;
      try_exchange(pair.first, pair.second);
    }
  }

  // Pairs with arcs both ways (two-cycles) first, then the other pairs of each component.
  void try_exchanges() {
    try_exchanges_of(sequencing::two_cycles(g_.pg), false);
    for (const auto& comp : comps_) {
      if (progress_ || trials_ >= 4000) break;
      std::vector<std::pair<int, int>> pairs;  // at most the trials left, in index order
      for (size_t x = 0; x < comp.size() && trials_ + pairs.size() < 4000; ++x)
        for (size_t y = x + 1; y < comp.size() && trials_ + pairs.size() < 4000; ++y)
          pairs.push_back({comp[x], comp[y]});
      try_exchanges_of(std::move(pairs), true);
    }
  }

  // The resting places push f passes too closely, except those touching its start or end (no
  // path avoids those).
  std::vector<std::pair<Point, double>> avoidable_rests(int f) const {
    const Push& p = pushes_[f];
    std::vector<std::pair<Point, double>> avoid;
    // Only places near the path's box can be disturbed by it.
    for (const Rest& r :
         builder_.rests_near(g_, pushes_, bounding_box(p.path), builder_.max_interference())) {
      if (r.object == p.object) continue;
      const double lim = builder_.interference(p.object, r.object);
      if (geometry::closer_than(r.at, {p.path.front()}, 1.25 * lim) ||
          geometry::closer_than(r.at, {p.path.back()}, 1.25 * lim))
        continue;
      if (geometry::disturbs(r.at, p.path, lim)) avoid.push_back({r.at, lim});
    }
    return avoid;
  }

  // find_path_avoiding, each search once: a pass after a change elsewhere asks again for most
  // of the last pass's (lattice 2,000: 158 of its first 200 searches, 117 ms of the resolver's
  // 216). The budget still counts every call, so the resolver takes the course it took.
  std::optional<Polyline> path_avoiding(const Point& from, const Point& to,
                                        const std::vector<std::pair<Point, double>>& avoid) {
    std::vector<std::uint64_t> key;  // the inputs' bits: -0 and 0 are told apart as the path is
    key.reserve(4 + 3 * avoid.size());
    const auto add = [&key](double v) {
      std::uint64_t bits;
      std::memcpy(&bits, &v, sizeof bits);
      key.push_back(bits);
    };
    add(from.x), add(from.y), add(to.x), add(to.y);
    for (const auto& [at, radius] : avoid) add(at.x), add(at.y), add(radius);
    auto it = paths_avoiding_.find(key);
    if (it == paths_avoiding_.end())
      it = paths_avoiding_.emplace(std::move(key), find_path_avoiding(ctx_, from, to, avoid)).first;
    return it->second;
  }

  // Sends a push on a cycle around the resting places it passes too closely, which become discs
  // of radius `interference` for this path only.
  void try_reroutes() {
    for (const auto& comp : comps_) {
      if (progress_) break;
      for (int f : comp) {
        if (out_of_budget()) break;
        const auto avoid = avoidable_rests(f);
        if (avoid.empty()) continue;
        builds_ += 20;  // a C-space with the avoided discs and a search: as dear as a full build
        auto around = path_avoiding(pushes_[f].path.front(), pushes_[f].path.back(), avoid);
        if (!around) continue;
        if (accept_changed({f}, {Push{pushes_[f].object, pushes_[f].destination, *around}},
                           res_.reroutes))
          break;
      }
    }
  }

  // Candidate buffer spots for push f, best first: free spots on rings around its start, reached
  // straight from it, ranked by how many resting places and paths lie near (a cheap double
  // estimate; the exact precedence graph of each trial decides), then by what the spot costs:
  // the push length it adds (straight estimate) and the tip travel it causes. The spot becomes
  // one more push end and one more push start, so the tip must arrive there from some other
  // push's end and leave for some other push's start: the nearest of each is the estimate.
  std::vector<std::pair<Polyline, Polyline>> buffer_candidates(int f, size_t limit) const {
    const Scene& s = ctx_.scene();
    const Push& p = pushes_[f];
    const Point start = p.path.front(), end = p.path.back();
    const std::vector<Rest> rs = builder_.rests(pushes_);
    const Box bounds = s.workspace ? *s.workspace : scene_box(s);
    const double max_i = builder_.max_interference(), near = 2 * max_i;
    struct Candidate {
      double score, cost;
      int order;
      Point b;
    };
    // Every distance below is compared only after a test that cannot drop a point it keeps: a
    // distance is at least its larger coordinate difference, and a point near a segment or a
    // path lies within its box widened by the margin (5,000 pushes in cups: 0.5 s a call
    // without these tests).
    std::vector<Box> path_box(pushes_.size());
    for (size_t j = 0; j < pushes_.size(); ++j) path_box[j] = bounding_box(pushes_[j].path);
    std::vector<Candidate> cands;
    for (int ring = 0; ring < 40; ++ring) {
      const double radius = max_i * (1.25 + 0.75 * ring);
      for (int a = 0; a < 24; ++a) {
        const double ang = 2 * kPi * (a + 0.5 * (ring % 2)) / 24;
        const Point b{start.x + radius * std::cos(ang), start.y + radius * std::sin(ang)};
        if (b.x < bounds.min.x || b.x > bounds.max.x || b.y < bounds.min.y || b.y > bounds.max.y)
          continue;
        if (!ctx_.cspace().point_is_free(b)) continue;
        double score = 0;
        bool hopeless = false;
        const Box way = bounding_box(Polyline{start, b});
        for (const Rest& r : rs) {
          if (r.object == p.object) continue;
          if (std::fabs(r.at.x - b.x) < near && std::fabs(r.at.y - b.y) < near &&
              distance(r.at, b) < near)
            score += r.after < 0 && r.before < 0 ? 100 : 1;
          if (r.after < 0 && near_box(way, r.at, max_i) &&
              distance_to_segment(r.at, start, b) < max_i) {
            if (r.before < 0) hopeless = true;  // would disturb a never-moved object
            score += 3;                         // would have to wait for that object
          }
        }
        if (hopeless) continue;
        double from_end = std::numeric_limits<double>::infinity(), to_start = from_end;
        auto nearer = [&](const Point& q, double& best) {
          if (std::fabs(q.x - b.x) <= best && std::fabs(q.y - b.y) <= best)
            best = std::min(best, distance(q, b));
        };
        for (size_t j = 0; j < pushes_.size(); ++j) {
          if (static_cast<int>(j) == f) continue;
          if (near_box(path_box[j], b, near) && distance_to_polyline(b, pushes_[j].path) < near)
            score += 1;
          nearer(pushes_[j].path.back(), from_end);
          nearer(pushes_[j].path.front(), to_start);
        }
        const double added_push = radius + distance(b, end) - distance(start, end);
        const double travel = pushes_.size() > 1 ? from_end + to_start : 2 * radius;
        cands.push_back({score, added_push + travel, static_cast<int>(cands.size()), b});
      }
    }
    std::sort(cands.begin(), cands.end(), [](const Candidate& x, const Candidate& y) {
      return std::tie(x.score, x.cost, x.order) < std::tie(y.score, y.cost, y.order);
    });
    std::vector<std::pair<Polyline, Polyline>> out;
    for (const Candidate& c : cands) {
      if (out.size() >= limit) break;
      if (!ctx_.cspace().segment_is_safe(start, c.b)) continue;
      auto back = ctx_.find_path(c.b, end);
      if (back) out.push_back({Polyline{start, c.b}, *back});
    }
    return out;
  }

  // A buffer move for a push of a minimum feedback vertex set, or when none of those has a
  // workable spot, for one of the component's other pushes.
  void try_buffer_moves() {
    for (const auto& comp : comps_) {
      std::vector<int> order = sequencing::feedback_vertex_set(g_.pg, comp);
      for (int v : comp)
        if (std::find(order.begin(), order.end(), v) == order.end()) order.push_back(v);
      for (int f : order) {
        if (out_of_budget()) break;
        for (auto& bp : buffer_candidates(f, 12)) {
          if (out_of_budget()) break;
          std::vector<Push> trial = pushes_;
          Push second{pushes_[f].object, pushes_[f].destination, bp.second};
          trial[f] = Push{pushes_[f].object, -1, bp.first};
          trial.insert(trial.begin() + f + 1, second);
          if (accept(trial, res_.buffer_moves)) break;
        }
        if (progress_) break;
      }
      if (progress_) break;
    }
  }

  Context& ctx_;
  const PrecedenceBuilder& builder_;
  std::vector<Push>& pushes_;
  PushGraph& g_;
  SequenceResult& res_;
  const int budget_;
  int builds_ = 0, trials_ = 0, cyclic_ = 0, first_cyclic_ = 0;
  bool progress_ = false;
  std::vector<std::vector<int>> comps_, next_comps_;
  // (push, push, destination, destination) swaps already judged.
  std::set<std::tuple<int, int, int, int>> tried_;
  // path_avoiding's answers by their inputs' bits.
  std::map<std::vector<std::uint64_t>, std::optional<Polyline>> paths_avoiding_;
};

}  // namespace

void resolve_cycles(Context& ctx, const PrecedenceBuilder& builder, std::vector<Push>& pushes,
                    PushGraph& g, SequenceResult& result) {
  CycleResolver(ctx, builder, pushes, g, result).run();
}

}  // namespace nanoplan::pipeline
