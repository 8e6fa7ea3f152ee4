// The compiled inspection cell: the MuJoCo model assembled from the cell description and the
// robots' URDFs, with the names the rest of the twin needs resolved to ids once.
//
// Model and data apart (MuJoCo's mjModel/mjData): a Cell is immutable after Build and holds no
// per-run state; every run makes its own mjData (MakeData). Non-copyable.
#ifndef CONCHRC_TWIN_CELL_H_
#define CONCHRC_TWIN_CELL_H_

#include <mujoco/mujoco.h>

#include <Eigen/Core>
#include <map>
#include <memory>
#include <set>
#include <string>
#include <vector>

#include "control/execution_config.h"
#include "twin/cell_config.h"
#include "twin/cell_places.h"
#include "twin/cell_textures.h"
#include "twin/mujoco_handles.h"
#include "twin/render_model.h"

namespace conchrc::twin {

// One robot of the cell, as compiled.
struct CellRobot {
  std::string name;
  std::vector<int> joints;     // MuJoCo joint ids, URDF order
  std::vector<int> actuators;  // position servo of each joint, same order
  std::vector<int> dofs;       // dof addresses of those joints
  bool gravity_compensation = false;
};

// One tagged object.
struct CellObject {
  std::string name;  // "object_<i>"
  perception::InspectionLabel label = perception::InspectionLabel::kNa;
  int body = -1;
  int joint = -1;                                           // its free joint
  Eigen::Vector3d home_position = Eigen::Vector3d::Zero();  // world [m], centre of the cylinder
};

// A weld from a holder (gripper or hand site) to an object, inactive until a grasp attaches it.
struct CellWeld {
  std::string holder_site;
  int object = -1;  // index into objects
  int equality = -1;
};

// The assembled MJCF and its assets, before compiling: what `conchrc model --export` writes.
struct AssembledCell {
  std::string mjcf;
  std::map<std::string, std::vector<unsigned char>> assets;  // file name -> bytes (PNG textures)
};

class Cell {
 public:
  // Assembles and compiles the cell. Throws CellConfigError / UrdfError / ModelError (all
  // std::invalid_argument) naming the file and key on bad input.
  static Cell Build(const CellConfig& config);

  Cell(Cell&&) = default;
  Cell& operator=(Cell&&) = default;
  Cell(const Cell&) = delete;
  Cell& operator=(const Cell&) = delete;

  // The compiled cell. Its object textures are 8x8 grey stand-ins (19.7 MB less than the full
  // images; every other array is what the full files compile to): physics, kinematics, the
  // controllers and the predictor read it as it is; to draw it, render render_model(), which
  // brings the full images (twin/render_model.h).
  const mjModel& model() const { return *model_; }
  // model() with the full images of its object textures, made from each object's recipe when a
  // renderer uploads them (twin/texture_residency.h; the cell keeps no image).
  RenderModel render_model() const { return RenderModel(*model_, textures_); }
  const TextureSource& textures() const { return textures_; }
  const CellConfig& config() const { return config_; }
  // The assembled MJCF and its PNG faces, made again on each call (encoding every object's six
  // faces: about 0.1 s an object); Build keeps the MJCF alone. The objects (indices) in
  // `without` get no face files: for a caller that brings its own.
  AssembledCell Assemble(const std::set<int>& without = {}) const;
  const std::string& mjcf() const { return mjcf_; }

  const std::vector<CellRobot>& robots() const { return robots_; }
  // What each robot agent's controllers drive, from the cell file's robots[i].controllers,
  // checked against the model at Build (twin/cell_controllers.h).
  const control::ControllerNames& controller_names() const { return controller_names_; }
  // Where the robots and the operator meet and objects are put, from the cell file's `places:`
  // (twin/cell_places.h). Throws CellConfigError naming the file if it has none.
  CellPlaces places() const { return ResolvePlaces(config_); }
  const CellRobot& robot(const std::string& name) const;  // throws std::out_of_range
  const std::vector<CellObject>& objects() const { return objects_; }
  const std::vector<CellWeld>& welds() const { return welds_; }
  // Equality id of the weld holding object `object` at `holder_site`, or -1.
  int WeldId(const std::string& holder_site, int object) const;
  int home_key() const { return home_key_; }
  // Dofs whose gravity load the physics loop cancels (robots that have it, and the operator).
  const std::vector<int>& gravity_compensated_dofs() const { return gravity_dofs_; }

  // Ids by name; -1 if absent.
  int BodyId(const std::string& name) const;
  int JointId(const std::string& name) const;
  int ActuatorId(const std::string& name) const;
  int SiteId(const std::string& name) const;
  int CameraId(const std::string& name) const;
  int SensorId(const std::string& name) const;
  std::vector<std::string> CameraNames() const;

  // A fresh mjData at the `home` keyframe, forward-computed.
  MjDataPtr MakeHomeData() const;

  // Writes the assembled MJCF (cell.xml) and its assets into `directory` (created), loadable by
  // MuJoCo's own tools. All or nothing: files go to a temporary folder renamed at the end.
  void Export(const std::string& directory) const;

  // FNV-1a hash of the MJCF and assets (computed at Build): identifies the model in a run's
  // manifest.
  const std::string& ModelHash() const { return hash_; }

 private:
  Cell() = default;

  CellConfig config_;
  std::string mjcf_;
  std::string hash_;
  MjModelPtr model_;
  CellTextures textures_;
  std::vector<CellRobot> robots_;
  control::ControllerNames controller_names_;
  std::vector<CellObject> objects_;
  std::vector<CellWeld> welds_;
  std::vector<int> gravity_dofs_;
  int home_key_ = -1;
};

// The default cell file shipped with the project (models/cell/inspection_cell.yaml), found
// through the models directory the build was configured with, or CONCHRC_MODELS_DIR at run time.
std::string DefaultModelsDir();
std::string DefaultCellPath();

}  // namespace conchrc::twin

#endif  // CONCHRC_TWIN_CELL_H_
