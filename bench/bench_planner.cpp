// End to end: nanoplan generate scenes of growing size through the whole planner.
#include <nanoplan/model/names.hpp>
#include <nanoplan/planner/planner.hpp>
#include <nanoplan/scenes/generate.hpp>

#include <benchmark/benchmark.h>

#include <cmath>

using namespace nanoplan;

static void BM_PlanEndToEnd(benchmark::State& state) {
  static const char* layouts[] = {"uniform", "lattice", "cups", "corridor"};
  GenerateOptions g = default_generate_options();
  g.layout = layouts[state.range(0)];
  g.objects = static_cast<int>(state.range(1));
  g.obstacles = g.layout == "uniform" ? std::max(10, g.objects / 10) : -1;
  if (g.layout == "lattice") g.destinations = g.objects / 3;
  if (g.layout == "cups") g.obstacles = std::max(4, g.objects / 10);
  g.seed = 11;
  Scene s = generate_scene(g);
  Plan last;
  for (auto _ : state) last = plan_scene(s);
  for_each_stat(last.stats, [&state](const char* name, double value, bool is_count) {
    if (!is_count && std::string(name).find("_ms") != std::string::npos)
      state.counters[name] = value;
  });
  state.counters["ok"] = last.status == PlanStatus::Ok;
  state.SetLabel(g.layout + " " + std::to_string(g.objects));
}

// The sizes the scale issue's exponents are fitted over: uniform and cups to 10,000 objects,
// lattice and the corridor (whose single gap makes every push a detour) to 5,000.
static void Sizes(benchmark::internal::Benchmark* b) {
  const int largest[] = {10000, 5000, 10000, 5000};
  for (int layout = 0; layout < 4; ++layout)
    for (int n : {50, 100, 200, 500, 1000, 2000, 5000, 10000})
      if (n <= largest[layout]) b->Args({layout, n});
}
BENCHMARK(BM_PlanEndToEnd)->Apply(Sizes)->Unit(benchmark::kMillisecond)->Iterations(1);
BENCHMARK_MAIN();
