// The closed loop as an AFM user runs it: `moves` (tip trajectory and execution time), `apply`
// (the scene after K steps) and `replan` (from re-imaged positions, keeping what is in place);
// every plan they produce or read is checked with `verify`.
#include "run_command.hpp"

#include <gtest/gtest.h>

#include <nanoplan/io/json.hpp>

#include <sys/wait.h>
#include <nlohmann/json.hpp>

#include <cmath>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <map>
#include <set>
#include <sstream>

namespace fs = std::filesystem;
using nanoplan::Point;
using nlohmann::json;

namespace {

using nanoplan::testing::Outcome;
using nanoplan::testing::run;
using nanoplan::testing::scratch;
using nanoplan::testing::slurp;

std::string q(const fs::path& p) {
  return "'" + p.string() + "'";
}

// A generated scene with the tip model of issue 16 (200 nm/s push, 2 um/s travel, 2 s to land,
// 1 s to lift, a 5 nm tip), written to `name`.
fs::path timed_scene(const std::string& name, const std::string& generate_args) {
  const fs::path path = scratch() / name;
  Outcome g = run("generate " + generate_args + " -o " + q(path));
  EXPECT_EQ(g.code, 0) << g.err;
  json s = json::parse(slurp(path));
  s["robot"] = {{"start", {0, 0}}, {"push_speed", 200}, {"travel_speed", 2000}, {"tip_radius", 5},
                {"land_s", 2},     {"lift_s", 1},       {"reapproach_deg", 30}};
  std::ofstream(path) << s.dump();
  return path;
}

double dist(const json& a, const json& b) {
  return std::hypot(a[0].get<double>() - b[0].get<double>(),
                    a[1].get<double>() - b[1].get<double>());
}

}  // namespace

TEST(Loop, MovesAreAContinuousTrajectoryWithThePlansExecutionTime) {
  const fs::path scene = timed_scene("moves.json", "--layout cups --objects 12 --seed 2");
  const fs::path plan = scratch() / "moves.plan.json", moves = scratch() / "moves.moves.json",
                 csv = scratch() / "moves.csv";
  ASSERT_EQ(run("plan " + q(scene) + " -o " + q(plan)).code, 0);
  Outcome r = run("moves " + q(scene) + " " + q(plan) + " -o " + q(moves) + " --csv " + q(csv));
  ASSERT_EQ(r.code, 0) << r.err;
  const json p = json::parse(slurp(plan)), m = json::parse(slurp(moves));
  const double radius = json::parse(slurp(scene))["object_radius"].get<double>();
  EXPECT_EQ(m["format"], "nanoplan-moves/1");
  EXPECT_NEAR(m["execution_s"].get<double>(), p["stats"]["execution_s"].get<double>(),
              1e-9 * p["stats"]["execution_s"].get<double>());
  double total = 0;
  long landings = 0, pushes = 0, corners = 0;
  json last = {0, 0};  // robot.start
  for (const json& mv : m["moves"]) {
    EXPECT_LE(dist(mv["from"], last), 1e-9) << mv.dump();  // the tip never jumps
    EXPECT_NEAR(mv["start_s"].get<double>(), total, 1e-9 * (1 + total));
    total += mv["seconds"].get<double>();
    last = mv["to"];
    landings += mv["kind"] == "land";
    if (mv["kind"] == "push") {
      ++pushes;
      // The tip runs parallel to one segment a -> b of the centre path, radius + tip radius
      // behind it: from a - d u to b - d u.
      const json& path = p["steps"][mv["step"].get<size_t>()]["path"];
      bool found = false;
      for (size_t i = 1; i < path.size() && !found; ++i) {
        const double len = dist(path[i - 1], path[i]), d = radius + 5;
        const double ux = (path[i][0].get<double>() - path[i - 1][0].get<double>()) / len,
                     uy = (path[i][1].get<double>() - path[i - 1][1].get<double>()) / len;
        const json a = {path[i - 1][0].get<double>() - d * ux,
                        path[i - 1][1].get<double>() - d * uy};
        const json b = {path[i][0].get<double>() - d * ux, path[i][1].get<double>() - d * uy};
        found = dist(a, mv["from"]) < 1e-9 * (1 + d) && dist(b, mv["to"]) < 1e-9 * (1 + d);
      }
      EXPECT_TRUE(found) << mv.dump();
    }
  }
  for (const json& st : p["steps"]) corners += static_cast<long>(st["path"].size()) - 2;
  EXPECT_NEAR(total, m["execution_s"].get<double>(), 1e-9 * total);
  EXPECT_EQ(landings, static_cast<long>(p["steps"].size()) + m["reapproaches"].get<long>());
  EXPECT_EQ(pushes, static_cast<long>(p["steps"].size()) + corners);
  EXPECT_GT(corners, 0) << "the cups scene should need detours";
  const std::string table = slurp(csv);
  EXPECT_EQ(table.rfind("step,object,kind,x0,y0,x1,y1,seconds,start_s\n", 0), 0u);
  EXPECT_EQ(std::count(table.begin(), table.end(), '\n'), static_cast<long>(m["moves"].size()) + 1);
}

TEST(Loop, MovesRefuseAnUntimedSceneAndAPlanOfAnotherScene) {
  const fs::path scene = scratch() / "untimed.json", plan = scratch() / "untimed.plan.json",
                 out = scratch() / "untimed.moves.json";
  ASSERT_EQ(run("generate --objects 5 --seed 1 -o " + q(scene)).code, 0);
  ASSERT_EQ(run("plan " + q(scene) + " -o " + q(plan)).code, 0);
  Outcome r = run("moves " + q(scene) + " " + q(plan) + " -o " + q(out));
  EXPECT_EQ(r.code, 1);
  EXPECT_NE(r.err.find("robot: moves needs the tip model"), std::string::npos) << r.err;
  EXPECT_EQ(std::count(r.err.begin(), r.err.end(), '\n'), 1);
  const fs::path other = timed_scene("other.json", "--objects 5 --seed 2");
  Outcome bad = run("moves " + q(other) + " " + q(plan) + " -o " + q(out));
  EXPECT_EQ(bad.code, 3);
  EXPECT_FALSE(fs::exists(out));
}

TEST(Loop, ALandingOnAnotherParticleIsWarnedOf) {
  // o is pushed right; p rests just behind it, where the tip must land.
  const fs::path scene = scratch() / "landing.json", plan = scratch() / "landing.plan.json";
  std::ofstream(scene) << R"({"object_radius": 1, "objects": [{"id": "o", "at": [0, 0]},
      {"id": "p", "at": [-2.5, 0]}], "destinations": [{"id": "d", "at": [10, 0]}],
      "robot": {"push_speed": 1, "travel_speed": 1, "tip_radius": 1}})";
  ASSERT_EQ(run("plan " + q(scene) + " -o " + q(plan)).code, 0);
  Outcome r = run("moves " + q(scene) + " " + q(plan));
  EXPECT_EQ(r.code, 0) << r.err;
  EXPECT_NE(r.err.find("warning: step 0 (object o): the tip lands on object p"), std::string::npos)
      << r.err;
  // The same far from the origin, at negative coordinates (the grid's cells there).
  std::ofstream(scene) << R"({"object_radius": 1, "objects": [{"id": "o", "at": [-1e14, -3e13]},
      {"id": "p", "at": [-100000000000002.5, -3e13]}],
      "destinations": [{"id": "d", "at": [-99999999999990, -3e13]}],
      "robot": {"push_speed": 1, "travel_speed": 1, "tip_radius": 1}})";
  ASSERT_EQ(run("plan " + q(scene) + " -o " + q(plan)).code, 0);
  Outcome far = run("moves " + q(scene) + " " + q(plan));
  EXPECT_EQ(far.code, 0) << far.err;
  EXPECT_NE(far.err.find("the tip lands on object p"), std::string::npos) << far.err;
}

TEST(Loop, ApplyMovesTheObjectsOfTheFirstKSteps) {
  const fs::path scene = scratch() / "apply.json", plan = scratch() / "apply.plan.json",
                 after = scratch() / "apply.after.json";
  ASSERT_EQ(run("generate --objects 20 --seed 4 -o " + q(scene)).code, 0);
  ASSERT_EQ(run("plan " + q(scene) + " -o " + q(plan)).code, 0);
  ASSERT_EQ(run("apply " + q(scene) + " " + q(plan) + " --steps 7 -o " + q(after)).code, 0);
  const json s = json::parse(slurp(scene)), p = json::parse(slurp(plan)),
             a = json::parse(slurp(after));
  std::map<std::string, json> expected;
  for (const json& o : s["objects"]) expected[o["id"]] = o["at"];
  for (size_t k = 0; k < 7; ++k) expected[p["steps"][k]["object"]] = p["steps"][k]["path"].back();
  ASSERT_EQ(a["objects"].size(), s["objects"].size());
  for (const json& o : a["objects"]) EXPECT_EQ(o["at"], expected.at(o["id"])) << o["id"];
  Outcome beyond = run("apply " + q(scene) + " " + q(plan) + " --steps 99 -o " + q(after));
  EXPECT_EQ(beyond.code, 1);
  EXPECT_NE(beyond.err.find("--steps: the plan has 20 steps, not 99"), std::string::npos)
      << beyond.err;
}

// Issue 16's replan test: every step done, re-imaged with noise below the tolerance, two
// particles knocked off their destinations: only those two are pushed again, with ids (JSON) or
// matched by position (a CSV without ids).
TEST(Loop, ReplanPushesAgainOnlyTheParticlesKnockedOff) {
  const fs::path scene = scratch() / "replan.json", plan = scratch() / "replan.plan.json";
  ASSERT_EQ(run("generate --objects 30 --obstacles 3 --seed 5 -o " + q(scene)).code, 0);
  ASSERT_EQ(run("plan " + q(scene) + " -o " + q(plan)).code, 0);
  const json p = json::parse(slurp(plan));
  const size_t n = p["steps"].size();
  const double tolerance = 0.5, radius = json::parse(slurp(scene))["object_radius"];
  json observed = {{"objects", json::array()}};
  std::string csv = "x,y\n";
  std::vector<std::string> knocked;
  for (size_t k = 0; k < n; ++k) {
    const json& st = p["steps"][k];
    Point at{st["path"].back()[0].get<double>(), st["path"].back()[1].get<double>()};
    const double noise = 0.3 * tolerance * ((k % 3) - 1.0);  // -0.15, 0, 0.15
    at.x += noise, at.y -= noise;
    if (k == 3 || k == 11) {
      at.x += 6 * radius;  // knocked off by a failed push nearby
      knocked.push_back(st["object"]);
    }
    observed["objects"].push_back({{"id", st["object"]}, {"at", {at.x, at.y}}});
    csv += std::to_string(at.x) + "," + std::to_string(at.y) + "\n";
  }
  const fs::path obs_json = scratch() / "observed.json", obs_csv = scratch() / "observed.csv";
  std::ofstream(obs_json) << observed.dump();
  std::ofstream(obs_csv) << csv;
  std::sort(knocked.begin(), knocked.end());
  for (const fs::path& obs : {obs_json, obs_csv}) {
    const fs::path next = scratch() / "replan.next.json", again = scratch() / "replan.again.json";
    Outcome r = run("replan " + q(scene) + " " + q(plan) + " --done " + std::to_string(n) +
                    " --observed " + q(obs) + " --tolerance " + std::to_string(tolerance) +
                    " --scene-out " + q(next) + " -o " + q(again));
    ASSERT_EQ(r.code, 0) << obs << ": " << r.err;
    const json a = json::parse(slurp(again));
    std::vector<std::string> pushed;
    for (const json& st : a["steps"]) pushed.push_back(st["object"]);
    std::sort(pushed.begin(), pushed.end());
    EXPECT_EQ(pushed, knocked) << obs;
    Outcome v = run("verify " + q(next) + " " + q(again));
    EXPECT_EQ(v.code, 0) << v.out;
  }
}

// Replanning halfway keeps the old plan's pushes for the particles re-imaging found where the
// plan left them (noise below the tolerance): each is pushed to the same destination along the
// same path from its observed position; the two knocked aside are planned afresh. The old plan
// minimised squared lengths and the replan minimises lengths, so a fresh assignment would differ.
TEST(Loop, ReplanKeepsTheOldPushesOfTheParticlesNotDisturbed) {
  const fs::path scene = scratch() / "keep.json", plan = scratch() / "keep.plan.json",
                 after = scratch() / "keep.after.json";
  ASSERT_EQ(run("generate --objects 40 --obstacles 4 --seed 9 -o " + q(scene)).code, 0);
  ASSERT_EQ(run("plan " + q(scene) + " --cost squared -o " + q(plan)).code, 0);
  const json p = json::parse(slurp(plan));
  const size_t n = p["steps"].size(), done = n / 2;
  ASSERT_EQ(run("apply " + q(scene) + " " + q(plan) + " --steps " + std::to_string(done) + " -o " +
                q(after))
                .code,
            0);
  const double tolerance = 0.5, radius = json::parse(slurp(scene))["object_radius"];
  std::map<std::string, json> old_step;
  for (size_t k = done; k < n; ++k) old_step[p["steps"][k]["object"]] = p["steps"][k];
  json observed = {{"objects", json::array()}};
  const std::set<std::string> knocked{p["steps"][done]["object"], p["steps"][done + 1]["object"]};
  int k = 0;
  const json after_scene = json::parse(slurp(after));
  for (const json& o : after_scene["objects"]) {
    Point at{o["at"][0].get<double>(), o["at"][1].get<double>()};
    const double noise = 0.3 * tolerance * ((k++ % 3) - 1.0);
    at.x += noise, at.y -= noise;
    if (knocked.count(o["id"])) at.y += 3 * radius;
    observed["objects"].push_back({{"id", o["id"]}, {"at", {at.x, at.y}}});
  }
  const fs::path obs = scratch() / "keep.observed.json", next = scratch() / "keep.next.json",
                 again = scratch() / "keep.again.json";
  std::ofstream(obs) << observed.dump();
  Outcome r = run("replan " + q(scene) + " " + q(plan) + " --done " + std::to_string(done) +
                  " --observed " + q(obs) + " --tolerance " + std::to_string(tolerance) +
                  " --scene-out " + q(next) + " -o " + q(again));
  ASSERT_LE(r.code, 2) << r.err;
  Outcome v = run("verify " + q(next) + " " + q(again));
  EXPECT_EQ(v.code, 0) << v.out;
  int kept = 0;
  const json replanned = json::parse(slurp(again));
  for (const json& st : replanned["steps"]) {
    const std::string id = st["object"];
    if (knocked.count(id) || !old_step.count(id)) continue;
    const json& was = old_step[id];
    EXPECT_EQ(st["destination"], was["destination"]) << id;
    ASSERT_EQ(st["path"].size(), was["path"].size()) << id;
    EXPECT_LE(dist(st["path"][0], was["path"][0]), tolerance) << id;
    for (size_t i = 1; i < st["path"].size(); ++i) EXPECT_EQ(st["path"][i], was["path"][i]) << id;
    ++kept;
  }
  EXPECT_EQ(kept, static_cast<int>(old_step.size() - knocked.size()));
}
