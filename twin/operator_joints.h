// The operator body's joints as the behaviour model drives them (twin/operator_body.h builds
// them): their order in the model's plans, the actuators and hand sites by name, and the named
// arm poses and trunk postures. Units: metres (x, y, crouch), radians (yaw, arm joints, bend).
#ifndef CONCHRC_TWIN_OPERATOR_JOINTS_H_
#define CONCHRC_TWIN_OPERATOR_JOINTS_H_

#include <array>

namespace conchrc::twin {

enum class Side { kRight, kLeft };

// x, y, yaw, right flex/abd/elbow/wrist, left ditto, crouch, bend
inline constexpr int kOperatorJoints = 13;

// Joint order of the model: base, then right arm, then left arm (flex, abd, elbow, wrist), then
// the trunk (crouch, bend).
inline constexpr std::array<const char*, kOperatorJoints> kOperatorActuators = {
    "operator_x",
    "operator_y",
    "operator_yaw",
    "operator_right_shoulder_flex",
    "operator_right_shoulder_abd",
    "operator_right_elbow",
    "operator_right_wrist",
    "operator_left_shoulder_flex",
    "operator_left_shoulder_abd",
    "operator_left_elbow",
    "operator_left_wrist",
    "operator_crouch",
    "operator_bend",
};
inline constexpr std::array<const char*, 2> kOperatorHandSites = {"operator_right_hand_site",
                                                                  "operator_left_hand_site"};

// The first of the `side` arm's four joints in that order.
constexpr int ArmOffset(Side side) { return side == Side::kRight ? 3 : 7; }
inline constexpr int kPostureOffset = 11;  // crouch, bend

// Arm poses (flex, abd, elbow, wrist) [rad]; see operator_body.h for the joint signs.
using ArmPose = std::array<double, 4>;
// Trunk postures (crouch [m], bend [rad]).
using Posture = std::array<double, 2>;

}  // namespace conchrc::twin

#endif  // CONCHRC_TWIN_OPERATOR_JOINTS_H_
