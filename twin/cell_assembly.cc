#include "twin/cell_assembly.h"

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <filesystem>
#include <opencv2/core.hpp>
#include <random>
#include <regex>
#include <sstream>
#include <stdexcept>

#include "twin/operator_body.h"
#include "twin/tag_texture.h"
#include "twin/urdf_to_mjcf.h"
#include "twin/warehouse_layout.h"

namespace conchrc::twin {
namespace {

// Contact bitmasks. A contact happens when (contype1 & conaffinity2) || (contype2 & conaffinity1):
// robots (2/0) touch objects (1/3) but not each other, themselves, the floor or
// the table (1/1). The holonomic bases are driven through their joints, so wheels and feet need
// no floor contact, and self-collision is not what the twin studies.
constexpr int kEnvContype = 1, kEnvConaffinity = 1;
constexpr int kObjectContype = 1, kObjectConaffinity = 3;
constexpr int kActorContype = 2, kActorConaffinity = 0;

std::string V3(const Eigen::Vector3d& v) { return FormatNumbers({v.x(), v.y(), v.z()}); }

std::string ResolvePath(const std::string& base_dir, const std::string& path) {
  const std::filesystem::path file(path);
  if (file.is_absolute() || base_dir.empty()) return file.string();
  return (std::filesystem::path(base_dir) / file).lexically_normal().string();
}

// xyaxes of a MuJoCo camera at `position` looking at `target`, with `up` as the up hint
// (MuJoCo cameras look along their -z with +y up).
std::string CameraAxes(const Eigen::Vector3d& position, const Eigen::Vector3d& target) {
  const Eigen::Vector3d forward = (target - position).normalized();
  Eigen::Vector3d up_hint = Eigen::Vector3d::UnitZ();
  if (std::abs(forward.dot(up_hint)) > 0.999) up_hint = Eigen::Vector3d::UnitX();
  const Eigen::Vector3d right = forward.cross(up_hint).normalized();
  const Eigen::Vector3d up = right.cross(forward);
  return FormatNumbers({right.x(), right.y(), right.z(), up.x(), up.y(), up.z()});
}

std::string OpenBox(const BoxConfig& box) {
  // An open-top box of 1 cm walls; `position` is the centre of its bottom face.
  constexpr double kWall = 0.01;
  const double hx = box.size.x() / 2, hy = box.size.y() / 2, hz = box.size.z() / 2;
  const std::string rgba = FormatNumbers({box.rgba[0], box.rgba[1], box.rgba[2], box.rgba[3]});
  std::ostringstream out;
  const std::string geom = "contype=\"" + std::to_string(kEnvContype) + "\" conaffinity=\"" +
                           std::to_string(kEnvConaffinity) + "\" rgba=\"" + rgba + "\"";
  // The bottom slab reaches kBottomDepth below the bottom face (under the floor, where a box
  // stands on it), so an object dropped from above the rim, at up to 4 m/s, cannot pass through
  // it in one step (8 mm at 2 ms, 20 mm at the shipped cell's 5 ms, against 60 mm): through a
  // 1 cm slab it did at 2 ms (campaign seed 1197), and the solver then pushed it out through a
  // wall.
  constexpr double kBottomDepth = 0.05;
  const double bottom_half = (kWall + kBottomDepth) / 2;
  out << "    <body name=\"" << box.name << "\" pos=\"" << V3(box.position) << "\">\n"
      << "      <geom name=\"" << box.name << "_bottom\" type=\"box\" pos=\"0 0 "
      << FormatNumbers({kWall - bottom_half}) << "\" size=\""
      << FormatNumbers({hx, hy, bottom_half}) << "\" " << geom << "/>\n";
  const struct {
    double x, y, sx, sy;
  } walls[] = {{hx - kWall / 2, 0, kWall / 2, hy},
               {-hx + kWall / 2, 0, kWall / 2, hy},
               {0, hy - kWall / 2, hx, kWall / 2},
               {0, -hy + kWall / 2, hx, kWall / 2}};
  for (const auto& wall : walls) {
    out << "      <geom type=\"box\" pos=\"" << FormatNumbers({wall.x, wall.y, hz}) << "\" size=\""
        << FormatNumbers({wall.sx, wall.sy, hz}) << "\" " << geom << "/>\n";
  }
  out << "      <site name=\"" << box.name << "_drop\" pos=\"0 0 "
      << FormatNumbers({box.size.z() + 0.12}) << "\" size=\"0.01\" rgba=\"0 0 0 0\"/>\n"
      << "    </body>\n";
  return out.str();
}

std::vector<perception::InspectionLabel> DrawLabels(const ObjectsConfig& objects,
                                                    std::mt19937_64& random) {
  using perception::InspectionLabel;
  if (!objects.labels.empty()) return objects.labels;
  static constexpr InspectionLabel kChoices[] = {InspectionLabel::kFaulty,
                                                 InspectionLabel::kNonFaulty, InspectionLabel::kNa};
  // a visual surface shows a defect or none (no NA)
  std::uniform_int_distribution<int> pick(0, objects.surface == ObjectSurface::kVisual ? 1 : 2);
  std::vector<InspectionLabel> labels;
  for (int i = 0; i < objects.count; ++i) labels.push_back(kChoices[pick(random)]);
  return labels;
}

double HomeValue(const ConvertedJoint& joint, const std::map<std::string, double>& home) {
  if (const auto it = home.find(joint.name); it != home.end()) return it->second;
  if (!joint.limited) return 0.0;
  return std::clamp(0.0, joint.lower, joint.upper);
}

struct ServoSpec {
  std::string joint;
  double kp = 0, kv = 0, lower = 0, upper = 0, effort = 0;
  bool limited = false;
};

std::string ServoXml(const ServoSpec& servo) {
  std::ostringstream out;
  out << "    <general name=\"" << servo.joint << "\" joint=\"" << servo.joint
      << "\" gaintype=\"fixed\" biastype=\"affine\" gainprm=\"" << FormatNumbers({servo.kp})
      << "\" biasprm=\"" << FormatNumbers({0, -servo.kp, 0, servo.kv}) << "\"";
  if (servo.limited) {
    out << " ctrllimited=\"true\" ctrlrange=\"" << FormatNumbers({servo.lower, servo.upper})
        << "\"";
  } else {
    out << " ctrllimited=\"false\"";
  }
  if (servo.effort > 0) {
    out << " forcelimited=\"true\" forcerange=\"" << FormatNumbers({-servo.effort, servo.effort})
        << "\"";
  }
  out << "/>\n";
  return out.str();
}

// Adds `kv` to the damping of the joint named `joint` in `xml` (its <joint name="..."> tag).
void AddJointDamping(std::string* xml, const std::string& joint, double kv) {
  const std::string open = "<joint name=\"" + joint + "\"";
  const std::size_t start = xml->find(open);
  const std::size_t end = start == std::string::npos ? start : xml->find("/>", start);
  if (end == std::string::npos) {
    throw std::logic_error("cell assembly: no <joint> tag for the servo of '" + joint + "'");
  }
  const std::string attribute = " damping=\"";
  const std::size_t at = xml->find(attribute, start);
  if (at == std::string::npos || at > end) {
    xml->insert(end, attribute + FormatNumbers({kv}) + "\" ");
    return;
  }
  const std::size_t value = at + attribute.size();
  const std::size_t quote = xml->find('"', value);
  const double damping = std::stod(xml->substr(value, quote - value));
  xml->replace(value, quote - value, FormatNumbers({damping + kv}));
}

}  // namespace

// MuJoCo 2.2.2 sizes every mjData's constraint arrays by njmax (efc_AR alone is njmax^2 doubles)
// and zeroes them in mj_makeData; the twin makes about fifteen mjData (the twin's, the
// predictor's tiers, the arm controllers' inverse-kinematics scratch), so a fixed njmax of 1200
// cost 19.7 MB each, 0.3 GB in all, for a cell whose default run peaks at 147 rows and 14
// contacts. The bound grows with the objects instead: each object may touch about six things at
// once (floor or table or a box's bottom, two walls, a neighbour, two fingers), each contact at
// most 10 rows (condim 6, pyramidal cone); the robots' and the operator's limits and welds take
// the rest. Running out is never silent: MuJoCo raises mjWARN_CNSTRFULL / mjWARN_CONTACTFULL and
// the physics loop stops the run naming it (twin/physics_loop).
int ContactCapacity(int objects) { return 40 + 8 * objects; }
int ConstraintRowCapacity(int objects) { return 240 + 60 * objects; }

CellAssembly AssembleCell(const CellConfig& config) {
  CellAssembly assembly;
  std::vector<ServoSpec> servos;
  std::ostringstream world, contact, actuators, sensors, equality, assets;
  std::mt19937_64 random(config.objects.seed);

  // Robots from their URDFs.
  for (std::size_t r = 0; r < config.robots.size(); ++r) {
    const RobotConfig& robot = config.robots[r];
    UrdfConversionOptions options;
    options.base_position = robot.position;
    options.base_yaw = robot.yaw;
    options.armature = robot.armature;
    options.contype = kActorContype;
    options.conaffinity = kActorConaffinity;
    for (const auto& [site, link] : robot.sites) {
      options.body_extras[link] += "          <site name=\"" + site +
                                   "\" size=\"0.008\" rgba=\"1 0.8 0 0.6\" group=\"4\"/>\n";
      assembly.holder_sites.emplace_back(site, link);
    }
    // Standard cameras of the URDF frames: the optical frame looks along +z with +y up, a
    // MuJoCo camera along -z: rotate 180 degrees about y (robot-facts.md).
    for (const char* camera : {"head_camera", "left_hand_camera", "right_hand_camera"}) {
      options.body_extras[camera] +=
          std::string("          <camera name=\"") + camera + "\" quat=\"0 0 1 0\" fovy=\"80\"/>\n";
    }
    for (const CameraConfig& camera : config.cameras) {
      if (camera.body == "world") continue;
      options.body_extras[camera.body] += "          <camera name=\"" + camera.name + "\" pos=\"" +
                                          V3(camera.position) + "\" xyaxes=\"" +
                                          CameraAxes(camera.position, camera.look_at) +
                                          "\" fovy=\"" + FormatNumbers({camera.fovy}) + "\"/>\n";
    }
    const std::string urdf = ResolvePath(config.base_dir, robot.urdf);
    ConvertedRobot converted = ConvertUrdfFile(urdf, options);
    world << converted.body_xml;
    contact << converted.contact_xml;
    std::vector<std::string> joint_names;
    for (const ConvertedJoint& joint : converted.joints) {
      joint_names.push_back(joint.name);
      assembly.home_qpos.emplace_back(joint.name, HomeValue(joint, robot.home));
      ServoSpec servo{joint.name, 0, 0, joint.lower, joint.upper, joint.effort, joint.limited};
      bool matched = false;
      for (const ServoGain& gain : robot.servo_gains) {
        if (std::regex_search(joint.name, std::regex(gain.match))) {
          servo.kp = gain.kp;
          servo.kv = gain.kv;
          matched = true;
          break;
        }
      }
      if (!matched) {
        throw CellConfigError(config.source + ": robots[" + std::to_string(r) +
                              "].servo_gains: no entry matches joint '" + joint.name + "'");
      }
      // The base's servo must be able to move the whole robot: no effort limit on slides.
      if (joint.prismatic && joint.effort <= 0) servo.effort = 0;
      servos.push_back(servo);
      if (robot.gravity_compensation) assembly.gravity_joints.push_back(joint.name);
    }
    for (const auto& [joint, value] : robot.home) {
      if (std::none_of(converted.joints.begin(), converted.joints.end(),
                       [&](const ConvertedJoint& j) { return j.name == joint; })) {
        throw CellConfigError(config.source + ": robots[" + std::to_string(r) + "].home." + joint +
                              ": no such joint in " + urdf);
      }
      (void)value;
    }
    assembly.robot_joints.emplace_back(robot.name, joint_names);
  }

  // The operator.
  // The operator's body makes no contacts: a person's grip is not simulated (objects are held
  // by welds), and a hand box pressing into a held object would drag or tip it on release.
  const OperatorBody human = MakeOperatorBody(config.human, 0, 0);
  world << human.body_xml;
  for (const OperatorJoint& joint : human.joints) {
    assembly.home_qpos.emplace_back(joint.name, joint.home);
    servos.push_back(
        {joint.name, joint.kp, joint.kv, joint.lower, joint.upper, 0.0, joint.limited});
    assembly.gravity_joints.push_back(joint.name);
  }
  assembly.robot_joints.emplace_back("operator", [&] {
    std::vector<std::string> names;
    for (const OperatorJoint& joint : human.joints) names.push_back(joint.name);
    return names;
  }());
  for (const auto& [site, body] : human.hand_sites) assembly.holder_sites.emplace_back(site, body);
  sensors << human.sensor_xml;

  // Static furniture.
  const Eigen::Vector3d table = config.table_position;
  const Eigen::Vector3d table_size = config.table_size;
  world << "    <body name=\"table\" pos=\"" << V3(table) << "\">\n"
        << "      <geom name=\"table_top\" type=\"box\" pos=\"0 0 "
        << FormatNumbers({table_size.z() - 0.02}) << "\" size=\""
        << FormatNumbers({table_size.x() / 2, table_size.y() / 2, 0.02})
        << "\" material=\"table_mat\" contype=\"" << kEnvContype << "\" conaffinity=\""
        << kEnvConaffinity << "\"/>\n";
  for (const double sx : {-1.0, 1.0}) {
    for (const double sy : {-1.0, 1.0}) {
      world << "      <geom type=\"box\" pos=\""
            << FormatNumbers({sx * (table_size.x() / 2 - 0.04), sy * (table_size.y() / 2 - 0.04),
                              (table_size.z() - 0.04) / 2})
            << "\" size=\"" << FormatNumbers({0.025, 0.025, (table_size.z() - 0.04) / 2})
            << "\" rgba=\"0.3 0.3 0.3 1\" contype=\"0\" conaffinity=\"0\"/>\n";
    }
  }
  world << "      <site name=\"table_place\" pos=\"" << FormatNumbers({-0.1, -0.1, table_size.z()})
        << "\" size=\"0.01\" rgba=\"0 0 0 0\"/>\n"
        << "    </body>\n";
  for (const BoxConfig& box : config.boxes) world << OpenBox(box);
  // Tagged objects, placed from the seed in the warehouse area (twin/warehouse_layout.h).
  assembly.labels = DrawLabels(config.objects, random);
  const WarehouseLayout layout = LayOutWarehouse(config, random);
  world << "    <geom name=\"warehouse_area\" type=\"box\" pos=\""
        << FormatNumbers({layout.area_center.x(), layout.area_center.y(), 0.001}) << "\" size=\""
        << FormatNumbers({layout.area_size.x() / 2, layout.area_size.y() / 2, 0.001})
        << "\" rgba=\"0.95 0.8 0.1 1\" contype=\"0\" conaffinity=\"0\"/>\n";
  for (const CameraConfig& camera : config.cameras) {
    if (camera.body != "world") continue;
    world << "    <camera name=\"" << camera.name << "\" pos=\"" << V3(camera.position)
          << "\" xyaxes=\"" << CameraAxes(camera.position, camera.look_at) << "\" fovy=\""
          << FormatNumbers({camera.fovy}) << "\"/>\n";
  }

  const std::vector<Eigen::Vector2d>& places = layout.places;
  const ObjectsConfig& objects = config.objects;
  for (int i = 0; i < objects.count; ++i) {
    const std::string name = "object_" + std::to_string(i);
    const Eigen::Vector3d position(places[i].x(), places[i].y(), objects.height / 2);
    assembly.object_positions.push_back(position);
    ObjectTexture texture;
    texture.surface = objects.surface;
    texture.label = assembly.labels[i];
    texture.spec.payload = perception::Payload(assembly.labels[i]);
    texture.spec.radius_m = objects.radius;
    texture.spec.height_m = objects.height;
    texture.spec.wood_seed = objects.seed * 1000 + static_cast<std::uint64_t>(i);
    const std::array<cv::Mat, 6> faces = ObjectCubeFaces(texture);
    static const char* const kFaceAttributes[] = {"fileright", "fileleft",  "fileup",
                                                  "filedown",  "filefront", "fileback"};
    static const char* const kFaceNames[] = {"px", "nx", "py", "ny", "pz", "nz"};
    assets << "    <texture name=\"" << name << "_tex\" type=\"cube\"";
    for (int f = 0; f < 6; ++f) {
      const std::string file = name + "_" + kFaceNames[f] + ".png";
      assembly.cell.assets[file] = EncodePng(faces[static_cast<std::size_t>(f)]);
      texture.files[static_cast<std::size_t>(f)] = file;
      assets << ' ' << kFaceAttributes[f] << "=\"" << file << "\"";
    }
    assembly.object_textures[name + "_tex"] = texture;
    assets << "/>\n    <material name=\"" << name << "_mat\" texture=\"" << name
           << "_tex\" texuniform=\"false\"/>\n";
    world << "    <body name=\"" << name << "\" pos=\"" << V3(position) << "\">\n"
          << "      <freejoint name=\"" << name << "_free\"/>\n"
          << "      <geom name=\"" << name << "_geom\" type=\"cylinder\" size=\""
          << FormatNumbers({objects.radius, objects.height / 2}) << "\" mass=\""
          << FormatNumbers({objects.mass}) << "\" material=\"" << name
          << "_mat\" condim=\"6\" friction=\"1 0.02 0.001\" contype=\"" << kObjectContype
          << "\" conaffinity=\"" << kObjectConaffinity << "\"/>\n"
          << "    </body>\n";
    // MuJoCo 2.2.2 welds bodies, not sites: body1 is the site's body; the execution manager
    // writes the relative pose into eq_data when it attaches a grasped object.
    for (const auto& [site, body] : assembly.holder_sites) {
      equality << "    <weld name=\"hold_" << site << "_" << name << "\" body1=\"" << body
               << "\" body2=\"" << name << "\" active=\"false\"/>\n";
    }
  }

  // Each servo's velocity gain is its joint's damping (MoveServoDampingIntoJoints says why).
  std::string world_xml = world.str();
  for (const ServoSpec& servo : servos) AddJointDamping(&world_xml, servo.joint, servo.kv);

  std::ostringstream mjcf;
  mjcf << "<mujoco model=\"conchrc_inspection_cell\">\n"
       << "  <!-- Assembled by conchrc from " << config.source << "; do not edit by hand. -->\n"
       << "  <compiler angle=\"radian\" inertiafromgeom=\"auto\"/>\n"
       << "  <option timestep=\"" << FormatNumbers({config.timestep})
       << "\" integrator=\"Euler\" gravity=\"0 0 -9.81\"/>\n"
       << "  <size nconmax=\"" << ContactCapacity(config.objects.count) << "\" njmax=\""
       << ConstraintRowCapacity(config.objects.count) << "\"/>\n"
       << "  <visual>\n"
       << "    <global offwidth=\"" << config.offscreen_width << "\" offheight=\""
       << config.offscreen_height << "\"/>\n"
       << "    <quality shadowsize=\"2048\"/>\n"
       << "    <headlight ambient=\"0.35 0.35 0.35\" diffuse=\"0.5 0.5 0.5\"/>\n"
       << "  </visual>\n"
       << "  <asset>\n"
       << "    <texture name=\"floor_tex\" type=\"2d\" builtin=\"checker\" rgb1=\"0.72 0.72 0.7\" "
          "rgb2=\"0.62 0.62 0.6\" width=\"512\" height=\"512\"/>\n"
       << "    <material name=\"floor_mat\" texture=\"floor_tex\" texrepeat=\"8 8\"/>\n"
       << "    <material name=\"table_mat\" rgba=\"0.55 0.4 0.28 1\"/>\n"
       << assets.str() << "  </asset>\n"
       << "  <worldbody>\n"
       << "    <light name=\"sun\" directional=\"true\" pos=\"0 0 6\" dir=\"-0.2 0.3 -1\" "
          "diffuse=\"0.6 0.6 0.6\" castshadow=\"false\"/>\n"
       << "    <geom name=\"floor\" type=\"plane\" size=\"8 8 0.1\" material=\"floor_mat\" "
          "contype=\""
       << kEnvContype << "\" conaffinity=\"" << kEnvConaffinity << "\"/>\n"
       << world_xml << "  </worldbody>\n"
       << "  <contact>\n"
       << contact.str() << "  </contact>\n"
       << "  <equality>\n"
       << equality.str() << "  </equality>\n"
       << "  <actuator>\n";
  for (const ServoSpec& servo : servos) mjcf << ServoXml(servo);
  mjcf << "  </actuator>\n"
       << "  <sensor>\n"
       << sensors.str() << "  </sensor>\n";
  // The keyframe is appended by Cell::Build once joint addresses are known.
  assembly.cell.mjcf = mjcf.str();
  return assembly;
}

namespace {

// The servo's force within its range, the joint's damping (kv qdot) added back: the joint then
// receives kp (ctrl - q) - kv qdot clamped to the force range, as the explicit servo gave.
// MuJoCo adds the returned bias to gain * ctrl, ctrl already clamped to the control range.
mjtNum SaturatedServoBias(const mjModel* m, const mjData* d, int id) {
  const mjtNum* prm = m->actuator_biasprm + mjNBIAS * id;
  const double kp = m->actuator_gainprm[mjNGAIN * id];
  double ctrl = d->ctrl[id];
  if (m->actuator_ctrllimited[id] && !(m->opt.disableflags & mjDSBL_CLAMPCTRL)) {
    ctrl = std::clamp(ctrl, m->actuator_ctrlrange[2 * id], m->actuator_ctrlrange[2 * id + 1]);
  }
  const double velocity_force = prm[3] * d->actuator_velocity[id];
  const double servo =
      std::clamp(kp * ctrl + prm[1] * d->actuator_length[id] - velocity_force, prm[4], prm[5]);
  return servo + velocity_force - kp * ctrl;
}

}  // namespace

// Why the servos' velocity gain kv is their joints' damping: explicit Euler's stability edge
// for an actuator's velocity bias is h kv (M^-1)_ii = 2 per joint, and at 2 ms the youBot's
// arm_joint_3 was at 1.65 and operator_yaw at 1.77 (docs/benchmarks.md, session 13), so no
// larger timestep was stable, and above 1 a servo already overshoots: a velocity error changes
// sign every step (the period-2 ringing of Baxter's right arm that froze it in seeds 206 and
// 1103, docs/reliability.md). Joint damping is integrated implicitly by MuJoCo 2.2.2's Euler
// (M + h D) at no cost. Its implicit integrator would differentiate the actuators' velocity
// bias too, but also the Coriolis forces with dense matrices: 3 times an Euler step here.
// The MJCF carries kv in the joint and in biasprm[3] (unused by an affine bias); a forcerange
// there bounds the kp term alone, which would cap the youBot base at effort / kv = 0.067 m/s
// (session 14), so the twin's compiled model gets the user bias of SaturatedServoBias for every
// force-limited servo: the bound is on kp (ctrl - q) - kv qdot again, as before. MuJoCo's own
// tools, without the callback, run the export with the kp term bounded.
void MoveServoDampingIntoJoints(mjModel* model) {
  static const bool installed = [] {
    mjcb_act_bias = SaturatedServoBias;
    return true;
  }();
  (void)installed;
  for (int id = 0; id < model->nu; ++id) {
    mjtNum* prm = model->actuator_biasprm + mjNBIAS * id;
    const bool saturating_servo = model->actuator_trntype[id] == mjTRN_JOINT &&
                                  model->actuator_gaintype[id] == mjGAIN_FIXED &&
                                  model->actuator_biastype[id] == mjBIAS_AFFINE &&
                                  model->actuator_dyntype[id] == mjDYN_NONE && prm[2] == 0 &&
                                  prm[3] > 0 && model->actuator_forcelimited[id];
    if (!saturating_servo) continue;
    model->actuator_biastype[id] = mjBIAS_USER;
    prm[4] = model->actuator_forcerange[2 * id];
    prm[5] = model->actuator_forcerange[2 * id + 1];
    model->actuator_forcelimited[id] = 0;
  }
}

std::vector<unsigned char> PlaceholderTexturePng() {
  return EncodePng(cv::Mat(8, 8, CV_8UC3, cv::Scalar::all(128)));
}

}  // namespace conchrc::twin
