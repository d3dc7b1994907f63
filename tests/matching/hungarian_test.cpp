// The Hungarian solver against brute force, its optimality certificate, degenerate matrices,
// and the warm incremental solver against fresh solves.
#include <nanoplan/matching/bipartite.hpp>
#include <nanoplan/matching/hungarian.hpp>

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <functional>
#include <random>

using namespace nanoplan::matching;

namespace {

// Brute force over partial matchings: best (matched count, -cost) lexicographically.
struct Best {
  int matched = -1;
  double cost = 0;
};
void search(const CostMatrix& m, std::size_t r, std::vector<char>& used, int matched, double cost,
            Best& best) {
  if (r == m.rows) {
    if (matched > best.matched || (matched == best.matched && cost < best.cost))
      best = {matched, cost};
    return;
  }
  search(m, r + 1, used, matched, cost, best);  // row r unmatched
  for (std::size_t c = 0; c < m.cols; ++c)
    if (!used[c] && m.at(r, c) != kForbidden) {
      used[c] = 1;
      search(m, r + 1, used, matched + 1, cost + m.at(r, c), best);
      used[c] = 0;
    }
}
Best brute(const CostMatrix& m) {
  std::vector<char> used(m.cols, 0);
  Best b;
  search(m, 0, used, 0, 0, b);
  return b;
}

CostMatrix random_matrix(std::mt19937_64& rng, std::size_t r, std::size_t c, int forbid_percent,
                         int max_cost) {
  CostMatrix m{r, c, std::vector<double>(r * c)};
  for (auto& x : m.cost) {
    x = static_cast<double>(rng() % (max_cost + 1));
    if (static_cast<int>(rng() % 100) < forbid_percent) x = kForbidden;
  }
  return m;
}

void check_certificate(const CostMatrix& m, const Assignment& a) {
  for (std::size_t r = 0; r < m.rows; ++r)
    for (std::size_t c = 0; c < m.cols; ++c) {
      double x = m.at(r, c);
      if (x == kForbidden) continue;
      double slack = x - a.row_potential[r] - a.col_potential[c];
      ASSERT_GE(slack, -1e-9 * (1 + std::fabs(x))) << r << "," << c;
      if (a.col_of_row[r] == static_cast<int>(c)) {
        ASSERT_LE(std::fabs(slack), 1e-9 * (1 + std::fabs(x)));
      }
    }
}

}  // namespace

TEST(Hungarian, FullModeMatchesBruteForceOnEveryShapeUpTo8) {
  std::mt19937_64 rng(1);
  int infeasible = 0;
  for (std::size_t r = 1; r <= 8; ++r)
    for (std::size_t c = 1; c <= 8; ++c)
      for (int forbid : {0, 25, 60}) {
        int reps = r * c > 30 ? 3 : 12;
        for (int k = 0; k < reps; ++k) {
          CostMatrix m = random_matrix(rng, r, c, forbid, 4);  // many ties
          Best b = brute(m);
          Assignment a = solve_assignment(m, AssignmentMode::Full);
          const int need = static_cast<int>(std::min(r, c));
          if (b.matched < need) {
            EXPECT_EQ(a.status, AssignmentStatus::Infeasible);
            ++infeasible;
            continue;
          }
          ASSERT_EQ(a.status, AssignmentStatus::Ok) << r << "x" << c;
          EXPECT_EQ(a.cost, b.cost) << r << "x" << c;
          EXPECT_EQ(static_cast<int>(a.matched), need);
          if (r <= c) check_certificate(m, a);
        }
      }
  EXPECT_GT(infeasible, 20);
}

TEST(Hungarian, MaximumModeMatchesBruteForceIncluding8x5And5x8) {
  std::mt19937_64 rng(2);
  for (auto [r, c] : std::vector<std::pair<std::size_t, std::size_t>>{
           {8, 5}, {5, 8}, {6, 6}, {3, 7}, {7, 3}, {8, 8}})
    for (int forbid : {0, 30, 70})
      for (int k = 0; k < 6; ++k) {
        CostMatrix m = random_matrix(rng, r, c, forbid, 9);
        Best b = brute(m);
        Assignment a = solve_assignment(m, AssignmentMode::Maximum);
        ASSERT_EQ(a.status, AssignmentStatus::Ok);
        EXPECT_EQ(static_cast<int>(a.matched), b.matched) << r << "x" << c << " forbid " << forbid;
        EXPECT_EQ(a.cost, b.cost) << r << "x" << c << " forbid " << forbid;
      }
}

TEST(Hungarian, CertificateOnLargeRandomInstances) {
  std::mt19937_64 rng(3);
  std::uniform_real_distribution<double> u(0, 1000);
  for (auto [r, c] :
       std::vector<std::pair<std::size_t, std::size_t>>{{300, 300}, {200, 400}, {400, 200}}) {
    CostMatrix m{r, c, std::vector<double>(r * c)};
    for (auto& x : m.cost) x = rng() % 10 < 3 ? kForbidden : u(rng);
    Assignment a = solve_assignment(m, AssignmentMode::Full);
    ASSERT_EQ(a.status, AssignmentStatus::Ok);
    if (r <= c)
      check_certificate(m, a);
    else {
      CostMatrix t{c, r, std::vector<double>(r * c)};
      for (std::size_t i = 0; i < r; ++i)
        for (std::size_t j = 0; j < c; ++j) t.at(j, i) = m.at(i, j);
      Assignment at = solve_assignment(t, AssignmentMode::Full);
      EXPECT_NEAR(at.cost, a.cost, 1e-9 * a.cost);
      check_certificate(t, at);
    }
  }
}

TEST(Hungarian, DegenerateMatrices) {
  CostMatrix equal{5, 5, std::vector<double>(25, 3.0)};
  Assignment a = solve_assignment(equal);
  EXPECT_EQ(a.cost, 15.0);
  EXPECT_EQ(a.col_of_row, (std::vector<int>{0, 1, 2, 3, 4}));  // ties by index, deterministic
  EXPECT_EQ(solve_assignment(equal).col_of_row, a.col_of_row);
  CostMatrix row{1, 4, {4, 2, 2, 9}};
  EXPECT_EQ(solve_assignment(row).col_of_row, (std::vector<int>{1}));
  CostMatrix col{4, 1, {4, 2, 2, 9}};
  EXPECT_EQ(solve_assignment(col).col_of_row,
            (std::vector<int>{-1, 0, -1, -1}));  // row 1 takes the column
  CostMatrix one{3, 3, std::vector<double>(9, kForbidden)};
  one.at(1, 2) = 7;
  EXPECT_EQ(solve_assignment(one).status, AssignmentStatus::Infeasible);
  Assignment mx = solve_assignment(one, AssignmentMode::Maximum);
  EXPECT_EQ(mx.matched, 1u);
  EXPECT_EQ(mx.col_of_row, (std::vector<int>{-1, 2, -1}));
  CostMatrix mixed{2, 2, {1e-300, 1e300, 1e300, 1e-300}};
  Assignment m2 = solve_assignment(mixed);
  EXPECT_EQ(m2.col_of_row, (std::vector<int>{0, 1}));
  EXPECT_EQ(m2.cost, 2e-300);
  CostMatrix bad{1, 2, {1, std::nan("")}};
  EXPECT_THROW(solve_assignment(bad), std::invalid_argument);
  bad.cost[1] = -kForbidden;
  EXPECT_THROW(solve_assignment(bad), std::invalid_argument);
  CostMatrix empty{0, 3, {}};
  EXPECT_EQ(solve_assignment(empty).status, AssignmentStatus::Ok);
}

TEST(Hungarian, IncrementalSolverAgreesWithFreshSolvesAfterEveryChange) {
  std::mt19937_64 rng(4);
  for (int t = 0; t < 1500; ++t) {
    std::size_t r = 1 + rng() % 7, c = 1 + rng() % 9;
    AssignmentMode mode = rng() % 2 ? AssignmentMode::Maximum : AssignmentMode::Full;
    if (mode == AssignmentMode::Full && r > c) std::swap(r, c);
    CostMatrix m = random_matrix(rng, r, c, 15, 5);
    IncrementalAssignment inc(m, mode);
    inc.solve();
    for (int step = 0; step < 6; ++step) {
      std::size_t rr = rng() % r, cc = rng() % c;
      double v = rng() % 3 == 0 ? kForbidden : static_cast<double>(rng() % 9);
      m.at(rr, cc) = v;
      inc.set_cost(rr, cc, v);
      Assignment warm = inc.solve(), fresh = solve_assignment(m, mode);
      ASSERT_EQ(warm.status, fresh.status);
      if (warm.status != AssignmentStatus::Ok) break;
      ASSERT_EQ(warm.cost, fresh.cost);
      ASSERT_EQ(warm.matched, fresh.matched);
      check_certificate(m, warm);
    }
  }
}

TEST(Bipartite, ExtensionReassignsEarlierMatchesAsInFigure1c) {
  // Destination 0 has no straight push at all; destination 1 takes object 1, its cheapest.
  auto safe = [](int, int d) { return d != 0; };
  auto cost = [](int o, int) { return o == 0 ? 5.0 : 1.0; };
  BipartiteGraph g = BipartiteGraph::direct(2, 2, safe, cost);
  auto first = g.assign();
  ASSERT_EQ(first.size(), 1u);
  EXPECT_EQ(first[0].destination, 1);
  EXPECT_EQ(first[0].object, 1);
  g.extend({Edge{1, 0, 10.0, 7}});  // FindPaths: only object 1 reaches destination 0, around
  auto second = g.assign();
  ASSERT_EQ(second.size(), 2u);
  EXPECT_EQ(second[0].object, 1);
  EXPECT_EQ(second[0].path, 7);
  EXPECT_EQ(second[1].object, 0);  // destination 1 was reassigned to object 0
  AssignmentStatus st;
  BipartiteGraph none(2, 2, {}, AssignmentMode::Full);
  EXPECT_TRUE(none.assign(&st).empty());
  EXPECT_EQ(st, AssignmentStatus::Infeasible);
}
