// Pose, orientation error and Jacobian of a site, restricted to the dofs of a servo group.
//
// Frames: everything is in the world frame. Rows 0..2 of the 6 x n Jacobian map the group's
// joint velocities to the linear velocity of the site origin (m/s), rows 3..5 to the angular
// velocity of the site frame (rad/s); column i belongs to joint i of the group.
// Preconditions: mj_kinematics and mj_comPos have run on data's present qpos (mj_jacSite needs
// both; ControllerManager runs them before each control tick).
#ifndef CONCHRC_CONTROL_SITE_KINEMATICS_H_
#define CONCHRC_CONTROL_SITE_KINEMATICS_H_

#include <mujoco/mujoco.h>

#include <Eigen/Core>
#include <span>

#include "control/servo_group.h"

namespace conchrc::control {

using SiteJacobian = Eigen::Matrix<double, 6, Eigen::Dynamic, 0, 6, kMaxGroupJoints>;

struct SitePose {
  Eigen::Vector3d position;  // world, m
  Eigen::Matrix3d rotation;  // site frame axes in world coordinates (columns)
};

SitePose GetSitePose(const mjData& data, int site);

// The rotation vector w (world frame, rad; |w| <= pi) with exp([w]x) * from = to.
Eigen::Vector3d RotationError(const Eigen::Matrix3d& to, const Eigen::Matrix3d& from);

// exp([w]x): the rotation by |w| about w (Rodrigues).
Eigen::Matrix3d RotationFromVector(const Eigen::Vector3d& w);

// Fills `jacobian` (6 x group.size()). `jacp` and `jacr` are scratch buffers of 3 * model.nv
// each (sized once by the caller, so this does not allocate).
void GetSiteJacobian(const mjModel& model, const mjData& data, int site, const ServoGroup& group,
                     std::span<mjtNum> jacp, std::span<mjtNum> jacr, SiteJacobian* jacobian);

}  // namespace conchrc::control

#endif  // CONCHRC_CONTROL_SITE_KINEMATICS_H_
