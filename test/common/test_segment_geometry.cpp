#include "marsupial_explorer/common/segment_geometry.h"
#include "marsupial_explorer/common/types.h"

#include <gtest/gtest.h>

namespace me {
namespace {

TEST(SegmentGeometry, ProjectsInsideAndClampsToTheEnds) {
  const Vec3d a(0, 0, 0), b(2, 0, 0);
  EXPECT_DOUBLE_EQ(segmentParameter(Vec3d(0.5, 1, 0), a, b), 0.25);
  EXPECT_TRUE(closestOnSegment(Vec3d(0.5, 1, 3), a, b).isApprox(Vec3d(0.5, 0, 0)));
  EXPECT_DOUBLE_EQ(segmentParameter(Vec3d(-3, 1, 0), a, b), 0.0);
  EXPECT_DOUBLE_EQ(segmentParameter(Vec3d(5, -1, 0), a, b), 1.0);
  EXPECT_TRUE(closestOnSegment(Vec3d(5, -1, 0), a, b).isApprox(b));
}

TEST(SegmentGeometry, WorksIn2dAndOnADegenerateSegment) {
  EXPECT_TRUE(closestOnSegment(Vec2d(1, 1), Vec2d(0, 0), Vec2d(2, 2)).isApprox(Vec2d(1, 1)));
  EXPECT_TRUE(closestOnSegment(Vec2d(0, 2), Vec2d(0, 0), Vec2d(2, 2)).isApprox(Vec2d(1, 1)));
  const Vec3d p(1, 2, 3);
  EXPECT_DOUBLE_EQ(segmentParameter(Vec3d(4, 4, 4), p, p), 0.0);
  EXPECT_TRUE(closestOnSegment(Vec3d(4, 4, 4), p, p).isApprox(p));
  EXPECT_TRUE(closestOnSegment(Vec2f(1, 0), Vec2f(0, 0), Vec2f(0, 1)).isApprox(Vec2f(0, 0)));
}

}  // namespace
}  // namespace me
