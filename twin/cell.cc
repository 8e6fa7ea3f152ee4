#include "twin/cell.h"

#include <algorithm>
#include <cstdint>
#include <cstdlib>
#include <filesystem>
#include <sstream>
#include <stdexcept>

#include "perception/output_file.h"
#include "twin/cell_assembly.h"
#include "twin/cell_controllers.h"
#include "twin/urdf_to_mjcf.h"

namespace conchrc::twin {
namespace {

// Compiles `mjcf` with the cell's PNG assets replaced by an 8x8 grey stand-in each: the same
// MJCF, so every array but the texture images compiles as the full files would (CellTest).
MjModelPtr Compile(const AssembledCell& cell, const std::string& mjcf, const std::string& what) {
  Vfs vfs;
  const std::vector<unsigned char> placeholder = PlaceholderTexturePng();
  for (const auto& entry : cell.assets) {
    vfs.AddFile(entry.first, std::as_bytes(std::span<const unsigned char>(placeholder.data(),
                                                                          placeholder.size())));
  }
  vfs.AddFile("cell.xml", mjcf);
  return LoadModel(vfs, "cell.xml", what);
}

std::string HashOf(const AssembledCell& cell) {
  std::uint64_t hash = 1469598103934665603ULL;
  const auto mix = [&](const unsigned char* data, std::size_t size) {
    for (std::size_t i = 0; i < size; ++i) {
      hash ^= data[i];
      hash *= 1099511628211ULL;
    }
  };
  mix(reinterpret_cast<const unsigned char*>(cell.mjcf.data()), cell.mjcf.size());
  for (const auto& [name, bytes] : cell.assets) {
    mix(reinterpret_cast<const unsigned char*>(name.data()), name.size());
    mix(bytes.data(), bytes.size());
  }
  char text[17];
  std::snprintf(text, sizeof(text), "%016llx", static_cast<unsigned long long>(hash));
  return text;
}

}  // namespace

Cell Cell::Build(const CellConfig& config) {
  if (config.robots.empty()) {
    throw CellConfigError(config.source + ": robots: expected at least one robot");
  }
  if (config.objects.surface == ObjectSurface::kVisual &&
      std::find(config.objects.labels.begin(), config.objects.labels.end(),
                perception::InspectionLabel::kNa) != config.objects.labels.end()) {
    throw CellConfigError(config.source +
                          ": objects.labels: NA has no visual meaning with objects.surface visual "
                          "(expected FAULTY or NON_FAULTY)");
  }
  CellAssembly assembly = AssembleCell(config);
  // First pass: compile without the keyframe to learn qpos addresses.
  MjModelPtr draft = Compile(assembly.cell, assembly.cell.mjcf + "</mujoco>\n", config.source);
  std::vector<double> qpos(draft->qpos0, draft->qpos0 + draft->nq);
  std::vector<double> ctrl(static_cast<std::size_t>(draft->nu), 0.0);
  for (const auto& [joint, value] : assembly.home_qpos) {
    const int id = mj_name2id(draft.get(), mjOBJ_JOINT, joint.c_str());
    qpos[static_cast<std::size_t>(draft->jnt_qposadr[id])] = value;
    const int actuator = mj_name2id(draft.get(), mjOBJ_ACTUATOR, joint.c_str());
    if (actuator >= 0) ctrl[static_cast<std::size_t>(actuator)] = value;
  }
  std::ostringstream key;
  key << "  <keyframe>\n    <key name=\"home\" qpos=\"";
  for (std::size_t i = 0; i < qpos.size(); ++i) key << (i ? " " : "") << FormatNumbers({qpos[i]});
  key << "\" ctrl=\"";
  for (std::size_t i = 0; i < ctrl.size(); ++i) key << (i ? " " : "") << FormatNumbers({ctrl[i]});
  key << "\"/>\n  </keyframe>\n</mujoco>\n";
  assembly.cell.mjcf += key.str();

  Cell cell;
  cell.config_ = config;
  cell.model_ = Compile(assembly.cell, assembly.cell.mjcf, config.source);
  // the force-limited servos' exact saturation (the MJCF keeps MuJoCo's own actuators)
  MoveServoDampingIntoJoints(cell.model_.get());
  // The PNG faces are hashed and dropped (1.1 MB an object): a renderer makes an object's image
  // again from its recipe when a frame shows it, an export encodes them again.
  cell.hash_ = HashOf(assembly.cell);
  cell.mjcf_ = std::move(assembly.cell.mjcf);
  assembly.cell.assets.clear();
  const mjModel* m = cell.model_.get();
  std::map<int, ObjectTexture> textures;
  for (const auto& [name, texture] : assembly.object_textures) {
    textures[mj_name2id(m, mjOBJ_TEXTURE, name.c_str())] = texture;
  }
  cell.textures_ = CellTextures(std::move(textures));
  cell.home_key_ = mj_name2id(m, mjOBJ_KEY, "home");
  // A camera on a body no robot has was dropped without a word (issue 20): each must exist.
  for (std::size_t i = 0; i < config.cameras.size(); ++i) {
    const CameraConfig& camera = config.cameras[i];
    if (mj_name2id(m, mjOBJ_CAMERA, camera.name.c_str()) < 0) {
      throw CellConfigError(config.source + ": cameras[" + std::to_string(i) + "].body: no body '" +
                            camera.body + "' in the cell for camera '" + camera.name +
                            "' (expected world or a robot link)");
    }
  }
  cell.controller_names_ = ResolveControllerNames(config, *m);
  for (const auto& [robot_name, joints] : assembly.robot_joints) {
    CellRobot robot;
    robot.name = robot_name;
    for (const std::string& joint : joints) {
      const int id = mj_name2id(m, mjOBJ_JOINT, joint.c_str());
      robot.joints.push_back(id);
      robot.actuators.push_back(mj_name2id(m, mjOBJ_ACTUATOR, joint.c_str()));
      robot.dofs.push_back(m->jnt_dofadr[id]);
    }
    cell.robots_.push_back(std::move(robot));
  }
  for (const std::string& joint : assembly.gravity_joints) {
    cell.gravity_dofs_.push_back(m->jnt_dofadr[mj_name2id(m, mjOBJ_JOINT, joint.c_str())]);
  }
  for (std::size_t r = 0; r < cell.robots_.size(); ++r) {
    const std::string& name = cell.robots_[r].name;
    cell.robots_[r].gravity_compensation =
        name == "operator" ||
        std::any_of(config.robots.begin(), config.robots.end(), [&](const RobotConfig& robot) {
          return robot.name == name && robot.gravity_compensation;
        });
  }
  for (std::size_t i = 0; i < assembly.labels.size(); ++i) {
    CellObject object;
    object.name = "object_" + std::to_string(i);
    object.label = assembly.labels[i];
    object.body = mj_name2id(m, mjOBJ_BODY, object.name.c_str());
    object.joint = mj_name2id(m, mjOBJ_JOINT, (object.name + "_free").c_str());
    object.home_position = assembly.object_positions[i];
    cell.objects_.push_back(object);
    for (const auto& [site, body] : assembly.holder_sites) {
      const std::string weld = "hold_" + site + "_" + object.name;
      cell.welds_.push_back(
          {site, static_cast<int>(i), mj_name2id(m, mjOBJ_EQUALITY, weld.c_str())});
    }
  }
  return cell;
}

const CellRobot& Cell::robot(const std::string& name) const {
  for (const CellRobot& robot : robots_) {
    if (robot.name == name) return robot;
  }
  throw std::out_of_range("the cell has no robot named '" + name + "'");
}

int Cell::WeldId(const std::string& holder_site, int object) const {
  for (const CellWeld& weld : welds_) {
    if (weld.object == object && weld.holder_site == holder_site) return weld.equality;
  }
  return -1;
}

int Cell::BodyId(const std::string& name) const {
  return mj_name2id(model_.get(), mjOBJ_BODY, name.c_str());
}
int Cell::JointId(const std::string& name) const {
  return mj_name2id(model_.get(), mjOBJ_JOINT, name.c_str());
}
int Cell::ActuatorId(const std::string& name) const {
  return mj_name2id(model_.get(), mjOBJ_ACTUATOR, name.c_str());
}
int Cell::SiteId(const std::string& name) const {
  return mj_name2id(model_.get(), mjOBJ_SITE, name.c_str());
}
int Cell::CameraId(const std::string& name) const {
  return mj_name2id(model_.get(), mjOBJ_CAMERA, name.c_str());
}
int Cell::SensorId(const std::string& name) const {
  return mj_name2id(model_.get(), mjOBJ_SENSOR, name.c_str());
}

std::vector<std::string> Cell::CameraNames() const {
  std::vector<std::string> names;
  for (int i = 0; i < model_->ncam; ++i)
    names.emplace_back(mj_id2name(model_.get(), mjOBJ_CAMERA, i));
  return names;
}

MjDataPtr Cell::MakeHomeData() const { return MakeData(*model_, home_key_); }

void Cell::Export(const std::string& directory) const {
  namespace fs = std::filesystem;
  const fs::path target(directory);
  if (fs::exists(target) && !fs::is_directory(target)) {
    throw std::invalid_argument(directory + ": exists and is not a directory");
  }
  // The files are written into a staging folder beside the target, every write and close
  // checked (perception/output_file.h); on any failure the staging folder is removed and the
  // error names the folder (exit code 2), so nothing half-written is left.
  const AssembledCell assembled = Assemble();
  std::vector<std::string> names = {"cell.xml"};
  for (const auto& entry : assembled.assets) names.push_back(entry.first);
  // every file it replaces must be a regular file or absent (a folder or device is refused)
  for (const std::string& name : names) {
    perception::ResolveOutputPath(target / name, /*create_folders=*/true);
  }
  const fs::path parent = target.has_parent_path() ? target.parent_path() : fs::path(".");
  const fs::path staging = parent / (target.filename().string() + ".partial");
  std::error_code ignored;
  try {
    fs::remove_all(staging);
    fs::create_directories(staging);
    perception::WriteNewFile(staging / "cell.xml", assembled.mjcf);
    for (const auto& [name, bytes] : assembled.assets) {
      perception::WriteNewFile(
          staging / name,
          std::string_view(reinterpret_cast<const char*>(bytes.data()), bytes.size()));
    }
    // Replace the files we own in the target; leave anything else the user keeps there alone.
    for (const std::string& name : names) fs::rename(staging / name, target / name);
    fs::remove_all(staging);
  } catch (const fs::filesystem_error& error) {
    fs::remove_all(staging, ignored);
    throw perception::OutputFileError("cannot export into " + directory + ": " +
                                      error.code().message() + " (" + error.path1().string() + ")");
  } catch (const perception::OutputFileError&) {
    fs::remove_all(staging, ignored);
    throw;
  }
}

AssembledCell Cell::Assemble(const std::set<int>& without) const {
  std::set<int> textures;
  for (const int object : without) {
    if (object < 0 || object >= static_cast<int>(objects_.size())) {
      throw std::logic_error("Cell::Assemble: no object " + std::to_string(object));
    }
    const std::string texture = objects_[static_cast<std::size_t>(object)].name + "_tex";
    textures.insert(mj_name2id(model_.get(), mjOBJ_TEXTURE, texture.c_str()));
  }
  AssembledCell cell;
  cell.mjcf = mjcf_;
  cell.assets = textures_.EncodeFaces(textures);
  return cell;
}

std::string DefaultModelsDir() {
  if (const char* env = std::getenv("CONCHRC_MODELS_DIR"); env != nullptr && *env != '\0') {
    return env;
  }
  return CONCHRC_DEFAULT_MODELS_DIR;
}

std::string DefaultCellPath() { return DefaultModelsDir() + "/cell/inspection_cell.yaml"; }

}  // namespace conchrc::twin
