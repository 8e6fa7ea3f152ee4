// The decision between gesture models on constructed distances: relative distances put models
// of different spreads on one scale, the clearly nearer of two accepting models wins, a near-tie
// within the margin is no decision, and a model that does not accept never wins.
#include "perception/gesture_decision.h"

#include <gtest/gtest.h>

#include <cmath>
#include <limits>
#include <stdexcept>
#include <vector>

namespace conchrc::perception {
namespace {

// A model whose only property the decision reads is its threshold.
GestureModel ModelWithThreshold(const char* name, double threshold) {
  GmmComponent c;
  c.weight = 1.0;
  c.mean = Eigen::Vector4d(0.5, 0.0, 0.0, 1.0);
  c.covariance = Eigen::Vector4d(0.1, 0.01, 0.01, 0.01).asDiagonal();
  return GestureModel(name, LowPassConfig{}, 8, Gmm({c}), Gmm({c}), threshold);
}

class GestureDecisionTest : public ::testing::Test {
 protected:
  // a tight model (threshold 1) and a broad one (threshold 4): the broad one is near to much
  std::vector<GestureModel> models_{ModelWithThreshold("stand_up", 1.0),
                                    ModelWithThreshold("get_up", 4.0)};
};

TEST_F(GestureDecisionTest, BothUnderThresholdTheClearlyNearerWins) {
  // relative distances 0.5 and 0.9: both accept, stand_up is clearly nearer
  GestureDecisionConfig relative;
  relative.margin = 0.1;
  GestureDecision d = DecideGesture(models_, {0.5, 3.6}, relative);
  ASSERT_TRUE(d.model.has_value());
  EXPECT_EQ(*d.model, 0u);
  EXPECT_EQ(d.runner_up, 1u);
  EXPECT_FALSE(d.ambiguous);
}

TEST_F(GestureDecisionTest, RelativeDistancesPutModelsOfDifferentSpreadsOnOneScale) {
  // raw 0.8 against 2.0: stand_up is nearer in raw distance, but its window is 0.8 of its
  // threshold while get_up's is 0.5 of its own: relative, get_up wins
  GestureDecision d = DecideGesture(models_, {0.8, 2.0}, GestureDecisionConfig{});
  ASSERT_TRUE(d.model.has_value());
  EXPECT_EQ(*d.model, 1u);
  GestureDecisionConfig raw;
  raw.relative = false;
  d = DecideGesture(models_, {0.8, 2.0}, raw);
  ASSERT_TRUE(d.model.has_value());
  EXPECT_EQ(*d.model, 0u);
}

// raw distances without a margin are the rule before issue 17: the nearest model under its own
// threshold, even when a model that rejects the window is nearer in raw distance
TEST_F(GestureDecisionTest, RawWithoutAMarginIsTheNearestAcceptingModel) {
  GestureDecisionConfig raw;
  raw.relative = false;
  const GestureDecision d = DecideGesture(models_, {2.0, 2.1}, raw);  // stand_up rejects (> 1)
  ASSERT_TRUE(d.model.has_value());
  EXPECT_EQ(*d.model, 1u);
  EXPECT_EQ(d.runner_up, 0u);
}

TEST_F(GestureDecisionTest, ANearTieWithinTheMarginIsNoDecision) {
  GestureDecisionConfig config;
  config.margin = 0.1;
  // r = 0.60 and 0.64: within 10 %
  GestureDecision d = DecideGesture(models_, {0.60, 2.56}, config);
  EXPECT_FALSE(d.model.has_value());
  EXPECT_TRUE(d.ambiguous);
  // r = 0.60 and 0.67: more than 10 % apart, the nearer wins
  d = DecideGesture(models_, {0.60, 2.68}, config);
  ASSERT_TRUE(d.model.has_value());
  EXPECT_EQ(*d.model, 0u);
  // margin 0 (the default): the nearest wins however close
  d = DecideGesture(models_, {0.60, 2.56}, GestureDecisionConfig{});
  ASSERT_TRUE(d.model.has_value());
  EXPECT_EQ(*d.model, 0u);
}

TEST_F(GestureDecisionTest, TheRunnerUpCountsEvenAboveItsThreshold) {
  // stand_up accepts (r 0.95), get_up does not (r 1.02) but is as near: a window between the two
  // is not stand_up's with confidence
  GestureDecisionConfig config;
  config.margin = 0.1;
  const GestureDecision d = DecideGesture(models_, {0.95, 4.08}, config);
  EXPECT_FALSE(d.model.has_value());
  EXPECT_TRUE(d.ambiguous);
}

TEST_F(GestureDecisionTest, NoModelUnderItsThresholdIsNoDecision) {
  const GestureDecision d = DecideGesture(models_, {1.5, 9.0}, GestureDecisionConfig{});
  EXPECT_FALSE(d.model.has_value());
  EXPECT_FALSE(d.ambiguous);
}

TEST_F(GestureDecisionTest, ModelsWithoutADistanceNeitherAcceptNorCompete) {
  const double nan = std::numeric_limits<double>::quiet_NaN();
  GestureDecision d = DecideGesture(models_, {nan, 2.0}, GestureDecisionConfig{});
  ASSERT_TRUE(d.model.has_value());
  EXPECT_EQ(*d.model, 1u);
  EXPECT_FALSE(d.runner_up.has_value());
  d = DecideGesture(models_, {nan, nan}, GestureDecisionConfig{});
  EXPECT_FALSE(d.model.has_value());
}

TEST(GestureDecision, ANegativeOrInfiniteMarginIsRefused) {
  GestureDecisionConfig config;
  config.margin = -0.1;
  EXPECT_THROW(ValidateDecisionConfig(config), std::invalid_argument);
  config.margin = std::numeric_limits<double>::infinity();
  EXPECT_THROW(ValidateDecisionConfig(config), std::invalid_argument);
  config.margin = 0.0;
  EXPECT_NO_THROW(ValidateDecisionConfig(config));
}

}  // namespace
}  // namespace conchrc::perception
