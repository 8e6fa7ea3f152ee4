// Conversion of a URDF robot description (parsed with urdfdom) into MJCF text for MuJoCo 2.2.2.
//
// Frames: URDF joint origins become MJCF body poses relative to the parent body; joint axes are
// in the child link frame, as in URDF. Inertias are rotated from the URDF inertial frame into the
// body frame and handed to MuJoCo as fullinertia. A chain of "virtual" links (no <inertial>, no
// geometry, one non-fixed child joint) is merged into the first real descendant as a body with
// several joints, the MuJoCo way to express e.g. a holonomic base (slide x, slide y, hinge z)
// without massless moving bodies, which MuJoCo rejects.
#ifndef CONCHRC_TWIN_URDF_TO_MJCF_H_
#define CONCHRC_TWIN_URDF_TO_MJCF_H_

#include <Eigen/Core>
#include <Eigen/Geometry>
#include <map>
#include <stdexcept>
#include <string>
#include <vector>

namespace conchrc::twin {

// A URDF file that does not parse or that uses what the twin cannot simulate (meshes, planar or
// floating joints below the root). Names the file and the offending link or joint.
class UrdfError : public std::invalid_argument {
 public:
  using std::invalid_argument::invalid_argument;
};

struct UrdfConversionOptions {
  // Prepended to every body and joint name (empty: URDF names unchanged, as the robots' ROS
  // interfaces use them).
  std::string prefix;
  // Pose of the URDF root link in the world frame [m, rad about world z].
  Eigen::Vector3d base_position = Eigen::Vector3d::Zero();
  double base_yaw = 0.0;
  // Contact bitmasks of every collision geom (see twin/cell_builder.cc for the scheme).
  int contype = 2;
  int conaffinity = 0;
  // Rotor inertia added to every non-fixed joint [kg m^2 or kg].
  double armature = 0.01;
  // Extra MJCF elements (sites, cameras) to insert inside the body of a link, by URDF link name.
  std::map<std::string, std::string> body_extras;
};

// One simulated joint, as MuJoCo will see it.
struct ConvertedJoint {
  std::string name;  // with prefix
  bool prismatic = false;
  bool limited = false;
  double lower = 0.0;  // [rad] or [m]
  double upper = 0.0;
  double effort = 0.0;    // URDF effort limit [N m] or [N]; 0 if none
  double velocity = 0.0;  // URDF velocity limit [rad/s] or [m/s]; 0 if none
  double damping = 0.0;
};

struct ConvertedRobot {
  std::string name;                    // URDF robot name
  std::string body_xml;                // one <body> tree, ready for <worldbody>
  std::string contact_xml;             // <exclude> elements for adjacent links
  std::vector<ConvertedJoint> joints;  // in depth-first order
  std::vector<std::string> bodies;     // body names, with prefix
  double total_mass = 0.0;             // [kg]
};

// Parses `urdf_path` and converts it. Throws UrdfError naming the file on any problem.
ConvertedRobot ConvertUrdfFile(const std::string& urdf_path, const UrdfConversionOptions& options);

// Same, from URDF text; `source_name` names it in error messages.
ConvertedRobot ConvertUrdfString(const std::string& urdf_xml, const std::string& source_name,
                                 const UrdfConversionOptions& options);

// Number formatting for MJCF attributes: shortest round-trip-safe text of each value.
std::string FormatNumbers(std::initializer_list<double> values);

}  // namespace conchrc::twin

#endif  // CONCHRC_TWIN_URDF_TO_MJCF_H_
