#include "control/mirror_hardware.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <numbers>
#include <utility>

#include "control/base_controller.h"

namespace conchrc::control {
namespace {

[[noreturn]] void Fail(const std::string& what) {
  throw ControllerConfigError("mirror hardware: " + what);
}

// The joint an actuator drives (a hinge or slide with a position servo: ServoGroup's check).
int ActuatorJoint(const mjModel& model, const std::string& actuator, const std::string& group) {
  ServoGroup check;
  const std::string one[1] = {actuator};
  check.Resolve(model, one, "mirror group '" + group + "'");
  return check.joint(0);
}

std::vector<std::string> GroupNames(const MirrorConfig& config) {
  std::vector<std::string> names;
  for (const CommandGroupConfig& group : config.groups) names.push_back(group.name);
  return names;
}

// The measured joints in index order: every group's actuators' joints, then the extra joints.
std::vector<std::string> MeasuredJoints(const mjModel& model, const MirrorConfig& config) {
  std::vector<std::string> names;
  auto add = [&](int joint, const std::string& owner) {
    const char* name = mj_id2name(&model, mjOBJ_JOINT, joint);
    if (name == nullptr) Fail(owner + ": a joint without a name");
    if (std::find(names.begin(), names.end(), name) != names.end()) {
      Fail(owner + ": joint '" + name + "' is measured twice");
    }
    names.emplace_back(name);
  };
  for (const CommandGroupConfig& group : config.groups) {
    for (const std::string& actuator : group.actuators) {
      add(ActuatorJoint(model, actuator, group.name), "group '" + group.name + "'");
    }
  }
  for (const std::string& extra : config.extra_joints) {
    const int id = mj_name2id(&model, mjOBJ_JOINT, extra.c_str());
    if (id < 0) Fail("extra_joints: no joint named '" + extra + "'");
    const int type = model.jnt_type[id];
    if (type != mjJNT_HINGE && type != mjJNT_SLIDE) {
      Fail("extra_joints: '" + extra + "' is not a hinge or a slide");
    }
    add(id, "extra_joints");
  }
  return names;
}

}  // namespace

MirrorConfig MirrorConfigFor(const ControllerNames& names) {
  MirrorConfig config;
  struct Arm {
    const char* arm;
    const char* gripper;
    const ArmNames* names;
  };
  const Arm arms[] = {{"baxter_left_arm", "baxter_left_gripper", &names.baxter_left},
                      {"baxter_right_arm", "baxter_right_gripper", &names.baxter_right},
                      {"youbot_arm", "youbot_gripper", &names.youbot_arm}};
  for (const Arm& arm : arms) {
    config.groups.push_back({arm.arm, CommandKind::kJointVelocity, arm.names->actuators});
    config.groups.push_back(
        {arm.gripper, CommandKind::kGripperPosition, arm.names->finger_actuators});
  }
  config.groups.push_back({"youbot_base", CommandKind::kBaseVelocity, names.youbot_base.actuators});
  config.base_body = names.youbot_base.body;
  return config;
}

MirrorHardware::MirrorHardware(const mjModel& model, const mjData& data, MirrorConfig config,
                               CommandSink* sink)
    : config_(std::move(config)),
      sink_(sink),
      joint_names_(MeasuredJoints(model, config_)),
      watchdog_(config_.groups.empty() ? std::vector<std::string>{} : GroupNames(config_),
                config_.watchdog),
      limiter_(config_.limits),
      divergence_(joint_names_, config_.divergence) {
  if (sink_ == nullptr) Fail("a command sink is required");
  if (!(config_.position_gain >= 0.0) || !std::isfinite(config_.position_gain)) {
    Fail("position_gain must be >= 0 and finite");
  }
  for (const std::string& name : joint_names_) {
    const int id = mj_name2id(&model, mjOBJ_JOINT, name.c_str());
    Joint joint;
    joint.qpos = model.jnt_qposadr[id];
    joint.dof = model.jnt_dofadr[id];
    if (model.jnt_limited[id]) joint.range = {model.jnt_range[2 * id], model.jnt_range[2 * id + 1]};
    joint.position = data.qpos[joint.qpos];
    joints_.push_back(joint);
  }
  int next = 0;
  for (const CommandGroupConfig& config_group : config_.groups) {
    const int n = static_cast<int>(config_group.actuators.size());
    if (n < 1 || n > kMaxGroupJoints) {
      Fail("group '" + config_group.name + "': 1 to " + std::to_string(kMaxGroupJoints) +
           " actuators expected, got " + std::to_string(n));
    }
    Group group;
    group.kind = config_group.kind;
    group.size = n;
    for (int i = 0; i < n; ++i) {
      const auto k = static_cast<size_t>(i);
      group.actuator[k] = mj_name2id(&model, mjOBJ_ACTUATOR, config_group.actuators[k].c_str());
      group.joint[k] = next++;
    }
    if (group.kind == CommandKind::kBaseVelocity) {
      if (n != 3) Fail("group '" + config_group.name + "': a base takes x, y and yaw actuators");
      if (base_group_ >= 0) Fail("group '" + config_group.name + "': a second base group");
      base_group_ = static_cast<int>(groups_.size());
      const int body = mj_name2id(&model, mjOBJ_BODY, config_.base_body.c_str());
      if (body < 0) Fail("base_body: no body named '" + config_.base_body + "'");
      // as the execution manager reads it: the body's world pose minus the joint coordinates
      const Joint& jx = joints_[static_cast<size_t>(group.joint[0])];
      const Joint& jy = joints_[static_cast<size_t>(group.joint[1])];
      const Joint& jt = joints_[static_cast<size_t>(group.joint[2])];
      base_origin_[0] = data.xpos[3 * body] - data.qpos[jx.qpos];
      base_origin_[1] = data.xpos[3 * body + 1] - data.qpos[jy.qpos];
      const double* m = data.xmat + 9 * body;
      base_origin_[2] = std::atan2(m[3], m[0]) - data.qpos[jt.qpos];
    }
    groups_.push_back(group);
  }
  for (const std::string& name : config_.tracked_bodies) {
    const int id = mj_name2id(&model, mjOBJ_BODY, name.c_str());
    if (id < 0) Fail("tracked_bodies: no body named '" + name + "'");
    const int joint = model.body_jntadr[id];
    if (model.body_jntnum[id] != 1 || model.jnt_type[joint] != mjJNT_FREE) {
      Fail("tracked_bodies: '" + name + "' is not a free body");
    }
    Body body;
    body.qpos = model.jnt_qposadr[joint];
    body.dof = model.jnt_dofadr[joint];
    body_names_.push_back(name);
    bodies_.push_back(body);
  }
  out_.resize(groups_.size());
  sent_.resize(groups_.size());
  for (size_t g = 0; g < groups_.size(); ++g) out_[g].kind = groups_[g].kind;
  frame_.groups = out_;
  if (!(config_.control_period > 0.0) || !std::isfinite(config_.control_period)) {
    Fail("control_period must be positive and finite");
  }
  period_ = config_.control_period;
}

int MirrorHardware::joint_index(const std::string& name) const {
  const auto found = std::find(joint_names_.begin(), joint_names_.end(), name);
  return found == joint_names_.end() ? -1 : static_cast<int>(found - joint_names_.begin());
}

int MirrorHardware::body_index(const std::string& name) const {
  const auto found = std::find(body_names_.begin(), body_names_.end(), name);
  return found == body_names_.end() ? -1 : static_cast<int>(found - body_names_.begin());
}

int MirrorHardware::group_index(const std::string& name) const {
  for (size_t g = 0; g < config_.groups.size(); ++g) {
    if (config_.groups[g].name == name) return static_cast<int>(g);
  }
  return -1;
}

void MirrorHardware::SetJoint(int index, double position, double velocity, double stamp) {
  if (index < 0 || index >= static_cast<int>(joints_.size())) return;
  Joint& joint = joints_[static_cast<size_t>(index)];
  if (joint.seen && stamp < joint.stamp) return;  // an older state than the one held
  joint.position = position;
  joint.velocity = velocity;
  joint.stamp = stamp;
  joint.seen = true;
  joint.fresh = true;
}

void MirrorHardware::SetBasePose(double x, double y, double yaw, double vx, double vy, double wz,
                                 double stamp) {
  if (base_group_ < 0) return;
  const Group& base = groups_[static_cast<size_t>(base_group_)];
  const int jt = base.joint[2];
  // the yaw joint is continuous: the measured heading unwrapped next to the last one
  const Joint& theta = joints_[static_cast<size_t>(jt)];
  const double q_theta = yaw - base_origin_[2];
  const double unwrapped = theta.position + WrapAngle(q_theta - theta.position);
  const double c = std::cos(yaw), s = std::sin(yaw);
  SetJoint(base.joint[0], x - base_origin_[0], c * vx - s * vy, stamp);
  SetJoint(base.joint[1], y - base_origin_[1], s * vx + c * vy, stamp);
  SetJoint(jt, unwrapped, wz, stamp);
}

void MirrorHardware::SetBodyPose(int index, const Eigen::Vector3d& position,
                                 const Eigen::Quaterniond& rotation, double stamp) {
  (void)stamp;  // how old a pose may be is the scene feed's concern (scene.max_age)
  if (index < 0 || index >= static_cast<int>(bodies_.size())) return;
  Body& body = bodies_[static_cast<size_t>(index)];
  body.position = position;
  body.rotation = rotation.normalized();
  body.seen = true;
}

ReadStatus MirrorHardware::Read(const mjModel& model, mjData* data) {
  data->time = now_;
  for (size_t g = 0; g < groups_.size(); ++g) {
    const Group& group = groups_[g];
    double oldest = std::numeric_limits<double>::infinity();
    bool all = true;
    for (int i = 0; i < group.size; ++i) {
      const Joint& joint = joints_[static_cast<size_t>(group.joint[static_cast<size_t>(i)])];
      all = all && joint.seen;
      oldest = std::min(oldest, joint.stamp);
    }
    if (all) watchdog_.Stamp(static_cast<int>(g), oldest);
  }
  const bool running = watchdog_.Update(now_) == WatchdogState::kRunning;
  if (running) {
    for (size_t g = 0; g < groups_.size(); ++g) {
      const Group& group = groups_[g];
      bool fresh = group.kind != CommandKind::kGripperPosition;
      for (int i = 0; i < group.size && fresh; ++i) {
        fresh = joints_[static_cast<size_t>(group.joint[static_cast<size_t>(i)])].fresh;
      }
      if (fresh) MatchInFlight(g);
    }
  }
  for (size_t j = 0; j < joints_.size(); ++j) {
    Joint& joint = joints_[j];
    if (!joint.seen) continue;
    data->qpos[joint.qpos] = joint.position;
    data->qvel[joint.dof] = joint.velocity;
    if (joint.fresh && running) {
      divergence_.Measure(static_cast<int>(j), joint.position, joint.stamp);
    }
    joint.fresh = false;
  }
  for (const Body& body : bodies_) {
    if (!body.seen) continue;
    for (int k = 0; k < 3; ++k) data->qpos[body.qpos + k] = body.position[k];
    data->qpos[body.qpos + 3] = body.rotation.w();
    data->qpos[body.qpos + 4] = body.rotation.x();
    data->qpos[body.qpos + 5] = body.rotation.y();
    data->qpos[body.qpos + 6] = body.rotation.z();
    for (int k = 0; k < 6; ++k) data->qvel[body.dof + k] = 0.0;
  }
  // kinematics, inertia and contacts of the mirrored configuration (nothing integrates it)
  mj_fwdPosition(&model, data);
  // The real robots' own joint loops and gravity compensation carry the load: no static offset
  // between a servo reference and where the joint rests (ServoGroup::StaticOffset reads these,
  // which mj_fwdPosition does not compute and an earlier mj_forward may have left).
  mju_zero(data->qfrc_bias, model.nv);
  mju_zero(data->qfrc_applied, model.nv);
  mju_zero(data->qfrc_constraint, model.nv);
  if (!running) {
    divergence_.Forget();  // no prediction across a pause
    return ReadStatus::kStale;
  }
  return ReadStatus::kOk;
}

void MirrorHardware::Record(size_t g, const std::array<double, kMaxGroupJoints>& velocity) {
  Sent& sent = sent_[g];
  sent.newest = (sent.newest + 1) % kFramesKept;
  sent.velocity[static_cast<size_t>(sent.newest)] = velocity;
  sent.time[static_cast<size_t>(sent.newest)] = now_;
  sent.count = std::min(sent.count + 1, kFramesKept);
}

void MirrorHardware::MatchInFlight(size_t g) {
  Sent& sent = sent_[g];
  if (sent.count < kFramesKept) return;  // too few frames to tell: none in flight
  const Group& group = groups_[g];
  // A velocity-mode robot reports the velocity of the frame it is carrying out; each candidate
  // (0 to kFramesKept - 1 newer frames in flight) is scored by its misfit over the recent
  // measurements (a memory of about 20 of them: one noisy sample does not switch it, a changed
  // transport does within a few tenths of a second). Equal misfits (constant commands) keep
  // the order they had.
  constexpr double kMemory = 0.95;
  std::array<double, kFramesKept> misfit{};
  for (int i = 0; i < kFramesKept; ++i) {
    const std::array<double, kMaxGroupJoints>& v = sent.Ago(i);
    for (int j = 0; j < group.size; ++j) {
      const auto k = static_cast<size_t>(j);
      const double d = joints_[static_cast<size_t>(group.joint[k])].velocity - v[k];
      misfit[static_cast<size_t>(i)] += d * d;
    }
    if (!std::isfinite(misfit[static_cast<size_t>(i)])) return;
  }
  int best = 0;
  for (int i = 0; i < kFramesKept; ++i) {
    const auto k = static_cast<size_t>(i);
    sent.score[k] = kMemory * sent.score[k] + misfit[k];
    if (sent.score[k] < sent.score[static_cast<size_t>(best)]) best = i;
  }
  sent.in_flight = best;
}

void MirrorHardware::WriteGroup(size_t g, const CycleCommands& commands, double dt,
                                GroupCommand* out) {
  const Group& group = groups_[g];
  out->send = true;
  out->size = group.size;
  const int n = group.size;
  const auto at = [&](int i) -> const Joint& {
    return joints_[static_cast<size_t>(group.joint[static_cast<size_t>(i)])];
  };
  // where the frames in flight take the joints beyond the measured state (each carried out
  // until the next was sent; the newest until now)
  std::array<double, kMaxGroupJoints> in_flight{};
  if (group.kind != CommandKind::kGripperPosition) {
    const Sent& sent = sent_[g];
    double until = now_;
    for (int f = 0; f < sent.in_flight; ++f) {
      const double since = sent.TimeAgo(f);
      for (int i = 0; i < n; ++i) {
        const auto k = static_cast<size_t>(i);
        in_flight[k] += sent.Ago(f)[k] * (until - since);
      }
      until = since;
    }
  }
  for (int i = 0; i < n; ++i) {
    const auto k = static_cast<size_t>(i);
    const ActuatorCommand& c = commands.actuators[static_cast<size_t>(group.actuator[k])];
    const Joint& joint = at(i);
    if (group.kind == CommandKind::kGripperPosition) {
      out->values[k] = c.set ? c.position : joint.position;
    } else {
      // the reference at the end of the period against where the joint is then: the measured
      // position, the frames in flight and this one's feed-forward over the period
      const double predicted = joint.position + in_flight[k] + c.velocity * dt;
      out->values[k] = c.set ? c.velocity + config_.position_gain * (c.position - predicted) : 0.0;
    }
    // the twin's prediction of the joint one period on: its servo reference then
    divergence_.Predict(group.joint[k], c.set ? c.position : joint.position);
    scratch_q_[k] = joint.position;
    scratch_range_[k] = joint.range;
  }
  switch (group.kind) {
    case CommandKind::kJointVelocity:
      limiter_.LimitJointVelocities({out->values.data(), static_cast<size_t>(n)},
                                    {scratch_q_.data(), static_cast<size_t>(n)},
                                    {scratch_range_.data(), static_cast<size_t>(n)}, dt);
      Record(g, out->values);
      break;
    case CommandKind::kBaseVelocity: {
      double vx = out->values[0], vy = out->values[1], wz = out->values[2];
      limiter_.LimitBaseTwist(&vx, &vy, &wz);
      // world to the base's frame (x forward)
      const double yaw = base_origin_[2] + at(2).position;
      const double c = std::cos(yaw), s = std::sin(yaw);
      out->values[0] = c * vx + s * vy;
      out->values[1] = -s * vx + c * vy;
      out->values[2] = wz;
      scratch_v_.fill(0.0);  // kept in the base joints' (world) coordinates, as measured
      if (!std::isfinite(out->values[0]) || !std::isfinite(out->values[1])) {
        out->values[0] = out->values[1] = out->values[2] = 0.0;
      } else {
        scratch_v_[0] = vx;
        scratch_v_[1] = vy;
        scratch_v_[2] = wz;
      }
      Record(g, scratch_v_);
      break;
    }
    case CommandKind::kGripperPosition:
      for (int i = 0; i < n; ++i) {
        const auto k = static_cast<size_t>(i);
        out->values[k] = limiter_.LimitPosition(out->values[k], at(i).range, at(i).position);
      }
      break;
  }
}

void MirrorHardware::Send(bool stop) {
  frame_.time = now_;
  frame_.stop = stop;
  frame_.groups = out_;
  ++frames_;
  sink_->Send(frame_);
}

bool MirrorHardware::Write(const mjModel& /*model*/, mjData* /*data*/,
                           const CycleCommands& commands) {
  if (commands.read == ReadStatus::kStale) {
    for (size_t g = 0; g < groups_.size(); ++g) {
      GroupCommand& out = out_[g];
      out.size = groups_[g].size;
      out.values.fill(0.0);
      out.send = groups_[g].kind != CommandKind::kGripperPosition;
      if (out.send) Record(g, out.values);
    }
    last_tick_ = -1.0;
    Send(true);
    return true;
  }
  if (!commands.tick || commands.actuators.empty()) return true;
  // the period the commands are for: the time since the last tick (the first: the configured)
  if (last_tick_ >= 0.0 && now_ > last_tick_) period_ = now_ - last_tick_;
  last_tick_ = now_;
  for (size_t g = 0; g < groups_.size(); ++g) WriteGroup(g, commands, period_, &out_[g]);
  Send(false);
  return true;
}

}  // namespace conchrc::control
