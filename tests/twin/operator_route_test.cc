// Routing around the table: straight when clear, around a corner when the line crosses the
// rectangle, and no leg of the route enters it.
#include "twin/operator_route.h"

#include <gtest/gtest.h>

namespace conchrc::twin {
namespace {

const Eigen::Vector2d kLo(0.4, -0.8), kHi(1.3, 0.8);

TEST(OperatorRouteTest, StraightWhenTheLineIsClear) {
  const std::vector<Eigen::Vector2d> path =
      RoutePath(Eigen::Vector2d(1.5, -1.0), Eigen::Vector2d(1.5, 1.0), kLo, kHi);
  ASSERT_EQ(path.size(), 1u);
  EXPECT_TRUE(path.back().isApprox(Eigen::Vector2d(1.5, 1.0)));
  EXPECT_FALSE(SegmentHitsBox(Eigen::Vector2d(1.5, -1.0), Eigen::Vector2d(1.5, 1.0), kLo, kHi));
  EXPECT_TRUE(SegmentHitsBox(Eigen::Vector2d(1.5, 0.0), Eigen::Vector2d(0.0, 0.0), kLo, kHi));
}

TEST(OperatorRouteTest, AroundTheRectangleWithNoLegInsideIt) {
  const Eigen::Vector2d a(1.5, 0.0), b(0.2, 0.0);  // across the table
  const std::vector<Eigen::Vector2d> path = RoutePath(a, b, kLo, kHi);
  ASSERT_GE(path.size(), 2u);
  EXPECT_TRUE(path.back().isApprox(b));
  Eigen::Vector2d here = a;
  double length = 0.0;
  for (const Eigen::Vector2d& p : path) {
    EXPECT_FALSE(SegmentHitsBox(here, p, kLo, kHi)) << p.transpose();
    length += (p - here).norm();
    here = p;
  }
  // via the two corners of one long side: about 0.2 + 0.85 + 0.95 + 0.85 + 0.2 m
  EXPECT_LT(length, 3.3);
}

TEST(OperatorRouteTest, AnEmptyRectangleIsNoObstacle) {
  const std::vector<Eigen::Vector2d> path = RoutePath(Eigen::Vector2d(0, 0), Eigen::Vector2d(2, 0),
                                                      Eigen::Vector2d(1, 1), Eigen::Vector2d(1, 1));
  ASSERT_EQ(path.size(), 1u);
}

}  // namespace
}  // namespace conchrc::twin
