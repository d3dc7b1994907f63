// The refactor oracle: a digest of every plan (status, message, steps, cost, unreachable,
// reasons, stuck; not stats, which hold timings) of the scenes in tests/data, of generated
// scenes with several layouts, seeds and options, and of `generate`'s own output. A change that
// alters a plan on purpose re-blesses with tools/rebless-digests and says which plans changed
// and why; any other change must leave every digest as it was.
#include <nanoplan/io/json.hpp>
#include <nanoplan/model/options.hpp>
#include <nanoplan/planner/planner.hpp>
#include <nanoplan/scenes/generate.hpp>

#include <gtest/gtest.h>

#include <algorithm>
#include <cstdint>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <functional>
#include <map>
#include <sstream>

using namespace nanoplan;
namespace fs = std::filesystem;

namespace {

std::string fnv1a(const std::string& text) {
  std::uint64_t h = 14695981039346656037ull;
  for (unsigned char c : text) h = (h ^ c) * 1099511628211ull;
  char buf[17];
  std::snprintf(buf, sizeof buf, "%016llx", static_cast<unsigned long long>(h));
  return buf;
}

// The plan as written, with the stats object emptied (it holds timings).
std::string plan_digest(const Plan& plan) {
  std::string text = io::write_plan(plan);
  const std::string open = "\n \"stats\": {";
  const size_t from = text.find(open);
  const size_t to = from == std::string::npos ? from : text.find("\n }", from + open.size());
  if (to != std::string::npos) text.replace(from, to + 3 - from, open + "}");
  return fnv1a(text);
}

Scene generated(const std::string& layout, int objects, std::uint64_t seed, double density = 0.2) {
  GenerateOptions g = default_generate_options();
  g.layout = layout, g.objects = objects, g.seed = seed, g.density = density;
  return generate_scene(g);
}

// Every case: a name and the digest it produces now.
std::map<std::string, std::string> current_digests() {
  std::map<std::string, std::string> out;
  const std::string data = NANOPLAN_TEST_DATA;
  std::vector<fs::path> files;
  for (const char* folder : {"", "/reference"})
    for (const auto& e : fs::directory_iterator(data + folder))
      if (e.path().extension() == ".json") files.push_back(e.path());
  std::sort(files.begin(), files.end());
  for (const auto& f : files) {
    Scene s = io::read_scene_file(f.string());
    out["plan " + fs::relative(f, data).string()] = plan_digest(plan_scene(s));
  }
  // The other modes, on scenes where they make a difference.
  const std::vector<std::pair<const char*, const char*>> variants{{"assignment", "geodesic"},
                                                                  {"path_finder", "prm"},
                                                                  {"cost", "squared"},
                                                                  {"cost", "turns"},
                                                                  {"resolve_cycles", "false"}};
  for (const char* name :
       {"reference/cups-9.json", "reference/corridor-40.json", "reference/wires-60.json",
        "reference/uniform-50x50-10obs.json", "two-cycle.json", "one-lane-pocket.json"})
    for (const auto& [option, value] : variants) {
      Scene s = io::read_scene_file(data + "/" + name);
      PlannerOptions o = s.options;
      set_planner_option(o, option, value, "test", option);
      if (std::string(option) == "cost" && std::string(value) == "turns")
        set_planner_option(o, "turn_penalty", "3", "test", "turn_penalty");
      out[std::string("plan ") + name + " --" + option + " " + value] =
          plan_digest(plan_scene(s, o));
    }
  struct Gen {
    const char* layout;
    int objects;
    double density;
  };
  for (const Gen& g : {Gen{"uniform", 80, 0.2}, Gen{"lattice", 120, 0.2}, Gen{"cups", 30, 0.2},
                       Gen{"corridor", 40, 0.2}, Gen{"wires", 40, 0.2}, Gen{"discs", 40, 0.2},
                       Gen{"discs", 40, 0.3}})
    for (std::uint64_t seed : {1, 2, 3}) {
      Scene s = generated(g.layout, g.objects, seed, g.density);
      std::string name = std::string(g.layout) + " " + std::to_string(g.objects) + " density " +
                         std::to_string(g.density).substr(0, 3) + " seed " + std::to_string(seed);
      out["generate " + name] = fnv1a(io::write_scene(s));
      out["plan generated " + name] = plan_digest(plan_scene(s));
    }
  return out;
}

std::string digests_file() {
  return std::string(NANOPLAN_TEST_DATA) + "/plan-digests.tsv";
}

}  // namespace

TEST(PlanDigests, EveryPlanIsTheOneBlessed) {
  auto now = current_digests();
  if (const char* bless = std::getenv("NANOPLAN_REBLESS"); bless && std::string(bless) == "1") {
    std::ofstream out(digests_file());
    out << "# case\tdigest: written by tools/rebless-digests, checked by plan_digest_test\n";
    for (const auto& [name, digest] : now) out << name << "\t" << digest << "\n";
    GTEST_SKIP() << "re-blessed " << now.size() << " digests into " << digests_file();
  }
  std::ifstream in(digests_file());
  ASSERT_TRUE(in) << "no " << digests_file() << ": run tools/rebless-digests";
  std::map<std::string, std::string> blessed;
  for (std::string line; std::getline(in, line);) {
    if (line.empty() || line[0] == '#') continue;
    auto tab = line.find('\t');
    ASSERT_NE(tab, std::string::npos) << line;
    blessed[line.substr(0, tab)] = line.substr(tab + 1);
  }
  EXPECT_EQ(blessed.size(), now.size()) << "cases added or removed: re-bless";
  ASSERT_GE(now.size(), 60u);
  for (const auto& [name, digest] : now) {
    auto it = blessed.find(name);
    if (it == blessed.end()) {
      ADD_FAILURE() << "not blessed: " << name;
      continue;
    }
    EXPECT_EQ(it->second, digest) << name << " changed";
  }
}
