#include "control/command_limiter.h"

#include <algorithm>
#include <cmath>
#include <stdexcept>
#include <string>

namespace conchrc::control {
namespace {

void RequirePositive(double value, const char* key) {
  if (!(value > 0.0) || !std::isfinite(value)) {
    throw std::invalid_argument(std::string("command limits: ") + key +
                                " must be positive and finite, got " + std::to_string(value));
  }
}

}  // namespace

CommandLimiter::CommandLimiter(CommandLimits limits) : limits_(limits) {
  RequirePositive(limits_.arm_joint_speed, "arm_joint_speed");
  RequirePositive(limits_.base_linear_speed, "base_linear_speed");
  RequirePositive(limits_.base_angular_speed, "base_angular_speed");
}

void CommandLimiter::LimitJointVelocities(std::span<double> velocity,
                                          std::span<const double> position,
                                          std::span<const JointRange> range, double dt) {
  ++counts_.commands;
  const size_t n = velocity.size();
  bool finite = std::isfinite(dt) && dt > 0.0 && position.size() == n && range.size() == n;
  for (size_t i = 0; finite && i < n; ++i) {
    finite = std::isfinite(velocity[i]) && std::isfinite(position[i]);
  }
  if (!finite) {
    std::fill(velocity.begin(), velocity.end(), 0.0);
    ++counts_.non_finite;
    return;
  }
  double largest = 0.0;
  for (const double v : velocity) largest = std::max(largest, std::abs(v));
  if (largest > limits_.arm_joint_speed) {
    const double s = limits_.arm_joint_speed / largest;
    // (clamped too: s * largest can round one ulp above the limit)
    for (double& v : velocity) {
      v = std::clamp(v * s, -limits_.arm_joint_speed, limits_.arm_joint_speed);
    }
    ++counts_.scaled;
  }
  for (size_t i = 0; i < n; ++i) {
    const double q = position[i];
    double& v = velocity[i];
    if (v > 0.0 && q + v * dt > range[i].upper) {
      v = std::max(0.0, (range[i].upper - q) / dt);
      ++counts_.range_stops;
    } else if (v < 0.0 && q + v * dt < range[i].lower) {
      v = std::min(0.0, (range[i].lower - q) / dt);
      ++counts_.range_stops;
    }
  }
}

void CommandLimiter::LimitBaseTwist(double* vx, double* vy, double* wz) {
  ++counts_.commands;
  if (!std::isfinite(*vx) || !std::isfinite(*vy) || !std::isfinite(*wz)) {
    *vx = *vy = *wz = 0.0;
    ++counts_.non_finite;
    return;
  }
  const double s =
      PlanarScale(*vx, *vy, *wz, limits_.base_linear_speed, limits_.base_angular_speed);
  if (s < 1.0) {
    *vx *= s;
    *vy *= s;
    *wz = std::clamp(*wz * s, -limits_.base_angular_speed, limits_.base_angular_speed);
    // (one ulp over the planar limit after rounding is taken back)
    const double planar = std::hypot(*vx, *vy);
    if (planar > limits_.base_linear_speed) {
      const double back = std::nextafter(limits_.base_linear_speed / planar, 0.0);
      *vx *= back;
      *vy *= back;
    }
    ++counts_.scaled;
  }
}

double CommandLimiter::LimitPosition(double position, const JointRange& range, double fallback) {
  ++counts_.commands;
  if (!std::isfinite(position)) {
    ++counts_.non_finite;
    position = fallback;
  }
  const double clamped = std::clamp(position, range.lower, range.upper);
  if (clamped != position) ++counts_.position_clamps;
  return std::isfinite(clamped) ? clamped : 0.0;
}

}  // namespace conchrc::control
