// The generated robot messages carry the MD5 sums the robots' drivers check on connection: the
// headers gencpp generated at build time against genmsg's sums computed from the same .msg files
// (bridge/msg_md5.py, also at build time), and both against the sums the real definitions have.
#include <baxter_core_msgs/AssemblyState.h>
#include <baxter_core_msgs/EndEffectorCommand.h>
#include <baxter_core_msgs/EndEffectorState.h>
#include <baxter_core_msgs/HeadPanCommand.h>
#include <baxter_core_msgs/JointCommand.h>
#include <brics_actuator/JointPositions.h>
#include <brics_actuator/JointValue.h>
#include <brics_actuator/JointVelocities.h>
#include <brics_actuator/Poison.h>
#include <gtest/gtest.h>

#include <fstream>
#include <map>
#include <sstream>
#include <string>

namespace {

// "package/Name md5" per line.
std::map<std::string, std::string> ReadGenmsgSums() {
  std::ifstream file(CONCHRC_MSG_MD5_FILE);
  EXPECT_TRUE(file) << CONCHRC_MSG_MD5_FILE;
  std::map<std::string, std::string> sums;
  std::string name, md5;
  while (file >> name >> md5) sums[name] = md5;
  return sums;
}

// The real definitions' sums (robot-facts.md, "ROS 1 message definitions the bridge must
// generate": computed there with Debian's python3-genmsg; brics_actuator/JointPositions also
// matches public generated code).
const std::map<std::string, std::string>& RobotSums() {
  static const std::map<std::string, std::string> sums = {
      {"baxter_core_msgs/JointCommand", "19bfec8434dd568ab3c633d187c36f2e"},
      {"baxter_core_msgs/EndEffectorCommand", "c003234e90416f2ca02ac7837c42cbb7"},
      {"baxter_core_msgs/EndEffectorState", "ade777f069d738595bc19e246b8ec7a0"},
      {"baxter_core_msgs/HeadPanCommand", "23b8a3f4b7ee9de7099d029e57660a8c"},
      // baxter_common's generated code for AssemblyState (with `ready`) carries this sum
      {"baxter_core_msgs/AssemblyState", "356d9dd237ce73b2667da9235f541933"},
      {"brics_actuator/Poison", "b16420a6fd4cc18f64b776ee10e98bb0"},
      {"brics_actuator/JointValue", "c8dad5a006889ad7de711a684999f0c6"},
      {"brics_actuator/JointPositions", "2b7638f5c85f5257bef140a00cd0eec3"},
      {"brics_actuator/JointVelocities", "9786afc900be50b3ba4113fcb65c9363"},
  };
  return sums;
}

template <typename Message>
void ExpectSums(const std::map<std::string, std::string>& genmsg) {
  const std::string name = ros::message_traits::DataType<Message>::value();
  const std::string header = ros::message_traits::MD5Sum<Message>::value();
  ASSERT_TRUE(genmsg.count(name)) << name << " missing from " << CONCHRC_MSG_MD5_FILE;
  EXPECT_EQ(header, genmsg.at(name)) << name << ": generated header vs genmsg";
  EXPECT_EQ(header, RobotSums().at(name)) << name << ": generated header vs the robot's";
}

TEST(MsgChecksumTest, GeneratedHeadersCarryGenmsgAndTheRobotsSums) {
  const std::map<std::string, std::string> genmsg = ReadGenmsgSums();
  // every definition the project carries is one the robots define, and the other way round
  EXPECT_EQ(genmsg.size(), RobotSums().size());
  ExpectSums<baxter_core_msgs::JointCommand>(genmsg);
  ExpectSums<baxter_core_msgs::EndEffectorCommand>(genmsg);
  ExpectSums<baxter_core_msgs::EndEffectorState>(genmsg);
  ExpectSums<baxter_core_msgs::HeadPanCommand>(genmsg);
  ExpectSums<baxter_core_msgs::AssemblyState>(genmsg);
  ExpectSums<brics_actuator::Poison>(genmsg);
  ExpectSums<brics_actuator::JointValue>(genmsg);
  ExpectSums<brics_actuator::JointPositions>(genmsg);
  ExpectSums<brics_actuator::JointVelocities>(genmsg);
}

TEST(MsgChecksumTest, ConstantsAreTheDriversValues) {
  EXPECT_EQ(baxter_core_msgs::JointCommand::POSITION_MODE, 1);
  EXPECT_EQ(baxter_core_msgs::JointCommand::VELOCITY_MODE, 2);
  EXPECT_EQ(baxter_core_msgs::JointCommand::TORQUE_MODE, 3);
  EXPECT_EQ(baxter_core_msgs::JointCommand::RAW_POSITION_MODE, 4);
  EXPECT_EQ(baxter_core_msgs::EndEffectorCommand::CMD_GO, "go");
  EXPECT_EQ(baxter_core_msgs::EndEffectorCommand::CMD_GRIP, "grip");
  EXPECT_EQ(baxter_core_msgs::EndEffectorCommand::CMD_RELEASE, "release");
  EXPECT_EQ(baxter_core_msgs::EndEffectorState::STATE_TRUE, 1);
  EXPECT_FLOAT_EQ(baxter_core_msgs::EndEffectorState::POSITION_OPEN, 100.0f);
  EXPECT_EQ(baxter_core_msgs::HeadPanCommand::REQUEST_PAN_ENABLE, 1);
}

// A message serialises and reads back through roscpp's serialisation (what goes on the wire).
TEST(MsgChecksumTest, JointVelocitiesRoundTripThroughRosSerialization) {
  brics_actuator::JointVelocities message;
  message.poisonStamp.originator = "conchrc";
  brics_actuator::JointValue value;
  value.joint_uri = "arm_joint_3";
  value.unit = "s^-1 rad";
  value.value = -0.25;
  value.timeStamp = ros::Time(12, 500);
  message.velocities.push_back(value);
  const uint32_t size = ros::serialization::serializationLength(message);
  std::vector<uint8_t> buffer(size);
  ros::serialization::OStream out(buffer.data(), size);
  ros::serialization::serialize(out, message);
  brics_actuator::JointVelocities back;
  ros::serialization::IStream in(buffer.data(), size);
  ros::serialization::deserialize(in, back);
  ASSERT_EQ(back.velocities.size(), 1u);
  EXPECT_EQ(back.poisonStamp.originator, "conchrc");
  EXPECT_EQ(back.velocities[0].joint_uri, "arm_joint_3");
  EXPECT_EQ(back.velocities[0].unit, "s^-1 rad");
  EXPECT_DOUBLE_EQ(back.velocities[0].value, -0.25);
  EXPECT_EQ(back.velocities[0].timeStamp, ros::Time(12, 500));
}

}  // namespace
