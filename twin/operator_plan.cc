// The operator model's plan builders: the seeded draws of a human's variability and the motion
// segments a behaviour is planned into (see operator_model.h). Start-time only.
#include <algorithm>
#include <cmath>
#include <cstdint>
#include <cstdio>
#include <cstdlib>
#include <vector>

#include "twin/operator_model.h"
#include "twin/operator_motion.h"
#include "twin/operator_reach.h"
#include "twin/operator_route.h"

namespace conchrc::twin {

OperatorModel::StreamEngine::result_type OperatorModel::StreamEngine::operator()() {
  std::uint64_t z = (state += 0x9e3779b97f4a7c15ULL);
  z = (z ^ (z >> 30)) * 0xbf58476d1ce4e5b9ULL;
  z = (z ^ (z >> 27)) * 0x94d049bb133111ebULL;
  return z ^ (z >> 31);
}

void OperatorModel::SeedStreams(Behaviour behaviour) {
  // (stream seed, kind, ordinal) -> one behaviour seed; then one engine per quantity. Each mix
  // goes through SplitMix64's output function, so neighbouring ordinals or streams are unrelated.
  StreamEngine mix{stream_seed_ ^ (static_cast<std::uint64_t>(behaviour) << 32)};
  mix.state ^= static_cast<std::uint64_t>(started_[static_cast<std::size_t>(behaviour)]);
  const std::uint64_t base = mix();
  for (std::size_t s = 0; s < streams_.size(); ++s) {
    StreamEngine quantity{base ^ (0x632be59bd9b4e019ULL * (s + 1))};
    streams_[s].state = quantity();
  }
}

double OperatorModel::LogNormal(Stream stream, double median, double log_sigma) {
  std::normal_distribution<double> normal(0.0, 1.0);
  return median * std::exp(log_sigma * normal(Draws(stream)));
}

double OperatorModel::Normal(Stream stream, double mean, double sd, double lo, double hi) {
  std::normal_distribution<double> normal(0.0, 1.0);
  return std::clamp(mean + sd * normal(Draws(stream)), lo, hi);
}

double OperatorModel::Uniform(Stream stream, double lo, double hi) {
  return std::uniform_real_distribution<double>(lo, hi)(Draws(stream));
}

double OperatorModel::DrawReactionTime() {
  return std::clamp(
      LogNormal(Stream::kReaction, config_.reaction_median_s, config_.reaction_log_sigma),
      config_.reaction_min_s, config_.reaction_max_s);
}

bool OperatorModel::DrawDeviation() {
  // the caller's generator: one draw per suggestion, whatever the plans drew
  return std::uniform_real_distribution<double>(0.0, 1.0)(rng_) < config_.deviation_probability;
}

Eigen::Vector3d OperatorModel::JointBase(const Eigen::Vector3d& world) const {
  return Eigen::Vector3d(world.x() - body_origin_.x(), world.y() - body_origin_.y(), world.z());
}

OperatorModel::Segment& OperatorModel::Push(SegmentKind kind) {
  if (plan_size_ >= kMaxSegments) {
    std::fprintf(stderr, "operator model: plan longer than %d segments\n", kMaxSegments);
    std::abort();
  }
  // anything but an arm motion after a posture change: the trunk moves first, on its own
  if (kind != SegmentKind::kJoints && posture_pending_) FlushPosture();
  Segment& segment = plan_[static_cast<std::size_t>(plan_size_++)];
  segment = Segment{};
  segment.kind = kind;
  return segment;
}

void OperatorModel::AddWait(double seconds) { Push(SegmentKind::kWait).duration = seconds; }

void OperatorModel::AddMark(int mark) { Push(SegmentKind::kMark).mark = mark; }

void OperatorModel::AddArm(Side side, const ArmPose& q, double seconds) {
  const int first = ArmOffset(side);
  const auto s = static_cast<std::size_t>(side == Side::kRight ? 0 : 1);
  Segment& segment = Push(SegmentKind::kJoints);
  for (int i = 0; i < 4; ++i) {
    const auto k = static_cast<std::size_t>(first + i);
    segment.mask |= 1u << k;
    segment.target[k] = std::clamp(q[static_cast<std::size_t>(i)], lower_[k], upper_[k]);
    planned_arm_[s][static_cast<std::size_t>(i)] = segment.target[k];
  }
  segment.duration = seconds;
  if (posture_pending_) {
    // the trunk leans (or straightens) with the arm: the slower of the two sets the pace
    for (int i = 0; i < 2; ++i) {
      const auto k = static_cast<std::size_t>(kPostureOffset + i);
      segment.mask |= 1u << k;
      segment.target[k] = planned_posture_[static_cast<std::size_t>(i)];
    }
    segment.duration = std::max(seconds, posture_seconds_);
    posture_pending_ = false;
  }
}

void OperatorModel::AddReach(Side side, const ArmPose& q, double width) {
  const auto s = static_cast<std::size_t>(side == Side::kRight ? 0 : 1);
  const Posture from_posture = posture_pending_ ? posture_from_ : planned_posture_;
  const Eigen::Vector3d from = reach_.HandAt(side, planned_base_, from_posture, planned_arm_[s]);
  const Eigen::Vector3d to = reach_.HandAt(side, planned_base_, planned_posture_, q);
  const double bits = std::log2((to - from).norm() / std::max(width, 1e-3) + 1.0);
  const double seconds =
      pace_ * (config_.fitts_a_s + config_.fitts_b_s * bits) *
      std::clamp(LogNormal(Stream::kArm, 1.0, config_.arm_duration_log_sigma), 0.7, 1.5);
  AddArm(side, q, std::max(seconds, config_.arm_min_s));
}

double OperatorModel::TurnSeconds(double amount) const {
  return pace_ * (config_.turn_base_s + std::abs(amount) / config_.turn_speed);
}

void OperatorModel::AddYaw(double yaw, double seconds) {
  FlushPosture();
  Segment& segment = Push(SegmentKind::kJoints);
  segment.mask = 1u << 2;
  segment.target[2] = yaw;
  segment.duration = seconds;
  planned_base_.z() = yaw;
}

void OperatorModel::AddBaseLine(double x, double y, double speed, double yaw, double turn_seconds) {
  Segment& segment = Push(SegmentKind::kBase);
  segment.target[0] = x;
  segment.target[1] = y;
  segment.speed = speed;
  segment.acceleration = config_.walk_acceleration;
  if (std::abs(yaw - planned_base_.z()) > 0.05) {
    segment.mask = 1u << 2;
    segment.target[2] = yaw;
    segment.duration = turn_seconds;  // BeginSegment makes it at least the walk's
  }
  planned_base_ = Eigen::Vector3d(x, y, yaw);
}

// `from` and `to` are base poses in joint coordinates (x, y relative to the body origin; yaw).
// A person turns while walking: each leg turns the body towards where it goes (the last towards
// the goal's direction) as it walks, at most at the turning rate. Up to side_step_max they side
// step, turning on the way; further they walk around the table.
void OperatorModel::AddWalk(const Eigen::Vector3d& from, const Eigen::Vector3d& to) {
  FlushPosture();
  planned_base_ = from;
  const double speed = Normal(Stream::kWalk, config_.walk_speed_mean, config_.walk_speed_sd,
                              config_.walk_speed_min, config_.walk_speed_max) /
                       pace_;
  const Eigen::Vector2d a = from.head<2>(), b = to.head<2>();
  const double distance = (b - a).norm();
  const double goal_yaw = WrapToNear(to.z(), from.z());
  if (distance > config_.side_step_max) {
    const Eigen::Vector2d origin = body_origin_.head<2>();
    // 1 cm inside the grown table: a path along its edge (where the operator stands) is clear
    const Eigen::Vector2d grow = Eigen::Vector2d::Constant(config_.body_radius - 0.01);
    const Eigen::Vector2d lo = config_.obstacle_center - config_.obstacle_half_size - grow - origin;
    const Eigen::Vector2d hi = config_.obstacle_center + config_.obstacle_half_size + grow - origin;
    const bool obstacle = config_.obstacle_half_size.minCoeff() > 0.0;
    const std::vector<Eigen::Vector2d> path =
        obstacle ? RoutePath(a, b, lo, hi) : std::vector<Eigen::Vector2d>{b};
    Eigen::Vector2d here = a;
    for (std::size_t i = 0; i < path.size(); ++i) {
      const Eigen::Vector2d leg = path[i] - here;
      if (leg.norm() < 1e-6) continue;
      const bool last = i + 1 == path.size();
      // face the way to go; on the last leg, the way the goal faces once it is near
      const double heading =
          last ? goal_yaw : WrapToNear(std::atan2(leg.y(), leg.x()), planned_base_.z());
      AddBaseLine(path[i].x(), path[i].y(), speed, heading,
                  TurnSeconds(heading - planned_base_.z()));
      here = path[i];
    }
  } else if (distance > 1e-4) {
    AddBaseLine(b.x(), b.y(), std::min(speed, config_.side_step_speed), goal_yaw,
                TurnSeconds(goal_yaw - from.z()));
  }
  if (std::abs(goal_yaw - planned_base_.z()) > 0.05) {
    AddYaw(goal_yaw, TurnSeconds(goal_yaw - planned_base_.z()));
  }
  planned_base_ = Eigen::Vector3d(b.x(), b.y(), goal_yaw);
  Push(SegmentKind::kSettleBase).duration = 3.0;
}

void OperatorModel::AddPosture(const Posture& posture) {
  if (std::abs(posture[0] - planned_posture_[0]) < 1e-6 &&
      std::abs(posture[1] - planned_posture_[1]) < 1e-6) {
    return;
  }
  if (!posture_pending_) posture_from_ = planned_posture_;
  posture_seconds_ = pace_ * PostureSeconds(posture_from_, posture);
  planned_posture_ = posture;
  posture_pending_ = true;
}

void OperatorModel::FlushPosture() {
  if (!posture_pending_) return;
  posture_pending_ = false;
  Segment& segment = Push(SegmentKind::kJoints);
  for (int i = 0; i < 2; ++i) {
    const auto k = static_cast<std::size_t>(kPostureOffset + i);
    segment.mask |= 1u << k;
    segment.target[k] =
        std::clamp(planned_posture_[static_cast<std::size_t>(i)], lower_[k], upper_[k]);
  }
  segment.duration = posture_seconds_;
}

}  // namespace conchrc::twin
