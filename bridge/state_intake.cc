#include "bridge/state_intake.h"

#include <array>
#include <cmath>
#include <limits>
#include <span>
#include <string>

namespace conchrc::bridge {
namespace {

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

StateIntake::StateIntake(const BridgeConfig& config, control::MirrorHardware* mirror,
                         const mjModel& model, const mjData& home)
    : config_(config), mirror_(mirror) {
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
}

double StateIntake::FreshStamp(double stamp) const {
  const double local = stamp - origin_;
  // !(a <= b) rather than a > b: a NaN age is not fresh either
  if (!std::isfinite(local) || !(std::abs(now_ - local) <= config_.watchdog_age)) {
    return std::numeric_limits<double>::quiet_NaN();
  }
  return local;
}

void StateIntake::OnJointState(StateSource robot, const JointStateMsg& message) {
  control::StateValidator& validator =
      robot == StateSource::kBaxter ? *baxter_validator_ : *youbot_validator_;
  const RobotJoints& joints = robot == StateSource::kBaxter ? baxter_ : youbot_;
  const double stamp = message.header.stamp - origin_;
  const control::JointStateView view{stamp, message.name, message.position, message.velocity,
                                     message.effort};
  if (validator.Check(view, now_) != control::StateRejection::kNone) return;
  const std::span<const int> indices = validator.indices();
  for (size_t i = 0; i < indices.size(); ++i) {
    const int k = indices[i];
    if (k < 0) continue;
    const double velocity = message.velocity.empty() ? 0.0 : message.velocity[i];
    mirror_->SetJoint(joints.mirror[static_cast<size_t>(k)], message.position[i], velocity, stamp);
  }
  ++counts_.joint_states;
}

void StateIntake::OnOdometry(const OdometryMsg& message) {
  const auto& p = message.pose.position;
  const auto& q = message.pose.orientation;
  const bool finite = Finite(p) && std::isfinite(q[0]) && std::isfinite(q[1]) &&
                      std::isfinite(q[2]) && std::isfinite(q[3]) && Finite(message.twist.linear) &&
                      Finite(message.twist.angular);
  const double stamp = FreshStamp(message.header.stamp);
  if (!finite || std::isnan(stamp)) {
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

void StateIntake::OnPose(int body, const PoseStampedMsg& message) {
  const auto& p = message.pose.position;
  const auto& q = message.pose.orientation;  // (w, x, y, z)
  const double norm = std::sqrt(q[0] * q[0] + q[1] * q[1] + q[2] * q[2] + q[3] * q[3]);
  const double stamp = FreshStamp(message.header.stamp);
  if (!Finite(p) || !std::isfinite(norm) || norm < 1e-6 || std::isnan(stamp)) {
    ++counts_.rejected_poses;
    return;
  }
  ++counts_.poses;
  mirror_->SetBodyPose(body, Eigen::Vector3d(p[0], p[1], p[2]),
                       Eigen::Quaterniond(q[0], q[1], q[2], q[3]), stamp);
}

long long StateIntake::rejected_total() const {
  return counts_.rejected_odometry + counts_.rejected_poses + baxter_validator_->rejected_total() +
         youbot_validator_->rejected_total();
}

}  // namespace conchrc::bridge
