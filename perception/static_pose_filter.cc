#include "perception/static_pose_filter.h"

#include <algorithm>
#include <cmath>
#include <string>

namespace conchrc::perception {

double NoiseGate(double position_std_m) { return std::max(0.002, 5.0 * position_std_m + 0.002); }

StaticPoseFilter::StaticPoseFilter(int tracked, const StaticPoseFilterConfig& config)
    : config_(config) {
  if (config.window < 1 || config.window > 1000) {
    throw ScenePerceptionConfigError("window: expected 1 .. 1000 samples, got " +
                                     std::to_string(config.window));
  }
  if (!std::isfinite(config.gate_m) || config.gate_m <= 0.0) {
    throw ScenePerceptionConfigError("gate_m: expected a finite distance > 0 m, got " +
                                     std::to_string(config.gate_m));
  }
  if (tracked < 0) {
    throw ScenePerceptionConfigError("tracked: expected >= 0, got " + std::to_string(tracked));
  }
  means_.resize(static_cast<std::size_t>(tracked));
  for (Mean& mean : means_) {
    mean.positions.resize(static_cast<std::size_t>(config.window));
    mean.orientations.resize(static_cast<std::size_t>(config.window));
  }
}

void StaticPoseFilter::Update(std::span<const PoseObservation> observations) {
  if (observations.size() != means_.size()) {
    throw std::invalid_argument("StaticPoseFilter::Update: expected " +
                                std::to_string(means_.size()) + " observations, got " +
                                std::to_string(observations.size()));
  }
  for (std::size_t i = 0; i < means_.size(); ++i) {
    const PoseObservation& seen = observations[i];
    if (!seen.valid || !seen.fresh) continue;
    Mean& mean = means_[i];
    if (mean.n > 0 && (seen.pose.position - mean.pose.position).norm() > config_.gate_m) {
      mean.n = 0;  // moved: the window restarts at this observation
    }
    const auto window = static_cast<std::size_t>(config_.window);
    mean.positions[static_cast<std::size_t>(mean.next)] = seen.pose.position;
    mean.orientations[static_cast<std::size_t>(mean.next)] = seen.pose.orientation.coeffs();
    mean.next = static_cast<int>((static_cast<std::size_t>(mean.next) + 1) % window);
    mean.n = std::min(mean.n + 1, config_.window);
    if (mean.n == 1) {
      mean.pose = seen.pose;  // bit for bit: a window of 1 is the observation as it is
      continue;
    }
    // the window's samples, newest first (summed afresh: no drift of a running sum)
    Eigen::Vector3d position = Eigen::Vector3d::Zero();
    Eigen::Vector4d q = Eigen::Vector4d::Zero();
    const Eigen::Vector4d newest = seen.pose.orientation.coeffs();
    for (int k = 0; k < mean.n; ++k) {
      const std::size_t slot =
          (static_cast<std::size_t>(mean.next) + window - 1 - static_cast<std::size_t>(k)) % window;
      position += mean.positions[slot];
      // q and -q are one rotation: add the one on the newest's side
      const Eigen::Vector4d& c = mean.orientations[slot];
      q += c.dot(newest) < 0.0 ? Eigen::Vector4d(-c) : c;
    }
    mean.pose.position = position / mean.n;
    q.normalize();
    mean.pose.orientation = Eigen::Quaterniond(q(3), q(0), q(1), q(2));
  }
}

const StaticPoseFilter::Mean& StaticPoseFilter::at(int index) const {
  if (index < 0 || index >= tracked()) {
    throw std::out_of_range("StaticPoseFilter: no pose " + std::to_string(index));
  }
  return means_[static_cast<std::size_t>(index)];
}

const Pose& StaticPoseFilter::pose(int index) const { return at(index).pose; }
int StaticPoseFilter::samples(int index) const { return at(index).n; }

}  // namespace conchrc::perception
