// Averaging the noisy observations of poses that stand still: what a motion-capture or depth
// camera pipeline does before a robot is sent to an object lying on a table. The twin's scene
// perception (scene_perception.h) adds per-sample Gaussian noise; a depth camera's 5 mm per axis
// put the grasps of Baxter's 45 mm fingers on a 40 mm cylinder up to 14 mm off its centre, which
// tipped the cylinder in the closing fingers (issue 20). An object at rest does not move between
// samples, so the mean of the last n samples is as good as one sample with sd / sqrt(n).
//
// Per tracked pose: the mean of its last `window` fresh observations (a sliding window: once a
// pose has been at rest for `window` samples its mean holds no sample from before, so an object
// put down is known where it stands, not where the hand lowered it). A fresh observation farther
// than `gate` from the mean is a move, not noise: the window restarts at it (an object pushed or
// picked up). A slow move within the gate is followed with a lag of half the window. Orientations
// are averaged as sign-aligned unit quaternions (normalised), fine for the small spread of noise.
//
// Pure and deterministic: no randomness, no allocation after construction (Update may run in
// the physics loop). Frames and units as scene_perception.h (metres, unit quaternions).
#pragma once

#include <Eigen/Core>
#include <Eigen/Geometry>
#include <span>
#include <stdexcept>
#include <vector>

#include "perception/scene_perception.h"

namespace conchrc::perception {

struct StaticPoseFilterConfig {
  // Samples averaged at most, 1 .. 1000 (1: no averaging, the latest observation as it is).
  int window = 1;
  // Distance (m, > 0) from the mean beyond which an observation restarts it.
  double gate_m = 0.01;
};

// The gate that tells a move from noise for position noise `position_std_m` per axis: 5 sd
// (an observation of a pose at rest lies farther from it with probability below 1e-4 for
// 3-d Gaussian noise) plus 2 mm for the mean's own error; at least 2 mm.
double NoiseGate(double position_std_m);

class StaticPoseFilter {
 public:
  // `tracked` >= 0 poses. Throws ScenePerceptionConfigError naming "window" (not in 1 .. 1000)
  // or "gate_m" (not finite or <= 0). Allocates the windows.
  StaticPoseFilter(int tracked, const StaticPoseFilterConfig& config);

  // Takes one sample's observations (exactly tracked() of them, otherwise std::invalid_argument,
  // nothing changed): each fresh one updates its pose's mean; stale or never-valid ones change
  // nothing. Does not allocate.
  void Update(std::span<const PoseObservation> observations);

  // The filtered pose of `index` (the mean; meaningful once a fresh observation came) and the
  // number of samples in it (0: none yet). Throw std::out_of_range for a bad index.
  const Pose& pose(int index) const;
  int samples(int index) const;

  int tracked() const { return static_cast<int>(means_.size()); }
  const StaticPoseFilterConfig& config() const { return config_; }

 private:
  struct Mean {
    Pose pose;
    int n = 0;     // samples in the window
    int next = 0;  // ring slot of the next sample
    std::vector<Eigen::Vector3d> positions;
    std::vector<Eigen::Vector4d> orientations;  // quaternion coefficients (x, y, z, w)
  };
  const Mean& at(int index) const;

  StaticPoseFilterConfig config_;
  std::vector<Mean> means_;
};

}  // namespace conchrc::perception
