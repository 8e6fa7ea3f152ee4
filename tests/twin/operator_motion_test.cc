// The operator's motion profiles: minimum jerk starts and ends at rest and is symmetric; the
// walk's trapezoid covers its length in the duration it states, never faster than its speed.
#include "twin/operator_motion.h"

#include <gtest/gtest.h>

#include <cmath>

namespace conchrc::twin {
namespace {

TEST(OperatorMotionTest, MinimumJerkStartsAndEndsAtRest) {
  EXPECT_DOUBLE_EQ(MinJerk(0.0), 0.0);
  EXPECT_DOUBLE_EQ(MinJerk(1.0), 1.0);
  EXPECT_DOUBLE_EQ(MinJerk(0.5), 0.5);
  EXPECT_DOUBLE_EQ(MinJerkRate(0.0), 0.0);
  EXPECT_DOUBLE_EQ(MinJerkRate(1.0), 0.0);
  EXPECT_DOUBLE_EQ(MinJerkRate(0.5), 1.875);  // the peak: 15/8 of the mean rate
  for (double u = 0.05; u < 1.0; u += 0.05) {
    EXPECT_NEAR(MinJerk(u) + MinJerk(1.0 - u), 1.0, 1e-12);
    const double h = 1e-6;
    EXPECT_NEAR((MinJerk(u + h) - MinJerk(u - h)) / (2 * h), MinJerkRate(u), 1e-6);
  }
}

TEST(OperatorMotionTest, WrapToNearKeepsWithinHalfATurn) {
  EXPECT_NEAR(WrapToNear(3.0 * kPi, 0.0), kPi, 1e-12);
  EXPECT_NEAR(WrapToNear(-0.5 * kPi, 1.5 * kPi), 1.5 * kPi, 1e-12);
  EXPECT_NEAR(WrapToNear(0.1, 2.0 * kPi), 0.1 + 2.0 * kPi, 1e-12);
}

TEST(OperatorMotionTest, TrapezoidCoversItsLengthInItsDuration) {
  for (const double length : {0.05, 0.4, 1.0, 3.0}) {
    const double speed = 1.3, acceleration = 1.5;
    const double total = TrapezoidDuration(length, speed, acceleration);
    double s = 0.0, v = 0.0;
    TrapezoidAt(total, length, speed, acceleration, &s, &v);
    EXPECT_NEAR(s, length, 1e-12);
    EXPECT_NEAR(v, 0.0, 1e-12);
    double previous = 0.0;
    for (double t = 0.0; t <= total; t += total / 50) {
      TrapezoidAt(t, length, speed, acceleration, &s, &v);
      EXPECT_LE(v, speed + 1e-12);
      EXPECT_GE(s, previous - 1e-12);
      previous = s;
    }
  }
  // long enough to cruise: length / speed plus the time lost speeding up and slowing down
  EXPECT_NEAR(TrapezoidDuration(3.0, 1.0, 0.5), 3.0 + 2.0, 1e-12);
  // too short to reach the speed: a triangle
  EXPECT_NEAR(TrapezoidDuration(0.5, 1.0, 0.5), 2.0, 1e-12);
}

}  // namespace
}  // namespace conchrc::twin
