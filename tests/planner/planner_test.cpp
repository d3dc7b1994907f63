// The planner end to end: every scene plans and verifies, infeasible scenes name the right
// destinations, optimality against brute force, detours against the naive graph, repair,
// sequencing arcs, cycles, PRM, dense discs, and metamorphic invariance.
#include <nanoplan/geometry/cspace.hpp>
#include <nanoplan/geometry/paths.hpp>
#include <nanoplan/io/json.hpp>
#include <nanoplan/matching/hungarian.hpp>
#include <nanoplan/model/names.hpp>
#include <nanoplan/planner/moves.hpp>
#include <nanoplan/planner/planner.hpp>
#include <nanoplan/scenes/generate.hpp>
#include <nanoplan/verify/verify.hpp>

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <functional>
#include <limits>
#include <map>
#include <random>
#include <set>
#include <sstream>

using namespace nanoplan;
namespace fs = std::filesystem;

namespace {

Scene load(const std::string& name) {
  return io::read_scene_file(std::string(NANOPLAN_TEST_DATA) + "/" + name);
}

double stat(const Plan& p, const std::string& key) {
  double found = NAN;
  for_each_stat(p.stats, [&](const char* name, double value, bool) {
    if (key == name) found = value;
  });
  if (std::isnan(found)) ADD_FAILURE() << "no stat " << key;
  return found;
}

std::string reason(const Plan& p, const std::string& dest) {
  for (const auto& [d, r] : p.reasons)
    if (d == dest) return to_string(r);
  return "";
}

void expect_valid(const Scene& s, const Plan& p, const std::string& what) {
  auto r = verify::verify_plan(s, p);
  std::string lines;
  for (const auto& v : r.violations) lines += v + "\n";
  EXPECT_TRUE(r.valid) << what << "\n" << lines;
}

Scene generated(const char* layout, int objects, int obstacles, std::uint64_t seed,
                double density = 0.2) {
  GenerateOptions g = default_generate_options();
  g.layout = layout, g.objects = objects, g.obstacles = obstacles, g.seed = seed,
  g.density = density;
  return generate_scene(g);
}

struct ManifestEntry {
  std::string file, status, reasons;
};

// tests/data/manifest.tsv: each scene with the status and reasons its plan must have.
std::vector<ManifestEntry> manifest() {
  std::istringstream in(io::read_text_file(std::string(NANOPLAN_TEST_DATA) + "/manifest.tsv"));
  std::vector<ManifestEntry> out;
  for (std::string line; std::getline(in, line);) {
    if (line.empty() || line[0] == '#') continue;
    ManifestEntry e;
    std::istringstream fields(line);
    std::getline(fields, e.file, '\t');
    std::getline(fields, e.status, '\t');
    std::getline(fields, e.reasons, '\t');
    out.push_back(e);
  }
  return out;
}

int step_index(const Plan& p, const std::string& dest) {
  for (size_t i = 0; i < p.steps.size(); ++i)
    if (p.steps[i].destination == dest) return static_cast<int>(i);
  return -1;
}

}  // namespace

TEST(Planner, EverySceneInTheManifestPlansAndVerifiesWithItsStatusAndReasons) {
  const auto cases = manifest();
  ASSERT_GE(cases.size(), 20u);
  // Every scene file of tests/data is in the manifest, so none is skipped by accident.
  size_t files = 0;
  for (const char* folder : {"", "/reference"})
    for (const auto& e : fs::directory_iterator(std::string(NANOPLAN_TEST_DATA) + folder))
      files += e.path().extension() == ".json";
  EXPECT_EQ(files, cases.size());
  for (const auto& c : cases) {
    Scene s = load(c.file);
    Plan p = plan_scene(s);
    expect_valid(s, p, c.file);
    EXPECT_EQ(to_string(p.status), c.status) << c.file << ": " << p.message;
    std::string reasons;
    for (const auto& [d, why] : p.reasons)
      reasons += (reasons.empty() ? "" : ",") + d + "=" + to_string(why);
    EXPECT_EQ(reasons, c.reasons) << c.file;
    EXPECT_EQ(p.message.empty(), p.status == PlanStatus::Ok) << c.file;
  }
}

TEST(Planner, TheSharedReferenceScenesAreTheCopiesInTestData) {
  if (!fs::exists(NANOPLAN_SHARED_SCENES))
    GTEST_SKIP() << "no " << NANOPLAN_SHARED_SCENES << " (a user's clone has none); "
                 << "tests/data/reference holds the copies every other test uses";
  for (const auto& e : fs::directory_iterator(NANOPLAN_SHARED_SCENES)) {
    if (e.path().extension() != ".json") continue;
    const std::string copy =
        std::string(NANOPLAN_TEST_DATA) + "/reference/" + e.path().filename().string();
    ASSERT_TRUE(fs::exists(copy)) << e.path() << " has no copy in tests/data/reference";
    EXPECT_EQ(io::read_text_file(e.path().string()), io::read_text_file(copy)) << copy;
  }
}

TEST(Planner, EnclosedAndForbiddenDestinationsAreNamed) {
  Scene s = load("enclosed-infeasible.json");
  Plan p = plan_scene(s);
  EXPECT_EQ(p.status, PlanStatus::Infeasible);
  EXPECT_EQ(p.unreachable, (std::vector<std::string>{"d0", "d3"}));
  EXPECT_EQ(reason(p, "d0"), "disconnected");
  EXPECT_EQ(reason(p, "d3"), "forbidden");
  EXPECT_EQ(p.steps.size(), 2u);
  expect_valid(s, p, "enclosed");
  Plan q = plan_scene(load("reference/enclosed-infeasible.json"));
  EXPECT_EQ(q.unreachable, (std::vector<std::string>{"d0", "d3"}));
  EXPECT_EQ(reason(q, "d3"), "forbidden");
}

TEST(Planner, CrowdedDestinationsAndStuckObjects) {
  Scene s = load("crowded-stuck-infeasible.json");
  Plan p = plan_scene(s);
  EXPECT_EQ(reason(p, "d1"), "crowded");
  // The message compares the spacing with the interference distance, both numbers given.
  std::ostringstream both;
  both << "are "
       << std::hypot(s.destinations[1].at.x - s.destinations[0].at.x,
                     s.destinations[1].at.y - s.destinations[0].at.y)
       << " apart; the interference distance is " << 2 * s.object_radius;
  EXPECT_NE(p.message.find(both.str()), std::string::npos) << p.message;
  EXPECT_EQ(p.stuck, (std::vector<std::string>{"stuck"}));
  EXPECT_NE(p.message.find("1 object stuck is stuck in forbidden space"), std::string::npos)
      << p.message;  // an infeasible plan names its stuck objects
  for (const auto& st : p.steps) EXPECT_NE(st.object, "stuck");
  expect_valid(s, p, "crowded");
  // Too few objects of a type.
  Scene few = s;
  few.destinations = {
      {"x", {0, -20}, "default"}, {"y", {0, -30}, "default"}, {"z", {0, -40}, "default"}};
  Plan q = plan_scene(few);
  EXPECT_EQ(q.unreachable.size(), 1u);
  EXPECT_EQ(reason(q, q.unreachable[0]), "too_few");
  expect_valid(few, q, "too few");
}

TEST(Planner, WithoutObstaclesThePushCostIsTheOptimalAssignment) {
  int compared = 0;
  for (std::uint64_t seed = 1; seed <= 30; ++seed) {
    GenerateOptions g = default_generate_options();
    g.objects = 7, g.destinations = 5, g.obstacles = 0, g.seed = seed, g.size = 120;
    Scene s = generate_scene(g);
    Plan p = plan_scene(s);
    expect_valid(s, p, "no obstacles");
    if (stat(p, "exchanges") + stat(p, "buffer_moves") + stat(p, "reroutes") > 0 ||
        p.status != PlanStatus::Ok)
      continue;
    if (stat(p, "repair_rounds") > 0) continue;  // a resting object forced another choice
    // Brute force over all injections of 5 destinations into 7 objects.
    std::vector<int> idx(7);
    for (int i = 0; i < 7; ++i) idx[i] = i;
    double best = INFINITY;
    do {
      double c = 0;
      for (int d = 0; d < 5; ++d)
        c += std::hypot(s.objects[idx[d]].at.x - s.destinations[d].at.x,
                        s.objects[idx[d]].at.y - s.destinations[d].at.y);
      best = std::min(best, c);
    } while (std::next_permutation(idx.begin(), idx.end()));
    EXPECT_NEAR(p.cost.push, best, 1e-9 * best) << "seed " << seed;
    ++compared;
  }
  EXPECT_GE(compared, 15);
}

TEST(Planner, SquaredLengthCostMinimisesTheSumOfSquares) {
  int compared = 0;
  for (std::uint64_t seed = 1; seed <= 20; ++seed) {
    GenerateOptions g = default_generate_options();
    g.objects = 6, g.destinations = 4, g.obstacles = 0, g.seed = seed, g.size = 100;
    Scene s = generate_scene(g);
    PlannerOptions o = s.options;
    o.cost = CostKind::SquaredLength;
    Plan p = plan_scene(s, o);
    expect_valid(s, p, "squared");
    if (stat(p, "exchanges") + stat(p, "buffer_moves") + stat(p, "reroutes") +
            stat(p, "repair_rounds") >
        0)
      continue;
    double mine = 0;
    for (const auto& st : p.steps) mine += std::pow(path_length(st.path), 2);
    std::vector<int> idx{0, 1, 2, 3, 4, 5};
    double best = INFINITY;
    do {
      double c = 0;
      for (int d = 0; d < 4; ++d)
        c += std::pow(s.objects[idx[d]].at.x - s.destinations[d].at.x, 2) +
             std::pow(s.objects[idx[d]].at.y - s.destinations[d].at.y, 2);
      best = std::min(best, c);
    } while (std::next_permutation(idx.begin(), idx.end()));
    EXPECT_NEAR(mine, best, 1e-9 * best) << "seed " << seed;
    ++compared;
  }
  EXPECT_GE(compared, 10);
}

TEST(Planner, WithDirectPathsEverywhereThePushCostIsTheSafeDirectOptimum) {
  int compared = 0;
  for (std::uint64_t seed = 1; seed <= 12; ++seed) {
    Scene s = generated("uniform", 30, 4, seed);
    Plan p = plan_scene(s);
    expect_valid(s, p, "uniform");
    if (stat(p, "detours") + stat(p, "exchanges") + stat(p, "buffer_moves") + stat(p, "reroutes") +
            stat(p, "repair_rounds") >
        0)
      continue;
    geometry::CSpace cs(obstacle_shapes(s), geometry::default_cspace_options());
    matching::CostMatrix m{s.destinations.size(), s.objects.size(), {}};
    for (const auto& d : s.destinations)
      for (const auto& o : s.objects)
        m.cost.push_back(cs.segment_is_safe(o.at, d.at)
                             ? std::hypot(o.at.x - d.at.x, o.at.y - d.at.y)
                             : matching::kForbidden);
    auto a = matching::solve_assignment(m);
    ASSERT_EQ(a.status, matching::AssignmentStatus::Ok);
    EXPECT_NEAR(p.cost.push, a.cost, 1e-9 * a.cost) << "seed " << seed;
    ++compared;
  }
  EXPECT_GE(compared, 4);
}

TEST(Planner, DetoursAreNoLongerThanTheNaiveGraphsShortestPath) {
  int detours = 0;
  std::vector<Scene> scenes{generated("cups", 9, -1, 2), generated("corridor", 12, -1, 3),
                            load("reference/cups-only-hidden-9.json")};
  for (const Scene& s : scenes) {
    Plan p = plan_scene(s);
    expect_valid(s, p, "detours");
    geometry::CSpace cs(obstacle_shapes(s), geometry::default_cspace_options());
    for (const auto& st : p.steps) {
      if (st.kind != StepKind::Detour) continue;
      auto naive = geometry::naive_shortest_path(cs, st.path.front(), st.path.back());
      ASSERT_TRUE(naive.has_value());
      double mine = path_length(st.path), best = path_length(*naive);
      if (stat(p, "reroutes") == 0) {
        EXPECT_LE(mine, best * (1 + 1e-9));
      }
      ++detours;
    }
  }
  EXPECT_GE(detours, 5);
}

TEST(Planner, RepairAvoidsASurplusObjectOnTheOptimalDirectPath) {
  Scene s = load("repair.json");
  Plan p = plan_scene(s);
  ASSERT_EQ(p.status, PlanStatus::Ok);
  expect_valid(s, p, "repair");
  ASSERT_EQ(p.steps.size(), 1u);
  // Straight from A would pass C at 0.5; the plan goes around C or takes B.
  EXPECT_TRUE(p.steps[0].object == "B" || p.steps[0].path.size() > 2);
  EXPECT_FALSE(geometry::disturbs({5, 0.5}, p.steps[0].path, 2.0));
}

TEST(Planner, ADestinationOnAnotherPathAndAStartOnAnotherPathOrderThePushes) {
  Plan dest = plan_scene(load("destination-on-path.json"));
  ASSERT_EQ(dest.status, PlanStatus::Ok);
  EXPECT_LT(step_index(dest, "d0"), step_index(dest, "d1"));  // fill d1 only once o0 has passed
  EXPECT_GE(stat(dest, "precedence_arcs"), 1);
  Plan start = plan_scene(load("start-on-path.json"));
  ASSERT_EQ(start.status, PlanStatus::Ok);
  EXPECT_LT(step_index(start, "d1"), step_index(start, "d0"));  // o1 must leave o0's way first
}

TEST(Planner, CyclesAreResolvedOrReportedWithTheirPushes) {
  // Starts on each other's paths (two and three pushes), destinations on each other's paths,
  // and a one-lane corridor where only a buffer move into a side pocket helps.
  for (const char* name :
       {"two-cycle.json", "three-cycle.json", "destination-cycle.json", "one-lane-pocket.json"}) {
    Scene s = load(name);
    Plan p = plan_scene(s);
    EXPECT_EQ(p.status, PlanStatus::Ok) << name << ": " << p.message;
    EXPECT_EQ(stat(p, "initial_fvs"), 1) << name;
    EXPECT_GE(stat(p, "reroutes") + stat(p, "buffer_moves"), 1) << name;
    EXPECT_LE(stat(p, "buffer_moves"), 2 * stat(p, "initial_fvs")) << name;
    expect_valid(s, p, name);
    PlannerOptions off = s.options;
    off.resolve_cycles = false;
    off.fallback = FallbackKind::None;
    Plan q = plan_scene(s, off);
    EXPECT_EQ(q.status, PlanStatus::Infeasible);
    for (const auto& d : s.destinations) EXPECT_EQ(reason(q, d.id), "cycle") << name;
    EXPECT_NE(q.message.find("precedence cycle"), std::string::npos);
    expect_valid(s, q, name);
    // The chains fallback completes the unresolved plan from where it leaves the objects.
    off.fallback = FallbackKind::Chains;
    Plan c = plan_scene(s, off);
    expect_valid(s, c, name + std::string(" by chains"));
    EXPECT_LE(c.unreachable.size(), q.unreachable.size()) << name;
    if (std::string(name) != "one-lane-pocket.json") {
      EXPECT_EQ(c.status, PlanStatus::Ok) << name;
    }
  }
}

TEST(Planner, ABufferMoveStepsAsideWhenNoDetourExists) {
  Scene s = load("one-lane-pocket.json");
  Plan p = plan_scene(s);
  ASSERT_EQ(p.status, PlanStatus::Ok) << p.message;
  EXPECT_EQ(stat(p, "reroutes"), 0);
  EXPECT_EQ(stat(p, "buffer_moves"), 1);
  ASSERT_EQ(p.steps.size(), 3u);
  EXPECT_EQ(p.steps[0].kind, StepKind::Buffer);
  EXPECT_FALSE(p.steps[0].destination.has_value());
  EXPECT_EQ(p.steps[0].object, p.steps[2].object);  // the same object finishes later
  EXPECT_EQ(p.steps[2].path.front(), p.steps[0].path.back());
  expect_valid(s, p, "pocket");
}

TEST(Planner, PrmPlansTheCorridor) {
  Scene s = generated("corridor", 20, -1, 5);
  PlannerOptions o = s.options;
  o.path_finder = PathFinderKind::Prm;
  Plan p = plan_scene(s, o);
  EXPECT_EQ(p.status, PlanStatus::Ok) << p.message;
  expect_valid(s, p, "prm corridor");
  EXPECT_GE(stat(p, "detours"), 1);
  Plan again = plan_scene(s, o);
  EXPECT_EQ(again.cost.total, p.cost.total);  // seeded, reproducible
  Scene c = load("reference/corridor-40.json");
  Plan q = plan_scene(c, o);
  EXPECT_EQ(q.status, PlanStatus::Ok) << q.message;
  expect_valid(c, q, "prm reference corridor");
}

// The sparse (certified) assignment against the dense one, its oracle: the same optimum on every
// layout, mode and cost, wherever the rest of the pipeline did not depart from the assignment.
TEST(Planner, TheSparseSolverFindsTheDenseSolversOptimum) {
  struct Case {
    const char* layout;
    int objects, obstacles;
  };
  int compared = 0;
  for (const Case& c : {Case{"uniform", 200, 20}, Case{"cups", 40, -1}, Case{"lattice", 150, -1},
                        Case{"corridor", 60, -1}, Case{"uniform", 300, 0},
                        // A larger corridor: every destination uncovered, every row of the
                        // sparse graph opened whole by its search.
                        Case{"corridor", 180, -1}}) {
    for (std::uint64_t seed = 1; seed <= 2; ++seed) {
      for (int variant = 0; variant < 3; ++variant) {
        Scene s = generated(c.layout, c.objects, c.obstacles, seed);
        PlannerOptions dense = s.options, sparse = s.options;
        if (variant == 1) dense.cost = sparse.cost = CostKind::SquaredLength;
        if (variant == 2) dense.assignment = sparse.assignment = AssignmentMode::Geodesic;
        dense.solver = SolverKind::Dense, sparse.solver = SolverKind::Sparse;
        const std::string what = std::string(c.layout) + " seed " + std::to_string(seed) +
                                 " variant " + std::to_string(variant);
        const Plan a = plan_scene(s, dense), b = plan_scene(s, sparse);
        expect_valid(s, b, what);
        EXPECT_EQ(a.status, b.status) << what;
        EXPECT_EQ(a.unreachable.size(), b.unreachable.size()) << what;
        if (stat(a, "repair_rounds") + stat(b, "repair_rounds") > 0 || variant == 1) continue;
        // What the assignment chose: the pushes before cycle resolution changed them.
        const double da = a.cost.push - a.stats.extra_push_length.value_or(0);
        const double db = b.cost.push - b.stats.extra_push_length.value_or(0);
        EXPECT_NEAR(da, db, 1e-9 * da) << what;
        ++compared;
      }
    }
  }
  EXPECT_GE(compared, 12);
}

TEST(Planner, GeodesicAssignmentIsValidAndNoLongerThanPaper) {
  for (std::uint64_t seed = 1; seed <= 3; ++seed) {
    Scene s = generated("cups", 12, -1, seed);
    PlannerOptions geo = s.options;
    geo.assignment = AssignmentMode::Geodesic;
    Plan g = plan_scene(s, geo), p = plan_scene(s);
    expect_valid(s, g, "geodesic");
    if (stat(g, "exchanges") + stat(g, "buffer_moves") + stat(p, "exchanges") +
                stat(p, "buffer_moves") + stat(g, "reroutes") + stat(p, "reroutes") ==
            0 &&
        g.status == PlanStatus::Ok && p.status == PlanStatus::Ok) {
      EXPECT_LE(g.cost.push, p.cost.push * (1 + 1e-12)) << "seed " << seed;
    }
  }
}

TEST(Planner, DenseDiscRearrangementsAreSolvedOrHonestlyInfeasible) {
  for (double density : {0.2, 0.3}) {
    int ok = 0;
    for (std::uint64_t seed = 1; seed <= 5; ++seed) {
      Scene s = generated("discs", 40, -1, seed, density);
      Plan p = plan_scene(s);
      expect_valid(s, p, "discs");
      if (p.status == PlanStatus::Ok) {
        ++ok;
        EXPECT_LE(stat(p, "buffer_moves"), 2 * stat(p, "initial_fvs"));
      } else {
        EXPECT_FALSE(p.reasons.empty());
      }
    }
    if (density == 0.2) {
      EXPECT_GE(ok, 4);
    }
    RecordProperty("discs_ok_at_" + std::to_string(static_cast<int>(density * 100)), ok);
  }
}

TEST(Planner, PushCostSurvivesQuarterTurnsMirrorsAndDyadicTranslations) {
  auto transform = [](Scene s, auto f) {
    for (auto& o : s.objects) o.at = f(o.at);
    for (auto& d : s.destinations) d.at = f(d.at);
    for (auto& ob : s.obstacles) {
      for (auto& q : ob.polygon) q = f(q);
      if (ob.polygon.size() >= 3) {
        double a = 0;
        for (size_t i = 0; i < ob.polygon.size(); ++i) {
          const Point &p = ob.polygon[i], &q = ob.polygon[(i + 1) % ob.polygon.size()];
          a += p.x * q.y - q.x * p.y;
        }
        if (a < 0) std::reverse(ob.polygon.begin(), ob.polygon.end());
      }
    }
    return s;
  };
  int compared = 0;
  for (std::uint64_t seed = 1; seed <= 4; ++seed) {
    Scene s = generated(seed % 2 ? "uniform" : "cups", 25, 6, seed);
    Plan base = plan_scene(s);
    ASSERT_EQ(base.status, PlanStatus::Ok);
    std::vector<Scene> variants{transform(s,
                                          [](Point p) {
                                            return Point{-p.y, p.x};
                                          }),
                                transform(s,
                                          [](Point p) {
                                            return Point{-p.x, p.y};
                                          }),
                                transform(s, [](Point p) {
                                  return Point{p.x + 4096, p.y - 1024};
                                })};
    for (const Scene& v : variants) {
      Plan q = plan_scene(v);
      expect_valid(v, q, "variant");
      EXPECT_NEAR(q.cost.push, base.cost.push, 1e-12 * base.cost.push) << "seed " << seed;
      ++compared;
    }
  }
  EXPECT_EQ(compared, 12);
}

// `generate --layout array`: every atom on a trap site, about `load` of the traps filled, the
// centred block as destinations with 10 % more atoms expected than sites, neighbours touching by
// default; reproducible; and every plan of the family passes the verifier, whatever its status.
TEST(Planner, ArrayLayoutIsTheTrapGridFamilyAndItsPlansVerify) {
  for (std::uint64_t seed = 1; seed <= 3; ++seed)
    for (double load : {0.5, 0.7}) {
      GenerateOptions g = default_generate_options();
      g.layout = "array", g.grid = 12, g.load = load, g.seed = seed;
      const Scene s = generate_scene(g);
      const double pitch = 4 * g.radius, traps = double(g.grid) * g.grid;
      const double sigma = std::sqrt(traps * load * (1 - load));
      EXPECT_NEAR(double(s.objects.size()), load * traps, 5 * sigma);
      std::set<std::pair<double, double>> sites;
      for (const Object& o : s.objects) {
        const double i = o.at.x / pitch, j = o.at.y / pitch;
        EXPECT_EQ(i, std::round(i));
        EXPECT_EQ(j, std::round(j));
        EXPECT_TRUE(i >= 0 && i < g.grid && j >= 0 && j < g.grid);
        EXPECT_TRUE(sites.insert({o.at.x, o.at.y}).second) << "two atoms in one trap";
      }
      const double block = std::sqrt(double(s.destinations.size()));
      ASSERT_EQ(block, std::round(block));
      EXPECT_GE(load * traps, 1.1 * block * block);
      EXPECT_LT(load * traps, 1.1 * (block + 1) * (block + 1));
      double cx = 0, cy = 0;
      for (const Destination& d : s.destinations) cx += d.at.x, cy += d.at.y;
      const double centre = (g.grid - 1) * pitch / 2, n = double(s.destinations.size());
      EXPECT_LE(std::fabs(cx / n - centre), pitch / 2 + 1e-9);
      EXPECT_LE(std::fabs(cy / n - centre), pitch / 2 + 1e-9);
      ASSERT_TRUE(s.interference.has_value());
      EXPECT_EQ(*s.interference, pitch);
      const Scene again = generate_scene(g);
      ASSERT_EQ(again.objects.size(), s.objects.size());
      for (size_t k = 0; k < s.objects.size(); ++k) EXPECT_EQ(again.objects[k].at, s.objects[k].at);
      expect_valid(s, plan_scene(s), "array seed " + std::to_string(seed));
    }
}

// Issue 13's family through the general pipeline (the trap-grid stage off): trap arrays at loads
// 0.5 and 0.7, interference from half the spacing to the spacing. Placed atoms are kept first;
// where that leaves sites empty on cycles or limits, the fallback plans again with squared length
// and placed atoms free to shift. Every plan is ok and verified, no step has zero length, and
// moved_in_place counts exactly the steps whose atom started on a site. Without the fallback the
// same family is infeasible somewhere (else this test would not show what the fallback does).
TEST(Planner, DenseArraysPlanOkThroughTheGeneralPipeline) {
  int infeasible_without = 0, cases = 0;
  for (std::uint64_t seed = 1; seed <= 2; ++seed)
    for (double load : {0.5, 0.7})
      for (double spacings : {0.5, 0.75, 1.0}) {
        GenerateOptions g = default_generate_options();
        g.layout = "array", g.grid = 14, g.load = load, g.seed = seed;
        g.interference = spacings * 4 * g.radius;
        const Scene s = generate_scene(g);
        const std::string what = "seed " + std::to_string(seed) + " load " + std::to_string(load) +
                                 " interference " + std::to_string(spacings);
        PlannerOptions general = s.options;
        general.lattice = false;
        const Plan p = plan_scene(s, general);
        EXPECT_EQ(p.status, PlanStatus::Ok) << what << ": " << p.message;
        expect_valid(s, p, what);
        std::set<std::pair<double, double>> sites;
        for (const Destination& d : s.destinations) sites.insert({d.at.x, d.at.y});
        std::map<std::string, Point> start;
        for (const Object& o : s.objects) start[o.id] = o.at;
        long moved_in_place = 0;
        for (const Step& st : p.steps) {
          EXPECT_GT(path_length(st.path), 0) << what << ": a zero-length step";
          const Point a = start.at(st.object);
          moved_in_place += sites.count({a.x, a.y}) > 0;
        }
        EXPECT_EQ(p.stats.moved_in_place, moved_in_place) << what;
        PlannerOptions none = general;
        none.fallback = FallbackKind::None;
        const Plan q = plan_scene(s, none);
        expect_valid(s, q, what + " without the fallback");
        EXPECT_EQ(q.stats.fallback_runs, 0);
        infeasible_without += q.status == PlanStatus::Infeasible;
        if (q.status == PlanStatus::Infeasible) {
          EXPECT_EQ(p.stats.fallback_kept, 1) << what;
        }
        ++cases;
      }
  EXPECT_EQ(cases, 12);
  EXPECT_GT(infeasible_without, 0);
}

// With a placement tolerance the placed objects are declared done: the fallback may still run
// (squared length) but never moves them, even where that leaves sites empty.
// The repair loop gives up early where most pushes pass placed atoms that never move and no
// reroute helps (the 30 x 30 array's first plan: 9 rounds before, every one of them futile).
TEST(Planner, TheRepairLoopStopsEarlyWhereMostPushesPassPlacedAtoms) {
  GenerateOptions g = default_generate_options();
  g.layout = "array", g.grid = 30, g.load = 0.5, g.seed = 1;
  const Scene s = generate_scene(g);
  PlannerOptions none = s.options;
  none.fallback = FallbackKind::None, none.lattice = false;
  const Plan q = plan_scene(s, none);
  expect_valid(s, q, "the first plan");
  EXPECT_EQ(q.status, PlanStatus::Infeasible);
  EXPECT_LE(q.stats.repair_rounds, 2);
  EXPECT_GT(std::count_if(q.reasons.begin(), q.reasons.end(),
                          [](const auto& r) { return r.second == Reason::GaveUp; }),
            0);
}

// A plan's order is improved once it is kept: the first plan that the squared fallback replaces
// (an array whose length plan leaves sites empty) is never improved, the kept one is, after the
// fallback's verdict; a plan the chains complete (two enclosed destinations) is improved before
// they replay it. The arrays' travel is below the nearest-next order's, and every gap is the one
// of the plan's own travel and bound.
TEST(Planner, AnOrderIsImprovedOnlyOnceItsPlanIsKept) {
  std::vector<std::pair<std::string, Scene>> cases;
  for (const std::uint64_t seed : {1, 2, 3}) {
    GenerateOptions g = default_generate_options();
    g.layout = "array", g.grid = 14, g.load = 0.5, g.seed = seed;
    g.interference = 4 * g.radius;
    cases.push_back({"array seed " + std::to_string(seed), generate_scene(g)});
  }
  cases.push_back({"enclosed", load("enclosed-infeasible.json")});
  for (const auto& [what, s] : cases) {
    PlannerOptions o = s.options;
    o.lattice = false;
    std::vector<std::string> lines;
    const Plan p = plan_scene(s, o, [&](const std::string& line) { lines.push_back(line); });
    expect_valid(s, p, what);
    const auto at = [&](const std::string& part) {
      return std::find_if(lines.begin(), lines.end(),
                          [&](const std::string& l) { return l.find(part) != std::string::npos; }) -
             lines.begin();
    };
    const auto none = static_cast<std::ptrdiff_t>(lines.size());
    EXPECT_EQ(std::count(lines.begin(), lines.end(), "order: started"), 1) << what;
    const std::ptrdiff_t order = at("order: started"), squared = at("again with squared length"),
                         chains = at("filling them by shifting chains");
    if (what == "enclosed") {
      ASSERT_LT(chains, none) << what;
      EXPECT_EQ(squared, none) << what;
      EXPECT_LT(order, chains) << what;
    } else {
      ASSERT_EQ(p.status, PlanStatus::Ok) << what << ": " << p.message;
      EXPECT_EQ(p.stats.fallback_kept, 1) << what;
      ASSERT_LT(squared, none) << what;
      EXPECT_LT(at("fallback: kept"), order) << what;
    }
    ASSERT_TRUE(p.stats.travel_lower_bound && p.stats.travel_gap) << what;
    EXPECT_EQ(*p.stats.travel_gap, std::max(0.0, p.cost.travel / *p.stats.travel_lower_bound - 1))
        << what;
    PlannerOptions plain = o;
    plain.order = OrderKind::NearestNext;
    const Plan q = plan_scene(s, plain);
    EXPECT_EQ(q.unreachable, p.unreachable) << what;
    if (what == "enclosed") {
      EXPECT_LE(p.cost.travel, q.cost.travel) << what;  // a few pushes: little to improve
    } else {
      EXPECT_LT(p.cost.travel, q.cost.travel) << what;
    }
  }
}

TEST(Planner, TheFallbackKeepsObjectsPlacedWithinATolerance) {
  GenerateOptions g = default_generate_options();
  g.layout = "array", g.grid = 14, g.load = 0.5, g.seed = 1;
  Scene s = generate_scene(g);
  s.placement_tolerance = 0.01;
  const Plan p = plan_scene(s);
  expect_valid(s, p, "tolerant array");
  EXPECT_GE(p.stats.fallback_runs, 1);
  EXPECT_EQ(p.stats.moved_in_place, 0);
  std::set<std::pair<double, double>> sites;
  for (const Destination& d : s.destinations) sites.insert({d.at.x, d.at.y});
  std::set<std::string> in_place;
  for (const Object& o : s.objects)
    if (sites.count({o.at.x, o.at.y})) in_place.insert(o.id);
  for (const Step& st : p.steps) EXPECT_EQ(in_place.count(st.object), 0u) << st.object;
}

// Fewer atoms than sites: infeasible with too_few, and every destination it lists is empty at
// the end (a site an atom stays on is never listed).
TEST(Planner, AnArrayShortOfAtomsListsOnlyEmptySites) {
  GenerateOptions g = default_generate_options();
  g.layout = "array", g.grid = 12, g.load = 0.5, g.block = 11, g.seed = 4;
  const Scene s = generate_scene(g);
  ASSERT_LT(s.objects.size(), s.destinations.size());
  const Plan p = plan_scene(s);
  ASSERT_EQ(p.status, PlanStatus::Infeasible);
  expect_valid(s, p, "short of atoms");
  std::map<std::string, Point> at;
  for (const Object& o : s.objects) at[o.id] = o.at;
  for (const Step& st : p.steps) at[st.object] = st.path.back();
  std::set<std::pair<double, double>> held;
  for (const auto& [id, q] : at) held.insert({q.x, q.y});
  for (const auto& [id, reason] : p.reasons) {
    const auto d = std::find_if(s.destinations.begin(), s.destinations.end(),
                                [&](const Destination& x) { return x.id == id; });
    ASSERT_NE(d, s.destinations.end());
    EXPECT_EQ(held.count({d->at.x, d->at.y}), 0u) << id << " is listed but holds an atom";
  }
  EXPECT_GE(p.reasons.size(), s.destinations.size() - s.objects.size());
}

// `placement_tolerance`: an object closer than it to a destination of its type stays and fills
// it (no step, the verifier agrees); without it the same object is pushed; a plan that leaves it
// there is invalid once the tolerance is gone; the field reads and writes back.
TEST(Planner, PlacementToleranceKeepsNearlyPlacedObjects) {
  Scene s;
  s.objects = {{"near", {10.3, 0}, "default"}, {"far", {40, 30}, "default"}};
  s.destinations = {{"d0", {10, 0}, "default"}, {"d1", {60, 30}, "default"}};
  const Plan exact = plan_scene(s);
  ASSERT_EQ(exact.status, PlanStatus::Ok);
  EXPECT_EQ(exact.steps.size(), 2u);  // both pushed: 0.3 is not 0
  s.placement_tolerance = 0.5;
  const Plan tolerant = plan_scene(s);
  ASSERT_EQ(tolerant.status, PlanStatus::Ok) << tolerant.message;
  ASSERT_EQ(tolerant.steps.size(), 1u);
  EXPECT_EQ(tolerant.steps[0].object, "far");
  expect_valid(s, tolerant, "tolerant");
  Scene strict = s;
  strict.placement_tolerance = 0.3;  // closer than 0.3 is required: 0.3 away does not count
  EXPECT_FALSE(verify::verify_plan(strict, tolerant).valid);
  EXPECT_EQ(plan_scene(strict).steps.size(), 2u);
  const Scene back = io::parse_scene(io::write_scene(s), "round trip");
  EXPECT_EQ(back.placement_tolerance, s.placement_tolerance);
  EXPECT_THROW(io::parse_scene(R"({"objects": [], "destinations": [], "placement_tolerance": -1})",
                               "negative"),
               InputError);
}

// The order improver only reorders: the same steps as the paper's nearest-next order, never more
// travel, every plan valid, and the travel bound below the travel of both orders.
TEST(Planner, TheImprovedOrderReordersTheSameStepsWithNoMoreTravel) {
  std::vector<std::pair<std::string, Scene>> scenes;
  for (const auto& e : manifest()) scenes.push_back({e.file, load(e.file)});
  scenes.push_back({"uniform 300", generated("uniform", 300, 30, 5)});
  scenes.push_back({"wires 40", generated("wires", 40, 0, 2)});
  auto key = [](const Step& s) {
    std::ostringstream k;
    k.precision(17);
    k << s.object << ' ' << s.destination.value_or("-");
    for (const Point& q : s.path) k << ' ' << q.x << ' ' << q.y;
    return k.str();
  };
  int improved_some = 0;
  for (auto& [name, s] : scenes) {
    PlannerOptions paper = s.options, ours = s.options;
    paper.order = OrderKind::NearestNext;
    const Plan a = plan_scene(s, paper), b = plan_scene(s, ours);
    expect_valid(s, b, name);
    std::multiset<std::string> ka, kb;
    for (const Step& x : a.steps) ka.insert(key(x));
    for (const Step& x : b.steps) kb.insert(key(x));
    EXPECT_EQ(ka, kb) << name;
    EXPECT_LE(b.cost.travel, a.cost.travel * (1 + 1e-12)) << name;
    improved_some += b.cost.travel < a.cost.travel * (1 - 1e-6);
    const double bound = b.stats.travel_lower_bound.value_or(-1);
    EXPECT_GE(bound, 0) << name;
    EXPECT_LE(bound, b.cost.travel * (1 + 1e-12)) << name;
    EXPECT_EQ(b.stats.travel_gap.has_value(), bound > 0) << name;
  }
  EXPECT_GE(improved_some, 3);
}

// With a time model the improver orders for execution time (the tip's travel between landing
// and lift points), never slower than the paper's order, and the plan reports its estimate.
TEST(Planner, WithATimeModelTheOrderIsForExecutionTime) {
  for (std::uint64_t seed = 1; seed <= 3; ++seed) {
    Scene s = generated("uniform", 200, 20, seed);
    s.robot_start = Point{0, 0};
    s.tip = TipModel{2, 200, 2000, 2, 0.5, 30};
    PlannerOptions paper = s.options;
    paper.order = OrderKind::NearestNext;
    const Plan a = plan_scene(s, paper), b = plan_scene(s, s.options);
    expect_valid(s, b, "timed uniform");
    ASSERT_TRUE(a.stats.execution_s && b.stats.execution_s);
    EXPECT_DOUBLE_EQ(*b.stats.execution_s, execution_time(s, b.steps).total_s);
    EXPECT_LT(*b.stats.execution_s, *a.stats.execution_s) << seed;
    // Only the travel depends on the order: pushing and landings are the same.
    EXPECT_NEAR(execution_time(s, a.steps).push_s, execution_time(s, b.steps).push_s, 1e-6);
    EXPECT_EQ(execution_time(s, a.steps).reapproaches, execution_time(s, b.steps).reapproaches);
  }
  EXPECT_FALSE(plan_scene(generated("uniform", 20, 2, 1)).stats.execution_s);
}

// Re-imaged positions without ids: the least-squared-distance matching keeps each particle's
// id whether it moved a little or was knocked far, drops the expected ones nobody matches and
// adds the observed ones left over; with ids, an unknown id is a new particle.
TEST(Planner, ReimagedScenesMatchParticlesByPositionOrId) {
  Scene s;
  s.objects = {{"a", {0, 0}, "default"}, {"b", {10, 0}, "default"}, {"c", {20, 0}, "default"}};
  std::vector<Object> seen = {{"", {10.2, 0.1}, "default"},
                              {"", {0.1, 30}, "default"},  // a, knocked far
                              {"", {50, 50}, "default"}};  // far, but c's by the sum
  const Scene r = reimaged(s, seen, false);
  ASSERT_EQ(r.objects.size(), 3u);
  EXPECT_EQ(r.objects[0].id, "b");
  EXPECT_EQ(r.objects[0].at, (Point{10.2, 0.1}));
  // Of a and c, matching the particle at (0.1, 30) to a and (50, 50) to c costs 900.01 + 3400,
  // the other way 1296.01 + 5000: the first is less, so the knocked one keeps a's id.
  EXPECT_EQ(r.objects[1].id, "a");
  EXPECT_EQ(r.objects[2].id, "c");
  const Scene fewer = reimaged(s, {{"", {20.5, 0}, "default"}}, false);
  ASSERT_EQ(fewer.objects.size(), 1u);
  EXPECT_EQ(fewer.objects[0].id, "c");
  const Scene named = reimaged(s, {{"b", {11, 0}, "default"}, {"zz", {5, 5}, "default"}}, true);
  ASSERT_EQ(named.objects.size(), 2u);
  EXPECT_EQ(named.objects[0].id, "b");
  EXPECT_EQ(named.objects[1].id, "zz");
  const Scene clash = reimaged(s,
                               {{"", {0, 0}, "default"},
                                {"", {0, 1}, "default"},
                                {"", {10, 0}, "default"},
                                {"", {20, 0}, "default"}},
                               false);
  std::set<std::string> ids;
  for (const Object& o : clash.objects) ids.insert(o.id);
  EXPECT_EQ(ids, (std::set<std::string>{"a", "b", "c", "new1"}));
}

namespace {

// The least distance, in doubles, from the path to any obstacle beyond that obstacle's clearance.
double least_room(const Scene& s, const Polyline& path) {
  auto to_segment = [](const Point& p, const Point& a, const Point& b) {
    const double dx = b.x - a.x, dy = b.y - a.y, l2 = dx * dx + dy * dy;
    const double t = l2 > 0 ? std::clamp(((p.x - a.x) * dx + (p.y - a.y) * dy) / l2, 0.0, 1.0) : 0;
    return std::hypot(p.x - a.x - t * dx, p.y - a.y - t * dy);
  };
  double least = INFINITY;
  for (const Obstacle& o : s.obstacles) {
    const size_t n = o.polygon.size();
    for (size_t k = 0; k + 1 < path.size(); ++k)
      for (size_t e = 0; e < (n > 2 ? n : 1); ++e) {
        const Point &a = path[k], &b = path[k + 1], &p = o.polygon[e], &q = o.polygon[(e + 1) % n];
        least = std::min(least, std::min({to_segment(a, p, q), to_segment(b, p, q),
                                          to_segment(p, a, b), to_segment(q, a, b)}) -
                                    o.clearance);
      }
  }
  return least;
}

}  // namespace

// The margin option: plans stay valid; detours with room keep a quarter of the margin beyond
// the clearance at their corners (the full margin along edges) and have fewer corners; a detour
// through a gap too narrow for the margin still takes it, at the clearance, rather than the long
// way round that the margin's C-space alone would find.
TEST(Planner, MarginKeepsDetoursOffTheClearanceWithFewerCorners) {
  int with_room = 0, corners_plain = 0, corners_margin = 0;
  for (std::uint64_t seed = 1; seed <= 3; ++seed) {
    const Scene s = generated("corridor", 30, -1, seed);
    PlannerOptions o;
    const Plan plain = plan_scene(s, o);
    o.margin = 1;
    const Plan wide = plan_scene(s, o);
    expect_valid(s, wide, "corridor margin 1");
    ASSERT_EQ(wide.status, plain.status);
    for (const Step& st : plain.steps)
      corners_plain += st.kind == StepKind::Detour ? int(st.path.size()) - 2 : 0;
    for (const Step& st : wide.steps) {
      if (st.kind != StepKind::Detour) continue;
      corners_margin += int(st.path.size()) - 2;
      with_room += least_room(s, st.path) >= 0.25 - 1e-9;
    }
  }
  EXPECT_GT(with_room, 3);
  EXPECT_LT(corners_margin, corners_plain);
  // A wall with one gap 2 x 1.5 wide: room for the clearance 1, not for a margin of 1 more.
  Scene gap;
  gap.object_radius = 0.1;
  gap.objects = {{"o", {0, -6}, "default"}};
  gap.destinations = {{"d", {0, 5}, "default"}};
  gap.obstacles = {{"left", 1, {{-20, -0.5}, {-1.5, -0.5}, {-1.5, 0.5}, {-20, 0.5}}},
                   {"right", 1, {{1.5, -0.5}, {20, -0.5}, {20, 0.5}, {1.5, 0.5}}},
                   {"post", 1, {{-0.2, -3}, {0.2, -3}, {0.2, -2.6}, {-0.2, -2.6}}}};
  PlannerOptions o;
  o.margin = 1;
  const Plan p = plan_scene(gap, o);
  ASSERT_EQ(p.status, PlanStatus::Ok);
  expect_valid(gap, p, "a gap narrower than the margin allows");
  ASSERT_EQ(p.steps.at(0).kind, StepKind::Detour);
  for (const Point& q : p.steps[0].path)  // through the gap, not 20 units round the wall
    EXPECT_LT(std::fabs(q.x), 2) << q.x << ", " << q.y;
}

namespace {
// The plan's pushes as kept pushes of `s` (scene indices), each object's first step only.
std::vector<KeptPush> as_kept(const Scene& s, const Plan& p) {
  std::map<std::string, int> object, destination;
  for (size_t i = 0; i < s.objects.size(); ++i) object[s.objects[i].id] = static_cast<int>(i);
  for (size_t d = 0; d < s.destinations.size(); ++d)
    destination[s.destinations[d].id] = static_cast<int>(d);
  std::vector<KeptPush> kept;
  std::set<std::string> seen;
  for (const Step& st : p.steps)
    if (st.destination && seen.insert(st.object).second)
      kept.push_back({object.at(st.object), destination.at(*st.destination), st.path});
  return kept;
}

bool same_steps(const Plan& a, const Plan& b) {
  if (a.steps.size() != b.steps.size()) return false;
  for (size_t k = 0; k < a.steps.size(); ++k)
    if (a.steps[k].object != b.steps[k].object ||
        a.steps[k].destination != b.steps[k].destination || a.steps[k].path != b.steps[k].path)
      return false;
  return true;
}
}  // namespace

// Re-planning keeps an earlier plan's pushes where they are still valid, even where a fresh
// assignment would choose otherwise: two objects' destinations swapped stay swapped, and the rest
// of the plan is planned as usual; every plan verifies.
TEST(Planner, KeptPushesStayAsTheyAreAndTheRestIsPlanned) {
  const Scene s = generated("uniform", 40, 4, 3);
  const Plan fresh = plan_scene(s);
  ASSERT_EQ(fresh.status, PlanStatus::Ok);
  std::vector<KeptPush> kept = as_kept(s, fresh);
  ASSERT_GE(kept.size(), 10u);
  // Two straight pushes with their destinations exchanged, where both new straight pushes are safe.
  const geometry::CSpace cs(obstacle_shapes(s), cspace_options(s, s.options));
  bool swapped = false;
  for (size_t a = 0; a < kept.size() && !swapped; ++a)
    for (size_t b = a + 1; b < kept.size() && !swapped; ++b) {
      const Point oa = s.objects[kept[a].object].at, ob = s.objects[kept[b].object].at;
      const Point da = s.destinations[kept[a].destination].at,
                  db = s.destinations[kept[b].destination].at;
      if (kept[a].path.size() != 2 || kept[b].path.size() != 2 || !cs.segment_is_safe(oa, db) ||
          !cs.segment_is_safe(ob, da))
        continue;
      std::swap(kept[a].destination, kept[b].destination);
      kept[a].path = {oa, db}, kept[b].path = {ob, da};
      swapped = true;
    }
  ASSERT_TRUE(swapped);
  // Keep every other push: the rest are assigned afresh.
  std::vector<KeptPush> half;
  for (size_t k = 0; k < kept.size(); ++k)
    if (k % 2 == 0 || kept[k].path.size() == 2) half.push_back(kept[k]);
  const Plan again = plan_scene_keeping(s, s.options, half);
  expect_valid(s, again, "kept");
  ASSERT_EQ(again.status, PlanStatus::Ok);
  std::map<std::string, const Step*> step_of;
  for (const Step& st : again.steps) step_of[st.object] = &st;
  for (const KeptPush& k : half) {
    const Step* st = step_of.at(s.objects[k.object].id);
    EXPECT_EQ(*st->destination, s.destinations[k.destination].id) << st->object;
    EXPECT_EQ(st->path, k.path) << st->object;
  }
  EXPECT_TRUE(same_steps(plan_scene_keeping(s, s.options, {}), fresh));
}

// Kept pushes that are not valid are ignored, so the plan is the fresh one: a path through an
// obstacle, one that does not start at its object, indices out of range, a one-point path. Of
// two kept pushes to one destination the first counts.
TEST(Planner, InvalidKeptPushesAreIgnored) {
  const Scene s = load("reference/uniform-200x150-20obs.json");
  const Plan fresh = plan_scene(s);
  const geometry::CSpace cs(obstacle_shapes(s), cspace_options(s, s.options));
  std::vector<KeptPush> invalid;
  for (size_t i = 0; i < s.objects.size() && invalid.empty(); ++i)
    for (size_t d = 0; d < s.destinations.size() && invalid.empty(); ++d)
      if (!cs.segment_is_safe(s.objects[i].at, s.destinations[d].at))
        invalid.push_back(
            {static_cast<int>(i), static_cast<int>(d), {s.objects[i].at, s.destinations[d].at}});
  ASSERT_EQ(invalid.size(), 1u);
  const Point off{s.objects[0].at.x + 1e-3, s.objects[0].at.y};
  invalid.push_back({0, 0, {off, s.destinations[0].at}});
  invalid.push_back({-1, 0, {s.objects[0].at, s.destinations[0].at}});
  invalid.push_back({0, static_cast<int>(s.destinations.size()), {s.objects[0].at}});
  const Plan again = plan_scene_keeping(s, s.options, invalid);
  EXPECT_TRUE(same_steps(again, fresh));

  std::vector<KeptPush> twice = as_kept(s, fresh);
  ASSERT_GE(twice.size(), 2u);
  const KeptPush first = twice[0];
  KeptPush second = twice[1];
  second.destination = first.destination;
  second.path = {s.objects[second.object].at, s.destinations[first.destination].at};
  const Plan both = plan_scene_keeping(s, s.options, {first, second});
  expect_valid(s, both, "a destination kept twice");
  bool first_kept = false;
  for (const Step& st : both.steps)
    first_kept |= st.object == s.objects[first.object].id && st.path == first.path;
  EXPECT_TRUE(first_kept);
}

namespace {

// Brute force over every assignment of destinations to objects and every order of their
// straight pushes: is there a plan that fills every destination, each push disturbing no object
// where it then rests (the contract's rule 3)? Objects already on their assigned destination
// stay. No obstacles (the array layout has none).
bool straight_plan_exists(const Scene& s) {
  const size_t n = s.objects.size(), m = s.destinations.size();
  std::vector<int> pick(m, -1);
  std::vector<char> used(n, 0);
  const double limit = interference_distance(s, "", "");
  auto orders_work = [&]() {
    std::vector<std::pair<int, int>> pushes;  // (object, destination)
    std::vector<Point> at;
    for (const Object& o : s.objects) at.push_back(o.at);
    for (size_t d = 0; d < m; ++d)
      if (!(at[pick[d]] == s.destinations[d].at)) pushes.push_back({pick[d], int(d)});
    std::set<std::pair<double, double>> ends;  // every destination ends with exactly one object
    for (size_t i = 0; i < n; ++i)
      if (!used[i]) ends.insert({at[i].x, at[i].y});
    for (size_t d = 0; d < m; ++d)
      if (!ends.insert({s.destinations[d].at.x, s.destinations[d].at.y}).second) return false;
    std::sort(pushes.begin(), pushes.end());
    do {
      std::vector<Point> now = at;
      bool ok = true;
      for (auto [o, d] : pushes) {
        const Polyline path{now[o], s.destinations[d].at};
        for (size_t u = 0; u < n && ok; ++u)
          ok = int(u) == o || !geometry::disturbs(now[u], path, limit);
        if (!ok) break;
        now[o] = path.back();
      }
      if (ok) return true;
    } while (std::next_permutation(pushes.begin(), pushes.end()));
    return false;
  };
  std::function<bool(size_t)> assign = [&](size_t d) {
    if (d == m) return orders_work();
    for (size_t i = 0; i < n; ++i) {
      if (used[i] || s.objects[i].type != s.destinations[d].type) continue;
      used[i] = 1, pick[d] = int(i);
      const bool found = assign(d + 1);
      used[i] = 0;
      if (found) return true;
    }
    return false;
  };
  return assign(0);
}

}  // namespace

// The issue's oracle on small arrays (at most 6 atoms): whenever brute force over assignments
// and orders of straight pushes finds a valid plan, nanoplan (default options, and the general
// pipeline without the trap-grid stage) plans ok, and every plan verifies.
TEST(Planner, SmallArraysPlanOkWheneverBruteForceFindsAPlan) {
  int feasible = 0, infeasible = 0;
  for (double factor : {0.5, 0.75, 1.0})
    for (std::uint64_t seed = 1; seed <= 80; ++seed) {
      GenerateOptions g = default_generate_options();
      g.layout = "array", g.grid = 4, g.load = 0.35, g.block = 2, g.seed = seed;
      g.interference = factor * 4 * g.radius;
      const Scene s = generate_scene(g);
      if (s.objects.size() > 6 || s.objects.size() < s.destinations.size()) continue;
      const bool exists = straight_plan_exists(s);
      feasible += exists, infeasible += !exists;
      for (bool lattice : {true, false}) {  // the trap-grid stage, and the general pipeline
        PlannerOptions o = s.options;
        o.lattice = lattice;
        const Plan p = plan_scene(s, o);
        const std::string what = "factor " + std::to_string(factor) + " seed " +
                                 std::to_string(seed) + (lattice ? "" : " without the lattice");
        expect_valid(s, p, what);
        if (exists) {
          EXPECT_EQ(p.status, PlanStatus::Ok) << what << ": " << p.message;
        }
      }
    }
  EXPECT_GT(feasible, 60);
  RecordProperty("brute_force_infeasible", infeasible);
}

namespace {

// The scene turned by a quarter (x, y) -> (-y, x), or mirrored (x, y) -> (-x, y): exact on
// these coordinates (integers times a power of two).
Scene turned(Scene s, bool mirror) {
  auto map = [&](Point& p) { p = mirror ? Point{-p.x, p.y} : Point{-p.y, p.x}; };
  for (Object& o : s.objects) map(o.at);
  for (Destination& d : s.destinations) map(d.at);
  return s;
}

// Pushes per object, and how many of them start on a destination (of the one type).
std::pair<std::map<std::string, int>, long> pushes_per_object(const Scene& s, const Plan& p) {
  std::set<std::pair<double, double>> sites;
  for (const Destination& d : s.destinations) sites.insert({d.at.x, d.at.y});
  std::map<std::string, Point> start;
  for (const Object& o : s.objects) start[o.id] = o.at;
  std::map<std::string, int> per;
  long placed = 0;
  for (const Step& st : p.steps) {
    const Point a = start.at(st.object);
    placed += sites.count({a.x, a.y}) > 0;
    ++per[st.object];
  }
  return {per, placed};
}

}  // namespace

// Issue 13's family with the defaults: the trap-grid stage plans every array. At half the
// spacing each empty site takes one free atom along the ways between the rows (one push per
// hole, none of a placed atom); up to the spacing, columns then rows are compacted (an atom is
// pushed at most three times: into a row, once more in its column, along the row). Every plan
// ok and verified, turned by a quarter and mirrored too, where the general pipeline's plans
// are ok as well (the differential check: both fill every site).
TEST(Planner, TrapArraysPlanOkByMovesAlongTheGrid) {
  int cases = 0;
  for (std::uint64_t seed = 1; seed <= 2; ++seed)
    for (int grid : {10, 20, 30})
      for (double load : {0.5, 0.7})
        for (double spacings : {0.5, 0.75, 1.0}) {
          GenerateOptions g = default_generate_options();
          g.layout = "array", g.grid = grid, g.load = load, g.seed = seed;
          g.interference = spacings * 4 * g.radius;
          const Scene base = generate_scene(g);
          for (int variant = 0; variant < 3; ++variant) {
            const Scene s = variant == 0 ? base : turned(base, variant == 2);
            const std::string what = "grid " + std::to_string(grid) + " seed " +
                                     std::to_string(seed) + " load " + std::to_string(load) +
                                     " interference " + std::to_string(spacings) + " variant " +
                                     std::to_string(variant);
            const Plan p = plan_scene(s);
            ASSERT_EQ(p.status, PlanStatus::Ok) << what << ": " << p.message;
            expect_valid(s, p, what);
            EXPECT_GT(p.stats.lattice_pushes, 0) << what;
            for (const Step& st : p.steps) EXPECT_GT(path_length(st.path), 0) << what;
            const auto [per, placed] = pushes_per_object(s, p);
            EXPECT_EQ(p.stats.moved_in_place, placed) << what;
            size_t holes = s.destinations.size();
            for (const Object& o : s.objects)
              for (const Destination& d : s.destinations) holes -= o.at == d.at;
            if (spacings == 0.5) {
              EXPECT_EQ(placed, 0) << what;
              EXPECT_EQ(p.steps.size(), holes) << what;
            }
            for (const auto& [id, n] : per) EXPECT_LE(n, spacings == 0.5 ? 1 : 3) << what << id;
            ++cases;
          }
          if (grid <= 20) {  // the general pipeline on the same scene, as the differential
            PlannerOptions general = base.options;
            general.lattice = false;
            const Plan q = plan_scene(base, general);
            EXPECT_EQ(q.status, PlanStatus::Ok);
            EXPECT_EQ(q.stats.lattice_pushes, 0);
          }
        }
  EXPECT_EQ(cases, 108);
}

// A block whose every site already holds an atom has no steps, at either strategy.
TEST(Planner, AFullTrapBlockHasNoSteps) {
  for (double factor : {0.5, 1.0}) {
    GenerateOptions g = default_generate_options();
    g.layout = "array", g.grid = 12, g.load = 1.0, g.seed = 5;
    g.interference = factor * 4 * g.radius;
    const Scene s = generate_scene(g);
    const Plan p = plan_scene(s);
    EXPECT_EQ(p.status, PlanStatus::Ok);
    EXPECT_TRUE(p.steps.empty()) << factor;
    expect_valid(s, p, "full block");
  }
}

// The stage plans only exact grids: one atom a hair off its trap, a destination off the block,
// obstacles, or an interference distance above the spacing, and the plan is the general
// pipeline's, byte for byte (the same steps as with the stage off).
TEST(Planner, TheTrapGridStageStepsAsideForAnythingButAnExactGrid) {
  GenerateOptions g = default_generate_options();
  g.layout = "array", g.grid = 12, g.load = 0.6, g.seed = 3, g.interference = 6;
  const Scene base = generate_scene(g);
  ASSERT_GT(plan_scene(base).stats.lattice_pushes, 0);
  std::vector<std::pair<std::string, Scene>> cases;
  Scene off = base;
  off.objects.front().at.x = std::nextafter(off.objects.front().at.x, 1e9);
  cases.push_back({"an atom off its trap", off});
  Scene gap = base;
  gap.destinations.pop_back();  // the block no longer full
  cases.push_back({"a block with a site missing", gap});
  Scene wide = base;
  wide.interference = 8 * (1 + 1e-15);
  cases.push_back({"interference above the spacing", wide});
  Scene walled = base;
  walled.obstacles.push_back({"wall", 1.0, {{-100, -100}, {-90, -100}, {-90, -90}}});
  cases.push_back({"an obstacle", walled});
  for (const auto& [what, s] : cases) {
    const Plan p = plan_scene(s);
    expect_valid(s, p, what);
    EXPECT_EQ(p.stats.lattice_pushes, 0) << what;
    PlannerOptions general = s.options;
    general.lattice = false;
    const Plan q = plan_scene(s, general);
    EXPECT_EQ(p.steps.size(), q.steps.size()) << what;
    for (size_t k = 0; k < std::min(p.steps.size(), q.steps.size()); ++k)
      EXPECT_TRUE(p.steps[k].path == q.steps[k].path && p.steps[k].object == q.steps[k].object)
          << what << " step " << k;
  }
}

namespace {

// A trap grid of its own: `g` x `g` sites of spacing `s` from (x0, y0), each loaded with
// probability `load`, the block `w` x `h` from site (i0, j0) as destinations.
Scene odd_grid(std::mt19937_64& rng, double s, double x0, double y0, int g, double load) {
  std::uniform_int_distribution<int> side(1, g), any(0, g - 1);
  std::uniform_real_distribution<double> unit(0, 1);
  const int w = side(rng), h = side(rng);
  const int i0 = std::uniform_int_distribution<int>(0, g - w)(rng);
  const int j0 = std::uniform_int_distribution<int>(0, g - h)(rng);
  Scene sc;
  sc.object_radius = s / 4;
  for (int j = 0; j < g; ++j)
    for (int i = 0; i < g; ++i) {
      const Point at{x0 + i * s, y0 + j * s};
      if (unit(rng) < load) sc.objects.push_back({"a" + std::to_string(sc.objects.size()), at});
      if (i >= i0 && i < i0 + w && j >= j0 && j < j0 + h)
        sc.destinations.push_back({"s" + std::to_string(sc.destinations.size()), at});
    }
  if (unit(rng) < 0.3) sc.robot_start = Point{x0 + any(rng) * s, y0 - s};
  return sc;
}

}  // namespace

// The trap-grid stage on grids of every kind the reader accepts: spacings that are not binary
// fractions (1/3, 0.1), tiny and huge ones, far offsets, blocks of one row or one site, too few
// atoms, interference distances at and a hair beyond s/2 and s, a workspace that ends at the
// outer sites (the ways around the rim leave it). Every plan verifies; most scenes are planned
// by the stage (so this tests it), and where it steps aside the plan is the general pipeline's.
TEST(Planner, TheTrapGridStageOnOddGridsAlwaysGivesValidPlans) {
  std::mt19937_64 rng(20261220);
  const double spacings[] = {1, 8, 0.5, 0.1, 1.0 / 3, 3, 1e-7, 1e7};
  const double offsets[] = {0, -12.5, 1e6 + 0.25, 1e12};
  const double factors[] = {0, 0.25, 0.5, 0.5 + 1e-12, 0.6, 0.999, 1.0, 1.0 + 1e-12};
  int by_grid = 0, trials = 0;
  for (int trial = 0; trial < 240; ++trial) {
    const double sp = spacings[trial % 8], x0 = offsets[(trial / 8) % 4];
    const int g = 3 + trial % 7;
    Scene sc = odd_grid(rng, sp, x0, -x0 / 2, g, 0.35 + 0.1 * (trial % 6));
    if (sc.destinations.empty()) continue;
    sc.interference = factors[(trial / 32) % 8] * sp;
    if (trial % 5 == 4)
      sc.workspace = Workspace{{x0, -x0 / 2}, {x0 + (g - 1) * sp, -x0 / 2 + (g - 1) * sp}};
    const Plan p = plan_scene(sc);
    const std::string what = "trial " + std::to_string(trial);
    expect_valid(sc, p, what);
    by_grid += p.stats.lattice_pushes > 0;
    ++trials;
  }
  EXPECT_GT(by_grid, trials / 3);
}

// Translating a trap grid by whole spacings (exact on a binary-fraction grid) translates its
// plan: the same objects to the same sites in the same order, every path moved by the offset.
TEST(Planner, TheTrapGridStagesPlanMovesWithTheGrid) {
  std::mt19937_64 rng(7);
  for (double factor : {0.5, 1.0})
    for (int trial = 0; trial < 6; ++trial) {
      const double sp = trial % 2 ? 0.5 : 8;
      Scene a = odd_grid(rng, sp, 0, 0, 8, 0.6);
      a.interference = factor * sp;
      Scene b = a;
      const Point shift{64 * sp, -32 * sp};
      for (Object& o : b.objects) o.at = {o.at.x + shift.x, o.at.y + shift.y};
      for (Destination& d : b.destinations) d.at = {d.at.x + shift.x, d.at.y + shift.y};
      if (b.robot_start)
        b.robot_start = Point{b.robot_start->x + shift.x, b.robot_start->y + shift.y};
      const Plan pa = plan_scene(a), pb = plan_scene(b);
      const std::string what =
          "factor " + std::to_string(factor) + " trial " + std::to_string(trial);
      expect_valid(a, pa, what), expect_valid(b, pb, what + " moved");
      ASSERT_EQ(pa.steps.size(), pb.steps.size()) << what;
      EXPECT_EQ(pa.stats.lattice_pushes, pb.stats.lattice_pushes) << what;
      for (size_t k = 0; k < pa.steps.size(); ++k) {
        EXPECT_EQ(pa.steps[k].object, pb.steps[k].object) << what;
        EXPECT_EQ(pa.steps[k].destination, pb.steps[k].destination) << what;
        ASSERT_EQ(pa.steps[k].path.size(), pb.steps[k].path.size()) << what;
        for (size_t q = 0; q < pa.steps[k].path.size(); ++q)
          EXPECT_TRUE(pb.steps[k].path[q] ==
                      (Point{pa.steps[k].path[q].x + shift.x, pa.steps[k].path[q].y + shift.y}))
              << what << " step " << k;
      }
    }
}

namespace {

// Five gold particles left of a wall, their five sites right of it, one silver particle (no site
// of its type) in the wall's only gap, which it blocks: its interference disc fills the gap.
// With `closed`, the wall reaches past a workspace, so the gap is the only way across.
Scene blocked_gap(bool closed) {
  Scene s;
  s.object_radius = 2, s.interference = 6;
  s.types = {{"au", 2}, {"ag", 2}};
  for (int k = 0; k < 5; ++k) {
    const double y = 10.0 * (k % 2 ? (k + 1) / 2 : -(k / 2));
    s.objects.push_back({"a" + std::to_string(k), {0, y}, "au"});
    s.destinations.push_back({"d" + std::to_string(k), {100, y}, "au"});
  }
  s.objects.push_back({"x", {50, 0}, "ag"});
  const double reach = closed ? 60 : 100;
  s.obstacles.push_back({"top", 1, {{48, 6}, {52, 6}, {52, reach}, {48, reach}}});
  s.obstacles.push_back({"bottom", 1, {{48, -reach}, {52, -reach}, {52, -6}, {48, -6}}});
  if (closed) s.workspace = Workspace{{-10, -50}, {110, 50}};
  return s;
}

// The progress line "clearing: kept, cost A against B" (or "not kept"), as (kept, A, B).
std::optional<std::tuple<bool, double, double>> clearing_line(const Scene& s) {
  std::optional<std::tuple<bool, double, double>> found;
  plan_scene(s, s.options, [&](const std::string& line) {
    const std::string head = "clearing: ";
    if (line.rfind(head, 0) != 0 || line.find(" against ") == std::string::npos) return;
    const bool kept = line.compare(head.size(), 5, "kept,") == 0;
    const size_t a = line.find("cost ") + 5, b = line.find(" against ") + 9;
    found = std::make_tuple(kept, std::stod(line.substr(a)), std::stod(line.substr(b)));
  });
  return found;
}

}  // namespace

// A cycle resolution that cannot finish stops early (cycles.cpp, hopeless): a lattice of 2,000
// destinations among 3,000 objects, whose length plan leaves nearly every push on a cycle and
// takes them off far slower than an even pace through its budget would: it stops from a
// sixteenth of the budget on, before the quarter. The progress says so, the squared fallback
// plans the scene, and without a fallback the plan keeps what it ordered and names the cycles.
// Release only: the sanitizer build takes a minute over the two plans.
TEST(Planner, HopelessCycleResolutionStopsEarlyAndTheFallbackPlans) {
#if defined(__SANITIZE_ADDRESS__)
  GTEST_SKIP() << "two lattice plans of 2,000 destinations";
#endif
  GenerateOptions g = default_generate_options();
  g.layout = "lattice", g.objects = 3000, g.destinations = 2000;
  const Scene s = generate_scene(g);
  ASSERT_EQ(s.options.cost, CostKind::Length);
  for (const FallbackKind fallback : {FallbackKind::Chains, FallbackKind::None}) {
    PlannerOptions o = s.options;
    o.fallback = fallback;
    int stopped = 0;
    const Plan p = plan_scene(s, o, [&](const std::string& line) {
      const std::string head = "sequencing: cycle resolution stopped, ";
      if (line.rfind(head, 0) != 0) return;
      ++stopped;
      const int left = std::stoi(line.substr(head.size()));
      const int first = std::stoi(line.substr(line.find(" of ") + 4));
      EXPECT_GT(8 * left, 7 * first) << line;  // not an eighth taken off
      const std::string after = line.substr(line.find(" after ") + 7);
      const int spent = std::stoi(after);
      const int budget = std::stoi(after.substr(after.find(" of its ") + 8));
      EXPECT_GE(16 * spent, budget) << line;  // not before a sixteenth
      EXPECT_LT(4 * spent, budget) << line;   // before the quarter: the pace told
    });
    const std::string what = to_string(fallback);
    EXPECT_EQ(stopped, 1) << what;  // the length plan's; the squared one resolves its few
    expect_valid(s, p, what);
    if (fallback == FallbackKind::None) {
      EXPECT_EQ(p.status, PlanStatus::Infeasible);
      EXPECT_GT(p.unreachable.size(), 1000u);
      for (const auto& [d, why] : p.reasons) EXPECT_EQ(why, Reason::Cycle) << d;
    } else {
      EXPECT_EQ(p.status, PlanStatus::Ok) << p.message;
      EXPECT_TRUE(p.stats.fallback_kept);
    }
  }
}

// Issue 13's clearing moves: an object that keeps pushes off their way (here one of another
// type, in the wall's only gap) is pushed aside first when that shortens push + travel by at
// least 10 % (the detours around the wall: 1,444 against 998), or makes the plan feasible (the
// wall closed by the workspace: infeasible otherwise, as the squared fallback, which does not
// clear, shows). The clearing step is the plan's first, a buffer step of the blocker; every
// push after it is straight through the gap.
TEST(Planner, ClearingMovesPushAsideAnObjectThatBlocksTheOnlyGap) {
  for (bool closed : {false, true}) {
    const Scene s = blocked_gap(closed);
    const std::string what = closed ? "closed" : "open";
    const Plan p = plan_scene(s);
    ASSERT_EQ(p.status, PlanStatus::Ok) << what << ": " << p.message;
    expect_valid(s, p, what);
    EXPECT_EQ(p.stats.clearing_moves, 1) << what;
    ASSERT_EQ(p.steps.size(), 6u) << what;
    EXPECT_EQ(p.steps[0].object, "x");
    EXPECT_EQ(p.steps[0].kind, StepKind::Buffer);
    for (size_t k = 1; k < p.steps.size(); ++k) EXPECT_EQ(p.steps[k].path.size(), 2u) << what;
    const auto line = clearing_line(s);
    ASSERT_TRUE(line.has_value()) << what;
    EXPECT_TRUE(std::get<0>(*line)) << what;
    EXPECT_NEAR(std::get<1>(*line), p.cost.total, 1e-5) << what;  // printed to 6 decimals
    if (!closed) {
      EXPECT_LE(std::get<1>(*line), 0.9 * std::get<2>(*line)) << what;
    }
    PlannerOptions squared = s.options;
    squared.fallback = FallbackKind::Squared;
    const Plan q = plan_scene(s, squared);
    expect_valid(s, q, what + " squared");
    EXPECT_EQ(q.stats.clearing_moves, 0);
    if (closed) {
      EXPECT_EQ(q.status, PlanStatus::Infeasible);
    }
  }
}

// Gaps of random widths with random blockers beside or in them (surplus gold or silver), walls
// open or closed by the workspace, interference from 3 to 8: every plan verifies, clearing
// steps first where they were kept, and a kept clearing plan that is ok costs at most 0.9 times
// the other (when the other was ok too).
TEST(Planner, ClearingMovesAroundRandomGapsAlwaysGiveValidPlans) {
  std::mt19937_64 rng(13);
  std::uniform_real_distribution<double> u(0, 1);
  int kept = 0;
  for (int trial = 0; trial < 40; ++trial) {
    Scene s = blocked_gap(trial % 2 == 1);
    s.interference = 3 + 5 * u(rng);
    const double half = 4 + 6 * u(rng);
    s.obstacles[0].polygon[0].y = s.obstacles[0].polygon[1].y = half;
    s.obstacles[1].polygon[2].y = s.obstacles[1].polygon[3].y = -half;
    s.objects.back().at = {46 + 8 * u(rng), -8 + 16 * u(rng)};
    if (trial % 3 == 0) s.objects.back().type = "au";  // a surplus gold particle instead
    if (trial % 4 == 0) s.objects.push_back({"y", {60 + 10 * u(rng), -5 + 10 * u(rng)}, "ag"});
    const std::string what = "trial " + std::to_string(trial);
    const Plan p = plan_scene(s);
    expect_valid(s, p, what);
    if (const auto line = clearing_line(s); line && std::get<0>(*line)) {
      ++kept;
      if (p.status == PlanStatus::Ok && std::get<2>(*line) > 0) {
        EXPECT_LE(std::get<1>(*line), 0.9 * std::get<2>(*line) + 1e-5) << what;
      }
    }
  }
  EXPECT_GT(kept, 0);  // most blockers here leave room for a detour that costs less
}

// Clearing that would save less than 10 % is not kept: one long push passing a silver particle
// that a short detour avoids; pushing the particle aside and travelling back costs more.
TEST(Planner, ClearingMovesThatSaveLittleAreNotKept) {
  Scene s;
  s.object_radius = 2, s.interference = 6;
  s.types = {{"au", 2}, {"ag", 2}};
  s.objects = {{"a", {0, 0}, "au"}, {"x", {100, 1}, "ag"}};
  s.destinations = {{"d", {200, 0}, "au"}};
  const Plan p = plan_scene(s);
  ASSERT_EQ(p.status, PlanStatus::Ok) << p.message;
  expect_valid(s, p, "a long push past a particle");
  EXPECT_EQ(p.stats.clearing_moves, 0);
  ASSERT_EQ(p.steps.size(), 1u);
  EXPECT_GT(p.steps[0].path.size(), 2u);  // the detour around x
  const auto line = clearing_line(s);
  ASSERT_TRUE(line.has_value());
  EXPECT_FALSE(std::get<0>(*line));
  EXPECT_GT(std::get<1>(*line), 0.9 * std::get<2>(*line));
}

// `generate --layout discs --density 0.4`, seeds 1 to 10: at least 9 plan ok (the issue's
// target; 3 of 10 before the chains fallback), every plan verified.
TEST(Planner, DenseDiscPackingsPlanOkByChainsAndClearingMoves) {
  int ok = 0;
  long clearing = 0;
  for (std::uint64_t seed = 1; seed <= 10; ++seed) {
    GenerateOptions g = default_generate_options();
    g.layout = "discs", g.density = 0.4, g.seed = seed;
    const Scene s = generate_scene(g);
    const Plan p = plan_scene(s);
    expect_valid(s, p, "discs 0.4 seed " + std::to_string(seed));
    ok += p.status == PlanStatus::Ok;
    clearing += p.stats.clearing_moves;
    long buffer_steps = 0;
    for (const Step& st : p.steps) {
      EXPECT_GE(st.path.size(), 2u);
      buffer_steps += !st.destination.has_value();
    }
    EXPECT_GE(buffer_steps, p.stats.clearing_moves);  // each is a buffer step of the plan
  }
  EXPECT_GE(ok, 9);
  EXPECT_GT(clearing, 0);  // the clearing moves are what some of them need
}

// Where every object ends, as the set of occupied positions.
std::set<std::pair<double, double>> held_positions(const Scene& s, const Plan& p) {
  std::map<std::string, Point> at;
  for (const Object& o : s.objects) at[o.id] = o.at;
  for (const Step& st : p.steps) at[st.object] = st.path.back();
  std::set<std::pair<double, double>> held;
  for (const auto& [id, q] : at) held.insert({q.x, q.y});
  return held;
}

// Destination priorities with too few objects: `generate --layout array` gives the block's sites
// levels that fall from the centre, and the plan fills the highest levels first: no empty site
// lies on a higher level than a filled one, so the holes go to the rim. Without the levels the
// same scenes leave holes inside (the test checks that it is the levels that do it).
TEST(Planner, PrioritiesFillTheHighestLevelsFirstWhenObjectsAreTooFew) {
  int inner_holes_without = 0;
  for (std::uint64_t seed = 1; seed <= 6; ++seed) {
    GenerateOptions g = default_generate_options();
    g.layout = "array", g.grid = 12, g.load = 0.5, g.block = 11, g.seed = seed;
    const Scene s = generate_scene(g);
    ASSERT_LT(s.objects.size(), s.destinations.size());
    const std::string what = "seed " + std::to_string(seed);
    const Plan p = plan_scene(s);
    expect_valid(s, p, what);
    const auto held = held_positions(s, p);
    long lowest_filled = std::numeric_limits<long>::max();
    long highest_empty = std::numeric_limits<long>::min();
    for (const Destination& d : s.destinations) {
      if (held.count({d.at.x, d.at.y}))
        lowest_filled = std::min(lowest_filled, d.priority);
      else
        highest_empty = std::max(highest_empty, d.priority);
    }
    EXPECT_LE(highest_empty, lowest_filled) << what;
    EXPECT_GE(p.reasons.size(), s.destinations.size() - s.objects.size()) << what;
    Scene flat = s;
    for (Destination& d : flat.destinations) d.priority = 0;
    const Plan q = plan_scene(flat);
    expect_valid(flat, q, what + " without levels");
    const auto flat_held = held_positions(flat, q);
    for (const Destination& d : s.destinations)
      inner_holes_without += d.priority > highest_empty && !flat_held.count({d.at.x, d.at.y});
  }
  EXPECT_GT(inner_holes_without, 0);
}
