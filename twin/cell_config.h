// The cell description: what stands where in the inspection cell, read from a YAML file.
//
// Every option has a default (the paper's cell, see models/cell/inspection_cell.yaml for the
// documented file); loading rejects unknown keys and out-of-range values with the file, line and
// key. Frames: world x points from Baxter towards the table, z up, origin on the floor under
// Baxter's torso. Units: metres, radians, kilograms, seconds.
#ifndef CONCHRC_TWIN_CELL_CONFIG_H_
#define CONCHRC_TWIN_CELL_CONFIG_H_

#include <Eigen/Core>
#include <cstdint>
#include <map>
#include <optional>
#include <stdexcept>
#include <string>
#include <vector>

#include "control/robot_action.h"
#include "perception/inspection_label.h"
#include "twin/yaml_reader.h"

namespace conchrc::twin {

// Bad cell file: "file:line: key: what was expected".
using CellConfigError = ConfigError;

struct ServoGain {
  std::string match;  // ECMAScript regex searched in the joint name; first match wins
  double kp = 0.0;    // position gain [N m/rad or N/m], > 0
  double kv = 0.0;    // velocity gain [N m s/rad or N s/m], >= 0
};

// What one robot agent's controllers drive (the cell file's robots[i].controllers.<agent>): the
// resolved-rate arms and the youBot base, whose servos are named as their joints.
struct ControllerChainConfig {
  control::Agent agent = control::Agent::kBaxterLeft;
  std::vector<std::string> joints;  // in chain order; the base: x, y, theta
  // Arms only: the end-effector site (one of the robot's `sites`), the two finger joints and
  // finger links, and the finger joints' open and closed positions [m].
  std::string site;
  std::vector<std::string> fingers;
  std::vector<std::string> finger_bodies;
  double finger_open = 0.0;
  double finger_closed = 0.0;
  // The base only: the body its joints move.
  std::string body;
  // The file's line (1-based) of each name, by its key below the chain ("joints[1]", "site",
  // "fingers[0]", "body", ...): the names are checked against the model at Cell::Build, after the
  // YAML is gone, and a name the model lacks is reported at its line.
  std::map<std::string, int> lines;
};

struct RobotConfig {
  std::string name;  // "baxter" or "youbot" (the twin knows their roles by these names)
  std::string urdf;  // path, relative to the cell file's folder
  Eigen::Vector3d position = Eigen::Vector3d::Zero();  // URDF root in world [m]
  double yaw = 0.0;                                    // [rad]
  double armature = 0.01;                              // added to every joint
  bool gravity_compensation = true;    // the loop cancels gravity on the robot's joints
  std::vector<ServoGain> servo_gains;  // position servos on every non-fixed joint
  std::map<std::string, double> home;  // keyframe `home` joint positions (others: 0 or range)
  // Sites to add: site name -> URDF link that carries it (at the link frame).
  std::map<std::string, std::string> sites;
  // The robot's agents' controller chains (ParseControllers, twin/cell_controllers.h).
  std::vector<ControllerChainConfig> controllers;
};

struct BoxConfig {
  std::string name;
  Eigen::Vector3d position = Eigen::Vector3d::Zero();  // centre of the bottom face [m]
  Eigen::Vector3d size{0.3, 0.3, 0.15};                // outer x, y, height [m]
  Eigen::Vector4d rgba{0.6, 0.6, 0.6, 1};
};

struct CameraConfig {
  std::string name;
  std::string body = "world";  // body that carries the camera ("world" or a URDF link)
  Eigen::Vector3d position = Eigen::Vector3d::Zero();  // in the body frame [m]
  Eigen::Vector3d look_at = Eigen::Vector3d::UnitX();  // point looked at, body frame [m]
  double fovy = 45.0;                                  // vertical field of view [deg], in (0, 180)
  int width = 640;                                     // default render size [px]
  int height = 480;
};

// kTag: QR tags carrying the label (the paper's surrogate). kVisual: a wood surface with rendered
// defects (cracks, knots, stains; FAULTY) or without (NON_FAULTY), from the seed; NA has no
// visual meaning there and is rejected.
enum class ObjectSurface { kTag, kVisual };

// "tag", "visual": the file's spelling.
std::string ToString(ObjectSurface surface);

struct ObjectsConfig {
  int count = 4;  // 1 .. 32
  // Labels in object order (the file spells them FAULTY, NON_FAULTY, NA). Empty: drawn from the
  // seed.
  std::vector<perception::InspectionLabel> labels;
  std::uint64_t seed = 1;        // drives placement and drawn labels
  double radius = 0.02;          // [m]
  double height = 0.10;          // [m]
  double mass = 0.08;            // [kg]
  double min_separation = 0.25;  // between object centres in the warehouse area [m]
  // What the inspection looks at (the file's objects.surface: tag or visual).
  ObjectSurface surface = ObjectSurface::kTag;
};

struct OperatorConfig {
  Eigen::Vector3d position{1.45, 0.0, 0.0};  // standing place, feet on the floor [m]
  double yaw = 3.14159265358979;             // facing Baxter [rad]
  double height = 1.75;                      // body height [m], 1.4 .. 2.1
};

// The cell file's `places:`: where the robots and the operator meet and where objects are put,
// tuned for the cell's layout (twin/cell_places.h resolves them into world places). Offsets "from
// the operator" are along world axes from the operator's standing place, so these places follow
// `operator.position`. Every key is required: no place is written in the code.
struct PlacesConfig {
  // Baxter's right arm presents an object to the left arm here (world) [m].
  Eigen::Vector3d arm_handover = Eigen::Vector3d::Zero();
  // The youBot arm's joint positions (arm_joint_1..5) while carrying and at the hand-over [rad].
  Eigen::Matrix<double, 5, 1> youbot_carry_joints = Eigen::Matrix<double, 5, 1>::Zero();
  Eigen::Matrix<double, 5, 1> youbot_handover_joints = Eigen::Matrix<double, 5, 1>::Zero();
  // (dx, dy) from the operator [m] and the world yaw [rad] of the youBot's base at the hand-over,
  // and of the operator when taking from it.
  Eigen::Vector3d youbot_handover_from_operator = Eigen::Vector3d::Zero();
  Eigen::Vector3d operator_at_youbot_from_operator = Eigen::Vector3d::Zero();
  // Objects are put down this far short of the table's centre line (towards Baxter) [m], at
  // these world y, alternating, and at the spare y when a recovery left both occupied.
  double table_setback = 0.0;
  Eigen::Vector2d table_spots_y = Eigen::Vector2d::Zero();
  double spare_table_spot_y = 0.0;
  // Baxter's right gripper offers an object back to the operator over the table spots' x, this
  // far along world y from the operator and this high above the table top [m].
  double hand_back_from_operator_y = 0.0;
  double hand_back_above_table = 0.0;
};

struct CellConfig {
  std::string source;       // the file it came from ("<defaults>" if none)
  std::string base_dir;     // folder against which relative paths resolve
  double timestep = 0.002;  // physics step [s], 0.0001 .. 0.01
  std::vector<RobotConfig> robots;
  Eigen::Vector3d table_position{0.85, 0.0, 0.0};  // centre of the table's footprint [m]
  Eigen::Vector3d table_size{0.6, 1.2, 0.75};      // x, y, top height [m]
  std::vector<BoxConfig> boxes;
  Eigen::Vector2d warehouse_center{3.5, 2.5};  // [m]
  Eigen::Vector2d warehouse_size{1.5, 1.0};    // [m]
  OperatorConfig human;
  std::vector<CameraConfig> cameras;
  ObjectsConfig objects;
  std::optional<PlacesConfig> places;  // the file's `places:` (none: Cell::places() refuses)
  int offscreen_width = 1280;          // MuJoCo offscreen buffer [px], 16 .. 4096
  int offscreen_height = 960;
};

// Reads a cell file. Throws CellConfigError naming the file, line and key.
CellConfig LoadCellConfig(const std::string& path);

// Parses cell YAML text; `source` names it in messages, `base_dir` resolves relative paths.
CellConfig ParseCellConfig(const std::string& yaml_text, const std::string& source,
                           const std::string& base_dir);

// Overrides from the command line, `key=value` with dotted keys (objects.count=2,
// objects.seed=7, objects.labels=FAULTY,NA). Throws CellConfigError naming the key.
// objects.labels sets objects.count to the number of labels; a later objects.count that differs
// from the labels' number drops them (the labels are then drawn from objects.seed), so that
// `--set objects.count=2` works with a cell file that lists four labels.
void ApplyOverride(CellConfig* config, const std::string& assignment);

}  // namespace conchrc::twin

#endif  // CONCHRC_TWIN_CELL_CONFIG_H_
