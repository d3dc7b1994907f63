// The order improver and the travel bound, against brute force and against each other.
#include <nanoplan/sequencing/improve.hpp>

#include <gtest/gtest.h>

#include <algorithm>
#include <limits>
#include <numeric>
#include <random>

using namespace nanoplan::sequencing;
using nanoplan::matching::Site;

namespace {

// `n` pushes of random length in a square of side `side`; arcs drawn with probability `density`
// along a hidden random order (so that the graph is acyclic).
TravelProblem random_problem(int n, double density, bool robot, std::uint64_t seed,
                             double side = 100) {
  std::mt19937_64 rng(seed);
  std::uniform_real_distribution<double> u(0, side), coin(0, 1);
  TravelProblem p;
  for (int i = 0; i < n; ++i) {
    p.starts.push_back({u(rng), u(rng)});
    p.ends.push_back({u(rng), u(rng)});
  }
  if (robot) p.robot_start = Site{u(rng), u(rng)};
  p.precedence.nodes = n;
  std::vector<int> hidden(n);
  std::iota(hidden.begin(), hidden.end(), 0);
  std::shuffle(hidden.begin(), hidden.end(), rng);
  for (int a = 0; a < n; ++a)
    for (int b = a + 1; b < n; ++b)
      if (coin(rng) < density) p.precedence.arcs.push_back({hidden[a], hidden[b]});
  return p;
}

// The paper's order of the problem: nearest-next topological sort.
std::vector<int> nearest_next(const TravelProblem& p) {
  std::vector<int> rank(p.precedence.nodes);
  std::iota(rank.begin(), rank.end(), 0);
  const auto r = order_nearest_next(
      p.precedence, [&](int a, int b) { return travel_between(p, a, b); }, rank,
      p.robot_start.has_value());
  EXPECT_TRUE(r.ok);
  return r.order;
}

// The least travel over every permutation that keeps the arcs.
double brute_force(const TravelProblem& p) {
  std::vector<int> order(p.precedence.nodes);
  std::iota(order.begin(), order.end(), 0);
  double best = std::numeric_limits<double>::infinity();
  do {
    if (keeps_precedence(p.precedence, order)) best = std::min(best, travel_of(p, order));
  } while (std::next_permutation(order.begin(), order.end()));
  return best;
}

}  // namespace

TEST(Improve, ExactOrderIsTheBruteForceOptimumAndKeepsEveryArc) {
  for (std::uint64_t seed = 1; seed <= 60; ++seed) {
    const int n = 1 + static_cast<int>(seed % 8);
    const TravelProblem p = random_problem(n, seed % 3 * 0.2, seed % 2 == 0, seed);
    const auto exact = exact_order(p);
    ASSERT_TRUE(exact) << seed;
    EXPECT_TRUE(keeps_precedence(p.precedence, *exact)) << seed;
    EXPECT_NEAR(travel_of(p, *exact), brute_force(p), 1e-9) << seed;
  }
}

TEST(Improve, ExactOrderReportsACycle) {
  TravelProblem p = random_problem(4, 0, false, 3);
  p.precedence.arcs = {{0, 1}, {1, 2}, {2, 0}};
  EXPECT_FALSE(exact_order(p));
}

TEST(Improve, UpToTheExactLimitTheImproverIsExact) {
  for (std::uint64_t seed = 1; seed <= 8; ++seed) {
    const TravelProblem p = random_problem(12, 0.05, seed % 2 == 1, seed);
    const ImproveResult r = improve_order(p, nearest_next(p));
    EXPECT_TRUE(r.exact);
    EXPECT_NEAR(r.travel, travel_of(p, *exact_order(p)), 1e-9);
    ImproveOptions search_only;
    search_only.exact_up_to = 0;  // the local search alone cannot beat the optimum
    EXPECT_GE(improve_order(p, nearest_next(p), search_only).travel, r.travel - 1e-9);
  }
}

TEST(Improve, NoChangeEverBreaksAnArcAndTheTravelNeverRises) {
  for (std::uint64_t seed = 1; seed <= 24; ++seed) {
    const int n = 20 + static_cast<int>(seed * 13 % 180);
    const double density = std::vector<double>{0, 0.005, 0.02, 0.1}[seed % 4];
    const TravelProblem p = random_problem(n, density, seed % 2 == 0, seed);
    const std::vector<int> start = nearest_next(p);
    long changes = 0;
    ImproveOptions o;
    o.exact_up_to = 0;
    o.work_per_push = 300;
    o.seed = seed;
    o.after_move = [&](const std::vector<int>& order) {
      ++changes;
      ASSERT_TRUE(keeps_precedence(p.precedence, order))
          << "seed " << seed << " change " << changes;
    };
    const ImproveResult r = improve_order(p, start, o);
    EXPECT_GT(changes, 0) << seed;
    EXPECT_TRUE(keeps_precedence(p.precedence, r.order)) << seed;
    EXPECT_LE(r.travel, travel_of(p, start)) << seed;
    EXPECT_DOUBLE_EQ(r.travel, travel_of(p, r.order)) << seed;
  }
}

TEST(Improve, TheSameSeedGivesTheSameOrderAndTheBudgetIsWork) {
  const TravelProblem p = random_problem(300, 0.01, false, 7);
  ImproveOptions o;
  const ImproveResult a = improve_order(p, nearest_next(p), o),
                      b = improve_order(p, nearest_next(p), o);
  EXPECT_EQ(a.order, b.order);
  EXPECT_LE(a.work, o.work_per_push * 300 + 64);  // one descent or kick past the budget at most
  o.work_per_push = 0;
  EXPECT_EQ(improve_order(p, nearest_next(p), o).order, nearest_next(p));
}

TEST(Improve, OnUniformPushesItBeatsNearestNextAndStaysAboveTheBound) {
  for (std::uint64_t seed = 1; seed <= 4; ++seed) {
    const TravelProblem p = random_problem(400, 0.002, seed % 2 == 0, seed, 1000);
    const double paper = travel_of(p, nearest_next(p));
    const ImproveResult r = improve_order(p, nearest_next(p));
    const double bound = travel_lower_bound(p);
    EXPECT_LT(r.travel, 0.95 * paper) << seed;
    EXPECT_LE(bound, r.travel) << seed;
  }
}

TEST(TravelBound, IsBelowTheOptimumOfSmallProblems) {
  for (std::uint64_t seed = 1; seed <= 40; ++seed) {
    const int n = 1 + static_cast<int>(seed % 8);
    const TravelProblem p = random_problem(n, seed % 2 * 0.3, seed % 3 == 0, seed);
    const double bound = travel_lower_bound(p);
    EXPECT_GE(bound, 0);
    EXPECT_LE(bound, brute_force(p) * (1 + 1e-12)) << seed;
  }
}

TEST(TravelBound, IsTheBestPredecessorAssignmentOfTinyProblems) {
  // Brute force over every map of starts to distinct predecessors (the robot start or another
  // push's end, never its own): the bound must be exactly that minimum.
  for (std::uint64_t seed = 1; seed <= 30; ++seed) {
    const int n = 2 + static_cast<int>(seed % 5);
    const TravelProblem p = random_problem(n, 0, seed % 2 == 0, seed);
    std::vector<int> rows(n + 1);  // row 0: the tip's start; row i + 1: the end of push i
    std::iota(rows.begin(), rows.end(), 0);
    double best = std::numeric_limits<double>::infinity();
    do {  // rows[j] precedes push j; rows[n] is the one left over
      double sum = 0;
      bool ok = true;
      for (int j = 0; j < n && ok; ++j) {
        ok = rows[j] != j + 1;
        sum += rows[j] == 0 ? travel_between(p, -1, j) : travel_between(p, rows[j] - 1, j);
      }
      if (ok) best = std::min(best, sum);
    } while (std::next_permutation(rows.begin(), rows.end()));
    EXPECT_NEAR(travel_lower_bound(p), best, 1e-9 * (1 + best)) << seed;
  }
}

TEST(TravelBound, TheSparseCertifiedSolverAgreesWithTheDenseOne) {
  TravelBoundOptions dense, sparse;
  dense.dense_up_to = 1 << 30, sparse.dense_up_to = 0;
  for (std::uint64_t seed = 1; seed <= 6; ++seed) {
    const int n = 100 + 150 * static_cast<int>(seed % 3);
    const TravelProblem p = random_problem(n, 0, true, seed, 1000);
    const double d = travel_lower_bound(p, dense), s = travel_lower_bound(p, sparse);
    EXPECT_NEAR(s, d, 1e-9 * d) << seed;
    for (int candidates : {1, 8}) {  // fewer candidates: more certificate rounds, same optimum
      TravelBoundOptions few = sparse;
      few.candidates = candidates;
      EXPECT_NEAR(travel_lower_bound(p, few), d, 1e-9 * d) << seed << " " << candidates;
    }
    // Without a robot start the sparse bound gives up at most the reach from the box's centre.
    TravelProblem free_start = p;
    free_start.robot_start.reset();
    const double fd = travel_lower_bound(free_start, dense);
    const double fs = travel_lower_bound(free_start, sparse);
    EXPECT_LE(fs, fd * (1 + 1e-12)) << seed;
    EXPECT_GE(fs, fd - 1000 * std::sqrt(0.5) * (1 + 1e-9)) << seed;
  }
}

// Pushes that all go one way, across a gap (their starts in one half, their ends in the other):
// the sparse solver seeks each start's candidates a mean push away (travel.cpp), and its
// certified bound is still the dense one.
TEST(TravelBound, PushesThatAllGoOneWayKeepTheDenseBound) {
  TravelBoundOptions dense, sparse;
  dense.dense_up_to = 1 << 30, sparse.dense_up_to = 0;
  for (std::uint64_t seed = 1; seed <= 6; ++seed) {
    TravelProblem p = random_problem(200 + 100 * static_cast<int>(seed % 3), 0, true, seed, 1000);
    for (std::size_t i = 0; i < p.starts.size(); ++i) {
      p.starts[i].x *= 0.4;
      p.ends[i].x = 600 + 0.4 * p.ends[i].x;
      if (seed > 3) std::swap(p.starts[i], p.ends[i]);  // the other way
    }
    const double d = travel_lower_bound(p, dense);
    EXPECT_NEAR(travel_lower_bound(p, sparse), d, 1e-9 * d) << seed;
    TravelBoundOptions few = sparse;
    few.candidates = 2;
    EXPECT_NEAR(travel_lower_bound(p, few), d, 1e-9 * d) << seed;
    // Without a robot start, within the reach from the starts' box centre (as above).
    p.robot_start.reset();
    const double fd = travel_lower_bound(p, dense), fs = travel_lower_bound(p, sparse);
    EXPECT_LE(fs, fd * (1 + 1e-12)) << seed;
    EXPECT_GE(fs, fd - 1000 * std::sqrt(0.5) * (1 + 1e-9)) << seed;
  }
}

TEST(TravelBound, PreconditionsAreChecked) {
  TravelProblem p = random_problem(3, 0, false, 1);
  p.ends.pop_back();
  EXPECT_THROW(travel_lower_bound(p), std::invalid_argument);
  p = random_problem(3, 0, false, 1);
  p.starts[1].x = std::numeric_limits<double>::quiet_NaN();
  EXPECT_THROW(travel_lower_bound(p), std::invalid_argument);
  p = random_problem(3, 0, false, 1);
  TravelBoundOptions none;
  none.candidates = 0;
  EXPECT_THROW(travel_lower_bound(p, none), std::invalid_argument);
  EXPECT_THROW(improve_order(p, {0, 1}), std::invalid_argument);
  p.precedence.arcs = {{1, 0}};
  EXPECT_THROW(improve_order(p, {0, 1, 2}), std::invalid_argument);
  p.precedence.arcs = {{0, 3}};  // names no node
  EXPECT_FALSE(keeps_precedence(p.precedence, {0, 1, 2}));
  EXPECT_THROW(improve_order(p, {0, 1, 2}), std::invalid_argument);
  EXPECT_THROW(exact_order(p), std::invalid_argument);
  EXPECT_THROW(exact_order(random_problem(17, 0, false, 1)), std::invalid_argument);
}
