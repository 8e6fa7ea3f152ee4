#include "twin/operator_model.h"

#include <Eigen/Dense>
#include <algorithm>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <stdexcept>

#include "control/attachment.h"
#include "twin/operator_motion.h"

namespace conchrc::twin {
namespace {

// A hand takes an object whose centre is this close to the hand site [m].
constexpr double kGraspReach = 0.05;
// The body lags its servo references (the slow pole of a stiffly damped arm servo is about
// 0.1 s), so a hand may not yet be at the object when its reach's reference arrives. A grasp
// waits for the hand up to this long [s], or until the arm and the trunk are still (every joint
// below kStill, rad/s or m/s), before it gives up: campaign seeds 1022 and 1179 failed five
// fetches each 5.1-6.1 cm from an object the hand came within 1.6-2.9 cm of 0.2 s later.
constexpr double kHandArrivalS = 0.5;
constexpr double kStill = 0.02;

}  // namespace

std::string_view ToString(Behaviour behaviour) {
  switch (behaviour) {
    case Behaviour::kIdle:
      return "idle";
    case Behaviour::kWalk:
      return "walk";
    case Behaviour::kReach:
      return "reach";
    case Behaviour::kRetract:
      return "retract";
    case Behaviour::kTake:
      return "take";
    case Behaviour::kPutDown:
      return "put_down_object";
    case Behaviour::kPickUpGesture:
      return "pick_up";
    case Behaviour::kPutDownGesture:
      return "put_down";
    case Behaviour::kInspect:
      return "inspect";
    case Behaviour::kPutIntoBox:
      return "put_into_box";
    case Behaviour::kFetch:
      return "fetch";
    case Behaviour::kFinalCheck:
      return "final_check";
    case Behaviour::kPose:
      return "pose";
  }
  return "unknown";
}

std::string_view ToString(AckResult result) {
  return result == AckResult::kDone ? "done" : "failed";
}

OperatorModel::OperatorModel(OperatorModelConfig config, std::mt19937_64& rng, OperatorWelds welds)
    : config_(config), rng_(rng), welds_(welds) {
  for (int i = 0; i < kJoints; ++i) {
    actuator_names_[static_cast<std::size_t>(i)] = kOperatorActuators[static_cast<std::size_t>(i)];
  }
  const auto probability = [](double p) { return p >= 0.0 && p <= 1.0; };
  if (!probability(config.sloppy_gesture_probability) ||
      !probability(config.deviation_probability) || !(config.reaction_median_s > 0) ||
      !(config.walk_speed_mean > 0) || !(config.walk_acceleration > 0) ||
      !(config.turn_speed > 0) || !(config.reach_tolerance > 0) || !(config.walk_tolerance > 0) ||
      !(config.reaction_min_s <= config.reaction_max_s) ||
      !(config.walk_speed_min > 0 && config.walk_speed_min <= config.walk_speed_max) ||
      !(config.side_step_max >= 0) || !(config.side_step_speed > 0) || !(config.turn_base_s >= 0) ||
      !(config.fitts_a_s >= 0) || !(config.fitts_b_s > 0) || !(config.arm_min_s > 0) ||
      !(config.arm_duration_log_sigma >= 0) || !(config.pace_log_sigma >= 0) ||
      !(config.pace_median > 0)) {
    throw control::ControllerConfigError(
        "operator model: probabilities must be 0..1, durations, speeds and tolerances > 0, "
        "minima <= maxima");
  }
  // this run's operator: one pace for all their motions (drawn first, from the caller's seed)
  std::normal_distribution<double> normal(0.0, 1.0);
  pace_ = config.pace_median * std::clamp(std::exp(config.pace_log_sigma * normal(rng_)), 0.7, 1.4);
  // then the seed of the behaviours' own streams (common random numbers: operator_model.h)
  stream_seed_ = rng_();
}

OperatorModel::~OperatorModel() = default;

std::span<const std::string> OperatorModel::claimed_actuators() const { return actuator_names_; }

void OperatorModel::Start(const mjModel& model, const mjData& data) {
  for (int i = 0; i < kJoints; ++i) {
    const auto k = static_cast<std::size_t>(i);
    const int a = mj_name2id(&model, mjOBJ_ACTUATOR, kOperatorActuators[k]);
    if (a < 0 || model.actuator_trntype[a] != mjTRN_JOINT) {
      throw control::ControllerConfigError(std::string("operator model: no joint actuator ") +
                                           kOperatorActuators[k]);
    }
    const int j = model.actuator_trnid[2 * a];
    actuator_[k] = a;
    qpos_[k] = model.jnt_qposadr[j];
    dof_[k] = model.jnt_dofadr[j];
    kp_[k] = model.actuator_gainprm[a * mjNGAIN];
    // the servo's velocity gain: the twin's servos carry it in the joint's damping, their
    // actuator's biasprm[3] naming it (twin/cell_assembly.h); an explicit one is -biasprm[2]
    kv_[k] = model.actuator_biasprm[a * mjNBIAS + 3] - model.actuator_biasprm[a * mjNBIAS + 2];
    if (!(kp_[k] > 0)) {
      throw control::ControllerConfigError(std::string("operator model: ") + kOperatorActuators[k] +
                                           " is not a position servo");
    }
    lower_[k] = model.jnt_limited[j] ? model.jnt_range[2 * j] : -1e300;
    upper_[k] = model.jnt_limited[j] ? model.jnt_range[2 * j + 1] : 1e300;
    ref_[k] = data.qpos[qpos_[k]];
    ref_velocity_[k] = 0.0;
  }
  for (int s = 0; s < 2; ++s) {
    const auto k = static_cast<std::size_t>(s);
    hand_site_[k] = mj_name2id(&model, mjOBJ_SITE, kOperatorHandSites[k]);
    if (hand_site_[k] < 0) {
      throw control::ControllerConfigError(std::string("operator model: no site ") +
                                           kOperatorHandSites[k]);
    }
  }
  const int body = mj_name2id(&model, mjOBJ_BODY, "operator");
  if (body < 0) throw control::ControllerConfigError("operator model: no body `operator`");
  body_origin_ = Eigen::Vector3d(model.body_pos[3 * body], model.body_pos[3 * body + 1],
                                 model.body_pos[3 * body + 2]);
  model_ = &model;
  OperatorJointMap joints;
  joints.qpos = qpos_;
  joints.dof = dof_;
  joints.lower = lower_;
  joints.upper = upper_;
  joints.hand_site = hand_site_;
  joints.body_origin = body_origin_;
  ReachLimits limits;
  limits.reach_tolerance = config_.reach_tolerance;
  limits.max_step = config_.max_step;
  limits.obstacle_center = config_.obstacle_center;
  limits.obstacle_half_size = config_.obstacle_half_size;
  limits.body_radius = config_.body_radius;
  reach_.Bind(model, joints, limits);
  active_ = false;
  plan_size_ = segment_ = 0;
}

void OperatorModel::Halt(const mjData& data) {
  if (!active_) return;
  ref_velocity_.fill(0.0);
  Finish(data.time, AckResult::kFailed, "halted");
}

std::optional<OperatorAck> OperatorModel::PopAck() { return acks_.Pop(); }

void OperatorModel::Finish(double t, AckResult result, std::string_view reason) {
  current_.result = result;
  current_.reason = reason;
  current_.end_time = t;
  current_.duration = t - current_.start_time;
  // a full queue drops its oldest entry: the caller polls far more often than behaviours end
  acks_.Push(current_);
  active_ = false;
  plan_size_ = segment_ = 0;
}

Eigen::Vector3d OperatorModel::HandPosition(const mjData& data, Side side) const {
  const int site = hand_site_[side == Side::kRight ? 0 : 1];
  return Eigen::Vector3d(data.site_xpos[3 * site], data.site_xpos[3 * site + 1],
                         data.site_xpos[3 * site + 2]);
}

bool OperatorModel::ArmMoving(std::size_t side, const mjData& data) const {
  const int first = ArmOffset(side == 0 ? Side::kRight : Side::kLeft);
  for (const int i : {first, first + 1, first + 2, first + 3, kPostureOffset, kPostureOffset + 1}) {
    if (std::abs(data.qvel[dof_[static_cast<std::size_t>(i)]]) >= kStill) return true;
  }
  return false;
}

Eigen::Vector3d OperatorModel::BasePose(const mjData& data) const {
  return Eigen::Vector3d(data.qpos[qpos_[0]] + body_origin_.x(),
                         data.qpos[qpos_[1]] + body_origin_.y(), data.qpos[qpos_[2]]);
}

// --- running --------------------------------------------------------------------------------

void OperatorModel::BeginSegment(double t) {
  Segment& segment = plan_[static_cast<std::size_t>(segment_)];
  segment_start_ = t;
  segment_from_ = ref_;
  segment_started_ = true;
  if (segment.kind == SegmentKind::kBase) {
    line_from_ = Eigen::Vector2d(ref_[0], ref_[1]);
    const double length =
        (Eigen::Vector2d(segment.target[0], segment.target[1]) - line_from_).norm();
    // walking and turning at once: the slower of the two sets the segment's duration
    const double walk = TrapezoidDuration(length, segment.speed, segment.acceleration);
    segment.duration = (segment.mask & (1u << 2)) != 0 ? std::max(walk, segment.duration) : walk;
  }
}

void OperatorModel::HoldUpright(int side, const mjData& data) {
  // The least turn that brings the object's axis to the vertical, up or down, whichever is
  // nearer (a cylinder stands either way): its heading and the side its tags face are kept.
  const auto s = static_cast<std::size_t>(side);
  const int body = welds_.object_body[static_cast<std::size_t>(held_[s])];
  const mjtNum* r = data.xmat + 9 * body;
  const mjtNum axis[3] = {r[2], r[5], r[8]};
  const mjtNum vertical[3] = {0, 0, axis[2] >= 0 ? 1.0 : -1.0};
  mjtNum turn_axis[3];
  mju_cross(turn_axis, axis, vertical);
  const mjtNum sine = mju_normalize3(turn_axis);
  const mjtNum angle = std::atan2(sine, mju_dot3(axis, vertical));
  mjtNum turn[4] = {1, 0, 0, 0};
  if (sine > 1e-9) mju_axisAngle2Quat(turn, turn_axis, angle);
  mju_mulQuat(upright_quat_[s].data(), turn, data.xquat + 4 * body);
  keep_upright_[s] = true;
  KeepUpright(data);
}

void OperatorModel::KeepUpright(const mjData& data) {
  // An object from the floor may lie on its side. The operator rights it as they take it and keeps
  // it upright however the arm turns while carrying it (a wrist this arm model does not have), so
  // that it is put down standing: the weld's relative orientation is renewed from the hand's
  // present one, the object's axis vertical.
  for (std::size_t s = 0; s < 2; ++s) {
    if (!keep_upright_[s] || held_[s] < 0) continue;
    const int weld = welds_.weld[s][static_cast<std::size_t>(held_[s])];
    mjtNum holder_inverse[4];
    mju_negQuat(holder_inverse, data.xquat + 4 * welds_.model->eq_obj1id[weld]);
    mju_mulQuat(welds_.model->eq_data + mjNEQDATA * weld + control::kWeldRelQuat, holder_inverse,
                upright_quat_[s].data());
  }
}

control::UpdateResult OperatorModel::Update(double t, double /*dt*/, const mjModel& model,
                                            mjData* data) {
  control::UpdateResult status;
  KeepUpright(*data);
  // play segments; instantaneous and finished ones hand over to the next within this tick
  int guard = 0;
  while (active_ && guard++ < kMaxSegments + 1) {
    if (segment_ >= plan_size_) {
      Finish(t, AckResult::kDone, "");
      break;
    }
    if (!segment_started_) BeginSegment(t);
    const Segment& segment = plan_[static_cast<std::size_t>(segment_)];
    const double elapsed = t - segment_start_;
    bool finished = false;
    switch (segment.kind) {
      case SegmentKind::kWait:
        finished = elapsed >= segment.duration;
        break;
      case SegmentKind::kJoints: {
        const double u = segment.duration > 0 ? std::min(elapsed / segment.duration, 1.0) : 1.0;
        const double s = MinJerk(u),
                     rate = segment.duration > 0 ? MinJerkRate(u) / segment.duration : 0;
        for (int i = 0; i < kJoints; ++i) {
          if ((segment.mask & (1u << i)) == 0) continue;
          const auto k = static_cast<std::size_t>(i);
          const double delta = segment.target[k] - segment_from_[k];
          ref_[k] = segment_from_[k] + delta * s;
          ref_velocity_[k] = u < 1.0 ? delta * rate : 0.0;
        }
        finished = u >= 1.0;
        break;
      }
      case SegmentKind::kBase: {
        const Eigen::Vector2d goal(segment.target[0], segment.target[1]);
        const Eigen::Vector2d line = goal - line_from_;
        const double length = line.norm();
        double s = 0.0, v = 0.0;
        if (length > 1e-9)
          TrapezoidAt(elapsed, length, segment.speed, segment.acceleration, &s, &v);
        const Eigen::Vector2d direction =
            length > 1e-9 ? Eigen::Vector2d(line / length) : Eigen::Vector2d::Zero();
        ref_[0] = line_from_.x() + direction.x() * s;
        ref_[1] = line_from_.y() + direction.y() * s;
        ref_velocity_[0] = direction.x() * v;
        ref_velocity_[1] = direction.y() * v;
        if ((segment.mask & (1u << 2)) != 0) {
          const double u = segment.duration > 0 ? std::min(elapsed / segment.duration, 1.0) : 1.0;
          const double delta = segment.target[2] - segment_from_[2];
          ref_[2] = segment_from_[2] + delta * MinJerk(u);
          ref_velocity_[2] = u < 1.0 ? delta * MinJerkRate(u) / segment.duration : 0.0;
        }
        finished = elapsed >= segment.duration;
        if (finished) {
          ref_[0] = goal.x(), ref_[1] = goal.y();
          ref_velocity_[0] = ref_velocity_[1] = 0.0;
          if ((segment.mask & (1u << 2)) != 0) ref_[2] = segment.target[2], ref_velocity_[2] = 0.0;
        }
        break;
      }
      case SegmentKind::kSettleBase: {
        const double ex = data->qpos[qpos_[0]] - ref_[0], ey = data->qpos[qpos_[1]] - ref_[1];
        const double vx = data->qvel[dof_[0]], vy = data->qvel[dof_[1]];
        finished = std::hypot(ex, ey) < 0.5 * config_.walk_tolerance && std::hypot(vx, vy) < 0.05 &&
                   std::abs(data->qpos[qpos_[2]] - ref_[2]) < 0.02;
        if (!finished && elapsed > segment.duration) failure_ = "walk did not settle";
        break;
      }
      case SegmentKind::kAttach: {
        const auto s = static_cast<std::size_t>(segment.side);
        const int weld = welds_.weld[s][static_cast<std::size_t>(segment.object)];
        const int body = welds_.object_body[static_cast<std::size_t>(segment.object)];
        const int site = hand_site_[s];
        double gap = 0.0;
        for (int k = 0; k < 3; ++k) {
          const double d = data->xpos[3 * body + k] - data->site_xpos[3 * site + k];
          gap += d * d;
        }
        if (gap > kGraspReach * kGraspReach && elapsed < kHandArrivalS && ArmMoving(s, *data)) {
          break;  // the hand is still on its way: the fingers close when it gets there
        }
        if (gap > kGraspReach * kGraspReach) {
          const int length = std::snprintf(
              failure_text_.data(), failure_text_.size(),
              "the object is %.3f m from the hand, beyond its grasp (moved away?)", std::sqrt(gap));
          failure_ = std::string_view(
              failure_text_.data(),
              std::min(static_cast<std::size_t>(std::max(length, 0)), failure_text_.size() - 1));
        } else if (control::Attach(welds_.model, *data, weld)) {
          held_[s] = segment.object;
          SetObjectCollides(welds_, segment.object, false);
          if (segment.upright) HoldUpright(segment.side, *data);
        } else {
          failure_ = "no weld between that hand and the object";
        }
        finished = true;
        break;
      }
      case SegmentKind::kRelease: {
        const auto s = static_cast<std::size_t>(segment.side);
        if (held_[s] >= 0) {
          control::Detach(welds_.model, welds_.weld[s][static_cast<std::size_t>(held_[s])]);
          SetObjectCollides(welds_, held_[s], true);
          held_[s] = -1;
          keep_upright_[s] = false;
        }
        finished = true;
        break;
      }
      case SegmentKind::kReadyToPlace: {
        const auto s = static_cast<std::size_t>(segment.side);
        if (held_[s] >= 0) {
          // solid again before it meets the table (released inside it, it would be thrown out)
          SetObjectCollides(welds_, held_[s], true);
          HoldUpright(segment.side, *data);
        }
        finished = true;
        break;
      }
      case SegmentKind::kMark:
        if (segment.mark == 0) current_.motion_start = t;
        if (segment.mark == 1) current_.gesture_start = t;
        if (segment.mark == 2) current_.gesture_end = t;
        finished = true;
        break;
    }
    if (!failure_.empty()) {
      ref_velocity_.fill(0.0);
      Finish(t, AckResult::kFailed, failure_);
      failure_ = {};
      status.status = control::Status::kFailed;
      status.reason = control::FailureReason::kStalled;
      break;
    }
    if (!finished) break;
    ++segment_;
    segment_started_ = false;
  }
  // the servo force is kp (ctrl - q) - kv qdot: adding kv / kp * the reference velocity makes it
  // a PD on (reference - q, reference velocity - qdot), so the body does not lag its plan
  for (int i = 0; i < kJoints; ++i) {
    const auto k = static_cast<std::size_t>(i);
    double ctrl = ref_[k] + kv_[k] / kp_[k] * ref_velocity_[k];
    const int a = actuator_[k];
    if (model.actuator_ctrllimited[a]) {
      ctrl = std::clamp(ctrl, model.actuator_ctrlrange[2 * a], model.actuator_ctrlrange[2 * a + 1]);
    }
    data->ctrl[a] = ctrl;
  }
  if (status.status != control::Status::kFailed) {
    status.status = active_ ? control::Status::kRunning : control::Status::kDone;
  }
  return status;
}

}  // namespace conchrc::twin
