// The any-angle search over the navigation mesh. A search node is a cone: a root (the source or
// a corner), the face it enters and the edge it enters by, and two boundary lines, each through
// two exact points, so "is this vertex or target inside the cone" is an exact orientation. The
// cone's interval on its entry edge is computed in doubles only for the priority key, a lower
// bound on the length of any path through it. A cone that reaches a corner makes the corner a
// root (once, at its best distance: Polyanya's root-level pruning); the corner's new cones cover
// only the taut continuations, the side of the incoming line where the obstacle lies.
#include "cspace_impl.hpp"
#include "mesh.hpp"

#include <algorithm>
#include <cmath>
#include <queue>

namespace nanoplan::geometry {
namespace {

double dist(const Point& a, const Point& b) {
  return std::hypot(a.x - b.x, a.y - b.y);
}

double cross(double ax, double ay, double bx, double by) {
  return ax * by - ay * bx;
}

// Where the line through a and b meets segment uv, clamped to the segment (doubles: key only).
Point cut(const Point& a, const Point& b, const Point& u, const Point& v) {
  const double dx = b.x - a.x, dy = b.y - a.y;
  const double den = cross(dx, dy, v.x - u.x, v.y - u.y);
  double t = den == 0 ? 0 : cross(dx, dy, a.x - u.x, a.y - u.y) / den;
  t = std::clamp(std::isfinite(t) ? t : 0.0, 0.0, 1.0);
  return Point{u.x + t * (v.x - u.x), u.y + t * (v.y - u.y)};
}

double dist_to_segment(const Point& p, const Point& a, const Point& b) {
  const double dx = b.x - a.x, dy = b.y - a.y, len2 = dx * dx + dy * dy;
  double t = len2 > 0 ? ((p.x - a.x) * dx + (p.y - a.y) * dy) / len2 : 0;
  t = std::clamp(std::isfinite(t) ? t : 0.0, 0.0, 1.0);
  return dist(p, Point{a.x + t * dx, a.y + t * dy});
}

// The shortest way from r to t through the segment ab (t reflected when on r's side).
double through_interval(const Point& r, const Point& a, const Point& b, Point t) {
  if (orient(a, b, r) * orient(a, b, t) > 0) {
    const double dx = b.x - a.x, dy = b.y - a.y, len2 = dx * dx + dy * dy;
    if (len2 > 0) {
      const double s = ((t.x - a.x) * dx + (t.y - a.y) * dy) / len2;
      const Point foot{a.x + s * dx, a.y + s * dy};
      t = Point{2 * foot.x - t.x, 2 * foot.y - t.y};
    }
  }
  if (orient(r, t, a) * orient(r, t, b) <= 0) return dist(r, t);
  return std::min(dist(r, a) + dist(a, t), dist(r, b) + dist(b, t));
}

struct Cone {
  int root = -1, face = -1, edge = -1;
  int la = -1, lb = -1;  // left boundary: inside is on or right of the line la -> lb
  int ra = -1, rb = -1;  // right boundary: inside is on or left of the line ra -> rb
  double g = 0;          // length of the path to the root
};

enum class Event { Target, Turn, Cone };

struct Item {
  double key;
  Event kind;
  int index;
  bool operator>(const Item& o) const {
    if (key != o.key) return key > o.key;
    if (kind != o.kind) return kind > o.kind;
    return index > o.index;
  }
};

struct TargetEvent {
  int target, root;
  double g;
};
struct TurnEvent {
  int vertex, prev;
  double g;
};

// Up to this many (face, target) pairs a search finds a face's targets by binary search, beyond
// it by an array over every face (locate_targets).
constexpr std::size_t kBinarySearchedTargets = 64;

class Search {
 public:
  // A search to `targets`, whose places in the mesh are `located` (locate_targets).
  Search(const Mesh& m, const Point& source, const std::vector<Point>& targets,
         const MeshTargets& located)
      : m_(m),
        source_(source),
        targets_(targets),
        located_(located),
        nv_(static_cast<int>(m.pts.size())) {
    tentative_.assign(nv_ + 1, INFINITY);
    settled_.assign(nv_ + 1, 0);
    parent_.assign(nv_ + 1, -1);
    g_.assign(nv_ + 1, 0);
    answer_.paths.resize(targets.size());
  }

  MeshAnswer run(std::size_t max_targets) {
    const MeshLocation at = m_.locate(source_);
    if (at.outside || m_.pinched(at, source_)) return incomplete();
    if (!located_.located) return incomplete();
    for (size_t t = 0; t < targets_.size(); ++t)
      if (targets_[t] == source_) push_target(static_cast<int>(t), nv_, 0);
    settled_[nv_] = 1;
    for (int f : at.faces) open_face_from_source(f);
    if (at.vertex >= 0)  // a source on a corridor's end may run along it
      for (int k = m_.pinch_start[at.vertex]; k < m_.pinch_start[at.vertex + 1]; ++k)
        reach_vertex(m_.pinch[k], nv_, dist(source_, m_.pts[m_.pinch[k]]));
    // Targets in another piece of the free space are never reached: counting only the others
    // lets a search stop once it has them instead of exhausting its piece first.
    const std::size_t wanted = std::min(max_targets, reachable_targets(at));
    std::size_t found = 0;
    while (!queue_.empty() && found < wanted) {
      const Item it = queue_.top();
      queue_.pop();
      // Copies: expanding appends to the very vectors these live in.
      if (it.kind == Event::Target)
        found += settle_target(TargetEvent(targets_events_[it.index]));
      else if (it.kind == Event::Turn)
        turn(TurnEvent(turns_[it.index]));
      else
        expand(cones_[it.index]);
    }
    return std::move(answer_);
  }

 private:
  const Point& pos(int i) const { return i == nv_ ? source_ : m_.pts[i]; }

  bool inside(const Cone& c, const Point& x) const {
    return orient(pos(c.la), pos(c.lb), x) <= 0 && orient(pos(c.ra), pos(c.rb), x) >= 0;
  }

  MeshAnswer incomplete() {
    answer_.complete = false;
    return std::move(answer_);
  }

  // How many targets lie in a piece of the free space that the source touches.
  std::size_t reachable_targets(const MeshLocation& at) const {
    std::vector<int> pieces;
    for (int f : at.faces) pieces.push_back(m_.piece_of_face(f));
    if (at.vertex >= 0) pieces.push_back(m_.piece_of_vertex(at.vertex));
    auto touched = [&](int piece) {
      return std::find(pieces.begin(), pieces.end(), piece) != pieces.end();
    };
    std::vector<char> reachable(targets_.size(), 0);
    for (size_t t = 0; t < targets_.size(); ++t) reachable[t] = targets_[t] == source_;
    for (const auto& [f, t] : located_.face_targets) reachable[t] |= touched(m_.piece_of_face(f));
    for (const auto& [v, t] : located_.vertex_targets)
      reachable[t] |= touched(m_.piece_of_vertex(v));
    return static_cast<std::size_t>(std::count(reachable.begin(), reachable.end(), 1));
  }

  template <class F>
  static void for_each_of(const std::vector<std::pair<int, int>>& list, int key, F&& f) {
    auto it = std::lower_bound(list.begin(), list.end(), std::pair{key, -1});
    for (; it != list.end() && it->first == key; ++it) f(it->second);
  }
  template <class F>
  void for_targets_in(int face, F&& f) const {
    if (located_.face_start.empty()) return for_each_of(located_.face_targets, face, f);
    const auto k = static_cast<std::size_t>(face);
    for (int i = located_.face_start[k]; i < located_.face_start[k + 1]; ++i)
      f(located_.in_face[static_cast<std::size_t>(i)]);
  }

  void push_target(int t, int root, double g) {
    if (answer_.paths[t]) return;
    targets_events_.push_back({t, root, g});
    queue_.push({g, Event::Target, static_cast<int>(targets_events_.size() - 1)});
  }

  void reach_vertex(int v, int root, double g) {
    if (!m_.corner[v] || settled_[v] || !(g < tentative_[v])) return;
    tentative_[v] = g;
    turns_.push_back({v, root, g});
    const double h = targets_.size() == 1 ? dist(m_.pts[v], targets_[0]) : 0;
    queue_.push({g + h, Event::Turn, static_cast<int>(turns_.size() - 1)});
  }

  // The cone `c` leaves face f across its edge k into the neighbour there, if that is free.
  void push_cone(Cone c, int f, int k) {
    const int g = m_.fn[f][k];
    if (g < 0) return;
    c.face = g, c.edge = m_.fm[f][k];
    const Point& r = pos(c.root);
    const Point& a = m_.pts[m_.fv[g][(c.edge + 1) % 3]];  // left end seen from the root
    const Point& b = m_.pts[m_.fv[g][(c.edge + 2) % 3]];
    const Point lo = orient(pos(c.la), pos(c.lb), a) <= 0 ? a : cut(pos(c.la), pos(c.lb), a, b);
    const Point hi = orient(pos(c.ra), pos(c.rb), b) >= 0 ? b : cut(pos(c.ra), pos(c.rb), a, b);
    const double h = targets_.size() == 1 ? through_interval(r, lo, hi, targets_[0])
                                          : dist_to_segment(r, lo, hi);
    cones_.push_back(c);
    queue_.push({c.g + h, Event::Cone, static_cast<int>(cones_.size() - 1)});
  }

  void open_face_from_source(int f) {
    const Point& s = source_;
    for_targets_in(f, [&](int t) { push_target(t, nv_, dist(s, targets_[t])); });
    for (int k = 0; k < 3; ++k) {
      const int v = m_.fv[f][k];
      if (m_.pts[v] != s) reach_vertex(v, nv_, dist(s, m_.pts[v]));
      const int a = m_.fv[f][(k + 1) % 3], b = m_.fv[f][(k + 2) % 3];
      if (orient(m_.pts[a], m_.pts[b], s) <= 0) continue;  // s on this edge
      push_cone(Cone{nv_, -1, -1, nv_, b, nv_, a, 0}, f, k);
    }
  }

  // A cone that leaves its face by one edge only is followed at once, without a queue entry:
  // its key could only be larger, and what it reaches (corners, targets) is queued with its own
  // key, so the order of settling is unchanged (Polyanya's expansion of single successors). Around
  // finely divided arcs most cones are such slivers, crossing many faces.
  void expand(Cone c) {
    for (;;) {
      ++answer_.cones;
      const int f = c.face, i = c.edge, apex = m_.fv[f][i];
      const Point& r = pos(c.root);
      const Point& pc = m_.pts[apex];
      const int sl = orient(pos(c.la), pos(c.lb), pc), sr = orient(pos(c.ra), pos(c.rb), pc);
      if (sl <= 0 && sr >= 0) reach_vertex(apex, c.root, c.g + dist(r, pc));
      for_targets_in(f, [&](int t) {
        if (inside(c, targets_[t])) push_target(t, c.root, c.g + dist(r, targets_[t]));
      });
      if (sl < 0 && sr > 0) {  // the cone splits at the apex: each part leaves by one far edge
        Cone s = c;
        s.ra = c.root, s.rb = apex;
        push_cone(s, f, (i + 2) % 3);  // by the left far edge (left end, apex)
        s = c;
        s.la = c.root, s.lb = apex;
        push_cone(s, f, (i + 1) % 3);  // by the right far edge (apex, right end)
        return;
      }
      if (sl >= 0 && sr <= 0) return;
      const int k = sl < 0 ? (i + 2) % 3 : (i + 1) % 3;
      if (m_.fn[f][k] < 0) return;
      c.face = m_.fn[f][k], c.edge = m_.fm[f][k];
    }
  }

  // The vertices of face f other than v, counter-clockwise after v.
  std::pair<int, int> others(int f, int v) const {
    const auto& t = m_.fv[f];
    const int k = t[0] == v ? 0 : t[1] == v ? 1 : 2;
    return {t[(k + 1) % 3], t[(k + 2) % 3]};
  }

  // A path arriving at corner p from q may turn there only toward the obstacle: into a free face
  // around p on one side of the line q -> p with a blocked face between it and the way back.
  void turn(const TurnEvent& e) {
    const int p = e.vertex, q = e.prev;
    if (settled_[p]) return;
    settled_[p] = 1, parent_[p] = q, g_[p] = e.g;
    ++answer_.roots;
    for_each_of(located_.vertex_targets, p, [&](int t) { push_target(t, q, e.g); });
    const int begin = m_.fan_start[p], n = m_.fan_start[p + 1] - begin;
    const int* fan = &m_.fan[begin];
    const Point &pp = m_.pts[p], &pq = pos(q);
    int back = -1;
    for (int j = 0; j < n && back < 0; ++j) {
      if (fan[j] < 0) continue;
      auto [s1, s2] = others(fan[j], p);
      if (orient(pp, m_.pts[s1], pq) >= 0 && orient(pp, m_.pts[s2], pq) <= 0) back = j;
    }
    std::vector<char> left(n, 0), right(n, 0);
    if (back < 0) {  // arrived along a zero-width corridor: every free face is a taut turn
      for (int j = 0; j < n; ++j) {
        if (fan[j] < 0) continue;
        auto [s1, s2] = others(fan[j], p);
        const int o1 = orient(pq, pp, m_.pts[s1]), o2 = orient(pq, pp, m_.pts[s2]);
        left[j] = o1 > 0 || o2 > 0, right[j] = o1 < 0 || o2 < 0;
      }
    }
    for (int side : {+1, -1}) {  // +1: left turns, walking clockwise from the way back
      if (back < 0) break;
      bool blocked = false;
      for (int step = 1; step < n; ++step) {
        const int j = ((back - side * step) % n + n) % n;
        if (fan[j] < 0) {
          blocked = true;
          continue;
        }
        auto [s1, s2] = others(fan[j], p);
        const bool on_side =
            orient(pq, pp, m_.pts[s1]) == side || orient(pq, pp, m_.pts[s2]) == side;
        if (!on_side) break;
        if (blocked) (side > 0 ? left : right)[j] = 1;
      }
    }
    for (int j = 0; j < n; ++j)
      if (left[j] || right[j]) open_fan_face(fan[j], p, q, left[j], right[j]);
    for (int k = m_.pinch_start[p]; k < m_.pinch_start[p + 1]; ++k)
      reach_vertex(m_.pinch[k], p, e.g + dist(pp, m_.pts[m_.pinch[k]]));
  }

  void open_fan_face(int f, int p, int q, bool left, bool right) {
    auto [s1, s2] = others(f, p);
    Cone c{p, -1, -1, p, s2, p, s1, g_[p]};
    if (!right && orient(pos(q), m_.pts[p], m_.pts[s1]) < 0) c.ra = q, c.rb = p;
    if (!left && orient(pos(q), m_.pts[p], m_.pts[s2]) > 0) c.la = q, c.lb = p;
    const Point& pp = m_.pts[p];
    for (int s : {s1, s2})
      if (inside(c, m_.pts[s])) reach_vertex(s, p, g_[p] + dist(pp, m_.pts[s]));
    for_targets_in(f, [&](int t) {
      if (inside(c, targets_[t])) push_target(t, p, g_[p] + dist(pp, targets_[t]));
    });
    const auto& t = m_.fv[f];
    push_cone(c, f, t[0] == p ? 0 : t[1] == p ? 1 : 2);
  }

  // The path from the target back to the source, its length summed from the source.
  bool settle_target(const TargetEvent& e) {
    if (answer_.paths[e.target]) return false;
    // One allocation a path, its points counted first (a search to every object makes thousands).
    std::size_t points = 1;
    for (int x = e.root; x >= 0; x = x == nv_ ? -1 : parent_[x]) ++points;
    Polyline path;
    path.reserve(points);
    path.push_back(targets_[e.target]);
    for (int x = e.root; x >= 0; x = x == nv_ ? -1 : parent_[x]) path.push_back(pos(x));
    double length = 0;
    for (size_t k = path.size() - 1; k > 0; --k) length += dist(path[k], path[k - 1]);
    answer_.paths[e.target] = FoundPath{e.target, std::move(path), length};
    return true;
  }

  const Mesh& m_;
  const Point source_;
  const std::vector<Point>& targets_;
  const MeshTargets& located_;
  const int nv_;  // the source's index, after the mesh vertices
  std::vector<double> tentative_, g_;
  std::vector<char> settled_;
  std::vector<int> parent_;
  std::vector<Cone> cones_;
  std::vector<TargetEvent> targets_events_;
  std::vector<TurnEvent> turns_;
  std::priority_queue<Item, std::vector<Item>, std::greater<Item>> queue_;
  MeshAnswer answer_;
};

}  // namespace

MeshTargets locate_targets(const Mesh& mesh, const std::vector<Point>& targets) {
  MeshTargets out;
  const std::vector<MeshLocation> located = mesh.locate_all(targets);
  for (size_t t = 0; t < targets.size(); ++t) {
    const MeshLocation& at = located[t];
    if (at.outside || mesh.pinched(at, targets[t])) return MeshTargets{};
    for (int f : at.faces) out.face_targets.push_back({f, static_cast<int>(t)});
    if (at.faces.empty() && at.vertex >= 0) out.vertex_targets.push_back({at.vertex, int(t)});
  }
  std::sort(out.face_targets.begin(), out.face_targets.end());
  std::sort(out.vertex_targets.begin(), out.vertex_targets.end());
  out.located = true;
  // Many targets: each face's as a range of one array. Every cone step asks its face, and a
  // binary search of the pairs took a fifth of a search to every object; for a few targets
  // the search stays (an array over every face cost a single query 8 % more).
  if (out.face_targets.size() <= kBinarySearchedTargets) return out;
  out.face_start.assign(mesh.fv.size() + 1, 0);
  for (const auto& [f, t] : out.face_targets) ++out.face_start[static_cast<std::size_t>(f) + 1];
  for (std::size_t f = 0; f < mesh.fv.size(); ++f) out.face_start[f + 1] += out.face_start[f];
  for (const auto& [f, t] : out.face_targets) out.in_face.push_back(t);
  return out;
}

namespace {

// A few targets, all wanted: one guided search each (A* toward its target explores a sliver of
// what one unguided search to all of them does around finely divided arcs).
bool search_separately(const std::vector<Point>& targets, std::size_t max_targets) {
  constexpr std::size_t kSeparately = 8;
  return targets.size() >= 2 && targets.size() <= kSeparately && max_targets >= targets.size();
}

MeshAnswer separate_searches(const Mesh& mesh, const Point& source,
                             const std::vector<Point>& targets) {
  MeshAnswer all;
  all.paths.resize(targets.size());
  for (size_t t = 0; t < targets.size() && all.complete; ++t) {
    const std::vector<Point> one{targets[t]};
    MeshAnswer a = Search(mesh, source, one, locate_targets(mesh, one)).run(1);
    all.complete = a.complete, all.cones += a.cones, all.roots += a.roots;
    if (a.paths[0])
      all.paths[t] = FoundPath{static_cast<int>(t), a.paths[0]->path, a.paths[0]->length};
  }
  return all;
}

}  // namespace

MeshAnswer mesh_shortest_paths(const Mesh& mesh, const Point& source,
                               const std::vector<Point>& targets, const MeshTargets& located,
                               std::size_t max_targets) {
  if (search_separately(targets, max_targets)) return separate_searches(mesh, source, targets);
  return Search(mesh, source, targets, located).run(max_targets);
}

MeshAnswer mesh_shortest_paths(const Mesh& mesh, const Point& source,
                               const std::vector<Point>& targets, std::size_t max_targets) {
  if (search_separately(targets, max_targets)) return separate_searches(mesh, source, targets);
  return Search(mesh, source, targets, locate_targets(mesh, targets)).run(max_targets);
}

}  // namespace nanoplan::geometry
