// The planner's stages against their oracles: the lazily tested assignment against the dense
// solve over every straight push, and the precedence graph's incremental rebuild against a
// full build after exchanges and reroutes.
#include "assignment.hpp"
#include "context.hpp"
#include "eligibility.hpp"
#include "precedence.hpp"
#include "reroute.hpp"

#include <nanoplan/matching/hungarian.hpp>
#include <nanoplan/scenes/generate.hpp>

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <random>
#include <set>
#include <string>
#include <tuple>

using namespace nanoplan;
using namespace nanoplan::pipeline;

namespace {

Scene generated(const char* layout, int objects, std::uint64_t seed, double density = 0.2,
                int destinations = -1) {
  GenerateOptions g;
  g.layout = layout, g.objects = objects, g.seed = seed, g.density = density;
  g.destinations = destinations;
  return generate_scene(g);
}

std::set<std::pair<int, int>> arc_set(const PushGraph& g) {
  return {g.pg.arcs.begin(), g.pg.arcs.end()};
}

}  // namespace

TEST(Stages, LazyAssignmentEqualsTheDenseSolveOverEveryStraightPush) {
  int checked = 0;
  for (std::uint64_t seed = 1; seed <= 4; ++seed)
    for (const char* layout : {"uniform", "cups", "wires"}) {
      const Scene s = generated(layout, 40, seed);
      const PlannerOptions o;
      Progress quiet({});
      Context ctx(s, o, quiet);
      const Eligibility el = find_eligibility(ctx);
      for (TypeProblem& tp : type_problems(ctx, el)) {
        assign_with_lazy_edges(ctx, tp, false);
        matching::CostMatrix m{tp.dests.size(), tp.objs.size(), {}};
        for (size_t r = 0; r < m.rows; ++r)
          for (size_t c = 0; c < m.cols; ++c) {
            const Point& a = s.objects[tp.objs[c]].at;
            const Point& b = s.destinations[tp.dests[r]].at;
            m.cost.push_back(ctx.cspace().segment_is_safe(a, b) ? ctx.cost_of({a, b})
                                                                : matching::kForbidden);
          }
        const auto dense = matching::solve_assignment(m, matching::AssignmentMode::Maximum);
        size_t matched = 0;
        double cost = 0;
        for (size_t r = 0; r < tp.match.size(); ++r)
          if (tp.match[r] >= 0) {
            ++matched, cost += m.at(r, static_cast<size_t>(tp.match[r]));
            EXPECT_NE(m.at(r, static_cast<size_t>(tp.match[r])), matching::kForbidden);
          }
        EXPECT_EQ(matched, dense.matched) << layout << " " << seed;
        EXPECT_NEAR(cost, dense.cost, 1e-9 * std::max(1.0, dense.cost)) << layout << " " << seed;
        ++checked;
      }
    }
  EXPECT_GE(checked, 12);
}

// FindPaths' answers kept from a plan of the scene (the squared fallback's case, and a second
// plan at the same cost; in paper and geodesic mode) against a fresh context's searches: the
// same edge states and costs for every pair, the same matches and paths, and no search again
// for a row that was answered.
TEST(Stages, KeptSearchesGiveTheGraphThatSearchingAgainGives) {
  int compared = 0, rows_read = 0;
  const std::pair<CostKind, AssignmentMode> variants[] = {
      {CostKind::SquaredLength, AssignmentMode::Paper},
      {CostKind::Length, AssignmentMode::Paper},
      {CostKind::SquaredLength, AssignmentMode::Geodesic}};
  for (std::uint64_t seed = 1; seed <= 2; ++seed)
    for (const char* layout : {"corridor", "cups", "uniform"})
      for (const auto& [second, mode] : variants) {
        const Scene s = generated(layout, 60, seed);
        const std::string what = std::string(layout) + " seed " + std::to_string(seed) +
                                 (mode == AssignmentMode::Geodesic ? " geodesic" : "");
        Progress quiet({});
        PlannerOptions first_options;
        first_options.assignment = mode;
        Context ctx(s, first_options, quiet);
        const Eligibility el = find_eligibility(ctx);
        std::vector<TypeProblem> first = type_problems(ctx, el);
        std::set<std::pair<std::string, int>> answered;  // (type, destination)
        for (TypeProblem& tp : first) {
          assign_type(ctx, tp, nullptr);
          for (size_t r = 0; r < tp.dests.size(); ++r)
            if (tp.searched[r]) answered.insert({tp.type, tp.dests[r]});
        }
        keep_searches(ctx, first);
        ctx.set_cost(second);
        const long before = ctx.counters().path_searches;
        std::vector<TypeProblem> again = type_problems(ctx, el);
        for (TypeProblem& tp : again) assign_type(ctx, tp, nullptr);

        PlannerOptions fresh_options = first_options;
        fresh_options.cost = second;
        Context fresh(s, fresh_options, quiet);
        std::vector<TypeProblem> searched = type_problems(fresh, find_eligibility(fresh));
        for (TypeProblem& tp : searched) assign_type(fresh, tp, nullptr);

        ASSERT_EQ(again.size(), searched.size()) << what;
        long new_rows = 0;
        for (size_t p = 0; p < again.size(); ++p) {
          const TypeProblem &a = again[p], &b = searched[p];
          ASSERT_EQ(a.dests, b.dests) << what;
          ASSERT_EQ(a.objs, b.objs) << what;
          EXPECT_EQ(a.match, b.match) << what;
          EXPECT_EQ(a.searched, b.searched) << what;
          for (size_t r = 0; r < a.dests.size(); ++r) {
            if (a.searched[r]) {
              const bool read = answered.count({a.type, a.dests[r]}) > 0;
              new_rows += !read, rows_read += read;
            }
            for (size_t c = 0; c < a.objs.size(); ++c) {
              const int ci = static_cast<int>(c), ri = static_cast<int>(r);
              EXPECT_EQ(a.graph.state(ci, ri), b.graph.state(ci, ri)) << what;
              EXPECT_EQ(a.graph.cost(ci, ri), b.graph.cost(ci, ri)) << what;
            }
            if (a.match[r] >= 0) {
              EXPECT_EQ(push_path(ctx, a, static_cast<int>(r)),
                        push_path(fresh, b, static_cast<int>(r)))
                  << what;
            }
          }
        }
        EXPECT_EQ(ctx.counters().path_searches - before, new_rows) << what;
        ++compared;
      }
  EXPECT_EQ(compared, 18);
  EXPECT_GT(rows_read, 20);  // the corridor's rows are all searched
}

// The optimum of a type problem's assignment: how many destinations it covers and at what cost,
// each matched edge open.
std::pair<std::size_t, double> assigned(const std::vector<TypeProblem>& problems) {
  std::size_t matched = 0;
  double cost = 0;
  for (const TypeProblem& tp : problems)
    for (size_t r = 0; r < tp.match.size(); ++r) {
      if (tp.match[r] < 0) continue;
      EXPECT_EQ(tp.graph.state(tp.match[r], static_cast<int>(r)), matching::EdgeState::Open);
      ++matched, cost += tp.graph.cost(tp.match[r], static_cast<int>(r));
    }
  return {matched, cost};
}

// Each pair that `partial` holds forbidden on a row both searched, and not as one its search
// stopped short of, is forbidden in `whole` too: its object is truly out of reach. The number of
// rows compared.
int expect_forbidden_only_out_of_reach(const std::vector<TypeProblem>& partial,
                                       const std::vector<TypeProblem>& whole,
                                       const std::string& what) {
  int rows = 0;
  for (size_t p = 0; p < partial.size() && p < whole.size(); ++p) {
    const TypeProblem &a = partial[p], &b = whole[p];
    for (size_t r = 0; r < a.dests.size(); ++r) {
      if (!a.searched[r] || !b.searched[r]) continue;
      std::vector<char> left(a.objs.size(), 0);
      if (r < a.unsearched.size())
        for (int c : a.unsearched[r]) left[static_cast<size_t>(c)] = 1;
      for (size_t c = 0; c < a.objs.size(); ++c) {
        const int ci = static_cast<int>(c), ri = static_cast<int>(r);
        if (a.graph.state(ci, ri) == matching::EdgeState::Forbidden && !left[c]) {
          EXPECT_EQ(b.graph.state(ci, ri), matching::EdgeState::Forbidden) << what;
        }
      }
      ++rows;
    }
  }
  return rows;
}

// FindPaths' first search stopped at a destination's nearest objects, the further searches
// where the duals ask, against searching every object at once (find_paths_nearest 0): the same
// optimum in paper and geodesic mode, for length and squared length, and again in a second plan
// that reads the first plan's answers at the other cost (the squared fallback's case), whose rows
// must still know which objects their searches stopped short of.
TEST(Stages, SearchesStoppedAtTheNearestObjectsKeepTheOptimum) {
  int compared = 0, stopped_short = 0, searched_further = 0, rows_compared = 0;
  long answers_read = 0;
  const std::pair<CostKind, AssignmentMode> variants[] = {
      {CostKind::Length, AssignmentMode::Paper},
      {CostKind::SquaredLength, AssignmentMode::Paper},
      {CostKind::Length, AssignmentMode::Geodesic}};
  Progress quiet({});
  const auto solve = [&](Context& ctx) {
    std::vector<TypeProblem> problems = type_problems(ctx, find_eligibility(ctx));
    for (TypeProblem& tp : problems) assign_type(ctx, tp, nullptr);
    return problems;
  };
  for (std::uint64_t seed = 1; seed <= 3; ++seed)
    for (const auto& [layout, objects] :
         {std::pair{"corridor", 60}, std::pair{"cups", 120}, std::pair{"uniform", 160}})
      for (const auto& [cost, mode] : variants)
        for (int nearest : {1, 5}) {
          const Scene s = generated(layout, objects, seed);
          const std::string what = std::string(layout) + " seed " + std::to_string(seed) +
                                   " nearest " + std::to_string(nearest) +
                                   (mode == AssignmentMode::Geodesic ? " geodesic" : "");
          PlannerOptions all, few;
          all.cost = few.cost = cost, all.assignment = few.assignment = mode;
          all.find_paths_nearest = 0, few.find_paths_nearest = nearest;
          Context whole(s, all, quiet), partial(s, few, quiet);
          const std::vector<TypeProblem> a = solve(whole);
          std::vector<TypeProblem> b = solve(partial);
          rows_compared += expect_forbidden_only_out_of_reach(b, a, what);
          const auto [matched, optimum] = assigned(a);
          const auto [matched_b, cost_b] = assigned(b);
          EXPECT_EQ(matched, matched_b) << what;
          EXPECT_NEAR(optimum, cost_b, 1e-9 * std::max(1.0, optimum)) << what;
          long rows = 0;
          for (const TypeProblem& tp : b) {
            rows += std::count(tp.searched.begin(), tp.searched.end(), 1);
            for (const auto& left : tp.unsearched) stopped_short += !left.empty();
          }
          searched_further += partial.counters().path_searches > rows;
          if (mode == AssignmentMode::Geodesic) continue;
          // A second plan at the other cost reading the first plan's answers.
          const CostKind other =
              cost == CostKind::Length ? CostKind::SquaredLength : CostKind::Length;
          keep_searches(partial, b);
          partial.set_cost(other);
          PlannerOptions fresh_options = all;
          fresh_options.cost = other;
          Context fresh(s, fresh_options, quiet);
          const std::vector<TypeProblem> f = solve(fresh), k = solve(partial);
          rows_compared += expect_forbidden_only_out_of_reach(k, f, what + " kept");
          answers_read += partial.counters().answers_read;
          const auto [matched_f, optimum_f] = assigned(f);
          const auto [matched_k, cost_k] = assigned(k);
          EXPECT_EQ(matched_f, matched_k) << what << " kept";
          EXPECT_NEAR(optimum_f, cost_k, 1e-9 * std::max(1.0, optimum_f)) << what << " kept";
          ++compared;
        }
  EXPECT_EQ(compared, 36);
  EXPECT_GT(rows_compared, 1500);
  EXPECT_GT(answers_read, 300);     // the second plans read the first plans' answers
  EXPECT_GT(stopped_short, 100);    // rows whose optimum needed none of the objects left
  EXPECT_GT(searched_further, 20);  // problems whose duals asked for more
}

TEST(Stages, IncrementalRebuildEqualsAFullBuildAfterExchangesAndReroutes) {
  std::mt19937_64 rng(3);
  int compared = 0, with_arcs = 0;
  for (std::uint64_t seed = 1; seed <= 3; ++seed)
    for (double density : {0.2, 0.3, 0.0}) {
      // Density 0: a lattice target, a tenth as many destinations as objects, so that most
      // objects never move (their starts come from the builder's index, not its pushes).
      const Scene s = density > 0 ? generated("discs", 40, seed, density)
                                  : generated("lattice", 300, seed, 0.2, 30);
      const PlannerOptions o;
      Progress quiet({});
      Context ctx(s, o, quiet);
      const Plan plan = plan_scene(s, o);
      std::vector<Push> pushes;
      auto index_of = [](const auto& items, const std::string& id) {
        return static_cast<int>(
            std::find_if(items.begin(), items.end(), [&](const auto& x) { return x.id == id; }) -
            items.begin());
      };
      std::set<int> seen;
      for (const Step& st : plan.steps) {
        const int obj = index_of(s.objects, st.object);
        if (!st.destination || !seen.insert(obj).second) continue;  // one push per object
        pushes.push_back({obj, index_of(s.destinations, *st.destination), st.path});
      }
      const PrecedenceBuilder builder(ctx);
      PushGraph g = builder.build(pushes);
      for (int trial = 0; trial < 30 && pushes.size() >= 2; ++trial) {
        std::vector<Push> next = pushes;
        std::vector<int> changed;
        const int i = static_cast<int>(rng() % pushes.size());
        const int j = static_cast<int>(rng() % pushes.size());
        if (trial % 2 == 0 && i != j) {  // exchange destinations
          auto pa = ctx.find_path(next[i].path.front(), pushes[j].path.back());
          auto pb = ctx.find_path(next[j].path.front(), pushes[i].path.back());
          if (!pa || !pb) continue;
          next[i].path = *pa, next[i].destination = pushes[j].destination;
          next[j].path = *pb, next[j].destination = pushes[i].destination;
          changed = {i, j};
        } else {  // reroute through a nearby waypoint
          const Point a = next[i].path.front(), b = next[i].path.back();
          const Point w{(a.x + b.x) / 2 + double(rng() % 9) - 4,
                        (a.y + b.y) / 2 + double(rng() % 9) - 4};
          if (!ctx.cspace().segment_is_safe(a, w) || !ctx.cspace().segment_is_safe(w, b)) continue;
          next[i].path = {a, w, b};
          changed = {i};
        }
        const PushGraph full = builder.build(next), incremental = builder.rebuild(g, next, changed);
        ASSERT_EQ(arc_set(full), arc_set(incremental)) << "seed " << seed << " trial " << trial;
        ASSERT_EQ(full.conflicts, incremental.conflicts);
        ASSERT_EQ(sequencing::cyclic_components(full.pg),
                  sequencing::cyclic_components(incremental.pg));
        ++compared, with_arcs += !full.pg.arcs.empty();
        pushes = next, g = incremental;  // go on from the incremental graph, as the resolver does
      }
    }
  EXPECT_GE(compared, 60);
  EXPECT_GE(with_arcs, 30);
}

// The resting places near a box, as the cycle resolver and the incremental rebuild ask for them
// (the pushes' ends from the pushes, the starts from an index), against every resting place
// filtered by near_box: the same places in the same order, whose order the arcs and the
// reroutes' avoided discs follow. Objects pushed once, twice (through a buffer spot) or never,
// boxes of every size and margins from zero; a graph of other pushes' objects is refused.
TEST(Stages, RestsNearABoxAreEveryRestFilteredInItsOrder) {
  std::mt19937_64 rng(8);
  int compared = 0, found = 0, sparse = 0;
  for (std::uint64_t seed = 1; seed <= 4; ++seed) {
    const Scene s = generated("lattice", 400, seed, 0.2, 60);
    const PlannerOptions o;
    Progress quiet({});
    Context ctx(s, o, quiet);
    Box all = empty_box();
    for (const Object& ob : s.objects) grow(all, ob.at);
    std::uniform_real_distribution<double> x(all.min.x, all.max.x), y(all.min.y, all.max.y);
    // Pushes to every destination (about 80) or to a quarter of them (most objects never move).
    const size_t targets = seed % 2 ? s.destinations.size() : s.destinations.size() / 4;
    std::vector<Push> pushes;
    for (size_t d = 0; d < targets; ++d) {
      const int obj = static_cast<int>(rng() % s.objects.size());
      const Point a = s.objects[static_cast<size_t>(obj)].at, b = s.destinations[d].at;
      if (d % 3 == 0) {  // through a buffer spot: two pushes of one object
        const Point w{x(rng), y(rng)};
        pushes.push_back({obj, -1, {a, w}});
        pushes.push_back({obj, static_cast<int>(d), {w, b}});
      } else {
        pushes.push_back({obj, static_cast<int>(d), {a, b}});
      }
    }
    const PrecedenceBuilder builder(ctx);
    const std::vector<Rest> every = builder.rests(pushes);
    const PushGraph g = builder.build(pushes);
    std::set<int> moved;
    for (const Push& p : pushes) moved.insert(p.object);
    sparse += 8 * moved.size() < s.objects.size();
    for (int trial = 0; trial < 200; ++trial) {
      Box b = empty_box();
      grow(b, Point{x(rng), y(rng)});
      if (trial % 4) grow(b, Point{x(rng), y(rng)});  // else a point
      const double margin = trial % 5 == 0 ? 0.0 : builder.max_interference() * (trial % 7);
      std::vector<std::tuple<int, int, int, double, double>> expected, got;
      for (const Rest& r : every)
        if (near_box(b, r.at, margin))
          expected.emplace_back(r.object, r.after, r.before, r.at.x, r.at.y);
      for (const Rest& r : builder.rests_near(g, pushes, b, margin))
        got.emplace_back(r.object, r.after, r.before, r.at.x, r.at.y);
      ASSERT_EQ(got, expected) << "seed " << seed << " trial " << trial;
      ++compared, found += static_cast<int>(got.size());
    }
    std::vector<Push> other = pushes;
    other[0].object = (other[0].object + 1) % static_cast<int>(s.objects.size());
    EXPECT_THROW(builder.rests_near(g, other, all, 0), std::invalid_argument);
    EXPECT_THROW(builder.rebuild(g, other, {0}), std::invalid_argument);
    other.pop_back();
    EXPECT_THROW(builder.rests_near(g, other, all, 0), std::invalid_argument);
  }
  EXPECT_EQ(compared, 800);
  EXPECT_EQ(sparse, 2);  // scenes where most objects never move
  EXPECT_GT(found, 3000);
}

// The local reroute (a C-space cut to the push's surroundings) against the reroute over every
// resting object, its oracle: when it decides, the same verdict and a path as short.
TEST(Stages, LocalRerouteAgreesWithTheRerouteAroundEveryRestingObject) {
  std::mt19937_64 rng(5);
  int decided = 0, found = 0, none = 0;
  for (std::uint64_t seed = 1; seed <= 3; ++seed) {
    const Scene s = generated("discs", 400, seed, 0.3);
    const PlannerOptions o;
    Progress quiet({});
    Context ctx(s, o, quiet);
    std::vector<char> moved(s.objects.size());
    for (char& m : moved) m = static_cast<char>(rng() % 3 == 0);
    const RestingObjects resting(ctx, moved);
    const size_t resting_count = static_cast<size_t>(std::count(moved.begin(), moved.end(), 0));
    const Around all(
        ctx.cspace().with_extra_obstacles(resting_discs(ctx, moved, s.objects.front().type)));
    for (int k = 0; k < 40; ++k) {
      MatchedPush p;
      do p.object = static_cast<int>(rng() % s.objects.size());
      while (!moved[static_cast<size_t>(p.object)]);
      // One of the destinations nearest to the object: a local window, as in a replan.
      std::vector<std::pair<double, int>> near;
      for (size_t d = 0; d < s.destinations.size(); ++d) {
        const Point &a = s.objects[static_cast<size_t>(p.object)].at, &b = s.destinations[d].at;
        near.push_back({std::hypot(a.x - b.x, a.y - b.y), static_cast<int>(d)});
      }
      std::partial_sort(near.begin(), near.begin() + 6, near.end());
      p.destination = near[rng() % 6].second;
      const LocalReroute local = reroute_locally(ctx, p, resting, moved, resting_count);
      if (!local.decided) continue;
      ++decided;
      const auto global = reroute(ctx, p, resting, all);
      ASSERT_EQ(local.path.has_value(), global.has_value()) << seed << " " << k;
      if (!global) {
        ++none;
        continue;
      }
      ++found;
      EXPECT_NEAR(path_length(*local.path), path_length(*global), 1e-9 * path_length(*global))
          << seed << " " << k;
      EXPECT_TRUE(ctx.cspace().path_is_safe(*local.path));
      EXPECT_FALSE(resting.disturbed_by(p.object, *local.path));
    }
  }
  EXPECT_GT(found, 20) << decided << " decided, " << none << " without a path";
  EXPECT_GT(none, 3) << decided << " decided, " << found << " with a path";
}

// The path around discs (searched in a window first) against the search over the C-space with
// every disc, its oracle: the same verdict, a path as short, safe among every disc; pushes from
// short to across the scene, so that windows decide, grow and give up.
TEST(Stages, PathAvoidingDiscsAgreesWithTheSearchAroundEveryDisc) {
  std::mt19937_64 rng(7);
  int found = 0, none = 0, straight = 0;
  for (const char* layout : {"uniform", "cups"}) {
    const Scene s = generated(layout, 300, 3);
    const PlannerOptions o;
    Progress quiet({});
    Context ctx(s, o, quiet);
    for (int k = 0; k < 30; ++k) {
      const Point from = s.objects[rng() % s.objects.size()].at;
      const Point to = s.destinations[rng() % s.destinations.size()].at;
      std::vector<std::pair<Point, double>> avoid;
      const int discs = static_cast<int>(rng() % 40);
      for (int d = 0; d < discs; ++d) {
        const Point at = s.objects[rng() % s.objects.size()].at;
        if (at == from || at == to) continue;
        avoid.push_back({at, d % 7 == 0 ? 0.0 : 0.5 + double(rng() % 20) / 4});
      }
      std::vector<geometry::ObstacleShape> all;
      for (const auto& [at, radius] : avoid)
        if (radius > 0) all.push_back({{at}, radius});
      const geometry::CSpace around = ctx.cspace().with_extra_obstacles(all);
      const auto local = find_path_avoiding(ctx, from, to, avoid);
      const auto globals = geometry::VisibilityGraph(around).shortest_paths(to, {from}, 1);
      const std::optional<geometry::FoundPath>& global = globals[0];
      const bool direct = around.segment_is_safe(from, to);
      ASSERT_EQ(local.has_value(), direct || global.has_value()) << layout << " " << k;
      if (!local) {
        ++none;
        continue;
      }
      ASSERT_TRUE(around.path_is_safe(*local)) << layout << " " << k;
      if (direct) {
        ++straight;
        EXPECT_EQ(local->size(), 2u);
        continue;
      }
      ++found;
      EXPECT_NEAR(path_length(*local), global->length, 1e-9 * global->length) << layout << " " << k;
    }
  }
  EXPECT_GT(found, 15) << none << " without a path, " << straight << " straight";
  EXPECT_GT(straight, 3);
}

// A window that leaves out what the shortest way passes: from one side of a long wall to the
// other, the taut way round the wall's near end meets a post (an obstacle, or a disc to avoid)
// far outside the first window. The window's path is rejected and the search grows to hold it.
TEST(Stages, PathAvoidingDiscsGrowsItsWindowPastWhatTheFirstLeftOut) {
  for (const bool post_is_disc : {false, true}) {
    Scene s;
    s.obstacles.push_back({"wall", 1, {{-80, -0.5}, {60, -0.5}, {60, 0.5}, {-80, 0.5}}});
    if (!post_is_disc) s.obstacles.push_back({"post", 0.3, {{55, 1.9}}});
    const PlannerOptions o;
    Progress quiet({});
    Context ctx(s, o, quiet);
    const Point from{0, -3}, to{0, 3};
    std::vector<std::pair<Point, double>> avoid;
    if (post_is_disc) avoid.push_back({{55, 1.9}, 0.3});
    std::vector<geometry::ObstacleShape> all;
    for (const auto& [at, radius] : avoid) all.push_back({{at}, radius});
    const geometry::CSpace around = ctx.cspace().with_extra_obstacles(all);
    ASSERT_FALSE(around.segment_is_safe({0, -3}, {61, -1.5}) &&
                 around.segment_is_safe({61, 1.5}, {0, 3}));  // the post is in the way
    const auto local = find_path_avoiding(ctx, from, to, avoid);
    const auto globals = geometry::VisibilityGraph(around).shortest_paths(to, {from}, 1);
    ASSERT_TRUE(local && globals[0]);
    EXPECT_TRUE(around.path_is_safe(*local));
    EXPECT_NEAR(path_length(*local), globals[0]->length, 1e-9 * globals[0]->length);
    EXPECT_GT(path_length(*local), 120);  // round the wall's right end
  }
}

// The index's corridor query against its box query and brute force: the ids it gives are the
// box's in the box's order, less only points that cannot lie within the margin of the path, and
// every point within the margin of the path is among them (degenerate paths included).
#include "resting_index.hpp"

// The detour store against the paths it was given: every handle gives back its path bit for bit,
// two paths share a handle exactly when their inner parts are the same bits (or, kept whole
// because the edge's ends are others, the whole paths are), and misuse is refused.
TEST(DetourStore, GivesBackEveryPathAndSharesInnerParts) {
  std::mt19937_64 rng(5);
  auto point = [&rng] {
    return Point{static_cast<double>(rng() % 8) / 4, static_cast<double>(rng() % 8) / 4};
  };
  const std::vector<Polyline> inners = {{},
                                        {point()},
                                        {point(), point()},
                                        {Point{0.0, 1}},
                                        {Point{-0.0, 1}}};  // -0.0: a part of its own
  auto bits = [](const Polyline& p) {
    return std::string(reinterpret_cast<const char*>(p.data()), p.size() * sizeof(Point));
  };
  DetourStore store;
  struct Added {
    Polyline path;
    Point from, to;
    int handle;
    std::string key;  // what makes two paths one part
  };
  std::vector<Added> added;
  for (int k = 0; k < 400; ++k) {
    const std::size_t inner = rng() % inners.size();
    const Point from = point(), to = point();
    Polyline path = {from};
    path.insert(path.end(), inners[inner].begin(), inners[inner].end());
    path.push_back(to);
    const bool others = rng() % 8 == 0;  // the edge's ends are not the path's: kept whole
    const Point edge_from = others ? Point{from.x + 100, from.y} : from;
    const std::string key = others ? "whole" + bits(path) : "inner" + bits(inners[inner]);
    added.push_back({path, edge_from, to, store.add(path, edge_from, to), key});
  }
  std::set<std::string> keys;
  for (const Added& a : added) {
    keys.insert(a.key);
    const Polyline back = store.path(a.handle, a.from, a.to);
    ASSERT_EQ(bits(back), bits(a.path));
  }
  EXPECT_EQ(store.size(), keys.size());
  for (std::size_t i = 0; i < added.size(); ++i)
    for (std::size_t j = 0; j < i; ++j)
      EXPECT_EQ(added[i].handle == added[j].handle, added[i].key == added[j].key) << i << " " << j;
  // A whole path and, right after it, an inner part of the same points are two parts.
  const Point a{1, 2}, b{3, 4}, e{9, 9};
  const int whole = store.add({a, b}, e, e);
  const int inner = store.add({e, a, b, e}, e, e);
  EXPECT_NE(whole, inner);
  EXPECT_EQ(store.path(whole, e, e), (Polyline{a, b}));
  EXPECT_EQ(store.path(inner, e, e), (Polyline{e, a, b, e}));
  EXPECT_THROW(store.add({point()}, {}, {}), std::invalid_argument);
  EXPECT_THROW(store.path(-1, {}, {}), std::invalid_argument);
  EXPECT_THROW(store.path(static_cast<int>(store.size()), {}, {}), std::invalid_argument);
}

TEST(PointIndex, CorridorQueryIsTheBoxQueryLessPointsFarFromThePath) {
  std::mt19937_64 rng(61);
  std::size_t kept = 0, dropped = 0;
  for (int trial = 0; trial < 40; ++trial) {
    const double scale = std::ldexp(1.0, static_cast<int>(rng() % 40) - 20);
    std::uniform_real_distribution<double> u(-100 * scale, 100 * scale);
    PointIndex index;
    std::vector<Point> points;
    const std::size_t n = 1 + rng() % 2000;
    for (std::size_t i = 0; i < n; ++i) {
      // Some on a line, some repeated: the grid's degenerate extents.
      Point p{u(rng), trial % 4 == 1 ? 3 * scale : u(rng)};
      if (i > 0 && rng() % 10 == 0) p = points[rng() % points.size()];
      points.push_back(p);
      index.add(p, static_cast<int>(i));
    }
    index.finish();
    for (int q = 0; q < 20; ++q) {
      Polyline path;
      const std::size_t vertices = 1 + rng() % 4;
      for (std::size_t k = 0; k < vertices; ++k)
        path.push_back(rng() % 5 == 0 && !path.empty() ? path.back() : Point{u(rng), u(rng)});
      if (q % 5 == 0) path = {points[rng() % n], points[rng() % n]};  // through the points
      const double margin = scale * static_cast<double>(rng() % 20);
      std::vector<int> box, corridor;
      index.near(bounding_box(path), margin, [&](int id) { box.push_back(id); });
      index.near_path(path, margin, [&](int id) {
        corridor.push_back(id);
        if (corridor.size() == 1)  // a query within, of other points: every one
          index.near_path({Point{-200 * scale, 0}, Point{200 * scale, 0}}, 400 * scale, [](int) {});
      });
      ASSERT_TRUE(std::includes(
          box.begin(), box.end(), corridor.begin(), corridor.end(), [&](int a, int b) {
            return points[a].x < points[b].x || (points[a].x == points[b].x && a < b);
          }));
      std::set<int> in_corridor(corridor.begin(), corridor.end());
      ASSERT_EQ(in_corridor.size(), corridor.size());  // each id once
      for (int id : box) {
        const bool near = geometry::disturbs(points[id], path, margin) ||
                          distance_to_polyline(points[id], path) <= margin;
        if (near) {
          ASSERT_TRUE(in_corridor.count(id)) << "trial " << trial << ", point " << id;
        }
      }
      kept += corridor.size(), dropped += box.size() - corridor.size();
    }
  }
  EXPECT_GT(kept, 1000u);
  EXPECT_GT(dropped, 10000u);  // the corridor does leave out most of the long paths' boxes
}
