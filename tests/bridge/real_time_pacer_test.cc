// serve-ros's pacing (bridge/real_time_pacer.h): simulated time at the real-time factor, slower
// after a hold-up, never a burst to make it up.
#include "bridge/real_time_pacer.h"

#include <gtest/gtest.h>

namespace conchrc::bridge {
namespace {

TEST(RealTimePacerTest, AheadOfTheFactorItSleepsTheDifference) {
  RealTimePacer pacer(2.0);
  EXPECT_DOUBLE_EQ(pacer.Wait(1.0, 0.2), 0.3);  // 1 s simulated is due at 0.5 s wall
  EXPECT_DOUBLE_EQ(pacer.Wait(1.0, 0.5), 0.0);
  EXPECT_DOUBLE_EQ(pacer.behind(), 0.0);
}

// A step held up 0.5 s of wall time (a render): the twin makes up max_catch_up of it and goes on
// at the factor from there, so simulated time never runs ahead of wall time by more than that.
TEST(RealTimePacerTest, AHoldUpIsNotMadeUpWithABurstOfSimulatedTime) {
  constexpr double kStep = 0.002, kCatchUp = 0.01;
  RealTimePacer pacer(1.0, kCatchUp);
  double simulated = 0.0, wall = 0.0;
  for (int i = 0; i < 100; ++i) {  // keeping up: each step sleeps to its time
    simulated += kStep;
    wall += pacer.Wait(simulated, wall);
    EXPECT_NEAR(wall, simulated, 1e-12);
  }
  wall += 0.5;  // held up
  simulated += kStep;
  EXPECT_EQ(pacer.Wait(simulated, wall), 0.0);
  EXPECT_NEAR(pacer.behind(), 0.5 - kStep - kCatchUp, 1e-12);
  // The steps after it take (almost) no wall time: at most kCatchUp of simulated time goes by
  // before the pacer sleeps again, then it paces at the factor.
  const double resumed_simulated = simulated, resumed_wall = wall;
  int fast = 0;
  for (int i = 0; i < 1000; ++i) {
    simulated += kStep;
    const double wait = pacer.Wait(simulated, wall);
    if (wait == 0.0) ++fast;
    wall += wait + 1e-5;  // each step costs 10 us
    EXPECT_LE(simulated - resumed_simulated, wall - resumed_wall + kCatchUp + 1e-9);
  }
  EXPECT_LE(fast, static_cast<int>(kCatchUp / kStep) + 1);
  EXPECT_NEAR(simulated - resumed_simulated, wall - resumed_wall + kCatchUp, kStep);
}

}  // namespace
}  // namespace conchrc::bridge
