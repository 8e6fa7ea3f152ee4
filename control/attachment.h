// Rigid attachment of a grasped object to its holder (a gripper or a hand) through an inactive
// MuJoCo weld equality, and release.
//
// MuJoCo 2.2.2 keeps both the switch (mjModel::eq_active) and the relative pose
// (mjModel::eq_data) of an equality constraint in the MODEL, not in mjData: attaching mutates the
// model. A prediction running beside the twin therefore needs its own model copy
// (mj_copyModel), or its attachments would switch the twin's welds.
//
// eq_data layout of a weld in 2.2.2 (mjNEQDATA = 11; engine_core_constraint.c, weld case):
//   [0..2]  anchor: a point in body2's frame (m),
//   [3..5]  relpos: where that anchor sits in body1's frame (m),
//   [6..9]  relquat (w, x, y, z): body2's orientation in body1's frame,
//   [10]    torquescale: weight of the rotational residual (1 = as the translational one).
// The constraint holds x1 + R1 relpos = x2 + R2 anchor and q1 * relquat = q2. Attach writes
// anchor = 0 (the object's body origin), relpos and relquat from the present poses, so the
// constraint is satisfied when it switches on and the object does not jump.
//
// Frames: world poses from mjData's xpos/xquat, which must be current (mj_kinematics after the
// last qpos change; after mj_step1 or mj_forward they are). Neither function allocates or throws.
#ifndef CONCHRC_CONTROL_ATTACHMENT_H_
#define CONCHRC_CONTROL_ATTACHMENT_H_

#include <mujoco/mujoco.h>

namespace conchrc::control {

// Number of eq_data entries of one weld in MuJoCo 2.2.2, and their offsets.
inline constexpr int kWeldAnchor = 0;
inline constexpr int kWeldRelPos = 3;
inline constexpr int kWeldRelQuat = 6;
inline constexpr int kWeldTorqueScale = 10;
static_assert(mjNEQDATA == 11, "weld eq_data layout of MuJoCo 2.2.2 expected");

// True when `weld` is a valid weld equality id of `model` joining two bodies.
bool IsWeld(const mjModel& model, int weld);

// Activates `weld` (body1 = holder, body2 = object, as the cell declares them) with the present
// relative pose of the two bodies in `data`. Returns false (and changes nothing) for an id that
// is not a weld. Attaching an already active weld refreshes its relative pose.
bool Attach(mjModel* model, const mjData& data, int weld);

// Deactivates `weld`. Safe to call on an inactive weld. Returns false for an id that is not a weld.
bool Detach(mjModel* model, int weld);

// Whether `weld` is active (false for an invalid id).
bool IsAttached(const mjModel& model, int weld);

// Deactivates every weld whose body2 is `object_body` (an object can be held by one holder
// at a time once released). Returns how many were active.
int DetachObject(mjModel* model, int object_body);

}  // namespace conchrc::control

#endif  // CONCHRC_CONTROL_ATTACHMENT_H_
