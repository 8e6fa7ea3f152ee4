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

bool Finite(const std::array<double, 3>& v) {
  return std::isfinite(v[0]) && std::isfinite(v[1]) && std::isfinite(v[2]);
}

}  // namespace

control::MirrorConfig MirrorConfigFromBridge(const BridgeConfig& bridge,
                                             const control::ControllerNames& names,
                                             const mjModel& model) {
  control::MirrorConfig config = control::MirrorConfigFor(names);
  config.limits.arm_joint_speed = bridge.limits.arm_joint_velocity;
  config.limits.base_linear_speed = bridge.limits.base_linear_velocity;
  config.limits.base_angular_speed = bridge.limits.base_angular_velocity;
  config.watchdog.max_age = bridge.watchdog_age;
  config.divergence.bound = bridge.divergence_bound;
  config.divergence.hold = bridge.divergence_time;
  config.control_period = 1.0 / bridge.control_rate;
  for (const JointMapping& joint : bridge.baxter.joints) {
    if (joint.twin == "head_pan") config.extra_joints.push_back(joint.twin);
  }
  for (const BodyMapping& body : bridge.motion_capture.bodies) {
    const int id = mj_name2id(&model, mjOBJ_BODY, body.twin.c_str());
    if (id >= 0 && model.body_jntnum[id] == 1 &&
        model.jnt_type[model.body_jntadr[id]] == mjJNT_FREE) {
      config.tracked_bodies.push_back(body.twin);
    }
  }
  return config;
}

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
  const int base = mj_name2id(&model, mjOBJ_BODY, mirror->config().base_body.c_str());
  if (base >= 0) {
    odom_origin_[0] = home.xpos[3 * base];
    odom_origin_[1] = home.xpos[3 * base + 1];
    odom_origin_[2] = std::atan2(home.xmat[9 * base + 3], home.xmat[9 * base]);
  }
  const auto map = [&](const std::vector<JointMapping>& joints, const std::string& source,
                       RobotJoints* out) {
    for (const JointMapping& joint : joints) {
      const int index = mirror->joint_index(joint.twin);
      if (index < 0) {
        throw BridgeConfigError(config_.source + ":" + std::to_string(joint.line) + ": " + source +
                                ": the twin joint '" + joint.twin +
                                "' is not one the bridge mirrors");
      }
      out->robot.push_back(joint.robot);
      out->mirror.push_back(index);
    }
  };
  map(config_.baxter.joints, "baxter.joints", &baxter_);
  map(config_.youbot.joints, "youbot.joints", &youbot_);
  baxter_validator_ = std::make_unique<control::StateValidator>(
      baxter_.robot, std::vector<std::string>{}, config_.watchdog_age);
  youbot_validator_ = std::make_unique<control::StateValidator>(
      youbot_.robot, std::vector<std::string>{}, config_.watchdog_age);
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
      [this](const JointStateMsg& m) { OnJointState(m, baxter_validator_.get(), baxter_); }));
  subscriptions_.push_back(node_.Subscribe<JointStateMsg>(
      config_.youbot.joint_states, 10,
      [this](const JointStateMsg& m) { OnJointState(m, youbot_validator_.get(), youbot_); }));
  subscriptions_.push_back(node_.Subscribe<OdometryMsg>(
      config_.youbot.odom, 10, [this](const OdometryMsg& m) { OnOdometry(m); }));
  for (const BodyMapping& body : config_.motion_capture.bodies) {
    const int index = mirror->body_index(body.twin);
    if (index < 0) continue;  // not mirrored (a box fixed in the twin)
    const std::string topic = config_.motion_capture.topic_prefix + "/" + body.mocap + "/" +
                              config_.motion_capture.topic_suffix;
    subscriptions_.push_back(
        node_.Subscribe<PoseStampedMsg>(topic, 10, [this, index](const PoseStampedMsg& m) {
          const auto& p = m.pose.position;
          const auto& q = m.pose.orientation;  // (w, x, y, z)
          const double norm = std::sqrt(q[0] * q[0] + q[1] * q[1] + q[2] * q[2] + q[3] * q[3]);
          const double stamp = m.header.stamp - origin_;
          if (!Finite(p) || !std::isfinite(norm) || norm < 1e-6 || !std::isfinite(stamp) ||
              !(std::abs(now_ - stamp) <= config_.watchdog_age)) {
            ++counts_.rejected_poses;
            return;
          }
          ++counts_.poses;
          mirror_->SetBodyPose(index, Eigen::Vector3d(p[0], p[1], p[2]),
                               Eigen::Quaterniond(q[0], q[1], q[2], q[3]), stamp);
        }));
  }
}

void RosHardware::OnJointState(const JointStateMsg& message, control::StateValidator* validator,
                               const RobotJoints& joints) {
  const double stamp = message.header.stamp - origin_;
  const control::JointStateView view{stamp, message.name, message.position, message.velocity,
                                     message.effort};
  if (validator->Check(view, now_) != control::StateRejection::kNone) return;
  const std::span<const int> indices = validator->indices();
  for (size_t i = 0; i < indices.size(); ++i) {
    const int k = indices[i];
    if (k < 0) continue;
    const double velocity = message.velocity.empty() ? 0.0 : message.velocity[i];
    mirror_->SetJoint(joints.mirror[static_cast<size_t>(k)], message.position[i], velocity, stamp);
  }
  ++counts_.joint_states;
}

void RosHardware::OnOdometry(const OdometryMsg& message) {
  const auto& p = message.pose.position;
  const auto& q = message.pose.orientation;
  const bool finite = Finite(p) && std::isfinite(q[0]) && std::isfinite(q[1]) &&
                      std::isfinite(q[2]) && std::isfinite(q[3]) && Finite(message.twist.linear) &&
                      Finite(message.twist.angular) && std::isfinite(message.header.stamp);
  const double stamp = message.header.stamp - origin_;
  if (!finite || !(std::abs(now_ - stamp) <= config_.watchdog_age)) {
    ++counts_.rejected_odometry;
    return;
  }
  // yaw of the (w, x, y, z) quaternion about z; the pose from the odometry's origin to the world
  const double yaw =
      std::atan2(2.0 * (q[0] * q[3] + q[1] * q[2]), 1.0 - 2.0 * (q[2] * q[2] + q[3] * q[3]));
  const double c = std::cos(odom_origin_[2]), s = std::sin(odom_origin_[2]);
  mirror_->SetBasePose(odom_origin_[0] + c * p[0] - s * p[1], odom_origin_[1] + s * p[0] + c * p[1],
                       odom_origin_[2] + yaw, message.twist.linear[0], message.twist.linear[1],
                       message.twist.angular[2], stamp);
  ++counts_.odometry;
}

long long RosHardware::rejected_total() const {
  long long total = counts_.rejected_odometry + counts_.rejected_poses;
  if (baxter_validator_) total += baxter_validator_->rejected_total();
  if (youbot_validator_) total += youbot_validator_->rejected_total();
  return total;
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
