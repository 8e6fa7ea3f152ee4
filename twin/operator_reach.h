// Reach planning for the operator's arms: the inverse kinematics of a hand to a point from a
// base pose and trunk posture (damped least squares on a scratch copy of the state, never the
// twin's), the posture a person would choose (upright, leaning, squatting: in that order of
// effort), and where to stand (a step towards the point, or along the table) when the point is
// out of reach from where they are.
//
// Frames and units: a base pose is in the model's base-joint coordinates (x, y relative to the
// operator body's origin, yaw); points are world [m]. Planning allocates (Start-time only).
#ifndef CONCHRC_TWIN_OPERATOR_REACH_H_
#define CONCHRC_TWIN_OPERATOR_REACH_H_

#include <mujoco/mujoco.h>

#include <Eigen/Core>
#include <array>
#include <memory>

#include "control/kinematics_scratch.h"
#include "twin/mujoco_handles.h"
#include "twin/operator_joints.h"

namespace conchrc::twin {

// Postures (crouch [m], bend [rad]) in the order a person tries them: upright, leaning over,
// then squatting down with the trunk bent (the floor).
inline constexpr Posture kUpright = {0.0, 0.0};
inline constexpr std::array<Posture, 7> kPostures = {
    {{0.0, 0.0}, {0.0, 0.35}, {0.0, 0.7}, {-0.08, 0.9}, {-0.2, 0.9}, {-0.35, 1.1}, {-0.45, 1.25}}};
// Seconds to move between postures: a full squat takes about 1.2 s, leaning about 0.7 s.
double PostureSeconds(const Posture& from, const Posture& to);

// The operator's joints as resolved in the model (OperatorModel::Start(model, data)).
struct OperatorJointMap {
  std::array<int, kOperatorJoints> qpos{}, dof{};
  std::array<double, kOperatorJoints> lower{}, upper{};   // joint limits (+-1e300: unlimited)
  std::array<int, 2> hand_site{};                         // right, left
  Eigen::Vector3d body_origin = Eigen::Vector3d::Zero();  // world position of the body frame
};

// Limits of reaching and stepping (OperatorModelConfig's, documented there).
struct ReachLimits {
  double reach_tolerance = 0.03;
  double max_step = 0.4;
  Eigen::Vector2d obstacle_center{0.85, 0.0};
  Eigen::Vector2d obstacle_half_size{0.3, 0.6};
  double body_radius = 0.2;
};

class ReachPlanner {
 public:
  // Binds the planner to `model` (kept by reference: it must outlive the planner) with a
  // scratch mjData of its own. Allocates.
  void Bind(const mjModel& model, const OperatorJointMap& joints, const ReachLimits& limits);

  // Inverse kinematics of the `side` arm for `point` with the base at `base` (joint coordinates)
  // and the trunk in `posture` (crouch [m], bend [rad]); the rest of the state from `data`.
  // The arm pose and the remaining distance; true when within the reach tolerance.
  bool PlanReach(const mjData& data, Side side, const Eigen::Vector3d& base,
                 const Eigen::Vector3d& point, double wrist, ArmPose* arm, double* residual,
                 const Posture& posture = {0.0, 0.0});
  // The first posture of kPostures from which the arm reaches `point` from `base`, with the
  // arm pose.
  bool PlanReachAnyPosture(const mjData& data, Side side, const Eigen::Vector3d& base,
                           const Eigen::Vector3d& point, ArmPose* arm, Posture* posture,
                           double* residual);
  // Where the `side` hand site is (world [m]) with the base at `base`, the trunk in `posture`
  // and the arm in `arm` (the operator's chain alone: the rest of the state does not move it).
  Eigen::Vector3d HandAt(Side side, const Eigen::Vector3d& base, const Posture& posture,
                         const ArmPose& arm);
  // How far a base position (joint coordinates) is outside the obstacle grown by body_radius
  // [m] (negative: inside).
  double Clearance(const Eigen::Vector2d& base) const;
  // A base pose (joint coordinates) from which `side` reaches `point` within `tolerance` (the
  // present one if it does, else a step of at most max_step towards it or along the obstacle),
  // with the arm pose; false if none.
  bool FindStand(const mjData& data, Side side, const Eigen::Vector3d& base,
                 const Eigen::Vector3d& point, double tolerance, Eigen::Vector3d* stand,
                 ArmPose* arm, Posture* posture, double* residual);

 private:
  const mjModel* model_ = nullptr;
  // the hand's kinematics only: data without constraint rows (3.6 MB less than an mjData of
  // the cell, issue 19)
  std::unique_ptr<control::KinematicsScratch> scratch_;
  std::array<int, kOperatorJoints> qpos_{}, dof_{};
  std::array<double, kOperatorJoints> lower_{}, upper_{};
  std::array<int, 2> hand_site_{};
  Eigen::Vector3d body_origin_ = Eigen::Vector3d::Zero();
  ReachLimits config_;
};

}  // namespace conchrc::twin

#endif  // CONCHRC_TWIN_OPERATOR_REACH_H_
