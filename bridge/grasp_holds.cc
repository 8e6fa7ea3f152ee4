#include "bridge/grasp_holds.h"

#include <stdexcept>

#include "control/attachment.h"
#include "control/finger_contact.h"

namespace conchrc::bridge {
namespace {

// [m] a finger's servo target this far past the finger counts as squeezing (or opening)
constexpr double kSqueeze = 1e-4;

}  // namespace

GraspHolds::GraspHolds(const twin::Cell& cell, const mjModel& model) {
  const control::ControllerNames& names = cell.controller_names();
  for (const twin::CellObject& object : cell.objects()) object_bodies_.push_back(object.body);
  const std::pair<const char*, const control::ArmNames*> arms[] = {
      {"baxter_left", &names.baxter_left},
      {"baxter_right", &names.baxter_right},
      {"youbot_arm", &names.youbot_arm}};
  for (const auto& [name, arm] : arms) {
    Gripper gripper;
    gripper.name = name;
    if (arm->finger_bodies.size() != 2 || arm->finger_actuators.size() != 2) {
      throw std::invalid_argument(std::string(name) + ": expected two fingers");
    }
    for (int i = 0; i < 2; ++i) {
      const auto k = static_cast<std::size_t>(i);
      gripper.finger_bodies[k] = mj_name2id(&model, mjOBJ_BODY, arm->finger_bodies[k].c_str());
      gripper.actuators[k] = mj_name2id(&model, mjOBJ_ACTUATOR, arm->finger_actuators[k].c_str());
      if (gripper.finger_bodies[k] < 0 || gripper.actuators[k] < 0) {
        throw std::invalid_argument(std::string(name) + ": no finger '" + arm->finger_bodies[k] +
                                    "' with actuator '" + arm->finger_actuators[k] + "'");
      }
      gripper.qpos[k] = model.jnt_qposadr[model.actuator_trnid[2 * gripper.actuators[k]]];
    }
    for (std::size_t o = 0; o < object_bodies_.size(); ++o) {
      gripper.welds.push_back(cell.WeldId(arm->site, static_cast<int>(o)));
    }
    grippers_.push_back(std::move(gripper));
  }
}

void GraspHolds::Update(mjModel* model, const mjData& data) {
  for (Gripper& g : grippers_) {
    bool squeezing = true, opening = false;
    for (int i = 0; i < 2; ++i) {
      const double target = data.ctrl[g.actuators[static_cast<std::size_t>(i)]];
      const double position = data.qpos[g.qpos[static_cast<std::size_t>(i)]];
      squeezing = squeezing && target < position - kSqueeze;
      opening = opening || target > position + kSqueeze;
    }
    if (g.held >= 0) {
      const int body = object_bodies_[static_cast<std::size_t>(g.held)];
      if (opening || control::CountFingersInContact(*model, data, g.finger_bodies, body) == 0) {
        control::Detach(model, g.welds[static_cast<std::size_t>(g.held)]);
        g.held = -1;
        ++releases_;
      }
      continue;
    }
    if (!squeezing) continue;
    for (std::size_t o = 0; o < object_bodies_.size(); ++o) {
      if (g.welds[o] < 0) continue;
      if (control::FingerContact(*model, data, g.finger_bodies, object_bodies_[o]) ==
          control::ContactState::kAllFingers) {
        control::Attach(model, data, g.welds[o]);
        g.held = static_cast<int>(o);
        ++holds_;
        break;
      }
    }
  }
}

}  // namespace conchrc::bridge
