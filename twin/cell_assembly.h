// Assembling the inspection cell's MJCF from its description: the robots converted from their
// URDFs with a position servo per joint, the operator's body, the furniture and boxes, the
// cameras, and the tagged objects (labels and places drawn from objects.seed) with their cube-map
// textures and the inactive welds a grasp attaches. Cell::Build (twin/cell.h) compiles the result.
#ifndef CONCHRC_TWIN_CELL_ASSEMBLY_H_
#define CONCHRC_TWIN_CELL_ASSEMBLY_H_

#include <mujoco/mujoco.h>

#include <Eigen/Core>
#include <map>
#include <string>
#include <utility>
#include <vector>

#include "twin/cell.h"
#include "twin/cell_config.h"
#include "twin/cell_textures.h"

namespace conchrc::twin {

// The cell as assembled, with the names Cell::Build resolves to ids once it has compiled it.
struct CellAssembly {
  // The MJCF up to and including </sensor>, without the keyframe and the closing </mujoco>:
  // the home keyframe needs qpos addresses, known only after a first compile.
  AssembledCell cell;
  std::vector<std::pair<std::string, double>> home_qpos;  // joint -> home value (hinge/slide)
  // Each robot's joints in URDF order ("operator" last); every joint has a servo of its name.
  std::vector<std::pair<std::string, std::vector<std::string>>> robot_joints;
  std::vector<std::string> gravity_joints;          // joints whose gravity load is cancelled
  std::vector<perception::InspectionLabel> labels;  // one per object
  std::vector<Eigen::Vector3d> object_positions;    // world [m], cylinder centre
  std::vector<std::pair<std::string, std::string>> holder_sites;  // site, its body
  // Each object's cube texture (by name): what it is made from and its six face files in
  // `cell.assets`.
  std::map<std::string, ObjectTexture> object_textures;
};

// Throws CellConfigError / UrdfError (std::invalid_argument) naming the file and key.
CellAssembly AssembleCell(const CellConfig& config);

// MuJoCo's contact and constraint-row capacities (nconmax, njmax) for a cell of `objects`
// objects: they grow with the objects rather than being fixed (see cell_assembly.cc for why).
int ContactCapacity(int objects);
int ConstraintRowCapacity(int objects);

// The assembled MJCF carries each servo's velocity gain kv in its joint's damping (implicit in
// MuJoCo's Euler) and in biasprm[3], its actuator affine with biasprm 0, -kp, 0. This gives each
// force-limited servo of the compiled `model` a user bias (biasprm 0, -kp, 0, kv, force lower,
// force upper) and no MuJoCo force limit: the callback it installs (process-wide, once) clamps
// kp (ctrl - q) - kv qdot to the range and adds back the kv qdot the joint's damping takes, so
// the joint gets the explicit servo's force and saturation (cell_assembly.cc says why).
// -biasprm[2] + dof_damping stays the joint's whole viscous gain. Called by Cell::Build.
void MoveServoDampingIntoJoints(mjModel* model);

// PNG bytes of the 8x8 grey image that stands in for every object texture face in Cell::model().
std::vector<unsigned char> PlaceholderTexturePng();

}  // namespace conchrc::twin

#endif  // CONCHRC_TWIN_CELL_ASSEMBLY_H_
