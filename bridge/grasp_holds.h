// The robots' grippers holding what they squeeze, in serve-ros's twin. The real fingers hold an
// object by friction; MuJoCo's soft contacts let the 80 g cylinder creep out of position-servoed
// fingers, which is why the twin's own execution manager welds a grasped object to its gripper
// (control/attachment.h). serve-ros has no execution manager (the bridge's runs on the other side
// of ROS), so it does what the vendors' simulators do (Gazebo's grasp plugin): when every finger
// of a gripper touches an object while the fingers squeeze (each finger's servo target closer to
// closed than the finger), the cell's weld from the gripper's site to the object is switched on;
// when a finger's target opens past the finger, or no finger touches any more, it is off again.
#ifndef CONCHRC_BRIDGE_GRASP_HOLDS_H_
#define CONCHRC_BRIDGE_GRASP_HOLDS_H_

#include <mujoco/mujoco.h>

#include <array>
#include <string>
#include <vector>

#include "control/execution_manager.h"
#include "twin/cell.h"

namespace conchrc::bridge {

class GraspHolds {
 public:
  // The cell's three grippers (Baxter's two, the youBot's, as the cell's controllers name them),
  // their fingers and welds resolved in `model` (the loop's copy of the cell's). Throws
  // std::invalid_argument naming a gripper part the model does not have.
  GraspHolds(const twin::Cell& cell, const mjModel& model);

  // After a physics step (contacts of the step's forward pass): switches welds in `model`.
  void Update(mjModel* model, const mjData& data);

  // The object (cell index) gripper `gripper` (0 Baxter left, 1 right, 2 youBot) holds, or -1.
  int held(int gripper) const { return grippers_[static_cast<std::size_t>(gripper)].held; }
  long long holds() const { return holds_; }
  long long releases() const { return releases_; }

 private:
  struct Gripper {
    std::string name;
    std::array<int, 2> finger_bodies{};
    std::array<int, 2> actuators{};
    std::array<int, 2> qpos{};
    std::vector<int> welds;  // per object
    int held = -1;
  };
  std::vector<Gripper> grippers_;
  std::vector<int> object_bodies_;
  long long holds_ = 0, releases_ = 0;
};

}  // namespace conchrc::bridge

#endif  // CONCHRC_BRIDGE_GRASP_HOLDS_H_
