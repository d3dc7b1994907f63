// Differential tests of the navigation-mesh search against the reduced visibility graph it
// replaces (itself checked against the naive all-pairs graph in oracle_test): the same targets
// reached, the same lengths, every path exactly safe. Generated layouts and degenerate scenes,
// queries from objects, destinations, region vertices, edge midpoints and random points.
#include <nanoplan/geometry/cspace.hpp>
#include <nanoplan/geometry/paths.hpp>
#include <nanoplan/scenes/degenerate.hpp>
#include <nanoplan/scenes/generate.hpp>

#include <gtest/gtest.h>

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
  for (int k = 0; k < 4 && !all.empty(); ++k) {
    const Point src = all[rng() % all.size()];
    // The last round asks for five targets: one guided search per target instead of one
    // search to all of them.
    const std::vector<Point> pts =
        k < 3 ? all
              : std::vector<Point>(all.begin(), all.begin() + std::min<size_t>(5, all.size()));
    const auto fast = g.shortest_paths(src, pts);
    const auto slow = g.shortest_paths_by_graph(src, pts);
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
