// A group of position servos, each driving one hinge or slide joint, commanded through an
// integrated reference.
//
// Why position servos with an integrated reference (and not velocity actuators): the twin's arm,
// base and finger actuators are MuJoCo position servos (`general` actuators with affine bias,
// force = kp * (ctrl - gear * q) - kv * gear * qdot, as in the public MuJoCo model collection),
// which hold a pose against gravity and contact when a controller is done, and whose stiffness
// is what a real robot's joint position loop gives. The twin's servos carry kv in the joint's
// damping instead (biasprm[2] = 0, implicit in MuJoCo's Euler; a force-limited one has a user
// bias that keeps the saturation, twin/cell_assembly.h): the feed-forward below uses
// -biasprm[2] + damping, the joint's whole viscous gain, either way. The controllers integrate a
// velocity command into the servo reference q_ref (ctrl = gear * q_ref), so the velocity limits act
// on the reference; the servo follows it with a small lag.
//
// A plain position reference lags a moving servo by (kv + damping) / kp * qdot and then creeps
// in on the servo's slow pole after the reference stops. Write therefore adds velocity
// and acceleration feed-forward through the position input,
//   ctrl = gear * (q_ref + ((kv + damping) * v_ref + M_ii * a_ref) / kp),
// which cancels the damping force at the reference velocity and the inertial force of the
// reference acceleration, (M a_ref)_i with M the group's block of the joint-space inertia
// (armature included, from the last forward pass), coupling between the joints included (a
// shoulder ramping up is pushed by the reaction of the elbow and wrist; with the diagonal alone
// Baxter's s0 overshot its reference speed by 8 % at the end of a ramp): the joint tracks
// without that lag, does not overshoot the reference speed after a ramp, and is at the
// reference when the reference stops.
//
// The reference moves continuously, not in steps at the control rate: Integrate sets the end of
// the period's reference and its velocity, and Advance, called at every physics step between two
// control ticks, moves the written reference along that velocity (a real robot's joint
// interpolator does the same between trajectory points). A reference stepping at the control
// rate (10 ms) and held in between makes a stiff servo spurt after every step: its measured
// speed ripples about the commanded one, and in the twin the wrist joints ran 10 % over the
// 0.6 rad/s the reference kept (0.628 rad/s). Interpolated at the physics rate the ripple is gone.
//
// The reference VELOCITY is continuous too: a new command does not replace the old one at once;
// the reference velocity ramps linearly from the one being written to the new command over
// kVelocityRampTime (the twin's whole control period), then holds it, and the acceleration
// feed-forward is that ramp's (the mean over each physics step). A reference velocity that
// stepped at a tick made the damping feed-forward (kv + damping) * v_ref and the acceleration
// feed-forward (sized for a change spread over the period) push in one physics step what the
// period should have spread out, and light joints overshot the new reference speed by more
// than the change (Baxter's e0 then rings at the physics rate, as explicit actuator damping
// near its stability edge does). Where a behaviour changed its command with the arm moving
// (Baxter: the joint-space line handing over to the Cartesian law, right_e0's command changing
// by 0.44 rad/s in a tick; the youBot: arm_joint_4 locked at its range margin, arm_joint_3's
// command stepping by 0.28 rad/s) one physics step measured 0.687 and 0.699 rad/s (issue 4).
// A ramp is a blend of two commands that each keep the limits, so the reference keeps them at
// every step. It delays the reference by half its length (5 ms); a fixed length, not the
// period, gives a coarser period (the predictor's kinematic tier) the same motion.
//
// Under load the servo settles short of its reference by the static offset
// (gravity + Coriolis - applied - constraint forces) / (kp * gear^2) per joint. StaticOffset
// estimates it from mjData, so a controller can predict where the joint will come to rest
// (q_ref - offset) and steer that prediction, instead of the lagging measured position: this
// removes the overshoot a cascade of velocity integrator and servo would otherwise have, and
// still corrects the gravity sag.
#ifndef CONCHRC_CONTROL_SERVO_GROUP_H_
#define CONCHRC_CONTROL_SERVO_GROUP_H_

#include <mujoco/mujoco.h>

#include <Eigen/Core>
#include <algorithm>
#include <array>
#include <span>
#include <string>
#include <string_view>

#include "control/controller.h"

namespace conchrc::control {

// Largest number of joints one controller drives (a 7-joint arm, with room for one more). All
// per-joint buffers are fixed-capacity so nothing allocates in the loop.
inline constexpr int kMaxGroupJoints = 8;
// Length of the reference velocity's ramp from one command to the next, s (see the file
// comment): the twin's control period, so the twin's reference velocity is continuous.
inline constexpr double kVelocityRampTime = 0.01;
using GroupVector = Eigen::Matrix<double, Eigen::Dynamic, 1, 0, kMaxGroupJoints, 1>;

class ServoGroup {
 public:
  // Resolves each actuator name to a position servo on a 1-dof joint. Throws
  // ControllerConfigError (naming `owner`) for an unknown name, more than kMaxGroupJoints
  // names, a transmission other than a hinge or slide joint, an actuator that is not a position
  // servo (gaintype fixed with kp > 0, biastype affine, or user as the twin's force-limited
  // servos, with biasprm[1] = -kp), or two actuators on one joint.
  void Resolve(const mjModel& model, std::span<const std::string> actuator_names,
               std::string_view owner);

  int size() const { return size_; }
  int actuator(int i) const { return actuator_[static_cast<size_t>(i)]; }
  int joint(int i) const { return joint_[static_cast<size_t>(i)]; }
  int qpos_address(int i) const { return qpos_[static_cast<size_t>(i)]; }
  int dof_address(int i) const { return dof_[static_cast<size_t>(i)]; }
  // Joint range (rad or m); -inf/+inf when the joint is not limited.
  double lower(int i) const { return lower_[static_cast<size_t>(i)]; }
  double upper(int i) const { return upper_[static_cast<size_t>(i)]; }
  // Stiffness at the joint, kp * gear^2 (N m/rad or N/m).
  double stiffness(int i) const { return stiffness_[static_cast<size_t>(i)]; }

  // Joint positions / velocities of the group from data.
  void Positions(const mjData& data, GroupVector* q) const;
  void Velocities(const mjData& data, GroupVector* qdot) const;

  // Estimated q_ref - q at rest under the present load (see the file comment). Uses
  // qfrc_bias, qfrc_applied and qfrc_constraint of the last forward pass.
  void StaticOffset(const mjData& data, GroupVector* offset) const;

  // The servo reference (joint coordinates).
  const GroupVector& reference() const { return reference_; }
  void SetReference(const GroupVector& reference) {
    reference_ = reference;
    StopVelocity();
  }
  // Starts holding the present configuration: q_ref = q + static offset.
  void HoldCurrent(const mjData& data);
  // Starts a control period of length dt (> 0) with the command qdot: the reference velocity
  // ramps from the one written last to qdot over min(dt, kVelocityRampTime), then holds qdot
  // to the end of the period, where q_ref (reference()) is. The written reference is the one
  // at the end of the coming physics step until Advance moves it on.
  void Integrate(const GroupVector& qdot, double dt);
  // Sets the reference velocity and acceleration to zero, the reference at q_ref (holding).
  void StopVelocity();
  // Scales the reference velocity for the rest of the period by s in [0, 1], as a whole (the
  // direction is kept); q_ref, the end of the period, moves back accordingly.
  void ScaleVelocity(double s);
  // The command of the present period (the reference velocity at the end of its ramp).
  const GroupVector& velocity() const { return velocity_; }
  // Writes the ctrl of the file comment for every actuator of the group, for the reference,
  // its velocity and its mean acceleration over the coming physics step.
  void Write(mjData* data) const;
  // One physics step later, between control ticks: the reference moves on along the period's
  // profile by the physics timestep (never past q_ref) and Write runs.
  void Advance(mjData* data) {
    elapsed_ = std::min(period_, elapsed_ + timestep_);
    Write(data);
  }
  // The reference at the end of the period (Advance to the end at once) and Write.
  void Finish(mjData* data) {
    elapsed_ = period_;
    Write(data);
  }
  // The present period's command of every actuator of the group into by_actuator[actuator id]:
  // velocity() and reference() (hardware_interface.h). Does not allocate.
  void ExportCommands(std::span<ActuatorCommand> by_actuator) const {
    for (int i = 0; i < size_; ++i) {
      ActuatorCommand& out = by_actuator[static_cast<size_t>(actuator_[static_cast<size_t>(i)])];
      out.velocity = velocity_[i];
      out.position = reference_[i];
      out.set = true;
    }
  }
  // The feed-forward lead time (kv + damping) / kp of joint i, s.
  double lead_time(int i) const { return lead_[static_cast<size_t>(i)]; }

 private:
  int size_ = 0;
  std::array<int, kMaxGroupJoints> actuator_{};
  std::array<int, kMaxGroupJoints> joint_{};
  std::array<int, kMaxGroupJoints> qpos_{};
  std::array<int, kMaxGroupJoints> dof_{};
  std::array<double, kMaxGroupJoints> gear_{};
  std::array<double, kMaxGroupJoints> stiffness_{};
  std::array<double, kMaxGroupJoints> lower_{};
  std::array<double, kMaxGroupJoints> upper_{};
  std::array<double, kMaxGroupJoints> lead_{};
  // qM address of M(dof i, dof j) of the group when dof j is dof i or one of its ancestors,
  // else -1 (MuJoCo stores row i from the diagonal up the parent chain)
  std::array<std::array<int, kMaxGroupJoints>, kMaxGroupJoints> inertia_address_{};
  // The reference over the present period, from its start (time 0) to period_: it leaves
  // ramp_position_ at ramp_start_ with ramp_velocity_, whose velocity ramps linearly to
  // velocity_ by ramp_end_ and holds it after. elapsed_ is the time of the reference written
  // last (the end of the physics step it was written for).
  GroupVector PositionAt(double time) const;
  GroupVector VelocityAt(double time) const;
  // Starts the rest of the period at the reference written last, with `velocity` there.
  void Rebase(const GroupVector& velocity);

  double timestep_ = 0.0;  // physics timestep of the model, s
  double period_ = 0.0;
  double elapsed_ = 0.0;
  double ramp_start_ = 0.0;
  double ramp_end_ = 0.0;
  GroupVector ramp_position_;
  GroupVector ramp_velocity_;
  GroupVector reference_;  // at the end of the period
  GroupVector velocity_;
};

}  // namespace conchrc::control

#endif  // CONCHRC_CONTROL_SERVO_GROUP_H_
