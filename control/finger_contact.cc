#include "control/finger_contact.h"

#include <array>

namespace conchrc::control {

bool IsInSubtree(const mjModel& model, int body, int ancestor) {
  if (ancestor < 0 || body < 0) return false;
  // the world body (0) is every body's ancestor; stop there
  while (body > 0 && body != ancestor) body = model.body_parentid[body];
  return body == ancestor;
}

int CountFingersInContact(const mjModel& model, const mjData& data,
                          std::span<const int> finger_bodies, int object_body) {
  if (object_body < 0) return 0;
  constexpr size_t kMaxFingers = 8;
  std::array<bool, kMaxFingers> touching{};
  const size_t fingers = finger_bodies.size() < kMaxFingers ? finger_bodies.size() : kMaxFingers;
  for (int c = 0; c < data.ncon; ++c) {
    const mjContact& contact = data.contact[c];
    if (contact.dist > 0.0) continue;
    const int body1 = model.geom_bodyid[contact.geom1];
    const int body2 = model.geom_bodyid[contact.geom2];
    const bool object1 = IsInSubtree(model, body1, object_body);
    const bool object2 = IsInSubtree(model, body2, object_body);
    if (object1 == object2) continue;  // neither or both sides are the object
    const int other = object1 ? body2 : body1;
    for (size_t f = 0; f < fingers; ++f) {
      if (IsInSubtree(model, other, finger_bodies[f])) touching[f] = true;
    }
  }
  int count = 0;
  for (size_t f = 0; f < fingers; ++f) count += touching[f] ? 1 : 0;
  return count;
}

ContactState FingerContact(const mjModel& model, const mjData& data,
                           std::span<const int> finger_bodies, int object_body) {
  const int count = CountFingersInContact(model, data, finger_bodies, object_body);
  if (count == 0) return ContactState::kNone;
  return count == static_cast<int>(finger_bodies.size()) ? ContactState::kAllFingers
                                                         : ContactState::kSomeFingers;
}

}  // namespace conchrc::control
