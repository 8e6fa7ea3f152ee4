#include "bridge/twin_messages.h"

#include <algorithm>
#include <cmath>
#include <opencv2/imgproc.hpp>
#include <stdexcept>

#include "twin/imu_sampler.h"

namespace conchrc::bridge {

JointStateMsg JointStates(const mjData& data, const std::vector<TwinJoint>& joints, double stamp) {
  JointStateMsg m;
  m.header.stamp = stamp;
  for (const TwinJoint& j : joints) {
    m.name.push_back(j.robot_name);
    m.position.push_back(data.qpos[j.qpos]);
    m.velocity.push_back(data.qvel[j.dof]);
    m.effort.push_back(data.qfrc_actuator[j.dof]);
  }
  return m;
}

OdometryMsg BaseOdometry(const mjData& data, const PlanarBase& base,
                         const std::array<double, 3>& origin, const std::string& frame,
                         const std::string& child_frame, double stamp) {
  const double dx = data.qpos[base.x_qpos] - origin[0];
  const double dy = data.qpos[base.y_qpos] - origin[1];
  const double theta = data.qpos[base.theta_qpos];
  const double c0 = std::cos(origin[2]), s0 = std::sin(origin[2]);
  OdometryMsg m;
  m.header = {stamp, frame};
  m.child_frame_id = child_frame;
  // the start pose's frame: rotate the displacement back by the start heading
  m.pose.position = {c0 * dx + s0 * dy, -s0 * dx + c0 * dy, 0.0};
  const double yaw = theta - origin[2];
  m.pose.orientation = {std::cos(yaw / 2), 0.0, 0.0, std::sin(yaw / 2)};
  // the base frame: rotate the placement-frame velocity back by the present heading
  const double vx = data.qvel[base.x_dof], vy = data.qvel[base.y_dof];
  m.twist.linear = {std::cos(theta) * vx + std::sin(theta) * vy,
                    -std::sin(theta) * vx + std::cos(theta) * vy, 0.0};
  m.twist.angular = {0.0, 0.0, data.qvel[base.theta_dof]};
  return m;
}

PoseStampedMsg BodyPose(const mjData& data, int body, const std::string& frame, double stamp) {
  PoseStampedMsg m;
  m.header = {stamp, frame};
  const mjtNum* p = data.xpos + 3 * body;
  const mjtNum* q = data.xquat + 4 * body;
  m.pose.position = {p[0], p[1], p[2]};
  m.pose.orientation = {q[0], q[1], q[2], q[3]};
  return m;
}

ImageMsg RgbImage(const cv::Mat& bgr, const std::string& frame, double stamp) {
  if (bgr.type() != CV_8UC3) throw std::invalid_argument("RgbImage: expected an 8-bit BGR image");
  cv::Mat rgb;
  cv::cvtColor(bgr, rgb, cv::COLOR_BGR2RGB);
  ImageMsg m;
  m.header = {stamp, frame};
  m.width = static_cast<std::uint32_t>(rgb.cols);
  m.height = static_cast<std::uint32_t>(rgb.rows);
  m.encoding = "rgb8";
  m.step = static_cast<std::uint32_t>(rgb.cols * 3);
  m.data.resize(static_cast<std::size_t>(m.step) * m.height);
  for (int row = 0; row < rgb.rows; ++row) {
    std::copy_n(rgb.ptr<std::uint8_t>(row), m.step,
                m.data.data() + static_cast<std::size_t>(row) * m.step);
  }
  return m;
}

ImuMsg WatchImu(const perception::ImuSample& sample, const std::string& frame) {
  ImuMsg m;
  m.header = {sample.time_s, frame};
  m.orientation_covariance[0] = -1.0;  // no orientation estimate (ROS's convention)
  for (std::size_t i = 0; i < 3; ++i) {
    const int axis = static_cast<int>(i);
    m.linear_acceleration[i] = sample.accel_g(axis) * twin::kStandardGravity;
    m.angular_velocity[i] = sample.gyro_rad_s ? (*sample.gyro_rad_s)(axis) : 0.0;
  }
  if (!sample.gyro_rad_s) m.angular_velocity_covariance[0] = -1.0;
  return m;
}

}  // namespace conchrc::bridge
