// The contract's JSON, read and written exactly.
#include <nanoplan/io/json.hpp>

#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

#include <cstring>
#include <random>

using namespace nanoplan;

namespace {
std::string scene_with(const std::string& obstacles, const std::string& extra = "") {
  return R"({"format":"nanoplan-scene/1","objects":[{"id":"o1","at":[0,0]}],"destinations":[{"id":"d1","at":[5,0]}],"obstacles":)" +
         obstacles + extra + "}";
}
std::string error_of(const std::string& text) {
  try {
    io::parse_scene(text, "s.json");
  } catch (const InputError& e) {
    return e.what();
  }
  return "";
}
}  // namespace

TEST(Json, PlanRoundTripIsBitExact) {
  std::mt19937_64 rng(1);
  Plan p;
  p.status = PlanStatus::Infeasible;
  p.message = "why";
  p.unreachable = {"d2"};
  p.reasons = {{"d2", Reason::Crowded}};
  p.stuck = {"o9"};
  for (int i = 0; i < 200; ++i) {
    double x, y;
    std::uint64_t a = rng(), b = rng();
    std::memcpy(&x, &a, 8), std::memcpy(&y, &b, 8);
    if (!std::isfinite(x) || std::fabs(x) > 1e15) x = std::ldexp(static_cast<double>(a >> 11), -40);
    if (!std::isfinite(y) || std::fabs(y) > 1e15)
      y = -std::ldexp(static_cast<double>(b >> 11), -45);
    p.steps.push_back(
        Step{"o" + std::to_string(i),
             i % 3 ? std::optional<std::string>("d" + std::to_string(i)) : std::nullopt,
             i % 3 ? StepKind::Detour : StepKind::Buffer,
             {{x, y}, {y, x}, {0.1, 1.0 / 3}}});
  }
  p.cost = {1.0 / 3, 2.0 / 7, 1.0 / 3 + 2.0 / 7};
  Plan q = io::parse_plan(io::write_plan(p));
  ASSERT_EQ(q.steps.size(), p.steps.size());
  for (size_t i = 0; i < p.steps.size(); ++i) {
    EXPECT_EQ(q.steps[i].object, p.steps[i].object);
    EXPECT_EQ(q.steps[i].destination, p.steps[i].destination);
    EXPECT_EQ(q.steps[i].kind, p.steps[i].kind);
    for (size_t k = 0; k < p.steps[i].path.size(); ++k)
      EXPECT_EQ(q.steps[i].path[k], p.steps[i].path[k]);
  }
  EXPECT_EQ(q.cost.total, p.cost.total);
  EXPECT_EQ(q.reasons, p.reasons);
  EXPECT_EQ(q.stuck, p.stuck);
  EXPECT_EQ(q.status, PlanStatus::Infeasible);
  // Costs are sums and may pass the scene's 1e15 limit; detour points may lie beyond it too.
  Plan big = p;
  big.cost = {3e15, 2e15, 5e15};
  big.steps[0].path[0] = {1.0000001e15, -1.2e15};
  Plan big_back = io::parse_plan(io::write_plan(big));
  EXPECT_EQ(big_back.cost.total, 5e15);
  EXPECT_EQ(big_back.steps[0].path[0].x, 1.0000001e15);
  // An unknown reason code is not a plan of the contract: bad input, with its field named.
  std::string text = io::write_plan(p);
  text.replace(text.find("\"crowded\""), 9, "\"because\"");
  try {
    io::parse_plan(text, "p.json");
    ADD_FAILURE() << "an unknown reason was accepted";
  } catch (const InputError& e) {
    EXPECT_EQ(e.path(), "reasons.d2");
  }
}

TEST(Json, SceneReaderNormalisesAndDefaults) {
  Scene s = io::parse_scene(scene_with(
      R"([{"id":"w","clearance":1,"polygon":[[0,0],[0,0],[0,4],[4,4],[4,0],[0,0]]}])",
      R"(,"types":[{"name":"big","radius":3}],"extra":{"anything":[1,2]},"options":{"seed":7,"max_arc_angle_deg":45})"));
  ASSERT_EQ(s.obstacles[0].polygon.size(), 4u);         // repeats and the closing vertex dropped
  EXPECT_EQ(s.obstacles[0].polygon[0], (Point{4, 0}));  // clockwise input turned counter-clockwise
  EXPECT_EQ(s.obstacles[0].polygon[1], (Point{4, 4}));
  EXPECT_EQ(s.options.seed, 7u);
  EXPECT_EQ(s.options.max_arc_angle_deg, 45);
  EXPECT_EQ(type_radius(s, "big"), 3);
  EXPECT_EQ(type_radius(s, "default"), 1);
  EXPECT_EQ(interference_distance(s, "big", "default"), 4);
  EXPECT_NE(s.extra_json.find("anything"), std::string::npos);
  Scene back = io::parse_scene(io::write_scene(s));
  EXPECT_EQ(back.obstacles[0].polygon.size(), 4u);
  EXPECT_EQ(back.types[0].radius, 3);
}

TEST(Json, BadInputNamesTheFieldPath) {
  EXPECT_EQ(
      error_of(scene_with(R"([{"id":"w","clearance":1,"polygon":[[0,0],[2,2],[2,0],[0,2]]}])")),
      "s.json: obstacles[0].polygon: polygon is not simple: edge 0 and edge 2 touch or cross");
  EXPECT_EQ(error_of(scene_with(R"([{"id":"w","clearance":1,"polygon":[[0,0],[1,"x"]]}])")),
            "s.json: obstacles[0].polygon[1][1]: expected a number, got a string");
  EXPECT_EQ(error_of(scene_with(R"([{"id":"w","clearance":0,"polygon":[[0,0]]}])")),
            "s.json: obstacles[0].clearance: must be > 0 for a point or segment obstacle");
  EXPECT_EQ(error_of(scene_with(R"([{"id":"w","clearence":1,"polygon":[[0,0]]}])")),
            "s.json: obstacles[0].clearence: unknown field \"clearence\"");
  EXPECT_EQ(error_of(scene_with(R"([{"id":"w","clearance":1,"polygon":[[0,0]],"clearance":2}])")),
            "s.json: obstacles[0].clearance: duplicate key \"clearance\"");
  // An object of many keys (checked through a set past the first few), repeated at its end.
  std::string many = R"({"objects":[],"destinations":[],"extra":{)";
  for (int k = 0; k < 300; ++k) many += "\"k" + std::to_string(k) + "\":" + std::to_string(k) + ",";
  EXPECT_NO_THROW(io::parse_scene(many + R"("end":1}})"));
  EXPECT_EQ(error_of(many + R"("k7":1}})"), "s.json: extra.k7: duplicate key \"k7\"");
  EXPECT_EQ(error_of(many + R"("k299":1}})"), "s.json: extra.k299: duplicate key \"k299\"");
  EXPECT_EQ(
      error_of(R"({"objects":[],"destinations":[{"id":"a","at":[0,0]},{"id":"a","at":[1,0]}]})"),
      "s.json: destinations[1].id: duplicate id \"a\"");
  EXPECT_EQ(
      error_of(
          R"({"objects":[],"destinations":[{"id":"a","at":[0,0]},{"id":"b","at":[0,1e-12]}],"obstacles":[{"id":"w","clearance":1,"polygon":[[0,0],[100,0]]}]})"),
      "s.json: destinations[1].at: destination \"b\" lies within 1e-9 x scene size of \"a\"");
  EXPECT_NE(error_of(R"({"objects":[}")").find("malformed JSON"), std::string::npos);
  EXPECT_EQ(error_of(R"({"objects":[{"id":"o","at":[1e999,0]}],"destinations":[]})"),
            "s.json: objects[0].at[0]: number out of range");
  EXPECT_EQ(error_of(R"({"objects":[{"id":"o","at":[2e15,0]}],"destinations":[]})"),
            "s.json: objects[0].at[0]: magnitude above 1e15");
  EXPECT_EQ(error_of(R"({"destinations":[]})"),
            "s.json: objects: missing required field \"objects\"");
  EXPECT_EQ(error_of(R"({"objects":[{"id":"o","at":[0,0],"type":"gold"}],"destinations":[]})"),
            "s.json: objects[0].type: type \"gold\" is not declared");
  EXPECT_EQ(error_of(R"({"objects":[],"destinations":[],"options":{"max_arc_angle_deg":0}})"),
            "s.json: options.max_arc_angle_deg: max_arc_angle_deg must be in [0.1, 180]");
  EXPECT_EQ(error_of(R"({"objects":[],"destinations":[],"object_radius":-1})"),
            "s.json: object_radius: must be > 0");
}

TEST(Json, DestinationsExactlyTheLimitApartAreAccepted) {
  // Scene size 1e9 (the obstacle), destinations exactly 1e-9 x 1e9 = 1 apart: not closer.
  Scene s = io::parse_scene(
      R"({"objects":[],"destinations":[{"id":"a","at":[0,0]},{"id":"b","at":[1,0]}],"obstacles":[{"id":"w","clearance":1,"polygon":[[0,0],[1e9,0]]}]})",
      "s.json");
  EXPECT_EQ(s.destinations.size(), 2u);
  EXPECT_EQ(error_of(R"({"objects":[],"destinations":[],"options":{"max_arc_angle_deg":0.05}})"),
            "s.json: options.max_arc_angle_deg: max_arc_angle_deg must be in [0.1, 180]");
}

TEST(Json, TheRobotsTimeModelIsReadCheckedAndWrittenBack) {
  Scene s = io::parse_scene(scene_with(
      "[]",
      R"(,"robot":{"start":[1,2],"tip_radius":3,"push_speed":200,"travel_speed":2000,"land_s":2,"lift_s":0.5,"reapproach_deg":45})"));
  EXPECT_EQ(s.robot_start, (Point{1, 2}));
  EXPECT_TRUE(s.tip.timed());
  EXPECT_EQ(s.tip.tip_radius, 3);
  EXPECT_EQ(s.tip.push_speed, 200);
  EXPECT_EQ(s.tip.travel_speed, 2000);
  EXPECT_EQ(s.tip.land_s, 2);
  EXPECT_EQ(s.tip.lift_s, 0.5);
  EXPECT_EQ(s.tip.reapproach_deg, 45);
  const Scene back = io::parse_scene(io::write_scene(s));
  EXPECT_EQ(io::write_scene(back), io::write_scene(s));
  EXPECT_EQ(back.tip.reapproach_deg, 45);
  EXPECT_FALSE(io::parse_scene(scene_with("[]", R"(,"robot":{"tip_radius":1})")).tip.timed());
  EXPECT_EQ(error_of(scene_with("[]", R"(,"robot":{"push_speed":1})")),
            "s.json: robot.push_speed: push_speed and travel_speed go together (the time model "
            "needs both)");
  EXPECT_EQ(error_of(scene_with("[]", R"(,"robot":{"push_speed":0,"travel_speed":1})")),
            "s.json: robot.push_speed: must be > 0");
  EXPECT_EQ(error_of(scene_with("[]", R"(,"robot":{"land_s":-1})")),
            "s.json: robot.land_s: must be >= 0");
  EXPECT_EQ(error_of(scene_with("[]", R"(,"robot":{"reapproach_deg":181})")),
            "s.json: robot.reapproach_deg: must be at most 180 degrees");
  EXPECT_EQ(error_of(scene_with("[]", R"(,"robot":{"speed":1})")),
            "s.json: robot.speed: unknown field \"speed\"");
}

// A destination's `priority`: an integer level, 0 when absent, written back only when set; not a
// field of objects; non-integers and levels beyond 1e9 are bad input naming the field.
TEST(Json, DestinationPrioritiesAreReadCheckedAndWrittenBack) {
  const Scene s = io::parse_scene(
      R"({"objects":[],"destinations":[{"id":"a","at":[0,0],"priority":3},{"id":"b","at":[9,0]},{"id":"c","at":[0,9],"priority":-1000000000}]})",
      "s.json");
  ASSERT_EQ(s.destinations.size(), 3u);
  EXPECT_EQ(s.destinations[0].priority, 3);
  EXPECT_EQ(s.destinations[1].priority, 0);
  EXPECT_EQ(s.destinations[2].priority, -1000000000);
  const std::string text = io::write_scene(s);
  EXPECT_EQ(text.find("\"priority\": 0"), std::string::npos);
  const Scene back = io::parse_scene(text, "back.json");
  for (size_t d = 0; d < 3; ++d)
    EXPECT_EQ(back.destinations[d].priority, s.destinations[d].priority);
  EXPECT_EQ(error_of(R"({"objects":[],"destinations":[{"id":"a","at":[0,0],"priority":1.5}]})"),
            "s.json: destinations[0].priority: expected an integer, got a number");
  EXPECT_EQ(
      error_of(R"({"objects":[],"destinations":[{"id":"a","at":[0,0],"priority":1000000001}]})"),
      "s.json: destinations[0].priority: priority out of [-1e9, 1e9]");
  EXPECT_EQ(
      error_of(
          R"({"objects":[],"destinations":[{"id":"a","at":[0,0],"priority":18446744073709551615}]})"),
      "s.json: destinations[0].priority: priority out of [-1e9, 1e9]");
  EXPECT_EQ(error_of(R"({"objects":[{"id":"o","at":[0,0],"priority":1}],"destinations":[]})"),
            "s.json: objects[0].priority: unknown field \"priority\"");
}

namespace {
// A scene of `n` objects and destinations with every field a plain element may hold: types,
// priorities, integer and negative-zero coordinates.
std::string plain_scene_text(std::mt19937_64& rng, int n) {
  std::uniform_real_distribution<double> coordinate(-1e6, 1e6);
  std::string text = R"({"types":[{"name":"big","radius":2}],"objects":[)";
  for (int i = 0; i < n; ++i) {
    const double x = i % 7 == 0 ? -0.0 : coordinate(rng);
    const std::string at = i % 5 == 0 ? "[" + std::to_string(i) + "," + std::to_string(-i) + "]"
                                      : "[" + std::to_string(x) + "," + std::to_string(x / 3) + "]";
    text += std::string(i ? "," : "") + R"({"at":)" + at + R"(,"id":"o)" + std::to_string(i) +
            "\"" + (i % 3 == 0 ? R"(,"type":"big")" : "") + "}";
  }
  text += R"(],"destinations":[)";
  for (int i = 0; i < n; ++i)
    text += std::string(i ? "," : "") + R"({"id":"d)" + std::to_string(i) + R"(","at":[)" +
            std::to_string(coordinate(rng)) + "," + std::to_string(i) + "]" +
            (i % 4 == 0 ? R"(,"priority":)" + std::to_string(i % 8 - 4) : "") +
            (i % 6 == 0 ? R"(,"type":"big")" : "") + "}";
  return text + "]}";
}
}  // namespace

// The reader takes plain `objects` and `destinations` straight from the parser's events and
// builds a document for any other array: both ways must read the same scene and name the same
// problems.
TEST(Json, PlainArraysReadStraightGiveTheDocumentsScene) {
  std::mt19937_64 rng(11);
  const std::string plain = plain_scene_text(rng, 300);
  // An empty "extra" in the last element: the same scene, read through the document.
  std::string through_document = plain;
  through_document.insert(through_document.rfind('}', through_document.size() - 3),
                          R"(,"extra":{})");
  ASSERT_NE(plain, through_document);
  const Scene a = io::parse_scene(plain, "a.json"), b = io::parse_scene(through_document, "b.json");
  ASSERT_EQ(a.objects.size(), 300u);
  ASSERT_EQ(a.destinations.size(), b.destinations.size());
  ASSERT_EQ(a.objects.size(), b.objects.size());
  for (size_t i = 0; i < a.objects.size(); ++i) {
    EXPECT_EQ(a.objects[i].id, b.objects[i].id);
    EXPECT_EQ(a.objects[i].type, b.objects[i].type);
    EXPECT_EQ(a.objects[i].at, b.objects[i].at);
    if (a.objects[i].at.x == 0) {
      EXPECT_FALSE(std::signbit(a.objects[i].at.x));  // -0 read as 0
    }
  }
  for (size_t i = 0; i < a.destinations.size(); ++i) {
    EXPECT_EQ(a.destinations[i].id, b.destinations[i].id);
    EXPECT_EQ(a.destinations[i].type, b.destinations[i].type);
    EXPECT_EQ(a.destinations[i].priority, b.destinations[i].priority);
    EXPECT_EQ(a.destinations[i].at, b.destinations[i].at);
  }
  EXPECT_EQ(a.destinations[4].priority, 0);  // 4 % 8 - 4
  EXPECT_EQ(a.destinations[8].priority, -4);
  // A problem deep in an otherwise plain array is named as the document's reader names it.
  const std::string head = R"({"objects":[{"id":"o0","at":[0,0]},{"id":"o1","at":[1,1]},)";
  const std::string tail = R"(],"destinations":[]})";
  const std::pair<const char*, const char*> cases[] = {
      {R"({"id":"o2","at":[2,2],"at":[3,3]})", "s.json: objects[2].at: duplicate key \"at\""},
      {R"({"id":"o2","at":[2,2,2]})", "s.json: objects[2].at: expected a point [x, y]"},
      {R"({"id":"o2","at":[2]})", "s.json: objects[2].at: expected a point [x, y]"},
      {R"({"id":2,"at":[2,2]})", "s.json: objects[2].id: expected a string, got a number"},
      {R"({"at":[2,2]})", "s.json: objects[2].id: missing required field \"id\""},
      {R"({"id":"o2","at":[2,null]})", "s.json: objects[2].at[1]: expected a number, got null"},
      {R"({"id":"o2","at":[2,"2"]})", "s.json: objects[2].at[1]: expected a number, got a string"},
      {R"({"id":"o2","at":[2,[2]]})", "s.json: objects[2].at[1]: expected a number, got an array"},
      {R"({"id":"o2","at":[2e15,0]})", "s.json: objects[2].at[0]: magnitude above 1e15"},
      {R"({"id":"o2","at":[2,2],"type":true})",
       "s.json: objects[2].type: expected a string, got a boolean"},
      {R"({"id":"o2","at":[2,2],"colour":"red"})",
       "s.json: objects[2].colour: unknown field \"colour\""},
      {R"({"id":"o1","at":[2,2]})", "s.json: objects[2].id: duplicate id \"o1\""},
      {R"([2,2])", "s.json: objects[2]: expected an object, got an array"},
      {R"({"id":"o2","at":[2,2],"extra":[]})", "s.json: objects[2].extra: expected an object"},
  };
  for (const auto& [element, message] : cases) EXPECT_EQ(error_of(head + element + tail), message);
  // A plain element beside one that is not: both read.
  const Scene mixed = io::parse_scene(head + R"({"id":"o2","at":[2,2],"extra":{"k":1}})" + tail);
  ASSERT_EQ(mixed.objects.size(), 3u);
  EXPECT_EQ(mixed.objects[1].at, (Point{1, 1}));
}

// Plans and scenes are written as they are produced; the text must be exactly the layout a
// document of the same values prints (the layout every plan has had, so digests stay put).
TEST(Json, WrittenTextIsTheDocumentsOwnLayout) {
  const auto layout = [](const std::string& text) {
    return nlohmann::json::parse(text).dump(1) + "\n";
  };
  Plan empty;
  EXPECT_EQ(io::write_plan(empty), layout(io::write_plan(empty)));
  Plan p;
  p.status = PlanStatus::Infeasible;
  p.message = "tab\there, quote \" backslash \\ newline\n \x01 caf\xc3\xa9 \x7f";
  p.unreachable = {"d\xc3\xa9", "d2"};
  p.reasons = {{"dz", Reason::Crowded}, {"d\xc3\xa9", Reason::Cycle}, {"d2", Reason::Forbidden}};
  p.stuck = {"o9"};
  p.cost = {-0.0, 1e-300, 1e300};
  p.stats.assignment_ms = 0.1 + 0.2;
  p.stats.pushes = 12345;
  const double numbers[] = {0.0,     -0.0,  1.0,           -1.5,   1e15,
                            1e16,    1e-5,  123456789.123, 5e-324, 1.7976931348623157e308,
                            1.0 / 3, 100.0, 1e21,          0.1};
  for (size_t i = 0; i < std::size(numbers); ++i)
    p.steps.push_back(
        Step{"o" + std::to_string(i),
             i % 2 ? std::optional<std::string>("d\"" + std::to_string(i)) : std::nullopt,
             i % 3 == 0 ? StepKind::Direct : StepKind::Buffer,
             {{numbers[i], -numbers[i]}, {numbers[(i + 1) % std::size(numbers)], 2}}});
  const std::string plan_text = io::write_plan(p);
  EXPECT_EQ(plan_text, layout(plan_text));
  EXPECT_NE(plan_text.find("\"dz\": \"crowded\""), std::string::npos);
  // Scenes: every optional field, an `extra` of every JSON kind, options of every type.
  std::mt19937_64 rng(5);
  Scene s = io::parse_scene(plain_scene_text(rng, 40));
  s.units = "nm \xe2\x80\x94 traced";
  s.interference = 2.5;
  s.placement_tolerance = 0.25;
  s.robot_start = Point{-1, 2};
  s.tip.tip_radius = 3;
  s.workspace = Workspace{{-1e6, -1e6}, {1e6, 1e6}};
  s.obstacles.push_back(Obstacle{"w\n", 0.5, {{0, 0}, {4, 0}, {4, 4}}});
  s.extra_json =
      R"({"z":[],"a":{},"n":null,"b":[true,false,{"x":-0.0,"u":18446744073709551615,"i":-7}],"s":"\u00e9\t"})";
  s.options.seed = 9;
  const std::string scene_text = io::write_scene(s);
  EXPECT_EQ(scene_text, layout(scene_text));
  EXPECT_NE(scene_text.find("18446744073709551615"), std::string::npos);
  const Scene bare = io::parse_scene(R"({"objects":[],"destinations":[]})");
  EXPECT_EQ(io::write_scene(bare), layout(io::write_scene(bare)));
}
