// Degenerate geometry, each case with the exact expected answer.
#include <nanoplan/geometry/cspace.hpp>
#include <nanoplan/geometry/polygon.hpp>

#include <gtest/gtest.h>

#include <cmath>

using namespace nanoplan::geometry;

namespace {
CSpace make(std::vector<ObstacleShape> obstacles, double arc = 22.5) {
  CSpaceOptions o = default_cspace_options();
  o.max_arc_angle_deg = arc;
  return CSpace(obstacles, o);
}
std::vector<Point> box(double x0, double y0, double x1, double y1) {
  return {{x0, y0}, {x1, y0}, {x1, y1}, {x0, y1}};
}
}  // namespace

TEST(Polygon, RepeatedVerticesAreDroppedAndCollinearKept) {
  auto p = drop_repeated_vertices({{0, 0}, {0, 0}, {1, 0}, {2, 0}, {2, 2}, {0, 2}, {0, 0}});
  ASSERT_EQ(p.size(), 5u);
  EXPECT_EQ(polygon_simplicity_problem(p), "");
  EXPECT_TRUE(is_counter_clockwise(p));
  std::reverse(p.begin(), p.end());
  EXPECT_FALSE(is_counter_clockwise(p));
}

TEST(Polygon, NonSimpleShapesAreNamed) {
  EXPECT_NE(polygon_simplicity_problem({{0, 0}, {2, 2}, {2, 0}, {0, 2}}), "");  // bow tie
  EXPECT_NE(polygon_simplicity_problem({{0, 0}, {4, 0}, {4, 4}, {2, 0}, {0, 4}}),
            "");  // vertex on an edge
  EXPECT_NE(polygon_simplicity_problem({{0, 0}, {4, 0}, {4, 4}, {4, 2}, {0, 4}}).find("spike"),
            std::string::npos);
  EXPECT_NE(polygon_simplicity_problem({{0, 0}, {1, 0}, {2, 0}}), "");  // all collinear
  EXPECT_EQ(polygon_simplicity_problem({{0, 0}, {4, 0}, {4, 4}, {2, 1}, {0, 4}}),
            "");  // concave, fine
}

TEST(CSpace, ClearanceZeroBoxIsExact) {
  CSpace cs = make({{box(0, 0, 10, 10), 0}});
  EXPECT_TRUE(cs.segment_is_safe({-1, 0}, {11, 0}));             // along the bottom edge
  EXPECT_TRUE(cs.segment_is_safe({-1, -1}, {11, 11}) == false);  // through the interior
  EXPECT_TRUE(cs.segment_is_safe({-1, 11}, {11, -1}) == false);
  EXPECT_TRUE(cs.segment_is_safe({-5, 5}, {0, 10}));             // ends on a vertex
  EXPECT_TRUE(cs.segment_is_safe({-5, 15}, {5, 5}) == false);    // enters through the vertex (0,10)
  EXPECT_TRUE(cs.segment_is_safe({-10, 20}, {10, 0}) == false);  // corner to corner through inside
  EXPECT_TRUE(cs.segment_is_safe({-10, 10}, {0, 10}));  // collinear with the top edge, touching
  EXPECT_TRUE(cs.segment_is_safe({-1, -1}, {1, 1}) ==
              false);                                 // through the vertex (0,0) into the interior
  EXPECT_TRUE(cs.segment_is_safe({-1, 1}, {1, -1}));  // through the vertex (0,0), tangent
  EXPECT_TRUE(cs.point_is_free({0, 5}));
  EXPECT_FALSE(cs.point_is_free({5, 5}));
  EXPECT_TRUE(cs.segment_is_safe({0, 5}, {-3, 5}));  // starts on the boundary, leaves outward
  EXPECT_FALSE(cs.segment_is_safe({0, 5}, {3, 5}));  // starts on the boundary, goes in
  EXPECT_FALSE(cs.segment_is_safe({2, 2}, {3, 3}));  // wholly inside
}

TEST(CSpace, BothOrientationsGiveTheSameAnswers) {
  std::vector<Point> ccw{{0, 0}, {4, 0}, {4, 4}, {2, 1}, {0, 4}};
  std::vector<Point> cw(ccw.rbegin(), ccw.rend());
  ASSERT_FALSE(is_counter_clockwise(cw));
  CSpace a = make({{ccw, 0.5}}), b = make({{cw, 0.5}});  // the clockwise ring as it is
  int blocked = 0;
  for (double y = -1; y <= 5; y += 0.25) {
    EXPECT_EQ(a.segment_is_safe({-2, y}, {6, y + 0.5}), b.segment_is_safe({-2, y}, {6, y + 0.5}));
    blocked += !b.segment_is_safe({-2, y}, {6, y + 0.5});
  }
  EXPECT_GT(blocked, 10);  // the ring is there, in either orientation
  EXPECT_EQ(a.regions().size(), b.regions().size());
}

TEST(CSpace, SharedEdgeAndSeamOfTwoZeroClearanceBoxes) {
  CSpace cs = make({{box(0, 0, 1, 1), 0}, {box(1, 0, 2, 1), 0}});
  EXPECT_TRUE(
      cs.segment_is_safe({1, -1}, {1, 2}));  // along the seam: touching both, entering neither
  EXPECT_TRUE(cs.segment_is_safe({1, 0}, {1, 1}));
  EXPECT_FALSE(cs.segment_is_safe({0.5, -1}, {1.5, 2}));  // across both
  EXPECT_TRUE(cs.segment_is_safe({1, -1}, {1, 0}));
}

TEST(CSpace, GapOfTwiceTheClearance) {
  const double c = 1.0;
  // Two walls with a gap 2c(1 +- 1e-6) between them: the middle line is passable only when wider.
  for (double factor : {1 + 1e-6, 1 - 1e-6}) {
    double gap = 2 * c * factor;
    CSpace cs = make({{box(-10, -5, 0, 5), c}, {box(gap, -5, gap + 10, 5), c}}, 1.0);
    EXPECT_EQ(cs.segment_is_safe({gap / 2, -20}, {gap / 2, 20}), factor > 1) << factor;
  }
}

TEST(CSpace, OverlappingObstaclesBlockTheirUnion) {
  CSpace cs = make({{box(0, 0, 4, 4), 0}, {box(2, 2, 6, 6), 0}});
  EXPECT_FALSE(cs.segment_is_safe({3, -1}, {3, 7}));
  EXPECT_TRUE(
      cs.segment_is_safe({4, 0}, {6, 2}));  // corner (4,0) of one to corner (6,2) of the other
  EXPECT_FALSE(cs.segment_is_safe({4, 0}, {6, 3}));
  EXPECT_TRUE(cs.segment_is_safe({-1, 5}, {1, 7}));
}

TEST(CSpace, GridOfClearanceZeroBoxes) {
  std::vector<ObstacleShape> grid;
  for (int i = 0; i < 4; ++i)
    for (int j = 0; j < 4; ++j) grid.push_back({box(2 * i, 2 * j, 2 * i + 1, 2 * j + 1), 0});
  CSpace cs = make(grid);
  EXPECT_TRUE(cs.segment_is_safe({-1, 1}, {9, 1}));  // along the top edges of the first row
  EXPECT_TRUE(cs.segment_is_safe({1, -1}, {1, 9}));  // along the right edges of the first column
  EXPECT_TRUE(cs.segment_is_safe({-1, -1}, {8, 8}) ==
              false);  // the diagonal through corners enters (0,0)-(1,1)
  EXPECT_TRUE(cs.segment_is_safe({1, 0}, {2, 1}));  // corner (1,0) to corner (2,1) through the gap
  EXPECT_TRUE(cs.segment_is_safe({1, 1}, {4, 4}) == false);  // crosses box (2,2)-(3,3) diagonally
  EXPECT_TRUE(cs.segment_is_safe({1.5, -1}, {1.5, 9}));      // a free corridor
}

TEST(CSpace, PointAndSegmentObstacles) {
  CSpace cs = make({{{{0, 0}}, 1.0}, {{{10, 0}, {20, 0}}, 1.0}});
  EXPECT_FALSE(cs.segment_is_safe({-5, 0}, {5, 0}));
  EXPECT_FALSE(cs.segment_is_safe({-5, 0.99}, {5, 0.99}));
  EXPECT_TRUE(cs.segment_is_safe({-5, 2}, {5, 2}));
  EXPECT_FALSE(cs.segment_is_safe({15, -5}, {15, 5}));
  EXPECT_FALSE(cs.point_is_free({25 - 4.01, 0}));  // inside the stadium's end cap
  EXPECT_TRUE(cs.segment_is_safe({9, 5}, {21, 5}));
  EXPECT_GE(cs.regions()[0].outer.size(), 16u);  // 22.5 degree segments on a full circle
  CSpace coarse = make({{{{0, 0}}, 1.0}}, 180);
  EXPECT_EQ(coarse.regions()[0].outer.size(), 3u);  // at least three sides
}

TEST(CSpace, RegionContainsTheTrueOffsetExactly) {
  // Conservative: every point closer than c to the obstacle is forbidden.
  std::vector<Point> star{{0, 0}, {6, 2}, {10, 0}, {8, 5}, {10, 10}, {5, 7}, {0, 10}, {2, 5}};
  const double c = 1.25;
  ASSERT_EQ(polygon_simplicity_problem(star), "");
  ASSERT_TRUE(is_counter_clockwise(star));
  for (double arc : {180.0, 45.0, 22.5, 5.0}) {
    CSpace cs = make({{star, c}}, arc);
    Polyline ring = star;
    ring.push_back(star.front());
    int checked = 0;
    for (double x = -2; x <= 12; x += 0.173)
      for (double y = -2; y <= 12; y += 0.191) {
        if (closer_than({x, y}, ring, c)) {
          EXPECT_FALSE(cs.point_is_free({x, y})) << x << " " << y << " arc " << arc;
          ++checked;
        }
      }
    EXPECT_GT(checked, 500);
  }
}

TEST(CSpace, CupWhoseOffsetClosesItsMouthHasAHole) {
  // A cup with a mouth 1 wide and clearance 0.75: the offset closes the mouth, and the cavity
  // deep inside (farther than c from every wall) stays free but enclosed.
  std::vector<Point> cup{{0, 0}, {10, 0}, {10, 10}, {5.5, 10}, {5.5, 9},  {9, 9},
                         {9, 1}, {1, 1},  {1, 9},   {4.5, 9},  {4.5, 10}, {0, 10}};
  CSpace cs = make({{cup, 0.75}});
  ASSERT_EQ(cs.regions().size(), 1u);
  EXPECT_EQ(cs.regions()[0].holes.size(), 1u);
  EXPECT_TRUE(cs.point_is_free({5, 5}));
  EXPECT_FALSE(cs.segment_is_safe({5, 5}, {5, 15}));  // sealed
  CSpace open = make({{cup, 0.25}});
  EXPECT_TRUE(open.regions()[0].holes.empty());
  EXPECT_TRUE(open.segment_is_safe({5, 5}, {5, 15}));
}

// An offset of a few ulps drawn at 0.1 degrees was thousands of vertices on the ulp grid (one
// soak scene spent 32 s searching them). Arcs whose segments can be coarse within 2^-40 of the
// scene magnitude are; every vertex still keeps the clearance and stays within the contract's
// relative 1e-9; arcs at the scene's own scale keep the angle asked for.
TEST(CSpace, ArcsFarBelowTheScenesResolutionHaveFewSegments) {
  const double magnitude = 1e3;
  const Point at{magnitude, 0};
  for (double c : {1e-310, 1e-13, 1e-9, 1.0}) {
    CSpace cs = make({{{at}, c}}, 0.1);
    ASSERT_EQ(cs.regions().size(), 1u);
    const auto& ring = cs.regions()[0].outer;
    if (c <= 1e-9)
      EXPECT_LE(ring.size(), 6u) << c;
    else
      EXPECT_GE(ring.size(), 3600u) << c;  // 360 / 0.1
    for (const Point& v : ring) {
      const double d = std::hypot(v.x - at.x, v.y - at.y);
      EXPECT_GE(d, c) << c;
      EXPECT_LE(d, c / std::cos(0.1 * nanoplan::kPi / 360) + 1e-9 * magnitude) << c;
    }
    EXPECT_FALSE(cs.point_is_free(at));
  }
  std::vector<Point> square = box(0, 0, 2 * magnitude, 2 * magnitude);
  CSpace flat = make({{square, 1e-310}}, 0.1);
  ASSERT_EQ(flat.regions().size(), 1u);
  EXPECT_LE(flat.regions()[0].outer.size(), 4u * 4);
  EXPECT_FALSE(flat.point_is_free({magnitude, magnitude}));
  EXPECT_TRUE(flat.point_is_free({-1e-6 * magnitude, magnitude}));
}

TEST(CSpace, LargeOffsetsAndTinyScales) {
  for (double scale : {1.0, 1e-6}) {
    for (double offset : {0.0, 1e9}) {
      auto tr = [&](double x) { return offset + x * scale; };
      CSpace cs =
          make({{{{tr(0), tr(0)}, {tr(10), tr(0)}, {tr(10), tr(10)}, {tr(0), tr(10)}}, 2 * scale}});
      EXPECT_FALSE(cs.segment_is_safe({tr(-5), tr(5)}, {tr(15), tr(5)})) << scale << " " << offset;
      EXPECT_TRUE(cs.segment_is_safe({tr(-5), tr(-5)}, {tr(-5), tr(15)})) << scale << " " << offset;
      EXPECT_FALSE(cs.segment_is_safe({tr(-1), tr(-5)}, {tr(-1), tr(15)}))
          << scale << " " << offset;
    }
  }
}

TEST(Distance, DisturbsFollowsRuleThree) {
  Polyline path{{0, 0}, {10, 0}};
  EXPECT_TRUE(disturbs({5, 0.5}, path, 1.0));
  EXPECT_FALSE(disturbs({5, 1.0}, path, 1.0));   // exactly at the interference distance
  EXPECT_FALSE(disturbs({-0.5, 0}, path, 1.0));  // a touching neighbour behind the start
  EXPECT_TRUE(disturbs({0.5, 0.1}, path, 1.0));  // ahead of the start: the push comes closer
  EXPECT_TRUE(closer_than({5, 0.999999}, path, 1.0));
  EXPECT_FALSE(closer_than({5, 1}, path, 1.0));
}

TEST(CSpace, PreconditionsAreCheckedWithAMessage) {
  auto error = [](std::vector<ObstacleShape> shapes) -> std::string {
    try {
      CSpace cs(shapes, default_cspace_options());
    } catch (const std::invalid_argument& e) {
      return e.what();
    }
    return "";
  };
  EXPECT_NE(error({{{{0, 0}, {NAN, 1}, {1, 0}}, 1}}).find("obstacle 0: a vertex is not finite"),
            std::string::npos);
  EXPECT_NE(error({{{{0, 0}, {2, 2}, {2, 0}, {0, 2}}, 1}}).find("not simple"), std::string::npos);
  EXPECT_NE(error({{{{0, 0}}, 0}}).find("clearance > 0"), std::string::npos);
  EXPECT_NE(error({{{}, 1}}).find("no vertex"), std::string::npos);
  EXPECT_NE(error({{{{0, 0}}, -1}}).find("clearance"), std::string::npos);
  EXPECT_EQ(error({{{{0, 0}, {0, 0}, {1, 0}, {1, 1}, {0, 0}}, 1}}), "");  // repeats dropped
}
