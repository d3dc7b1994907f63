// Sequencing stays abstract: nodes, arcs, a travel function. Checked against naive versions.
#include <nanoplan/sequencing/precedence.hpp>
#include <nanoplan/sequencing/travel.hpp>

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <random>
#include <stdexcept>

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
// A graph of 1 to `most` nodes with fewer than `per_node` times as many random arcs, repeats
// and self-arcs among them.
PrecedenceGraph random_graph(std::mt19937_64& rng, int most, int per_node) {
  const int n = 1 + static_cast<int>(rng() % static_cast<unsigned>(most));
  PrecedenceGraph g{n, {}};
  const int arcs = static_cast<int>(rng() % static_cast<unsigned>(per_node * n));
  for (int k = 0; k < arcs; ++k)
    g.arcs.push_back({static_cast<int>(rng() % n), static_cast<int>(rng() % n)});
  return g;
}

// arcs[a][b] is 1 when the graph has an arc from a to b.
std::vector<std::vector<char>> arc_matrix(const PrecedenceGraph& g) {
  std::vector<std::vector<char>> arcs(g.nodes, std::vector<char>(g.nodes, 0));
  for (auto [a, b] : g.arcs) arcs[a][b] = 1;
  return arcs;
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

namespace {

// The greedy as it first was: after each removal, the components of the whole graph again.
std::vector<int> naive_greedy_fvs(const PrecedenceGraph& g, const std::vector<int>& component) {
  std::vector<int> local(g.nodes, -1);
  for (size_t i = 0; i < component.size(); ++i) local[component[i]] = static_cast<int>(i);
  std::vector<int> removed;
  std::vector<char> gone(g.nodes, 0);
  while (true) {
    PrecedenceGraph sub{g.nodes, {}};
    for (auto [a, b] : g.arcs)
      if (local[a] >= 0 && local[b] >= 0 && !gone[a] && !gone[b]) sub.arcs.push_back({a, b});
    auto comps = cyclic_components(sub);
    if (comps.empty()) break;
    std::vector<long> in(g.nodes, 0), out(g.nodes, 0);
    for (auto [a, b] : sub.arcs) ++out[a], ++in[b];
    int best = -1;
    long best_score = -1;
    for (const auto& c : comps)
      for (int v : c)
        if (in[v] * out[v] > best_score) best_score = in[v] * out[v], best = v;
    gone[best] = 1;
    removed.push_back(best);
  }
  std::sort(removed.begin(), removed.end());
  return removed;
}

}  // namespace

// The greedy feedback vertex set searches again only the component a removal splits: the very
// set the naive greedy (every component again after each removal) picks, ties and all, on
// random graphs sparse and dense, with repeated arcs and loops, for each cyclic component, for
// their union given unsorted and with a node twice, and for a set that is not a component.
TEST(Sequencing, GreedyFeedbackVertexSetIsTheNaiveGreedys) {
  std::mt19937_64 rng(21);
  int compared = 0, large = 0;
  for (int t = 0; t < 300; ++t) {
    const int n = 2 + static_cast<int>(rng() % (t < 200 ? 40 : 400));
    const int arcs = static_cast<int>(rng() % (4 * n)) + n / 2;
    PrecedenceGraph g{n, {}};
    for (int k = 0; k < arcs; ++k) {
      const int a = static_cast<int>(rng() % n);
      const int b = rng() % 8 == 0 ? a : static_cast<int>(rng() % n);  // some loops
      g.arcs.push_back({a, b});
      if (rng() % 10 == 0) g.arcs.push_back({a, b});  // and repeats
    }
    const auto comps = cyclic_components(g);
    std::vector<std::vector<int>> sets(comps.begin(), comps.end());
    std::vector<int> every;
    for (const auto& c : comps) every.insert(every.end(), c.begin(), c.end());
    if (!every.empty()) {
      std::shuffle(every.begin(), every.end(), rng);
      every.push_back(every.front());
      sets.push_back(every);
    }
    std::vector<int> some;  // not a component: every other node
    for (int v = 0; v < n; v += 2) some.push_back(v);
    sets.push_back(some);
    for (const auto& set : sets) {
      const auto fast = feedback_vertex_set(g, set, 0), naive = naive_greedy_fvs(g, set);
      ASSERT_EQ(fast, naive) << "graph " << t << ", " << set.size() << " nodes";
      ++compared, large += fast.size() >= 10;
    }
  }
  EXPECT_GT(compared, 600);
  EXPECT_GT(large, 50);  // sets where the greedy removes many nodes one after another
}

namespace {
// A random travel problem: sites clustered, repeated, on a line or spread over `scale`, with a
// robot start (sometimes far outside the sites) or none, and random arcs, cycles included.
TravelProblem random_travel_problem(std::mt19937_64& rng, int n, double scale) {
  std::uniform_real_distribution<double> u(-scale, scale);
  TravelProblem p;
  const int shape = static_cast<int>(rng() % 4);
  for (int i = 0; i < n; ++i) {
    auto site = [&]() -> nanoplan::matching::Site {
      if (shape == 0 && !p.starts.empty() && rng() % 2) return p.starts[rng() % p.starts.size()];
      if (shape == 1) return {u(rng), 0.5 * scale};           // one line: a thin box
      if (shape == 2) return {u(rng) * 1e-3, u(rng) * 1e-3};  // a cluster in a wide problem
      return {u(rng), u(rng)};
    };
    p.starts.push_back(site());
    p.ends.push_back(rng() % 3 ? site() : nanoplan::matching::Site{u(rng) * 50, u(rng) * 50});
  }
  if (rng() % 3) p.robot_start = nanoplan::matching::Site{u(rng) * (rng() % 2 ? 1 : 40), u(rng)};
  p.precedence.nodes = n;
  const int arcs = static_cast<int>(rng() % (2 * n + 1));
  for (int k = 0; k < arcs; ++k) {
    const int a = static_cast<int>(rng() % n), b = static_cast<int>(rng() % n);
    if (a < b || rng() % 40 == 0) p.precedence.arcs.push_back({a, b});
  }
  return p;
}
}  // namespace

// The grid version against the scan over every ready push with the same travel (std::hypot):
// the same order, or the same cycle.
TEST(Sequencing, NearestNextOverAGridIsTheScanOverEveryReadyPush) {
  std::mt19937_64 rng(15);
  for (int t = 0; t < 400; ++t) {
    const int n = 1 + static_cast<int>(rng() % (t < 300 ? 40 : 900));
    const double scale = std::ldexp(1.0, static_cast<int>(rng() % 120) - 60);
    const TravelProblem p = random_travel_problem(rng, n, scale);
    std::vector<int> rank(n);
    for (int i = 0; i < n; ++i) rank[i] = 3 * i;
    std::shuffle(rank.begin(), rank.end(), rng);
    auto travel = [&](int from, int to) {
      const auto& a = from < 0 ? *p.robot_start : p.ends[from];
      return std::hypot(a.x - p.starts[to].x, a.y - p.starts[to].y);
    };
    const OrderResult scan =
        order_nearest_next(p.precedence, travel, rank, p.robot_start.has_value());
    const OrderResult grid = order_nearest_next(p, rank);
    ASSERT_EQ(grid.ok, scan.ok) << "trial " << t;
    EXPECT_EQ(grid.order, scan.order) << "trial " << t;
    EXPECT_EQ(grid.cycle, scan.cycle) << "trial " << t;
  }
}

TEST(Sequencing, NearestNextChecksItsRanks) {
  TravelProblem p;
  p.starts = p.ends = {{0, 0}, {1, 0}};
  p.precedence.nodes = 2;
  EXPECT_THROW(order_nearest_next(p, {0, 0}), std::invalid_argument);
  EXPECT_THROW(order_nearest_next(p, {0}), std::invalid_argument);
  auto travel = [](int, int) { return 1.0; };
  EXPECT_THROW(order_nearest_next(p.precedence, travel, {4, 4}, false), std::invalid_argument);
  EXPECT_EQ(order_nearest_next(p, {1, 0}).order, (std::vector<int>{1, 0}));
}

// Components against reachability by brute force: i and j share one exactly when each reaches
// the other; a component is listed when it holds two or more nodes (a self-arc is no cycle).
TEST(Sequencing, CyclicComponentsAreMutualReachabilityByBruteForce) {
  std::mt19937_64 rng(16);
  for (int t = 0; t < 200; ++t) {
    const PrecedenceGraph g = random_graph(rng, 25, 3);
    const int n = g.nodes;
    std::vector<std::vector<char>> reach = arc_matrix(g);
    for (int i = 0; i < n; ++i) reach[i][i] = 1;
    for (int k = 0; k < n; ++k)
      for (int i = 0; i < n; ++i)
        for (int j = 0; j < n; ++j)
          if (reach[i][k] && reach[k][j]) reach[i][j] = 1;
    std::vector<std::vector<int>> expected;
    std::vector<char> listed(n, 0);
    for (int i = 0; i < n; ++i) {
      if (listed[i]) continue;
      std::vector<int> comp;
      for (int j = 0; j < n; ++j)
        if (reach[i][j] && reach[j][i]) comp.push_back(j), listed[j] = 1;
      if (comp.size() > 1) expected.push_back(comp);
    }
    std::sort(expected.begin(), expected.end());
    EXPECT_EQ(cyclic_components(g), expected) << "trial " << t;
  }
}

// Two-cycles against the arc set: every pair with arcs both ways once, in increasing order,
// whatever the repeats and self-arcs.
TEST(Sequencing, TwoCyclesAreThePairsWithArcsBothWays) {
  std::mt19937_64 rng(23);
  for (int t = 0; t < 200; ++t) {
    const PrecedenceGraph g = random_graph(rng, 20, 4);
    const std::vector<std::vector<char>> arc = arc_matrix(g);
    std::vector<std::pair<int, int>> expected;
    for (int i = 0; i < g.nodes; ++i)
      for (int j = i + 1; j < g.nodes; ++j)
        if (arc[i][j] && arc[j][i]) expected.push_back({i, j});
    EXPECT_EQ(two_cycles(g), expected) << "trial " << t;
  }
}
