// Resolved-rate motion control of an arm's end-effector site, and joint-space motions of the
// same arm.
//
// Each control step (pose goal):
//  1. predict where the arm comes to rest if the servo reference stopped now: joint offset
//     delta = q_ref - q - static offset (see servo_group.h), site pose p + Jp delta,
//     exp([Jr delta]) R;
//  2. pose error e = (p_goal - p_pred, RotationError(R_goal, R_pred)), world frame;
//  3. desired twist = rate * e, one rate for all six components so the site moves on a straight
//     line and its position and orientation arrive together; the rate follows ProfileSpeed
//     (cruise cap, braking, proportional tail) for the translation and the rotation, the smaller
//     one wins. The twist is saturated, not the joints: with the default caps the joint speed
//     limit binds during the cruise, so the arm moves as fast as its joints allow;
//  4. joint velocities by damped least squares, qdot = (J^T J + l^2 I)^-1 J^T twist, with l
//     growing near singularities (manipulability below a threshold); for a redundant arm
//     (more than 6 joints) a null-space term pushes joints out of the zone near their limits;
//     a joint whose reference sits at its limit and would be pushed further is locked (its
//     column removed) and the solution recomputed;
//  5. the whole vector is scaled (direction kept) to the joint speed limit times the margin and
//     to the acceleration ramp; its change from the last command is scaled as a whole to the
//     acceleration limit (a switch of goal or law blends into the new command); the governor
//     scales it for the measured speeds, and so no reference leaves the joint range shrunk by
//     the margin;
//  6. q_ref += qdot * dt, the servo reference velocity ramping to qdot (servo_group.h);
//     ctrl = gear * q_ref plus feed-forward.
// Joint goals use steps 1, 3, 5, 6 in joint space: a straight line in joint space.
//
// Pose goals move one of two ways (PoseMotion). kStraightLine runs the steps above from the
// start. kJointInterpolated (the default) is faster under per-joint speed limits: a straight
// line in Cartesian space can need far more joint travel than the joints' net displacement (2x
// on average, up to 3.7x for Baxter in the benchmark), so at the first Update after the goal
// the controller solves the inverse kinematics with the same damped least-squares step
// (iterated on a KinematicsScratch, bounded by ik_iterations, no allocation), moves on a straight
// line in joint space to that solution, and hands over to the Cartesian law above when every
// joint is within handover_distance of it, which then converges on the measured pose. If the
// inverse kinematics does not converge the motion falls back to kStraightLine.
// Done when the MEASURED pose (or joint) error is within tolerance and every joint is slower
// than settle_speed. Failed (kStalled) when the measured error has not improved for stall_time.
#ifndef CONCHRC_CONTROL_RESOLVED_RATE_H_
#define CONCHRC_CONTROL_RESOLVED_RATE_H_

#include <mujoco/mujoco.h>

#include <Eigen/Cholesky>
#include <Eigen/Core>
#include <Eigen/LU>
#include <memory>
#include <span>
#include <string>
#include <vector>

#include "control/controller.h"
#include "control/kinematics_scratch.h"
#include "control/servo_group.h"
#include "control/site_kinematics.h"
#include "control/stall_detector.h"
#include "control/velocity_limits.h"

namespace conchrc::control {

enum class PoseMotion {
  kJointInterpolated,  // inverse kinematics, joint-space line, Cartesian final approach
  kStraightLine,       // the site moves on a straight line in Cartesian space
};

struct ArmControllerConfig {
  std::string name = "arm";
  // One position servo per arm joint, proximal first (at most kMaxGroupJoints).
  std::vector<std::string> actuators;
  // The end-effector site whose pose is controlled.
  std::string site;

  // Joint speed limit, rad/s, > 0 (the paper: 0.6 on every arm joint).
  double joint_speed_limit = kArmJointSpeedLimit;
  // Fraction of the limit the reference may use, in (0, 1]: headroom for the servo's tracking
  // transients so the measured joint speed stays under the limit too.
  double speed_margin = 0.95;
  // Speed governor (GovernorScale), at every control tick and physics step: the whole command
  // is scaled so that the measured joint speeds stay under governor_threshold times the limit,
  // in [speed_margin, 1], braking with governor_gain (>= 0) when one is over.
  double governor_threshold = 0.97;
  double governor_gain = 2.0;
  // Time to ramp from rest to full speed, s, > 0 (limits the reference's acceleration).
  double ramp_time = 0.1;
  // How fast the joint velocity command may change, rad/s^2, > 0: from one tick to the next the
  // change of the command is scaled as a whole to at most this times the control period (every
  // component by one factor, so it is a blend from the old command to the new one, never a
  // per-joint clip). A behaviour that switches its goal or its law with the arm moving (the
  // joint-space line handing over to the Cartesian law, a new goal) asked for the new command
  // at once: a reversal at full speed is 114 rad/s^2 for one tick, more than the servos' effort
  // limits follow, and the joints overshot the limit (goals reversed at full speed in the cell,
  // tests/control/resolved_rate_test.cc: 0.66 to 0.77 rad/s). Above the ramp's (0.57 rad/s per
  // ramp_time: 5.7 rad/s^2) and the braking profiles' (4 rad/s^2, the proportional tail at most
  // 8) accelerations, so only switches are slowed.
  double joint_acceleration_limit = 10.0;

  // Twist caps (the feed-forward saturation), m/s and rad/s, > 0. Set above what the joints
  // can deliver so the joint limit, not the twist, binds during the cruise.
  double linear_speed_cap = 1.0;
  double angular_speed_cap = 2.0;
  // Braking decelerations, m/s^2, rad/s^2 (task space) and rad/s^2 (joint goals), > 0.
  double linear_deceleration = 1.5;
  double angular_deceleration = 3.0;
  double joint_deceleration = 4.0;
  // Proportional gain of the final approach, 1/s, > 0 (gain * control period < 1).
  double gain = 20.0;

  // How pose goals move (see the file comment).
  PoseMotion pose_motion = PoseMotion::kJointInterpolated;
  // kJointInterpolated: joint distance (rad) to the IK solution at which the Cartesian law takes
  // over, > 0; inverse-kinematics iterations at most, >= 1.
  double handover_distance = 0.02;
  int ik_iterations = 200;

  // Damped least squares: damping l (m or rad) reached at zero manipulability, >= 0, and the
  // manipulability sqrt(det(Gram)) below which damping starts, > 0.
  double damping = 0.05;
  double manipulability_threshold = 0.01;
  // Null-space joint-limit avoidance (redundant arms): gain, rad/s at the limit, >= 0, and
  // the zone next to each limit, as a fraction of the range, in [0, 0.5).
  double null_space_gain = 0.5;
  double limit_zone = 0.1;
  // The reference stays this far inside each joint limit, rad, >= 0.
  double limit_margin = 0.01;

  // Completion: measured errors, m / rad / rad (joint goals), > 0, and joint speed, rad/s.
  double position_tolerance = 0.002;
  double orientation_tolerance = 0.5 * 3.14159265358979323846 / 180.0;
  double joint_tolerance = 0.002;
  double settle_speed = 0.02;
  // Failure: seconds of simulated time without the error improving, > 0.
  double stall_time = 2.0;
};

class ArmController final : public Controller {
 public:
  // Throws ControllerConfigError on an invalid option (names are checked at Start).
  explicit ArmController(ArmControllerConfig config);

  // The data the inverse kinematics iterates on, shared with other controllers that never run
  // theirs at the same time (kinematics_scratch.h); before Start. Without one, or with one that
  // does not fit Start's model, Start makes one of its own.
  void ShareScratch(std::shared_ptr<KinematicsScratch> scratch) { scratch_ = std::move(scratch); }

  std::string_view name() const override { return config_.name; }
  std::span<const std::string> claimed_actuators() const override { return config_.actuators; }
  void Start(const mjModel& model, const mjData& data) override;
  UpdateResult Update(double t, double dt, const mjModel& model, mjData* data) override;
  void Substep(const mjModel& model, mjData* data) override;
  void FinishPeriod(const mjModel& /*model*/, mjData* data) override { group_.Finish(data); }
  void ExportCommands(std::span<ActuatorCommand> by_actuator) const override {
    group_.ExportCommands(by_actuator);
  }

  // Goals. None allocates or throws; an invalid goal makes the next Update fail with
  // kInvalidGoal. Preconditions: Start has run.
  // World pose of the site: position (m) and rotation (site axes in world coordinates).
  void SetPoseGoal(const Eigen::Vector3d& position, const Eigen::Matrix3d& rotation);
  void SetPoseGoal(const Eigen::Vector3d& position, const Eigen::Matrix3d& rotation,
                   PoseMotion motion);
  // A pose goal that accepts any rotation about `free_axis` (a unit vector in the site frame,
  // through the site; e.g. a held cylinder's axis): only where that axis points is controlled,
  // as goal `rotation` has it, and the rotation about it is left to the arm (the task has five
  // dimensions; a redundant arm's null space keeps its joints off their limits). Errors and
  // completion are measured against the goal rotation of that family nearest the site's.
  // A zero `free_axis` is a full pose goal.
  void SetPoseGoal(const Eigen::Vector3d& position, const Eigen::Matrix3d& rotation,
                   PoseMotion motion, const Eigen::Vector3d& free_axis);
  // Joint positions, one per actuator (rad or m), inside the joint ranges.
  void SetJointGoal(const Eigen::Ref<const Eigen::VectorXd>& q);
  // Stops and reports done: the command brakes to zero at joint_acceleration_limit (from full
  // speed in 57 ms, the reference 16 mrad on), as after a failure, since a reference stopped
  // at once is a step the servos overshoot (Baxter's arm stopped at full speed in the cell:
  // 0.62 rad/s). A later goal ramps up from where the command is.
  void Hold();
  // Starts holding the configuration in `data` (q_ref = q + static offset), like Start but
  // without resolving names or sizing buffers: Start must have run with this model layout.
  // Does not allocate. For a predictor that copies the twin's state into its own data.
  void HoldCurrent(const mjData& data);

  const ArmControllerConfig& config() const { return config_; }
  const ServoGroup& group() const { return group_; }
  int site() const { return site_; }
  // Measured errors at the last Update: position (m) and orientation (rad) for pose goals, the
  // largest joint error (rad) for joint goals.
  double position_error() const { return position_error_; }
  double orientation_error() const { return orientation_error_; }
  double joint_error() const { return joint_error_; }

 private:
  enum class Mode { kHold, kPose, kJoint };
  using Gram =
      Eigen::Matrix<double, Eigen::Dynamic, Eigen::Dynamic, 0, kMaxGroupJoints, kMaxGroupJoints>;

  // Damped least squares with limit locking and null-space avoidance at configuration q (the
  // reference, or the inverse-kinematics iterate), from jacobian_: fills qdot_.
  // null_scale multiplies the null-space gain.
  void SolveJointVelocities(const Eigen::Matrix<double, 6, 1>& twist, const GroupVector& q,
                            double null_scale);
  // Inverse kinematics of the pose goal from the predicted rest configuration, on scratch_
  // (its whole qpos written first), and once more from the middle of the joint ranges when
  // that start ends far from the goal. On success stores the solution in goal_q_ and returns
  // true.
  bool SolveInverseKinematics(const mjModel& model, const mjData& data);
  // The damped iteration from `start` (on ik_q_); `position_error` [m] where it ended.
  bool IterateInverseKinematics(const mjModel& model, mjData* scratch, const GroupVector& start,
                                double* position_error);
  // Joint-space line towards goal_q_: fills qdot_ (not yet limited); returns the largest
  // predicted joint error.
  double JointLineVelocities();
  // Scales qdot_ as a whole to the speed limit, the ramp and the joint ranges, and its change
  // to the acceleration limit; integrates.
  void LimitAndIntegrate(double dt);
  // LimitAndIntegrate towards a zero command (holding, failed).
  void Brake(double dt);
  UpdateResult Progress(double t, double error);
  // The goal rotation for a site at `rotation`: goal_rotation_, or with a free axis the one of
  // goal_rotation_ * Rot(free_axis_, any angle) nearest `rotation` (the smallest turn of the
  // site's axis onto the goal's).
  Eigen::Matrix3d GoalRotationFor(const Eigen::Matrix3d& rotation) const;
  // With a free axis: removes the angular velocity about that axis (world: rotation *
  // free_axis_) from jacobian_'s rotation rows, so the task does not constrain it.
  void FreeAxialRotation(const Eigen::Matrix3d& rotation);

  ArmControllerConfig config_;
  ServoGroup group_;
  int site_ = -1;
  Mode mode_ = Mode::kHold;
  bool goal_valid_ = true;
  Eigen::Vector3d goal_position_ = Eigen::Vector3d::Zero();
  Eigen::Matrix3d goal_rotation_ = Eigen::Matrix3d::Identity();
  Eigen::Vector3d free_axis_ = Eigen::Vector3d::Zero();  // site frame, unit; zero: none
  GroupVector goal_q_;

  PoseMotion motion_ = PoseMotion::kJointInterpolated;
  bool ik_pending_ = false;   // solve the inverse kinematics at the next Update
  bool joint_phase_ = false;  // kJointInterpolated: still on the joint-space line

  // buffers sized at Start
  std::shared_ptr<KinematicsScratch> scratch_;
  GroupVector ik_q_;
  std::vector<mjtNum> jacp_;
  std::vector<mjtNum> jacr_;
  SiteJacobian jacobian_;
  SiteJacobian masked_;
  GroupVector q_, qvel_, offset_, qdot_, null_, gradient_;
  Gram gram_;
  Gram projector_;
  Gram undamped_;
  Eigen::LDLT<Gram> ldlt_;
  std::array<bool, kMaxGroupJoints> locked_{};

  double speed_fraction_ = 0.0;  // of the margin-scaled limit used at the last step
  bool governed_ = false;        // the governor slowed the command since the last tick
  bool failed_ = false;
  FailureReason failure_ = FailureReason::kNone;
  StallDetector stall_;
  double position_error_ = 0.0;
  double orientation_error_ = 0.0;
  double joint_error_ = 0.0;
};

}  // namespace conchrc::control

#endif  // CONCHRC_CONTROL_RESOLVED_RATE_H_
