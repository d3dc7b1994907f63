// The generator against brute force: its rejection sampling finds the points near a candidate
// through cells (generate.cpp, SpacedPoints), and every pair of the points it keeps apart must
// still be at least the gap apart, as comparing with every point gives.
#include <nanoplan/scenes/generate.hpp>

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <limits>
#include <string>
#include <vector>

using namespace nanoplan;

namespace {

// The least distance between two of `points`, and between a point of `points` and one of
// `others` (infinity when there are none), by every pair.
double least_gap(const std::vector<Point>& points, const std::vector<Point>& others) {
  double least = std::numeric_limits<double>::infinity();
  for (std::size_t i = 0; i < points.size(); ++i) {
    for (std::size_t j = i + 1; j < points.size(); ++j)
      least = std::min(least, std::hypot(points[i].x - points[j].x, points[i].y - points[j].y));
    for (const Point& q : others)
      least = std::min(least, std::hypot(points[i].x - q.x, points[i].y - q.y));
  }
  return least;
}

struct Sites {
  std::vector<Point> objects, destinations;
};

Sites sites_of(const Scene& s) {
  Sites out;
  for (const Object& o : s.objects) out.objects.push_back(o.at);
  for (const Destination& d : s.destinations) out.destinations.push_back(d.at);
  return out;
}

}  // namespace

// Crowded scenes (small sides, so that many pairs come near the gap, across cell borders too):
// objects 3 radii apart (2 for discs), destinations so too, and a lattice's objects that far off
// its targets; at two radii and two seeds.
TEST(Generate, ScatteredPointsKeepTheirGapByBruteForce) {
  struct Case {
    const char* layout;
    double side;        // of the scene, in radii
    double gap_radii;   // the gap the layout keeps, in radii
    bool off_targets;   // objects kept off the destinations too
    bool destinations;  // destinations scattered, so kept apart
  };
  const Case cases[] = {{"uniform", 100, 3, false, true},
                        {"lattice", 110, 3, true, false},
                        {"cups", 90, 3, false, true},
                        {"corridor", 120, 3, false, true},
                        {"discs", 0, 2, false, true}};
  std::size_t near_pairs = 0;  // pairs within 1.1 gaps: the check is not vacuous
  for (const Case& c : cases)
    for (const double radius : {2.0, 0.75})
      for (const std::uint64_t seed : {1u, 2u}) {
        GenerateOptions o;
        o.layout = c.layout, o.objects = 300, o.seed = seed, o.radius = radius;
        o.size = c.side * radius;
        if (std::string(c.layout) == "discs") o.density = 0.3;
        SCOPED_TRACE(std::string(c.layout) + " radius " + std::to_string(radius) + " seed " +
                     std::to_string(seed));
        const Sites s = sites_of(generate_scene(o));
        const double gap = c.gap_radii * radius;
        EXPECT_GE(least_gap(s.objects, c.off_targets ? s.destinations : std::vector<Point>{}), gap);
        if (c.destinations) {
          EXPECT_GE(least_gap(s.destinations, {}), gap);
        }
        for (std::size_t i = 0; i < s.objects.size(); ++i)
          for (std::size_t j = i + 1; j < s.objects.size(); ++j)
            near_pairs += std::hypot(s.objects[i].x - s.objects[j].x,
                                     s.objects[i].y - s.objects[j].y) < 1.1 * gap;
      }
  EXPECT_GT(near_pairs, 1000u);
}

// Same options, same scene; another seed, another scene.
TEST(Generate, SameSeedGivesTheSameScene) {
  for (const char* layout : {"uniform", "lattice", "cups", "corridor", "discs"}) {
    GenerateOptions o;
    o.layout = layout, o.objects = 200, o.seed = 5;
    const Sites a = sites_of(generate_scene(o)), b = sites_of(generate_scene(o));
    o.seed = 6;
    const Sites c = sites_of(generate_scene(o));
    auto same = [](const Sites& x, const Sites& y) {
      auto eq = [](const std::vector<Point>& p, const std::vector<Point>& q) {
        return p.size() == q.size() &&
               std::equal(p.begin(), p.end(), q.begin(),
                          [](const Point& u, const Point& v) { return u.x == v.x && u.y == v.y; });
      };
      return eq(x.objects, y.objects) && eq(x.destinations, y.destinations);
    };
    EXPECT_TRUE(same(a, b)) << layout;
    EXPECT_FALSE(same(a, c)) << layout;
  }
}
