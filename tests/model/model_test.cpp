// The model: defaults that need no factory, validate() naming the bad field, one table of names
// per closed set (every value round-trips), the option table and the stats table.
#include <nanoplan/model/measure.hpp>
#include <nanoplan/model/names.hpp>
#include <nanoplan/model/options.hpp>

#include <gtest/gtest.h>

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
  ASSERT_EQ(names.size(), 10u);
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
  EXPECT_EQ(k, 22);  // extra_push_length is absent until set
  double v = 1;
  for (const auto& name : seen) EXPECT_TRUE(set_stat(s, name, v++)) << name;
  EXPECT_TRUE(set_stat(s, "extra_push_length", 0.5));
  EXPECT_FALSE(set_stat(s, "a_stat_of_a_newer_version", 1));
  EXPECT_FALSE(set_stat(s, "objects", 1e300));  // no count that size
  double expect = 1;
  std::set<std::string> again;
  for_each_stat(s, [&](const char* name, double value, bool) {
    if (std::string(name) == "extra_push_length")
      EXPECT_EQ(value, 0.5);
    else
      again.insert(name);
  });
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
