// The sparse solver against the dense one (the oracle): the same optimum and matched count on
// random rectangular instances with absent edges, in both modes, cold and after every warm edit,
// and a certificate checked against every edge.
#include <nanoplan/matching/hungarian.hpp>
#include <nanoplan/matching/sparse.hpp>

#include <gtest/gtest.h>

#include <algorithm>
#include <atomic>
#include <cmath>
#include <functional>
#include <random>

using namespace nanoplan::matching;

namespace {

CostMatrix random_matrix(std::mt19937_64& rng, std::size_t r, std::size_t c, int absent_percent,
                         int max_cost) {
  CostMatrix m{r, c, std::vector<double>(r * c)};
  for (auto& x : m.cost) {
    x = static_cast<double>(rng() % static_cast<unsigned>(max_cost + 1));
    if (static_cast<int>(rng() % 100) < absent_percent) x = kForbidden;
  }
  return m;
}

SparseAssignment sparse_of(const CostMatrix& m, AssignmentMode mode) {
  SparseAssignment s(m.rows, m.cols, mode);
  for (std::size_t r = 0; r < m.rows; ++r)
    for (std::size_t c = 0; c < m.cols; ++c)
      if (m.at(r, c) != kForbidden) s.set_cost(r, c, m.at(r, c));
  return s;
}

// Dual feasibility on every edge, tightness on the matched ones, v <= 0 and free columns at 0.
void check_certificate(const CostMatrix& m, const Assignment& a) {
  for (std::size_t r = 0; r < m.rows; ++r)
    for (std::size_t c = 0; c < m.cols; ++c) {
      const double x = m.at(r, c);
      if (x == kForbidden) continue;
      const double reduced = x - a.row_potential[r] - a.col_potential[c];
      ASSERT_GE(reduced, -1e-9 * (1 + std::fabs(x))) << r << "," << c;
      if (a.col_of_row[r] == static_cast<int>(c)) {
        ASSERT_NEAR(reduced, 0, 1e-9 * (1 + x));
      }
    }
  for (std::size_t c = 0; c < m.cols; ++c) {
    ASSERT_LE(a.col_potential[c], 1e-9);
    if (a.row_of_col[c] < 0) {
      ASSERT_NEAR(a.col_potential[c], 0, 1e-9);
    }
  }
}

void expect_same(const CostMatrix& m, const Assignment& sparse, AssignmentMode mode) {
  const Assignment dense = solve_assignment(m, mode);
  ASSERT_EQ(sparse.status, dense.status);
  if (dense.status != AssignmentStatus::Ok) return;
  ASSERT_EQ(sparse.matched, dense.matched);
  ASSERT_NEAR(sparse.cost, dense.cost, 1e-9 * (1 + std::fabs(dense.cost)));
  double sum = 0;
  for (std::size_t r = 0; r < m.rows; ++r)
    if (sparse.col_of_row[r] >= 0) sum += m.at(r, static_cast<std::size_t>(sparse.col_of_row[r]));
  ASSERT_EQ(sum, sparse.cost);
  check_certificate(m, sparse);
}

// A cold sparse solve in Maximum mode, and in Full mode where the shape allows it.
void expect_same_cold_in_both_modes(const CostMatrix& m) {
  for (AssignmentMode mode : {AssignmentMode::Maximum, AssignmentMode::Full}) {
    if (mode == AssignmentMode::Full && m.rows > m.cols) continue;
    SparseAssignment s = sparse_of(m, mode);
    expect_same(m, s.solve(), mode);
  }
}

}  // namespace

TEST(Sparse, ColdSolvesMatchTheDenseSolverOnEveryShape) {
  std::mt19937_64 rng(11);
  for (int trial = 0; trial < 600; ++trial) {
    const std::size_t r = 1 + rng() % 12, c = 1 + rng() % 12;
    const int absent = static_cast<int>(rng() % 90);
    const int max_cost = trial % 3 == 0 ? 3 : 1000;  // few distinct values: many ties
    expect_same_cold_in_both_modes(random_matrix(rng, r, c, absent, max_cost));
  }
}

TEST(Sparse, LargerInstancesMatchTheDenseSolver) {
  std::mt19937_64 rng(12);
  for (int trial = 0; trial < 20; ++trial) {
    const std::size_t r = 50 + rng() % 150, c = 50 + rng() % 150;
    expect_same_cold_in_both_modes(
        random_matrix(rng, r, c, 60 + static_cast<int>(rng() % 35), 100000));
  }
}

TEST(Sparse, WarmSolvesAfterEveryEditMatchFreshDenseSolves) {
  std::mt19937_64 rng(13);
  for (int trial = 0; trial < 150; ++trial) {
    const std::size_t r = 2 + rng() % 10, c = 2 + rng() % 10;
    const AssignmentMode mode =
        r <= c && trial % 2 ? AssignmentMode::Full : AssignmentMode::Maximum;
    CostMatrix m = random_matrix(rng, r, c, 40, 50);
    SparseAssignment s = sparse_of(m, mode);
    expect_same(m, s.solve(), mode);
    for (int edit = 0; edit < 12; ++edit) {
      const std::size_t er = rng() % r, ec = rng() % c;
      const unsigned kind = rng() % 3;  // remove, lower or raise
      double x = kind == 0 ? kForbidden : static_cast<double>(rng() % 60);
      m.at(er, ec) = x;
      s.set_cost(er, ec, x);
      const Assignment warm = s.solve();
      expect_same(m, warm, mode);
      if (warm.status != AssignmentStatus::Ok) break;
    }
  }
}

// FindPaths' rows: most rows freed at once by full rows of nearly separable costs (a path through
// one gap costs the row's part plus the column's), which the solver meets by levelling the free
// columns (from 256 free rows, a quarter of all, given 512 edges each since the last solve:
// these shapes give more).
// Square, wide and tall, both modes where the shape allows, length-like costs (and squared ones
// on the wide shape), and a second wave of rows on the warm state; the dense solve of the same
// matrix is the oracle.
TEST(Sparse, ManyRowsOpenedAtOnceMatchFreshDenseSolves) {
  std::mt19937_64 rng(17);
  const std::pair<std::size_t, std::size_t> shapes[] = {{1100, 1100}, {300, 1200}, {1200, 1100}};
  for (const auto& [rows, cols] : shapes)
    for (AssignmentMode mode : {AssignmentMode::Maximum, AssignmentMode::Full})
      for (bool squared : {false, true}) {
        if (mode == AssignmentMode::Full && rows > cols) continue;
        if (squared && rows > 1000) continue;  // both solvers take seconds there
        CostMatrix m{rows, cols, std::vector<double>(rows * cols, kForbidden)};
        SparseAssignment s(rows, cols, mode);
        for (std::size_t r = 0; r < rows; ++r)
          for (int k = 0; k < 4; ++k) {
            const std::size_t c = (r + static_cast<std::size_t>(k) * 7 + rng() % 3) % cols;
            const double x = 1000 + static_cast<double>(rng() % 1000);
            m.at(r, c) = x, s.set_cost(r, c, x);
          }
        expect_same(m, s.solve(), mode);
        std::vector<double> part(cols);
        for (double& b : part) b = static_cast<double>(rng() % 300);
        for (int wave = 0; wave < 2; ++wave) {
          for (std::size_t r = 0; r < rows; ++r) {
            if (rng() % 10 == 0) continue;  // a tenth keeps its edges
            const double own = static_cast<double>(rng() % 200);
            std::vector<std::pair<int, double>> costs;
            for (std::size_t c = 0; c < cols; ++c) {
              const double length = own + part[c] + static_cast<double>(rng() % 4);
              const double x = squared ? length * length / 100 : length;
              m.at(r, c) = x;
              costs.emplace_back(static_cast<int>(c), x);
            }
            s.set_costs(r, costs);
          }
          expect_same(m, s.solve(), mode);
        }
      }
}

// Costs (a_r + b_c)^2, squared lengths of paths through one gap: the optimum pairs rows and
// columns in opposite orders, and each search from a greedy start crosses most matched rows. Such
// solves restart from auction prices (restart_if_slow), which leave columns below the slack level
// on the wider shapes (parked after the restart); where the auction starts worse (more rows than
// columns) or gives up, the searches go on. Cold and warm (half the rows re-costed), both modes
// where the shape allows, some edges absent, costs scaled to 1e-200 and 1e200 too; the dense
// solve of the same matrix is the oracle, and at every scale the auction must both restart and
// be refused somewhere.
TEST(Sparse, SlowSearchesRestartFromAuctionPricesAndKeepTheDenseOptimum) {
  std::mt19937_64 rng(23);
  const std::pair<std::size_t, std::size_t> shapes[] = {
      {240, 240}, {240, 264}, {240, 300}, {300, 200}};
  for (double scale : {1.0, 1e-200, 1e200}) {
    std::size_t ran = 0, kept = 0;
    for (const auto& [rows, cols] : shapes)
      for (AssignmentMode mode : {AssignmentMode::Maximum, AssignmentMode::Full})
        for (int absent : {0, 30, 96}) {
          if (mode == AssignmentMode::Full && (rows > cols || absent > 0)) continue;
          std::vector<double> b(cols);
          for (double& x : b) x = static_cast<double>(rng() % 1000);
          CostMatrix m{rows, cols, std::vector<double>(rows * cols, kForbidden)};
          SparseAssignment s(rows, cols, mode);
          for (int wave = 0; wave < 2; ++wave) {
            for (std::size_t r = 0; r < rows; ++r) {
              if (wave == 1 && rng() % 2 == 0) continue;
              const double a = static_cast<double>(rng() % 1000);
              std::vector<std::pair<int, double>> costs;
              for (std::size_t c = 0; c < cols; ++c) {
                const bool off = static_cast<int>(rng() % 100) < absent;
                m.at(r, c) = off ? kForbidden : (a + b[c]) * (a + b[c]) * scale;
                costs.emplace_back(static_cast<int>(c), m.at(r, c));
              }
              s.set_costs(r, costs);
            }
            expect_same(m, s.solve(), mode);
          }
          ran += s.auction_restarts().first, kept += s.auction_restarts().second;
        }
    EXPECT_GT(kept, 0u) << scale;
    EXPECT_GT(ran, kept) << scale;
  }
}

TEST(Sparse, PreconditionsAreChecked) {
  EXPECT_THROW(SparseAssignment(3, 2, AssignmentMode::Full), std::invalid_argument);
  SparseAssignment s(2, 2, AssignmentMode::Maximum);
  EXPECT_THROW(s.set_cost(2, 0, 1), std::invalid_argument);
  EXPECT_THROW(s.set_cost(0, 0, std::nan("")), std::invalid_argument);
  EXPECT_THROW(s.set_cost(0, 0, -kForbidden), std::invalid_argument);
  s.set_cost(0, 1, 5);
  EXPECT_EQ(s.edges(), 1u);
  EXPECT_EQ(s.cost(0, 1), 5);
  s.set_cost(0, 1, kForbidden);
  EXPECT_EQ(s.edges(), 0u);
  // A whole row at once: as set_cost per edge (the first of a repeated column, no kForbidden).
  EXPECT_THROW(s.set_row(2, {}), std::invalid_argument);
  EXPECT_THROW(s.set_row(1, {{2, 1.0}}), std::invalid_argument);
  EXPECT_THROW(s.set_row(1, {{0, std::nan("")}}), std::invalid_argument);
  s.set_row(1, {{1, 3.0}, {0, kForbidden}, {1, 4.0}});
  EXPECT_EQ(s.edges(), 1u);
  EXPECT_EQ(s.cost(1, 1), 3);
  EXPECT_EQ(s.cost(1, 0), kForbidden);
  EXPECT_THROW(s.set_row(1, {{0, 1.0}}), std::invalid_argument);  // not an empty row
  s.set_cost(1, 1, kForbidden);
  const Assignment a = s.solve();  // no edges: nothing covered, still a valid result
  EXPECT_EQ(a.status, AssignmentStatus::Ok);
  EXPECT_EQ(a.matched, 0u);
  EXPECT_THROW(s.set_row(0, {{0, 1.0}}), std::invalid_argument);  // after solving
}

// Column potentials to start from change how the optimum is found, not the optimum: random
// starts (zero, small, and far below the costs) on every shape in both modes, then warm edits,
// each against the dense solver, with the certificate (free columns back at 0) checked.
TEST(Sparse, AnyStartingPotentialsGiveTheDenseOptimum) {
  std::mt19937_64 rng(14);
  for (int trial = 0; trial < 400; ++trial) {
    const std::size_t r = 1 + rng() % 12, c = 1 + rng() % 12;
    const int max_cost = trial % 3 == 0 ? 3 : 1000;
    CostMatrix m = random_matrix(rng, r, c, static_cast<int>(rng() % 70), max_cost);
    for (AssignmentMode mode : {AssignmentMode::Maximum, AssignmentMode::Full}) {
      if (mode == AssignmentMode::Full && r > c) continue;
      SparseAssignment s = sparse_of(m, mode);
      std::vector<double> start(c);
      for (double& v : start)
        v = -static_cast<double>(rng() % static_cast<unsigned>(trial % 4 == 0 ? 5000 : 40));
      s.start_from(start);
      SCOPED_TRACE("trial " + std::to_string(trial));
      expect_same(m, s.solve(), mode);
      for (int edit = 0; edit < 4; ++edit) {
        const std::size_t er = rng() % r, ec = rng() % c;
        m.at(er, ec) = rng() % 3 == 0 ? kForbidden : static_cast<double>(rng() % 60);
        s.set_cost(er, ec, m.at(er, ec));
        const Assignment warm = s.solve();
        expect_same(m, warm, mode);
        if (warm.status != AssignmentStatus::Ok) break;
      }
      m = random_matrix(rng, r, c, static_cast<int>(rng() % 70), max_cost);
    }
  }
}

TEST(Sparse, StartingPotentialsAreChecked) {
  std::mt19937_64 rng(15);
  const CostMatrix m = random_matrix(rng, 6, 8, 30, 100);
  SparseAssignment s = sparse_of(m, AssignmentMode::Maximum);
  EXPECT_THROW(s.start_from(std::vector<double>(7, 0.0)), std::invalid_argument);  // not 8
  std::vector<double> bad(8, -1.0);
  for (double x : {1.0, std::nan(""), -kForbidden, kForbidden}) {
    bad[3] = x;
    EXPECT_THROW(s.start_from(bad), std::invalid_argument);
  }
  expect_same(m, s.solve(), AssignmentMode::Maximum);  // refused starts left it untouched
  EXPECT_THROW(s.start_from(std::vector<double>(8, 0.0)), std::invalid_argument);  // solved
}

// set_costs against set_cost one by one (the naive version): the same edges in the same order,
// and the same warm solves, potentials included, after every batch of appends, re-costs,
// removals and removals of absent edges, before and after the first solve.
TEST(Sparse, SetCostsIsSetCostOneByOne) {
  std::mt19937_64 rng(14);
  auto edges_of = [](const SparseAssignment& s, std::size_t r) {
    std::vector<std::pair<std::size_t, double>> out;
    s.for_each_edge(r, [&](std::size_t c, double x) { out.emplace_back(c, x); });
    return out;
  };
  std::size_t erased = 0, appended = 0;
  for (int trial = 0; trial < 200; ++trial) {
    const std::size_t r = 2 + rng() % 10, c = 2 + rng() % 14;
    const AssignmentMode mode =
        r <= c && trial % 2 ? AssignmentMode::Full : AssignmentMode::Maximum;
    const CostMatrix m = random_matrix(rng, r, c, 50, trial % 3 == 0 ? 3 : 60);
    SparseAssignment one = sparse_of(m, mode), batch = sparse_of(m, mode);
    for (int round = 0; round < 6; ++round) {
      if (round > 0 || trial % 2) {
        const Assignment a = one.solve(), b = batch.solve();
        ASSERT_EQ(a.status, b.status);
        ASSERT_EQ(a.col_of_row, b.col_of_row);
        ASSERT_EQ(a.row_potential, b.row_potential);
        ASSERT_EQ(a.col_potential, b.col_potential);
      }
      const std::size_t row = rng() % r;
      std::vector<std::size_t> cols(c);
      for (std::size_t k = 0; k < c; ++k) cols[k] = k;
      std::shuffle(cols.begin(), cols.end(), rng);
      cols.resize(1 + rng() % c);
      std::vector<std::pair<int, double>> costs;
      for (std::size_t col : cols) {
        const bool present = one.cost(row, col) != kForbidden;
        const double x = rng() % 3 == 0 ? kForbidden : static_cast<double>(rng() % 80);
        erased += present && x == kForbidden, appended += !present && x != kForbidden;
        costs.emplace_back(static_cast<int>(col), x);
        one.set_cost(row, col, x);
      }
      batch.set_costs(row, costs);
      ASSERT_EQ(one.edges(), batch.edges());
      for (std::size_t k = 0; k < r; ++k) ASSERT_EQ(edges_of(one, k), edges_of(batch, k));
    }
  }
  EXPECT_GT(erased, 500u);
  EXPECT_GT(appended, 500u);
  // Preconditions, checked before anything changes.
  SparseAssignment s(2, 3, AssignmentMode::Maximum);
  s.set_costs(0, {{1, 2.0}, {2, 5.0}});
  for (const std::vector<std::pair<int, double>>& bad :
       {std::vector<std::pair<int, double>>{{0, 1.0}, {0, kForbidden}},
        {{0, 1.0}, {3, 1.0}},
        {{-1, 1.0}},
        {{0, std::nan("")}},
        {{1, -kForbidden}}}) {
    EXPECT_THROW(s.set_costs(0, bad), std::invalid_argument);
    EXPECT_EQ(s.edges(), 2u);
    EXPECT_EQ(s.cost(0, 1), 2);
    EXPECT_EQ(s.cost(0, 0), kForbidden);
  }
  EXPECT_THROW(s.set_costs(2, {}), std::invalid_argument);
}

// --- The certified sparse graph against the dense graph (the oracle) ---

#include <nanoplan/matching/bipartite.hpp>

#include "coarse_start.hpp"
#include "sparse_graph.hpp"

namespace {

enum class Shape { Uniform, Clustered, Duplicates, Collinear, Tiny, Huge, FarOffset };

std::vector<Site> sites_of(Shape shape, std::size_t n, std::mt19937_64& rng) {
  std::uniform_real_distribution<double> unit(0, 1);
  std::vector<Site> out;
  for (std::size_t i = 0; i < n; ++i) {
    double x = unit(rng) * 100, y = unit(rng) * 100;
    switch (shape) {
      case Shape::Clustered: {
        const double cx = static_cast<double>(rng() % 3) * 40,
                     cy = static_cast<double>(rng() % 2) * 60;
        x = cx + unit(rng) * 3, y = cy + unit(rng) * 3;
        break;
      }
      case Shape::Duplicates:
        x = static_cast<double>(rng() % 4), y = static_cast<double>(rng() % 3);
        break;
      case Shape::Collinear:
        y = 7;
        break;
      case Shape::Tiny:
        x *= 1e-200, y *= 1e-200;
        break;
      case Shape::Huge:
        x *= 1e200, y *= 1e200;
        break;
      case Shape::FarOffset:
        x += 1e12, y -= 3e11;
        break;
      case Shape::Uniform:
        break;
    }
    out.push_back({x, y});
  }
  return out;
}

// Trial `trial`'s layout: the shapes by turns, 5 to 4 + `most` sites a side, 1 to 4 candidates.
Layout random_layout(int trial, std::size_t most, BoundGrowth growth, std::mt19937_64& rng) {
  const auto shape = static_cast<Shape>(trial % 7);
  const std::size_t no = 5 + rng() % most, nd = 5 + rng() % most;
  std::vector<Site> objects = sites_of(shape, no, rng);
  std::vector<Site> destinations = sites_of(shape, nd, rng);
  return Layout{std::move(objects), std::move(destinations), growth,
                1 + static_cast<int>(rng() % 4)};
}

struct GraphPair {
  BipartiteGraph dense, sparse;
};

GraphPair graphs(const Layout& layout, bool squared) {
  const auto objects = layout.objects, destinations = layout.destinations;
  auto bound = [objects, destinations, squared](int o, int d) {
    const double len = std::hypot(
        objects[static_cast<std::size_t>(o)].x - destinations[static_cast<std::size_t>(d)].x,
        objects[static_cast<std::size_t>(o)].y - destinations[static_cast<std::size_t>(d)].y);
    return squared ? len * len : len;
  };
  const int no = static_cast<int>(objects.size()), nd = static_cast<int>(destinations.size());
  return GraphPair{BipartiteGraph(no, nd, bound, AssignmentMode::Maximum),
                   BipartiteGraph(no, nd, bound, AssignmentMode::Maximum, layout)};
}

void expect_same_optimum(BipartiteGraph& dense, BipartiteGraph& sparse) {
  const Assignment a = dense.solve(), b = sparse.solve();
  ASSERT_EQ(a.matched, b.matched);
  ASSERT_NEAR(a.cost, b.cost, 1e-9 * std::fabs(a.cost) + 1e-300);
  double sum = 0;  // the sparse optimum is a real assignment at the graph's costs
  std::vector<char> used(b.row_of_col.size(), 0);
  for (std::size_t r = 0; r < b.col_of_row.size(); ++r) {
    const int c = b.col_of_row[r];
    if (c < 0) continue;
    ASSERT_FALSE(used[static_cast<std::size_t>(c)]);
    used[static_cast<std::size_t>(c)] = 1;
    sum += sparse.cost(c, static_cast<int>(r));
  }
  ASSERT_NEAR(sum, b.cost, 1e-12 * std::fabs(sum) + 1e-300);
}

// The same optimum, then again once the dense optimum's pairs of the first `rows` destinations
// are forbidden in both graphs (the planner's edits).
void expect_same_optimum_before_and_after_forbidding(GraphPair& g, int rows) {
  expect_same_optimum(g.dense, g.sparse);
  const Assignment a = g.dense.solve();
  for (int d = 0; d < rows && d < static_cast<int>(a.col_of_row.size()); ++d) {
    const int o = a.col_of_row[static_cast<std::size_t>(d)];
    if (o >= 0) g.dense.forbid(o, d), g.sparse.forbid(o, d);
  }
  expect_same_optimum(g.dense, g.sparse);
}

}  // namespace

TEST(SparseGraph, CertifiedOptimumEqualsTheDenseOneOnEveryShapeAndAfterEdits) {
  std::mt19937_64 rng(21);
  std::size_t added = 0, sparse_graphs = 0;
  for (int trial = 0; trial < 140; ++trial) {
    const Layout layout = random_layout(
        trial, 120, trial % 3 == 1 ? BoundGrowth::Quadratic : BoundGrowth::Linear, rng);
    const std::size_t no = layout.objects.size(), nd = layout.destinations.size();
    const bool squared = layout.growth == BoundGrowth::Quadratic;
    GraphPair g = graphs(layout, squared);
    sparse_graphs += g.sparse.sparse();
    SCOPED_TRACE("trial " + std::to_string(trial));
    expect_same_optimum(g.dense, g.sparse);
    // The planner's edits: a used edge tested blocked, a detour dearer than the bound, a ban.
    for (int edit = 0; edit < 6; ++edit) {
      const Assignment a = g.dense.solve();
      const int d = static_cast<int>(rng() % nd);
      const int o = a.col_of_row[static_cast<std::size_t>(d)] >= 0
                        ? a.col_of_row[static_cast<std::size_t>(d)]
                        : static_cast<int>(rng() % no);
      switch (edit % 3) {
        case 0:
          g.dense.forbid(o, d), g.sparse.forbid(o, d);
          break;
        case 1: {
          const double detour = g.dense.cost(o, d) * 1.5;  // relative: costs span scales
          g.dense.open({o, d, detour, -1}), g.sparse.open({o, d, detour, -1});
          break;
        }
        default: {
          g.dense.confirm(o, d), g.sparse.confirm(o, d);
          const int banned = static_cast<int>(rng() % no);
          g.dense.ban(banned, d), g.sparse.ban(banned, d);
        }
      }
      expect_same_optimum(g.dense, g.sparse);
    }
    added += g.sparse.certificate_stats().added;
  }
  EXPECT_EQ(sparse_graphs, 140u);  // every shape here has a finite extent
  EXPECT_GT(added, 100u);          // the certificate did work: the candidates alone were not enough
}

// open_row against open() of each edge then forbid() of each object, in a dense and a sparse
// graph: the same states, costs and paths, and the same solves, banned edges left closed.
TEST(SparseGraph, OpenRowIsOpenAndForbidOneByOne) {
  std::mt19937_64 rng(22);
  std::size_t kept_banned = 0;
  for (int trial = 0; trial < 60; ++trial) {
    const Layout layout = random_layout(trial, 40, BoundGrowth::Linear, rng);
    const int no = static_cast<int>(layout.objects.size());
    const int nd = static_cast<int>(layout.destinations.size());
    GraphPair one = graphs(layout, false), row = graphs(layout, false);
    SCOPED_TRACE("trial " + std::to_string(trial));
    for (int round = 0; round < 4; ++round) {
      const int d = static_cast<int>(rng() % static_cast<unsigned>(nd));
      const int banned = static_cast<int>(rng() % static_cast<unsigned>(no));
      for (GraphPair* g : {&one, &row}) g->dense.ban(banned, d), g->sparse.ban(banned, d);
      std::vector<Edge> open;
      std::vector<int> forbidden;
      for (int o = 0; o < no; ++o) {
        if (rng() % 4 == 0) continue;  // left as it is
        if (rng() % 3 == 0) {
          forbidden.push_back(o);
        } else {
          open.push_back({o, d, one.dense.cost(o, d) * 1.25, o % 5});  // relative: scales vary
          kept_banned += o == banned;
        }
      }
      for (BipartiteGraph* g : {&one.dense, &one.sparse}) {
        for (const Edge& e : open) g->open(e);
        for (int o : forbidden) g->forbid(o, d);
      }
      row.dense.open_row(d, open, forbidden), row.sparse.open_row(d, open, forbidden);
      for (int o = 0; o < no; ++o) {
        ASSERT_EQ(one.dense.state(o, d), row.dense.state(o, d));
        ASSERT_EQ(one.sparse.state(o, d), row.sparse.state(o, d));
        ASSERT_EQ(one.sparse.cost(o, d), row.sparse.cost(o, d));
        ASSERT_EQ(one.sparse.find(o, d).has_value(), row.sparse.find(o, d).has_value());
        if (const auto e = row.sparse.find(o, d)) {
          ASSERT_EQ(e->path, one.sparse.find(o, d)->path);
        }
      }
      const Assignment a = one.sparse.solve(), b = row.sparse.solve();
      ASSERT_EQ(a.col_of_row, b.col_of_row);
      ASSERT_EQ(a.row_potential, b.row_potential);
      ASSERT_EQ(one.dense.solve().col_of_row, row.dense.solve().col_of_row);
      expect_same_optimum(row.dense, row.sparse);
    }
  }
  EXPECT_GT(kept_banned, 10u);
  GraphPair g = graphs(random_layout(0, 10, BoundGrowth::Linear, rng), false);
  EXPECT_THROW(g.sparse.open_row(0, {{1, 0, 1.0, -1}}, {1}), std::invalid_argument);
  EXPECT_THROW(g.sparse.open_row(0, {{1, 1, 1.0, -1}}, {}), std::invalid_argument);
  EXPECT_THROW(g.sparse.open_row(0, {}, {-1}), std::out_of_range);
  EXPECT_EQ(g.sparse.state(1, 0), EdgeState::Untested);  // nothing half-written
}

// Candidates one way only (each destination's nearest objects, as the travel bound takes them):
// the certificate still reaches the dense optimum on every shape, including objects that are no
// destination's nearest, and after the planner's edits.
TEST(SparseGraph, OneWayCandidatesReachTheDenseOptimum) {
  std::mt19937_64 rng(22);
  std::size_t added = 0;
  for (int trial = 0; trial < 70; ++trial) {
    Layout layout = random_layout(
        trial, 120, trial % 3 == 1 ? BoundGrowth::Quadratic : BoundGrowth::Linear, rng);
    layout.both_ways = false;
    const std::size_t nd = layout.destinations.size();
    GraphPair g = graphs(layout, layout.growth == BoundGrowth::Quadratic);
    SCOPED_TRACE("trial " + std::to_string(trial));
    const std::size_t k =
        std::min(static_cast<std::size_t>(layout.candidates), layout.objects.size());
    // Each destination's k nearest at most (fewer where a squared bound overflows to no edge),
    // none of the objects' nearest.
    EXPECT_LE(g.sparse.certificate_stats().candidate_edges, nd * k);
    expect_same_optimum(g.dense, g.sparse);
    for (int edit = 0; edit < 3; ++edit) {
      const Assignment a = g.dense.solve();
      const int d = static_cast<int>(rng() % nd);
      const int o = a.col_of_row[static_cast<std::size_t>(d)];
      if (o >= 0) g.dense.forbid(o, d), g.sparse.forbid(o, d);
      expect_same_optimum(g.dense, g.sparse);
    }
    added += g.sparse.certificate_stats().added;
  }
  EXPECT_GT(added, 100u);  // one way, the certificate brought in what the other way would have
}

// Candidates sought around each destination moved by a shift: objects and destinations in two
// clouds one gap apart (every optimal partner across the gap, far from the nearest sites), the
// shift across the gap, the wrong way, past the box (clamped) and none, one way and both ways,
// squared too: always the dense optimum, before and after edits; a shift that is not finite
// gives the dense form.
TEST(SparseGraph, ShiftedCandidatesReachTheDenseOptimum) {
  std::mt19937_64 rng(26);
  std::uniform_real_distribution<double> unit(0, 1);
  const Site shifts[] = {{-60, 0}, {60, 5}, {1e30, -1e30}, {0, 0}};
  for (int trial = 0; trial < 32; ++trial) {
    const std::size_t no = 60 + rng() % 80, nd = 40 + rng() % 80;
    Layout layout;
    for (std::size_t o = 0; o < no; ++o)
      layout.objects.push_back({unit(rng) * 40, unit(rng) * 100});
    for (std::size_t d = 0; d < nd; ++d)
      layout.destinations.push_back({60 + unit(rng) * 40, unit(rng) * 100});
    layout.growth = trial % 3 == 2 ? BoundGrowth::Quadratic : BoundGrowth::Linear;
    layout.candidates = 1 + trial % 4;
    layout.both_ways = trial % 2 == 0;
    layout.shift = shifts[(trial / 2) % 4];
    SCOPED_TRACE("trial " + std::to_string(trial));
    GraphPair g = graphs(layout, layout.growth == BoundGrowth::Quadratic);
    ASSERT_TRUE(g.sparse.sparse());
    expect_same_optimum_before_and_after_forbidding(g, 5);
  }
  // Tiny and huge boxes: the normalising factor would blow a shift of 1e150 past every double,
  // or shrink a huge one to nothing; clamped, the optimum is still the dense one.
  for (const auto& [shape, shift] :
       {std::pair{Shape::Tiny, Site{1e150, -1e150}}, std::pair{Shape::Huge, Site{-1e300, 1e-300}},
        std::pair{Shape::Collinear, Site{0, 50}}}) {
    Layout layout{sites_of(shape, 90, rng), sites_of(shape, 70, rng), BoundGrowth::Linear, 2};
    layout.shift = shift;
    SCOPED_TRACE("shape " + std::to_string(static_cast<int>(shape)));
    GraphPair g = graphs(layout, false);
    ASSERT_TRUE(g.sparse.sparse());
    expect_same_optimum_before_and_after_forbidding(g, 5);
  }
  Layout nan_shift{{{0, 0}, {1, 0}}, {{0, 1}}, BoundGrowth::Linear, 1};
  nan_shift.shift = Site{std::nan(""), 0};
  GraphPair g = graphs(nan_shift, false);
  EXPECT_FALSE(g.sparse.sparse());  // the dense form, as without a finite extent
  expect_same_optimum(g.dense, g.sparse);
}

// With the shift across the gap the candidates are the sites there: each destination's first
// candidates (no certificate yet) are the objects nearest to it moved by the shift, and both ways
// each object is also a candidate of the destinations nearest to it moved back.
TEST(SparseGraph, ShiftedCandidatesAreTheObjectsNearestTheShiftedDestination) {
  std::mt19937_64 rng(27);
  std::uniform_real_distribution<double> unit(0, 1);
  Layout layout;
  for (int o = 0; o < 400; ++o) layout.objects.push_back({unit(rng) * 40, unit(rng) * 100});
  for (int d = 0; d < 300; ++d)
    layout.destinations.push_back({60 + unit(rng) * 40, unit(rng) * 100});
  layout.candidates = 4, layout.shift = Site{-60, 0};
  const auto bound = [&](int o, int d) {
    const Site &p = layout.objects[static_cast<std::size_t>(o)],
               &q = layout.destinations[static_cast<std::size_t>(d)];
    return std::hypot(p.x - q.x, p.y - q.y);
  };
  // The k nearest of `sites` to `at`, brute force, ascending.
  const auto nearest = [](const std::vector<Site>& sites, Site at, std::size_t k) {
    std::vector<std::pair<double, int>> by_distance;
    for (std::size_t i = 0; i < sites.size(); ++i)
      by_distance.push_back({std::hypot(sites[i].x - at.x, sites[i].y - at.y), int(i)});
    std::sort(by_distance.begin(), by_distance.end());
    std::vector<int> out;
    for (std::size_t i = 0; i < k; ++i) out.push_back(by_distance[i].second);
    std::sort(out.begin(), out.end());
    return out;
  };
  const SiteGrid grid(layout.objects);
  for (const bool both_ways : {false, true}) {
    layout.both_ways = both_ways;
    SparseAssignment solver(layout.destinations.size(), layout.objects.size(),
                            AssignmentMode::Maximum);
    add_candidate_rows(solver, layout, grid, bound, 4);
    std::vector<std::vector<int>> rows(layout.destinations.size());
    for (std::size_t d = 0; d < rows.size(); ++d)
      solver.for_each_edge(d, [&](std::size_t c, double) { rows[d].push_back(int(c)); });
    for (std::size_t d = 0; d < rows.size(); ++d) {
      const Site& q = layout.destinations[d];
      const std::vector<int> want = nearest(layout.objects, {q.x - 60, q.y}, 4);
      std::vector<int> got = rows[d];
      std::sort(got.begin(), got.end());
      if (!both_ways) {
        EXPECT_EQ(got, want) << d;
      }
      for (int o : want) EXPECT_TRUE(std::binary_search(got.begin(), got.end(), o)) << d;
    }
    if (!both_ways) continue;
    for (std::size_t o = 0; o < layout.objects.size(); ++o) {
      const Site& p = layout.objects[o];
      for (int d : nearest(layout.destinations, {p.x + 60, p.y}, 4)) {
        const std::vector<int>& row = rows[static_cast<std::size_t>(d)];
        EXPECT_NE(std::find(row.begin(), row.end(), int(o)), row.end()) << o << " " << d;
      }
    }
  }
}

namespace {

// A block of destinations on a grid (`side` x `side` - `short_by`, spacing 1) in the middle of
// `objects` sites of `shape` spread over 100 x 100: the traps of an atom array amid its atoms.
Layout block_amid(Shape shape, std::size_t objects, int side, int short_by, BoundGrowth growth,
                  std::mt19937_64& rng) {
  Layout layout{sites_of(shape, objects, rng), {}, growth, 8};
  for (int i = 0; i < side * side - short_by; ++i)
    layout.destinations.push_back({50 - side / 2.0 + i % side, 50 - side / 2.0 + i / side});
  return layout;
}

double bound_of(const Layout& layout, int o, int d) {
  const Site p = layout.objects[static_cast<std::size_t>(o)],
             q = layout.destinations[static_cast<std::size_t>(d)];
  const double len = std::hypot(p.x - q.x, p.y - q.y);
  return layout.growth == BoundGrowth::Quadratic ? len * len : len;
}

// The sparse graph's optimum against the dense one's on each shape of the oracle test above
// (degenerate ones included: duplicated, collinear, tiny, huge and far-offset sites), `objects`
// and `destinations` a side, Layout::guided as `guided`; returns on how many shapes the sparse
// graph was guided.
int guided_shapes_keeping_the_dense_optimum(std::mt19937_64& rng, std::size_t objects,
                                            std::size_t destinations, bool guided_on = true) {
  int guided = 0;
  for (int s = 0; s < 7; ++s) {
    const auto shape = static_cast<Shape>(s);
    Layout layout{sites_of(shape, objects, rng), sites_of(shape, destinations, rng),
                  s % 2 ? BoundGrowth::Quadratic : BoundGrowth::Linear, 6};
    layout.guided = guided_on;
    SCOPED_TRACE("shape " + std::to_string(s));
    GraphPair g = graphs(layout, layout.growth == BoundGrowth::Quadratic);
    EXPECT_TRUE(g.sparse.sparse());
    expect_same_optimum(g.dense, g.sparse);
    const SparseGraph alone(
        static_cast<int>(objects), static_cast<int>(destinations),
        [layout](int o, int d) { return bound_of(layout, o, d); }, layout);
    guided += !alone.guide().empty();
  }
  return guided;
}

}  // namespace

// From 512 sites a side the sparse graph starts its solver from a coarser copy's duals
// (coarse_start.hpp), twice nested at these sizes: the certified optimum is still the dense one, on
// uniform, clustered and duplicated sites (ties everywhere), with as many objects as destinations
// and a few more, and after the planner's edits. (With fewer objects some rows stay uncovered, and
// their duals of the 'uncovered' cost's scale widen the certificate's rounding tolerance past 1e-9
// of the cost, with or without the coarse start.)
TEST(SparseGraph, CoarseStartKeepsTheDenseOptimum) {
  std::mt19937_64 rng(23);
  const std::pair<Shape, std::pair<std::size_t, std::size_t>> cases[] = {
      {Shape::Uniform, {2100, 2060}},
      {Shape::Clustered, {2120, 2050}},
      {Shape::Duplicates, {2080, 2080}}};
  for (const auto& [shape, sizes] : cases) {
    Layout layout{sites_of(shape, sizes.first, rng), sites_of(shape, sizes.second, rng),
                  shape == Shape::Clustered ? BoundGrowth::Quadratic : BoundGrowth::Linear, 8};
    SCOPED_TRACE("shape " + std::to_string(static_cast<int>(shape)));
    GraphPair g = graphs(layout, layout.growth == BoundGrowth::Quadratic);
    ASSERT_TRUE(g.sparse.sparse());
    expect_same_optimum_before_and_after_forbidding(g, 40);
  }
}

// The coarse start on every shape of the oracle test above, degenerate ones included (collinear,
// tiny, huge and far-offset sites), just above the size that brings it in.
TEST(SparseGraph, CoarseStartKeepsTheDenseOptimumOnEveryShape) {
  std::mt19937_64 rng(25);
  // Counts within a sixteenth of each other (640 objects, as this test had before the guide
  // came, were a sixteenth too many for the coarse start), the guide off: the coarse start runs
  // on every shape.
  EXPECT_EQ(guided_shapes_keeping_the_dense_optimum(rng, 620, 600, false), 0);
}

// Balanced problems whose coarse copy finds the nearest candidates missing the partners (a 64th
// of its rows left uncovered by them: a block of traps filled from around it, as the travel
// bound of pushes into such a block) are guided as the unbalanced ones are, and keep the dense
// optimum; balanced ones whose partners lie near (both sides uniform, as cups' and uniform
// scenes' pairs) keep their nearest candidates. Length and squared bounds, 8 candidates.
TEST(SparseGraph, BalancedProblemsAreGuidedOnlyWhereTheNearestCandidatesMiss) {
  std::mt19937_64 rng(29);
  for (const BoundGrowth growth : {BoundGrowth::Linear, BoundGrowth::Quadratic}) {
    Layout block = block_amid(Shape::Uniform, 660, 25, 0, growth, rng);  // 625 traps
    GraphPair g = graphs(block, growth == BoundGrowth::Quadratic);
    ASSERT_TRUE(g.sparse.sparse());
    expect_same_optimum_before_and_after_forbidding(g, 40);
    const auto bound = [&block](int o, int d) { return bound_of(block, o, d); };
    EXPECT_FALSE(SparseGraph(660, 625, bound, block).guide().empty());
    block.guided = false;
    EXPECT_TRUE(SparseGraph(660, 625, bound, block).guide().empty());
    Layout near{sites_of(Shape::Uniform, 660, rng), sites_of(Shape::Uniform, 625, rng), growth, 8};
    EXPECT_TRUE(SparseGraph(
                    660, 625, [&near](int o, int d) { return bound_of(near, o, d); }, near)
                    .guide()
                    .empty());
  }
}

// The coarse start's potentials: one per object, finite and <= 0, and none where the start
// would not pay (too few sites, or counts more than a sixteenth apart).
TEST(SparseGraph, CoarsePotentialsOnlyWhereTheyPay) {
  std::mt19937_64 rng(24);
  auto potentials = [&](std::size_t objects, std::size_t destinations) {
    Layout layout{sites_of(Shape::Uniform, objects, rng),
                  sites_of(Shape::Uniform, destinations, rng), BoundGrowth::Linear, 8};
    for (auto* sites : {&layout.objects, &layout.destinations})
      for (Site& p : *sites) p = Site{p.x / 128, p.y / 128};  // normalised, as the graph does
    const auto bound = [&layout](int o, int d) {
      const Site p = layout.objects[static_cast<std::size_t>(o)],
                 q = layout.destinations[static_cast<std::size_t>(d)];
      return std::hypot(p.x - q.x, p.y - q.y);
    };
    return coarse_start(layout, bound, 2.0).potentials;
  };
  EXPECT_TRUE(potentials(500, 500).empty());
  EXPECT_TRUE(potentials(2600, 2400).empty());
  const std::vector<double> v = potentials(2500, 2400);
  ASSERT_EQ(v.size(), 2500u);
  EXPECT_TRUE(std::all_of(v.begin(), v.end(), [](double x) { return std::isfinite(x) && x <= 0; }));
  EXPECT_TRUE(std::any_of(v.begin(), v.end(), [](double x) { return x < 0; }));
}

// With many more objects than destinations the candidates come from a coarser copy's duals
// (Layout::guided): the certified optimum is still the dense one, for length and squared
// bounds, before and after the planner's edits, and on every shape of the oracle test (ties
// everywhere with duplicated sites; collinear, tiny, huge and far-offset ones).
TEST(SparseGraph, GuidedCandidatesKeepTheDenseOptimum) {
  std::mt19937_64 rng(26);
  for (const BoundGrowth growth : {BoundGrowth::Linear, BoundGrowth::Quadratic}) {
    const Layout layout = block_amid(Shape::Uniform, 1700, 25, 20, growth, rng);
    GraphPair g = graphs(layout, growth == BoundGrowth::Quadratic);
    ASSERT_TRUE(g.sparse.sparse());
    expect_same_optimum_before_and_after_forbidding(g, 60);
  }
  EXPECT_EQ(guided_shapes_keeping_the_dense_optimum(rng, 1400, 560), 7);
}

// The guide's rows against brute force: each destination's candidates are the 128 objects of
// least bound less guide potential (ties by index), the potentials one per object, finite and
// at most 0; and no guide below 512 destinations, without a sixteenth more objects where
// partners lie near, or when Layout::guided is off.
TEST(SparseGraph, GuidedRowsAreTheObjectsOfLeastReducedCost) {
  std::mt19937_64 rng(27);
  auto graph_of = [](const Layout& layout) {
    return SparseGraph(
        static_cast<int>(layout.objects.size()), static_cast<int>(layout.destinations.size()),
        [layout](int o, int d) { return bound_of(layout, o, d); }, layout);
  };
  for (const BoundGrowth growth : {BoundGrowth::Linear, BoundGrowth::Quadratic}) {
    const Layout layout = block_amid(Shape::Uniform, 1600, 25, 0, growth, rng);
    const SparseGraph graph = graph_of(layout);
    const std::vector<double>& v = graph.guide();
    ASSERT_EQ(v.size(), layout.objects.size());
    EXPECT_TRUE(
        std::all_of(v.begin(), v.end(), [](double x) { return std::isfinite(x) && x <= 0; }));
    EXPECT_TRUE(std::any_of(v.begin(), v.end(), [](double x) { return x < 0; }));
    for (std::size_t d = 0; d < layout.destinations.size(); ++d) {
      std::vector<std::pair<double, int>> keyed;
      for (std::size_t o = 0; o < layout.objects.size(); ++o)
        keyed.push_back({bound_of(layout, static_cast<int>(o), static_cast<int>(d)) - v[o],
                         static_cast<int>(o)});
      std::sort(keyed.begin(), keyed.end());
      std::vector<int> expected, got;
      for (std::size_t i = 0; i < 128; ++i) expected.push_back(keyed[i].second);
      graph.solver().for_each_edge(
          d, [&](std::size_t c, double) { got.push_back(static_cast<int>(c)); });
      std::sort(expected.begin(), expected.end()), std::sort(got.begin(), got.end());
      ASSERT_EQ(got, expected) << "destination " << d;
    }
  }
  Layout off = block_amid(Shape::Uniform, 1600, 25, 0, BoundGrowth::Linear, rng);
  off.guided = false;
  EXPECT_TRUE(graph_of(off).guide().empty());
  EXPECT_TRUE(graph_of(block_amid(Shape::Uniform, 1600, 22, 0, BoundGrowth::Linear, rng))
                  .guide()
                  .empty());  // 484 destinations
  EXPECT_TRUE(graph_of(Layout{sites_of(Shape::Uniform, 660, rng),
                              sites_of(Shape::Uniform, 625, rng), BoundGrowth::Linear, 8})
                  .guide()
                  .empty());  // 660 objects for 625 destinations, partners near
}

// From 2,048 destinations the coarser copy is guided in turn: the optimum is the unguided
// sparse graph's (itself the dense one's, above), for length and squared bounds.
TEST(SparseGraph, NestedGuideGivesTheUnguidedOptimum) {
  std::mt19937_64 rng(28);
  for (const BoundGrowth growth : {BoundGrowth::Linear, BoundGrowth::Quadratic}) {
    Layout layout = block_amid(Shape::Uniform, 6200, 46, 0, growth, rng);  // 2,116 traps
    auto solve = [&layout](bool guided) {
      layout.guided = guided;
      SparseGraph graph(
          static_cast<int>(layout.objects.size()), static_cast<int>(layout.destinations.size()),
          [layout](int o, int d) { return bound_of(layout, o, d); }, layout);
      EXPECT_EQ(graph.guide().empty(), !guided);
      return graph.solve([](int, std::vector<int>&) {});
    };
    const Assignment guided = solve(true), plain = solve(false);
    ASSERT_EQ(guided.matched, layout.destinations.size());
    ASSERT_EQ(plain.matched, guided.matched);
    EXPECT_NEAR(guided.cost, plain.cost, 1e-9 * plain.cost);
    double sum = 0;
    for (std::size_t d = 0; d < layout.destinations.size(); ++d)
      sum += bound_of(layout, guided.col_of_row[d], static_cast<int>(d));
    EXPECT_NEAR(sum, guided.cost, 1e-12 * sum);
  }
}

TEST(SparseGraph, FallsBackToDenseWithoutAFiniteExtent) {
  Layout layout{{{-1e308, 0}, {1e308, 0}}, {{0, 0}}, BoundGrowth::Linear, 4};
  GraphPair g = graphs(layout, false);
  EXPECT_FALSE(g.sparse.sparse());
  expect_same_optimum(g.dense, g.sparse);
}

// A fixed pseudo-random rule that blocks two pairs in five.
bool blocked_pair(std::uint64_t salt, int o, int d) {
  std::uint64_t h = salt ^ (static_cast<std::uint64_t>(o) * 0x9E3779B97F4A7C15ull) ^
                    (static_cast<std::uint64_t>(d) * 0xC2B2AE3D27D4EB4Full);
  h ^= h >> 29, h *= 0xBF58476D1CE4E5B9ull, h ^= h >> 32;
  return h % 5 < 2;
}

// The planner's loop: solve with the certificate testing the pairs it brings in, test the used
// edges, forbid the blocked ones, until a solve changes nothing.
Assignment solve_testing_used_edges(BipartiteGraph& g, const std::function<bool(int, int)>& is_open,
                                    const HiddenFrom& hidden = {}) {
  Assignment b;
  for (bool changed = true; changed;) {
    b = g.solve(is_open, hidden);
    changed = false;
    for (std::size_t r = 0; r < b.col_of_row.size(); ++r) {
      const int c = b.col_of_row[r], d = static_cast<int>(r);
      if (c < 0 || g.state(c, d) != EdgeState::Untested) continue;
      if (is_open(c, d)) {
        g.confirm(c, d);
      } else {
        g.forbid(c, d);
        changed = true;
      }
    }
  }
  return b;
}

// The planner's loop with the certificate's pairs tested as it brings them in: a pair is blocked
// by a fixed pseudo-random rule; the dense oracle knows every blocked pair from the start.
TEST(SparseGraph, CertificateThatTestsItsPairsReachesTheOptimumOverTheOpenPairs) {
  std::mt19937_64 rng(33);
  std::atomic<std::size_t> refused{0}, admitted{0};
  for (int trial = 0; trial < 60; ++trial) {
    const Layout layout = random_layout(trial, 150, BoundGrowth::Linear, rng);
    const std::size_t no = layout.objects.size(), nd = layout.destinations.size();
    const std::uint64_t salt = rng();
    auto blocked = [salt](int o, int d) { return blocked_pair(salt, o, d); };
    GraphPair g = graphs(layout, false);
    for (int d = 0; d < static_cast<int>(nd); ++d)
      for (int o = 0; o < static_cast<int>(no); ++o)
        if (blocked(o, d)) g.dense.forbid(o, d);
    auto is_open = [&](int o, int d) {  // the certificate may call it from two threads
      ++(blocked(o, d) ? refused : admitted);
      return !blocked(o, d);
    };
    SCOPED_TRACE("trial " + std::to_string(trial));
    const Assignment b = solve_testing_used_edges(g.sparse, is_open);
    const Assignment a = g.dense.solve();
    ASSERT_EQ(a.matched, b.matched);
    ASSERT_NEAR(a.cost, b.cost, 1e-9 * std::fabs(a.cost) + 1e-300);
    for (std::size_t r = 0; r < b.col_of_row.size(); ++r)
      ASSERT_FALSE(b.col_of_row[r] >= 0 && blocked(b.col_of_row[r], static_cast<int>(r)));
  }
  EXPECT_GT(refused, 1000u);  // the certificate met blocked pairs and left them out
  EXPECT_GT(admitted, 100u);
}

// A wall along x = the objects' median x blocks every pair across it (and the pseudo-random
// rule two pairs in five on either side); `hidden` reports the boxes wholly across the wall from
// a destination. The certificate asks `is_open` about no pair across the wall that a hidden box
// held, and reaches the dense optimum over the open pairs all the same.
TEST(SparseGraph, CertificateSkipsHiddenBoxesAndKeepsTheOptimum) {
  std::mt19937_64 rng(35);
  std::atomic<std::size_t> hidden_boxes{0}, asked_across{0}, asked_across_before{0};
  for (int trial = 0; trial < 40; ++trial) {
    Layout layout = random_layout(trial, 10, BoundGrowth::Linear, rng);
    layout.objects = sites_of(static_cast<Shape>(trial % 7), 300 + rng() % 200, rng);
    layout.destinations = sites_of(static_cast<Shape>(trial % 7), 250 + rng() % 200, rng);
    layout.hidden_from_blocks = trial % 4 == 3 ? 16 : 0;  // asked in big rows only, or always
    std::vector<double> xs;
    for (const Site& p : layout.objects) xs.push_back(p.x);
    std::nth_element(xs.begin(), xs.begin() + static_cast<std::ptrdiff_t>(xs.size() / 2), xs.end());
    const double wall = xs[xs.size() / 2];
    const auto side = [wall](double x) { return x < wall ? -1 : x > wall ? 1 : 0; };
    const std::uint64_t salt = rng();
    const auto across = [&](int o, int d) {
      return side(layout.objects[static_cast<std::size_t>(o)].x) *
                 side(layout.destinations[static_cast<std::size_t>(d)].x) <
             0;
    };
    const auto blocked = [&](int o, int d) { return across(o, d) || blocked_pair(salt, o, d); };
    const auto hidden = [&](int d, const SiteBox& box) {
      const int s = side(layout.destinations[static_cast<std::size_t>(d)].x);
      const bool h = (s < 0 && box.min.x > wall) || (s > 0 && box.max.x < wall);
      if (h) ++hidden_boxes;
      return h;
    };
    std::atomic<std::size_t>* count = &asked_across;
    const auto is_open = [&](int o, int d) {
      if (across(o, d)) ++*count;
      return !blocked(o, d);
    };
    GraphPair g = graphs(layout, false), plain = graphs(layout, false);
    ASSERT_TRUE(g.sparse.sparse());
    for (int d = 0; d < static_cast<int>(layout.destinations.size()); ++d)
      for (int o = 0; o < static_cast<int>(layout.objects.size()); ++o)
        if (blocked(o, d)) g.dense.forbid(o, d);
    SCOPED_TRACE("trial " + std::to_string(trial));
    const Assignment b = solve_testing_used_edges(g.sparse, is_open, hidden);
    const Assignment a = g.dense.solve();
    ASSERT_EQ(a.matched, b.matched);
    ASSERT_NEAR(a.cost, b.cost, 1e-9 * std::fabs(a.cost) + 1e-300);
    for (std::size_t r = 0; r < b.col_of_row.size(); ++r)
      ASSERT_FALSE(b.col_of_row[r] >= 0 && blocked(b.col_of_row[r], static_cast<int>(r)));
    count = &asked_across_before;  // the same problem without `hidden`, for the comparison
    solve_testing_used_edges(plain.sparse, is_open);
  }
  EXPECT_GT(hidden_boxes, 1000u);
  EXPECT_LT(asked_across * 4, asked_across_before.load());
  std::printf("%zu hidden boxes; pairs across the wall asked: %zu with them, %zu without\n",
              hidden_boxes.load(), asked_across.load(), asked_across_before.load());
}

// The certificate checks its rows on two threads: the same tests, the same answers in the same
// order, so the same assignment, duals and pair states as on one thread.
TEST(SparseGraph, CertificateOnTwoThreadsGivesTheOneThreadAnswer) {
  std::mt19937_64 rng(34);
  for (int trial = 0; trial < 4; ++trial) {
    Layout layout = random_layout(trial, 10, BoundGrowth::Linear, rng);
    layout.objects = sites_of(Shape::Uniform, 700 + rng() % 300, rng);
    layout.destinations = sites_of(Shape::Uniform, 600 + rng() % 300, rng);
    const std::uint64_t salt = rng();
    std::atomic<std::size_t> calls{0};
    auto is_open = [&](int o, int d) {
      ++calls;
      return !blocked_pair(salt, o, d);
    };
    Layout one_thread = layout;
    one_thread.threads = 1;
    GraphPair two = graphs(layout, false), one = graphs(one_thread, false);
    ASSERT_TRUE(two.sparse.sparse() && one.sparse.sparse());
    const Assignment a = solve_testing_used_edges(two.sparse, is_open);
    const std::size_t two_calls = calls.exchange(0);
    const Assignment b = solve_testing_used_edges(one.sparse, is_open);
    SCOPED_TRACE("trial " + std::to_string(trial));
    EXPECT_EQ(two_calls, calls.load());
    EXPECT_GT(two_calls, 1000u);
    ASSERT_EQ(a.col_of_row, b.col_of_row);
    ASSERT_EQ(a.row_potential, b.row_potential);
    ASSERT_EQ(a.col_potential, b.col_potential);
    for (int d = 0; d < static_cast<int>(layout.destinations.size()); ++d)
      for (int o = 0; o < static_cast<int>(layout.objects.size()); ++o)
        ASSERT_EQ(two.sparse.state(o, d), one.sparse.state(o, d)) << o << ", " << d;
  }
}

// --- The grid's nearest sites against brute force (the sparse graph's candidates) ---

#include "site_grid.hpp"

// The shapes the grid is tested on. Not Tiny or Huge: their squared distances underflow or
// overflow, which is why the sparse graph gives the grid normalised sites.
const Shape kGridShapes[] = {Shape::Uniform, Shape::Clustered, Shape::Duplicates, Shape::Collinear,
                             Shape::FarOffset};

TEST(SiteGrid, NearestSitesAreTheBruteForceOnesOnEveryShape) {
  std::mt19937_64 rng(44);
  std::size_t queries = 0;
  for (int trial = 0; trial < 70; ++trial) {
    const Shape shape = kGridShapes[trial % 5];
    const std::vector<Site> sites = sites_of(shape, 1 + rng() % 400, rng);
    std::vector<Site> probes = sites_of(shape, 30, rng);
    // And five far beyond the sites' box, each way (objects far from a lattice's block of
    // destinations): the walk stops on the distance to the cells it has not visited.
    double lo_x = HUGE_VAL, lo_y = HUGE_VAL, hi_x = -HUGE_VAL, hi_y = -HUGE_VAL;
    for (const Site& p : sites)
      lo_x = std::min(lo_x, p.x), lo_y = std::min(lo_y, p.y), hi_x = std::max(hi_x, p.x),
      hi_y = std::max(hi_y, p.y);
    const double w = std::max({hi_x - lo_x, hi_y - lo_y, 1.0});
    for (int f = 0; f < 5; ++f) {
      const double t = std::uniform_real_distribution<double>(-1, 2)(rng);
      const double far = w * (1 + static_cast<double>(rng() % 4));
      const Site edge[] = {{lo_x - far, lo_y + t * w},
                           {hi_x + far, lo_y + t * w},
                           {lo_x + t * w, lo_y - far},
                           {lo_x + t * w, hi_y + far},
                           {lo_x - far, hi_y + far}};
      probes.push_back(edge[f]);
    }
    const SiteGrid grid(sites);
    for (const Site& q : probes) {
      const std::size_t k = rng() % 70;
      std::vector<std::pair<double, int>> all;  // (squared distance, index): ties by index
      for (std::size_t i = 0; i < sites.size(); ++i) {
        const double dx = sites[i].x - q.x, dy = sites[i].y - q.y;
        all.push_back({dx * dx + dy * dy, static_cast<int>(i)});
      }
      std::sort(all.begin(), all.end());
      std::vector<int> expected;
      for (std::size_t i = 0; i < std::min(k, all.size()); ++i) expected.push_back(all[i].second);
      ASSERT_EQ(grid.nearest(q, k), expected) << "trial " << trial << ", k " << k;
      ++queries;
    }
  }
  EXPECT_EQ(queries, 70u * 35u);
}

// The certificate's range query: block by block, with blocks and cells pruned by the largest
// weight they hold, it must find every site within radius(weight) of the probe, as brute force
// over all sites does, and never skip a cell that the plain walk would have visited unpruned.
TEST(SiteGrid, PrunedBlockWalkFindsEverySiteTheBruteForceFinds) {
  std::mt19937_64 rng(45);
  std::size_t found = 0;
  for (int trial = 0; trial < 60; ++trial) {
    const Shape shape = kGridShapes[trial % 5];
    const std::vector<Site> sites = sites_of(shape, 1 + rng() % 600, rng);
    const std::vector<Site> probes = sites_of(shape, 20, rng);
    const SiteGrid grid(sites);
    // Weights mostly small, a few large: the largest sets the walk's radius, as a column
    // potential does in the certificate.
    std::vector<double> weight(sites.size());
    for (double& w : weight) w = rng() % 50 == 0 ? 1.0 : 0.01 * static_cast<double>(rng() % 100);
    const long side = 1 + static_cast<long>(rng() % 5);
    std::vector<double> cell_max(grid.cells(), -1), block_max(grid.blocks(side), -1);
    double largest = 0;
    for (std::size_t i = 0; i < sites.size(); ++i) {
      double& c = cell_max[grid.cell_of_site(static_cast<int>(i))];
      c = std::max(c, weight[i]);
      largest = std::max(largest, weight[i]);
    }
    for (std::size_t cell = 0; cell < cell_max.size(); ++cell) {
      double& b = block_max[grid.block_of_cell(cell, side)];
      b = std::max(b, cell_max[cell]);
    }
    double extent = 0;
    for (const Site& s : sites) extent = std::max({extent, std::fabs(s.x), std::fabs(s.y)});
    for (const Site& q : probes) {
      const double scale = (extent + 1) * 0.2 * static_cast<double>(rng() % 4);
      const auto radius = [&](double w) { return w * scale; };
      std::vector<int> expected, got;
      for (std::size_t i = 0; i < sites.size(); ++i)
        if (std::hypot(sites[i].x - q.x, sites[i].y - q.y) < radius(weight[i]))
          expected.push_back(static_cast<int>(i));
      std::vector<std::size_t> plain_cells, all_cells;
      grid.for_each_cell_near(q, radius(largest),
                              [&](std::size_t cell, double) { plain_cells.push_back(cell); });
      grid.for_each_cell_near(
          q, radius(largest), side, [](std::size_t, double) { return true; },
          [&](std::size_t cell, double) { all_cells.push_back(cell); });
      std::sort(plain_cells.begin(), plain_cells.end());
      std::sort(all_cells.begin(), all_cells.end());
      ASSERT_EQ(all_cells, plain_cells) << "trial " << trial << ", side " << side;
      grid.for_each_cell_near(
          q, radius(largest), side,
          [&](std::size_t block, double d) { return d < radius(block_max[block]); },
          [&](std::size_t cell, double d) {
            if (!(d < radius(cell_max[cell]))) return;
            for (const int* it = grid.begin(cell); it != grid.end(cell); ++it)
              if (std::hypot(sites[*it].x - q.x, sites[*it].y - q.y) < radius(weight[*it]))
                got.push_back(*it);
          });
      std::sort(got.begin(), got.end());
      ASSERT_EQ(got, expected) << "trial " << trial << ", side " << side;
      found += got.size();
    }
  }
  EXPECT_GT(found, 1000u);
}

// The outward walk (ring by ring of blocks, while a radius that may shrink reaches) against the
// plain walk: with a fixed radius the same cells, each once; with a radius that shrinks at each
// cell visited, every cell the plain walk finds within the last radius, none twice, and each at
// a distance below the radius of its visit.
TEST(SiteGrid, OutwardWalkVisitsTheCellsThePlainWalkVisits) {
  std::mt19937_64 rng(46);
  std::size_t shrunk = 0;
  for (int trial = 0; trial < 60; ++trial) {
    const Shape shape = kGridShapes[trial % 5];
    const std::vector<Site> sites = sites_of(shape, 1 + rng() % 600, rng);
    const SiteGrid grid(sites);
    const long side = 1 + static_cast<long>(rng() % 5);
    double extent = 0;
    for (const Site& s : sites) extent = std::max({extent, std::fabs(s.x), std::fabs(s.y)});
    for (const Site& q : sites_of(shape, 20, rng)) {
      const double start = (extent + 1) * 0.3 * static_cast<double>(1 + rng() % 4);
      std::vector<std::pair<std::size_t, double>> plain;
      grid.for_each_cell_near(q, start, [&](std::size_t cell, double d) {
        plain.push_back({cell, d});
      });
      for (const bool shrinking : {false, true}) {
        double radius = start;
        std::vector<std::size_t> got;
        grid.for_each_cell_outward(
            q, side, [&] { return radius; }, [](std::size_t, double) { return true; },
            [&](std::size_t cell, double d) {
              ASSERT_LT(d, radius);
              got.push_back(cell);
              if (shrinking) radius *= 0.97;
            });
        std::vector<std::size_t> expected;
        for (const auto& [cell, d] : plain)
          if (d < radius) expected.push_back(cell);
        std::sort(got.begin(), got.end());
        ASSERT_TRUE(std::adjacent_find(got.begin(), got.end()) == got.end());
        if (!shrinking) {
          ASSERT_EQ(got.size(), expected.size()) << "trial " << trial;
        }
        ASSERT_TRUE(std::includes(got.begin(), got.end(), expected.begin(), expected.end()))
            << "trial " << trial << ", side " << side;
        shrunk += shrinking && got.size() < plain.size();
      }
    }
  }
  EXPECT_GT(shrunk, 300u);  // the shrinking radius stopped most walks early
}
