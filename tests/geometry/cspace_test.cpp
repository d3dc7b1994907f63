#include <nanoplan/geometry/cspace.hpp>

#include <gtest/gtest.h>

using namespace nanoplan::geometry;

TEST(CSpace, SquareBlocksCrossingSegment) {
  CSpace cs({{{{0, 0}, {10, 0}, {10, 10}, {0, 10}}, 2.0}}, default_cspace_options());
  EXPECT_FALSE(cs.segment_is_safe({-5, 5}, {15, 5}));
  EXPECT_TRUE(cs.segment_is_safe({-5, -5}, {-5, 15}));
}
