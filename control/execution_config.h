// The execution manager's configuration: the controller names of the cell's robots (from the
// cell description), the grasp geometry, the inspection's views, tolerances, the timing
// `conchrc calibrate` fits and the seeded fault probabilities. The numeric defaults are the
// inspection cell's (models/cell).
#ifndef CONCHRC_CONTROL_EXECUTION_CONFIG_H_
#define CONCHRC_CONTROL_EXECUTION_CONFIG_H_

#include <string>
#include <vector>

namespace conchrc::control {

// What one arm agent's controllers drive: the arm's joint servos (actuators named as their
// joints), its end-effector site, the two finger servos and finger links, and the fingers' open
// and closed joint positions.
struct ArmNames {
  std::vector<std::string> actuators;
  std::string site;
  std::vector<std::string> finger_actuators;
  std::vector<std::string> finger_bodies;
  double finger_open = 0.0;    // m
  double finger_closed = 0.0;  // m
};

// What the youBot base's controller drives: its planar joints' servos (x, y, theta) and the body
// whose world pose they move (its pose at zero joints is the origin).
struct BaseNames {
  std::vector<std::string> actuators;
  std::string body;
};

// The names of everything the robot agents' controllers drive. Control knows none of them: they
// come from the cell description (twin::ControllerNamesOf, the cell file's `controllers`), and a
// name the model lacks is refused when the manager is built.
struct ControllerNames {
  ArmNames baxter_left;
  ArmNames baxter_right;
  ArmNames youbot_arm;
  BaseNames youbot_base;
};

struct ExecutionConfig {
  ControllerNames names;

  // Controller tuning (the arm/base structs' defaults otherwise; the paper's speed limits).
  double arm_position_tolerance = 0.002;  // m
  double youbot_arm_position_tolerance = 0.003;

  // Grasp geometry (top-down grasps of standing cylinders). Depth of the fingertip site below
  // the object's top, m: Baxter's fingers are 0.113 m long, the youBot's 0.046 m.
  double baxter_grasp_depth = 0.045;
  double youbot_grasp_depth = 0.03;
  double pregrasp_height = 0.12;   // approach from this far above (or behind, for side grasps), m
  double retreat_distance = 0.10;  // back off along the gripper axis before leaving an object, m
  // youBot: the object's distance ahead of the base centre when the base stops next to it, m.
  double youbot_reach_ahead = 0.40;

  int inspection_views = 4;             // N views of check object status, >= 1
  double inspection_settle_time = 0.2;  // s still before each view
  // Views taken before a confident one may end the inspection, >= 1 (1: the first confident
  // view ends it; inspection_views or more: every view is taken, as a pipeline that reads the
  // whole rotation before it answers). Applies to forecasts too, whose views are not judged.
  int inspection_min_views = 1;
  // Named points (camera, boxes, hand-over, operator): a stalled approach this close (m)
  // counts as arrived.
  double point_tolerance = 0.02;
  // Above a box (0.3 m wide; the object falls in): a stalled approach this close counts, m.
  double box_tolerance = 0.06;
  // Where a side-grasping gripper (the left arm after the hand-over) points over a box: yaw of
  // its axis about world z, rad (0 = +x).
  double side_grasp_box_yaw = 0.0;
  double drop_distance = 0.06;   // m from the gripper site: the object has left it
  double action_timeout = 60.0;  // s of simulated time per action, > 0

  // Timing (the parameters `conchrc calibrate` fits, app/calibrate_fit.h): the fraction of the
  // paper's speed limits the references cruise at, in (0, 1]; it multiplies the controllers'
  // speed_margin (0.95 of the limit at 1), so the limits themselves, the governors and the
  // command limiter stay the paper's and a scale never takes a robot above them. Baxter's arms;
  // the youBot's arm and base.
  double baxter_speed_scale = 1.0;
  double youbot_speed_scale = 1.0;
  // Fingers still this long before an open or close is done, s, >= 0 (a real gripper's time to
  // report its state).
  double gripper_settle_time = 0.05;
  // The youBot's fingers held this long after a close on an object or a waited-for open before
  // the action goes on, s, >= 0 (its driver reports no completion of a gripper command; the
  // real cell's programs waited a fixed time). The youBot base held at its goal this long
  // before a move is done, s, >= 0 (a stop and re-localisation under motion capture).
  double youbot_gripper_dwell = 0.0;
  double base_settle_time = 0.0;

  // Fault probabilities in [0, 1].
  double youbot_grasp_failure = 0.0;
  double youbot_drop = 0.0;
  double baxter_grasp_failure = 0.0;
  double grasp_miss_offset = 0.045;  // m, sideways shift of a failing grasp
};

}  // namespace conchrc::control

#endif  // CONCHRC_CONTROL_EXECUTION_CONFIG_H_
