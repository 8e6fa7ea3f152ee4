// The real robots' transport for control::MirrorHardware over ROS 1 (issue 14): the robots'
// state topics in (validated, then mirrored), the limited commands out, at the control rate.
//
// In: Baxter's /robot/joint_states and the youBot's joint_states (sensor_msgs/JointState,
// checked by control::StateValidator against the bridge file's joint maps: wrong lengths,
// unknown names, NaN, stale stamps are rejected and counted, never mirrored), the youBot's odom
// (nav_msgs/Odometry: its pose and twist must be finite and fresh, else rejected and counted),
// one geometry_msgs/PoseStamped per tracked body (motion capture), and the operator's
// confirmation after a watchdog stop (std_msgs/Bool true on `confirm_topic`).
// Out (MirrorHardware's frames, unless dry-run): baxter_core_msgs/JointCommand in velocity mode
// per limb, EndEffectorCommand "go" with the gripper position in percent (when it changes), the
// youBot's brics_actuator JointVelocities (unit "s^-1 rad") and gripper JointPositions (unit "m"),
// and cmd_vel (geometry_msgs/Twist). A stop frame is zero velocity on every limb and the base.
//
// Frames: motion-capture poses are in the twin's world frame. Odometry is relative to where
// the base started (a real youBot's odom, and serve-ros's): its origin is the base's pose in the
// twin's home configuration. All callbacks run inside RosNode::Spin on the loop's thread.
#ifndef CONCHRC_BRIDGE_ROS_HARDWARE_H_
#define CONCHRC_BRIDGE_ROS_HARDWARE_H_

#include <mujoco/mujoco.h>

#include <memory>
#include <string>
#include <vector>

#include "bridge/bridge_config.h"
#include "bridge/ros_messages.h"
#include "bridge/ros_node.h"
#include "control/execution_manager.h"
#include "control/mirror_hardware.h"
#include "control/state_validator.h"

namespace conchrc::bridge {

// The mirror's configuration from the bridge file: the execution manager's command groups, the
// paper's limits as the file gives them, the watchdog age, the divergence bound and time, the
// tracked bodies that are free bodies of `model` (the objects; the boxes stand fixed in the twin)
// and Baxter's head pan as an extra measured joint.
control::MirrorConfig MirrorConfigFromBridge(const BridgeConfig& bridge,
                                             const control::ControllerNames& names,
                                             const mjModel& model);

struct RosHardwareCounts {
  long long joint_states = 0;  // accepted JointState messages (both robots)
  long long odometry = 0;
  long long poses = 0;
  long long rejected_odometry = 0;
  long long rejected_poses = 0;
  long long frames = 0;     // command frames handed over by the mirror
  long long published = 0;  // command messages published (0 with dry_run)
  long long confirmations = 0;
};

class RosHardware final : public control::CommandSink {
 public:
  // Advertises the command topics (none with `dry_run`) and the confirmation topic's
  // subscription. `node` must outlive this. Connect before the first cycle.
  RosHardware(RosNode& node, const BridgeConfig& config, bool dry_run,
              std::string confirm_topic = "/conchrc/confirm");

  // Subscribes the state topics into `mirror` (which must outlive this), its joints and bodies
  // resolved through the bridge file's maps; `home` (kinematics current) gives the odometry's
  // origin. Throws BridgeConfigError naming a mapped joint the mirror does not know.
  void Connect(control::MirrorHardware* mirror, const mjModel& model, const mjData& home);

  // control::CommandSink
  void Send(const control::CommandFrame& frame) override;

  // The clock the mirror runs on (set each cycle by the caller): stamps are checked against it.
  void SetTime(double now) { now_ = now; }
  // [s] the ROS time of the mirror's zero: every message stamp is taken as stamp - origin on
  // the mirror's clock (0, the default: the mirror runs on ROS time itself).
  void SetClockOrigin(double origin) { origin_ = origin; }

  const RosHardwareCounts& counts() const { return counts_; }
  const control::StateValidator& baxter_validator() const { return *baxter_validator_; }
  const control::StateValidator& youbot_validator() const { return *youbot_validator_; }
  long long rejected_total() const;

 private:
  struct RobotJoints {
    std::vector<std::string> robot;  // names in the robot's messages, validator order
    std::vector<int> mirror;         // the mirror's joint index of each
  };
  void OnJointState(const JointStateMsg& message, control::StateValidator* validator,
                    const RobotJoints& joints);
  void OnOdometry(const OdometryMsg& message);

  RosNode& node_;
  BridgeConfig config_;
  bool dry_run_;
  control::MirrorHardware* mirror_ = nullptr;
  double now_ = 0.0;
  double origin_ = 0.0;
  double odom_origin_[3] = {0.0, 0.0, 0.0};  // world x, y, yaw of the odometry's zero
  RobotJoints baxter_, youbot_;
  std::unique_ptr<control::StateValidator> baxter_validator_, youbot_validator_;
  // per mirror command group: the robot's joint names (JointCommand names, joint_uri)
  std::vector<std::vector<std::string>> group_names_;
  Publisher<JointCommandMsg> left_arm_, right_arm_;
  Publisher<EndEffectorCommandMsg> left_gripper_, right_gripper_;
  Publisher<JointVelocitiesMsg> youbot_arm_;
  Publisher<JointPositionsMsg> youbot_gripper_;
  Publisher<TwistMsg> cmd_vel_;
  std::vector<Subscription> subscriptions_;
  RosHardwareCounts counts_;
  std::uint32_t gripper_sequence_ = 0;
  double last_gripper_[2] = {-1.0, -1.0};  // percent last sent, left and right (< 0: none)
};

}  // namespace conchrc::bridge

#endif  // CONCHRC_BRIDGE_ROS_HARDWARE_H_
