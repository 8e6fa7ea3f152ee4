// The operator's behaviours: how each OperatorRequest is planned into motion segments
// (walking, reaching, taking, putting down, gestures, inspecting, boxes, the floor, the final
// check). See operator_model.h for the behaviours and their variability.
#include <Eigen/Dense>
#include <algorithm>
#include <cmath>
#include <cstdio>
#include <numbers>
#include <string>

#include "twin/operator_model.h"
#include "twin/operator_motion.h"
#include "twin/operator_reach.h"

namespace conchrc::twin {
namespace {

// Arm poses (flex, abd, elbow, wrist) [rad]; see operator_body.h for the joint signs.
constexpr ArmPose kRest = {0.15, 0.08, 0.35, 0.0};          // hanging, as the body's home
constexpr ArmPose kCarry = {0.45, 0.12, 1.35, 0.0};         // hand in front of the belly
constexpr ArmPose kChest = {0.85, 0.15, 1.6, 0.0};          // hand in front of the chest
constexpr ArmPose kReady = {0.25, 0.12, 1.45, 0.0};         // forearm forward, horizontal
constexpr ArmPose kGestureUp = {1.25, 0.15, 1.55, 0.35};    // forearm pointing up
constexpr ArmPose kGestureDown = {0.05, 0.10, 0.10, -0.3};  // arm hanging straight down

// [m] how close a precise reach (a put-down) gets the hand to its point where it can
constexpr double kPreciseReach = 0.005;
// [m] how close a fetch's reach gets the hand to the object's centre where it can (the hand
// takes an object within 5 cm of it: OperatorModel's kGraspReach)
constexpr double kPreciseFetch = 0.01;

}  // namespace

StartResult OperatorModel::Start(const OperatorRequest& request, const mjData& data) {
  StartResult result;
  if (model_ == nullptr) {
    result.reason = "operator model not started (add it to the controller manager first)";
    return result;
  }
  if (active_) {
    result.reason = std::string("busy with ") + std::string(ToString(current_.behaviour));
    return result;
  }
  if (!request.point.allFinite() || !request.base.allFinite() || !std::isfinite(request.duration) ||
      request.duration < 0) {
    result.reason = "request with a non-finite or negative value";
    return result;
  }
  const Behaviour b = request.behaviour;
  const bool needs_object = b == Behaviour::kTake || b == Behaviour::kFetch;
  const bool needs_welds = needs_object || b == Behaviour::kPutDown || b == Behaviour::kPutIntoBox;
  if (needs_welds && welds_.model == nullptr) {
    result.reason = "no weld model given: the operator cannot hold objects";
    return result;
  }
  if (needs_object && (request.object < 0 || request.object >= welds_.objects)) {
    result.reason = "unknown object " + std::to_string(request.object);
    return result;
  }
  const int side_index = request.side == Side::kRight ? 0 : 1;
  const auto side_k = static_cast<std::size_t>(side_index);
  if (needs_object && held_[side_k] >= 0) {
    result.reason = "that hand already holds object " + std::to_string(held_[side_k]);
    return result;
  }
  if ((b == Behaviour::kPutDown || b == Behaviour::kPutIntoBox || b == Behaviour::kInspect) &&
      held_[side_k] < 0) {
    result.reason = "that hand holds no object";
    return result;
  }
  const Side side = request.side;
  const int off = ArmOffset(side);
  const auto arm_now = [&] {
    ArmPose q;
    for (int i = 0; i < 4; ++i)
      q[static_cast<std::size_t>(i)] = ref_[static_cast<std::size_t>(off + i)];
    return q;
  };
  const Eigen::Vector3d base_now(ref_[0], ref_[1], ref_[2]);
  const auto hand_now = [&] { return HandPosition(data, side); };

  plan_size_ = 0;
  planned_posture_ = {ref_[kPostureOffset], ref_[kPostureOffset + 1]};
  posture_pending_ = false;
  planned_base_ = base_now;
  for (std::size_t s = 0; s < 2; ++s) {
    const auto first = static_cast<std::size_t>(ArmOffset(s == 0 ? Side::kRight : Side::kLeft));
    for (std::size_t i = 0; i < 4; ++i) planned_arm_[s][i] = ref_[first + i];
  }
  current_ = OperatorAck{};
  current_.behaviour = b;
  current_.start_time = data.time;
  current_.motion_start = data.time;
  SeedStreams(b);
  if (request.react) AddWait(DrawReactionTime());
  AddMark(0);

  // a reach of the hand to `point` from base pose `base` (joint coordinates), with an approach
  // from `lift` above; false (and the reason) when out of reach
  ArmPose q{};
  double residual = 0.0;
  Eigen::Vector3d stand = base_now;
  Posture posture = planned_posture_;
  const auto adopt = [&](const Posture& to) { AddPosture(to); };
  const auto stand_up = [&] { adopt(kUpright); };
  // `approach`: the hand goes to point + approach first, then straight in (zero: directly)
  // `precise`: where the hand can, it gets within kPreciseReach of the point (a put-down lets go
  // of the object just above the table, not a free fall of up to reach_tolerance)
  const auto reach = [&](const Eigen::Vector3d& base, const Eigen::Vector3d& point,
                         const Eigen::Vector3d& approach, double width, bool precise = false) {
    // find where to stand (a step towards the point if needed) and how to bend, then reach
    if (!(precise && reach_.FindStand(data, side, base, point, kPreciseReach, &stand, &q, &posture,
                                      &residual)) &&
        !reach_.FindStand(data, side, base, point, config_.reach_tolerance, &stand, &q, &posture,
                          &residual)) {
      return false;
    }
    if ((stand - base).head<2>().norm() > 1e-6) {
      stand_up();
      AddWalk(base, stand);
    }
    adopt(posture);
    if (approach.norm() > 0.0) {
      ArmPose before{};
      double before_residual = 0.0;
      if (reach_.PlanReach(data, side, stand, point + approach, 0.0, &before, &before_residual,
                           posture)) {
        // the transport towards the approach point, then the slower, precise final phase
        AddReach(side, before, 2.0 * approach.norm());
        AddReach(side, q, width);
        return true;
      }
    }
    AddReach(side, q, width);
    return true;
  };
  const auto step_back = [&] {
    if ((stand - base_now).head<2>().norm() > 1e-6) AddWalk(stand, base_now);
  };
  const auto reject_reach = [&](const Eigen::Vector3d& point) {
    char text[160];
    std::snprintf(text, sizeof text, "out of reach: (%.3f, %.3f, %.3f) stays %.3f m from the hand",
                  point.x(), point.y(), point.z(), residual);
    result.reason = text;
    plan_size_ = 0;
    return result;
  };
  // where the hand site must be for the held object's centre to be at `point`
  // (the offset turns with the body when it will face another way, by `turn` rad)
  const auto hand_for_object = [&](const Eigen::Vector3d& point, double turn = 0.0) {
    const int body = welds_.object_body[static_cast<std::size_t>(held_[side_k])];
    const Eigen::Vector3d object(data.xpos[3 * body], data.xpos[3 * body + 1],
                                 data.xpos[3 * body + 2]);
    const Eigen::Vector3d offset = hand_now() - object;
    const double c = std::cos(turn), s = std::sin(turn);
    return Eigen::Vector3d(point + Eigen::Vector3d(c * offset.x() - s * offset.y(),
                                                   s * offset.x() + c * offset.y(), offset.z()));
  };
  const auto object_position = [&](int object) {
    const int body = welds_.object_body[static_cast<std::size_t>(object)];
    return Eigen::Vector3d(data.xpos[3 * body], data.xpos[3 * body + 1], data.xpos[3 * body + 2]);
  };

  // behaviours that do not reach start from standing upright
  if (b != Behaviour::kReach && b != Behaviour::kTake && b != Behaviour::kPutDown &&
      b != Behaviour::kPutIntoBox && b != Behaviour::kFetch && b != Behaviour::kIdle &&
      b != Behaviour::kPose) {
    stand_up();
  }
  switch (b) {
    case Behaviour::kIdle:
      AddWait(request.duration);
      break;
    case Behaviour::kWalk:
      AddWalk(base_now, JointBase(request.base));
      break;
    case Behaviour::kReach:
      if (!reach(base_now, request.point, Eigen::Vector3d::Zero(), 0.05)) {
        return reject_reach(request.point);
      }
      break;
    case Behaviour::kRetract:
      stand_up();
      AddReach(side, held_[side_k] >= 0 ? kCarry : kRest, 0.15);
      break;
    case Behaviour::kTake: {
      const Eigen::Vector3d object = object_position(request.object);
      // straight in along the arm, the hand stopping at the object's near side: pressing into
      // an object another hand (or a gripper) holds would push the hand off it
      const Eigen::Vector3d body(base_now.x() + body_origin_.x(), base_now.y() + body_origin_.y(),
                                 object.z());
      Eigen::Vector3d near_side = object;
      Eigen::Vector3d approach = Eigen::Vector3d::Zero();
      if ((object - body).norm() > 0.1) {
        const Eigen::Vector3d toward = (object - body).normalized();
        near_side -= 0.02 * toward;
        approach = -0.1 * toward;  // from 10 cm before it, level
      }
      if (!reach(base_now, near_side, approach, 0.03)) return reject_reach(object);
      Segment& attach = Push(SegmentKind::kAttach);
      attach.side = side_index;
      attach.object = request.object;
      AddWait(0.15);  // the fingers close
      stand_up();     // straightening up as the arm brings the object in
      AddReach(side, kCarry, 0.15);
      step_back();
      break;
    }
    case Behaviour::kPutDown: {
      // whatever way it was taken, an object is put down standing, and it meets the table
      Push(SegmentKind::kReadyToPlace).side = side_index;
      const Eigen::Vector3d hand = hand_for_object(request.point);
      if (!reach(base_now, hand, Eigen::Vector3d(0, 0, 0.08), 0.02, /*precise=*/true)) {
        return reject_reach(hand);
      }
      Segment& release = Push(SegmentKind::kRelease);
      release.side = side_index;
      AddWait(0.15);
      // let go: the hand draws back towards the body first (the palm touches the object's
      // near side; lifting it straight up would drag the object along), then a little up
      const Eigen::Vector3d held_at = request.point;
      Eigen::Vector2d back = (stand.head<2>() + body_origin_.head<2>()) - held_at.head<2>();
      if (back.norm() > 1e-6) back.normalize();
      ArmPose away{};
      if (reach_.PlanReach(data, side, stand,
                           hand + Eigen::Vector3d(0.12 * back.x(), 0.12 * back.y(), 0.0), 0.0,
                           &away, &residual, posture)) {
        AddReach(side, away, 0.1);
      }
      ArmPose up{};
      if (reach_.PlanReach(data, side, stand,
                           hand + Eigen::Vector3d(0.12 * back.x(), 0.12 * back.y(), 0.1), 0.0, &up,
                           &residual, posture)) {
        AddReach(side, up, 0.1);
      }
      stand_up();
      AddReach(side, kRest, 0.2);
      step_back();
      break;
    }
    case Behaviour::kPickUpGesture:
    case Behaviour::kPutDownGesture: {
      if (side != Side::kRight) {
        result.reason = "gestures are made with the right arm (the smartwatch's)";
        return result;
      }
      constexpr Stream g = Stream::kGesture;
      const bool sloppy = Uniform(g, 0.0, 1.0) < config_.sloppy_gesture_probability;
      const double amplitude =
          sloppy ? Uniform(g, 0.15, 0.3) : Normal(g, 1.0, config_.gesture_amplitude_sd, 0.75, 1.25);
      current_.sloppy = sloppy;
      const ArmPose& goal = b == Behaviour::kPickUpGesture ? kGestureUp : kGestureDown;
      // the stroke, hold and return are what the gesture models were trained on; the lead-in to
      // the ready pose is a reach, and a short pause before the stroke
      AddReach(side, kReady, 0.15);
      AddWait(pace_ * Uniform(g, 0.1, 0.25));
      ArmPose stroke{};
      for (std::size_t i = 0; i < 4; ++i) {
        // every performance slightly different: amplitude and a little per-joint scatter
        stroke[i] = kReady[i] + amplitude * (goal[i] - kReady[i]) + Normal(g, 0.0, 0.04, -0.1, 0.1);
      }
      const double stroke_s =
          Normal(g, config_.gesture_stroke_mean_s, config_.gesture_stroke_sd_s, 0.3, 1.0);
      AddMark(1);
      AddArm(side, stroke, stroke_s);
      AddWait(Normal(g, config_.gesture_hold_mean_s, config_.gesture_hold_sd_s, 0.1, 0.6));
      AddArm(side, kReady, stroke_s * Normal(g, 1.25, 0.1, 1.0, 1.6));
      AddMark(2);
      break;
    }
    case Behaviour::kInspect: {
      constexpr Stream i = Stream::kInspect;
      const double total =
          std::clamp(LogNormal(i, config_.inspect_median_s, config_.inspect_log_sigma), 1.5, 30.0);
      AddReach(side, kChest, 0.15);
      // turn the object back and forth with the wrist, about 1.2 s per half turn
      double left = total - 0.8;
      ArmPose turned = kChest;
      double sign = 1.0;
      while (left > 0.3 && plan_size_ < kMaxSegments - 3) {
        const double half = std::min(left, Normal(i, 1.2, 0.2, 0.7, 1.8));
        turned[3] = sign * Normal(i, 0.9, 0.1, 0.6, 1.15);
        AddArm(side, turned, half);
        left -= half;
        sign = -sign;
      }
      turned[3] = 0.0;
      AddArm(side, turned, 0.5);
      AddReach(side, kCarry, 0.15);
      break;
    }
    case Behaviour::kPutIntoBox: {
      // stand beside the box, on the side away from the table's centre line (y), facing it
      const double away = request.point.y() >= config_.obstacle_center.y() ? 1.0 : -1.0;
      const Eigen::Vector3d stand_world(request.point.x(), request.point.y() + away * 0.3,
                                        std::atan2(-away, 0.0));
      const Eigen::Vector3d box_stand = JointBase(stand_world);
      stand_up();
      AddWalk(base_now, box_stand);
      // drop it from a little above the rim (the lowest height the hand reaches there)
      bool reachable = false;
      Eigen::Vector3d drop = Eigen::Vector3d::Zero();
      for (double above = 0.15; above <= 0.45 && !reachable; above += 0.05) {
        drop = hand_for_object(request.point + Eigen::Vector3d(0, 0, above),
                               WrapToNear(box_stand.z(), base_now.z()) - base_now.z());
        reachable =
            reach_.PlanReachAnyPosture(data, side, box_stand, drop, &q, &posture, &residual);
      }
      if (!reachable) return reject_reach(drop);
      adopt(posture);
      AddReach(side, q, 0.15);  // anywhere over the box's opening will do
      Segment& release = Push(SegmentKind::kRelease);
      release.side = side_index;
      AddWait(0.15);
      stand_up();
      AddReach(side, kRest, 0.2);
      AddWalk(box_stand, request.return_to ? JointBase(*request.return_to) : base_now);
      break;
    }
    case Behaviour::kFetch: {
      const Eigen::Vector3d object = object_position(request.object);
      const Eigen::Vector2d from_world = base_now.head<2>() + body_origin_.head<2>();
      Eigen::Vector2d toward = object.head<2>() - from_world;
      if (toward.norm() < 1e-6) toward = Eigen::Vector2d(1, 0);
      toward.normalize();
      // Where to stand: 0.3 m before the object on the way from here, else (that place is in
      // the table's way, or the object out of reach from it: an object Baxter's gripper holds
      // beside the table) the nearest place around it, turning the approach 30 degrees at a
      // time either way. Like a step (ReachPlanner::FindStand), a place may keep as close to
      // the table as the operator already stands, never closer.
      const double least_clearance = std::min(0.0, reach_.Clearance(base_now.head<2>())) - 1e-9;
      // Of those places the first from which the hand gets within kPreciseReach... of the
      // object, else the first within the reach tolerance: a reach accepted at 2-3 cm left the
      // hand 5-6 cm from an object on the youBot's plate, beyond its grasp (campaign seeds 1022,
      // 1179), where another side reached it.
      const auto reaches = [&](const Eigen::Vector3d& stand_at, double within) {
        for (const Posture& candidate : kPostures) {
          if (reach_.PlanReach(data, side, stand_at, object, 0.0, &q, &residual, candidate) &&
              residual <= within) {
            posture = candidate;
            return true;
          }
        }
        return false;
      };
      Eigen::Vector3d floor_stand = base_now;
      bool found = false;
      for (const double within : {kPreciseFetch, config_.reach_tolerance}) {
        for (int k = 0; k < 12 && !found; ++k) {
          // 0, +30, -30, +60, -60, ... 180 degrees
          const double a = (k % 2 == 1 ? 1.0 : -1.0) * ((k + 1) / 2) * std::numbers::pi / 6;
          const Eigen::Vector2d dir(std::cos(a) * toward.x() - std::sin(a) * toward.y(),
                                    std::sin(a) * toward.x() + std::cos(a) * toward.y());
          const Eigen::Vector2d stand_xy = object.head<2>() - 0.3 * dir;
          const Eigen::Vector3d stand_at =
              JointBase(Eigen::Vector3d(stand_xy.x(), stand_xy.y(), std::atan2(dir.y(), dir.x())));
          if (reach_.Clearance(stand_at.head<2>()) < least_clearance) continue;
          // squat and bend over it, then in: the posture that reaches the object itself
          const bool ok_reach = reaches(stand_at, within);
          if (ok_reach) {
            floor_stand = stand_at;
            found = true;
          }
        }
      }
      if (!found) return reject_reach(object);
      stand_up();
      AddWalk(base_now, floor_stand);
      const ArmPose at_object = q;
      ArmPose over = at_object;
      const bool from_above =
          reach_.PlanReach(data, side, floor_stand, object + Eigen::Vector3d(0, 0, 0.08), 0.0,
                           &over, &residual, posture);
      adopt(posture);
      AddReach(side, from_above ? over : at_object, 0.1);
      AddReach(side, at_object, 0.03);
      Segment& attach = Push(SegmentKind::kAttach);
      attach.side = side_index;
      attach.object = request.object;
      attach.upright = true;
      AddWait(0.15);
      stand_up();
      AddReach(side, kCarry, 0.15);
      AddWalk(floor_stand, JointBase(request.base));
      break;
    }
    case Behaviour::kFinalCheck: {
      // look at the faulty box, the table, the non-faulty box (turning the body), then back
      // a glance at each (fixations of a few hundred ms each), the body turning between them
      const double total = std::clamp(LogNormal(Stream::kFinalCheck, config_.final_check_median_s,
                                                config_.final_check_log_sigma),
                                      2.5, 30.0);
      const double yaw0 = base_now.z();
      const double look = 0.5, turn = TurnSeconds(look);
      const double dwell = std::max(0.2, (total - 4.0 * turn) / 3.0);
      AddYaw(yaw0 + look, turn);
      AddWait(dwell);
      AddYaw(yaw0, turn);
      AddWait(dwell);
      AddYaw(yaw0 - look, turn);
      AddWait(dwell);
      AddYaw(yaw0, turn);
      break;
    }
    case Behaviour::kPose: {
      if (!std::isfinite(request.posture[0]) || !std::isfinite(request.posture[1]) ||
          !std::all_of(request.arm.begin(), request.arm.end(),
                       [](double v) { return std::isfinite(v); })) {
        result.reason = "pose with a non-finite joint value";
        return result;
      }
      if (!(request.duration > 0)) {
        result.reason = "a pose needs a duration > 0";
        return result;
      }
      // one segment for the trunk and the arm together, exactly as long as asked (the caller
      // draws the variability; Fitts' law and the posture speeds are for goal-directed reaches)
      Segment& move = Push(SegmentKind::kJoints);
      for (int i = 0; i < 4; ++i) {
        const auto k = static_cast<std::size_t>(off + i);
        move.mask |= 1u << k;
        move.target[k] = std::clamp(request.arm[static_cast<std::size_t>(i)], lower_[k], upper_[k]);
        planned_arm_[side_k][static_cast<std::size_t>(i)] = move.target[k];
      }
      for (int i = 0; i < 2; ++i) {
        const auto k = static_cast<std::size_t>(kPostureOffset + i);
        move.mask |= 1u << k;
        move.target[k] =
            std::clamp(request.posture[static_cast<std::size_t>(i)], lower_[k], upper_[k]);
        planned_posture_[static_cast<std::size_t>(i)] = move.target[k];
      }
      move.duration = request.duration;
      break;
    }
  }
  (void)arm_now;
  FlushPosture();
  active_ = true;
  segment_ = 0;
  segment_started_ = false;
  failure_ = {};
  current_.id = next_id_++;
  ++started_[static_cast<std::size_t>(b)];  // the next one of this kind draws anew
  result.accepted = true;
  result.id = current_.id;
  return result;
}

}  // namespace conchrc::twin
