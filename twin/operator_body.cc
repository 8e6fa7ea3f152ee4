#include "twin/operator_body.h"

#include <sstream>

#include "twin/urdf_to_mjcf.h"

namespace conchrc::twin {
namespace {

// Segment lengths as fractions of body height (Winter's anthropometric table, rounded).
constexpr double kShoulderHeight = 0.818;
constexpr double kUpperArm = 0.186;
constexpr double kForearm = 0.146;
constexpr double kHand = 0.108;
constexpr double kHipHeight = 0.53;
constexpr double kKneeHeight = 0.285;

// Posture joints: a squat lowers the pelvis (the thighs slide down over the shanks: the twin
// does not model knee angles, only the height they give), and the trunk bends forward at the
// hip. Together they bring the hands to the floor, as picking up a dropped object needs.
constexpr double kMaxCrouch = 0.45;  // [m]
constexpr double kMaxBend = 1.3;     // [rad]

// `shoulder_z`: the shoulder's height in the frame of the body that carries the arm.
std::string Arm(const char* side, double sign, double height, double shoulder_z,
                const std::string& geom_bits, std::vector<OperatorJoint>* joints) {
  // sign: -1 right arm (abduction towards -y), +1 left arm.
  const std::string s(side);
  const double upper = kUpperArm * height, fore = kForearm * height, hand = kHand * height;
  std::ostringstream out;
  out << "      <body name=\"operator_" << s << "_upper_arm\" pos=\""
      << FormatNumbers({0, sign * 0.19, shoulder_z}) << "\">\n"
      << "        <joint name=\"operator_" << s
      << "_shoulder_flex\" type=\"hinge\" axis=\"0 -1 0\" limited=\"true\" range=\"-0.8 3.0\" "
         "damping=\"1\" armature=\"0.02\"/>\n"
      << "        <joint name=\"operator_" << s << "_shoulder_abd\" type=\"hinge\" axis=\""
      << FormatNumbers({sign, 0, 0})
      << "\" limited=\"true\" range=\"-0.3 1.5\" damping=\"1\" armature=\"0.02\"/>\n"
      << "        <geom type=\"capsule\" fromto=\"0 0 0 0 0 " << FormatNumbers({-upper})
      << "\" size=\"0.045\" mass=\"2.0\" rgba=\"0.25 0.35 0.6 1\" " << geom_bits << "/>\n"
      << "        <body name=\"operator_" << s << "_forearm\" pos=\"0 0 " << FormatNumbers({-upper})
      << "\">\n"
      << "          <joint name=\"operator_" << s
      << "_elbow\" type=\"hinge\" axis=\"0 -1 0\" limited=\"true\" range=\"0 2.6\" "
         "damping=\"0.5\" armature=\"0.01\"/>\n"
      << "          <geom type=\"capsule\" fromto=\"0 0 0 0 0 " << FormatNumbers({-fore})
      << "\" size=\"0.04\" mass=\"1.3\" rgba=\"0.85 0.7 0.6 1\" " << geom_bits << "/>\n";
  if (sign < 0) {
    // The smartwatch: on the back of the right wrist, 3 cm above the wrist joint.
    out << "          <site name=\"" << kOperatorWristSite << "\" pos=\""
        << FormatNumbers({0, 0, -fore + 0.03}) << "\" size=\"0.02 0.015 0.005\" type=\"box\" "
        << "rgba=\"0.1 0.1 0.1 1\"/>\n";
  }
  out << "          <body name=\"operator_" << s << "_hand\" pos=\"0 0 " << FormatNumbers({-fore})
      << "\">\n"
      << "            <joint name=\"operator_" << s
      << "_wrist\" type=\"hinge\" axis=\"0 -1 0\" limited=\"true\" range=\"-1.2 1.2\" "
         "damping=\"0.2\" armature=\"0.005\"/>\n"
      << "            <geom type=\"box\" pos=\"0 0 " << FormatNumbers({-hand / 2}) << "\" size=\""
      << FormatNumbers({0.02, 0.045, hand / 2}) << "\" mass=\"0.5\" rgba=\"0.85 0.7 0.6 1\" "
      << geom_bits << "/>\n"
      << "            <site name=\"operator_" << s << "_hand_site\" pos=\"0.04 0 "
      << FormatNumbers({-hand * 0.6}) << "\" size=\"0.01\" rgba=\"1 0.8 0 0.6\" group=\"4\"/>\n"
      << "          </body>\n"
      << "        </body>\n"
      << "      </body>\n";
  const double flex_kp = 150, flex_kv = 12;
  joints->push_back({"operator_" + s + "_shoulder_flex", true, -0.8, 3.0, 0.15, flex_kp, flex_kv});
  joints->push_back({"operator_" + s + "_shoulder_abd", true, -0.3, 1.5, 0.08, flex_kp, flex_kv});
  joints->push_back({"operator_" + s + "_elbow", true, 0.0, 2.6, 0.35, 60, 4});
  joints->push_back({"operator_" + s + "_wrist", true, -1.2, 1.2, 0.0, 10, 0.4});
  return out.str();
}

}  // namespace

OperatorBody MakeOperatorBody(const OperatorConfig& config, int contype, int conaffinity) {
  OperatorBody body;
  const double h = config.height;
  const std::string geom_bits = "contype=\"" + std::to_string(contype) + "\" conaffinity=\"" +
                                std::to_string(conaffinity) + "\"";
  // The base joints are world slides: the body's own position is the standing place.
  body.joints.push_back({"operator_x", false, 0, 0, 0.0, 20000, 4000});
  body.joints.push_back({"operator_y", false, 0, 0, 0.0, 20000, 4000});
  // The facing direction is the yaw joint's home value, so the slides stay world-aligned.
  body.joints.push_back({"operator_yaw", false, 0, 0, config.yaw, 3000, 600});
  std::ostringstream out;
  out << "    <body name=\"operator\" pos=\""
      << FormatNumbers({config.position.x(), config.position.y(), config.position.z()}) << "\">\n"
      << "      <joint name=\"operator_x\" type=\"slide\" axis=\"1 0 0\" limited=\"false\" "
         "damping=\"50\"/>\n"
      << "      <joint name=\"operator_y\" type=\"slide\" axis=\"0 1 0\" limited=\"false\" "
         "damping=\"50\"/>\n"
      << "      <joint name=\"operator_yaw\" type=\"hinge\" axis=\"0 0 1\" limited=\"false\" "
         "damping=\"20\"/>\n";
  // Shanks on the base; thighs on the pelvis, which the squat lowers; trunk, head and arms on
  // the torso, which bends at the hip (the twin does not simulate walking gaits).
  const double hip = kHipHeight * h;
  for (const double y : {-0.1, 0.1}) {
    out << "      <geom type=\"capsule\" fromto=\""
        << FormatNumbers({0, y, 0.07, 0, y, kKneeHeight * h})
        << "\" size=\"0.065\" mass=\"4\" rgba=\"0.2 0.2 0.25 1\" " << geom_bits << "/>\n";
  }
  out << "      <body name=\"operator_pelvis\">\n"
      << "        <joint name=\"operator_crouch\" type=\"slide\" axis=\"0 0 1\" limited=\"true\" "
      << "range=\"" << FormatNumbers({-kMaxCrouch, 0}) << "\" damping=\"200\"/>\n";
  for (const double y : {-0.1, 0.1}) {
    out << "        <geom type=\"capsule\" fromto=\""
        << FormatNumbers({0, y, kKneeHeight * h + 0.02, 0, y, hip})
        << "\" size=\"0.075\" mass=\"6\" rgba=\"0.2 0.2 0.25 1\" " << geom_bits << "/>\n";
  }
  out << "        <body name=\"operator_torso\" pos=\"" << FormatNumbers({0, 0, hip}) << "\">\n"
      << "          <joint name=\"operator_bend\" type=\"hinge\" axis=\"0 1 0\" limited=\"true\" "
      << "range=\"" << FormatNumbers({0, kMaxBend}) << "\" damping=\"60\" armature=\"0.1\"/>\n"
      << "          <geom type=\"capsule\" fromto=\""
      << FormatNumbers({0, 0, 0.08, 0, 0, (kShoulderHeight - 0.04) * h - hip})
      << "\" size=\"0.15\" mass=\"30\" rgba=\"0.25 0.35 0.6 1\" " << geom_bits << "/>\n"
      << "          <geom type=\"sphere\" pos=\"" << FormatNumbers({0, 0, 0.93 * h - hip})
      << "\" size=\"0.1\" mass=\"5\" rgba=\"0.85 0.7 0.6 1\" " << geom_bits << "/>\n";
  out << Arm("right", -1.0, h, (kShoulderHeight - kHipHeight) * h, geom_bits, &body.joints);
  out << Arm("left", 1.0, h, (kShoulderHeight - kHipHeight) * h, geom_bits, &body.joints);
  out << "        </body>\n"
      << "      </body>\n"
      << "    </body>\n";
  // Posture servos after the arms' (OperatorModel's joint order). The squat carries the whole
  // upper body (~58 kg): stiff, well damped.
  body.joints.push_back({"operator_crouch", true, -kMaxCrouch, 0.0, 0.0, 20000, 2500});
  body.joints.push_back({"operator_bend", true, 0.0, kMaxBend, 0.0, 3000, 350});
  body.body_xml = out.str();
  body.sensor_xml = std::string("    <accelerometer name=\"") + kOperatorAccelerometer +
                    "\" site=\"" + kOperatorWristSite + "\"/>\n    <gyro name=\"" + kOperatorGyro +
                    "\" site=\"" + kOperatorWristSite + "\"/>\n";
  body.hand_sites = {{"operator_right_hand_site", "operator_right_hand"},
                     {"operator_left_hand_site", "operator_left_hand"}};
  return body;
}

}  // namespace conchrc::twin
