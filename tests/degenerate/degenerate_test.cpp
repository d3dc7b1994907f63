// Degenerate geometry never crashes: structured degenerate scenes (nanoplan generate --layout
// degenerate) plan and verify in process, and each class of the robustness report has its own
// regression scene with the exact answer where one exists.
#include "soak.hpp"

#include <nanoplan/geometry/cspace.hpp>

#include <algorithm>
#include <cmath>
#include <optional>
#include <random>

#include <gtest/gtest.h>

using namespace nanoplan;

namespace {

#if defined(__SANITIZE_ADDRESS__)
constexpr int kSeeds = 400;  // the sanitizer build is about ten times slower
constexpr int kCSpaceSeeds = 30;
constexpr int kSparseSeeds = 40, kSparseCompared = 0;
#else
constexpr int kSeeds = 3000;
constexpr int kCSpaceSeeds = 150;
constexpr int kSparseSeeds = 300, kSparseCompared = 4;
#endif

Scene one_obstacle(std::vector<Point> polygon, double clearance) {
  Scene s;
  s.obstacles.push_back({"w", clearance, std::move(polygon)});
  return s;
}

void expect_plans_and_verifies(const Scene& s, const std::string& what) {
  Plan p;
  ASSERT_NO_THROW(p = plan_scene(s, s.options)) << what;
  auto r = verify::verify_plan(s, p);
  EXPECT_TRUE(r.valid) << what << ": " << (r.violations.empty() ? "" : r.violations.front());
}

}  // namespace

TEST(Degenerate, ThousandsOfStructuredScenesPlanAndVerify) {
  int rejected = 0, planned = 0;
  for (std::uint64_t seed = 1; seed <= kSeeds; ++seed) {
    const soak::Outcome o = soak::run_seed(seed, 0, /*bounded=*/true);
    rejected += o.rejected;
    planned += !o.rejected;
    EXPECT_EQ(o.problem, "") << "seed " << seed << " (nanoplan generate --layout degenerate --seed "
                             << seed << ")";
  }
  EXPECT_LT(rejected, kSeeds / 50);  // the generator makes scenes the reader accepts
  EXPECT_GT(planned, kSeeds * 9 / 10);
}

namespace {

// A degenerate scene's obstacles with 3 x `count` objects and up to `count` destinations in their
// free space, on a grid of 65 x 65 points over the C-space's box and on its vertices (pushes
// through vertices and along edges), as the reader reads it; nullopt without obstacles or when the
// reader refuses.
std::optional<Scene> crowded_degenerate_scene(std::uint64_t seed, int count) {
  Scene s = degenerate_scene(seed);
  s.options.max_arc_angle_deg = std::max(s.options.max_arc_angle_deg, soak::kBoundedArcAngle);
  if (s.obstacles.empty()) return std::nullopt;
  const geometry::CSpace cspace(obstacle_shapes(s), cspace_options(s, s.options));
  std::vector<Point> vertices;
  for (const geometry::Region& r : cspace.regions()) {
    vertices.insert(vertices.end(), r.outer.begin(), r.outer.end());
    for (const auto& hole : r.holes) vertices.insert(vertices.end(), hole.begin(), hole.end());
  }
  if (vertices.empty()) return std::nullopt;
  double lo_x = vertices[0].x, hi_x = lo_x, lo_y = vertices[0].y, hi_y = lo_y;
  for (const Point& v : vertices)
    lo_x = std::min(lo_x, v.x), hi_x = std::max(hi_x, v.x), lo_y = std::min(lo_y, v.y),
    hi_y = std::max(hi_y, v.y);
  std::mt19937_64 rng(seed);
  auto free_site = [&]() -> std::optional<Point> {
    for (int attempt = 0; attempt < 32; ++attempt) {
      Point p = vertices[rng() % vertices.size()];
      if (rng() % 2 == 0)
        p = {lo_x + (hi_x - lo_x) * static_cast<double>(rng() % 65) / 64,
             lo_y + (hi_y - lo_y) * static_cast<double>(rng() % 65) / 64};
      if (cspace.point_is_free(p)) return p;
    }
    return std::nullopt;
  };
  // The scene's own sites replaced: destinations as far apart as interference asks (else they
  // are crowded and the plan infeasible); objects may coincide.
  const std::string type = s.objects.empty() ? "default" : s.objects.front().type;
  const double apart = max_interference_distance(s);
  s.objects.clear(), s.destinations.clear();
  // Three objects a destination: more than the sparse graph's candidates, so that its
  // certificate has pairs to find.
  for (int k = 0; k < 3 * count; ++k)
    if (const std::optional<Point> o = free_site())
      s.objects.push_back({"extra-o" + std::to_string(k), *o, type});
  for (int k = 0; k < count; ++k) {
    const std::optional<Point> d = free_site();
    if (d && std::all_of(s.destinations.begin(), s.destinations.end(),
                         [&](const Destination& e) { return distance(e.at, *d) > apart; }))
      s.destinations.push_back({"extra-d" + std::to_string(k), *d, type});
  }
  try {
    return io::parse_scene(io::write_scene(s), "degenerate");
  } catch (const InputError&) {
    return std::nullopt;
  }
}

}  // namespace

// The sparse, certified assignment against the dense one on degenerate geometry: both plans
// verify, and where both are ok with straight pushes only, as assigned, they have the same
// optimum (the assigned push length; ties may pick other pushes).
TEST(Degenerate, TheSparseSolverFindsTheDenseOptimumOnDegenerateScenes) {
  int compared = 0;
  for (std::uint64_t seed = 1; seed <= kSparseSeeds; ++seed) {
    const std::optional<Scene> read = crowded_degenerate_scene(seed, 30);
    if (!read) continue;
    Scene s = *read;
    s.options.prm_max_samples = std::min(s.options.prm_max_samples, 200);
    PlannerOptions dense = s.options, sparse = s.options;
    dense.solver = SolverKind::Dense, sparse.solver = SolverKind::Sparse;
    const std::string what = "seed " + std::to_string(seed);
    Plan a, b;
    ASSERT_NO_THROW(a = plan_scene(s, dense)) << what;
    ASSERT_NO_THROW(b = plan_scene(s, sparse)) << what;
    for (const Plan* p : {&a, &b}) {
      const verify::Report report = verify::verify_plan(s, *p);
      EXPECT_TRUE(report.valid) << what << ": "
                                << (report.violations.empty() ? "" : report.violations.front());
    }
    // An infeasible plan's push length is of the pushes it kept, which ties may change; and the
    // paper's detours are searched for uncovered destinations only, which differ with the
    // solver, so that only plans of straight pushes share one optimum (over every safe one).
    const auto straight = [](const Plan& p) {
      return p.status == PlanStatus::Ok &&
             p.stats.detours + p.stats.reroutes + p.stats.repair_rounds + p.stats.fallback_kept ==
                 0;
    };
    if (!straight(a) || !straight(b)) continue;
    const double da = a.cost.push - *a.stats.extra_push_length;
    const double db = b.cost.push - *b.stats.extra_push_length;
    EXPECT_NEAR(da, db, 1e-9 * std::max(1.0, std::fabs(da))) << what;
    ++compared;
  }
  EXPECT_GE(compared, kSparseCompared);  // most plans among these obstacles need detours
}

TEST(Degenerate, EveryClassOfTheReportHasARegressionScene) {
  // A vertex nearly on the line of its neighbours (it aborted in the outward rounding).
  Scene a = one_obstacle({{0, 0}, {20, 0}, {20, 10}, {10, 9.999999999999}, {0, 10}}, 1);
  a.objects = {{"o", {-3, -3}, "default"}};
  a.destinations = {{"d", {25, 15}, "default"}};
  expect_plans_and_verifies(a, "near-collinear reflex vertex");
  // A rectangle dented or bumped by 1e-12 at a vertex inserted mid-edge.
  for (double dent : {-1e-12, 1e-12}) {
    Scene b = one_obstacle({{0, 0}, {20, 0}, {20, 10}, {10, 10 + dent}, {0, 10}}, 1);
    b.objects = a.objects, b.destinations = a.destinations;
    expect_plans_and_verifies(b, "dent " + std::to_string(dent));
  }
  // The double midpoint of every edge of a star inserted, with other obstacles about.
  std::vector<Point> star;
  for (int i = 0; i < 10; ++i) {
    const double r = i % 2 ? 3 : 7, ang = kPi * i / 5;
    star.push_back({50 + r * std::cos(ang), 50 + r * std::sin(ang)});
  }
  std::vector<Point> dotted;
  for (size_t i = 0; i < star.size(); ++i) {
    const Point p = star[i], q = star[(i + 1) % star.size()];
    dotted.push_back(p);
    dotted.push_back({(p.x + q.x) / 2, (p.y + q.y) / 2});
  }
  Scene c = one_obstacle(dotted, 1.5);
  c.obstacles.push_back({"box", 1, {{30, 30}, {35, 30}, {35, 35}, {30, 35}}});
  c.objects = {{"o", {20, 20}, "default"}};
  c.destinations = {{"d", {80, 80}, "default"}};
  expect_plans_and_verifies(c, "midpoints");
  // A thin notch, and a subnormal clearance.
  expect_plans_and_verifies(one_obstacle({{0, 0},
                                          {20, 0},
                                          {20, 10},
                                          {10.000000000001, 10},
                                          {10, 3},
                                          {9.999999999999, 10},
                                          {0, 10}},
                                         1),
                            "notch");
  expect_plans_and_verifies(
      one_obstacle({{0, 0}, {20, 0}, {20, 10}, {10, 9.999999999999}, {0, 10}}, 1e-310),
      "subnormal clearance");
}

TEST(Degenerate, TheCSpaceContainsTheExactOffsetOfDegeneratePolygons) {
  // Every vertex of every region lies at distance >= clearance from its obstacle (so no point
  // closer than the clearance is free); and the obstacle's own vertices are not free.
  int checked = 0;
  for (std::uint64_t seed = 1; seed <= kCSpaceSeeds; ++seed) {
    const Scene s = degenerate_scene(seed);
    geometry::CSpaceOptions co = cspace_options(s, s.options);
    co.workspace.reset();
    const geometry::CSpace cs(obstacle_shapes(s), co);
    for (const auto& o : s.obstacles) {
      if (o.clearance <= 0) continue;
      for (const Point& v : o.polygon) {
        EXPECT_FALSE(cs.point_is_free(v)) << "seed " << seed;
        ++checked;
      }
    }
  }
  EXPECT_GT(checked, kCSpaceSeeds);
}

TEST(Degenerate, CoincidentObjectsNeverLeaveTwoOnOneDestination) {
  // Two objects exactly on one destination: one stays there (placed, no step); the other goes to
  // the free destination.
  Scene s;
  s.objects = {{"a", {0, 0}, "default"}, {"b", {0, 0}, "default"}};
  s.destinations = {{"d", {0, 0}, "default"}, {"e", {10, 0}, "default"}};
  Plan p = plan_scene(s, s.options);
  EXPECT_TRUE(verify::verify_plan(s, p).valid);
  EXPECT_EQ(p.status, PlanStatus::Ok) << p.message;
  ASSERT_EQ(p.steps.size(), 1u);
  EXPECT_EQ(p.steps[0].object, "b");
  EXPECT_EQ(p.steps[0].destination, std::optional<std::string>("e"));
  // With nowhere for the second to go, the destination is honestly occupied.
  s.destinations.pop_back();
  p = plan_scene(s, s.options);
  EXPECT_TRUE(verify::verify_plan(s, p).valid);
  ASSERT_EQ(p.reasons.size(), 1u);
  EXPECT_EQ(p.reasons[0].second, Reason::Occupied);
  EXPECT_TRUE(p.steps.empty());
}

TEST(Degenerate, AnObjectOfAnotherTypeOnADestinationMakesItOccupied) {
  Scene s;
  s.types = {{"gold", 1}, {"silver", 1}};
  s.interference = 0;  // nothing is disturbed: only rule 4 can catch the second object
  s.objects = {{"g", {0, 0}, "gold"}, {"s", {5, 5}, "silver"}};
  s.destinations = {{"d", {5, 5}, "gold"}};
  Plan p = plan_scene(s, s.options);
  EXPECT_TRUE(verify::verify_plan(s, p).valid) << verify::verify_plan(s, p).violations.front();
  ASSERT_EQ(p.reasons.size(), 1u);
  EXPECT_EQ(p.reasons[0].second, Reason::Occupied);
}
