// Velocity limits that keep the direction of a command, and the speed profile of a reaching
// motion.
//
// The seed paper caps every arm joint of Baxter and the youBot at 0.6 rad/s and the youBot base
// at 0.4 m/s linear and 0.3 rad/s angular. A command over a limit is scaled as a whole (every
// component by the same factor), never clipped per component: clipping would bend the motion
// off its straight line.
#ifndef CONCHRC_CONTROL_VELOCITY_LIMITS_H_
#define CONCHRC_CONTROL_VELOCITY_LIMITS_H_

#include <Eigen/Core>

namespace conchrc::control {

// The paper's limits (conchrc-paper, Section IV).
inline constexpr double kArmJointSpeedLimit = 0.6;     // rad/s, every arm joint
inline constexpr double kBaseLinearSpeedLimit = 0.4;   // m/s, planar speed of the youBot base
inline constexpr double kBaseAngularSpeedLimit = 0.3;  // rad/s, yaw rate of the youBot base

// The largest s in [0, 1] with |s * v_i| <= limit_i for every i. Limits must be positive and
// v and limit the same size. A non-finite v gives 0.
double WholeVectorScale(const Eigen::Ref<const Eigen::VectorXd>& v,
                        const Eigen::Ref<const Eigen::VectorXd>& limit);

// Same with one limit for every component.
double WholeVectorScale(const Eigen::Ref<const Eigen::VectorXd>& v, double limit);

// The largest s in [0, 1] with |s * (vx, vy)| <= v_max (planar norm, m/s) and |s * w| <= w_max
// (rad/s). A non-finite input gives 0.
double PlanarScale(double vx, double vy, double w, double v_max, double w_max);

// Speed for a straight motion with `distance` (>= 0) still to go: the smallest of the cruise
// speed `v_max`, the braking speed sqrt(2 * a_max * distance) that stops exactly at the goal
// under deceleration a_max, and `gain * distance` (a proportional tail, which converges without
// overshoot in discrete time when gain * dt < 1).
double ProfileSpeed(double distance, double v_max, double a_max, double gain);

}  // namespace conchrc::control

#endif  // CONCHRC_CONTROL_VELOCITY_LIMITS_H_
