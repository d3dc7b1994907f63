// The model: defaults that need no factory, validate() naming the bad field, one table of names
// per closed set (every value round-trips), the option table and the stats table.
#include <nanoplan/model/measure.hpp>
#include <nanoplan/model/names.hpp>
#include <nanoplan/model/options.hpp>
#include <nanoplan/model/warnings.hpp>

#include <gtest/gtest.h>

#include <map>
#include <set>

using namespace nanoplan;

TEST(Model, ADefaultConstructedOptionsStructHoldsTheDocumentedDefaults) {
  PlannerOptions o;
  EXPECT_EQ(o.max_arc_angle_deg, 22.5);
  EXPECT_EQ(o.assignment, AssignmentMode::Paper);
  EXPECT_EQ(o.path_finder, PathFinderKind::Visibility);
  EXPECT_EQ(o.seed, 1u);
  EXPECT_EQ(o.prm_max_samples, 4000);
  EXPECT_EQ(o.prm_growth, 1.6);
  EXPECT_EQ(o.repair_rounds, 8);
  EXPECT_TRUE(o.resolve_cycles);
  EXPECT_EQ(o.cost, CostKind::Length);
  EXPECT_EQ(o.turn_penalty, 0.0);
  EXPECT_EQ(o.fallback, FallbackKind::Chains);
  EXPECT_EQ(o.find_paths_nearest, 256);
  EXPECT_NO_THROW(o.validate());
  Scene s;
  EXPECT_EQ(s.options.max_arc_angle_deg, 22.5);
}

TEST(Model, ValidateNamesTheFieldOutOfRange) {
  auto problem = [](PlannerOptions o) -> std::string {
    try {
      o.validate();
    } catch (const std::invalid_argument& e) {
      return e.what();
    }
    return "";
  };
  PlannerOptions o;
  o.max_arc_angle_deg = 0;
  EXPECT_EQ(problem(o), "PlannerOptions.max_arc_angle_deg must be in [0.1, 180]");
  o = {}, o.repair_rounds = -1;
  EXPECT_NE(problem(o).find("repair_rounds"), std::string::npos);
  o = {}, o.prm_growth = 1;
  EXPECT_NE(problem(o).find("prm_growth"), std::string::npos);
  o = {}, o.turn_penalty = -1;
  EXPECT_NE(problem(o).find("turn_penalty"), std::string::npos);
  o = {}, o.find_paths_nearest = -1;
  EXPECT_NE(problem(o).find("find_paths_nearest"), std::string::npos);
  o = {}, o.cost = static_cast<CostKind>(7);
  EXPECT_NE(problem(o).find("cost"), std::string::npos);
}

TEST(Model, EveryNameRoundTripsAndNamesAreDistinct) {
  std::set<std::string> names;
  for (auto k : {StepKind::Direct, StepKind::Detour, StepKind::Buffer}) {
    EXPECT_EQ(parse_step_kind(to_string(k)), k);
    names.insert(to_string(k));
  }
  for (auto r : {Reason::Forbidden, Reason::Disconnected, Reason::TooFew, Reason::Crowded,
                 Reason::Cycle, Reason::GaveUp}) {
    EXPECT_EQ(parse_reason(to_string(r)), r);
    names.insert(to_string(r));
  }
  for (auto s : {PlanStatus::Ok, PlanStatus::Infeasible})
    EXPECT_EQ(parse_plan_status(to_string(s)), s);
  EXPECT_EQ(names.size(), 9u);
  EXPECT_FALSE(parse_reason("because").has_value());
  EXPECT_EQ(std::string(to_string(Reason::TooFew)), "too_few");
}

TEST(Model, TheOptionTableSetsEveryOptionAndRefusesBadValues) {
  const auto& names = planner_option_names();
  ASSERT_EQ(names.size(), 17u);
  for (const auto& n : names) EXPECT_FALSE(planner_option_help(n).empty()) << n;
  PlannerOptions o;
  set_planner_option(o, "max_arc_angle_deg", "180", "f", "p");
  set_planner_option(o, "assignment", "geodesic", "f", "p");
  set_planner_option(o, "path_finder", "prm", "f", "p");
  set_planner_option(o, "seed", "7", "f", "p");
  set_planner_option(o, "prm_max_samples", "10", "f", "p");
  set_planner_option(o, "prm_growth", "2", "f", "p");
  set_planner_option(o, "repair_rounds", "0", "f", "p");
  set_planner_option(o, "resolve_cycles", "false", "f", "p");
  set_planner_option(o, "cost", "turns", "f", "p");
  set_planner_option(o, "turn_penalty", "3", "f", "p");
  set_planner_option(o, "solver", "sparse", "f", "p");
  set_planner_option(o, "order", "nearest_next", "f", "p");
  set_planner_option(o, "order_work", "0", "f", "p");
  set_planner_option(o, "fallback", "none", "f", "p");
  set_planner_option(o, "margin", "2.5", "f", "p");
  set_planner_option(o, "lattice", "false", "f", "p");
  set_planner_option(o, "find_paths_nearest", "0", "f", "p");
  EXPECT_EQ(o.max_arc_angle_deg, 180);
  EXPECT_EQ(o.assignment, AssignmentMode::Geodesic);
  EXPECT_EQ(o.path_finder, PathFinderKind::Prm);
  EXPECT_EQ(o.seed, 7u);
  EXPECT_EQ(o.prm_max_samples, 10);
  EXPECT_EQ(o.prm_growth, 2);
  EXPECT_EQ(o.repair_rounds, 0);
  EXPECT_FALSE(o.resolve_cycles);
  EXPECT_EQ(o.cost, CostKind::LengthPlusTurns);
  EXPECT_EQ(o.turn_penalty, 3);
  EXPECT_EQ(o.solver, SolverKind::Sparse);
  EXPECT_EQ(o.order, OrderKind::NearestNext);
  EXPECT_EQ(o.order_work, 0);
  EXPECT_EQ(o.fallback, FallbackKind::None);
  EXPECT_EQ(o.margin, 2.5);
  EXPECT_FALSE(o.lattice);
  EXPECT_EQ(o.find_paths_nearest, 0);
  EXPECT_NO_THROW(o.validate());
  auto error = [](const char* name, const char* value) -> std::string {
    PlannerOptions x;
    try {
      set_planner_option(x, name, value, "s.json", std::string("options.") + name);
    } catch (const InputError& e) {
      return e.what();
    }
    return "";
  };
  EXPECT_EQ(
      error("cost", "cheap"),
      "s.json: options.cost: cost must be \"length\", \"squared\" or \"turns\", got \"cheap\"");
  EXPECT_EQ(
      error("solver", "fast"),
      "s.json: options.solver: solver must be \"auto\", \"dense\" or \"sparse\", got \"fast\"");
  EXPECT_EQ(error("order", "best"),
            "s.json: options.order: order must be \"improved\" or \"nearest_next\", got \"best\"");
  EXPECT_EQ(error("margin", "-1"), "s.json: options.margin: margin must be in [0, 1e+15]");
  EXPECT_EQ(error("fallback", "maybe"),
            "s.json: options.fallback: fallback must be \"chains\", \"squared\" or \"none\", got "
            "\"maybe\"");
  EXPECT_EQ(error("order_work", "1000001"), "s.json: options.order_work: order_work out of range");
  EXPECT_EQ(error("find_paths_nearest", "-1"),
            "s.json: options.find_paths_nearest: find_paths_nearest out of range");
  EXPECT_EQ(error("speed", "1"), "s.json: options.speed: unknown option \"speed\"");
  EXPECT_EQ(error("seed", "-1"), "s.json: options.seed: seed out of range");
  EXPECT_EQ(error("max_arc_angle_deg", "x"),
            "s.json: options.max_arc_angle_deg: expected a number, got \"x\"");
}

TEST(Model, TheStatsTableCoversEveryFieldOnce) {
  PlanStats s;
  std::set<std::string> seen;
  int k = 0;
  for_each_stat(s, [&](const char* name, double, bool) {
    EXPECT_TRUE(seen.insert(name).second) << name;
    ++k;
  });
  EXPECT_EQ(k, 28);  // the optional stats are absent until set
  double v = 1;
  for (const auto& name : seen) EXPECT_TRUE(set_stat(s, name, v++)) << name;
  EXPECT_TRUE(set_stat(s, "extra_push_length", 0.5));
  EXPECT_TRUE(set_stat(s, "travel_lower_bound", 0.25));
  EXPECT_TRUE(set_stat(s, "travel_gap", 0.125));
  EXPECT_TRUE(set_stat(s, "execution_s", 0.0625));
  EXPECT_FALSE(set_stat(s, "a_stat_of_a_newer_version", 1));
  EXPECT_FALSE(set_stat(s, "objects", 1e300));  // no count that size
  double expect = 1;
  std::set<std::string> again;
  const std::map<std::string, double> optional{{"extra_push_length", 0.5},
                                               {"travel_lower_bound", 0.25},
                                               {"travel_gap", 0.125},
                                               {"execution_s", 0.0625}};
  int optional_seen = 0;
  for_each_stat(s, [&](const char* name, double value, bool) {
    if (!optional.count(name)) {
      again.insert(name);
      return;
    }
    EXPECT_EQ(value, optional.at(name)) << name;
    ++optional_seen;
  });
  EXPECT_EQ(optional_seen, 4);
  for (const auto& name : again) {
    double got = -1;
    for_each_stat(s, [&](const char* n, double value, bool) {
      if (name == n) got = value;
    });
    EXPECT_EQ(got, expect++) << name;
  }
}

TEST(Model, MeasuresOfPolylines) {
  Polyline p{{0, 0}, {3, 4}, {3, 10}};
  EXPECT_EQ(path_length(p), 11);
  EXPECT_EQ(distance_to_polyline({0, 10}, p), 3);
  EXPECT_EQ(distance_to_polyline({1, 1}, Polyline{{1, 2}}), 1);
  Box b = bounding_box(p);
  EXPECT_EQ(b.min, (Point{0, 0}));
  EXPECT_EQ(b.max, (Point{3, 10}));
  EXPECT_EQ(push_kind(p), StepKind::Detour);
  EXPECT_EQ(push_kind({{0, 0}, {1, 1}}), StepKind::Direct);
  EXPECT_TRUE(near_box(b, {4, 5}, 1));
  EXPECT_FALSE(near_box(b, {4.5, 5}, 1));
}

// Lab-mistake warnings: each fires on the mistake it names, with its numbers, and a clean scene
// gives none.
TEST(Model, WarningsCatchDuplicatesUnitMixUpsAndOversizedRadii) {
  Scene clean;
  clean.object_radius = 7.5;
  for (int k = 0; k < 5; ++k) {
    clean.objects.push_back({"o" + std::to_string(k), {100.0 * k, 0}, "default"});
    clean.destinations.push_back({"d" + std::to_string(k), {100.0 * k, 300}, "default"});
  }
  EXPECT_TRUE(scene_warnings(clean).empty());

  Scene twice = clean;
  twice.objects.push_back({"echo", {5, 0}, "default"});  // 5 apart, radii adding to 15
  const auto w = scene_warnings(twice);
  ASSERT_EQ(w.size(), 1u);
  EXPECT_NE(w[0].find("o0 and echo overlap (5 apart, radii adding to 15)"), std::string::npos)
      << w[0];

  Scene big = clean;
  for (auto& o : big.objects) o.at.x /= 100, o.at.y /= 100;  // the field shrinks to 4 x 3
  for (auto& d : big.destinations) d.at.x /= 100, d.at.y /= 100;
  const auto r = scene_warnings(big);
  ASSERT_FALSE(r.empty());
  EXPECT_NE(r.back().find("radius of 7.5"), std::string::npos) << r.back();

  Scene mixed = clean;
  for (auto& o : mixed.objects) o.at.x /= 1000;  // objects in µm, destinations in nm
  mixed.object_radius = 0.001;
  const auto m = scene_warnings(mixed);
  ASSERT_FALSE(m.empty());
  EXPECT_NE(m.back().find("mixed units"), std::string::npos) << m.back();
}

TEST(Model, ExecutionTimeAddsPushingTravelLandingsAndReapproaches) {
  Scene s;
  s.object_radius = 2;
  s.objects = {{"a", {0, 0}}, {"b", {100, 0}}};
  s.robot_start = Point{-10, 0};
  s.tip = TipModel{1, 2, 10, 3, 1, 30};  // behind = 2 + 1; push 2/s, travel 10/s, 3 s + 1 s
  // a: straight 20 to the right. b: 10 up, then a right angle left (10), re-approached.
  const std::vector<Step> steps{{"a", "d", StepKind::Direct, {{0, 0}, {20, 0}}},
                                {"b", "e", StepKind::Detour, {{100, 0}, {100, 10}, {90, 10}}}};
  const auto [land_a, lift_a] = tip_landing_and_lift(steps[0].path, 3);
  EXPECT_EQ(land_a, (Point{-3, 0}));
  EXPECT_EQ(lift_a, (Point{17, 0}));
  const auto [land_b, lift_b] = tip_landing_and_lift(steps[1].path, 3);
  EXPECT_EQ(land_b, (Point{100, -3}));
  EXPECT_EQ(lift_b, (Point{93, 10}));
  const ExecutionTime t = execution_time(s, steps);
  EXPECT_DOUBLE_EQ(t.push_s, (20 + 20) / 2.0);
  // start -> land a (7), lift a -> land b (hypot(83, 3)), and the chord around b's corner.
  EXPECT_DOUBLE_EQ(t.travel_s, (7 + std::hypot(83.0, 3.0) + 2 * 3 * std::sin(kPi / 4)) / 10);
  EXPECT_EQ(t.reapproaches, 1);
  EXPECT_DOUBLE_EQ(t.landings_s, 3 * 4.0);
  EXPECT_DOUBLE_EQ(t.total_s, t.push_s + t.travel_s + t.landings_s);
  s.tip.reapproach_deg = 90;  // a right angle is not more than 90 degrees
  EXPECT_EQ(execution_time(s, steps).reapproaches, 0);
  s.tip.push_speed = 0;
  EXPECT_THROW(execution_time(s, steps), std::invalid_argument);
}
