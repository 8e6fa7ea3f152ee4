#include "twin/operator_model.h"

#include <Eigen/Dense>
#include <algorithm>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <stdexcept>
#include <vector>

#include "control/attachment.h"

namespace conchrc::twin {
namespace {

constexpr double kPi = 3.14159265358979323846;

// Joint order of the model: base, then right arm, then left arm (flex, abd, elbow, wrist).
constexpr std::array<const char*, OperatorModel::kJoints> kActuators = {
    "operator_x",
    "operator_y",
    "operator_yaw",
    "operator_right_shoulder_flex",
    "operator_right_shoulder_abd",
    "operator_right_elbow",
    "operator_right_wrist",
    "operator_left_shoulder_flex",
    "operator_left_shoulder_abd",
    "operator_left_elbow",
    "operator_left_wrist",
    "operator_crouch",
    "operator_bend",
};
constexpr std::array<const char*, 2> kHandSites = {"operator_right_hand_site",
                                                   "operator_left_hand_site"};

// Arm poses (flex, abd, elbow, wrist) [rad]; see operator_body.h for the joint signs.
using ArmPose = std::array<double, 4>;
constexpr ArmPose kRest = {0.15, 0.08, 0.35, 0.0};          // hanging, as the body's home
constexpr ArmPose kCarry = {0.45, 0.12, 1.35, 0.0};         // hand in front of the belly
constexpr ArmPose kChest = {0.85, 0.15, 1.6, 0.0};          // hand in front of the chest
constexpr ArmPose kReady = {0.25, 0.12, 1.45, 0.0};         // forearm forward, horizontal
constexpr ArmPose kGestureUp = {1.25, 0.15, 1.55, 0.35};    // forearm pointing up
constexpr ArmPose kGestureDown = {0.05, 0.10, 0.10, -0.3};  // arm hanging straight down

// A hand takes an object whose centre is this close to the hand site [m].
constexpr double kGraspReach = 0.05;
// [m] how close a precise reach (a put-down) gets the hand to its point where it can
constexpr double kPreciseReach = 0.005;

int ArmOffset(Side side) { return side == Side::kRight ? 3 : 7; }
constexpr int kPostureOffset = 11;  // crouch, bend

// Postures (crouch [m], bend [rad]) in the order a person tries them: upright, leaning over,
// then squatting down with the trunk bent (the floor).
using Posture = std::array<double, 2>;
constexpr Posture kUpright = {0.0, 0.0};
constexpr std::array<Posture, 7> kPostures = {
    {{0.0, 0.0}, {0.0, 0.35}, {0.0, 0.7}, {-0.08, 0.9}, {-0.2, 0.9}, {-0.35, 1.1}, {-0.45, 1.25}}};
// Seconds to move between postures: a full squat takes about 1.2 s, leaning about 0.7 s.
double PostureSeconds(const Posture& from, const Posture& to) {
  return 0.4 + 1.5 * std::abs(to[0] - from[0]) + 0.4 * std::abs(to[1] - from[1]);
}

// Minimum-jerk profile s(u) and ds/du on u in [0, 1].
double MinJerk(double u) { return u * u * u * (10.0 + u * (-15.0 + 6.0 * u)); }
double MinJerkRate(double u) { return 30.0 * u * u * (1.0 - u) * (1.0 - u); }

double WrapToNear(double angle, double reference) {
  while (angle - reference > kPi) angle -= 2.0 * kPi;
  while (angle - reference < -kPi) angle += 2.0 * kPi;
  return angle;
}

// Whether the segment a-b enters the axis-aligned rectangle [lo, hi] (Liang-Barsky).
bool SegmentHitsBox(const Eigen::Vector2d& a, const Eigen::Vector2d& b, const Eigen::Vector2d& lo,
                    const Eigen::Vector2d& hi) {
  double t0 = 0.0, t1 = 1.0;
  const Eigen::Vector2d d = b - a;
  for (int k = 0; k < 2; ++k) {
    const double p[2] = {-d[k], d[k]};
    const double q[2] = {a[k] - lo[k], hi[k] - a[k]};
    for (int i = 0; i < 2; ++i) {
      if (std::abs(p[i]) < 1e-12) {
        if (q[i] < 0) return false;
        continue;
      }
      const double r = q[i] / p[i];
      if (p[i] < 0) {
        t0 = std::max(t0, r);
      } else {
        t1 = std::min(t1, r);
      }
      if (t0 > t1) return false;
    }
  }
  return t1 - t0 > 1e-9;
}

// A floor path from a to b around the rectangle: direct, via one corner or via two adjacent
// corners of the rectangle grown by a small clearance, the shortest that is clear.
std::vector<Eigen::Vector2d> RoutePath(const Eigen::Vector2d& a, const Eigen::Vector2d& b,
                                       const Eigen::Vector2d& lo, const Eigen::Vector2d& hi) {
  if ((hi - lo).minCoeff() <= 0.0 || !SegmentHitsBox(a, b, lo, hi)) return {b};
  const double c = 0.05;
  const std::array<Eigen::Vector2d, 4> corners = {
      Eigen::Vector2d(lo.x() - c, lo.y() - c), Eigen::Vector2d(hi.x() + c, lo.y() - c),
      Eigen::Vector2d(hi.x() + c, hi.y() + c), Eigen::Vector2d(lo.x() - c, hi.y() + c)};
  std::vector<Eigen::Vector2d> best;
  double best_length = 1e300;
  for (int i = 0; i < 4; ++i) {
    const auto& p = corners[static_cast<std::size_t>(i)];
    if (!SegmentHitsBox(a, p, lo, hi) && !SegmentHitsBox(p, b, lo, hi)) {
      const double length = (p - a).norm() + (b - p).norm();
      if (length < best_length) best_length = length, best = {p, b};
    }
    for (const int j : {(i + 1) % 4, (i + 3) % 4}) {
      const auto& q = corners[static_cast<std::size_t>(j)];
      if (!SegmentHitsBox(a, p, lo, hi) && !SegmentHitsBox(p, q, lo, hi) &&
          !SegmentHitsBox(q, b, lo, hi)) {
        const double length = (p - a).norm() + (q - p).norm() + (b - q).norm();
        if (length < best_length) best_length = length, best = {p, q, b};
      }
    }
  }
  if (best.empty()) best = {b};  // start or goal inside the rectangle: walk straight
  return best;
}

// Trapezoidal (or triangular) profile of a straight walk of `length`: duration, and distance
// and speed at time `t`.
double TrapezoidDuration(double length, double speed, double acceleration) {
  if (length * acceleration < speed * speed) return 2.0 * std::sqrt(length / acceleration);
  return length / speed + speed / acceleration;
}
void TrapezoidAt(double t, double length, double speed, double acceleration, double* s, double* v) {
  const double total = TrapezoidDuration(length, speed, acceleration);
  const double peak = std::min(speed, std::sqrt(length * acceleration));
  const double ta = peak / acceleration;
  t = std::clamp(t, 0.0, total);
  if (t < ta) {
    *s = 0.5 * acceleration * t * t;
    *v = acceleration * t;
  } else if (t < total - ta) {
    *s = 0.5 * acceleration * ta * ta + peak * (t - ta);
    *v = peak;
  } else {
    const double r = total - t;
    *s = length - 0.5 * acceleration * r * r;
    *v = acceleration * r;
  }
}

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
  }
  return "unknown";
}

std::string_view ToString(AckResult result) {
  return result == AckResult::kDone ? "done" : "failed";
}

OperatorWelds MakeOperatorWelds(const Cell& cell, mjModel* model) {
  OperatorWelds welds;
  welds.model = model;
  if (cell.objects().size() > static_cast<std::size_t>(OperatorWelds::kMaxObjects)) {
    throw std::invalid_argument("operator model: at most " +
                                std::to_string(OperatorWelds::kMaxObjects) +
                                " objects, the cell has " + std::to_string(cell.objects().size()));
  }
  welds.objects = static_cast<int>(cell.objects().size());
  for (int i = 0; i < welds.objects; ++i) {
    const auto index = static_cast<std::size_t>(i);
    const int body = cell.objects()[index].body;
    welds.object_body[index] = body;
    if (model != nullptr && model->body_geomnum[body] > 0) {
      welds.object_contype[index] = model->geom_contype[model->body_geomadr[body]];
      welds.object_conaffinity[index] = model->geom_conaffinity[model->body_geomadr[body]];
    }
    for (int s = 0; s < 2; ++s) {
      welds.weld[static_cast<std::size_t>(s)][index] =
          cell.WeldId(kHandSites[static_cast<std::size_t>(s)], i);
    }
  }
  return welds;
}

OperatorModel::OperatorModel(OperatorModelConfig config, std::mt19937_64& rng, OperatorWelds welds)
    : config_(config), rng_(rng), welds_(welds) {
  for (int i = 0; i < kJoints; ++i) {
    actuator_names_[static_cast<std::size_t>(i)] = kActuators[static_cast<std::size_t>(i)];
  }
  const auto probability = [](double p) { return p >= 0.0 && p <= 1.0; };
  if (!probability(config.sloppy_gesture_probability) ||
      !probability(config.deviation_probability) || !(config.reaction_median_s > 0) ||
      !(config.walk_speed_mean > 0) || !(config.walk_acceleration > 0) ||
      !(config.turn_speed > 0) || !(config.reach_tolerance > 0) || !(config.walk_tolerance > 0) ||
      !(config.reaction_min_s <= config.reaction_max_s) ||
      !(config.walk_speed_min > 0 && config.walk_speed_min <= config.walk_speed_max)) {
    throw control::ControllerConfigError(
        "operator model: probabilities must be 0..1, durations, speeds and tolerances > 0, "
        "minima <= maxima");
  }
}

OperatorModel::~OperatorModel() = default;

std::span<const std::string> OperatorModel::claimed_actuators() const { return actuator_names_; }

void OperatorModel::Start(const mjModel& model, const mjData& data) {
  for (int i = 0; i < kJoints; ++i) {
    const auto k = static_cast<std::size_t>(i);
    const int a = mj_name2id(&model, mjOBJ_ACTUATOR, kActuators[k]);
    if (a < 0 || model.actuator_trntype[a] != mjTRN_JOINT) {
      throw control::ControllerConfigError(std::string("operator model: no joint actuator ") +
                                           kActuators[k]);
    }
    const int j = model.actuator_trnid[2 * a];
    actuator_[k] = a;
    qpos_[k] = model.jnt_qposadr[j];
    dof_[k] = model.jnt_dofadr[j];
    kp_[k] = model.actuator_gainprm[a * mjNGAIN];
    kv_[k] = -model.actuator_biasprm[a * mjNBIAS + 2];
    if (!(kp_[k] > 0)) {
      throw control::ControllerConfigError(std::string("operator model: ") + kActuators[k] +
                                           " is not a position servo");
    }
    lower_[k] = model.jnt_limited[j] ? model.jnt_range[2 * j] : -1e300;
    upper_[k] = model.jnt_limited[j] ? model.jnt_range[2 * j + 1] : 1e300;
    ref_[k] = data.qpos[qpos_[k]];
    ref_velocity_[k] = 0.0;
  }
  for (int s = 0; s < 2; ++s) {
    const auto k = static_cast<std::size_t>(s);
    hand_site_[k] = mj_name2id(&model, mjOBJ_SITE, kHandSites[k]);
    if (hand_site_[k] < 0) {
      throw control::ControllerConfigError(std::string("operator model: no site ") + kHandSites[k]);
    }
  }
  const int body = mj_name2id(&model, mjOBJ_BODY, "operator");
  if (body < 0) throw control::ControllerConfigError("operator model: no body `operator`");
  body_origin_ = Eigen::Vector3d(model.body_pos[3 * body], model.body_pos[3 * body + 1],
                                 model.body_pos[3 * body + 2]);
  model_ = &model;
  scratch_ = MakeData(model);
  active_ = false;
  plan_size_ = segment_ = 0;
}

// --- planning -------------------------------------------------------------------------------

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

double OperatorModel::Clearance(const Eigen::Vector2d& base) const {
  if (config_.obstacle_half_size.minCoeff() <= 0.0) return 1e300;
  const Eigen::Vector2d world = base + body_origin_.head<2>();
  const Eigen::Vector2d d = (world - config_.obstacle_center).cwiseAbs() -
                            config_.obstacle_half_size -
                            Eigen::Vector2d::Constant(config_.body_radius);
  return d.maxCoeff();
}

bool OperatorModel::FindStand(const mjData& data, Side side, const Eigen::Vector3d& base,
                              const Eigen::Vector3d& point, double tolerance,
                              Eigen::Vector3d* stand, ArmPose* arm, Posture* posture,
                              double* residual) {
  // A person steps closer before bending over, and bends before squatting: for each posture in
  // order of effort, the present place, then steps of 5 cm towards the point or, where the table
  // is in the way, sideways along it (bringing the other shoulder in line with a point off to
  // one side).
  const Eigen::Vector2d target = point.head<2>() - body_origin_.head<2>();
  Eigen::Vector2d toward = target - base.head<2>();
  const bool can_step = toward.norm() >= 1e-6;
  if (can_step) toward.normalize();
  const Eigen::Vector2d sideways(-std::sin(base.z()), std::cos(base.z()));
  // A step may keep as close to the table as the operator already stands (a walk ends a few
  // micrometres short of its goal, which may be on the inflated edge), never closer.
  const double least_clearance = std::min(0.0, Clearance(base.head<2>())) - 1e-9;
  double best = 1e300;
  for (const Posture& candidate : kPostures) {
    bool toward_blocked = !can_step;
    for (double step = 0.0; step <= config_.max_step + 1e-9; step += 0.05) {
      const std::array<Eigen::Vector2d, 3> directions = {toward, sideways, -sideways};
      for (std::size_t k = 0; k < directions.size(); ++k) {
        if (step == 0.0 && k > 0) break;
        if (k == 0 && step > 0.0 && toward_blocked) continue;
        const Eigen::Vector2d xy = base.head<2>() + step * directions[k];
        if (step > 0.0 && Clearance(xy) < least_clearance) {
          if (k == 0) toward_blocked = true;
          continue;
        }
        const Eigen::Vector3d place(xy.x(), xy.y(), base.z());
        if (PlanReach(data, side, place, point, 0.0, arm, residual, candidate) &&
            *residual <= tolerance) {
          *stand = place;
          *posture = candidate;
          return true;
        }
        if (step == 0.0) best = std::min(best, *residual);
      }
    }
  }
  *stand = base;
  *residual = best;
  return false;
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

bool OperatorModel::PlanReach(const mjData& data, Side side, const Eigen::Vector3d& base,
                              const Eigen::Vector3d& point, double wrist, ArmPose* arm,
                              double* residual, const Posture& posture) {
  const mjModel& m = *model_;
  mjData* d = scratch_.get();
  mju_copy(d->qpos, data.qpos, m.nq);
  d->qpos[qpos_[0]] = base.x();
  d->qpos[qpos_[1]] = base.y();
  d->qpos[qpos_[2]] = base.z();
  for (int i = 0; i < 2; ++i) {
    const auto k = static_cast<std::size_t>(kPostureOffset + i);
    d->qpos[qpos_[k]] = std::clamp(posture[static_cast<std::size_t>(i)], lower_[k], upper_[k]);
  }
  const int off = ArmOffset(side);
  // start from a relaxed forward pose, so the solution is a natural one (elbow bent, not
  // flipped behind the body)
  const ArmPose seed = {0.6, 0.15, 1.0, wrist};
  for (int i = 0; i < 4; ++i) {
    const auto k = static_cast<std::size_t>(off + i);
    d->qpos[qpos_[k]] = std::clamp(seed[static_cast<std::size_t>(i)], lower_[k], upper_[k]);
  }
  std::vector<mjtNum> jacp(static_cast<std::size_t>(3 * m.nv));
  const int site = hand_site_[side == Side::kRight ? 0 : 1];
  double error_norm = 1e300;
  for (int iteration = 0; iteration < 200; ++iteration) {
    mj_kinematics(&m, d);
    mj_comPos(&m, d);
    const Eigen::Vector3d error =
        point - Eigen::Vector3d(d->site_xpos[3 * site], d->site_xpos[3 * site + 1],
                                d->site_xpos[3 * site + 2]);
    error_norm = error.norm();
    if (error_norm < 5e-4) break;
    mj_jacSite(&m, d, jacp.data(), nullptr, site);
    Eigen::Matrix3d jacobian;
    for (int c = 0; c < 3; ++c) {
      const int dof = dof_[static_cast<std::size_t>(off + c)];
      for (int r = 0; r < 3; ++r) jacobian(r, c) = jacp[static_cast<std::size_t>(r * m.nv + dof)];
    }
    // damped least squares: dq = J^T (J J^T + lambda^2 I)^-1 e
    const double lambda = 0.05;
    Eigen::Vector3d step = jacobian.transpose() * (jacobian * jacobian.transpose() +
                                                   lambda * lambda * Eigen::Matrix3d::Identity())
                                                      .ldlt()
                                                      .solve(error);
    const double largest = step.cwiseAbs().maxCoeff();
    if (largest > 0.2) step *= 0.2 / largest;
    for (int c = 0; c < 3; ++c) {
      const auto k = static_cast<std::size_t>(off + c);
      d->qpos[qpos_[k]] = std::clamp(d->qpos[qpos_[k]] + step[c], lower_[k], upper_[k]);
    }
  }
  for (int i = 0; i < 4; ++i) {
    (*arm)[static_cast<std::size_t>(i)] = d->qpos[qpos_[static_cast<std::size_t>(off + i)]];
  }
  *residual = error_norm;
  return error_norm <= config_.reach_tolerance;
}

bool OperatorModel::PlanReachAnyPosture(const mjData& data, Side side, const Eigen::Vector3d& base,
                                        const Eigen::Vector3d& point, ArmPose* arm,
                                        Posture* posture, double* residual) {
  double best = 1e300;
  for (const Posture& candidate : kPostures) {
    if (PlanReach(data, side, base, point, 0.0, arm, residual, candidate)) {
      *posture = candidate;
      return true;
    }
    best = std::min(best, *residual);
  }
  *residual = best;
  return false;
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
  current_ = OperatorAck{};
  current_.behaviour = b;
  current_.start_time = data.time;
  current_.motion_start = data.time;
  if (request.react) AddWait(DrawReactionTime());
  AddMark(0);

  // a reach of the hand to `point` from base pose `base` (joint coordinates), with an approach
  // from `lift` above; false (and the reason) when out of reach
  ArmPose q{};
  double residual = 0.0;
  Eigen::Vector3d stand = base_now;
  Posture posture = planned_posture_;
  const auto adopt = [&](const Posture& to) {
    AddPosture(to, PostureSeconds(planned_posture_, to));
  };
  const auto stand_up = [&] { adopt(kUpright); };
  // `approach`: the hand goes to point + approach first, then straight in (zero: directly)
  // `precise`: where the hand can, it gets within kPreciseReach of the point (a put-down lets go
  // of the object just above the table, not a free fall of up to reach_tolerance)
  const auto reach = [&](const Eigen::Vector3d& base, const Eigen::Vector3d& point,
                         const Eigen::Vector3d& approach, double seconds, bool precise = false) {
    // find where to stand (a step towards the point if needed) and how to bend, then reach
    if (!(precise &&
          FindStand(data, side, base, point, kPreciseReach, &stand, &q, &posture, &residual)) &&
        !FindStand(data, side, base, point, config_.reach_tolerance, &stand, &q, &posture,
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
      if (PlanReach(data, side, stand, point + approach, 0.0, &before, &before_residual, posture)) {
        AddArm(side, before, ArmSeconds(seconds));
        AddArm(side, q, ArmSeconds(0.5));
        return true;
      }
    }
    AddArm(side, q, ArmSeconds(seconds));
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
      b != Behaviour::kPutIntoBox && b != Behaviour::kFetch && b != Behaviour::kIdle) {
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
      if (!reach(base_now, request.point, Eigen::Vector3d::Zero(), 0.9)) {
        return reject_reach(request.point);
      }
      break;
    case Behaviour::kRetract:
      AddArm(side, held_[side_k] >= 0 ? kCarry : kRest, ArmSeconds(0.8));
      stand_up();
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
      if (!reach(base_now, near_side, approach, 0.9)) return reject_reach(object);
      Segment& attach = Push(SegmentKind::kAttach);
      attach.side = side_index;
      attach.object = request.object;
      AddWait(0.15);
      AddArm(side, kCarry, ArmSeconds(0.8));
      stand_up();
      step_back();
      break;
    }
    case Behaviour::kPutDown: {
      // whatever way it was taken, an object is put down standing, and it meets the table
      Push(SegmentKind::kReadyToPlace).side = side_index;
      const Eigen::Vector3d hand = hand_for_object(request.point);
      if (!reach(base_now, hand, Eigen::Vector3d(0, 0, 0.08), 0.9, /*precise=*/true)) {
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
      if (PlanReach(data, side, stand,
                    hand + Eigen::Vector3d(0.12 * back.x(), 0.12 * back.y(), 0.0), 0.0, &away,
                    &residual, posture)) {
        AddArm(side, away, ArmSeconds(0.5));
      }
      ArmPose up{};
      if (PlanReach(data, side, stand,
                    hand + Eigen::Vector3d(0.12 * back.x(), 0.12 * back.y(), 0.1), 0.0, &up,
                    &residual, posture)) {
        AddArm(side, up, ArmSeconds(0.4));
      }
      AddArm(side, kRest, ArmSeconds(0.8));
      stand_up();
      step_back();
      break;
    }
    case Behaviour::kPickUpGesture:
    case Behaviour::kPutDownGesture: {
      if (side != Side::kRight) {
        result.reason = "gestures are made with the right arm (the smartwatch's)";
        return result;
      }
      const bool sloppy = std::uniform_real_distribution<double>(0.0, 1.0)(rng_) <
                          config_.sloppy_gesture_probability;
      const double amplitude = sloppy ? std::uniform_real_distribution<double>(0.15, 0.3)(rng_)
                                      : Normal(1.0, config_.gesture_amplitude_sd, 0.75, 1.25);
      current_.sloppy = sloppy;
      const ArmPose& goal = b == Behaviour::kPickUpGesture ? kGestureUp : kGestureDown;
      AddArm(side, kReady, ArmSeconds(0.7));
      AddWait(std::uniform_real_distribution<double>(0.2, 0.5)(rng_));
      ArmPose stroke{};
      for (std::size_t i = 0; i < 4; ++i) {
        // every performance slightly different: amplitude and a little per-joint scatter
        stroke[i] = kReady[i] + amplitude * (goal[i] - kReady[i]) + Normal(0.0, 0.04, -0.1, 0.1);
      }
      const double stroke_s =
          Normal(config_.gesture_stroke_mean_s, config_.gesture_stroke_sd_s, 0.3, 1.0);
      AddMark(1);
      AddArm(side, stroke, stroke_s);
      AddWait(Normal(config_.gesture_hold_mean_s, config_.gesture_hold_sd_s, 0.1, 0.6));
      AddArm(side, kReady, stroke_s * Normal(1.25, 0.1, 1.0, 1.6));
      AddMark(2);
      break;
    }
    case Behaviour::kInspect: {
      const double total =
          std::clamp(LogNormal(config_.inspect_median_s, config_.inspect_log_sigma), 1.5, 30.0);
      AddArm(side, kChest, ArmSeconds(0.8));
      // turn the object back and forth with the wrist, about 1.2 s per half turn
      double left = total - 0.8;
      ArmPose turned = kChest;
      double sign = 1.0;
      while (left > 0.3 && plan_size_ < kMaxSegments - 3) {
        const double half = std::min(left, Normal(1.2, 0.2, 0.7, 1.8));
        turned[3] = sign * Normal(0.9, 0.1, 0.6, 1.15);
        AddArm(side, turned, half);
        left -= half;
        sign = -sign;
      }
      turned[3] = 0.0;
      AddArm(side, turned, 0.5);
      AddArm(side, kCarry, ArmSeconds(0.6));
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
        reachable = PlanReachAnyPosture(data, side, box_stand, drop, &q, &posture, &residual);
      }
      if (!reachable) return reject_reach(drop);
      adopt(posture);
      AddArm(side, q, ArmSeconds(1.0));
      Segment& release = Push(SegmentKind::kRelease);
      release.side = side_index;
      AddWait(0.3);
      AddArm(side, kRest, ArmSeconds(0.8));
      stand_up();
      AddWalk(box_stand, base_now);
      break;
    }
    case Behaviour::kFetch: {
      const Eigen::Vector3d object = object_position(request.object);
      const Eigen::Vector2d from_world = base_now.head<2>() + body_origin_.head<2>();
      Eigen::Vector2d toward = object.head<2>() - from_world;
      if (toward.norm() < 1e-6) toward = Eigen::Vector2d(1, 0);
      toward.normalize();
      const Eigen::Vector2d stand_xy = object.head<2>() - 0.3 * toward;
      const Eigen::Vector3d floor_stand = JointBase(
          Eigen::Vector3d(stand_xy.x(), stand_xy.y(), std::atan2(toward.y(), toward.x())));
      stand_up();
      AddWalk(base_now, floor_stand);
      // squat and bend over it, then in: the posture that reaches the object itself
      if (!PlanReachAnyPosture(data, side, floor_stand, object, &q, &posture, &residual)) {
        return reject_reach(object);
      }
      const ArmPose at_object = q;
      ArmPose over = at_object;
      const bool from_above =
          PlanReach(data, side, floor_stand, object + Eigen::Vector3d(0, 0, 0.08), 0.0, &over,
                    &residual, posture);
      adopt(posture);
      AddArm(side, from_above ? over : at_object, ArmSeconds(1.2));
      AddArm(side, at_object, ArmSeconds(0.5));
      Segment& attach = Push(SegmentKind::kAttach);
      attach.side = side_index;
      attach.object = request.object;
      attach.upright = true;
      AddWait(0.15);
      AddArm(side, kCarry, ArmSeconds(1.0));
      stand_up();
      AddWalk(floor_stand, JointBase(request.base));
      break;
    }
    case Behaviour::kFinalCheck: {
      // look at the faulty box, the table, the non-faulty box (turning the body), then back
      const double total = std::clamp(
          LogNormal(config_.final_check_median_s, config_.final_check_log_sigma), 4.0, 60.0);
      const double yaw0 = base_now.z();
      const double look = 0.5;
      AddYaw(yaw0 + look, 0.9);
      AddWait(total / 3.0 - 0.9);
      AddYaw(yaw0, 0.9);
      AddWait(total / 3.0 - 1.2);
      AddYaw(yaw0 - look, 0.9);
      AddWait(total / 3.0 - 1.5);
      AddYaw(yaw0, 0.9);
      break;
    }
  }
  (void)arm_now;
  active_ = true;
  segment_ = 0;
  segment_started_ = false;
  failure_ = {};
  current_.id = next_id_++;
  result.accepted = true;
  result.id = current_.id;
  return result;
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
    segment.duration = TrapezoidDuration(length, segment.speed, segment.acceleration);
  }
}

void OperatorModel::SetCollides(int object, bool collides) {
  // The operator's body is a ghost to the physics (it is driven by its joints and touches
  // nothing); an object in the operator's hand joins it, or turning with one in hand (a 0.5 m
  // sweep at chest height) knocks the object Baxter holds out to the operator from its gripper.
  mjModel* m = welds_.model;
  const auto k = static_cast<std::size_t>(object);
  const int body = welds_.object_body[k];
  for (int g = m->body_geomadr[body]; g < m->body_geomadr[body] + m->body_geomnum[body]; ++g) {
    if (collides) {
      m->geom_contype[g] = welds_.object_contype[k];
      m->geom_conaffinity[g] = welds_.object_conaffinity[k];
    } else {
      m->geom_contype[g] = m->geom_conaffinity[g] = 0;
    }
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
        for (int i = segment.first; i < segment.first + segment.count; ++i) {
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
        finished = elapsed >= segment.duration;
        if (finished) {
          ref_[0] = goal.x(), ref_[1] = goal.y();
          ref_velocity_[0] = ref_velocity_[1] = 0.0;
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
        if (gap > kGraspReach * kGraspReach) {
          const int length = std::snprintf(
              failure_text_.data(), failure_text_.size(),
              "the object is %.3f m from the hand, beyond its grasp (moved away?)", std::sqrt(gap));
          failure_ = std::string_view(
              failure_text_.data(),
              std::min(static_cast<std::size_t>(std::max(length, 0)), failure_text_.size() - 1));
        } else if (control::Attach(welds_.model, *data, weld)) {
          held_[s] = segment.object;
          SetCollides(segment.object, false);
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
          SetCollides(held_[s], true);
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
          SetCollides(held_[s], true);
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
