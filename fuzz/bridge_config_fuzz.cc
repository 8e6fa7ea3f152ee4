// Fuzz target: the bridge configuration (bridge/bridge_config.h), parsed as LoadBridgeConfig
// parses a file. Seeds: fuzz/corpus/bridge_config (the shipped models/bridge/paper_cell.yaml and
// variants of its sections).
//
// Beyond the bad-input contract (accept, or reject with std::invalid_argument), an accepted file
// must hold what the bridge relies on without checking again: every topic a valid ROS name, every
// rate, age and limit in its documented range (NaN is in none), and every joint and body mapping
// one to one.
#include <cstddef>
#include <cstdint>
#include <cstdlib>
#include <initializer_list>
#include <set>
#include <string>
#include <vector>

#include "bridge/bridge_config.h"
#include "fuzz/fuzz_input.h"

namespace {

using conchrc::bridge::BridgeConfig;

// A broken promise of an accepted file is a finding, like a crash.
void Require(bool promise) {
  if (!promise) std::abort();
}

void RequireTopics(std::initializer_list<const std::string*> topics) {
  for (const std::string* topic : topics) Require(conchrc::bridge::IsValidRosName(*topic));
}

void RequireIn(double value, double high) { Require(value > 0.0 && value <= high); }

// Both sides of every mapping unique: a twin joint driven twice, or a robot joint read into two
// twin joints, would be a silent conflict on the real cell.
template <typename Mapping>
void RequireOneToOne(const std::vector<Mapping>& mappings, std::string Mapping::*from,
                     std::string Mapping::*to) {
  std::set<std::string> froms;
  std::set<std::string> tos;
  for (const Mapping& mapping : mappings) {
    Require(!(mapping.*from).empty() && !(mapping.*to).empty());
    Require(froms.insert(mapping.*from).second);
    Require(tos.insert(mapping.*to).second);
  }
}

void RequireWhatTheBridgeAssumes(const BridgeConfig& config) {
  const auto& baxter = config.baxter;
  RequireTopics({&baxter.left_joint_command, &baxter.right_joint_command, &baxter.joint_states,
                 &baxter.left_gripper_command, &baxter.right_gripper_command,
                 &baxter.left_gripper_state, &baxter.right_gripper_state, &baxter.head_pan,
                 &baxter.head_camera, &baxter.enable});
  RequireOneToOne(baxter.joints, &conchrc::bridge::JointMapping::twin,
                  &conchrc::bridge::JointMapping::robot);
  Require(baxter.camera_width >= 16 && baxter.camera_width <= 4096);
  Require(baxter.camera_height >= 16 && baxter.camera_height <= 4096);
  RequireIn(baxter.camera_rate, 100.0);

  const auto& youbot = config.youbot;
  RequireTopics({&youbot.cmd_vel, &youbot.odom, &youbot.joint_states, &youbot.arm_position_command,
                 &youbot.arm_velocity_command, &youbot.gripper_position_command, &youbot.odom_frame,
                 &youbot.base_frame});
  RequireOneToOne(youbot.joints, &conchrc::bridge::JointMapping::twin,
                  &conchrc::bridge::JointMapping::robot);
  RequireIn(youbot.gripper_max, 0.1);

  RequireIn(config.limits.arm_joint_velocity, 10.0);
  RequireIn(config.limits.base_linear_velocity, 5.0);
  RequireIn(config.limits.base_angular_velocity, 10.0);
  RequireIn(config.limits.head_pan_velocity, 10.0);

  const auto& mocap = config.motion_capture;
  RequireTopics({&mocap.topic_prefix, &mocap.topic_suffix, &mocap.frame_id,
                 &config.operator_imu.topic, &config.operator_imu.frame_id});
  Require(mocap.topic_suffix[0] != '/' && mocap.topic_suffix[0] != '~');
  RequireIn(mocap.rate, 1000.0);
  RequireOneToOne(mocap.bodies, &conchrc::bridge::BodyMapping::mocap,
                  &conchrc::bridge::BodyMapping::twin);
  for (const auto& body : mocap.bodies) {
    // the body's name becomes one component of its topic
    Require(body.mocap.find('/') == std::string::npos && body.mocap[0] != '~');
  }

  RequireIn(config.control_rate, 1000.0);
  RequireIn(config.joint_state_rate, 1000.0);
  RequireIn(config.real_time_factor, 100.0);
  RequireIn(config.clock_rate, 1000.0);
  RequireIn(config.watchdog_age, 10.0);
  RequireIn(config.command_timeout, 10.0);
  RequireIn(config.divergence_bound, 10.0);
  Require(config.divergence_time >= 0.0 && config.divergence_time <= 60.0);
}

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  CONCHRC_FUZZ_REJECTS_BAD_INPUT({
    RequireWhatTheBridgeAssumes(
        conchrc::bridge::ParseBridgeConfig(conchrc::fuzz::AsText(data, size), "fuzz_bridge.yaml"));
  });
  return 0;
}
