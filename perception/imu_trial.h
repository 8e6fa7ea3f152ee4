// Wrist IMU samples as a smartwatch delivers them: the input of Human Activity Recognition.
// Perception never sees the twin: the twin's simulated watch, a recorded dataset file and a real
// watch streaming through the bridge all produce these same types.
#pragma once

#include <Eigen/Core>
#include <optional>
#include <string>
#include <vector>

namespace conchrc::perception {

// One sample of the watch's sensors, in the watch (sensor) frame.
// - time_s: simulated time in the twin, stream time in bridge mode (seconds).
// - accel_g: specific force (what an accelerometer reads: a still watch reads +1 g "up"), in g.
// - gyro_rad_s: angular velocity in rad/s, when the watch provides it. HAR does not use it yet
//   (the method of Bruno et al. is accelerometer-only); it is carried so recordings keep it.
struct ImuSample {
  double time_s = 0.0;
  Eigen::Vector3d accel_g = Eigen::Vector3d::Zero();
  std::optional<Eigen::Vector3d> gyro_rad_s;
};

// One trial (one performance of one activity) or a finite recording of a stream, sampled at a
// constant rate. accel_g has one column per sample (3 x n, in g, sensor frame); gyro_rad_s is
// either empty (0 columns) or has as many columns as accel_g.
struct AccelTrial {
  double sample_rate_hz = 32.0;
  Eigen::Matrix3Xd accel_g;
  Eigen::Matrix3Xd gyro_rad_s;
  // Where the trial came from (a file path, "twin operator 3", ...): used in messages only.
  std::string source;

  [[nodiscard]] Eigen::Index size() const { return accel_g.cols(); }
};

}  // namespace conchrc::perception
