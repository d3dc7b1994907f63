// The verifier on hand-made plans: one valid plan, one plan per broken rule (asserting the
// violation it reports), and the valid cases that only look close.
#include "support/exact_distance.hpp"

#include <nanoplan/verify/verify.hpp>

#include <gtest/gtest.h>

#include <cmath>
#include <random>

using namespace nanoplan;

namespace {

Scene base_scene() {
  Scene s;
  s.object_radius = 1;  // interference 2 between any two objects
  s.objects = {{"a", {0, 5}, "default"}, {"b", {0, 20}, "default"}, {"c", {30, 20}, "default"}};
  s.destinations = {{"d1", {30, 5}, "default"}, {"d2", {40, 20}, "default"}};
  s.obstacles = {{"box", 2, {{10, 0}, {20, 0}, {20, 10}, {10, 10}}}};
  return s;
}

Step step(const char* object, const char* dest, std::vector<Point> path) {
  return Step{object, dest ? std::optional<std::string>(dest) : std::nullopt,
              dest ? (path.size() > 2 ? StepKind::Detour : StepKind::Direct) : StepKind::Buffer,
              std::move(path)};
}

Plan plan_of(const Scene& s, std::vector<Step> steps) {
  Plan p;
  p.steps = std::move(steps);
  p.cost = compute_cost(s, p.steps);
  return p;
}

// The valid plan: a runs exactly along the clearance boundary over the box, c goes right.
Plan valid_plan(const Scene& s) {
  return plan_of(s, {step("a", "d1", {{0, 5}, {5, 12}, {25, 12}, {30, 5}}),
                     step("c", "d2", {{30, 20}, {40, 20}})});
}

bool reports(const verify::Report& r, const std::string& needle) {
  for (const auto& v : r.violations)
    if (v.find(needle) != std::string::npos) return true;
  return false;
}

std::string all(const verify::Report& r) {
  std::string s;
  for (const auto& v : r.violations) s += v + "\n";
  return s;
}

}  // namespace

TEST(Verify, AcceptsAValidPlanRunningExactlyAlongTheClearance) {
  Scene s = base_scene();
  auto r = verify::verify_plan(s, valid_plan(s));
  EXPECT_TRUE(r.valid) << all(r);
}

TEST(Verify, PathThroughAnObstacle) {
  Scene s = base_scene();
  Plan p = plan_of(s, {step("a", "d1", {{0, 5}, {30, 5}}), step("c", "d2", {{30, 20}, {40, 20}})});
  auto r = verify::verify_plan(s, p);
  EXPECT_FALSE(r.valid);
  EXPECT_TRUE(reports(r, "step 0 (object a): segment 0 comes within 0 of obstacle box")) << all(r);
}

TEST(Verify, GrazingTheClearanceByOneNanoUnit) {
  Scene s = base_scene();
  const double y = 12 - 1e-9;
  Plan p = plan_of(s, {step("a", "d1", {{0, 5}, {5, y}, {25, y}, {30, 5}}),
                       step("c", "d2", {{30, 20}, {40, 20}})});
  auto r = verify::verify_plan(s, p);
  ASSERT_EQ(r.violations.size(), 1u) << all(r);
  EXPECT_TRUE(reports(r, "segment 1 comes within 2 of obstacle box")) << all(r);
  EXPECT_TRUE(reports(r, "short by 1e-09")) << all(r);
}

TEST(Verify, DisturbingARestingObject) {
  Scene s = base_scene();
  Plan p = plan_of(s, {step("a", "d1", {{0, 5}, {5, 12}, {25, 12}, {30, 5}}),
                       step("c", "d2", {{30, 20}, {31, 5.5}, {40, 20}})});
  auto r = verify::verify_plan(s, p);
  ASSERT_EQ(r.violations.size(), 1u) << all(r);
  EXPECT_TRUE(reports(r, "step 1 (object c): disturbs object a")) << all(r);
}

TEST(Verify, DisturbingANeverMovedObject) {
  Scene s = base_scene();
  Plan p = plan_of(s, {step("a", "d1", {{0, 5}, {1, 19}, {5, 12}, {25, 12}, {30, 5}}),
                       step("c", "d2", {{30, 20}, {40, 20}})});
  auto r = verify::verify_plan(s, p);
  ASSERT_EQ(r.violations.size(), 1u) << all(r);
  EXPECT_TRUE(reports(r, "step 0 (object a): disturbs object b (distance 1.41421 < 2)")) << all(r);
}

TEST(Verify, WrongStartWrongEndEmptyAndDoubleDestinations) {
  Scene s = base_scene();
  Plan start = valid_plan(s);
  start.steps[0].path[0] = {0, 5.5};
  start.cost = compute_cost(s, start.steps);
  EXPECT_TRUE(reports(verify::verify_plan(s, start), "not at the object's centre"));
  Plan end = valid_plan(s);
  end.steps[0].path.back() = {30, 5.5};
  end.cost = compute_cost(s, end.steps);
  auto re = verify::verify_plan(s, end);
  EXPECT_TRUE(reports(re, "not on destination d1")) << all(re);
  EXPECT_TRUE(reports(re, "destination d1 is left empty")) << all(re);
  Plan empty = plan_of(s, {valid_plan(s).steps[0]});
  auto rm = verify::verify_plan(s, empty);
  ASSERT_EQ(rm.violations.size(), 1u) << all(rm);
  EXPECT_EQ(rm.violations[0], "destination d2 is left empty");
  Plan twice = plan_of(s, {valid_plan(s).steps[0], step("c", "d1", {{30, 20}, {32, 12}, {30, 5}})});
  auto rt = verify::verify_plan(s, twice);
  EXPECT_TRUE(reports(rt, "destination d1 holds 2 objects")) << all(rt);
}

TEST(Verify, WrongTypeCostsAndWorkspace) {
  Scene s = base_scene();
  s.types = {{"small", 1}, {"large", 1}};
  s.objects[2].type = "large";
  Plan typed = valid_plan(s);
  EXPECT_TRUE(reports(verify::verify_plan(s, typed),
                      "object of type large sent to destination d2 of type default"));
  s = base_scene();
  Plan cost = valid_plan(s);
  cost.cost.push += 1e-6;
  cost.cost.total += 1e-6;
  EXPECT_TRUE(reports(verify::verify_plan(s, cost), "cost.push is"));
  Plan total = valid_plan(s);
  total.cost.total *= 1 + 1e-8;
  EXPECT_TRUE(reports(verify::verify_plan(s, total), "cost.total is"));
  Plan close = valid_plan(s);
  close.cost.total *= 1 + 1e-11;  // within the contract's relative 1e-9
  EXPECT_TRUE(verify::verify_plan(s, close).valid);
  s.workspace = Workspace{{-1, -1}, {50, 30}};
  EXPECT_TRUE(verify::verify_plan(s, valid_plan(s)).valid);
  Plan out =
      plan_of(s, {step("a", "d1", {{0, 5}, {-2, 12}, {25, 12}, {30, 5}}), valid_plan(s).steps[1]});
  EXPECT_TRUE(reports(verify::verify_plan(s, out), "lies outside the workspace"));
}

TEST(Verify, UnknownIdsAndStatusConsistency) {
  Scene s = base_scene();
  Plan p = valid_plan(s);
  p.steps.push_back(step("zz", "d9", {{0, 0}, {1, 1}}));
  auto r = verify::verify_plan(s, p);
  EXPECT_TRUE(reports(r, "unknown object id"));
  Plan q = valid_plan(s);
  q.steps[1].destination = "d9";
  EXPECT_TRUE(reports(verify::verify_plan(s, q), "unknown destination id \"d9\""));
  Plan inf = plan_of(s, {valid_plan(s).steps[0]});
  inf.status = PlanStatus::Infeasible;
  inf.unreachable = {"d2"};
  inf.reasons = {{"d2", Reason::TooFew}};
  inf.message = "test";
  EXPECT_TRUE(verify::verify_plan(s, inf).valid);  // the partial plan fills all but d2
  inf.reasons = {{"d1", Reason::TooFew}};
  EXPECT_TRUE(reports(verify::verify_plan(s, inf), "\"d1\" is not listed as unreachable"));
  Plan lie = plan_of(s, {valid_plan(s).steps[0]});
  lie.unreachable = {"d2"};
  EXPECT_TRUE(reports(verify::verify_plan(s, lie), "status ok but destinations are unreachable"));
}

TEST(Verify, GapOfExactlyTwiceTheClearanceIsPassable) {
  Scene s = base_scene();
  s.obstacles.push_back({"lid", 2, {{10, 14}, {20, 14}, {20, 24}, {10, 24}}});
  s.objects[1].at = {0, 40};  // out of the way
  Plan p = plan_of(s, {step("a", "d1", {{0, 5}, {5, 12}, {25, 12}, {30, 5}}),
                       step("c", "d2", {{30, 20}, {40, 20}})});
  auto r = verify::verify_plan(s, p);
  EXPECT_TRUE(r.valid) << all(r);
  Plan tight = p;
  tight.steps[0].path[1].y = tight.steps[0].path[2].y =
      std::nextafter(12.0, 13.0);  // one ulp toward the lid
  tight.cost = compute_cost(s, tight.steps);
  EXPECT_FALSE(verify::verify_plan(s, tight).valid);
}

TEST(Verify, SeamOfTwoClearanceZeroBoxesIsFree) {
  Scene s = base_scene();
  s.obstacles = {{"low", 0, {{10, 0}, {20, 0}, {20, 10}, {10, 10}}},
                 {"high", 0, {{10, 10}, {20, 10}, {20, 18}, {10, 18}}}};
  Plan p = plan_of(s, {step("a", "d1", {{0, 5}, {5, 10}, {25, 10}, {30, 5}}),
                       step("c", "d2", {{30, 20}, {40, 20}})});
  auto r = verify::verify_plan(s, p);
  EXPECT_TRUE(r.valid) << all(r);
  Plan into = plan_of(s, {step("a", "d1", {{0, 5}, {5, 10}, {25, 10.5}, {30, 5}}),
                          step("c", "d2", {{30, 20}, {40, 20}})});
  EXPECT_TRUE(reports(verify::verify_plan(s, into), "enters obstacle high"));
}

TEST(Verify, PushingAwayFromATouchingNeighbourIsAllowed) {
  Scene s;
  s.object_radius = 1;
  s.objects = {{"a", {0, 0}, "default"}, {"b", {2, 0}, "default"}};
  s.destinations = {{"d", {-10, 0}, "default"}};
  EXPECT_TRUE(verify::verify_plan(s, plan_of(s, {step("a", "d", {{0, 0}, {-10, 0}})})).valid);
  s.destinations = {{"d", {10, 3}, "default"}};
  auto toward = verify::verify_plan(s, plan_of(s, {step("a", "d", {{0, 0}, {10, 3}})}));
  EXPECT_TRUE(reports(toward, "disturbs object b")) << all(toward);
}

TEST(Verify, ToleranceForPlansFromOtherTools) {
  Scene s = base_scene();
  Plan p = valid_plan(s);
  p.steps[0].path.back() = {30 + 1e-7, 5};
  p.cost = compute_cost(s, p.steps);
  EXPECT_FALSE(verify::verify_plan(s, p).valid);
  EXPECT_TRUE(verify::verify_plan(s, p, verify::VerifyOptions{1e-6}).valid);
}

// Costs the verifier must compute itself: lengths known exactly by construction (3-4-5 and
// 5-12-13 triangles; sqrt(65) for the travel), the contract's relative 1e-9 probed on each side.
TEST(Verify, CostsAreCheckedAgainstCertifiedLengthsAtTheRelative1e9Rule) {
  Scene s;
  s.objects = {{"a", {0, 0}, "default"}, {"b", {10, 0}, "default"}};
  s.destinations = {{"d1", {3, 4}, "default"}, {"d2", {15, 12}, "default"}};
  Plan p;
  p.steps = {Step{"a", std::string("d1"), StepKind::Direct, {{0, 0}, {3, 4}}},
             Step{"b", std::string("d2"), StepKind::Direct, {{10, 0}, {15, 12}}}};
  const double travel = std::sqrt(65.0);
  auto with = [&](double push, double trav) {
    Plan q = p;
    q.cost = {push, trav, push + trav};
    return verify::verify_plan(s, q);
  };
  EXPECT_TRUE(with(18, travel).valid);
  EXPECT_TRUE(with(18 * (1 + 0.8e-9), travel).valid);
  EXPECT_TRUE(with(18 * (1 - 0.8e-9), travel).valid);
  EXPECT_TRUE(reports(with(18 * (1 + 1.2e-9), travel), "cost.push is"));
  EXPECT_TRUE(reports(with(18 * (1 - 1.2e-9), travel), "cost.push is"));
  EXPECT_TRUE(with(18, travel * (1 + 0.8e-9)).valid);
  EXPECT_TRUE(reports(with(18, travel * (1 + 1.2e-9)), "cost.travel is"));
  s.robot_start = Point{0, -5};  // 5 more travel to the first push
  EXPECT_TRUE(reports(with(18, travel), "cost.travel is"));
  EXPECT_TRUE(with(18, travel + 5).valid);
}

// Every violation carries a mark saying where it lies, in the same order: the segment, the
// disturbed object where it rests, the destination; whole steps and the plan as such.
TEST(Verify, MarksSayWhereEachViolationLies) {
  Scene s = base_scene();
  Plan p = plan_of(
      s, {step("a", "d1", {{0, 5}, {30, 5}}), step("c", "d1", {{30, 20}, {31, 5.5}, {1, 6}})});
  p.cost.total += 1;
  auto r = verify::verify_plan(s, p);
  ASSERT_EQ(r.marks.size(), r.violations.size()) << all(r);
  using verify::ViolationPlace;
  auto find = [&](const std::string& needle) -> const verify::ViolationMark* {
    for (size_t i = 0; i < r.violations.size(); ++i)
      if (r.violations[i].find(needle) != std::string::npos) return &r.marks[i];
    return nullptr;
  };
  const auto* seg = find("step 0 (object a): segment 0 comes within 0 of obstacle box");
  ASSERT_TRUE(seg) << all(r);
  EXPECT_EQ(seg->place, ViolationPlace::Segment);
  EXPECT_EQ(seg->step, 0);
  EXPECT_EQ(seg->a, (Point{0, 5}));
  EXPECT_EQ(seg->b, (Point{30, 5}));
  EXPECT_EQ(seg->id, "box");
  const auto* end = find("step 1 (object c): path ends at");
  ASSERT_TRUE(end) << all(r);
  EXPECT_EQ(end->place, ViolationPlace::Step);
  EXPECT_EQ(end->step, 1);
  const auto* hit = find("step 1 (object c): disturbs object a");
  ASSERT_TRUE(hit) << all(r);
  EXPECT_EQ(hit->place, ViolationPlace::Disturbed);
  EXPECT_EQ(hit->a, (Point{30, 5}));  // where a rests after step 0
  EXPECT_EQ(hit->id, "a");
  const auto* empty = find("destination d2 is left empty");
  ASSERT_TRUE(empty) << all(r);
  EXPECT_EQ(empty->place, ViolationPlace::Destination);
  EXPECT_EQ(empty->step, -1);
  EXPECT_EQ(empty->a, (Point{40, 20}));
  const auto* cost = find("cost.total is");
  ASSERT_TRUE(cost) << all(r);
  EXPECT_EQ(cost->place, ViolationPlace::Plan);
}

// Rule 2 against a rational brute force, on one-segment plans past points, segments and
// star-shaped polygons: segments offset from an edge by the clearance give or take a few ulps,
// tangent to the clearance circle of a vertex, or anywhere (crossing, inside, far), at scales
// from 2^-40 to 2^40 and translated by large dyadic offsets. The double filter may only skip
// what GMP would also find clear.
TEST(Verify, ClearanceAgreesWithExactDistancesNearTheBoundary) {
  std::mt19937_64 rng(23);
  std::uniform_real_distribution<double> u(-1, 1);
  int violating = 0, clear = 0;
  auto nudge = [&](Point p) {
    const int ulps = static_cast<int>(rng() % 9) - 4;
    for (int k = 0; k < std::abs(ulps); ++k)
      p = {std::nextafter(p.x, ulps > 0 ? 1e300 : -1e300), p.y};
    return p;
  };
  for (int k = 0; k < 6000; ++k) {
    const double scale = std::ldexp(1.0, static_cast<int>(rng() % 81) - 40);
    const Point shift{std::ldexp(double(rng() % 64), static_cast<int>(rng() % 40) - 20),
                      std::ldexp(double(rng() % 64), static_cast<int>(rng() % 40) - 20)};
    const int n = static_cast<int>(rng() % 8) + 1;
    std::vector<Point> poly;
    for (int i = 0; i < n; ++i) {  // star-shaped around the shift: simple, counter-clockwise
      const double angle = 2 * 3.14159265358979 * (i + 0.5 + 0.4 * u(rng)) / n;
      const double radius = scale * (0.5 + 0.5 * std::fabs(u(rng)));
      poly.push_back({shift.x + radius * std::cos(angle), shift.y + radius * std::sin(angle)});
    }
    const double c = scale * (0.05 + 0.45 * std::fabs(u(rng)));
    const Point& p = poly[rng() % poly.size()];
    const Point& r = poly[(&p - poly.data() + 1) % poly.size()];
    Point a, b;
    const double len = std::hypot(r.x - p.x, r.y - p.y);
    if (k % 3 == 0 && len > 0) {  // the edge pr offset by the clearance, either side
      const double side = rng() % 2 ? 1 : -1;
      const double nx = side * (r.y - p.y) / len, ny = -side * (r.x - p.x) / len;
      a = nudge({p.x + c * nx, p.y + c * ny}), b = nudge({r.x + c * nx, r.y + c * ny});
    } else if (k % 3 == 1) {  // tangent to the clearance circle of the vertex p
      const double t = 3.14159265358979 * u(rng);
      const Point touch = nudge({p.x + c * std::cos(t), p.y + c * std::sin(t)});
      const double reach = scale * (0.1 + std::fabs(u(rng)));
      a = {touch.x - reach * std::sin(t), touch.y + reach * std::cos(t)};
      b = {touch.x + reach * std::sin(t), touch.y - reach * std::cos(t)};
    } else {  // anywhere near the obstacle
      a = {shift.x + 2 * scale * u(rng), shift.y + 2 * scale * u(rng)};
      b = {shift.x + 2 * scale * u(rng), shift.y + 2 * scale * u(rng)};
    }
    if (a == b) continue;
    Scene s;
    s.object_radius = scale / 8;
    s.objects = {{"o", a, "default"}};
    s.destinations = {{"d", b, "default"}};
    s.obstacles = {{"w", c, poly}};
    const auto report = verify::verify_plan(s, plan_of(s, {step("o", "d", {a, b})}));
    const bool want_violation =
        test::sqdist_segment_obstacle(a, b, poly) < mpq_class(c) * mpq_class(c);
    ASSERT_EQ(report.valid, !want_violation) << k << "\n" << all(report);
    if (want_violation) {
      EXPECT_TRUE(reports(report, "comes within")) << k << all(report);
    }
    (want_violation ? violating : clear)++;
  }
  EXPECT_GT(violating, 1500);
  EXPECT_GT(clear, 1500);
}
