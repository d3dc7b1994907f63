// Differential tests of the navigation-mesh search against the reduced visibility graph it
// replaces (itself checked against the naive all-pairs graph in oracle_test): the same targets
// reached, the same lengths, every path exactly safe. Generated layouts and degenerate scenes,
// queries from objects, destinations, region vertices, edge midpoints and random points.
#include <nanoplan/geometry/cspace.hpp>
#include <nanoplan/geometry/paths.hpp>
#include <nanoplan/scenes/degenerate.hpp>
#include <nanoplan/scenes/generate.hpp>

#include "cspace_impl.hpp"
#include "mesh.hpp"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <random>

using namespace nanoplan;
using namespace nanoplan::geometry;

namespace {

CSpace cspace_of(const Scene& s) {
  std::vector<ObstacleShape> shapes;
  for (const auto& o : s.obstacles) shapes.push_back({o.polygon, o.clearance});
  CSpaceOptions co;
  co.max_arc_angle_deg = std::max(s.options.max_arc_angle_deg, 5.0);  // the graph is quadratic
  co.workspace = s.workspace;
  return CSpace(shapes, co);
}

// Query points: the scene's own, region vertices (paths through and along the boundary), edge
// midpoints, and uniform points over the regions' bounding box.
std::vector<Point> query_points(const Scene& s, const CSpace& cs, std::mt19937_64& rng) {
  std::vector<Point> pts;
  for (const auto& o : s.objects) pts.push_back(o.at);
  for (const auto& d : s.destinations) pts.push_back(d.at);
  Box b{{INFINITY, INFINITY}, {-INFINITY, -INFINITY}};
  std::vector<Point> boundary;
  for (const Region& r : cs.regions())
    for (size_t i = 0; i < r.outer.size(); ++i) {
      const Point &a = r.outer[i], &c = r.outer[(i + 1) % r.outer.size()];
      boundary.push_back(a), boundary.push_back(Point{(a.x + c.x) / 2, (a.y + c.y) / 2});
      b.min.x = std::min(b.min.x, a.x), b.min.y = std::min(b.min.y, a.y);
      b.max.x = std::max(b.max.x, a.x), b.max.y = std::max(b.max.y, a.y);
    }
  for (int k = 0; k < 6 && !boundary.empty(); ++k) pts.push_back(boundary[rng() % boundary.size()]);
  if (b.min.x <= b.max.x) {
    std::uniform_real_distribution<double> ux(b.min.x, b.max.x), uy(b.min.y, b.max.y);
    for (int k = 0; k < 6; ++k) pts.push_back(Point{ux(rng), uy(rng)});
  }
  return pts;
}

std::string coords(const Point& p) {
  char buf[64];
  std::snprintf(buf, sizeof buf, "%.17g %.17g", p.x, p.y);
  return buf;
}

// The same answer to the bit: every target reached or not alike, the same path and length.
void expect_same(const std::vector<std::optional<FoundPath>>& a,
                 const std::vector<std::optional<FoundPath>>& b, const std::string& what) {
  ASSERT_EQ(a.size(), b.size()) << what;
  for (size_t t = 0; t < a.size(); ++t) {
    ASSERT_EQ(a[t].has_value(), b[t].has_value()) << what << " target " << t;
    if (!a[t]) continue;
    EXPECT_EQ(a[t]->target, b[t]->target) << what;
    EXPECT_EQ(a[t]->path, b[t]->path) << what << " target " << t;
    EXPECT_EQ(a[t]->length, b[t]->length) << what << " target " << t;
  }
}

struct Tally {
  int compared = 0, reached = 0, meshes = 0, fallbacks = 0, better = 0;
};

// From a few sources to every query point: the mesh's answer against the graph's.
void compare(const Scene& s, std::mt19937_64& rng, Tally& tally, const std::string& what) {
  const CSpace cs = cspace_of(s);
  const VisibilityGraph g(cs);
  tally.meshes += g.has_mesh();
  const std::vector<Point> query = query_points(s, cs, rng);
  const std::vector<Point>& all = query;
  // The targets located once (prepare) answer every search as the targets given anew do.
  const TargetSet located = g.prepare(all);
  ASSERT_EQ(located.points(), all);
  for (int k = 0; k < 4 && !all.empty(); ++k) {
    const Point src = all[rng() % all.size()];
    // The last round asks for five targets: one guided search per target instead of one
    // search to all of them.
    const std::vector<Point> pts =
        k < 3 ? all
              : std::vector<Point>(all.begin(), all.begin() + std::min<size_t>(5, all.size()));
    const auto fast = g.shortest_paths(src, pts);
    const auto slow = g.shortest_paths_by_graph(src, pts);
    expect_same(fast, g.shortest_paths(src, k < 3 ? located : g.prepare(pts)), what + " prepared");
    for (size_t t = 0; t < pts.size(); ++t) {
      ++tally.compared;
      auto show = [](const std::optional<FoundPath>& p) {
        std::string text;
        if (p)
          for (const Point& q : p->path) text += " " + coords(q);
        return text;
      };
      const std::string detail = " graph:" + show(slow[t]) + " mesh:" + show(fast[t]);
      // The mesh reaches every target the graph reaches, never by a longer path; where the
      // graph's tangent and convexity tests miss a way (micro-edges a few ulps long), the mesh may
      // find a shorter or the only one: exactly safe all the same.
      ASSERT_TRUE(fast[t].has_value() || !slow[t].has_value()) << what << detail;
      if (!fast[t]) continue;
      ++tally.reached;
      ASSERT_LE(fast[t]->length, slow[t] ? slow[t]->length * (1 + 1e-9) : INFINITY)
          << what << detail;
      tally.better += !slow[t] || fast[t]->length < slow[t]->length * (1 - 1e-9);
      ASSERT_TRUE(cs.path_is_safe(fast[t]->path)) << what << detail;
      ASSERT_EQ(fast[t]->path.front(), pts[t]);
      ASSERT_EQ(fast[t]->path.back(), src);
    }
  }
  // Cut short to the nearest few (`max_targets`): no target left out is nearer than one found,
  // and the paths found are the full search's lengths.
  for (int k = 0; k < 2 && all.size() > 3; ++k) {
    const Point src = all[rng() % all.size()];
    const auto full = g.shortest_paths(src, all), few = g.shortest_paths(src, all, 3);
    expect_same(few, g.shortest_paths(src, located, 3), what + " prepared, nearest 3");
    double farthest = 0, nearest_left = INFINITY;
    size_t found = 0, reached = 0;
    for (size_t t = 0; t < all.size(); ++t) {
      reached += full[t].has_value();
      if (few[t]) {
        ++found, farthest = std::max(farthest, few[t]->length);
        ASSERT_TRUE(full[t]) << what;
        ASSERT_NEAR(few[t]->length, full[t]->length, 1e-9 * full[t]->length) << what;
      } else if (full[t]) {
        nearest_left = std::min(nearest_left, full[t]->length);
      }
    }
    ASSERT_EQ(found, std::min<size_t>(3, reached)) << what;
    ASSERT_LE(farthest, nearest_left * (1 + 1e-9)) << what;
  }
  tally.fallbacks += static_cast<int>(g.graph_fallbacks());
}

}  // namespace

TEST(MeshSearch, AgreesWithTheGraphOnGeneratedLayouts) {
  std::mt19937_64 rng(3);
  Tally tally;
  const char* layouts[] = {"uniform", "cups", "corridor", "wires", "discs", "lattice"};
  for (std::uint64_t seed = 1; seed <= 12; ++seed)
    for (const char* layout : layouts) {
      GenerateOptions o = default_generate_options();
      o.layout = layout, o.objects = 8, o.seed = seed;
      if (std::string(layout) == "uniform") o.obstacles = 12;
      compare(generate_scene(o), rng, tally, std::string(layout) + " " + std::to_string(seed));
    }
  std::printf("%d searches answered by the graph\n", tally.fallbacks);
  EXPECT_EQ(tally.meshes, 72);
  EXPECT_GT(tally.reached, tally.compared / 2);
  EXPECT_LT(tally.fallbacks, 72 * 3 / 10);  // the mesh answers almost every search
  EXPECT_EQ(tally.better, 0);               // and with the graph's own lengths
}

TEST(MeshSearch, AgreesWithTheGraphOnDegenerateScenes) {
  std::mt19937_64 rng(5);
  Tally tally;
#if defined(__SANITIZE_ADDRESS__)
  std::uint64_t seeds = 60;
#else
  std::uint64_t seeds = 400;
#endif
  // A longer run: NANOPLAN_MESH_SEEDS=100000 tests/mesh_search_test (NANOPLAN_MESH_FIRST=k
  // starts at seed k).
  std::uint64_t first = 1;
  if (const char* env = std::getenv("NANOPLAN_MESH_SEEDS")) seeds = std::strtoull(env, nullptr, 10);
  if (const char* env = std::getenv("NANOPLAN_MESH_FIRST")) first = std::strtoull(env, nullptr, 10);
  for (std::uint64_t seed = first; seed < first + seeds; ++seed)
    compare(degenerate_scene(seed), rng, tally, "degenerate " + std::to_string(seed));
  std::printf(
      "%d scenes with a mesh, %d searches answered by the graph, %d of %d reached, %d "
      "shorter than the graph's\n",
      tally.meshes, tally.fallbacks, tally.reached, tally.compared, tally.better);
  EXPECT_GT(tally.meshes, static_cast<int>(seeds) * 9 / 10);
  EXPECT_GT(tally.reached, tally.compared / 3);
  EXPECT_LT(tally.fallbacks, tally.meshes * 3);  // not every search falls back
  EXPECT_LT(tally.better, tally.reached / 100);  // shorter only in rare degenerate corners
}

// Targets located by one graph answer only that graph's searches: another graph's mesh numbers
// its faces otherwise. A default set was located by none.
TEST(MeshSearch, PreparedTargetsBelongToTheirGraph) {
  GenerateOptions o = default_generate_options();
  o.layout = "uniform", o.objects = 20, o.obstacles = 6, o.seed = 4;
  const Scene s = generate_scene(o);
  const CSpace cs = cspace_of(s);
  const VisibilityGraph g(cs), other(cs);
  std::vector<Point> objects;
  for (const auto& ob : s.objects) objects.push_back(ob.at);
  const TargetSet mine = g.prepare(objects);
  const Point from = s.destinations[0].at;
  EXPECT_THROW(other.shortest_paths(from, mine), std::invalid_argument);
  EXPECT_THROW(g.shortest_paths(from, TargetSet{}), std::invalid_argument);
  EXPECT_TRUE(TargetSet{}.points().empty());
  expect_same(g.shortest_paths(from, objects), g.shortest_paths(from, mine), "own graph");
}

// Degenerate seed 81647: two of its obstacles share a vertex and are offset by a subnormal
// clearance at 0.1 degree arcs. Near that vertex the triangulation gets faces no double lies
// strictly inside; they are classified at their exact centroid, so the mesh still answers. It
// used to be given up, leaving every search to the quadratic graph (27 s for this scene).
TEST(MeshSearch, ClassifiesFacesWithoutARepresentableInteriorPoint) {
  const std::vector<ObstacleShape> shapes{
      {{{77.5415604907382, -44.30562633950786},
        {69.73492743144547, -41.59204272154891},
        {69.56653833324457, -33.3289500265766},
        {64.57338466670217, -39.91495581433536},
        {56.66268142138634, -37.52166729461047},
        {61.383375803704716, -44.30562633950786},
        {56.66268142138633, -51.08958538440526},
        {64.57338466670217, -48.69629686468036},
        {69.56653833324457, -55.28230265243913},
        {69.65073288244562, -51.15075630495503},
        {69.73492743144547, -47.01920995746682}},
       1e-310},
      {{{116.16435579667046, -46.613938437655506},
        {117.93702220832193, -54.30091092380194},
        {112.16624196295282, -48.922250535803144},
        {106.39546171758371, -54.300910923801936},
        {108.16812812923519, -46.613938437655506},
        {100.62468147221462, -44.30562633950786},
        {108.16812812923519, -41.99731424136022},
        {106.39546171758371, -34.310341755213784},
        {112.16624196295282, -39.689002143212576},
        {117.93702220832193, -34.310341755213784},
        {117.05068399728665, -38.15382684405276},
        {116.16435579667046, -41.99731424136022},
        {123.70780245369103, -44.30562633950786}},
       0.0},
      {{{162.670691616106, -45.88460480880553},    {167.1738322047572, -51.72439841940208},
        {160.64079602405326, -48.30374017322549},  {160.33665487255496, -55.67184459264623},
        {157.53081554724594, -48.85211364076321},  {155.04625961613712, -51.57651228433074},
        {152.56170368053654, -54.300910923801936}, {154.79594461436503, -47.27313517146555},
        {147.48696470040477, -48.25307251275202},  {153.71585972961037, -44.30562633950786},
        {150.60141221490025, -42.331903253055124}, {147.48696470040477, -40.35818016626371},
        {154.79594461436503, -41.33811750755018},  {152.56170368053654, -34.310341755213784},
        {157.53081554724594, -39.75913903825251},  {158.9337352099779, -36.34927356234287},
        {160.33665487255496, -32.9394080863695},   {160.6407960240533, -40.30751250579023},
        {163.90731411440535, -38.597183382702134}, {167.1738322047572, -36.88685425961365},
        {162.670691616106, -42.7266478702102},     {169.87404441664387, -44.30562633950786}},
       7.694373660492138e-12},
      {{{69.56653833324457, -33.3289500265766},
        {69.73492743144547, -41.59204272154891},
        {68.49681640854278, -37.484011413963124}},
       1e-310}};
  CSpaceOptions co;
  co.max_arc_angle_deg = 0.1;
  const CSpace cs(shapes, co);
  const VisibilityGraph g(cs);
  ASSERT_TRUE(g.has_mesh());
  // From the scene's first object to its destinations and past the shared vertex.
  const Point from{81.97451444778551, 6.976591780247539};
  const std::vector<Point> targets{{186.81503083615652, -81.76795398214749},
                                   {215.0428447871981, -70.08019875448267},
                                   {69.6, -30},
                                   {60, -60}};
  const auto fast = g.shortest_paths(from, targets);
  EXPECT_EQ(g.graph_fallbacks(), 0u);
  // The graph's answer takes 26 s here; the searches above compare the two on many scenes.
  for (size_t t = 0; t < targets.size(); ++t) {
    ASSERT_TRUE(fast[t]) << t;
    EXPECT_TRUE(cs.path_is_safe(fast[t]->path)) << t;
    EXPECT_GE(fast[t]->length, std::hypot(targets[t].x - from.x, targets[t].y - from.y)) << t;
  }
}

// Degenerate seed 523309, found by the long soak run: the rounded crossings of its C-space lie
// closer together than the mesh can vouch for, and some destinations sit in pockets no object
// reaches. The mesh's answer used to be thrown away for the graph's, whose search from an
// object combs all 20,000 arc vertices of the free space (10 s a search, 51 s for the plan);
// the graph now proves each pocket apart from the pocket's side, and the mesh's answer stands.
TEST(MeshSearch, ProvesUnreachedTargetsApartFromTheirSide) {
  const Scene s = degenerate_scene(523309);
  std::vector<ObstacleShape> shapes;
  for (const auto& o : s.obstacles) shapes.push_back({o.polygon, o.clearance});
  CSpaceOptions co;
  co.max_arc_angle_deg = s.options.max_arc_angle_deg;
  co.workspace = s.workspace;
  const CSpace cs(shapes, co);
  const VisibilityGraph g(cs);
  ASSERT_TRUE(g.has_mesh());
  std::vector<Point> destinations;
  for (const auto& d : s.destinations) destinations.push_back(d.at);
  int unreached_free = 0;
  for (const auto& o : s.objects) {
    if (!cs.point_is_free(o.at)) continue;
    const auto found = g.shortest_paths(o.at, destinations);
    for (size_t k = 0; k < destinations.size(); ++k) {
      if (found[k]) {
        EXPECT_TRUE(cs.path_is_safe(found[k]->path));
      } else if (cs.point_is_free(destinations[k])) {
        // The graph's whole search from the object, unbounded, agrees (for the first few:
        // seconds each).
        if (++unreached_free <= 2) {
          EXPECT_FALSE(g.shortest_paths_by_graph(o.at, {destinations[k]})[0]);
        }
      }
    }
  }
  EXPECT_GT(unreached_free, 0);  // the case this scene stands for
  EXPECT_EQ(g.graph_fallbacks(), 0u);
}

// Degenerate seed 1863 (NANOPLAN_MESH_SEEDS=3000 NANOPLAN_MESH_FIRST=401): on its inexact mesh
// the path between these two points bent at a rounded crossing vertex, 1e-5 longer than the
// graph's straight segment. Bends whose neighbours see each other exactly are now dropped.
TEST(MeshSearch, PullsPathsTautOnAnInexactMesh) {
  const CSpace cs = cspace_of(degenerate_scene(1863));
  const VisibilityGraph g(cs);
  const Point source{-92.815531801196357, -72.902009891033316};
  const Point target{7.6977622960173333, 9.5705659776944749};
  const auto mesh = g.shortest_paths(source, {target});
  const auto graph = g.shortest_paths_by_graph(source, {target});
  ASSERT_TRUE(mesh[0] && graph[0]);
  EXPECT_TRUE(cs.path_is_safe(mesh[0]->path));
  EXPECT_LE(mesh[0]->length, graph[0]->length * (1 + 1e-12));
}

namespace {

// Where p lies by brute force over every face: the free faces whose closed triangle holds it
// (exact orientations; faces are counter-clockwise) and the mesh vertex at it.
MeshLocation brute_location(const Mesh& m, const Point& p) {
  MeshLocation at;
  for (size_t v = 0; v < m.pts.size() && at.vertex < 0; ++v)
    if (m.pts[v] == p) at.vertex = static_cast<int>(v);
  for (size_t f = 0; f < m.fv.size(); ++f) {
    if (!m.free[f]) continue;
    const Point &a = m.pts[m.fv[f][0]], &b = m.pts[m.fv[f][1]], &c = m.pts[m.fv[f][2]];
    if (orient(a, b, p) >= 0 && orient(b, c, p) >= 0 && orient(c, a, p) >= 0)
      at.faces.push_back(static_cast<int>(f));
  }
  return at;
}

}  // namespace

// Mesh::locate_all walks to the points it has not seen in spatial order, each walk starting
// where the last ended; locate walks from scratch. Both must give what brute force over every
// face gives, whatever the order and whatever was located before: generated and degenerate
// scenes, query points, mesh vertices and midpoints of mesh edges (some exactly on the edge).
TEST(MeshSearch, LocatesPointsAsBruteForceDoes) {
  std::mt19937_64 rng(9);
  int meshes = 0, compared = 0, on_vertices = 0, on_edges = 0;
  for (std::uint64_t seed = 1; seed <= 40; ++seed) {
    GenerateOptions o = default_generate_options();
    o.layout = seed % 2 ? "uniform" : "cups", o.objects = 12, o.seed = seed;
    const Scene s = seed <= 10 ? generate_scene(o) : degenerate_scene(seed);
    const CSpace cs = cspace_of(s);
    const Mesh m = build_mesh(cs);
    if (!m.usable || m.fv.empty()) continue;
    ++meshes;
    std::vector<Point> pts = query_points(s, cs, rng);
    // Faces that touch the corners of the mesh's box lie beyond what locate answers for.
    double lo_x = INFINITY, hi_x = -INFINITY;
    for (const Point& p : m.pts) lo_x = std::min(lo_x, p.x), hi_x = std::max(hi_x, p.x);
    for (int k = 0; k < 30; ++k) {
      const auto& t = m.fv[rng() % m.fv.size()];
      if (std::any_of(t.begin(), t.end(),
                      [&](int v) { return m.pts[v].x == lo_x || m.pts[v].x == hi_x; }))
        continue;
      const Point &a = m.pts[t[k % 3]], &b = m.pts[t[(k + 1) % 3]];
      pts.push_back(a), pts.push_back(Point{(a.x + b.x) / 2, (a.y + b.y) / 2});
    }
    std::shuffle(pts.begin(), pts.end(), rng);
    // A third located one at a time first: locate_all then meets known and unknown points.
    const size_t first = pts.size() / 3;
    std::vector<MeshLocation> single;
    for (size_t i = 0; i < first; ++i) single.push_back(m.locate(pts[i]));
    const std::vector<MeshLocation> all = m.locate_all(pts);
    ASSERT_EQ(all.size(), pts.size());
    for (size_t i = 0; i < pts.size(); ++i) {
      const MeshLocation expected = brute_location(m, pts[i]);
      const std::string what = "seed " + std::to_string(seed) + " at " + coords(pts[i]);
      EXPECT_FALSE(all[i].outside) << what;
      EXPECT_EQ(all[i].faces, expected.faces) << what;
      EXPECT_EQ(all[i].vertex, expected.vertex) << what;
      if (i < first) {
        EXPECT_EQ(single[i].faces, expected.faces) << what;
        EXPECT_EQ(single[i].vertex, expected.vertex) << what;
      }
      ++compared;
      on_vertices += expected.vertex >= 0;
      on_edges += expected.vertex < 0 && expected.faces.size() == 2;
    }
  }
  std::printf("%d meshes, %d points located, %d on vertices, %d on edges\n", meshes, compared,
              on_vertices, on_edges);
  EXPECT_GT(meshes, 30);
  EXPECT_GT(on_vertices, 100);  // the cases a walk's hint could change
  EXPECT_GT(on_edges, 20);
}
