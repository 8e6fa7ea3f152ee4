#include "twin/operator_reach.h"

#include <Eigen/Dense>
#include <algorithm>
#include <cmath>
#include <vector>

namespace conchrc::twin {

double PostureSeconds(const Posture& from, const Posture& to) {
  return 0.4 + 1.5 * std::abs(to[0] - from[0]) + 0.4 * std::abs(to[1] - from[1]);
}

void ReachPlanner::Bind(const mjModel& model, const OperatorJointMap& joints,
                        const ReachLimits& limits) {
  model_ = &model;
  scratch_ = std::make_unique<control::KinematicsScratch>(model);
  qpos_ = joints.qpos;
  dof_ = joints.dof;
  lower_ = joints.lower;
  upper_ = joints.upper;
  hand_site_ = joints.hand_site;
  body_origin_ = joints.body_origin;
  config_ = limits;
}

Eigen::Vector3d ReachPlanner::HandAt(Side side, const Eigen::Vector3d& base, const Posture& posture,
                                     const ArmPose& arm) {
  mjData* d = scratch_->data();
  const std::array<double, 3> xyz = {base.x(), base.y(), base.z()};
  for (std::size_t i = 0; i < 3; ++i) d->qpos[qpos_[i]] = xyz[i];
  for (std::size_t i = 0; i < 2; ++i) {
    const std::size_t k = static_cast<std::size_t>(kPostureOffset) + i;
    d->qpos[qpos_[k]] = std::clamp(posture[i], lower_[k], upper_[k]);
  }
  const auto off = static_cast<std::size_t>(ArmOffset(side));
  for (std::size_t i = 0; i < 4; ++i) {
    d->qpos[qpos_[off + i]] = std::clamp(arm[i], lower_[off + i], upper_[off + i]);
  }
  mj_kinematics(model_, d);
  const int site = hand_site_[side == Side::kRight ? 0 : 1];
  return Eigen::Vector3d(d->site_xpos[3 * site], d->site_xpos[3 * site + 1],
                         d->site_xpos[3 * site + 2]);
}

bool ReachPlanner::PlanReach(const mjData& data, Side side, const Eigen::Vector3d& base,
                             const Eigen::Vector3d& point, double wrist, ArmPose* arm,
                             double* residual, const Posture& posture) {
  const mjModel& m = *model_;
  mjData* d = scratch_->data();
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

bool ReachPlanner::PlanReachAnyPosture(const mjData& data, Side side, const Eigen::Vector3d& base,
                                       const Eigen::Vector3d& point, ArmPose* arm, Posture* posture,
                                       double* residual) {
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

double ReachPlanner::Clearance(const Eigen::Vector2d& base) const {
  if (config_.obstacle_half_size.minCoeff() <= 0.0) return 1e300;
  const Eigen::Vector2d world = base + body_origin_.head<2>();
  const Eigen::Vector2d d = (world - config_.obstacle_center).cwiseAbs() -
                            config_.obstacle_half_size -
                            Eigen::Vector2d::Constant(config_.body_radius);
  return d.maxCoeff();
}

bool ReachPlanner::FindStand(const mjData& data, Side side, const Eigen::Vector3d& base,
                             const Eigen::Vector3d& point, double tolerance, Eigen::Vector3d* stand,
                             ArmPose* arm, Posture* posture, double* residual) {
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

}  // namespace conchrc::twin
