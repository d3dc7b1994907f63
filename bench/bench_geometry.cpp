// Geometry stage: C-space construction, safe-segment queries, visibility graph and Dijkstra.
#include <nanoplan/geometry/cspace.hpp>
#include <nanoplan/geometry/paths.hpp>
#include <nanoplan/io/json.hpp>
#include <nanoplan/planner/planner.hpp>
#include <nanoplan/scenes/degenerate.hpp>
#include <nanoplan/scenes/generate.hpp>

#include <benchmark/benchmark.h>

#include <random>

using namespace nanoplan;

static Scene uniform_scene(int obstacles) {
  GenerateOptions g = default_generate_options();
  g.objects = 200, g.obstacles = obstacles, g.seed = 3;
  g.size = 100.0 * std::sqrt(double(obstacles)) * 3;
  return generate_scene(g);
}

static void BM_CSpace(benchmark::State& state) {
  Scene s = uniform_scene(static_cast<int>(state.range(0)));
  auto shapes = obstacle_shapes(s);
  for (auto _ : state) {
    geometry::CSpace cs(shapes, geometry::default_cspace_options());
    benchmark::DoNotOptimize(cs.edge_count());
  }
}
BENCHMARK(BM_CSpace)->Arg(100)->Arg(1000)->Unit(benchmark::kMillisecond);

static void BM_SafeSegmentQueries(benchmark::State& state) {
  Scene s = uniform_scene(static_cast<int>(state.range(0)));
  geometry::CSpace cs(obstacle_shapes(s), geometry::default_cspace_options());
  std::vector<Point> pts;
  for (const auto& o : s.objects) pts.push_back(o.at);
  for (const auto& d : s.destinations) pts.push_back(d.at);
  std::mt19937_64 rng(5);
  const int queries = 1000000;
  std::vector<std::pair<int, int>> pairs(queries);
  for (auto& p : pairs)
    p = {static_cast<int>(rng() % pts.size()), static_cast<int>(rng() % pts.size())};
  for (auto _ : state) {
    long safe = 0;
    for (auto [a, b] : pairs) safe += cs.segment_is_safe(pts[a], pts[b]);
    benchmark::DoNotOptimize(safe);
  }
  state.SetItemsProcessed(state.iterations() * queries);
}
BENCHMARK(BM_SafeSegmentQueries)->Arg(100)->Arg(1000)->Unit(benchmark::kMillisecond)->Iterations(1);

static void BM_VisibilityGraphAllEdges(benchmark::State& state) {
  Scene s = uniform_scene(static_cast<int>(state.range(0)));
  geometry::CSpace cs(obstacle_shapes(s), geometry::default_cspace_options());
  for (auto _ : state) {
    geometry::VisibilityGraph g(cs);
    auto e = g.all_edges();
    state.counters["nodes"] = static_cast<double>(g.node_count());
    state.counters["edges"] = static_cast<double>(e.size());
  }
}
BENCHMARK(BM_VisibilityGraphAllEdges)
    ->Arg(100)
    ->Arg(500)
    ->Unit(benchmark::kMillisecond)
    ->Iterations(1);

static void BM_Dijkstra(benchmark::State& state) {
  Scene s = uniform_scene(static_cast<int>(state.range(0)));
  geometry::CSpace cs(obstacle_shapes(s), geometry::default_cspace_options());
  geometry::VisibilityGraph g(cs);
  std::vector<Point> targets;
  for (const auto& o : s.objects) targets.push_back(o.at);
  for (auto _ : state) {
    auto r = g.shortest_paths(s.destinations[0].at, targets);
    benchmark::DoNotOptimize(r.size());
  }
  state.counters["nodes"] = static_cast<double>(g.node_count());
}
BENCHMARK(BM_Dijkstra)->Arg(100)->Arg(1000)->Unit(benchmark::kMillisecond);

// The issue-14 query benchmark: on the obstacles of a scene, the preparation after the C-space
// (VisibilityGraph: nodes and navigation mesh) plus 50 shortest paths between random
// object/destination pairs, through the public API. Arg 0: the reference scene
// uniform-1000x1000-100obs; arg N > 0: a generated uniform scene with N obstacles.
static Scene query_scene(int obstacles) {
  if (obstacles == 0)
    return io::read_scene_file(NANOPLAN_SOURCE_DIR
                               "/tests/data/reference/uniform-1000x1000-100obs.json");
  GenerateOptions g = default_generate_options();
  g.objects = 1000, g.obstacles = obstacles, g.seed = 3;
  g.size = 100.0 * std::sqrt(double(obstacles));
  return generate_scene(g);
}

static std::vector<std::pair<Point, Point>> query_pairs(const Scene& s, int count) {
  std::mt19937_64 rng(7);
  std::vector<std::pair<Point, Point>> pairs;
  for (int k = 0; k < count; ++k)
    pairs.push_back(
        {s.objects[rng() % s.objects.size()].at, s.destinations[rng() % s.destinations.size()].at});
  return pairs;
}

static void BM_PrepareAnd50ShortestPaths(benchmark::State& state) {
  const Scene s = query_scene(static_cast<int>(state.range(0)));
  const geometry::CSpace cs(obstacle_shapes(s), geometry::default_cspace_options());
  const auto pairs = query_pairs(s, 50);
  double length = 0;
  for (auto _ : state) {
    geometry::VisibilityGraph g(cs);
    for (const auto& [from, to] : pairs)
      if (auto p = g.shortest_paths(from, {to}, 1)[0]) length += p->length;
    state.counters["fallbacks"] = static_cast<double>(g.graph_fallbacks());
    state.counters["nodes"] = static_cast<double>(g.node_count());
  }
  benchmark::DoNotOptimize(length);
}
BENCHMARK(BM_PrepareAnd50ShortestPaths)->Arg(0)->Arg(1000)->Unit(benchmark::kMillisecond);

static void BM_Prepare(benchmark::State& state) {
  const Scene s = query_scene(static_cast<int>(state.range(0)));
  const geometry::CSpace cs(obstacle_shapes(s), geometry::default_cspace_options());
  for (auto _ : state) {
    geometry::VisibilityGraph g(cs);
    benchmark::DoNotOptimize(g.node_count());
  }
}
BENCHMARK(BM_Prepare)->Arg(0)->Arg(1000)->Unit(benchmark::kMillisecond);

// One shortest path after the preparation (the per-query cost the issue bounds at 5 ms for
// 1,000 obstacles), averaged over 50 random pairs.
static void BM_OneShortestPath(benchmark::State& state) {
  const Scene s = query_scene(static_cast<int>(state.range(0)));
  const geometry::CSpace cs(obstacle_shapes(s), geometry::default_cspace_options());
  const geometry::VisibilityGraph g(cs);
  const auto pairs = query_pairs(s, 50);
  size_t k = 0;
  for (auto _ : state) {
    const auto& [from, to] = pairs[k++ % pairs.size()];
    benchmark::DoNotOptimize(g.shortest_paths(from, {to}, 1));
  }
}
BENCHMARK(BM_OneShortestPath)->Arg(0)->Arg(1000)->Unit(benchmark::kMillisecond);

static void BM_CSpaceOfScene(benchmark::State& state) {
  const Scene s = query_scene(static_cast<int>(state.range(0)));
  const auto shapes = obstacle_shapes(s);
  for (auto _ : state) {
    geometry::CSpace cs(shapes, geometry::default_cspace_options());
    benchmark::DoNotOptimize(cs.edge_count());
  }
}
BENCHMARK(BM_CSpaceOfScene)->Arg(0)->Arg(1000)->Unit(benchmark::kMillisecond);
// Issue 12's slow class: the degenerate scene of seed 994970, combs whose every corner is an arc
// of 0.1° steps (42,664 C-space edges); its two guided searches turned at 44,000 arc vertices.
// Planned whole, with the path-finding stage reported on its own.
static void BM_PlanFineArcs(benchmark::State& state) {
  const Scene s = degenerate_scene(994970);
  for (auto _ : state) {
    const Plan p = plan_scene(s, s.options);
    state.counters["path_finding_ms"] = p.stats.path_finding_ms;
  }
}
BENCHMARK(BM_PlanFineArcs)->Unit(benchmark::kMillisecond)->Iterations(1);

BENCHMARK_MAIN();
