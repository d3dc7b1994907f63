// Differential tests: the indexed query against brute force, the reduced visibility graph
// against the naive all-pairs graph, and answers unchanged by translation and rotation.
#include <nanoplan/geometry/cspace.hpp>
#include <nanoplan/geometry/paths.hpp>
#include <nanoplan/scenes/generate.hpp>

#include <gtest/gtest.h>

#include <random>

using namespace nanoplan;
using namespace nanoplan::geometry;

namespace {
Scene scene(const char* layout, int objects, int obstacles, std::uint64_t seed) {
  GenerateOptions g = default_generate_options();
  g.layout = layout, g.objects = objects, g.obstacles = obstacles, g.seed = seed;
  return generate_scene(g);
}

std::vector<ObstacleShape> obstacle_shapes(const Scene& s) {
  std::vector<ObstacleShape> shapes;
  for (const auto& o : s.obstacles) shapes.push_back({o.polygon, o.clearance});
  return shapes;
}
}  // namespace

TEST(Oracle, IndexedQueryAgreesWithBruteForceOnRandomSegments) {
  Scene s = scene("uniform", 40, 30, 7);
  CSpace cs(obstacle_shapes(s), default_cspace_options());
  std::mt19937_64 rng(11);
  std::uniform_real_distribution<double> u(-50, 900);
  int blocked = 0;
  for (int i = 0; i < 100000; ++i) {
    Point p{u(rng), u(rng)}, q{u(rng), u(rng)};
    bool fast = cs.segment_is_safe(p, q);
    ASSERT_EQ(fast, cs.segment_is_safe_brute_force(p, q))
        << p.x << "," << p.y << " " << q.x << "," << q.y;
    blocked += !fast;
  }
  EXPECT_GT(blocked, 10000);  // the scene is not trivially empty
  EXPECT_LT(blocked, 95000);
}

TEST(Oracle, IndexedQueryAgreesWithBruteForceOnAdversarialSegments) {
  // Endpoints on region vertices, on region edges, and on the lines through them.
  Scene s = scene("uniform", 20, 25, 3);
  s.obstacles.push_back(Obstacle{"grid", 0, {{100, 100}, {110, 100}, {110, 110}, {100, 110}}});
  s.obstacles.push_back(Obstacle{"grid2", 0, {{110, 100}, {120, 100}, {120, 110}, {110, 110}}});
  CSpace cs(obstacle_shapes(s), default_cspace_options());
  std::vector<Point> special;
  for (const auto& r : cs.regions()) {
    for (size_t i = 0; i < r.outer.size(); ++i) {
      const Point &a = r.outer[i], &b = r.outer[(i + 1) % r.outer.size()];
      special.push_back(a);
      special.push_back(
          Point{(a.x + b.x) / 2, (a.y + b.y) / 2});            // on (or a rounding off) the edge
      special.push_back(Point{2 * b.x - a.x, 2 * b.y - a.y});  // on the edge's line, beyond
    }
  }
  std::mt19937_64 rng(5);
  for (int i = 0; i < 10000; ++i) {
    const Point& p = special[rng() % special.size()];
    const Point& q = special[rng() % special.size()];
    ASSERT_EQ(cs.segment_is_safe(p, q), cs.segment_is_safe_brute_force(p, q))
        << p.x << "," << p.y << " " << q.x << "," << q.y;
  }
}

TEST(Oracle, ReducedVisibilityGraphFindsTheNaiveShortestPaths) {
  for (std::uint64_t seed = 1; seed <= 4; ++seed) {
    Scene s = scene(seed % 2 ? "uniform" : "cups", 6, 6, seed);
    CSpace cs(obstacle_shapes(s), default_cspace_options());
    VisibilityGraph g(cs);
    std::vector<Point> targets;
    for (const auto& o : s.objects) targets.push_back(o.at);
    for (const auto& d : s.destinations) {
      auto found = g.shortest_paths(d.at, targets);
      for (size_t k = 0; k < targets.size(); ++k) {
        auto naive = naive_shortest_path(cs, targets[k], d.at);
        ASSERT_EQ(found[k].has_value(), naive.has_value());
        if (!naive) continue;
        EXPECT_NEAR(found[k]->length, path_length(*naive), 1e-9 * (1 + found[k]->length))
            << "seed " << seed;
        EXPECT_TRUE(cs.path_is_safe(found[k]->path));
        EXPECT_EQ(found[k]->path.front(), targets[k]);
        EXPECT_EQ(found[k]->path.back(), d.at);
      }
    }
  }
}

TEST(Oracle, AnswersSurviveIntegerTranslationAndQuarterTurns) {
  Scene s = scene("uniform", 20, 12, 9);
  auto shapes = obstacle_shapes(s);
  CSpace base(shapes, default_cspace_options());
  auto moved = shapes;
  for (auto& sh : moved)
    for (auto& p : sh.polygon) p = Point{-p.y + 1024, p.x - 2048};  // exact in doubles
  CSpace turned(moved, default_cspace_options());
  std::mt19937_64 rng(2);
  std::uniform_real_distribution<double> u(0, 800);
  int differ = 0;
  for (int i = 0; i < 20000; ++i) {
    Point p{std::round(u(rng) * 8) / 8, std::round(u(rng) * 8) / 8},
        q{std::round(u(rng) * 8) / 8, std::round(u(rng) * 8) / 8};
    auto t = [](const Point& a) { return Point{-a.y + 1024, a.x - 2048}; };
    differ += base.segment_is_safe(p, q) != turned.segment_is_safe(t(p), t(q));
  }
  // The tangent-segment approximation is rebuilt from rotated normals; rounding may differ by an
  // ulp near a boundary, never more than a handful of grazing segments in 20000.
  EXPECT_LE(differ, 5);
}

TEST(Prm, FindsASafePathThroughTheCorridorReproducibly) {
  Scene s = scene("corridor", 6, -1, 4);
  CSpace cs(obstacle_shapes(s), default_cspace_options());
  std::vector<Point> targets;
  for (const auto& o : s.objects) targets.push_back(o.at);
  PrmOptions po = default_prm_options();
  auto a = prm_path(cs, s.destinations[0].at, targets, po);
  auto b = prm_path(cs, s.destinations[0].at, targets, po);
  ASSERT_TRUE(a.has_value());
  ASSERT_TRUE(b.has_value());
  EXPECT_TRUE(cs.path_is_safe(a->path));
  EXPECT_EQ(a->path.size(), b->path.size());
  EXPECT_EQ(a->length, b->length);
  po.max_samples = 1;
  po.initial_radius = 1e-3;
  EXPECT_FALSE(prm_path(cs, s.destinations[0].at, targets, po).has_value());  // gives up
}
