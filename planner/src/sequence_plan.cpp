// Sequencing with cycle resolution. Arcs come from where objects rest: an object rests at its
// start until its first push, between pushes at a buffer spot, and at its destination after its
// last push; a push that passes a resting place too closely (rule 3) must run while the object
// is elsewhere. Cycles are broken by exchanging destinations, then by buffer moves chosen from a
// minimum feedback vertex set.
#include "sequence_plan.hpp"

#include <nanoplan/sequencing/precedence.hpp>

#include <algorithm>
#include <cmath>
#include <map>
#include <set>
#include <string>
#include <tuple>

namespace nanoplan::detail {
namespace {

using geometry::Polyline;

double dist(const Point& a, const Point& b) {
  return std::hypot(a.x - b.x, a.y - b.y);
}

// Where an object rests, and between which of its pushes (-1: the start / forever).
struct Rest {
  Point at;
  int object;
  int after, before;
};

struct Graph {
  sequencing::PrecedenceGraph pg;
  std::vector<int> conflicts;  // pushes that disturb a never-moved object
};

class Builder {
 public:
  explicit Builder(const SequenceContext& ctx)
      : ctx_(ctx), s_(*ctx.scene), max_i_(max_interference_distance(s_)) {}

  double interference(int pushed, int resting) const {
    return interference_distance(s_, s_.objects[pushed].type, s_.objects[resting].type);
  }
  double max_interference() const { return max_i_; }

  std::vector<Rest> rests(const std::vector<PlannedPush>& pushes) const {
    std::vector<std::vector<int>> seq(s_.objects.size());
    for (size_t i = 0; i < pushes.size(); ++i) seq[pushes[i].object].push_back(static_cast<int>(i));
    std::vector<Rest> out;
    for (size_t k = 0; k < s_.objects.size(); ++k) {
      const auto& q = seq[k];
      int obj = static_cast<int>(k);
      out.push_back(Rest{s_.objects[k].at, obj, -1, q.empty() ? -1 : q.front()});
      for (size_t a = 0; a < q.size(); ++a)
        out.push_back(Rest{pushes[q[a]].path.back(), obj, q[a], a + 1 < q.size() ? q[a + 1] : -1});
    }
    return out;
  }

  // The arc (or conflict) that push i passing rest r too closely implies, if any.
  void relate(const std::vector<PlannedPush>& pushes, int i, const Rest& r, Graph& g,
              std::vector<char>& conflict) const {
    const PlannedPush& p = pushes[i];
    if (r.object == p.object || !geometry::disturbs(r.at, p.path, interference(p.object, r.object)))
      return;
    if (r.after < 0 && r.before < 0)
      conflict[i] = 1;  // never moves
    else if (r.after < 0)
      g.pg.arcs.push_back({r.before, i});  // wait until it leaves
    else if (r.before < 0)
      g.pg.arcs.push_back({i, r.after});  // before it arrives
    else
      g.pg.arcs.push_back({r.before, i});  // after it leaves its buffer spot
  }

  static bool near_box(const geometry::Box& b, const Point& q, double margin) {
    double m = margin * (1 + 1e-9) +
               1e-12 * (std::fabs(b.min.x) + std::fabs(b.max.x) + std::fabs(b.min.y) +
                        std::fabs(b.max.y)) +
               1e-300;
    return q.x >= b.min.x - m && q.x <= b.max.x + m && q.y >= b.min.y - m && q.y <= b.max.y + m;
  }

  Graph build(const std::vector<PlannedPush>& pushes) const {
    Graph g;
    g.pg.nodes = static_cast<int>(pushes.size());
    std::vector<Rest> rs = rests(pushes);
    std::vector<size_t> by_x(rs.size());
    for (size_t i = 0; i < rs.size(); ++i) by_x[i] = i;
    std::sort(by_x.begin(), by_x.end(),
              [&](size_t a, size_t b) { return rs[a].at.x < rs[b].at.x; });
    std::vector<char> conflict(pushes.size(), 0);
    for (size_t i = 0; i < pushes.size(); ++i) {
      geometry::Box b = bounding_box(pushes[i].path);
      double m = max_i_ * (1 + 1e-9) + 1e-12 * (std::fabs(b.min.x) + std::fabs(b.max.x)) + 1e-300;
      auto it = std::lower_bound(by_x.begin(), by_x.end(), b.min.x - m,
                                 [&](size_t r, double x) { return rs[r].at.x < x; });
      for (; it != by_x.end() && rs[*it].at.x <= b.max.x + m; ++it)
        if (near_box(b, rs[*it].at, max_i_))
          relate(pushes, static_cast<int>(i), rs[*it], g, conflict);
    }
    for (const Rest& r : rs)
      if (r.after >= 0 && r.before >= 0)
        g.pg.arcs.push_back({r.after, r.before});  // an object's own order
    for (size_t i = 0; i < pushes.size(); ++i)
      if (conflict[i]) g.conflicts.push_back(static_cast<int>(i));
    return g;
  }

  // The graph after pushes `changed` got new paths or destinations (same objects, same number
  // of pushes): only arcs touching them can differ, so only those are recomputed.
  Graph rebuild(const Graph& old, const std::vector<PlannedPush>& pushes,
                const std::vector<int>& changed) const {
    Graph g;
    g.pg.nodes = old.pg.nodes;
    std::vector<char> in_changed(pushes.size(), 0), object_changed(s_.objects.size(), 0);
    for (int c : changed) in_changed[c] = 1, object_changed[pushes[c].object] = 1;
    for (auto arc : old.pg.arcs)
      if (!in_changed[arc.first] && !in_changed[arc.second]) g.pg.arcs.push_back(arc);
    std::vector<char> conflict(pushes.size(), 0);
    for (int c : old.conflicts)
      if (!in_changed[c]) conflict[c] = 1;
    std::vector<Rest> rs = rests(pushes);
    for (int c : changed) {
      geometry::Box b = bounding_box(pushes[c].path);
      for (const Rest& r : rs)
        if (near_box(b, r.at, max_i_)) relate(pushes, c, r, g, conflict);
    }
    std::vector<geometry::Box> boxes(pushes.size());
    for (size_t i = 0; i < pushes.size(); ++i) boxes[i] = bounding_box(pushes[i].path);
    for (const Rest& r : rs) {
      if (!object_changed[r.object]) continue;
      if (r.after >= 0 && r.before >= 0) g.pg.arcs.push_back({r.after, r.before});
      for (size_t i = 0; i < pushes.size(); ++i)
        if (!in_changed[i] && near_box(boxes[i], r.at, max_i_))
          relate(pushes, static_cast<int>(i), r, g, conflict);
    }
    for (size_t i = 0; i < pushes.size(); ++i)
      if (conflict[i]) g.conflicts.push_back(static_cast<int>(i));
    return g;
  }

  static int cyclic_nodes(const Graph& g) {
    int n = 0;
    for (const auto& c : sequencing::cyclic_components(g.pg)) n += static_cast<int>(c.size());
    return n;
  }

  // Candidate buffer spots for push f, best first: free spots on rings around its start, reached
  // straight from it, ranked by how many resting places and paths lie near (a cheap double
  // estimate; the exact precedence graph of each trial decides).
  std::vector<std::pair<Polyline, Polyline>> buffer_candidates(
      const std::vector<PlannedPush>& pushes, int f, size_t limit) const {
    const PlannedPush& p = pushes[f];
    const Point s = p.path.front(), t = p.path.back();
    std::vector<Rest> rs = rests(pushes);
    geometry::Box bounds = scene_box();
    if (s_.workspace) bounds = geometry::Box{s_.workspace->min, s_.workspace->max};
    struct Candidate {
      double score;
      int order;
      Point b;
    };
    std::vector<Candidate> cands;
    const double near = 2 * max_i_;
    for (int ring = 0; ring < 40; ++ring) {
      double radius = max_i_ * (1.25 + 0.75 * ring);
      for (int a = 0; a < 24; ++a) {
        double ang = 2 * kPi * (a + 0.5 * (ring % 2)) / 24;
        Point b{s.x + radius * std::cos(ang), s.y + radius * std::sin(ang)};
        if (b.x < bounds.min.x || b.x > bounds.max.x || b.y < bounds.min.y || b.y > bounds.max.y)
          continue;
        if (!ctx_.cspace->point_is_free(b)) continue;
        double score = 0;
        bool hopeless = false;
        for (const Rest& r : rs) {
          if (r.object == p.object) continue;
          double d = dist(r.at, b);
          if (d < near) score += r.after < 0 && r.before < 0 ? 100 : 1;  // never-moved: avoid
          double ds = point_segment(r.at, s, b);
          if (ds < max_i_ && r.after < 0) {
            if (r.before < 0) hopeless = true;  // would disturb a never-moved object
            score += 3;                         // would have to wait for that object
          }
        }
        if (hopeless) continue;
        for (size_t j = 0; j < pushes.size(); ++j)
          if (static_cast<int>(j) != f && point_polyline(b, pushes[j].path) < near) score += 1;
        cands.push_back(
            {score + radius / (1e3 * max_i_ + 1e-300), static_cast<int>(cands.size()), b});
      }
    }
    std::sort(cands.begin(), cands.end(), [](const Candidate& x, const Candidate& y) {
      return x.score < y.score || (x.score == y.score && x.order < y.order);
    });
    std::vector<std::pair<Polyline, Polyline>> out;
    for (const Candidate& c : cands) {
      if (out.size() >= limit) break;
      if (!ctx_.cspace->segment_is_safe(s, c.b)) continue;
      auto back = ctx_.find_path(c.b, t);
      if (back) out.push_back({Polyline{s, c.b}, *back});
    }
    return out;
  }

  static double point_segment(const Point& o, const Point& a, const Point& b) {
    double dx = b.x - a.x, dy = b.y - a.y, l = dx * dx + dy * dy;
    double u = l > 0 ? std::clamp(((o.x - a.x) * dx + (o.y - a.y) * dy) / l, 0.0, 1.0) : 0.0;
    return std::hypot(o.x - a.x - u * dx, o.y - a.y - u * dy);
  }
  static double point_polyline(const Point& o, const Polyline& p) {
    if (p.size() == 1) return dist(o, p[0]);
    double best = INFINITY;
    for (size_t i = 1; i < p.size(); ++i) best = std::min(best, point_segment(o, p[i - 1], p[i]));
    return best;
  }

  geometry::Box scene_box() const {
    geometry::Box b{{INFINITY, INFINITY}, {-INFINITY, -INFINITY}};
    auto grow = [&](const Point& q) {
      b.min.x = std::min(b.min.x, q.x), b.min.y = std::min(b.min.y, q.y);
      b.max.x = std::max(b.max.x, q.x), b.max.y = std::max(b.max.y, q.y);
    };
    for (const auto& o : s_.objects) grow(o.at);
    for (const auto& d : s_.destinations) grow(d.at);
    for (const auto& o : s_.obstacles)
      for (const auto& q : o.polygon) grow(q);
    return b;
  }

 private:
  const SequenceContext& ctx_;
  const Scene& s_;
  double max_i_;
};

std::vector<int> ranks(const Scene& s, const std::vector<PlannedPush>& pushes) {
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

SequenceResult sequence_pushes(const SequenceContext& ctx, std::vector<PlannedPush> pushes) {
  const Scene& s = *ctx.scene;
  Builder builder(ctx);
  SequenceResult res;
  Graph g = builder.build(pushes);
  for (const auto& comp : sequencing::cyclic_components(g.pg))
    res.initial_fvs += static_cast<int>(sequencing::feedback_vertex_set(g.pg, comp).size());

  if (ctx.resolve_cycles) {
    int trials = 0;
    // (push, push, destination, destination) swaps already judged; the graph only changes
    // when a trial is kept, and then the pair's destinations differ.
    std::set<std::tuple<int, int, int, int>> tried;
    // A deterministic work budget: each trial rebuilds the precedence graph, so the number of
    // trials bounds the time; cycles that survive it are reported, never hidden.
    // An incremental rebuild (one or two pushes changed) counts one unit, a full one twenty.
    const int budget =
        20 * std::max(200, 200000 / std::max<int>(1, static_cast<int>(pushes.size())));
    int builds = 0;
    while (builds < budget) {  // each pass keeps one change or ends
      auto comps = sequencing::cyclic_components(g.pg);
      if (comps.empty()) break;
      int cyclic = 0;
      for (const auto& c : comps) cyclic += static_cast<int>(c.size());
      bool progress = false;
      // Keeps a trial when its graph has fewer pushes on cycles and disturbs no never-moved
      // object; counts toward the budget either way.
      auto accept = [&](std::vector<PlannedPush>& trial, int& counter,
                        const std::vector<int>& changed = {}) {
        Graph tg = changed.empty() ? builder.build(trial) : builder.rebuild(g, trial, changed);
        builds += changed.empty() ? 20 : 1;
        if (!tg.conflicts.empty() || Builder::cyclic_nodes(tg) >= cyclic) return false;
        pushes.swap(trial);
        g = std::move(tg);
        ++counter;
        return progress = true;
      };
      // 1. Exchange: objects of one type are interchangeable; swap two destinations on a cycle.
      // Pairs with arcs both ways (two-cycles) first, then the other pairs of the component.
      auto try_exchange = [&](int i, int j) {
        PlannedPush &a = pushes[i], &b = pushes[j];
        if (a.destination < 0 || b.destination < 0 || a.object == b.object) return;
        if (s.objects[a.object].type != s.objects[b.object].type) return;
        if (!tried
                 .insert(
                     {std::min(i, j), std::max(i, j), pushes[i].destination, pushes[j].destination})
                 .second)
          return;  // this very swap was judged already
        auto pa = ctx.find_path(a.path.front(), b.path.back());
        auto pb = ctx.find_path(b.path.front(), a.path.back());
        if (!pa || !pb) return;
        std::vector<PlannedPush> trial = pushes;
        trial[i].path = *pa, trial[i].destination = b.destination;
        trial[j].path = *pb, trial[j].destination = a.destination;
        accept(trial, res.exchanges, {i, j});
      };
      std::vector<std::pair<int, int>> arcs = g.pg.arcs;
      std::sort(arcs.begin(), arcs.end());
      for (auto [i, j] : arcs) {
        if (progress || builds >= budget) break;
        if (i < j && std::binary_search(arcs.begin(), arcs.end(), std::make_pair(j, i)))
          try_exchange(i, j);
      }
      for (const auto& comp : comps) {
        if (progress) break;
        for (size_t x = 0; x < comp.size() && !progress && trials < 4000 && builds < budget; ++x)
          for (size_t y = x + 1; y < comp.size() && !progress && trials < 4000 && builds < budget;
               ++y) {
            ++trials;
            try_exchange(comp[x], comp[y]);
          }
      }
      if (progress) continue;
      // 2. Reroute: send a push on a cycle around the resting places it passes too closely,
      // which become discs of radius `interference` for this path only.
      for (const auto& comp : comps) {
        if (progress || !ctx.find_path_avoiding) break;
        for (int f : comp) {
          if (builds >= budget) break;
          const PlannedPush& p = pushes[f];
          std::vector<std::pair<Point, double>> avoid;
          for (const Rest& r : builder.rests(pushes)) {
            if (r.object == p.object) continue;
            double lim = builder.interference(p.object, r.object);
            // Neighbours touching the start or the end cannot be avoided by any path.
            if (geometry::closer_than(r.at, {p.path.front()}, 1.25 * lim) ||
                geometry::closer_than(r.at, {p.path.back()}, 1.25 * lim))
              continue;
            if (geometry::disturbs(r.at, p.path, lim)) avoid.push_back({r.at, lim});
          }
          if (avoid.empty()) continue;
          builds += 20;  // a C-space with the avoided discs and a search: as dear as a full build
          auto around = ctx.find_path_avoiding(p.path.front(), p.path.back(), avoid);
          if (!around) continue;
          std::vector<PlannedPush> trial = pushes;
          trial[f].path = *around;
          if (accept(trial, res.reroutes, {f})) break;
        }
      }
      if (progress) continue;
      // 3. Buffer moves for a minimum feedback vertex set: the first candidate spot whose trial
      // graph has fewer pushes on cycles and disturbs no never-moved object.
      for (const auto& comp : comps) {
        // The minimum feedback vertex set first; when none of its pushes has a workable spot,
        // the component's other pushes.
        std::vector<int> order = sequencing::feedback_vertex_set(g.pg, comp);
        for (int v : comp)
          if (std::find(order.begin(), order.end(), v) == order.end()) order.push_back(v);
        for (int f : order) {
          if (builds >= budget) break;
          for (auto& bp : builder.buffer_candidates(pushes, f, 12)) {
            if (builds >= budget) break;
            std::vector<PlannedPush> trial = pushes;
            PlannedPush second{pushes[f].object, pushes[f].destination, bp.second};
            trial[f] = PlannedPush{pushes[f].object, -1, bp.first};
            trial.insert(trial.begin() + f + 1, second);
            if (accept(trial, res.buffer_moves)) break;
          }
          if (progress) break;
        }
        if (progress) break;
      }
      if (!progress) break;
    }
  }

  const bool has_start = s.robot_start.has_value();
  auto travel = [&](int from, int to) {
    const Point& a = from < 0 ? *s.robot_start : pushes[from].path.back();
    return dist(a, pushes[to].path.front());
  };
  auto ordered = sequencing::order_nearest_next(g.pg, travel, ranks(s, pushes), has_start);
  res.arcs = g.pg.arcs.size();
  res.ok = ordered.ok;
  std::vector<char> placed(pushes.size(), 0);
  for (int i : ordered.order) placed[i] = 1, res.pushes.push_back(pushes[i]);
  for (size_t i = 0; i < pushes.size(); ++i)
    if (!placed[i]) res.unplaced.push_back(pushes[i]);
  for (int i : ordered.cycle) res.cycle_objects.push_back(pushes[i].object);
  return res;
}

}  // namespace nanoplan::detail
