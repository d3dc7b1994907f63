// Sequencing stays abstract: nodes, arcs, a travel function. Checked against naive versions.
#include <nanoplan/sequencing/precedence.hpp>

#include <gtest/gtest.h>

#include <algorithm>
#include <cstdint>
#include <random>

using namespace nanoplan::sequencing;

namespace {
bool respects(const PrecedenceGraph& g, const std::vector<int>& order) {
  std::vector<int> pos(g.nodes, -1);
  for (size_t i = 0; i < order.size(); ++i) pos[order[i]] = static_cast<int>(i);
  for (auto [a, b] : g.arcs)
    if (a != b && pos[a] >= pos[b]) return false;
  return true;
}
bool acyclic_without(const PrecedenceGraph& g, std::uint32_t removed) {
  PrecedenceGraph h{g.nodes, {}};
  for (auto [a, b] : g.arcs)
    if (!(removed >> a & 1u) && !(removed >> b & 1u)) h.arcs.push_back({a, b});
  std::vector<int> rank(g.nodes);
  for (int i = 0; i < g.nodes; ++i) rank[i] = i;
  return order_nearest_next(
             h, [](int, int) { return 0.0; }, rank, false)
      .ok;
}
}  // namespace

TEST(Sequencing, NearestNextPicksTheClosestReadyPushAndRespectsArcs) {
  // Pushes on a line at x = 0, 10, 20, 30; the tip starts at 31; 3 must precede 0.
  std::vector<double> start{0, 10, 20, 30}, end{1, 11, 21, 31};
  PrecedenceGraph g{4, {{3, 0}}};
  auto travel = [&](int from, int to) {
    return std::fabs((from < 0 ? 31.0 : end[from]) - start[to]);
  };
  auto r = order_nearest_next(g, travel, {0, 1, 2, 3}, true);
  ASSERT_TRUE(r.ok);
  EXPECT_EQ(r.order, (std::vector<int>{3, 2, 1, 0}));
  EXPECT_DOUBLE_EQ(order_travel(r.order, travel, true), 1 + 11 + 11 + 11);
  // Without a start the first push is the lowest rank that is ready; 0 is not ready.
  auto r2 = order_nearest_next(g, travel, {0, 1, 2, 3}, false);
  EXPECT_EQ(r2.order.front(), 1);
}

TEST(Sequencing, RandomDagsAreOrderedConsistently) {
  std::mt19937_64 rng(6);
  for (int t = 0; t < 300; ++t) {
    int n = 1 + static_cast<int>(rng() % 30);
    std::vector<int> perm(n);
    for (int i = 0; i < n; ++i) perm[i] = i;
    std::shuffle(perm.begin(), perm.end(), rng);
    PrecedenceGraph g{n, {}};
    for (int k = 0; k < 2 * n; ++k) {
      int a = static_cast<int>(rng() % n), b = static_cast<int>(rng() % n);
      if (a < b) g.arcs.push_back({perm[a], perm[b]});
    }
    std::vector<double> x(n);
    for (auto& v : x) v = static_cast<double>(rng() % 100);
    auto travel = [&](int from, int to) { return std::fabs((from < 0 ? 0.0 : x[from]) - x[to]); };
    std::vector<int> rank(n);
    for (int i = 0; i < n; ++i) rank[i] = i;
    auto r = order_nearest_next(g, travel, rank, true);
    ASSERT_TRUE(r.ok);
    ASSERT_EQ(static_cast<int>(r.order.size()), n);
    EXPECT_TRUE(respects(g, r.order));
    EXPECT_TRUE(cyclic_components(g).empty());
  }
}

TEST(Sequencing, CyclesAreReportedWithTheirNodes) {
  PrecedenceGraph g{5, {{0, 1}, {1, 2}, {2, 0}, {3, 4}, {2, 3}}};
  std::vector<int> rank{0, 1, 2, 3, 4};
  auto r = order_nearest_next(
      g, [](int, int) { return 1.0; }, rank, false);
  ASSERT_FALSE(r.ok);
  std::vector<int> cyc = r.cycle;
  std::sort(cyc.begin(), cyc.end());
  EXPECT_EQ(cyc, (std::vector<int>{0, 1, 2}));
  auto comps = cyclic_components(g);
  ASSERT_EQ(comps.size(), 1u);
  EXPECT_EQ(comps[0], (std::vector<int>{0, 1, 2}));
  EXPECT_EQ(feedback_vertex_set(g, comps[0]).size(), 1u);
}

TEST(Sequencing, ExactFeedbackVertexSetIsMinimumByBruteForce) {
  std::mt19937_64 rng(8);
  for (int t = 0; t < 60; ++t) {
    int n = 3 + static_cast<int>(rng() % 8);
    PrecedenceGraph g{n, {}};
    for (int k = 0; k < 3 * n; ++k)
      g.arcs.push_back({static_cast<int>(rng() % n), static_cast<int>(rng() % n)});
    for (const auto& comp : cyclic_components(g)) {
      auto fvs = feedback_vertex_set(g, comp);
      std::uint32_t mask = 0;
      for (int v : fvs) mask |= 1u << v;
      EXPECT_TRUE(acyclic_without(g, mask));
      // No smaller subset of the component breaks all its cycles.
      int best = 99;
      for (std::uint32_t sub = 0; sub < (1u << comp.size()); ++sub) {
        std::uint32_t m = 0;
        for (size_t i = 0; i < comp.size(); ++i)
          if (sub >> i & 1u) m |= 1u << comp[i];
        PrecedenceGraph h{n, {}};
        for (auto [a, b] : g.arcs) {
          bool in =
              std::count(comp.begin(), comp.end(), a) && std::count(comp.begin(), comp.end(), b);
          if (in) h.arcs.push_back({a, b});
        }
        if (acyclic_without(h, m)) best = std::min(best, __builtin_popcount(sub));
      }
      EXPECT_EQ(static_cast<int>(fvs.size()), best);
      // The greedy fallback (exact_limit 0) still breaks every cycle.
      auto greedy = feedback_vertex_set(g, comp, 0);
      std::uint32_t gm = 0;
      for (int v : greedy) gm |= 1u << v;
      PrecedenceGraph h{n, {}};
      for (auto [a, b] : g.arcs)
        if (std::count(comp.begin(), comp.end(), a) && std::count(comp.begin(), comp.end(), b))
          h.arcs.push_back({a, b});
      EXPECT_TRUE(acyclic_without(h, gm));
    }
  }
}
