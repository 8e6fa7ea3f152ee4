// The bridge configuration: the shipped file for the paper's cell, defaults, and every kind of
// bad input named with file, line and key.
#include "bridge/bridge_config.h"

#include <gtest/gtest.h>

#include <stdexcept>
#include <string>

namespace conchrc::bridge {
namespace {

// The message of the BridgeConfigError that parsing `text` throws ("" if none).
std::string ErrorOf(const std::string& text) {
  try {
    ParseBridgeConfig(text, "bridge.yaml");
  } catch (const BridgeConfigError& error) {
    // a std::invalid_argument: the CLI's exit code 2
    const std::invalid_argument& as_bad_input = error;
    return as_bad_input.what();
  }
  return "";
}

TEST(BridgeConfigTest, ShippedFileIsThePapersCellWithTheRealTopics) {
  const BridgeConfig config = LoadBridgeConfig(DefaultBridgeConfigPath(CONCHRC_MODELS_DIR));
  EXPECT_DOUBLE_EQ(config.limits.arm_joint_velocity, 0.6);
  EXPECT_DOUBLE_EQ(config.limits.base_linear_velocity, 0.4);
  EXPECT_DOUBLE_EQ(config.limits.base_angular_velocity, 0.3);
  EXPECT_DOUBLE_EQ(config.watchdog_age, 0.1);
  EXPECT_DOUBLE_EQ(config.control_rate, 100.0);
  EXPECT_EQ(config.baxter.left_joint_command, "/robot/limb/left/joint_command");
  EXPECT_EQ(config.baxter.joint_states, "/robot/joint_states");
  EXPECT_EQ(config.baxter.head_camera, "/cameras/head_camera/image");
  EXPECT_EQ(config.baxter.gripper_id, 65538u);
  EXPECT_EQ(config.baxter.enable, "/robot/set_super_enable");
  EXPECT_EQ(config.baxter.state, "/robot/state");
  EXPECT_DOUBLE_EQ(config.baxter.enable_timeout, DefaultBridgeConfig().baxter.enable_timeout);
  EXPECT_EQ(config.youbot.cmd_vel, "cmd_vel");
  EXPECT_EQ(config.youbot.arm_velocity_command, "arm_1/arm_controller/velocity_command");
  EXPECT_EQ(config.youbot.velocity_unit, "s^-1 rad");
  ASSERT_EQ(config.baxter.joints.size(), 19u);
  EXPECT_EQ(config.baxter.joints[0].twin, "left_s0");
  EXPECT_EQ(config.baxter.joints[0].robot, "left_s0");
  EXPECT_GT(config.baxter.joints[0].line, 0);
  ASSERT_EQ(config.youbot.joints.size(), 7u);
  EXPECT_EQ(config.motion_capture.bodies.size(), 6u);
  // the file spells out the defaults
  const BridgeConfig defaults = DefaultBridgeConfig();
  ASSERT_EQ(defaults.baxter.joints.size(), config.baxter.joints.size());
  for (std::size_t i = 0; i < defaults.baxter.joints.size(); ++i) {
    EXPECT_EQ(defaults.baxter.joints[i].twin, config.baxter.joints[i].twin);
  }
  EXPECT_EQ(defaults.motion_capture.topic_prefix, config.motion_capture.topic_prefix);
}

TEST(BridgeConfigTest, EmptyFileGivesTheDefaults) {
  const BridgeConfig config = ParseBridgeConfig("", "empty.yaml");
  EXPECT_EQ(config.source, "empty.yaml");
  EXPECT_DOUBLE_EQ(config.real_time_factor, 1.0);
  EXPECT_EQ(config.youbot.joints.size(), 7u);
  EXPECT_EQ(config.operator_imu.topic, "/watch/imu");
}

TEST(BridgeConfigTest, MappingsKeepFileOrderAndLines) {
  const BridgeConfig config = ParseBridgeConfig(
      "youbot:\n  joints:\n    arm_joint_2: a2\n    arm_joint_1: a1\n", "bridge.yaml");
  ASSERT_EQ(config.youbot.joints.size(), 2u);
  EXPECT_EQ(config.youbot.joints[0].twin, "arm_joint_2");
  EXPECT_EQ(config.youbot.joints[0].robot, "a2");
  EXPECT_EQ(config.youbot.joints[0].line, 3);
  EXPECT_EQ(config.youbot.joints[1].line, 4);
}

TEST(BridgeConfigTest, ErrorsNameFileLineKeyAndWhatWasExpected) {
  EXPECT_EQ(ErrorOf("control_rate: 100\nwatchdog: 0.1\n"),
            "bridge.yaml:2: watchdog: unknown key (expected one of: baxter, clock_rate, "
            "command_timeout, control_rate, divergence_bound, divergence_time, "
            "joint_state_rate, limits, motion_capture, operator_imu, real_time_factor, "
            "watchdog_age, youbot)");
  EXPECT_EQ(ErrorOf("control_rate: 100\ncontrol_rate: 50\n"),
            "bridge.yaml:2: control_rate: duplicate key (first at line 1)");
  EXPECT_EQ(ErrorOf("limits:\n  arm_joint_velocity: 0\n"),
            "bridge.yaml:2: limits.arm_joint_velocity: expected a number in (0, 10]");
  EXPECT_EQ(ErrorOf("limits:\n  base_linear_velocity: .nan\n"),
            "bridge.yaml:2: limits.base_linear_velocity: expected a number in (0, 5]");
  EXPECT_EQ(ErrorOf("watchdog_age: fast\n"), "bridge.yaml:1: watchdog_age: expected a number");
  EXPECT_EQ(ErrorOf("baxter:\n  joint_states: robot//joint_states\n"),
            "bridge.yaml:2: baxter.joint_states: expected a ROS topic name (letters, digits, "
            "'_', '/', '~'; starting with a letter, '/' or '~'; no '//' and no trailing '/'), "
            "got 'robot//joint_states'");
  EXPECT_EQ(ErrorOf("baxter:\n  joints:\n    left_s0: s0\n    left_s1: s0\n"),
            "bridge.yaml:4: baxter.joints.left_s1: expected each robot joint once, 's0' is "
            "given twice");
  EXPECT_EQ(ErrorOf("youbot:\n  joints:\n    arm_joint_1: a\n    arm_joint_1: b\n"),
            "bridge.yaml:4: youbot.joints.arm_joint_1: duplicate key (first at line 3)");
  EXPECT_EQ(ErrorOf("youbot:\n  joints: [arm_joint_1]\n"),
            "bridge.yaml:2: youbot.joints: expected a non-empty mapping of twin joint -> robot "
            "joint names");
  EXPECT_EQ(ErrorOf("youbot:\n  joints:\n    arm_joint_1: [a]\n"),
            "bridge.yaml:3: youbot.joints.arm_joint_1: expected a robot joint name");
  EXPECT_EQ(ErrorOf("youbot:\n  velocity: 1\n").substr(0, 43),
            "bridge.yaml:2: youbot.velocity: unknown key");
  EXPECT_EQ(ErrorOf("baxter: 3\n"), "bridge.yaml:1: baxter: expected a mapping");
  EXPECT_EQ(ErrorOf("baxter:\n  gripper_id: 4294967296\n"),
            "bridge.yaml:2: baxter.gripper_id: expected an unsigned 32-bit integer");
  EXPECT_EQ(ErrorOf("baxter:\n  enable_timeout: 0\n"),
            "bridge.yaml:2: baxter.enable_timeout: expected a number in (0, 600]");
  EXPECT_EQ(ErrorOf("baxter:\n  state: robot/state/\n").substr(0, 56),
            "bridge.yaml:2: baxter.state: expected a ROS topic name (");
  EXPECT_EQ(ErrorOf("baxter:\n  camera_width: 8\n"),
            "bridge.yaml:2: baxter.camera_width: expected an integer in [16, 4096]");
  EXPECT_EQ(ErrorOf("motion_capture:\n  bodies:\n    a/b: object_0\n"),
            "bridge.yaml:3: motion_capture.bodies.a/b: expected a body name usable in a topic "
            "(letters, digits, '_')");
  EXPECT_EQ(ErrorOf("motion_capture:\n  topic_suffix: /pose\n"),
            "bridge.yaml:2: motion_capture.topic_suffix: expected a relative name (the part "
            "after the body's name)");
  EXPECT_EQ(ErrorOf("control_rate: [1\n").substr(0, 29), "bridge.yaml:2: not valid YAML");
}

TEST(BridgeConfigTest, FilesThatAreNotRegularAreRefused) {
  EXPECT_THROW(LoadBridgeConfig("/dev/zero"), BridgeConfigError);
  EXPECT_THROW(LoadBridgeConfig("/nonexistent/bridge.yaml"), BridgeConfigError);
  try {
    LoadBridgeConfig("/nonexistent/bridge.yaml");
  } catch (const BridgeConfigError& error) {
    EXPECT_EQ(std::string(error.what()).rfind("/nonexistent/bridge.yaml: cannot open", 0), 0u)
        << error.what();
  }
}

TEST(BridgeConfigTest, RosNames) {
  EXPECT_TRUE(IsValidRosName("cmd_vel"));
  EXPECT_TRUE(IsValidRosName("/robot/limb/left/joint_command"));
  EXPECT_TRUE(IsValidRosName("~private"));
  EXPECT_TRUE(IsValidRosName("/"));
  EXPECT_FALSE(IsValidRosName(""));
  EXPECT_FALSE(IsValidRosName("1abc"));
  EXPECT_FALSE(IsValidRosName("a//b"));
  EXPECT_FALSE(IsValidRosName("a/"));
  EXPECT_FALSE(IsValidRosName("a b"));
  EXPECT_FALSE(IsValidRosName("a~b"));
}

}  // namespace
}  // namespace conchrc::bridge
