// A group of position servos, each driving one hinge or slide joint, commanded through an
// integrated reference.
//
// Why position servos with an integrated reference (and not velocity actuators): the twin's arm,
// base and finger actuators are MuJoCo position servos (`general` actuators with affine bias,
// force = kp * (ctrl - gear * q) - kv * gear * qdot, as in the public MuJoCo model collection),
// which hold a pose against gravity and contact when a controller is done, and whose stiffness
// is what a real robot's joint position loop gives. The controllers integrate a velocity command
// into the servo reference q_ref (ctrl = gear * q_ref), so the velocity limits act on the
// reference; the servo follows it with a small lag.
//
// A plain position reference lags a moving servo by (kv + damping) / kp * qdot and then creeps
// in on the servo's slow pole after the reference stops. Write therefore adds velocity
// and acceleration feed-forward through the position input,
//   ctrl = gear * (q_ref + ((kv + damping) * v_ref + M_ii * a_ref) / kp),
// which cancels the damping force at the reference velocity and the inertial force of the
// reference acceleration (M_ii: the joint's diagonal of the joint-space inertia, armature
// included, from the last forward pass; coupling between joints is left to the servo): the
// joint tracks without that lag, does not overshoot the reference speed after a ramp, and is at
// the reference when the reference stops.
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
#include <array>
#include <span>
#include <string>
#include <string_view>

namespace conchrc::control {

// Largest number of joints one controller drives (a 7-joint arm, with room for one more). All
// per-joint buffers are fixed-capacity so nothing allocates in the loop.
inline constexpr int kMaxGroupJoints = 8;
using GroupVector = Eigen::Matrix<double, Eigen::Dynamic, 1, 0, kMaxGroupJoints, 1>;

class ServoGroup {
 public:
  // Resolves each actuator name to a position servo on a 1-dof joint. Throws
  // ControllerConfigError (naming `owner`) for an unknown name, more than kMaxGroupJoints
  // names, a transmission other than a hinge or slide joint, an actuator that is not a position
  // servo (gaintype fixed with kp > 0, biastype affine with biasprm[1] = -kp), or two
  // actuators on one joint.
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
  // q_ref += qdot * dt; qdot becomes the reference velocity (feed-forward).
  // The acceleration feed-forward is (qdot - previous qdot) / dt.
  void Integrate(const GroupVector& qdot, double dt) {
    reference_ += qdot * dt;
    acceleration_ = (qdot - velocity_) / dt;
    velocity_ = qdot;
  }
  // Sets the reference velocity and acceleration to zero (holding).
  void StopVelocity() {
    velocity_.setZero(size_);
    acceleration_.setZero(size_);
  }
  // Writes the ctrl of the file comment for every actuator of the group.
  void Write(mjData* data) const;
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
  std::array<int, kMaxGroupJoints> inertia_address_{};  // of the joint's diagonal in qM
  GroupVector reference_;
  GroupVector velocity_;
  GroupVector acceleration_;
};

}  // namespace conchrc::control

#endif  // CONCHRC_CONTROL_SERVO_GROUP_H_
