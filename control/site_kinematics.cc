#include "control/site_kinematics.h"

#include <Eigen/Geometry>
#include <cmath>

namespace conchrc::control {

SitePose GetSitePose(const mjData& data, int site) {
  SitePose pose;
  pose.position = Eigen::Map<const Eigen::Vector3d>(data.site_xpos + 3 * site);
  // site_xmat is row-major
  pose.rotation =
      Eigen::Map<const Eigen::Matrix<double, 3, 3, Eigen::RowMajor>>(data.site_xmat + 9 * site);
  return pose;
}

Eigen::Vector3d RotationError(const Eigen::Matrix3d& to, const Eigen::Matrix3d& from) {
  const Eigen::Matrix3d relative = to * from.transpose();
  const Eigen::AngleAxisd angle_axis(relative);
  return angle_axis.angle() * angle_axis.axis();
}

Eigen::Matrix3d RotationFromVector(const Eigen::Vector3d& w) {
  const double angle = w.norm();
  if (angle < 1e-12) return Eigen::Matrix3d::Identity();
  return Eigen::AngleAxisd(angle, w / angle).toRotationMatrix();
}

void GetSiteJacobian(const mjModel& model, const mjData& data, int site, const ServoGroup& group,
                     std::span<mjtNum> jacp, std::span<mjtNum> jacr, SiteJacobian* jacobian) {
  mj_jacSite(&model, &data, jacp.data(), jacr.data(), site);
  const int nv = model.nv;
  jacobian->resize(6, group.size());
  for (int i = 0; i < group.size(); ++i) {
    const int dof = group.dof_address(i);
    for (int r = 0; r < 3; ++r) {
      (*jacobian)(r, i) = jacp[static_cast<size_t>(r * nv + dof)];
      (*jacobian)(3 + r, i) = jacr[static_cast<size_t>(r * nv + dof)];
    }
  }
}

}  // namespace conchrc::control
