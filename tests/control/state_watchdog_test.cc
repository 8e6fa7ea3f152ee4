#include "control/state_watchdog.h"

#include <gtest/gtest.h>

#include <limits>
#include <stdexcept>

namespace conchrc::control {
namespace {

TEST(StateWatchdogTest, RunsOnceEverySourceIsFreshAndTripsWhenOneIsOlderThanMaxAge) {
  StateWatchdog dog({"baxter", "youbot"});
  EXPECT_EQ(dog.Update(0.0), WatchdogState::kWaiting);
  dog.Stamp(0, 0.0);
  EXPECT_EQ(dog.Update(0.01), WatchdogState::kWaiting);  // youbot never heard
  EXPECT_EQ(dog.stale_source(), 1);
  dog.Stamp(1, 0.01);
  EXPECT_EQ(dog.Update(0.02), WatchdogState::kRunning);  // no confirmation at start
  EXPECT_TRUE(dog.running());
  // exactly max_age old is still fresh; a hair older is not
  EXPECT_EQ(dog.Update(0.1), WatchdogState::kRunning);
  EXPECT_EQ(dog.Update(0.1001), WatchdogState::kTripped);
  EXPECT_EQ(dog.stale_source(), 0);
  EXPECT_NEAR(dog.stale_age(), 0.1001, 1e-12);
  EXPECT_EQ(dog.trips(), 1);
}

TEST(StateWatchdogTest, ResumesOnlyWhenFreshAndConfirmed) {
  StateWatchdog dog({"robot"});
  dog.Stamp(0, 0.0);
  ASSERT_EQ(dog.Update(0.0), WatchdogState::kRunning);
  ASSERT_EQ(dog.Update(0.5), WatchdogState::kTripped);
  EXPECT_FALSE(dog.Confirm());  // still stale: refused, not remembered
  EXPECT_EQ(dog.refused_confirmations(), 1);
  dog.Stamp(0, 0.6);
  EXPECT_EQ(dog.Update(0.6), WatchdogState::kAwaitingConfirm);
  EXPECT_FALSE(dog.running());
  EXPECT_EQ(dog.Update(0.65), WatchdogState::kAwaitingConfirm);  // fresh alone is not enough
  EXPECT_TRUE(dog.Confirm());
  EXPECT_TRUE(dog.running());
  EXPECT_FALSE(dog.Confirm());  // nothing to confirm: not a refusal either
  EXPECT_EQ(dog.refused_confirmations(), 1);
}

TEST(StateWatchdogTest, GoingStaleWhileAwaitingConfirmationTripsAgain) {
  StateWatchdog dog({"robot"});
  dog.Stamp(0, 0.0);
  dog.Update(0.0);
  dog.Update(1.0);
  dog.Stamp(0, 1.0);
  ASSERT_EQ(dog.Update(1.0), WatchdogState::kAwaitingConfirm);
  EXPECT_EQ(dog.Update(2.0), WatchdogState::kTripped);
  EXPECT_FALSE(dog.Confirm());
  EXPECT_EQ(dog.trips(), 1);  // one trip: it never ran in between
}

TEST(StateWatchdogTest, OlderOrNonFiniteStampsAndNaNClocksDoNotMakeAnythingFresh) {
  StateWatchdog dog({"robot"});
  dog.Stamp(0, 1.0);
  dog.Stamp(0, 0.5);  // older: ignored
  dog.Stamp(0, std::numeric_limits<double>::quiet_NaN());
  EXPECT_EQ(dog.Update(1.05), WatchdogState::kRunning);
  EXPECT_EQ(dog.Update(std::numeric_limits<double>::quiet_NaN()), WatchdogState::kTripped);
}

TEST(StateWatchdogTest, AStartThatNeedsConfirmationWaitsForIt) {
  StateWatchdog dog({"robot"}, {0.1, /*start_needs_confirmation=*/true});
  EXPECT_FALSE(dog.Confirm());  // nothing fresh yet
  dog.Stamp(0, 0.0);
  EXPECT_EQ(dog.Update(0.0), WatchdogState::kWaiting);
  EXPECT_TRUE(dog.Confirm());
  EXPECT_TRUE(dog.running());
}

TEST(StateWatchdogTest, BadOptionsAreRefused) {
  EXPECT_THROW(StateWatchdog({}, {}), std::invalid_argument);
  EXPECT_THROW(StateWatchdog({"a"}, {0.0, false}), std::invalid_argument);
  EXPECT_THROW(StateWatchdog({"a"}, {std::numeric_limits<double>::infinity(), false}),
               std::invalid_argument);
}

}  // namespace
}  // namespace conchrc::control
