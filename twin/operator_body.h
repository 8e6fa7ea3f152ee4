// The human operator's body in the twin: a standing person whose arms move through real joints
// driven by position servos, so the smartwatch on the right wrist senses real motion (a wrist
// on a mocap body would have no velocity in MuJoCo and sense only gravity).
//
// Frame of the body: origin on the floor between the feet, +x the facing direction, z up. The
// base moves on the floor through operator_x, operator_y (slides, world axes) and operator_yaw
// (hinge about z), like the youBot's holonomic base. Each arm has shoulder flexion (positive
// raises the arm forward), shoulder abduction (positive away from the body), elbow flexion and
// wrist flexion (positive forward/up). Posture: operator_crouch (slide, metres, negative lowers
// the pelvis: a squat) and operator_bend (hinge at the hip, positive bends the trunk forward),
// so the hands reach the floor.
#ifndef CONCHRC_TWIN_OPERATOR_BODY_H_
#define CONCHRC_TWIN_OPERATOR_BODY_H_

#include <string>
#include <utility>
#include <vector>

#include "twin/cell_config.h"

namespace conchrc::twin {

struct OperatorJoint {
  std::string name;
  bool limited = true;
  double lower = 0.0, upper = 0.0;  // [rad] or [m]
  double home = 0.0;
  double kp = 0.0, kv = 0.0;  // position servo gains
};

struct OperatorBody {
  std::string body_xml;    // the "operator" body tree for <worldbody>
  std::string sensor_xml;  // wrist accelerometer and gyro (the smartwatch)
  std::vector<OperatorJoint> joints;
  // Sites where the operator holds objects, with their bodies: right hand, left hand.
  std::vector<std::pair<std::string, std::string>> hand_sites;
};

// Names the rest of the twin relies on.
inline constexpr const char* kOperatorWristSite = "operator_wrist";
inline constexpr const char* kOperatorAccelerometer = "operator_wrist_acc";
inline constexpr const char* kOperatorGyro = "operator_wrist_gyro";

OperatorBody MakeOperatorBody(const OperatorConfig& config, int contype, int conaffinity);

}  // namespace conchrc::twin

#endif  // CONCHRC_TWIN_OPERATOR_BODY_H_
