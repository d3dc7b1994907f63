// The nanoplan command as users and scripts see it: exit codes, one-line messages naming the
// field, nothing written on bad input, and the bad-input catalogue in tests/data/bad/.
#include "run_command.hpp"

#include <gtest/gtest.h>

#include <nanoplan/io/json.hpp>

#include <sys/wait.h>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <sstream>

namespace fs = std::filesystem;

namespace {

using nanoplan::testing::Outcome;
using nanoplan::testing::run;
using nanoplan::testing::scratch;
using nanoplan::testing::slurp;

std::string data(const std::string& name) {
  return std::string(NANOPLAN_TEST_DATA) + "/" + name;
}

int lines(const std::string& s) {
  return static_cast<int>(std::count(s.begin(), s.end(), '\n'));
}

}  // namespace

TEST(Cli, PlanWritesAPlanThatVerifies) {
  fs::path plan = scratch() / "ok.plan.json", svg = scratch() / "ok.svg";
  Outcome r = run("plan '" + data("repair.json") + "' -o '" + plan.string() + "' --svg '" +
                  svg.string() + "'");
  EXPECT_EQ(r.code, 0) << r.err;
  ASSERT_TRUE(fs::exists(plan));
  EXPECT_NE(slurp(svg).find("<svg"), std::string::npos);
  Outcome v = run("verify '" + data("repair.json") + "' '" + plan.string() + "'");
  EXPECT_EQ(v.code, 0) << v.out;
  EXPECT_EQ(v.out.rfind("valid:", 0), 0u);
  Outcome stdout_plan = run("plan '" + data("repair.json") + "'");
  EXPECT_EQ(stdout_plan.code, 0);
  EXPECT_EQ(nanoplan::io::parse_plan(stdout_plan.out).steps.size(), 1u);
}

// `-` reads the first input file from standard input: the same plan as from the file itself,
// a plan verified from stdin, and errors naming <stdin>.
TEST(Cli, DashReadsTheInputFromStandardInput) {
  const Outcome from_file = run("plan '" + data("repair.json") + "'");
  const Outcome from_stdin = run("plan -", data("repair.json"));
  ASSERT_EQ(from_stdin.code, 0) << from_stdin.err;
  const auto a = nanoplan::io::parse_plan(from_stdin.out),
             b0 = nanoplan::io::parse_plan(from_file.out);
  ASSERT_EQ(a.steps.size(), b0.steps.size());
  for (size_t k = 0; k < a.steps.size(); ++k) EXPECT_EQ(a.steps[k].path, b0.steps[k].path);
  EXPECT_EQ(a.cost.total, b0.cost.total);  // the same plan; only the timings differ
  fs::path plan = scratch() / "stdin.plan.json";
  std::ofstream(plan, std::ios::binary) << from_stdin.out;
  const Outcome v = run("verify - '" + plan.string() + "'", data("repair.json"));
  EXPECT_EQ(v.code, 0) << v.out << v.err;
  fs::path bad = scratch() / "bad-stdin.json";
  std::ofstream(bad, std::ios::binary) << R"({"objects": 3})";
  const Outcome b = run("plan -", bad.string());
  EXPECT_EQ(b.code, 1);
  EXPECT_EQ(b.err.rfind("nanoplan: <stdin>: objects:", 0), 0u) << b.err;
}

// `nanoplan scene`: CSV tables as ImageJ writes them (a row-number column, units in the headers,
// y down) become a scene that plans and verifies; a missing column is exit 1, nothing written.
TEST(Cli, SceneFromTablesPlansAndVerifies) {
  const fs::path objects = scratch() / "particles.csv", sites = scratch() / "sites.csv",
                 obstacles = scratch() / "obstacles.csv", scene = scratch() / "table.scene.json",
                 plan = scratch() / "table.plan.json";
  std::ofstream(objects) << " ,X (um),Y (um),Area\n1,0.1,0.9,3\n2,0.3,0.7,3\n3,0.5,0.95,4\n";
  std::ofstream(sites) << "id;x;y\nA;0.2;0.2\nB;0.4;0.2\n";
  std::ofstream(obstacles) << "obstacle,x,y,clearance\nw,0.25,0.45,0.01\nw,0.45,0.45\nw,0.45,0.5\n";
  const std::string args = "scene --objects '" + objects.string() + "' --destinations '" +
                           sites.string() + "' --obstacles '" + obstacles.string() +
                           "' --scale 1000 --image-height 1 --radius 5 -o '" + scene.string() + "'";
  const Outcome built = run(args);
  ASSERT_EQ(built.code, 0) << built.err;
  const Outcome planned = run("plan '" + scene.string() + "' -o '" + plan.string() + "'");
  EXPECT_EQ(planned.code, 0) << planned.err;
  const Outcome v = run("verify '" + scene.string() + "' '" + plan.string() + "'");
  EXPECT_EQ(v.code, 0) << v.out;
  const fs::path none = scratch() / "none.scene.json";
  const Outcome bad = run("scene --objects '" + objects.string() + "' --destinations '" +
                          sites.string() + "' --x XM -o '" + none.string() + "'");
  EXPECT_EQ(bad.code, 1);
  EXPECT_EQ(lines(bad.err), 1) << bad.err;
  EXPECT_NE(bad.err.find("no column named \"XM\""), std::string::npos) << bad.err;
  EXPECT_FALSE(fs::exists(none));
}

TEST(Cli, InfeasibleExitsTwoAndStillWritesThePlan) {
  fs::path plan = scratch() / "inf.plan.json";
  Outcome r = run("plan '" + data("enclosed-infeasible.json") + "' -o '" + plan.string() + "'");
  EXPECT_EQ(r.code, 2);
  auto p = nanoplan::io::read_plan_file(plan.string());
  EXPECT_EQ(p.status, nanoplan::PlanStatus::Infeasible);
  EXPECT_EQ(run("verify '" + data("enclosed-infeasible.json") + "' '" + plan.string() + "'").code,
            0);
}

TEST(Cli, VerifyReportsViolationsOnePerLineAndExitsThree) {
  fs::path plan = scratch() / "bad.plan.json";
  std::ofstream(plan)
      << R"({"format":"nanoplan-plan/1","status":"ok","steps":[{"object":"A","destination":"d","kind":"direct","path":[[0,0],[10,0]]},{"object":"ghost","destination":"d","kind":"direct","path":[[1,1],[2,2]]}],"cost":{"push":10,"travel":0,"total":10}})";
  Outcome r = run("verify '" + data("repair.json") + "' '" + plan.string() + "'");
  EXPECT_EQ(r.code, 3);
  EXPECT_NE(r.out.find("step 0 (object A): disturbs object C"), std::string::npos) << r.out;
  EXPECT_NE(r.out.find("step 1 (object ghost): unknown object id"), std::string::npos) << r.out;
  EXPECT_GE(lines(r.out), 2);
}

TEST(Cli, OptionsAndUsageErrors) {
  Outcome unknown = run("plan '" + data("repair.json") + "' --frobnicate 3");
  EXPECT_EQ(unknown.code, 1);
  EXPECT_EQ(lines(unknown.err), 1) << unknown.err;
  Outcome missing = run("verify '" + data("repair.json") + "'");
  EXPECT_EQ(missing.code, 1);
  EXPECT_EQ(lines(missing.err), 1) << missing.err;
  Outcome bad_option = run("plan '" + data("repair.json") + "' --max_arc_angle_deg 200");
  EXPECT_EQ(bad_option.code, 1);
  EXPECT_NE(bad_option.err.find("--max_arc_angle_deg: max_arc_angle_deg must be in [0.1, 180]"),
            std::string::npos)
      << bad_option.err;
  EXPECT_EQ(run("").code, 1);
  EXPECT_EQ(run("--help").code, 0);
  Outcome prm = run("plan '" + data("repair.json") + "' --path_finder prm --seed 3");
  EXPECT_EQ(prm.code, 0) << prm.err;
}

TEST(Cli, GenerateIsReproducibleByteForByte) {
  Outcome a = run("generate --layout cups --objects 12 --seed 9");
  Outcome b = run("generate --layout cups --objects 12 --seed 9");
  Outcome c = run("generate --layout cups --objects 12 --seed 10");
  EXPECT_EQ(a.code, 0);
  EXPECT_EQ(a.out, b.out);
  EXPECT_NE(a.out, c.out);
  for (const char* layout : {"uniform", "lattice", "cups", "corridor", "wires", "discs"}) {
    fs::path scene = scratch() / (std::string(layout) + ".json");
    ASSERT_EQ(run(std::string("generate --layout ") + layout + " --objects 30 -o '" +
                  scene.string() + "'")
                  .code,
              0)
        << layout;
    Outcome p = run("plan '" + scene.string() + "' -o '" + (scratch() / "g.plan").string() + "'");
    EXPECT_LE(p.code, 2) << layout << p.err;
    EXPECT_EQ(run("verify '" + scene.string() + "' '" + (scratch() / "g.plan").string() + "'").code,
              0)
        << layout;
  }
  Outcome bad = run("generate --layout spiral");
  EXPECT_EQ(bad.code, 1);
  EXPECT_NE(bad.err.find("unknown layout"), std::string::npos);
}

TEST(Cli, AssignSolvesTheMatrixFormat) {
  fs::path m = scratch() / "m.txt";
  std::ofstream(m) << "2 3\n4 1 inf\n2 8 3\n";
  Outcome r = run("assign '" + m.string() + "'");
  EXPECT_EQ(r.code, 0) << r.err;
  EXPECT_NE(r.out.find("\"assignment\":[1,0]"), std::string::npos) << r.out;
  EXPECT_NE(r.out.find("\"cost\":3.0"), std::string::npos) << r.out;
  EXPECT_NE(r.out.find("\"solve_seconds\":"), std::string::npos);
  std::ofstream(m) << "2 2\ninf inf\n1 2\n";
  Outcome inf = run("assign '" + m.string() + "'");
  EXPECT_EQ(inf.code, 2);
  EXPECT_EQ(inf.out, "{\"status\":\"infeasible\"}\n");
}

TEST(Cli, RenderDrawsEverySceneAndStage) {
  std::vector<fs::path> scenes;
  for (const char* folder : {"", "/reference"})
    for (const auto& e : fs::directory_iterator(std::string(NANOPLAN_TEST_DATA) + folder))
      if (e.path().extension() == ".json") scenes.push_back(e.path());
  bool rsvg = std::system("command -v rsvg-convert >/dev/null 2>&1") == 0;
  for (const auto& s : scenes) {
    fs::path svg = scratch() / "r.svg";
    Outcome r = run("render '" + s.string() + "' -o '" + svg.string() + "' --stage all");
    ASSERT_EQ(r.code, 0) << s << r.err;
    std::string text = slurp(svg);
    EXPECT_NE(text.find("(d) final sequence"), std::string::npos);
    EXPECT_LT(text.size(), 5u << 20);
    if (rsvg) {
      std::string cmd = "rsvg-convert '" + svg.string() + "' -o '" +
                        (scratch() / "r.png").string() + "' 2>/dev/null";
      EXPECT_EQ(std::system(cmd.c_str()), 0) << s;  // parses as XML and rasterises
    }
  }
  Outcome bad = run("render '" + data("repair.json") + "' -o '" + (scratch() / "x.svg").string() +
                    "' --stage middle");
  EXPECT_EQ(bad.code, 1);
}

TEST(Cli, BadInputCatalogue) {
  std::ifstream manifest(data("bad/manifest.tsv"));
  std::string line;
  int count = 0;
  while (std::getline(manifest, line)) {
    std::istringstream ls(line);
    std::string name, kind, expected;
    std::getline(ls, name, '\t'), std::getline(ls, kind, '\t'), std::getline(ls, expected);
    SCOPED_TRACE(name);
    fs::path out = scratch() / ("out-" + name);
    fs::remove(out);
    std::string file = "'" + data("bad/" + name) + "'";
    Outcome r = kind == "scene"  ? run("plan " + file + " -o '" + out.string() + "'")
                : kind == "plan" ? run("verify '" + data("repair.json") + "' " + file)
                                 : run("assign " + file);
    EXPECT_EQ(r.code, 1);
    EXPECT_EQ(lines(r.err), 1) << r.err;
    EXPECT_NE(r.err.find(expected), std::string::npos)
        << "expected \"" << expected << "\" in: " << r.err;
    EXPECT_NE(r.err.find(name), std::string::npos) << "the message names the file: " << r.err;
    EXPECT_FALSE(fs::exists(out));
    EXPECT_TRUE(r.out.empty() || kind == "matrix");
    ++count;
  }
  EXPECT_GE(count, 30);
}

TEST(Cli, HugeArraysAreReadInBoundedTimeAndMemory) {
  // Generated here rather than stored: a polygon of 200000 vertices that crosses itself.
  fs::path big = scratch() / "huge.json";
  {
    std::ofstream o(big);
    o << R"({"objects":[],"destinations":[],"obstacles":[{"id":"w","clearance":1,"polygon":[)";
    for (int i = 0; i < 200000; ++i)
      o << (i ? "," : "") << "[" << (i % 2 ? i : -i) << "," << (i % 3) << "]";
    o << "]}]}";
  }
  Outcome r = run("plan '" + big.string() + "' -o '" + (scratch() / "huge.plan").string() + "'");
  EXPECT_EQ(r.code, 1);
  EXPECT_NE(r.err.find("obstacles[0].polygon"), std::string::npos) << r.err;
}

TEST(Cli, AnInternalFailureIsExit4WithOneLineAndNothingWritten) {
#if defined(__SANITIZE_ADDRESS__)
  GTEST_SKIP() << "AddressSanitizer reserves more address space than the limit this test sets";
#else
  // 12,000 objects and destinations: the dense assignment (forced: the default sparse one fits)
  // alone needs over a gigabyte, so under a 600 MB address-space limit the planner runs out of
  // memory. That is not bad input.
  const fs::path scene = scratch() / "oom.json", plan = scratch() / "oom.plan.json";
  ASSERT_EQ(run("generate --objects 12000 --obstacles 0 -o '" + scene.string() + "'").code, 0);
  const fs::path err = scratch() / "oom.err";
  const std::string cmd = "ulimit -v 600000; '" + std::string(NANOPLAN_BINARY) + "' plan '" +
                          scene.string() + "' --solver dense -o '" + plan.string() + "' 2>'" +
                          err.string() + "'";
  const int status = std::system(("bash -c \"" + cmd + "\"").c_str());
  ASSERT_TRUE(WIFEXITED(status));
  EXPECT_EQ(WEXITSTATUS(status), 4);
  const std::string message = slurp(err);
  EXPECT_EQ(message, "nanoplan: internal error: assignment: out of memory\n");
  EXPECT_FALSE(fs::exists(plan));
#endif
}

TEST(Cli, AnIdWithALineBreakStaysOnOneLineOfError) {
  const fs::path scene = scratch() / "newline.json";
  std::ofstream(scene)
      << R"({"objects":[{"id":"a\nb","at":[0,0]},{"id":"a\nb","at":[1,0]}],"destinations":[]})";
  Outcome r = run("plan '" + scene.string() + "'");
  EXPECT_EQ(r.code, 1);
  EXPECT_EQ(lines(r.err), 1) << r.err;
  EXPECT_NE(r.err.find("duplicate id \"a b\""), std::string::npos) << r.err;
}

TEST(Cli, PlansNearTheCoordinateLimitReadBack) {
  // Coordinates near 1e15: costs and detours may pass the scene's limit; the plan must still read.
  const fs::path scene = scratch() / "huge-coords.json", plan = scratch() / "huge-coords.plan.json";
  std::ofstream(scene)
      << R"({"objects":[{"id":"o","at":[-9e14,0]},{"id":"p","at":[-9e14,1e14]}],)"
      << R"("destinations":[{"id":"d","at":[9e14,0]},{"id":"e","at":[9e14,1e14]}],)"
      << R"("obstacles":[{"id":"w","clearance":1e13,"polygon":[[0,-1e15],[1e13,-1e15],[1e13,9e14],[0,9e14]]}]})";
  Outcome r = run("plan '" + scene.string() + "' -o '" + plan.string() + "'");
  ASSERT_EQ(r.code, 0) << r.err;
  Outcome v = run("verify '" + scene.string() + "' '" + plan.string() + "'");
  EXPECT_EQ(v.code, 0) << v.out << v.err;
}

TEST(Cli, ProgressNamesEveryStageAsItStartsAndEnds) {
  const fs::path plan = scratch() / "progress.plan.json";
  Outcome r = run("plan '" + data("reference/corridor-40.json") + "' --progress -o '" +
                  plan.string() + "'");
  ASSERT_EQ(r.code, 0) << r.err;
  for (const char* stage :
       {"c-space", "eligibility", "assignment", "repair", "sequencing", "report", "order"}) {
    EXPECT_NE(r.err.find(std::string("nanoplan: ") + stage + ": started"), std::string::npos)
        << stage;
    EXPECT_NE(r.err.find(std::string("nanoplan: ") + stage + ": done in "), std::string::npos)
        << stage;
  }
  EXPECT_NE(r.err.find("pushes ordered"), std::string::npos) << r.err;
  EXPECT_LT(lines(r.err), 40);  // counts within a stage at most four times a second
  Outcome quiet =
      run("plan '" + data("reference/corridor-40.json") + "' -o '" + plan.string() + "'");
  EXPECT_EQ(quiet.err, "");
}

namespace {

// Two generated scenes with the same ids at other positions, and a plan of the second.
struct TwoScenes {
  fs::path a, b, plan_of_b;
};

TwoScenes two_scenes(const std::string& prefix) {
  TwoScenes t{scratch() / (prefix + "-a.json"), scratch() / (prefix + "-b.json"),
              scratch() / (prefix + "-b.plan.json")};
  EXPECT_EQ(run("generate --objects 6 --seed 1 -o '" + t.a.string() + "'").code, 0);
  EXPECT_EQ(run("generate --objects 6 --seed 2 -o '" + t.b.string() + "'").code, 0);
  EXPECT_EQ(run("plan '" + t.b.string() + "' -o '" + t.plan_of_b.string() + "'").code, 0);
  return t;
}

}  // namespace

TEST(Cli, RenderRefusesAPlanOfAnotherScene) {
  const auto [a, b, plan] = two_scenes("render");
  const fs::path svg = scratch() / "render.svg";
  // Same ids, other positions: the first step does not start where its object is.
  Outcome r = run("render '" + a.string() + "' '" + plan.string() + "' -o '" + svg.string() + "'");
  EXPECT_EQ(r.code, 1);
  EXPECT_NE(r.err.find("steps[0].path: does not start where object"), std::string::npos) << r.err;
  EXPECT_EQ(lines(r.err), 1);
  EXPECT_FALSE(fs::exists(svg));
  EXPECT_EQ(
      run("render '" + b.string() + "' '" + plan.string() + "' -o '" + svg.string() + "'").code, 0);
  EXPECT_TRUE(fs::exists(svg));
}

TEST(Cli, ViewWritesOneSelfContainedPageAndRefusesAnotherScenesPlan) {
  const auto [a, b, plan] = two_scenes("view");
  const fs::path page = scratch() / "view.html";
  Outcome other =
      run("view '" + a.string() + "' '" + plan.string() + "' -o '" + page.string() + "'");
  EXPECT_EQ(other.code, 1);
  EXPECT_EQ(lines(other.err), 1);
  EXPECT_FALSE(fs::exists(page));
  Outcome r = run("view '" + b.string() + "' '" + plan.string() + "' -o '" + page.string() + "'");
  ASSERT_EQ(r.code, 0) << r.err;
  EXPECT_EQ(r.err, "");
  const std::string html = slurp(page);
  EXPECT_NE(html.find("<canvas"), std::string::npos);
  EXPECT_EQ(html.find("<script src"), std::string::npos);  // nothing fetched
  EXPECT_EQ(html.find("<link"), std::string::npos);
}

TEST(Cli, PicturesOfAnInvalidPlanSayItAndMarkTheViolations) {
  const fs::path scene = scratch() / "bad-pic.json", plan = scratch() / "bad-pic.plan.json",
                 svg = scratch() / "bad-pic.svg", page = scratch() / "bad-pic.html";
  ASSERT_EQ(run("generate --objects 8 --seed 3 -o '" + scene.string() + "'").code, 0);
  ASSERT_EQ(run("plan '" + scene.string() + "' -o '" + plan.string() + "'").code, 0);
  // Claim a lower cost than the paths add up to: a violation of the plan as a whole.
  std::string text = slurp(plan);
  const size_t at = text.find("\"total\": ");
  ASSERT_NE(at, std::string::npos);
  text.replace(at, 9, "\"total\": 1e-3, \"was\": ");
  std::ofstream(plan) << text;
  Outcome r =
      run("render '" + scene.string() + "' '" + plan.string() + "' -o '" + svg.string() + "'");
  EXPECT_EQ(r.code, 0) << r.err;
  EXPECT_NE(r.err.find("is not a valid plan of"), std::string::npos) << r.err;
  EXPECT_NE(slurp(svg).find("violations marked"), std::string::npos);
  Outcome v =
      run("view '" + scene.string() + "' '" + plan.string() + "' -o '" + page.string() + "'");
  EXPECT_EQ(v.code, 0) << v.err;
  EXPECT_NE(slurp(page).find("cost.total is"), std::string::npos);
}

TEST(Cli, ViewportAndZoomOptions) {
  const fs::path scene = scratch() / "zoom.json", plan = scratch() / "zoom.plan.json",
                 svg = scratch() / "zoom.svg";
  ASSERT_EQ(run("generate --objects 10 --seed 4 -o '" + scene.string() + "'").code, 0);
  Outcome p = run("plan '" + scene.string() + "' -o '" + plan.string() + "' --svg '" +
                  svg.string() + "' --zoom destinations");
  EXPECT_EQ(p.code, 0) << p.err;
  EXPECT_NE(slurp(svg).find("class=\"tick-x\""), std::string::npos);
  for (const char* bad : {"--viewport 1,2,3", "--viewport 0,0,0,1", "--zoom pattern",
                          "--viewport 0,0,1,1 --zoom destinations"}) {
    Outcome r = run("render '" + scene.string() + "' '" + plan.string() + "' -o '" +
                    (scratch() / "never.svg").string() + "' " + bad);
    EXPECT_EQ(r.code, 1) << bad;
    EXPECT_EQ(lines(r.err), 1) << bad << ": " << r.err;
    EXPECT_FALSE(fs::exists(scratch() / "never.svg")) << bad;
  }
  EXPECT_EQ(
      run("render '" + scene.string() + "' -o '" + svg.string() + "' --viewport 0,0,50,50").code,
      0);
}
