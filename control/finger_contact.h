// Whether the fingers of a gripper touch an object, from the contacts of the last forward pass.
//
// A finger touches the object when some active contact in data.contact pairs a geom of the
// finger body (or of a body below it) with a geom of the object body (or of a body below it)
// at distance <= 0 (contacts found only because of a margin are ignored). The execution manager
// counts a grasp as successful only when every finger touches the object.
#ifndef CONCHRC_CONTROL_FINGER_CONTACT_H_
#define CONCHRC_CONTROL_FINGER_CONTACT_H_

#include <mujoco/mujoco.h>

#include <span>

namespace conchrc::control {

enum class ContactState {
  kNone,         // no finger touches the object
  kSomeFingers,  // at least one finger, not all
  kAllFingers,   // every finger touches the object (both, for a parallel gripper)
};

// True when `body` is `ancestor` or below it in the kinematic tree.
bool IsInSubtree(const mjModel& model, int body, int ancestor);

// Counts the fingers (body ids) that touch `object_body`. At most 8 fingers are considered.
// Does not allocate.
int CountFingersInContact(const mjModel& model, const mjData& data,
                          std::span<const int> finger_bodies, int object_body);

ContactState FingerContact(const mjModel& model, const mjData& data,
                           std::span<const int> finger_bodies, int object_body);

}  // namespace conchrc::control

#endif  // CONCHRC_CONTROL_FINGER_CONTACT_H_
