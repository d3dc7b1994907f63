// Paths around obstacles: the any-angle search over the navigation mesh, the reduced visibility
// graph searched lazily by Dijkstra (the fallback where the mesh cannot answer with certainty),
// the naive all-pairs graph kept as their oracle, and the paper's PRM alternative. Only exact
// predicates (orientation, segment_is_safe) decide which segments exist; lengths are doubles.
#include "cspace_impl.hpp"
#include "mesh.hpp"

#include <nanoplan/geometry/paths.hpp>

#include <algorithm>
#include <array>
#include <atomic>
#include <cmath>
#include <queue>
#include <random>
#include <stdexcept>
#include <tuple>
#include <unordered_map>

namespace nanoplan::geometry {
namespace {

double dist(const Point& a, const Point& b) {
  return std::hypot(a.x - b.x, a.y - b.y);
}

using QueueItem = std::pair<double, int>;
using MinQueue = std::priority_queue<QueueItem, std::vector<QueueItem>, std::greater<QueueItem>>;

// On an inexact mesh a path can bend at a rounded crossing vertex where the exact free space
// lets it run straight. Each bend whose neighbours see each other by an exactly safe segment is
// dropped, in one pass (every vertex is dropped or kept once, so at most two checks a vertex).
// segment_is_safe with its answers kept: the paths of one search share the segments of its
// tree, which would otherwise be walked once per target.
class SegmentMemo {
 public:
  explicit SegmentMemo(const CSpace& cs) : cs_(cs) {}
  bool safe(const Point& a, const Point& b) {
    const bool ab = std::tie(a.x, a.y) < std::tie(b.x, b.y);  // one key for either direction
    const Key key{ab ? a.x : b.x, ab ? a.y : b.y, ab ? b.x : a.x, ab ? b.y : a.y};
    const auto [it, fresh] = known_.try_emplace(key, false);
    if (fresh) it->second = cs_.segment_is_safe(a, b);
    return it->second;
  }
  bool path_is_safe(const Polyline& path) {
    if (path.size() == 1) return cs_.point_is_free(path[0]);
    for (size_t i = 1; i < path.size(); ++i)
      if (!safe(path[i - 1], path[i])) return false;
    return !path.empty();
  }
  const CSpace& cspace() const { return cs_; }

 private:
  using Key = std::array<double, 4>;
  struct Hash {
    size_t operator()(const Key& k) const {
      size_t h = 0;
      for (double d : k) h = h * 1000003u ^ std::hash<double>()(d);
      return h;
    }
  };
  const CSpace& cs_;
  std::unordered_map<Key, bool, Hash> known_;
};

void pull_taut(SegmentMemo& memo, FoundPath& found) {
  Polyline taut;
  for (const Point& v : found.path) {
    while (taut.size() >= 2 && memo.safe(taut[taut.size() - 2], v)) taut.pop_back();
    taut.push_back(v);
  }
  if (taut.size() == found.path.size()) return;
  found.path = std::move(taut);
  found.length = 0;
  for (size_t i = 1; i < found.path.size(); ++i)
    found.length += dist(found.path[i - 1], found.path[i]);
}

Polyline trace(const std::vector<int>& parent, const std::vector<Point>& pos, int from) {
  Polyline path;
  for (int x = from; x >= 0; x = parent[x]) path.push_back(pos[x]);
  return path;
}

}  // namespace

struct VisibilityGraph::Impl {
  const CSpace* cspace = nullptr;
  std::vector<Point> nodes, before, after;  // a node and its ring neighbours
  Mesh mesh;
  mutable std::atomic<std::size_t> fallbacks{0};

  // VisibilityGraph::shortest_paths, the targets' places in the mesh given when `located`.
  std::vector<std::optional<FoundPath>> shortest_paths(const Point& source,
                                                       const std::vector<Point>& targets,
                                                       const MeshTargets* located,
                                                       std::size_t max_targets) const;

  // The graph's Dijkstra from `source`; with `settle_limit`, it gives up once that many points
  // are settled and clears `*exhausted` (set when the search ran out of points to settle, that
  // is, searched all of the source's free component).
  std::vector<std::optional<FoundPath>> lazy_search(const Point& source,
                                                    const std::vector<Point>& targets,
                                                    std::size_t max_targets,
                                                    std::size_t settle_limit = SIZE_MAX,
                                                    bool* exhausted = nullptr) const;
  // True when the graph proves that no safe path joins `a` and `b`: the search from one of them,
  // within kProofSettleLimit settled points, runs out of its free component without reaching
  // the other.
  bool proves_apart(const Point& a, const Point& b) const;

  // A line through node n toward x is tangent at n when both ring neighbours lie on one side.
  bool tangent(int n, const Point& x) const {
    return orient(x, nodes[n], before[n]) * orient(x, nodes[n], after[n]) >= 0;
  }
};

VisibilityGraph::VisibilityGraph(const CSpace& cspace) : impl_(std::make_unique<Impl>()) {
  impl_->cspace = &cspace;
  // Reflex vertices never carry a shortest path; neither do vertices inside another region.
  for_each_convex_free_vertex(
      cspace, [&](int, size_t, const Point& u, const Point& v, const Point& w) {
        impl_->nodes.push_back(v), impl_->before.push_back(u), impl_->after.push_back(w);
      });
  impl_->mesh = build_mesh(cspace);
}

VisibilityGraph::~VisibilityGraph() = default;
VisibilityGraph::VisibilityGraph(VisibilityGraph&&) noexcept = default;
std::size_t VisibilityGraph::node_count() const {
  return impl_->nodes.size();
}
const std::vector<Point>& VisibilityGraph::nodes() const {
  return impl_->nodes;
}

struct TargetSet::Impl {
  const VisibilityGraph::Impl* graph = nullptr;  // the graph that located them
  std::vector<Point> points;
  MeshTargets located;  // in that graph's mesh, when it has one
};

const std::vector<Point>& TargetSet::points() const {
  static const std::vector<Point> none;
  return impl_ ? impl_->points : none;
}

TargetSet VisibilityGraph::prepare(std::vector<Point> targets) const {
  auto set = std::make_shared<TargetSet::Impl>();
  set->graph = impl_.get();
  set->points = std::move(targets);
  if (impl_->mesh.usable) set->located = locate_targets(impl_->mesh, set->points);
  TargetSet out;
  out.impl_ = std::move(set);
  return out;
}

std::vector<std::optional<FoundPath>> VisibilityGraph::shortest_paths(
    const Point& source, const std::vector<Point>& targets, std::size_t max_targets) const {
  return impl_->shortest_paths(source, targets, nullptr, max_targets);
}

std::vector<std::optional<FoundPath>> VisibilityGraph::shortest_paths(
    const Point& source, const TargetSet& targets, std::size_t max_targets) const {
  if (!targets.impl_ || targets.impl_->graph != impl_.get())
    throw std::invalid_argument(
        "VisibilityGraph::shortest_paths: targets prepared by another graph");
  return impl_->shortest_paths(source, targets.impl_->points, &targets.impl_->located, max_targets);
}

std::vector<std::optional<FoundPath>> VisibilityGraph::Impl::shortest_paths(
    const Point& source, const std::vector<Point>& targets, const MeshTargets* located,
    std::size_t max_targets) const {
  const Impl& g = *this;
  if (g.mesh.usable && g.cspace->point_is_free(source)) {
    MeshAnswer a = located ? mesh_shortest_paths(g.mesh, source, targets, *located, max_targets)
                           : mesh_shortest_paths(g.mesh, source, targets, max_targets);
    SegmentMemo memo(*g.cspace);
    // Where crossing constraints added rounded vertices, every path is checked exactly, and
    // unless those crossings are isolated (then they cannot have closed a way), a free target
    // not reached is searched again.
    bool certified = a.complete;
    std::size_t reached = 0;
    for (size_t k = 0; certified && !g.mesh.exact && k < a.paths.size(); ++k)
      if (a.paths[k]) certified = memo.path_is_safe(a.paths[k]->path), ++reached;
    // A free target the mesh did not reach may lie beyond a rounded crossing that closed a way.
    // The graph settles that from whichever side lies in a small pocket of the free space: a
    // search from the other side would comb all of it. (A search that reached all it wanted
    // has nothing to settle: the targets it left are farther, not unreachable.)
    if (certified && !g.mesh.exact && !g.mesh.connectivity_exact &&
        reached < std::min(max_targets, targets.size()))
      for (size_t k = 0; certified && k < a.paths.size(); ++k)
        certified = a.paths[k] || !g.cspace->point_is_free(targets[k]) ||
                    g.proves_apart(targets[k], source);
    if (certified && !g.mesh.exact)
      for (auto& p : a.paths)
        if (p) pull_taut(memo, *p);
    if (certified) return std::move(a.paths);
    ++g.fallbacks;
  }
  return g.lazy_search(source, targets, max_targets);
}

std::vector<std::optional<FoundPath>> VisibilityGraph::shortest_paths_by_graph(
    const Point& source, const std::vector<Point>& targets, std::size_t max_targets) const {
  return impl_->lazy_search(source, targets, max_targets);
}

bool VisibilityGraph::has_mesh() const {
  return impl_->mesh.usable;
}

std::size_t VisibilityGraph::graph_fallbacks() const {
  return impl_->fallbacks;
}

// Enough for a pocket of a couple of hundred vertices; each settled point scans every node, so
// a proof that fails costs 256 such scans.
constexpr std::size_t kProofSettleLimit = 256;

bool VisibilityGraph::Impl::proves_apart(const Point& a, const Point& b) const {
  for (const auto& [from, to] : {std::pair{a, b}, std::pair{b, a}}) {
    bool exhausted = false;
    const auto found = lazy_search(from, {to}, 1, kProofSettleLimit, &exhausted);
    if (found[0]) return false;
    if (exhausted) return true;
  }
  return false;
}

std::vector<std::optional<FoundPath>> VisibilityGraph::Impl::lazy_search(
    const Point& source, const std::vector<Point>& targets, std::size_t max_targets,
    std::size_t settle_limit, bool* exhausted) const {
  const Impl& g = *this;
  const int nv = static_cast<int>(g.nodes.size()), nt = static_cast<int>(targets.size());
  const int src = nv + nt;
  std::vector<Point> pos(g.nodes);
  pos.insert(pos.end(), targets.begin(), targets.end());
  pos.push_back(source);
  std::vector<double> d(pos.size(), INFINITY);
  std::vector<int> parent(pos.size(), -1);
  std::vector<char> settled(pos.size(), 0);
  std::vector<std::optional<FoundPath>> result(targets.size());
  if (!g.cspace->point_is_free(source)) return result;
  MinQueue queue;
  d[src] = 0;
  queue.push({0.0, src});
  // Settled targets never change, so the search ends once every target (or max_targets) is
  // settled: with no targets at all it ends at once.
  const std::size_t wanted = std::min(max_targets, targets.size());
  std::size_t found = 0, settled_count = 0;
  if (exhausted) *exhausted = false;
  while (!queue.empty() && found < wanted) {
    const double dx = queue.top().first;
    const int x = queue.top().second;
    queue.pop();
    if (settled[x]) continue;
    if (++settled_count > settle_limit) return result;
    settled[x] = 1;
    if (x >= nv && x < src) {  // a target: record, never pass through it
      result[x - nv] = FoundPath{x - nv, trace(parent, pos, x), dx};
      ++found;
      continue;
    }
    const Point& px = pos[x];
    auto relax = [&](int y, bool needs_tangent_at_y) {
      if (settled[y]) return;
      double nd = dx + dist(px, pos[y]);
      if (!(nd < d[y])) return;
      if (needs_tangent_at_y && !g.tangent(y, px)) return;
      if (x < nv && !g.tangent(x, pos[y])) return;
      if (!g.cspace->segment_is_safe(px, pos[y])) return;
      d[y] = nd, parent[y] = x;
      queue.push({nd, y});
    };
    for (int t = nv; t < src; ++t) relax(t, false);
    for (int v = 0; v < nv; ++v)
      if (v != x) relax(v, true);
  }
  if (exhausted) *exhausted = queue.empty();
  return result;
}

std::vector<std::pair<int, int>> VisibilityGraph::all_edges() const {
  const Impl& g = *impl_;
  std::vector<std::pair<int, int>> edges;
  const int n = static_cast<int>(g.nodes.size());
  for (int i = 0; i < n; ++i)
    for (int j = i + 1; j < n; ++j)
      if (g.nodes[i] != g.nodes[j] && g.tangent(i, g.nodes[j]) && g.tangent(j, g.nodes[i]) &&
          g.cspace->segment_is_safe(g.nodes[i], g.nodes[j]))
        edges.emplace_back(i, j);
  return edges;
}

std::optional<Polyline> naive_shortest_path(const CSpace& cspace, const Point& from,
                                            const Point& to) {
  std::vector<Point> pos{from, to};
  for (const Region& r : cspace.regions()) {
    for (const Point& p : r.outer)
      if (cspace.point_is_free(p)) pos.push_back(p);
    for (const auto& h : r.holes)
      for (const Point& p : h)
        if (cspace.point_is_free(p)) pos.push_back(p);
  }
  const int n = static_cast<int>(pos.size());
  std::vector<double> d(n, INFINITY);
  std::vector<int> parent(n, -1);
  std::vector<char> settled(n, 0);
  if (!cspace.point_is_free(from)) return std::nullopt;
  MinQueue queue;
  d[0] = 0;
  queue.push({0.0, 0});
  while (!queue.empty()) {
    auto [dx, x] = queue.top();
    queue.pop();
    if (settled[x]) continue;
    settled[x] = 1;
    if (x == 1) break;
    for (int y = 0; y < n; ++y) {
      if (settled[y]) continue;
      double nd = dx + dist(pos[x], pos[y]);
      if (nd < d[y] && cspace.segment_is_safe_brute_force(pos[x], pos[y])) {
        d[y] = nd, parent[y] = x;
        queue.push({nd, y});
      }
    }
  }
  if (!settled[1]) return std::nullopt;
  Polyline path = trace(parent, pos, 1);
  std::reverse(path.begin(), path.end());
  return path;
}

std::optional<FoundPath> prm_path(const CSpace& cspace, const Point& source,
                                  const std::vector<Point>& targets, const PrmOptions& options) {
  if (targets.empty() || !cspace.point_is_free(source)) return std::nullopt;
  std::mt19937_64 rng(options.seed);
  std::uniform_real_distribution<double> unit(0.0, 1.0);
  // Node 0 is the source, 1..T the targets, then the samples.
  std::vector<Point> pos{source};
  pos.insert(pos.end(), targets.begin(), targets.end());
  const int nt = static_cast<int>(targets.size());
  std::vector<std::vector<std::pair<int, double>>> adj(pos.size());
  auto link = [&](int a, int b) {
    double w = dist(pos[a], pos[b]);
    adj[a].push_back({b, w}), adj[b].push_back({a, w});
  };
  double nearest = INFINITY;
  for (int t = 1; t <= nt; ++t) {
    nearest = std::min(nearest, dist(source, pos[t]));
    if (cspace.segment_is_safe(source, pos[t])) link(0, t);
  }
  double radius =
      options.initial_radius > 0 ? options.initial_radius : std::max(nearest / 10, 1e-9);
  auto search = [&]() -> std::optional<FoundPath> {
    std::vector<double> d(pos.size(), INFINITY);
    std::vector<int> parent(pos.size(), -1);
    MinQueue queue;
    d[0] = 0;
    queue.push({0.0, 0});
    while (!queue.empty()) {
      auto [dx, x] = queue.top();
      queue.pop();
      if (dx > d[x]) continue;
      if (x >= 1 && x <= nt) {
        Polyline p = trace(parent, pos, x);
        return FoundPath{x - 1, p, dx};
      }
      for (auto [y, w] : adj[x])
        if (dx + w < d[y]) d[y] = dx + w, parent[y] = x, queue.push({d[y], y});
    }
    return std::nullopt;
  };
  if (auto p = search()) return p;
  int samples = 0;
  constexpr int kBatch = 16, kNeighbours = 24;
  while (samples < options.max_samples) {
    for (int b = 0; b < kBatch && samples < options.max_samples; ++b, ++samples) {
      double ang = 2 * kPi * unit(rng), rr = radius * std::sqrt(unit(rng));
      Point s{source.x + rr * std::cos(ang), source.y + rr * std::sin(ang)};
      if (!cspace.point_is_free(s)) continue;
      int id = static_cast<int>(pos.size());
      pos.push_back(s);
      adj.emplace_back();
      std::vector<std::pair<double, int>> near;
      for (int k = 0; k < id; ++k) {
        double dk = dist(s, pos[k]);
        if (dk <= radius || (k >= 1 && k <= nt)) near.push_back({dk, k});
      }
      std::sort(near.begin(), near.end());
      int linked = 0;
      for (auto [dk, k] : near) {
        if (linked >= kNeighbours) break;
        if (cspace.segment_is_safe(s, pos[k])) link(id, k), ++linked;
      }
    }
    if (auto p = search()) return p;
    radius *= options.growth;
  }
  return std::nullopt;
}

}  // namespace nanoplan::geometry
