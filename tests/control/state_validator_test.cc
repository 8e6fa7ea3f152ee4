#include "control/state_validator.h"

#include <gtest/gtest.h>

#include <limits>
#include <stdexcept>
#include <string>
#include <vector>

namespace conchrc::control {
namespace {

constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();

struct Message {
  double stamp = 1.0;
  std::vector<std::string> names = {"left_s0", "torso_t0", "left_s1"};
  std::vector<double> positions = {0.1, 0.0, 0.2};
  std::vector<double> velocities = {0.0, 0.0, 0.0};
  std::vector<double> efforts;
  JointStateView view() const { return {stamp, names, positions, velocities, efforts}; }
};

StateValidator Validator() { return StateValidator({"left_s1", "left_s0"}, {"torso_t0"}, 0.1); }

TEST(StateValidatorTest, AcceptsAWellFormedMessageAndMapsItsEntries) {
  StateValidator validator = Validator();
  const Message m;
  ASSERT_EQ(validator.Check(m.view(), 1.05), StateRejection::kNone);
  const std::vector<int> indices(validator.indices().begin(), validator.indices().end());
  EXPECT_EQ(indices, (std::vector<int>{1, StateValidator::kIgnored, 0}));
  EXPECT_EQ(validator.accepted(), 1);
  EXPECT_EQ(validator.rejected_total(), 0);
}

TEST(StateValidatorTest, RejectsAndCountsEachKindOfMalformedMessage) {
  StateValidator validator = Validator();
  Message wrong_length;
  wrong_length.positions.pop_back();
  Message wrong_velocities;
  wrong_velocities.velocities = {0.0};
  Message wrong_efforts;
  wrong_efforts.efforts = {0.0, 0.0};
  Message unknown;
  unknown.names[0] = "right_s0";
  Message duplicate;
  duplicate.names[2] = "left_s0";
  Message nan_position;
  nan_position.positions[1] = kNaN;  // even an ignored joint's NaN: the message is suspect
  Message nan_velocity;
  nan_velocity.velocities[0] = std::numeric_limits<double>::infinity();
  Message nan_stamp;
  nan_stamp.stamp = kNaN;
  Message stale;
  stale.stamp = 0.8;
  Message future;
  future.stamp = 1.3;
  EXPECT_EQ(validator.Check(wrong_length.view(), 1.0), StateRejection::kWrongLength);
  EXPECT_EQ(validator.Check(wrong_velocities.view(), 1.0), StateRejection::kWrongLength);
  EXPECT_EQ(validator.Check(wrong_efforts.view(), 1.0), StateRejection::kWrongLength);
  EXPECT_EQ(validator.Check(unknown.view(), 1.0), StateRejection::kUnknownJoint);
  EXPECT_EQ(validator.Check(duplicate.view(), 1.0), StateRejection::kDuplicateJoint);
  EXPECT_EQ(validator.Check(nan_position.view(), 1.0), StateRejection::kNonFinite);
  EXPECT_EQ(validator.Check(nan_velocity.view(), 1.0), StateRejection::kNonFinite);
  EXPECT_EQ(validator.Check(nan_stamp.view(), 1.0), StateRejection::kNonFinite);
  EXPECT_EQ(validator.Check(stale.view(), 1.0), StateRejection::kStale);
  EXPECT_EQ(validator.Check(future.view(), 1.0), StateRejection::kStale);
  EXPECT_EQ(validator.rejected(StateRejection::kWrongLength), 3);
  EXPECT_EQ(validator.rejected(StateRejection::kUnknownJoint), 1);
  EXPECT_EQ(validator.rejected(StateRejection::kDuplicateJoint), 1);
  EXPECT_EQ(validator.rejected(StateRejection::kNonFinite), 3);
  EXPECT_EQ(validator.rejected(StateRejection::kStale), 2);
  EXPECT_EQ(validator.rejected_total(), 10);
  EXPECT_EQ(validator.accepted(), 0);
  EXPECT_TRUE(validator.indices().empty());  // nothing of a rejected message is usable
  EXPECT_EQ(ToString(StateRejection::kUnknownJoint), "unknown_joint");
}

TEST(StateValidatorTest, AMessageWithoutVelocitiesIsWellFormed) {
  StateValidator validator = Validator();
  Message m;
  m.velocities.clear();
  EXPECT_EQ(validator.Check(m.view(), 1.0), StateRejection::kNone);
}

TEST(StateValidatorTest, ANameGivenTwiceInTheConfigurationIsRefused) {
  EXPECT_THROW(StateValidator({"a", "a"}, {}, 0.1), std::invalid_argument);
  EXPECT_THROW(StateValidator({"a"}, {"a"}, 0.1), std::invalid_argument);
  EXPECT_THROW(StateValidator({"a"}, {}, 0.0), std::invalid_argument);
}

}  // namespace
}  // namespace conchrc::control
