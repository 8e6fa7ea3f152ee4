#include "bridge/ros_hardware.h"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <map>
#include <utility>

namespace conchrc::bridge {
namespace {

// The mirror's command group names (control::MirrorConfigFor).
constexpr const char* kLeftArm = "baxter_left_arm";
constexpr const char* kRightArm = "baxter_right_arm";
constexpr const char* kLeftGripper = "baxter_left_gripper";
constexpr const char* kRightGripper = "baxter_right_gripper";
constexpr const char* kYoubotArm = "youbot_arm";
constexpr const char* kYoubotGripper = "youbot_gripper";
constexpr const char* kYoubotBase = "youbot_base";

// Baxter's electric gripper: finger travel [m] (robot-facts.md) behind its 0..100 % position.
constexpr double kBaxterFingerTravel = 0.020833;

}  // namespace

RosHardware::RosHardware(RosNode& node, const BridgeConfig& config, bool dry_run,
                         std::string confirm_topic)
    : node_(node), config_(config), dry_run_(dry_run) {
  if (!dry_run_) {
    left_arm_ = node_.Advertise<JointCommandMsg>(config_.baxter.left_joint_command, 1);
    right_arm_ = node_.Advertise<JointCommandMsg>(config_.baxter.right_joint_command, 1);
    left_gripper_ = node_.Advertise<EndEffectorCommandMsg>(config_.baxter.left_gripper_command, 10);
    right_gripper_ =
        node_.Advertise<EndEffectorCommandMsg>(config_.baxter.right_gripper_command, 10);
    youbot_arm_ = node_.Advertise<JointVelocitiesMsg>(config_.youbot.arm_velocity_command, 1);
    youbot_gripper_ =
        node_.Advertise<JointPositionsMsg>(config_.youbot.gripper_position_command, 10);
    cmd_vel_ = node_.Advertise<TwistMsg>(config_.youbot.cmd_vel, 1);
  }
  subscriptions_.push_back(node_.Subscribe<BoolMsg>(confirm_topic, 10, [this](const BoolMsg& m) {
    if (m.data && mirror_ != nullptr && mirror_->Confirm()) ++counts_.confirmations;
  }));
}

void RosHardware::Connect(control::MirrorHardware* mirror, const mjModel& model,
                          const mjData& home) {
  mirror_ = mirror;
  intake_.emplace(config_, mirror, model, home);
  intake_->SetTime(now_);
  intake_->SetClockOrigin(origin_);
  // the robots' names of each command group's joints, in the group's order
  std::map<std::string, std::string> robot_name;
  for (const auto* joints : {&config_.baxter.joints, &config_.youbot.joints}) {
    for (const JointMapping& joint : *joints) robot_name[joint.twin] = joint.robot;
  }
  for (const control::CommandGroupConfig& group : mirror->config().groups) {
    std::vector<std::string> names;
    for (const std::string& actuator : group.actuators) {
      const int a = mj_name2id(&model, mjOBJ_ACTUATOR, actuator.c_str());
      const char* joint =
          a >= 0 ? mj_id2name(&model, mjOBJ_JOINT, model.actuator_trnid[2 * a]) : nullptr;
      const auto found = joint ? robot_name.find(joint) : robot_name.end();
      names.push_back(found != robot_name.end() ? found->second : (joint ? joint : actuator));
    }
    group_names_.push_back(std::move(names));
  }
  subscriptions_.push_back(node_.Subscribe<JointStateMsg>(
      config_.baxter.joint_states, 10,
      [this](const JointStateMsg& m) { intake_->OnJointState(StateSource::kBaxter, m); }));
  subscriptions_.push_back(node_.Subscribe<JointStateMsg>(
      config_.youbot.joint_states, 10,
      [this](const JointStateMsg& m) { intake_->OnJointState(StateSource::kYoubot, m); }));
  subscriptions_.push_back(node_.Subscribe<OdometryMsg>(
      config_.youbot.odom, 10, [this](const OdometryMsg& m) { intake_->OnOdometry(m); }));
  for (const BodyMapping& body : config_.motion_capture.bodies) {
    const int index = mirror->body_index(body.twin);
    if (index < 0) continue;  // not mirrored (a box fixed in the twin)
    const std::string topic = config_.motion_capture.topic_prefix + "/" + body.mocap + "/" +
                              config_.motion_capture.topic_suffix;
    subscriptions_.push_back(node_.Subscribe<PoseStampedMsg>(
        topic, 10, [this, index](const PoseStampedMsg& m) { intake_->OnPose(index, m); }));
  }
}

void RosHardware::SetTime(double now) {
  now_ = now;
  if (intake_) intake_->SetTime(now);
}

void RosHardware::SetClockOrigin(double origin) {
  origin_ = origin;
  if (intake_) intake_->SetClockOrigin(origin);
}

RosHardwareCounts RosHardware::counts() const {
  RosHardwareCounts counts = counts_;
  if (intake_) static_cast<StateIntakeCounts&>(counts) = intake_->counts();
  for (const Subscription& subscription : subscriptions_) {
    counts.malformed += subscription.malformed();
  }
  return counts;
}

long long RosHardware::rejected_total() const {
  return (intake_ ? intake_->rejected_total() : 0) + counts().malformed;
}

void RosHardware::Send(const control::CommandFrame& frame) {
  ++counts_.frames;
  if (dry_run_ || mirror_ == nullptr) return;
  const std::vector<control::CommandGroupConfig>& groups = mirror_->config().groups;
  for (size_t g = 0; g < frame.groups.size() && g < groups.size(); ++g) {
    const control::GroupCommand& command = frame.groups[g];
    if (!command.send) continue;
    const std::string& name = groups[g].name;
    const std::vector<std::string>& joints = group_names_[g];
    const auto n = static_cast<size_t>(command.size);
    if (name == kLeftArm || name == kRightArm) {
      JointCommandMsg message;
      message.mode = JointCommandMsg::kVelocityMode;
      message.command.assign(command.values.begin(), command.values.begin() + command.size);
      message.names.assign(joints.begin(), joints.begin() + static_cast<long>(n));
      (name == kLeftArm ? left_arm_ : right_arm_).Publish(message);
    } else if (name == kLeftGripper || name == kRightGripper) {
      // both fingers move together: the first finger's position as the gripper's
      EndEffectorCommandMsg message;
      message.id = config_.baxter.gripper_id;
      message.command = "go";
      const double percent =
          std::clamp(100.0 * command.values[0] / kBaxterFingerTravel, 0.0, 100.0);
      // the gripper takes a goal, not a stream: sent when it changes by half a percent
      double& last = name == kLeftGripper ? last_gripper_[0] : last_gripper_[1];
      if (std::abs(percent - last) < 0.5) continue;
      last = percent;
      char args[48];
      std::snprintf(args, sizeof args, "{\"position\": %.2f}", percent);
      message.args = args;
      message.sender = "conchrc_bridge";
      message.sequence = ++gripper_sequence_;
      (name == kLeftGripper ? left_gripper_ : right_gripper_).Publish(message);
    } else if (name == kYoubotArm) {
      JointVelocitiesMsg message;
      for (size_t i = 0; i < n; ++i) {
        message.velocities.push_back(
            {frame.time, joints[i], config_.youbot.velocity_unit, command.values[i]});
      }
      youbot_arm_.Publish(message);
    } else if (name == kYoubotGripper) {
      JointPositionsMsg message;
      for (size_t i = 0; i < n; ++i) {
        message.positions.push_back(
            {frame.time, joints[i], config_.youbot.gripper_unit, command.values[i]});
      }
      youbot_gripper_.Publish(message);
    } else if (name == kYoubotBase) {
      TwistMsg message;
      message.linear = {command.values[0], command.values[1], 0.0};
      message.angular = {0.0, 0.0, command.values[2]};
      cmd_vel_.Publish(message);
    } else {
      continue;
    }
    ++counts_.published;
  }
}

}  // namespace conchrc::bridge
