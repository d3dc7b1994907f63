// The navigation mesh: a CGAL constrained Delaunay triangulation of every region boundary (and
// the workspace), inside a box far beyond them. Faces are classified free or blocked per
// connected set of faces (no region boundary runs between faces joined by an unconstrained edge),
// with one exact point_is_free test each (at the exact centroid, in rationals, where no double
// lies strictly inside the face: slivers a few ulps wide, where tiny clearances collapse arcs).
#include "cspace_impl.hpp"
#include "mesh.hpp"

#include <CGAL/Constrained_Delaunay_triangulation_2.h>
#include <CGAL/Exact_predicates_inexact_constructions_kernel.h>
#include <CGAL/Exact_rational.h>
#include <CGAL/Spatial_sort_traits_adapter_2.h>
#include <CGAL/Triangulation_face_base_with_info_2.h>
#include <CGAL/Triangulation_vertex_base_with_info_2.h>
#include <CGAL/property_map.h>
#include <CGAL/spatial_sort.h>

#include <algorithm>
#include <array>
#include <cmath>
#include <cstdint>
#include <cstring>
#include <mutex>
#include <numeric>
#include <unordered_map>

namespace nanoplan::geometry {
namespace {
using K = CGAL::Exact_predicates_inexact_constructions_kernel;
using Vb = CGAL::Triangulation_vertex_base_with_info_2<int, K>;
using Fbb = CGAL::Triangulation_face_base_with_info_2<int, K>;
using Fb = CGAL::Constrained_triangulation_face_base_2<K, Fbb>;
using Tds = CGAL::Triangulation_data_structure_2<Vb, Fb>;
using Cdt = CGAL::Constrained_Delaunay_triangulation_2<K, Tds, CGAL::Exact_predicates_tag>;
using Rational = CGAL::Exact_rational;
using Vh = Cdt::Vertex_handle;
using Fh = Cdt::Face_handle;

Point pt(const K::Point_2& p) {
  return Point{p.x(), p.y()};
}

// The box the mesh spans: a thousand times the scene's size beyond every region and the
// workspace, so queries between points anywhere near the scene stay inside it.
Box mesh_box(const CSpace& cs) {
  Box b{{INFINITY, INFINITY}, {-INFINITY, -INFINITY}};
  auto grow = [&](const Point& p) {
    b.min.x = std::min(b.min.x, p.x), b.min.y = std::min(b.min.y, p.y);
    b.max.x = std::max(b.max.x, p.x), b.max.y = std::max(b.max.y, p.y);
  };
  for (const Region& r : cs.regions())
    for (const Point& p : r.outer) grow(p);
  if (cs.workspace()) grow(cs.workspace()->min), grow(cs.workspace()->max);
  const double size = std::max({b.max.x - b.min.x, b.max.y - b.min.y, std::fabs(b.min.x),
                                std::fabs(b.min.y), std::fabs(b.max.x), std::fabs(b.max.y)});
  const double margin = 1000 * std::max(size, 1e-300);
  return Box{{b.min.x - margin, b.min.y - margin}, {b.max.x + margin, b.max.y + margin}};
}

}  // namespace

struct MeshLocator {
  Cdt cdt;
  Box box;
  mutable std::mutex mutex;  // CGAL's walk keeps state between calls; guards `known` too
  // Points located before, by their coordinates' bits: FindPaths asks for the same objects from
  // every destination it searches (10,000 walks through the triangulation, 60 ms, each time).
  struct Key {
    std::uint64_t x, y;
    bool operator==(const Key& k) const { return x == k.x && y == k.y; }
  };
  struct KeyHash {
    std::size_t operator()(const Key& k) const {
      return static_cast<std::size_t>(k.x * 0x9E3779B97F4A7C15ull ^ (k.y + (k.x >> 29)));
    }
  };
  static constexpr std::size_t kKnownAtMost = std::size_t{1} << 20;  // then forgotten at once
  mutable std::unordered_map<Key, MeshLocation, KeyHash> known;
};

namespace {

// Every vertex of every ring first, in spatial order with the last vertex as the hint (ring
// order along a finely divided arc makes each insertion flip across the whole arc), then every
// ring edge as a constraint.
void insert_rings(Cdt& cdt, const std::vector<const std::vector<Point>*>& rings,
                  std::vector<std::vector<Vh>>& handles) {
  std::vector<K::Point_2> points;
  std::vector<std::pair<size_t, size_t>> owner;  // (ring, index) of each point
  for (size_t r = 0; r < rings.size(); ++r)
    for (size_t i = 0; i < rings[r]->size(); ++i)
      points.emplace_back((*rings[r])[i].x, (*rings[r])[i].y), owner.push_back({r, i});
  std::vector<std::size_t> order(points.size());
  std::iota(order.begin(), order.end(), 0);
  using Traits =
      CGAL::Spatial_sort_traits_adapter_2<K, CGAL::Pointer_property_map<K::Point_2>::type>;
  CGAL::spatial_sort(order.begin(), order.end(), Traits(CGAL::make_property_map(points)));
  handles.assign(rings.size(), {});
  for (size_t r = 0; r < rings.size(); ++r) handles[r].resize(rings[r]->size());
  Fh hint;
  for (std::size_t k : order) {
    const Vh v = cdt.insert(points[k], hint);
    hint = v->face();
    handles[owner[k].first][owner[k].second] = v;
  }
  for (const auto& ring : handles)
    for (size_t i = 0; i < ring.size(); ++i) {
      const Vh a = ring[i], b = ring[(i + 1) % ring.size()];
      if (a != b) cdt.insert_constraint(a, b);
    }
}

// True when the constraint from a to b is a chain of triangulation edges lying exactly on the
// segment: CGAL may route a constraint through a vertex a hair off it, or cross it with another.
// With `through_crossings`, the chain may also pass through vertices CGAL constructed where
// another constraint crosses (not in `inputs`, sorted), taking the constrained edge that
// continues the segment's direction: the question is then only whether it was snapped.
bool exactly_inserted(const Cdt& cdt, Vh a, Vh b, const std::vector<Vh>& inputs,
                      bool through_crossings) {
  const K::Point_2 &pa = a->point(), &pb = b->point();
  const double dx = pb.x() - pa.x(), dy = pb.y() - pa.y(), len = std::hypot(dx, dy);
  for (Vh at = a; at != b;) {
    Vh next, crossing;
    double best = 0.999999;  // cosine of the continuation through a crossing
    auto e = cdt.incident_edges(at), end = e;
    do {
      const Vh w = e->first->vertex(Cdt::ccw(e->second)) == at
                       ? e->first->vertex(Cdt::cw(e->second))
                       : e->first->vertex(Cdt::ccw(e->second));
      if (cdt.is_infinite(w) || !cdt.is_constrained(*e)) continue;
      // Every step moves strictly farther from a (exactly), so the walk ends.
      if (CGAL::compare_distance_to_point(pa, w->point(), at->point()) != CGAL::LARGER) continue;
      if (w == b || (CGAL::collinear(pa, pb, w->point()) &&
                     CGAL::collinear_are_strictly_ordered_along_line(pa, w->point(), pb))) {
        next = w;
        break;
      }
      if (through_crossings && !std::binary_search(inputs.begin(), inputs.end(), w)) {
        const double wx = w->point().x() - at->point().x(), wy = w->point().y() - at->point().y();
        const double c = (wx * dx + wy * dy) / (std::hypot(wx, wy) * len);
        if (c > best) best = c, crossing = w;
      }
    } while (++e != end);
    if (next == Vh()) next = crossing;
    if (next == Vh()) return false;
    at = next;
  }
  return true;
}

// Where two boundaries cross properly, the free space near the crossing is one wedge: rounding
// the crossing vertex moves the wedge's apex by an ulp but cannot join or split free space.
// That holds while every crossing vertex is isolated: no other vertex within a millionth of the
// mesh box's size (below that, near-coincident crossings and vertices could do either).
bool crossings_isolated(const Cdt& cdt, const std::vector<Vh>& inputs, const Box& box) {
  const double near = 1e-6 * std::max(box.max.x - box.min.x, box.max.y - box.min.y) / 2000;
  for (auto v = cdt.finite_vertices_begin(); v != cdt.finite_vertices_end(); ++v) {
    if (std::binary_search(inputs.begin(), inputs.end(), Vh(v))) continue;
    auto c = cdt.incident_vertices(v), end = c;
    do {
      if (cdt.is_infinite(c)) continue;
      if (std::hypot(c->point().x() - v->point().x(), c->point().y() - v->point().y()) < near)
        return false;
    } while (++c != end);
  }
  return true;
}

// Numbers the finite vertices and faces and copies them into the flat arrays.
void flatten(Cdt& cdt, Mesh& m) {
  int n = 0;
  for (auto v = cdt.finite_vertices_begin(); v != cdt.finite_vertices_end(); ++v) {
    v->info() = n++;
    m.pts.push_back(pt(v->point()));
  }
  cdt.infinite_vertex()->info() = -1;
  int f = 0;
  for (auto h = cdt.finite_faces_begin(); h != cdt.finite_faces_end(); ++h) h->info() = f++;
  for (auto h = cdt.all_faces_begin(); h != cdt.all_faces_end(); ++h)
    if (cdt.is_infinite(h)) h->info() = -1;
  m.fv.resize(f), m.fn.resize(f), m.fm.resize(f);
  m.free.assign(f, 0);
  for (auto h = cdt.finite_faces_begin(); h != cdt.finite_faces_end(); ++h)
    for (int k = 0; k < 3; ++k) {
      m.fv[h->info()][k] = h->vertex(k)->info();
      m.fn[h->info()][k] = h->neighbor(k)->info();
      m.fm[h->info()][k] = h->neighbor(k)->index(h);
    }
}

// A point strictly inside the triangle, if the centroid or a point near a vertex rounds to one.
std::optional<Point> interior_point(const Mesh& m, int f) {
  const Point &a = m.pts[m.fv[f][0]], &b = m.pts[m.fv[f][1]], &c = m.pts[m.fv[f][2]];
  const double w[4][3] = {
      {1 / 3.0, 1 / 3.0, 1 / 3.0}, {0.5, 0.25, 0.25}, {0.25, 0.5, 0.25}, {0.25, 0.25, 0.5}};
  for (const auto& wi : w) {
    Point p{wi[0] * a.x + wi[1] * b.x + wi[2] * c.x, wi[0] * a.y + wi[1] * b.y + wi[2] * c.y};
    if (orient(a, b, p) > 0 && orient(b, c, p) > 0 && orient(c, a, p) > 0) return p;
  }
  return std::nullopt;
}

// An exact point given as (x, y) / 3: the centroid of a triangle with double vertices.
struct Centroid {
  Rational x, y;
  Box hull;  // the triangle's bounding box, for cheap rejections
};

Centroid centroid(const Mesh& m, int f) {
  const Point &a = m.pts[m.fv[f][0]], &b = m.pts[m.fv[f][1]], &c = m.pts[m.fv[f][2]];
  Centroid g{(Rational(a.x) + b.x + c.x) / 3, (Rational(a.y) + b.y + c.y) / 3, {a, a}};
  for (const Point& p : {b, c}) {
    g.hull.min.x = std::min(g.hull.min.x, p.x), g.hull.min.y = std::min(g.hull.min.y, p.y);
    g.hull.max.x = std::max(g.hull.max.x, p.x), g.hull.max.y = std::max(g.hull.max.y, p.y);
  }
  return g;
}

// Strictly inside the ring, by exact ray crossings to the right; a point on the ring is not.
// Edges that cannot reach the triangle's box are rejected in doubles, the rest decided exactly.
bool strictly_inside(const std::vector<Point>& ring, const Centroid& p) {
  bool inside = false;
  for (size_t i = 0, j = ring.size() - 1; i < ring.size(); j = i++) {
    const Point &u = ring[j], &v = ring[i];
    if (std::max(u.y, v.y) < p.hull.min.y || std::min(u.y, v.y) > p.hull.max.y ||
        std::max(u.x, v.x) < p.hull.min.x)
      continue;
    const Rational cross =
        (Rational(v.x) - u.x) * (p.y - u.y) - (Rational(v.y) - u.y) * (p.x - u.x);
    const bool in_y = std::min(u.y, v.y) <= p.y && p.y <= std::max(u.y, v.y);
    const bool in_x = std::min(u.x, v.x) <= p.x && p.x <= std::max(u.x, v.x);
    if (cross == 0 && in_x && in_y) return false;
    if ((u.y > p.y) != (v.y > p.y) && ((v.y > u.y) ? cross > 0 : cross < 0)) inside = !inside;
  }
  return inside;
}

// point_is_free at the exact centroid of face f.
bool centroid_is_free(const Mesh& m, int f, const CSpace& cs) {
  const Centroid p = centroid(m, f);
  if (const auto& w = cs.workspace())
    if (p.x < w->min.x || p.x > w->max.x || p.y < w->min.y || p.y > w->max.y) return false;
  for (const Region& r : cs.regions()) {
    if (!strictly_inside(r.outer, p)) continue;
    bool in_hole = false;
    for (const auto& h : r.holes) in_hole = in_hole || strictly_inside(h, p);
    if (!in_hole) return false;
  }
  return true;
}

// Free or blocked for every face, one exact test per set of faces joined by unconstrained edges.
void classify(const Cdt& cdt, const CSpace& cs, Mesh& m) {
  const int nf = static_cast<int>(m.fv.size());
  std::vector<int> component(nf, -1), stack;
  std::vector<std::array<char, 3>> constrained(nf);
  for (auto h = cdt.finite_faces_begin(); h != cdt.finite_faces_end(); ++h)
    for (int k = 0; k < 3; ++k) constrained[h->info()][k] = h->is_constrained(k);
  for (int seed = 0; seed < nf; ++seed) {
    if (component[seed] >= 0) continue;
    std::vector<int> members;
    component[seed] = seed, stack.push_back(seed);
    while (!stack.empty()) {
      int f = stack.back();
      stack.pop_back();
      members.push_back(f);
      for (int k = 0; k < 3; ++k) {
        int g = m.fn[f][k];
        if (g >= 0 && !constrained[f][k] && component[g] < 0)
          component[g] = seed, stack.push_back(g);
      }
    }
    std::optional<Point> probe;
    for (int f : members)
      if ((probe = interior_point(m, f))) break;
    const char is_free = probe ? cs.point_is_free(*probe) : centroid_is_free(m, members[0], cs);
    for (int f : members) m.free[f] = is_free;
  }
}

// Corners: every vertex a blocked face touches (Polyanya's corners), the graph's nodes among them.
// Which of them a path may bend around is decided per arrival by the taut-side rule of the
// search; a region vertex that the ring's own orientation calls straight or reflex can still be
// where the free space bends once other regions and rounding have had their say.
void mark_corners(const Cdt& cdt, Mesh& m) {
  m.corner.assign(m.pts.size(), 0);
  for (auto h = cdt.finite_faces_begin(); h != cdt.finite_faces_end(); ++h)
    if (!m.free[h->info()])
      for (int k = 0; k < 3; ++k) m.corner[h->vertex(k)->info()] = 1;
}

// Constrained edges with a blocked face on both sides whose closed segment is free: the shared
// boundary of touching regions. Their ends become corners, so a path can run along them.
void find_pinches(const Cdt& cdt, const CSpace& cs, Mesh& m) {
  std::vector<std::vector<int>> adj(m.pts.size());
  for (auto h = cdt.finite_faces_begin(); h != cdt.finite_faces_end(); ++h) {
    const int f = h->info();
    if (m.free[f]) continue;
    for (int k = 0; k < 3; ++k) {
      const int g = h->neighbor(k)->info();
      if (!h->is_constrained(k) || (g >= 0 && (m.free[g] || g < f))) continue;
      const int a = m.fv[f][(k + 1) % 3], b = m.fv[f][(k + 2) % 3];
      if (!cs.segment_is_safe(m.pts[a], m.pts[b])) continue;
      adj[a].push_back(b), adj[b].push_back(a);
      m.corner[a] = m.corner[b] = 1;
    }
  }
  m.pinch_start.assign(m.pts.size() + 1, 0);
  for (size_t v = 0; v < adj.size(); ++v) {
    m.pinch_start[v] = static_cast<int>(m.pinch.size());
    m.pinch.insert(m.pinch.end(), adj[v].begin(), adj[v].end());
  }
  m.pinch_start[m.pts.size()] = static_cast<int>(m.pinch.size());
}

void build_fans(const Cdt& cdt, Mesh& m) {
  m.fan_start.assign(m.pts.size() + 1, 0);
  std::vector<Vh> by_index(m.pts.size());
  for (auto v = cdt.finite_vertices_begin(); v != cdt.finite_vertices_end(); ++v)
    by_index[v->info()] = v;
  for (size_t i = 0; i < m.pts.size(); ++i) {
    m.fan_start[i] = static_cast<int>(m.fan.size());
    if (!m.corner[i]) continue;
    auto c = cdt.incident_faces(by_index[i]), end = c;
    do m.fan.push_back(c->info() >= 0 && m.free[c->info()] ? c->info() : -1);
    while (++c != end);
  }
  m.fan_start[m.pts.size()] = static_cast<int>(m.fan.size());
}

// Union-find over faces and vertices: the pieces of free space no path leaves. Each step the
// search can take joins its two ends: a free edge, a corner to the free faces of its fan, a
// corridor between two vertices.
void find_pieces(Mesh& m) {
  const int nf = static_cast<int>(m.fv.size()), nv = static_cast<int>(m.pts.size());
  std::vector<int> up(nf + nv);
  std::iota(up.begin(), up.end(), 0);
  auto find = [&](int x) {
    while (up[x] != x) x = up[x] = up[up[x]];
    return x;
  };
  auto join = [&](int a, int b) { up[find(a)] = find(b); };
  for (int f = 0; f < nf; ++f)
    if (m.free[f])
      for (int g : m.fn[f])
        if (g >= 0) join(f, g);
  for (int v = 0; v < nv; ++v) {
    for (int k = m.fan_start[v]; k < m.fan_start[v + 1]; ++k)
      if (m.fan[k] >= 0) join(nf + v, m.fan[k]);
    for (int k = m.pinch_start[v]; k < m.pinch_start[v + 1]; ++k) join(nf + v, nf + m.pinch[k]);
  }
  m.piece.resize(nf + nv);
  for (int x = 0; x < nf + nv; ++x) m.piece[x] = find(x);
}

}  // namespace

Mesh build_mesh(const CSpace& cs) {
  Mesh m;
  if (cs.regions().empty()) return m;
  auto loc = std::make_shared<MeshLocator>();
  try {
    Cdt& cdt = loc->cdt;
    loc->box = mesh_box(cs);
    const Box& b = loc->box;
    for (const Point& p : {b.min, Point{b.max.x, b.min.y}, b.max, Point{b.min.x, b.max.y}})
      cdt.insert(K::Point_2(p.x, p.y));
    std::vector<const std::vector<Point>*> rings;
    for (const Region& r : cs.regions()) {
      rings.push_back(&r.outer);
      for (const auto& h : r.holes) rings.push_back(&h);
    }
    const std::vector<Point> box_ring =
        cs.workspace() ? std::vector<Point>{cs.workspace()->min,
                                            {cs.workspace()->max.x, cs.workspace()->min.y},
                                            cs.workspace()->max,
                                            {cs.workspace()->min.x, cs.workspace()->max.y}}
                       : std::vector<Point>{};
    if (cs.workspace()) rings.push_back(&box_ring);
    std::vector<std::vector<Vh>> handles;
    insert_rings(cdt, rings, handles);
    std::vector<Vh> workspace;
    if (cs.workspace()) workspace = handles.back(), handles.pop_back(), rings.pop_back();
    std::vector<Vh> inserted(workspace);
    for (const auto& h : handles) inserted.insert(inserted.end(), h.begin(), h.end());
    std::sort(inserted.begin(), inserted.end());
    inserted.erase(std::unique(inserted.begin(), inserted.end()), inserted.end());
    const std::size_t distinct = 4 + inserted.size();  // the box corners and every input vertex
    flatten(cdt, m);
    classify(cdt, cs, m);
    for (auto& row : m.fn)
      for (int& g : row)
        if (g >= 0 && !m.free[g]) g = -1;
    mark_corners(cdt, m);
    find_pinches(cdt, cs, m);
    build_fans(cdt, m);
    find_pieces(m);
    m.usable = true;
    // Exact when every boundary edge lies on the triangulation and crossings added no vertex.
    handles.push_back(workspace);
    const bool crossings = cdt.number_of_vertices() != distinct;
    bool edges_exact = true;
    for (const auto& ring : handles)
      for (size_t i = 0; edges_exact && i < ring.size(); ++i) {
        const Vh from = ring[i], to = ring[(i + 1) % ring.size()];
        edges_exact = from == to || exactly_inserted(cdt, from, to, inserted, crossings);
      }
    m.exact = edges_exact && !crossings;
    m.connectivity_exact = m.exact || (edges_exact && crossings_isolated(cdt, inserted, b));
  } catch (const std::exception&) {  // CGAL's failure handler throws; the graph answers instead
    return Mesh{};
  }
  m.locator = std::move(loc);
  m.cspace = &cs;
  return m;
}

namespace {

bool in_box(const Box& b, const Point& p) {
  return p.x > b.min.x && p.x < b.max.x && p.y > b.min.y && p.y < b.max.y;
}

MeshLocator::Key key_of(const Point& p) {
  MeshLocator::Key key{};
  std::memcpy(&key.x, &p.x, sizeof key.x), std::memcpy(&key.y, &p.y, sizeof key.y);
  return key;
}

// Where p lies, by CGAL's walk from `hint` (then the face the walk ended in); the caller holds
// the locator's mutex. The answer does not depend on the hint: a point on an edge or a vertex
// gets every free face around it, in face order.
MeshLocation walk_to(const Mesh& m, const Point& p, Fh& hint) {
  MeshLocation out;
  const Cdt& cdt = m.locator->cdt;
  Cdt::Locate_type lt;
  int li = 0;
  const Fh f = cdt.locate(K::Point_2(p.x, p.y), lt, li, hint);
  hint = f;
  auto add = [&](Fh h) {
    if (!cdt.is_infinite(h) && m.free[h->info()]) out.faces.push_back(h->info());
  };
  switch (lt) {
    case Cdt::VERTEX: {
      out.vertex = f->vertex(li)->info();
      auto c = cdt.incident_faces(f->vertex(li)), end = c;
      do add(c);
      while (++c != end);
      break;
    }
    case Cdt::EDGE:
      add(f), add(f->neighbor(li));
      break;
    case Cdt::FACE:
      add(f);
      break;
    default:
      out.outside = true;
  }
  std::sort(out.faces.begin(), out.faces.end());
  return out;
}

void remember(const MeshLocator& locator, const Point& p, const MeshLocation& at) {
  if (locator.known.size() >= MeshLocator::kKnownAtMost) locator.known.clear();
  locator.known.emplace(key_of(p), at);
}

}  // namespace

MeshLocation Mesh::locate(const Point& p) const {
  return std::move(locate_all({p}).front());
}

std::vector<MeshLocation> Mesh::locate_all(const std::vector<Point>& points) const {
  std::vector<MeshLocation> out(points.size());
  std::vector<std::size_t> unknown;
  std::lock_guard<std::mutex> lock(locator->mutex);
  for (std::size_t i = 0; i < points.size(); ++i) {
    if (!in_box(locator->box, points[i]))
      out[i].outside = true;
    else if (auto it = locator->known.find(key_of(points[i])); it != locator->known.end())
      out[i] = it->second;
    else
      unknown.push_back(i);
  }
  // In spatial order, each walk starting where the last ended: the first search to every object
  // walked 10,000 times from one corner of the triangulation (100 ms at uniform 10,000).
  std::vector<K::Point_2> at;
  for (std::size_t i : unknown) at.emplace_back(points[i].x, points[i].y);
  std::vector<std::size_t> order(unknown.size());
  std::iota(order.begin(), order.end(), 0);
  using Traits =
      CGAL::Spatial_sort_traits_adapter_2<K, CGAL::Pointer_property_map<K::Point_2>::type>;
  CGAL::spatial_sort(order.begin(), order.end(), Traits(CGAL::make_property_map(at)));
  Fh hint;
  for (std::size_t k : order) {
    const std::size_t i = unknown[k];
    out[i] = walk_to(*this, points[i], hint);
    remember(*locator, points[i], out[i]);
  }
  return out;
}

}  // namespace nanoplan::geometry
