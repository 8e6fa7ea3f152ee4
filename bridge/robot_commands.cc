#include "bridge/robot_commands.h"

#include <mujoco/mujoco.h>

#include <algorithm>
#include <cmath>
#include <memory>
#include <nlohmann/json.hpp>

namespace conchrc::bridge {

int ServoSet::IndexOf(const std::string& robot_name) const {
  for (std::size_t i = 0; i < robot_names.size(); ++i) {
    if (robot_names[i] == robot_name) return static_cast<int>(i);
  }
  return -1;
}

RobotCommands::RobotCommands(const twin::Cell& cell, const BridgeConfig& config,
                             twin::PhysicsLoop& loop)
    : cell_(cell), config_(config), loop_(loop) {
  const BaxterBridgeConfig& baxter = config_.baxter;
  const YoubotBridgeConfig& youbot = config_.youbot;
  CheckMappings("baxter", baxter.joints, "baxter.joints");
  CheckMappings("youbot", youbot.joints, "youbot.joints");
  const double arm = config_.limits.arm_joint_velocity;
  // the twin's joints of each command set: the cell's controllers (twin/cell_controllers.h)
  const control::ControllerNames& names = cell_.controller_names();
  const std::pair<const char*, const control::ArmNames*> sides[] = {{"left", &names.baxter_left},
                                                                    {"right", &names.baxter_right}};
  for (const auto& [side, arm_names] : sides) {
    limbs_.push_back(MakeSet("baxter", std::string("baxter_") + side + "_arm", arm_names->actuators,
                             baxter.joints, "baxter.joints", arm));
    grippers_.push_back(MakeSet("baxter", std::string("baxter_") + side + "_gripper",
                                arm_names->finger_actuators, baxter.joints, "baxter.joints",
                                kFingerSpeed));
  }
  head_ = MakeSet("baxter", "baxter_head", {"head_pan"}, baxter.joints, "baxter.joints",
                  config_.limits.head_pan_velocity);
  youbot_arm_ = MakeSet("youbot", "youbot_arm", names.youbot_arm.actuators, youbot.joints,
                        "youbot.joints", arm);
  youbot_gripper_ = MakeSet("youbot", "youbot_gripper", names.youbot_arm.finger_actuators,
                            youbot.joints, "youbot.joints", kFingerSpeed);
  const double linear = config_.limits.base_linear_velocity;
  const std::vector<JointMapping> base = {{youbot.base_x, "base_x", 0},
                                          {youbot.base_y, "base_y", 0},
                                          {youbot.base_theta, "base_theta", 0}};
  base_ = MakeSet("youbot", "youbot_base", {youbot.base_x, youbot.base_y, youbot.base_theta}, base,
                  "youbot.base_x", linear);
  const mjModel& model = cell_.model();
  const int x = cell_.JointId(youbot.base_x), y = cell_.JointId(youbot.base_y),
            theta = cell_.JointId(youbot.base_theta);
  base_joints_ = {model.jnt_qposadr[x], model.jnt_qposadr[y], model.jnt_qposadr[theta],
                  model.jnt_dofadr[x],  model.jnt_dofadr[y],  model.jnt_dofadr[theta]};
}

void RobotCommands::OnArmVelocities(const JointVelocitiesMsg& m) {
  OnJointValues(youbot_arm_, m.velocities, config_.youbot.velocity_unit, true);
}
void RobotCommands::OnArmPositions(const JointPositionsMsg& m) {
  OnJointValues(youbot_arm_, m.positions, config_.youbot.position_unit, false);
}
void RobotCommands::OnGripperPositions(const JointPositionsMsg& m) {
  OnJointValues(youbot_gripper_, m.positions, config_.youbot.gripper_unit, false);
}

void RobotCommands::StopAll() {
  for (ServoSet* set : {&limbs_[0], &limbs_[1], &grippers_[0], &grippers_[1], &head_, &youbot_arm_,
                        &youbot_gripper_, &base_}) {
    set->servos->StopAll();
  }
}

// Every mapped twin joint must be a joint of that robot in the cell.
void RobotCommands::CheckMappings(const std::string& robot,
                                  const std::vector<JointMapping>& mappings,
                                  const std::string& key) const {
  const twin::CellRobot& compiled = cell_.robot(robot);
  for (const JointMapping& m : mappings) {
    const int id = cell_.JointId(m.twin);
    if (id < 0 ||
        std::find(compiled.joints.begin(), compiled.joints.end(), id) == compiled.joints.end()) {
      throw BridgeConfigError(config_.source + ":" + std::to_string(m.line) + ": " + key + "." +
                              m.twin + ": not a joint of the twin's " + robot);
    }
  }
}

// The servos of `joints` (twin names) as one commanded set, their robot names from `mappings`.
ServoSet RobotCommands::MakeSet(const std::string& robot, const std::string& name,
                                const std::vector<std::string>& joints,
                                const std::vector<JointMapping>& mappings, const std::string& key,
                                double max_velocity) {
  const twin::CellRobot& compiled = cell_.robot(robot);
  ServoSet set;
  std::vector<std::string> actuators;
  std::vector<double> limits;
  for (const std::string& joint : joints) {
    const auto mapping = std::find_if(mappings.begin(), mappings.end(),
                                      [&](const JointMapping& m) { return m.twin == joint; });
    if (mapping == mappings.end()) {
      throw BridgeConfigError(config_.source + ": " + key + ": expected a mapping for the " +
                              "twin's " + robot + " joint '" + joint + "'");
    }
    const int id = cell_.JointId(joint);
    const auto at = std::find(compiled.joints.begin(), compiled.joints.end(), id);
    if (id < 0 || at == compiled.joints.end()) {
      throw BridgeConfigError(config_.source + ": " + key + ": '" + joint +
                              "' is not a joint of the twin's " + robot);
    }
    const int actuator = compiled.actuators[static_cast<std::size_t>(at - compiled.joints.begin())];
    actuators.push_back(mj_id2name(&cell_.model(), mjOBJ_ACTUATOR, actuator));
    limits.push_back(joint == config_.youbot.base_theta ? config_.limits.base_angular_velocity
                                                        : max_velocity);
    set.robot_names.push_back(mapping->robot);
  }
  set.servos = &loop_.controllers().Add(
      std::make_unique<CommandedServos>(name, actuators, limits, config_.command_timeout),
      loop_.model(), *loop_.data());
  return set;
}

void RobotCommands::OnLimb(int side, const JointCommandMsg& m) {
  ServoSet& limb = limbs_[static_cast<std::size_t>(side)];
  const bool velocity = m.mode == JointCommandMsg::kVelocityMode;
  const bool position =
      m.mode == JointCommandMsg::kPositionMode || m.mode == JointCommandMsg::kRawPositionMode;
  std::vector<int> index(m.names.size(), -1);
  bool ok = baxter_enabled_ && (velocity || position) && !m.names.empty() &&
            m.names.size() == m.command.size();
  for (std::size_t i = 0; ok && i < m.names.size(); ++i) {
    index[i] = limb.IndexOf(m.names[i]);
    ok = index[i] >= 0 && std::isfinite(m.command[i]);
  }
  Count(ok);
  if (!ok) return;
  const double now = loop_.time();
  for (std::size_t i = 0; i < index.size(); ++i) {
    if (velocity) {
      limb.servos->CommandVelocity(index[i], m.command[i], now);
    } else {
      limb.servos->CommandPosition(index[i], m.command[i], config_.limits.arm_joint_velocity, now);
    }
  }
}

void RobotCommands::OnGripper(int side, const EndEffectorCommandMsg& m) {
  ServoSet& gripper = grippers_[static_cast<std::size_t>(side)];
  GripperStatus& status = gripper_status_[static_cast<std::size_t>(side)];
  double open = -1.0;  // fraction of the stroke to go to
  bool ok = baxter_enabled_ && m.id == config_.baxter.gripper_id;
  if (ok && m.command == "go") {
    const nlohmann::json args = nlohmann::json::parse(m.args, nullptr, /*exceptions=*/false);
    ok = args.is_object() && args.contains("position") && args["position"].is_number();
    const double p = ok ? args["position"].get<double>() : -1.0;
    ok = ok && std::isfinite(p) && p >= 0.0 && p <= 100.0;
    open = p / 100.0;
  } else if (ok && m.command == "grip") {
    open = 0.0;
  } else if (ok && m.command == "release") {
    open = 1.0;
  } else if (ok && m.command == "stop") {
    gripper.servos->StopAll();
  } else if (ok && m.command == "calibrate") {
    status.calibrated = 1;
  } else if (ok) {
    ok = m.command == "no_op" || m.command == "prepare_to_grip" || m.command == "clear_calibration";
  }
  Count(ok);
  if (!ok) return;
  if (open >= 0.0) {
    for (int i = 0; i < gripper.servos->size(); ++i) {
      gripper.servos->CommandPosition(i, open * gripper.servos->group().upper(i), kFingerSpeed,
                                      loop_.time());
    }
    status.closing = open < 0.5;
  }
  status.last.command = m.command;
  status.last.command_sender = m.sender;
  status.last.command_sequence = m.sequence;
}

void RobotCommands::OnEnable(const BoolMsg& m) {
  Count(true);
  baxter_enabled_ = m.data;
  if (!baxter_enabled_) {
    for (ServoSet* set : {&limbs_[0], &limbs_[1], &grippers_[0], &grippers_[1], &head_}) {
      set->servos->StopAll();
    }
  }
}

void RobotCommands::OnHeadPan(const HeadPanCommandMsg& m) {
  const bool ok = baxter_enabled_ && std::isfinite(m.target) && std::isfinite(m.speed_ratio);
  Count(ok);
  if (!ok) return;
  const double ratio = std::clamp(static_cast<double>(m.speed_ratio), 0.0, 1.0);
  head_.servos->CommandPosition(0, m.target, ratio * config_.limits.head_pan_velocity,
                                loop_.time());
}

void RobotCommands::OnTwist(const TwistMsg& m) {
  bool ok = true;
  for (double v : m.linear) ok = ok && std::isfinite(v);
  for (double v : m.angular) ok = ok && std::isfinite(v);
  Count(ok);
  if (!ok) return;
  twist_ = m;
  twist_stamp_ = loop_.time();
}

void RobotCommands::OnJointValues(ServoSet& set, const std::vector<JointValueMsg>& values,
                                  const std::string& unit, bool velocity) {
  bool ok = !values.empty();
  for (const JointValueMsg& v : values) {
    ok = ok && set.IndexOf(v.joint_uri) >= 0 && std::isfinite(v.value);
  }
  if (!ok) return Count(false);
  const double now = loop_.time();
  for (const JointValueMsg& v : values) {
    if (v.unit != unit) {
      Count(false);
      continue;
    }
    const int i = set.IndexOf(v.joint_uri);
    if (velocity) {
      set.servos->CommandVelocity(i, v.value, now);
    } else {
      set.servos->CommandPosition(
          i, v.value,
          set.servos == youbot_gripper_.servos ? kFingerSpeed : config_.limits.arm_joint_velocity,
          now);
    }
    Count(true);
  }
}

void RobotCommands::ApplyTwist() {
  if (!twist_) return;
  double vx = twist_->linear[0], vy = twist_->linear[1];
  const double speed = std::hypot(vx, vy), limit = config_.limits.base_linear_velocity;
  if (speed > limit) {
    vx *= limit / speed;
    vy *= limit / speed;
  }
  const double theta = loop_.data()->qpos[base_joints_.theta_qpos];
  base_.servos->CommandVelocity(0, std::cos(theta) * vx - std::sin(theta) * vy, twist_stamp_);
  base_.servos->CommandVelocity(1, std::sin(theta) * vx + std::cos(theta) * vy, twist_stamp_);
  base_.servos->CommandVelocity(2, twist_->angular[2], twist_stamp_);
}

}  // namespace conchrc::bridge
