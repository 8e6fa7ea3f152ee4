#include "control/stall_detector.h"

#include <gtest/gtest.h>

namespace conchrc::control {
namespace {

TEST(StallDetectorTest, AnErrorThatKeepsShrinkingNeverStalls) {
  StallDetector stall;
  stall.Restart();
  double error = 1.0;
  for (double t = 0.0; t < 10.0; t += 0.01) {
    EXPECT_FALSE(stall.Stalled(t, error, 2.0)) << "t = " << t;
    error *= 0.995;  // shrinks by 1 % every 0.02 s
  }
}

TEST(StallDetectorTest, AnErrorStuckAtOneValueStallsAfterTheStallTime) {
  StallDetector stall;
  stall.Restart();
  EXPECT_FALSE(stall.Stalled(1.0, 0.5, 2.0));
  EXPECT_FALSE(stall.Stalled(3.0, 0.5, 2.0));  // exactly the stall time: not yet
  EXPECT_TRUE(stall.Stalled(3.01, 0.5, 2.0));
}

TEST(StallDetectorTest, ImprovementsSmallerThanOnePercentAreNotProgress) {
  StallDetector stall;
  stall.Restart();
  double error = 1.0;
  bool stalled = false;
  for (double t = 0.0; t < 3.0 && !stalled; t += 0.1) {
    stalled = stall.Stalled(t, error, 1.0);
    error -= 0.0005;  // 0.05 % per tick: 1 % would take 2 s, longer than the stall time
  }
  EXPECT_TRUE(stalled);
}

TEST(StallDetectorTest, RestartStartsTheClockAgainFromTheNextError) {
  StallDetector stall;
  stall.Restart();
  EXPECT_FALSE(stall.Stalled(0.0, 0.2, 1.0));
  EXPECT_TRUE(stall.Stalled(1.5, 0.2, 1.0));
  stall.Restart();  // a new goal with a larger error is not measured against the old best
  EXPECT_FALSE(stall.Stalled(1.6, 0.9, 1.0));
  EXPECT_FALSE(stall.Stalled(2.5, 0.9, 1.0));
  EXPECT_TRUE(stall.Stalled(2.7, 0.9, 1.0));
}

}  // namespace
}  // namespace conchrc::control
