// Assignment stage: the Hungarian solver over the four instance families, square and n = 2d.
#include "instances.hpp"

#include <benchmark/benchmark.h>

using namespace nanoplan;

static void BM_Assignment(benchmark::State& state) {
  auto family = static_cast<bench::Family>(state.range(0));
  auto rows = static_cast<std::size_t>(state.range(1)),
       cols = static_cast<std::size_t>(state.range(2));
  auto m = bench::assignment_instance(family, rows, cols, 7);
  for (auto _ : state) {
    auto a = matching::solve_assignment(m);
    benchmark::DoNotOptimize(a.cost);
  }
  state.SetLabel(std::string(bench::family_name(family)) + " " + std::to_string(rows) + "x" +
                 std::to_string(cols));
}

static void Sizes(benchmark::internal::Benchmark* b) {
  for (int f = 0; f < 4; ++f)
    for (int n : {100, 500, 1000, 2000, 5000}) {
      b->Args({f, n, n});
      if (n <= 2500) b->Args({f, n, 2 * n});
    }
}
BENCHMARK(BM_Assignment)->Apply(Sizes)->Unit(benchmark::kMillisecond)->MinTime(0.05);
BENCHMARK_MAIN();
