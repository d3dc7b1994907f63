// Scenes from CSV tables: headers found by name (units and case ignored), the three separators,
// unit scale and y-down image coordinates, ids and types, obstacles as rows or JSON, and a
// one-line error naming the file, line and column for every kind of bad table.
#include <nanoplan/io/json.hpp>
#include <nanoplan/io/tables.hpp>

#include <gtest/gtest.h>

using namespace nanoplan;
using namespace nanoplan::io;

namespace {
std::string message_of(const std::function<void()>& f) {
  try {
    f();
  } catch (const InputError& e) {
    return e.what();
  }
  return "";
}
}  // namespace

TEST(Tables, ImageJStyleColumnsScaleAndFlipY) {
  // A row-number column first, units in the headers, dyadic values so the arithmetic is exact.
  const std::string objects = " ,X (um),Y (um),Area\n1,0.25,0.75,3\n2,0.5,0.125,3\n";
  const std::string sites = "id\tx [um]\ty [um]\nA\t0.25\t0.5\n";
  TableOptions o = default_table_options();
  o.scale = 8, o.image_height = 1.0, o.radius = 0.5;
  const Scene s = scene_from_tables(objects, "objects.csv", sites, "sites.csv", "", "", o);
  ASSERT_EQ(s.objects.size(), 2u);
  EXPECT_EQ(s.objects[0].id, "o1");
  EXPECT_EQ(s.objects[1].id, "o2");
  EXPECT_EQ(s.objects[0].at, (Point{0.25 * 8, (1.0 - 0.75) * 8}));
  EXPECT_EQ(s.objects[1].at, (Point{0.5 * 8, (1.0 - 0.125) * 8}));
  ASSERT_EQ(s.destinations.size(), 1u);
  EXPECT_EQ(s.destinations[0].id, "A");
  EXPECT_EQ(s.destinations[0].at, (Point{2, 4}));
  EXPECT_EQ(s.object_radius, 0.5);
}

TEST(Tables, TypesIdsSemicolonsAndObstacleRows) {
  const std::string objects = "ID;X;Y;Type\np1;1;2;gold\np2;3;4;silver\n";
  const std::string sites = "x,y,type\n10,10,gold\n20,10,silver\n";
  const std::string rows =
      "obstacle,x,y,clearance\nw,0,20,2\nw,4,20,\nw,4,24,\nv,30,0,\nv,31,0,\nv,31,1,\n";
  TableOptions o = default_table_options();
  o.clearance = 1.5;
  const Scene s = scene_from_tables(objects, "o", sites, "d", rows, "obstacles.csv", o);
  EXPECT_EQ(s.objects[0].id, "p1");
  EXPECT_EQ(s.objects[1].type, "silver");
  EXPECT_EQ(s.destinations[1].id, "d2");
  EXPECT_EQ(s.destinations[1].type, "silver");
  ASSERT_EQ(s.types.size(), 2u);
  ASSERT_EQ(s.obstacles.size(), 2u);
  EXPECT_EQ(s.obstacles[0].id, "w");
  EXPECT_EQ(s.obstacles[0].clearance, 2);    // from its first row
  EXPECT_EQ(s.obstacles[1].clearance, 1.5);  // the default
  EXPECT_EQ(s.obstacles[0].polygon.size(), 3u);
  // The table's scene reads back through the contract's own reader unchanged.
  const Scene back = parse_scene(write_scene(s), "round trip");
  EXPECT_EQ(back.obstacles[1].polygon, s.obstacles[1].polygon);
}

TEST(Tables, JsonObstaclesAreScaledAndFlippedLikeTheParticles) {
  const std::string json = R"([{"id": "e", "clearance": 0.5, "polygon": [[0,0],[1,0],[1,1]]}])";
  TableOptions o = default_table_options();
  o.scale = 4, o.image_height = 2.0;
  const Scene s = scene_from_tables("x,y\n3,0\n", "o", "x,y\n3,1\n", "d", json, "e.json", o);
  ASSERT_EQ(s.obstacles.size(), 1u);
  EXPECT_EQ(s.obstacles[0].clearance, 0.5 * 4);
  for (const Point& p : s.obstacles[0].polygon) {
    const bool is_input = (p == Point{0, 8}) || (p == Point{4, 8}) || (p == Point{4, 4});
    EXPECT_TRUE(is_input) << p.x << "," << p.y;  // (x, 2 - y) * 4, orientation normalised
  }
}

TEST(Tables, BadTablesNameFileLineAndColumn) {
  const TableOptions o = default_table_options();
  const std::string ok = "x,y\n1,1\n";
  // The message for an objects table `csv` (file o.csv) beside good destinations.
  auto objects_error = [&](const std::string& csv) {
    return message_of([&] { scene_from_tables(csv, "o.csv", ok, "d", "", "", o); });
  };
  EXPECT_NE(objects_error("a,b\n1,2\n").find("o.csv: header: no column named \"x\""),
            std::string::npos);
  EXPECT_NE(
      objects_error("x,y\n1,1\n2,abc\n").find("o.csv: line 3, column y: not a number: \"abc\""),
      std::string::npos);
  EXPECT_NE(objects_error("x,y\n1\n").find("line 2, column y: missing value"), std::string::npos);
  EXPECT_NE(objects_error("").find("o.csv: no header row"), std::string::npos);
  EXPECT_NE(message_of([&] {
              scene_from_tables(ok, "o", ok, "d", "[{\"polygon\": 3}]", "e.json", o);
            }).find("e.json: [0]: expected an object with a polygon"),
            std::string::npos);
  // A self-crossing polygon is refused by the contract's reader, naming the field.
  const std::string bow = "obstacle,x,y\nw,0,0\nw,4,4\nw,4,0\nw,0,4\n";
  EXPECT_NE(message_of([&] {
              scene_from_tables(ok, "o", ok, "d", bow, "b.csv", o);
            }).find("obstacles[0].polygon"),
            std::string::npos);
  TableOptions bad = o;
  bad.scale = 0;
  EXPECT_NE(message_of([&] { scene_from_tables(ok, "o", ok, "d", "", "", bad); }).find("--scale"),
            std::string::npos);
}
