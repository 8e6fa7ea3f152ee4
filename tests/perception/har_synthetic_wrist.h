// Test-only generator of right-wrist smartwatch accelerometer signals, with natural variability
// (timing, amplitude, orientation, sensor noise), seeded. Used by the HAR tests and benchmark
// until the twin's operator records trials of its own.
//
// Kinematics: the elbow is fixed at the origin of a world frame (x forward, y left, z up); the
// forearm (length 0.28 m) points along u = (cos p cos y, cos p sin y, sin p) for pitch p (up is
// positive) and yaw y. The watch's frame has x along the forearm (towards the hand), rotated by the
// roll r about it: R = Rz(y) Ry(-p) Rx(r). The accelerometer reads the specific force
// f = R^T (a_wrist / g0 + z_up) in g, plus white noise. Movements between poses follow a
// minimum-jerk profile, as human reaching does.
#pragma once

#include <Eigen/Geometry>
#include <cmath>
#include <numbers>
#include <random>
#include <vector>

#include "perception/imu_trial.h"

namespace conchrc::perception::testing {

struct WristPose {
  double pitch = 0.0, yaw = 0.0, roll = 0.0;  // rad
};

// Move from the current pose to `target` in duration_s (target == current: hold still), with an
// optional sinusoidal pitch oscillation on top (shaking, waving).
struct WristSegment {
  WristPose target;
  double duration_s = 1.0;
  double shake_amplitude_rad = 0.0;
  double shake_frequency_hz = 0.0;
};

inline double Deg(double degrees) { return degrees * std::numbers::pi / 180.0; }

class WristSignalSynthesizer {
 public:
  WristSignalSynthesizer(WristPose start, std::vector<WristSegment> segments)
      : start_(start), segments_(std::move(segments)) {}

  [[nodiscard]] double duration() const {
    double total = 0.0;
    for (const WristSegment& s : segments_) total += s.duration_s;
    return total;
  }

  [[nodiscard]] WristPose PoseAt(double t) const {
    WristPose from = start_;
    double begin = 0.0;
    for (const WristSegment& s : segments_) {
      if (t < begin + s.duration_s || &s == &segments_.back()) {
        const double tau = std::clamp((t - begin) / s.duration_s, 0.0, 1.0);
        const double m = tau * tau * tau * (10.0 - 15.0 * tau + 6.0 * tau * tau);
        WristPose p;
        p.pitch = from.pitch + (s.target.pitch - from.pitch) * m;
        p.yaw = from.yaw + (s.target.yaw - from.yaw) * m;
        p.roll = from.roll + (s.target.roll - from.roll) * m;
        if (s.shake_amplitude_rad > 0.0) {
          // the envelope sin(pi tau) starts and ends the shake at rest.
          p.pitch += s.shake_amplitude_rad * std::sin(std::numbers::pi * tau) *
                     std::sin(2.0 * std::numbers::pi * s.shake_frequency_hz * (t - begin));
        }
        return p;
      }
      begin += s.duration_s;
      from = s.target;
    }
    return from;
  }

  // Specific force in the watch frame, in g, noise-free.
  [[nodiscard]] Eigen::Vector3d SpecificForce(double t) const {
    static constexpr double kForearm = 0.28;
    static constexpr double kG0 = 9.80665;
    constexpr double h = 1e-3;
    const auto position = [this](double time) -> Eigen::Vector3d {
      const WristPose p = PoseAt(time);
      return Eigen::Vector3d(std::cos(p.pitch) * std::cos(p.yaw),
                             std::cos(p.pitch) * std::sin(p.yaw), std::sin(p.pitch)) *
             kForearm;
    };
    const Eigen::Vector3d accel = (position(t + h) - 2.0 * position(t) + position(t - h)) / (h * h);
    const WristPose p = PoseAt(t);
    const Eigen::Matrix3d rotation = (Eigen::AngleAxisd(p.yaw, Eigen::Vector3d::UnitZ()) *
                                      Eigen::AngleAxisd(-p.pitch, Eigen::Vector3d::UnitY()) *
                                      Eigen::AngleAxisd(p.roll, Eigen::Vector3d::UnitX()))
                                         .toRotationMatrix();
    return rotation.transpose() * (accel / kG0 + Eigen::Vector3d::UnitZ());
  }

  [[nodiscard]] AccelTrial Sample(double rate_hz, double noise_g, std::mt19937_64& rng,
                                  double time_offset_s = 0.0) const {
    std::normal_distribution<double> noise(0.0, noise_g);
    const auto n = static_cast<Eigen::Index>(std::floor(duration() * rate_hz));
    AccelTrial trial;
    trial.sample_rate_hz = rate_hz;
    trial.source = "synthetic";
    trial.accel_g.resize(3, n);
    for (Eigen::Index k = 0; k < n; ++k) {
      const Eigen::Vector3d f = SpecificForce(static_cast<double>(k) / rate_hz + time_offset_s);
      trial.accel_g.col(k) = f + Eigen::Vector3d(noise(rng), noise(rng), noise(rng));
    }
    return trial;
  }

 private:
  WristPose start_;
  std::vector<WristSegment> segments_;
};

enum class WristMotion { kPickUp, kPutDown, kIdle, kLateralSwing, kWristTwist, kShake };

inline const char* WristMotionName(WristMotion motion) {
  switch (motion) {
    case WristMotion::kPickUp:
      return "pick_up";
    case WristMotion::kPutDown:
      return "put_down";
    case WristMotion::kIdle:
      return "idle";
    case WristMotion::kLateralSwing:
      return "lateral_swing";
    case WristMotion::kWristTwist:
      return "wrist_twist";
    case WristMotion::kShake:
      return "shake";
  }
  return "?";
}

// The arm low (forearm slightly below horizontal) and raised, with per-trial variability.
inline WristPose RandomLowPose(std::mt19937_64& rng) {
  std::uniform_real_distribution<double> pitch(Deg(-35), Deg(-15)), yaw(Deg(-15), Deg(15)),
      roll(Deg(-20), Deg(20));
  return {pitch(rng), yaw(rng), roll(rng)};
}

inline WristPose Raised(const WristPose& low, std::mt19937_64& rng) {
  std::uniform_real_distribution<double> lift(Deg(70), Deg(100)), drift(Deg(-8), Deg(8));
  return {low.pitch + lift(rng), low.yaw + drift(rng), low.roll + drift(rng)};
}

// Segments of one performance of `motion` starting at `start`: a short rest, the movement at a
// random speed, a rest. Returns the segments; `end` receives the final pose.
inline std::vector<WristSegment> MotionSegments(WristMotion motion, const WristPose& start,
                                                std::mt19937_64& rng, WristPose* end) {
  std::uniform_real_distribution<double> before(0.2, 0.5), speed(0.8, 1.3), after(0.4, 0.8),
      sign(-1.0, 1.0);
  const double rest_before = before(rng);
  const double duration = speed(rng);
  const double rest_after = after(rng);
  WristPose target = start;
  WristSegment move{start, duration};
  switch (motion) {
    case WristMotion::kPickUp:
      target = Raised(start, rng);
      break;
    case WristMotion::kPutDown: {
      std::uniform_real_distribution<double> drop(Deg(70), Deg(100)), drift(Deg(-8), Deg(8));
      target = {start.pitch - drop(rng), start.yaw + drift(rng), start.roll + drift(rng)};
      break;
    }
    case WristMotion::kIdle:
      break;
    case WristMotion::kLateralSwing: {
      std::uniform_real_distribution<double> swing(Deg(50), Deg(80));
      target.yaw += (sign(rng) < 0 ? -1.0 : 1.0) * swing(rng);
      break;
    }
    case WristMotion::kWristTwist: {
      std::uniform_real_distribution<double> twist(Deg(70), Deg(100));
      target.roll += (sign(rng) < 0 ? -1.0 : 1.0) * twist(rng);
      break;
    }
    case WristMotion::kShake: {
      std::uniform_real_distribution<double> amplitude(Deg(8), Deg(15)), frequency(2.0, 4.0);
      move.shake_amplitude_rad = amplitude(rng);
      move.shake_frequency_hz = frequency(rng);
      break;
    }
  }
  move.target = target;
  *end = target;
  return {WristSegment{start, rest_before}, move, WristSegment{target, rest_after}};
}

// One trial of `motion` at 32 Hz with 0.02 g sensor noise (unless given).
inline AccelTrial MakeWristTrial(WristMotion motion, std::mt19937_64& rng, double rate_hz = 32.0,
                                 double noise_g = 0.02) {
  WristPose start = RandomLowPose(rng);
  if (motion == WristMotion::kPutDown) start = Raised(start, rng);
  if (motion == WristMotion::kIdle || motion == WristMotion::kShake) {
    std::uniform_real_distribution<double> pitch(Deg(-35), Deg(60));
    start.pitch = pitch(rng);
  }
  WristPose end;
  const std::vector<WristSegment> segments = MotionSegments(motion, start, rng, &end);
  AccelTrial trial = WristSignalSynthesizer(start, segments).Sample(rate_hz, noise_g, rng);
  trial.source = std::string("synthetic ") + WristMotionName(motion);
  return trial;
}

}  // namespace conchrc::perception::testing
