// Geometry stage: C-space construction, safe-segment queries, visibility graph and Dijkstra.
#include <nanoplan/geometry/cspace.hpp>
#include <nanoplan/geometry/paths.hpp>
#include <nanoplan/planner/planner.hpp>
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
BENCHMARK_MAIN();
