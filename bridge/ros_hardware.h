// The real robots' transport for control::MirrorHardware over ROS 1 (issue 14): the robots'
// state topics in (validated, then mirrored), the limited commands out, at the control rate.
//
// In: Baxter's /robot/joint_states and the youBot's joint_states (sensor_msgs/JointState), the
// youBot's odom (nav_msgs/Odometry), one geometry_msgs/PoseStamped per tracked body (motion
// capture), each checked by bridge/state_intake.h before it reaches the mirror, and the
// operator's confirmation after a watchdog stop (std_msgs/Bool true on `confirm_topic`).
// Out (MirrorHardware's frames, unless dry-run): baxter_core_msgs/JointCommand in velocity mode
// per limb, EndEffectorCommand "go" with the gripper position in percent (when it changes), the
// youBot's brics_actuator JointVelocities (unit "s^-1 rad") and gripper JointPositions (unit "m"),
// and cmd_vel (geometry_msgs/Twist). A stop frame is zero velocity on every limb and the base.
//
// All callbacks run inside RosNode::Spin on the loop's thread.
#ifndef CONCHRC_BRIDGE_ROS_HARDWARE_H_
#define CONCHRC_BRIDGE_ROS_HARDWARE_H_

#include <mujoco/mujoco.h>

#include <optional>
#include <string>
#include <vector>

#include "bridge/bridge_config.h"
#include "bridge/ros_messages.h"
#include "bridge/ros_node.h"
#include "bridge/state_intake.h"
#include "control/mirror_hardware.h"
#include "control/state_validator.h"

namespace conchrc::bridge {

// The state intake's counts (bridge/state_intake.h) and the command side's.
struct RosHardwareCounts : StateIntakeCounts {
  long long frames = 0;     // command frames handed over by the mirror
  long long published = 0;  // command messages published (0 with dry_run)
  long long confirmations = 0;
  // frames on the state and confirmation topics whose bytes were not a message (dropped
  // before the intake, bridge/ros_wire.h)
  long long malformed = 0;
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
  void SetTime(double now);
  // [s] the ROS time of the mirror's zero: every message stamp is taken as stamp - origin on
  // the mirror's clock (0, the default: the mirror runs on ROS time itself).
  void SetClockOrigin(double origin);

  // The intake's counts are zero before Connect.
  RosHardwareCounts counts() const;
  // Only after Connect.
  const control::StateValidator& baxter_validator() const {
    return intake_->validator(StateSource::kBaxter);
  }
  const control::StateValidator& youbot_validator() const {
    return intake_->validator(StateSource::kYoubot);
  }
  // The intake's rejections and the malformed frames.
  long long rejected_total() const;

 private:
  RosNode& node_;
  BridgeConfig config_;
  bool dry_run_;
  control::MirrorHardware* mirror_ = nullptr;
  double now_ = 0.0;
  double origin_ = 0.0;
  std::optional<StateIntake> intake_;  // from Connect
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
