#include "control/knowledge.h"

#include <cmath>
#include <stdexcept>

namespace conchrc::control {
namespace {

int Require(const mjModel& model, mjtObj type, const std::string& name, const char* what) {
  const int id = mj_name2id(&model, type, name.c_str());
  if (id < 0) {
    throw std::invalid_argument("knowledge base: the model has no " + std::string(what) +
                                " named '" + name + "'");
  }
  return id;
}

Eigen::Vector3d Vec(const mjtNum* p) { return {p[0], p[1], p[2]}; }

}  // namespace

KnowledgeBase DefaultKnowledge(const mjModel& model, const mjData& data, const RobotPlaces& places,
                               const KnowledgeNames& names) {
  KnowledgeBase kb;
  for (int i = 0; i < kMaxObjects; ++i) {
    const std::string name = names.object_prefix + std::to_string(i);
    const int body = mj_name2id(&model, mjOBJ_BODY, name.c_str());
    if (body < 0) break;
    kb.objects[static_cast<size_t>(i)].body = body;
    kb.objects[static_cast<size_t>(i)].position = Vec(data.xpos + 3 * body);
    kb.object_count = i + 1;
    // the cylinder's size from its first geom (size = radius, half height)
    if (i == 0 && model.body_geomnum[body] > 0) {
      const int geom = model.body_geomadr[body];
      if (model.geom_type[geom] == mjGEOM_CYLINDER) {
        kb.object_radius = model.geom_size[3 * geom];
        kb.object_height = 2 * model.geom_size[3 * geom + 1];
      }
    }
  }
  const int faulty = Require(model, mjOBJ_SITE, names.faulty_box_drop_site, "site");
  const int non_faulty = Require(model, mjOBJ_SITE, names.non_faulty_box_drop_site, "site");
  const int camera = Require(model, mjOBJ_CAMERA, names.inspection_camera, "camera");
  const int hand = Require(model, mjOBJ_SITE, names.operator_hand_site, "site");
  kb.faulty_box_drop = Vec(data.site_xpos + 3 * faulty);
  kb.non_faulty_box_drop = Vec(data.site_xpos + 3 * non_faulty);
  // a MuJoCo camera looks along its -z axis; the object is presented kPresentingDistance in
  // front of it
  const mjtNum* cam = data.cam_xmat + 9 * camera;
  const Eigen::Vector3d view(-cam[2], -cam[5], -cam[8]);
  kb.inspection_point = Vec(data.cam_xpos + 3 * camera) + kPresentingDistance * view;
  kb.inspection_view = view.normalized();
  kb.inspection_right = Eigen::Vector3d(cam[0], cam[3], cam[6]).normalized();
  kb.handover_point = places.arm_handover;
  kb.operator_hand = Vec(data.site_xpos + 3 * hand);
  kb.operator_handback_point = places.operator_handback;
  kb.youbot_handover_spot = places.youbot_handover_spot;
  kb.youbot_carry_joints = places.youbot_carry_joints;
  kb.youbot_handover_joints = places.youbot_handover_joints;
  return kb;
}

void UpdateObjectPositions(const mjData& data, KnowledgeBase* knowledge) {
  for (int i = 0; i < knowledge->object_count; ++i) {
    ObjectKnowledge& object = knowledge->objects[static_cast<size_t>(i)];
    if (object.body >= 0) {
      object.position = Vec(data.xpos + 3 * object.body);
      const mjtNum* r = data.xmat + 9 * object.body;
      object.yaw = std::atan2(r[3], r[0]);
    }
  }
}

}  // namespace conchrc::control
