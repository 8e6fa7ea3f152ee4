// The last check on every command that leaves for a real robot (issue 14, Safety): whatever the
// controllers or the planner ask, what is sent keeps the paper's limits and the joint ranges,
// and is never NaN or infinite.
//
// - Arm joint velocities: every joint at most arm_joint_speed (0.6 rad/s, the paper, Section
//   IV); a faster command is scaled as a whole (every joint by one factor, so the direction is
//   kept), as the controllers do (velocity_limits.h). A joint at or beyond an edge of its range
//   and commanded outwards is stopped, one that would cross the edge within the period is
//   slowed to reach it (per joint: stopping one joint at its stop bends the motion, which is
//   the point). A non-finite value anywhere makes the whole command zero.
// - Base twist: planar speed |(vx, vy)| at most base_linear_speed (0.4 m/s), yaw rate at most
//   base_angular_speed (0.3 rad/s), scaled as a whole; non-finite: zero.
// - Positions (grippers): clamped into the range; non-finite: the fallback (the last position
//   sent, or the measured one).
// Every intervention is counted. Pure C++; does not allocate.
#ifndef CONCHRC_CONTROL_COMMAND_LIMITER_H_
#define CONCHRC_CONTROL_COMMAND_LIMITER_H_

#include <limits>
#include <span>

#include "control/velocity_limits.h"

namespace conchrc::control {

struct CommandLimits {
  double arm_joint_speed = kArmJointSpeedLimit;        // rad/s, > 0
  double base_linear_speed = kBaseLinearSpeedLimit;    // m/s, > 0
  double base_angular_speed = kBaseAngularSpeedLimit;  // rad/s, > 0
};

// A joint's range (rad or m); -inf/+inf when unlimited.
struct JointRange {
  double lower = -std::numeric_limits<double>::infinity();
  double upper = std::numeric_limits<double>::infinity();
};

struct LimiterCounts {
  long long commands = 0;     // commands checked
  long long scaled = 0;       // scaled down to a speed limit
  long long range_stops = 0;  // joints stopped or slowed at a range edge
  long long non_finite = 0;   // commands zeroed (or positions replaced) for NaN or infinity
  long long position_clamps = 0;
};

class CommandLimiter {
 public:
  // Throws std::invalid_argument for a limit that is not positive and finite.
  explicit CommandLimiter(CommandLimits limits = {});

  // Limits `velocity` (rad/s, one per joint) in place for joints at `position` (rad, measured)
  // with `range`, over a period of `dt` s (> 0). All spans the same size.
  void LimitJointVelocities(std::span<double> velocity, std::span<const double> position,
                            std::span<const JointRange> range, double dt);
  // Limits the base twist (m/s, m/s, rad/s; any frame: the planar norm does not depend on it).
  void LimitBaseTwist(double* vx, double* vy, double* wz);
  // A position command clamped into `range`; `fallback` when it is not finite.
  double LimitPosition(double position, const JointRange& range, double fallback);

  const CommandLimits& limits() const { return limits_; }
  const LimiterCounts& counts() const { return counts_; }

 private:
  CommandLimits limits_;
  LimiterCounts counts_;
};

}  // namespace conchrc::control

#endif  // CONCHRC_CONTROL_COMMAND_LIMITER_H_
