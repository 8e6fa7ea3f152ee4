#include "control/command_limiter.h"

#include <gtest/gtest.h>

#include <cmath>
#include <limits>
#include <stdexcept>
#include <vector>

namespace conchrc::control {
namespace {

constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();
constexpr double kInf = std::numeric_limits<double>::infinity();

TEST(CommandLimiterTest, ArmJointsAreScaledAsAWholeToTheirSpeedLimit) {
  CommandLimiter limiter;
  std::vector<double> v = {1.2, -0.3, 0.0, 0.6};
  const std::vector<double> q(4, 0.0);
  const std::vector<JointRange> range(4);
  limiter.LimitJointVelocities(v, q, range, 0.01);
  EXPECT_DOUBLE_EQ(v[0], 0.6);    // the largest at the limit
  EXPECT_DOUBLE_EQ(v[1], -0.15);  // the others by the same factor: the direction kept
  EXPECT_EQ(v[2], 0.0);
  EXPECT_DOUBLE_EQ(v[3], 0.3);
  EXPECT_EQ(limiter.counts().scaled, 1);
  // one under the limit is left alone
  std::vector<double> slow = {0.5, -0.59};
  limiter.LimitJointVelocities(slow, {q.data(), 2}, {range.data(), 2}, 0.01);
  EXPECT_EQ(slow, (std::vector<double>{0.5, -0.59}));
  EXPECT_EQ(limiter.counts().scaled, 1);
  // never a ulp above the limit, whatever the factor's rounding
  for (double big = 0.6; big < 10.0; big += 0.0137) {
    std::vector<double> w = {big, -big * 0.999};
    limiter.LimitJointVelocities(w, {q.data(), 2}, {range.data(), 2}, 0.01);
    EXPECT_LE(std::abs(w[0]), 0.6);
    EXPECT_LE(std::abs(w[1]), 0.6);
  }
}

TEST(CommandLimiterTest, AJointStopsAtTheEdgeOfItsRange) {
  CommandLimiter limiter;
  const std::vector<JointRange> range = {{-1.0, 1.0}, {-1.0, 1.0}, {-1.0, 1.0}, {-1.0, 1.0}};
  // at the upper edge moving out; 2 mm from it at 0.5 rad/s over 10 ms (would cross by 3 mm);
  // beyond the lower edge moving further out; beyond it moving back in (allowed)
  const std::vector<double> q = {1.0, 0.998, -1.01, -1.01};
  std::vector<double> v = {0.3, 0.5, -0.2, 0.2};
  limiter.LimitJointVelocities(v, q, range, 0.01);
  EXPECT_EQ(v[0], 0.0);
  EXPECT_NEAR(v[1], 0.2, 1e-9);  // reaches the edge at the end of the period
  EXPECT_EQ(v[2], 0.0);
  EXPECT_EQ(v[3], 0.2);
  EXPECT_EQ(limiter.counts().range_stops, 3);
}

TEST(CommandLimiterTest, NaNOrInfinityIsNeverSent) {
  CommandLimiter limiter;
  const std::vector<double> q(3, 0.0);
  const std::vector<JointRange> range(3);
  for (const double bad : {kNaN, kInf, -kInf}) {
    std::vector<double> v = {0.1, bad, 0.2};
    limiter.LimitJointVelocities(v, q, range, 0.01);
    EXPECT_EQ(v, (std::vector<double>{0.0, 0.0, 0.0}));
    double vx = 0.1, vy = bad, wz = 0.1;
    limiter.LimitBaseTwist(&vx, &vy, &wz);
    EXPECT_EQ(vx, 0.0);
    EXPECT_EQ(vy, 0.0);
    EXPECT_EQ(wz, 0.0);
    EXPECT_EQ(limiter.LimitPosition(bad, {0.0, 0.02}, 0.01), 0.01);
  }
  // a NaN measured position is as bad as a NaN command
  std::vector<double> v = {0.1, 0.1, 0.1};
  const std::vector<double> nan_q = {0.0, kNaN, 0.0};
  limiter.LimitJointVelocities(v, nan_q, range, 0.01);
  EXPECT_EQ(v, (std::vector<double>{0.0, 0.0, 0.0}));
  EXPECT_EQ(limiter.counts().non_finite, 10);
}

TEST(CommandLimiterTest, TheBaseKeepsItsPlanarAndYawLimits) {
  CommandLimiter limiter;
  double vx = 0.6, vy = 0.8, wz = 0.1;  // 1 m/s planar
  limiter.LimitBaseTwist(&vx, &vy, &wz);
  EXPECT_LE(std::hypot(vx, vy), 0.4);
  EXPECT_NEAR(std::hypot(vx, vy), 0.4, 1e-12);
  EXPECT_NEAR(vy / vx, 0.8 / 0.6, 1e-12);
  EXPECT_NEAR(wz, 0.04, 1e-12);
  vx = 0.1, vy = 0.0, wz = -0.9;
  limiter.LimitBaseTwist(&vx, &vy, &wz);
  EXPECT_DOUBLE_EQ(wz, -0.3);
  EXPECT_NEAR(vx, 0.1 / 3, 1e-12);
  vx = 0.2, vy = 0.1, wz = 0.2;
  limiter.LimitBaseTwist(&vx, &vy, &wz);
  EXPECT_EQ(vx, 0.2);
  EXPECT_EQ(limiter.counts().scaled, 2);
}

TEST(CommandLimiterTest, PositionsAreClampedIntoTheirRange) {
  CommandLimiter limiter;
  EXPECT_EQ(limiter.LimitPosition(0.03, {0.0, 0.020833}, 0.0), 0.020833);
  EXPECT_EQ(limiter.LimitPosition(-0.01, {0.0, 0.020833}, 0.0), 0.0);
  EXPECT_EQ(limiter.LimitPosition(0.01, {0.0, 0.020833}, 0.0), 0.01);
  EXPECT_EQ(limiter.counts().position_clamps, 2);
}

TEST(CommandLimiterTest, LimitsMustBePositive) {
  EXPECT_THROW(CommandLimiter({0.0, 0.4, 0.3}), std::invalid_argument);
  EXPECT_THROW(CommandLimiter({0.6, kNaN, 0.3}), std::invalid_argument);
  EXPECT_THROW(CommandLimiter({0.6, 0.4, -1.0}), std::invalid_argument);
}

}  // namespace
}  // namespace conchrc::control
