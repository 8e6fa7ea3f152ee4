// The operator model's plan builders: the seeded draws of a human's variability and the motion
// segments a behaviour is planned into (see operator_model.h). Start-time only.
#include <algorithm>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <vector>

#include "twin/operator_model.h"
#include "twin/operator_motion.h"
#include "twin/operator_route.h"

namespace conchrc::twin {

double OperatorModel::LogNormal(double median, double log_sigma) {
  std::normal_distribution<double> normal(0.0, 1.0);
  return median * std::exp(log_sigma * normal(rng_));
}

double OperatorModel::Normal(double mean, double sd, double lo, double hi) {
  std::normal_distribution<double> normal(0.0, 1.0);
  return std::clamp(mean + sd * normal(rng_), lo, hi);
}

double OperatorModel::DrawReactionTime() {
  return std::clamp(LogNormal(config_.reaction_median_s, config_.reaction_log_sigma),
                    config_.reaction_min_s, config_.reaction_max_s);
}

bool OperatorModel::DrawDeviation() {
  return std::uniform_real_distribution<double>(0.0, 1.0)(rng_) < config_.deviation_probability;
}

double OperatorModel::ArmSeconds(double nominal) {
  return nominal * std::clamp(LogNormal(1.0, config_.arm_duration_log_sigma), 0.6, 1.8);
}

Eigen::Vector3d OperatorModel::JointBase(const Eigen::Vector3d& world) const {
  return Eigen::Vector3d(world.x() - body_origin_.x(), world.y() - body_origin_.y(), world.z());
}

OperatorModel::Segment& OperatorModel::Push(SegmentKind kind) {
  if (plan_size_ >= kMaxSegments) {
    std::fprintf(stderr, "operator model: plan longer than %d segments\n", kMaxSegments);
    std::abort();
  }
  Segment& segment = plan_[static_cast<std::size_t>(plan_size_++)];
  segment = Segment{};
  segment.kind = kind;
  return segment;
}

void OperatorModel::AddWait(double seconds) { Push(SegmentKind::kWait).duration = seconds; }

void OperatorModel::AddMark(int mark) { Push(SegmentKind::kMark).mark = mark; }

void OperatorModel::AddArm(Side side, const ArmPose& q, double seconds) {
  Segment& segment = Push(SegmentKind::kJoints);
  segment.first = ArmOffset(side);
  segment.count = 4;
  for (int i = 0; i < 4; ++i) {
    const auto k = static_cast<std::size_t>(segment.first + i);
    segment.target[k] = std::clamp(q[static_cast<std::size_t>(i)], lower_[k], upper_[k]);
  }
  segment.duration = seconds;
}

void OperatorModel::AddYaw(double yaw, double seconds) {
  Segment& segment = Push(SegmentKind::kJoints);
  segment.first = 2;
  segment.count = 1;
  segment.target[2] = yaw;
  segment.duration = seconds;
}

void OperatorModel::AddBaseLine(double x, double y, double speed) {
  Segment& segment = Push(SegmentKind::kBase);
  segment.target[0] = x;
  segment.target[1] = y;
  segment.speed = speed;
  segment.acceleration = config_.walk_acceleration;
}

// `from` and `to` are base poses in joint coordinates (x, y relative to the body origin; yaw).
// A person turns towards where they go, walks, and turns to face the goal direction; a short
// step (under 0.4 m) is taken sideways without turning.
void OperatorModel::AddWalk(const Eigen::Vector3d& from, const Eigen::Vector3d& to) {
  const double speed = Normal(config_.walk_speed_mean, config_.walk_speed_sd,
                              config_.walk_speed_min, config_.walk_speed_max);
  double yaw = from.z();
  const auto turn = [&](double heading) {
    heading = WrapToNear(heading, yaw);
    const double amount = std::abs(heading - yaw);
    if (amount > 0.05) AddYaw(heading, amount / config_.turn_speed + 0.3);
    yaw = heading;
  };
  const Eigen::Vector2d a = from.head<2>(), b = to.head<2>();
  const double distance = (b - a).norm();
  if (distance >= 0.4) {
    const Eigen::Vector2d origin = body_origin_.head<2>();
    const Eigen::Vector2d grow = Eigen::Vector2d::Constant(config_.body_radius);
    const Eigen::Vector2d lo = config_.obstacle_center - config_.obstacle_half_size - grow - origin;
    const Eigen::Vector2d hi = config_.obstacle_center + config_.obstacle_half_size + grow - origin;
    const bool obstacle = config_.obstacle_half_size.minCoeff() > 0.0;
    const std::vector<Eigen::Vector2d> path =
        obstacle ? RoutePath(a, b, lo, hi) : std::vector<Eigen::Vector2d>{b};
    Eigen::Vector2d here = a;
    for (const Eigen::Vector2d& p : path) {
      const Eigen::Vector2d leg = p - here;
      if (leg.norm() < 1e-6) continue;
      turn(std::atan2(leg.y(), leg.x()));
      AddBaseLine(p.x(), p.y(), speed);
      here = p;
    }
  } else if (distance > 1e-4) {
    AddBaseLine(b.x(), b.y(), std::min(speed, 0.5));
  }
  turn(to.z());
  Push(SegmentKind::kSettleBase).duration = 3.0;
}

void OperatorModel::AddPosture(const Posture& posture, double seconds) {
  if (std::abs(posture[0] - planned_posture_[0]) < 1e-6 &&
      std::abs(posture[1] - planned_posture_[1]) < 1e-6) {
    return;
  }
  Segment& segment = Push(SegmentKind::kJoints);
  segment.first = kPostureOffset;
  segment.count = 2;
  for (int i = 0; i < 2; ++i) {
    const auto k = static_cast<std::size_t>(kPostureOffset + i);
    segment.target[k] = std::clamp(posture[static_cast<std::size_t>(i)], lower_[k], upper_[k]);
  }
  segment.duration = seconds;
  planned_posture_ = posture;
}

}  // namespace conchrc::twin
