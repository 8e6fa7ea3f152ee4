#include "control/divergence_monitor.h"

#include <gtest/gtest.h>

#include <optional>
#include <stdexcept>

namespace conchrc::control {
namespace {

TEST(DivergenceMonitorTest, AnErrorAboveTheBoundForTheHoldTimeIsOneEventThenOneWhenItEnds) {
  DivergenceMonitor monitor({"s0", "s1"}, {0.05, 0.5});
  double t = 0.0;
  // joint 0 follows its prediction; joint 1 stays 0.1 behind from t = 1
  for (int i = 0; i < 300; ++i, t += 0.01) {
    const double predicted = 0.001 * i;
    monitor.Predict(0, predicted);
    monitor.Predict(1, predicted);
    monitor.Measure(0, predicted + 0.01, t);
    monitor.Measure(1, t >= 1.0 && t < 2.5 ? predicted - 0.1 : predicted, t);
  }
  const std::optional<DivergenceEvent> start = monitor.Poll();
  ASSERT_TRUE(start.has_value());
  EXPECT_TRUE(start->started);
  EXPECT_EQ(start->joint, 1);
  EXPECT_NEAR(start->since, 1.0, 0.011);
  EXPECT_NEAR(start->time, 1.5, 0.011);
  EXPECT_NEAR(start->error, 0.1, 1e-9);
  const std::optional<DivergenceEvent> end = monitor.Poll();
  ASSERT_TRUE(end.has_value());
  EXPECT_FALSE(end->started);
  EXPECT_NEAR(end->time, 2.5, 0.011);
  EXPECT_FALSE(monitor.Poll().has_value());
  EXPECT_EQ(monitor.diverged_count(), 0);
  EXPECT_EQ(monitor.comparisons(), 600);
}

TEST(DivergenceMonitorTest, ShortExcursionsAndUnpredictedMeasurementsAreNoEvents) {
  DivergenceMonitor monitor({"s0"}, {0.05, 0.5});
  for (int i = 0; i < 100; ++i) {
    monitor.Predict(0, 0.0);
    // 0.3 s above, 0.1 s under, again and again: never 0.5 s without a break
    monitor.Measure(0, i % 4 == 3 ? 0.0 : 0.2, i * 0.1);
  }
  EXPECT_FALSE(monitor.Poll().has_value());
  monitor.Measure(0, 9.0, 20.0);  // no prediction: not compared
  monitor.Predict(0, 0.0);
  monitor.Forget();
  monitor.Measure(0, 9.0, 20.1);
  EXPECT_EQ(monitor.comparisons(), 100);
}

TEST(DivergenceMonitorTest, ZeroHoldReportsAtOnce) {
  DivergenceMonitor monitor({"s0"}, {0.05, 0.0});
  monitor.Predict(0, 0.0);
  monitor.Measure(0, 0.06, 1.0);
  EXPECT_TRUE(monitor.diverged(0));
  EXPECT_TRUE(monitor.Poll().has_value());
}

TEST(DivergenceMonitorTest, BadOptionsAreRefused) {
  EXPECT_THROW(DivergenceMonitor({"a"}, {0.0, 0.5}), std::invalid_argument);
  EXPECT_THROW(DivergenceMonitor({"a"}, {0.05, -1.0}), std::invalid_argument);
}

}  // namespace
}  // namespace conchrc::control
