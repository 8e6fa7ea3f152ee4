// The twin's state as the robots' ROS messages (the plain structs of bridge/ros_messages.h):
// what serve-ros publishes, read from an mjData of the cell. No ROS type.
//
// Frames and units are the messages' (REP 103): joint positions in rad or m, velocities per
// second, efforts the actuator force on the joint (N m or N); poses in the twin's world frame.
#ifndef CONCHRC_BRIDGE_TWIN_MESSAGES_H_
#define CONCHRC_BRIDGE_TWIN_MESSAGES_H_

#include <mujoco/mujoco.h>

#include <array>
#include <opencv2/core.hpp>
#include <string>
#include <vector>

#include "bridge/ros_messages.h"
#include "perception/imu_trial.h"

namespace conchrc::bridge {

// A published joint: the robot's name for it and the twin joint's qpos and dof addresses.
struct TwinJoint {
  std::string robot_name;
  int qpos = -1;
  int dof = -1;
};

// JointState of `joints`, in their order, stamped `stamp`.
JointStateMsg JointStates(const mjData& data, const std::vector<TwinJoint>& joints, double stamp);

// A planar base: slide x, slide y and hinge theta in the frame the robot was placed in.
struct PlanarBase {
  int x_qpos = -1, y_qpos = -1, theta_qpos = -1;
  int x_dof = -1, y_dof = -1, theta_dof = -1;
};

// Odometry as a real base reports it: the pose relative to `origin` (x, y, theta of the start,
// in the placement frame) in `frame`, the twist in the base frame (`child_frame`).
OdometryMsg BaseOdometry(const mjData& data, const PlanarBase& base,
                         const std::array<double, 3>& origin, const std::string& frame,
                         const std::string& child_frame, double stamp);

// The world pose of `body` (its frame's origin, xpos / xquat).
PoseStampedMsg BodyPose(const mjData& data, int body, const std::string& frame, double stamp);

// An 8-bit BGR image (OpenCV's order, rows top to bottom) as rgb8.
ImageMsg RgbImage(const cv::Mat& bgr, const std::string& frame, double stamp);

// A watch sample (g, rad/s: twin::ImuSampler) as Imu (m/s^2, rad/s, no orientation).
ImuMsg WatchImu(const perception::ImuSample& sample, const std::string& frame);

}  // namespace conchrc::bridge

#endif  // CONCHRC_BRIDGE_TWIN_MESSAGES_H_
