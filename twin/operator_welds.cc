#include "twin/operator_welds.h"

#include <stdexcept>
#include <string>

#include "twin/operator_joints.h"

namespace conchrc::twin {

OperatorWelds MakeOperatorWelds(const Cell& cell, mjModel* model) {
  OperatorWelds welds;
  welds.model = model;
  if (cell.objects().size() > static_cast<std::size_t>(OperatorWelds::kMaxObjects)) {
    throw std::invalid_argument("operator model: at most " +
                                std::to_string(OperatorWelds::kMaxObjects) +
                                " objects, the cell has " + std::to_string(cell.objects().size()));
  }
  welds.objects = static_cast<int>(cell.objects().size());
  for (int i = 0; i < welds.objects; ++i) {
    const auto index = static_cast<std::size_t>(i);
    const int body = cell.objects()[index].body;
    welds.object_body[index] = body;
    if (model != nullptr && model->body_geomnum[body] > 0) {
      welds.object_contype[index] = model->geom_contype[model->body_geomadr[body]];
      welds.object_conaffinity[index] = model->geom_conaffinity[model->body_geomadr[body]];
    }
    for (int s = 0; s < 2; ++s) {
      welds.weld[static_cast<std::size_t>(s)][index] =
          cell.WeldId(kOperatorHandSites[static_cast<std::size_t>(s)], i);
    }
  }
  return welds;
}

void SetObjectCollides(const OperatorWelds& welds, int object, bool collides) {
  // The operator's body is a ghost to the physics (it is driven by its joints and touches
  // nothing); an object in the operator's hand joins it, or turning with one in hand (a 0.5 m
  // sweep at chest height) knocks the object Baxter holds out to the operator from its gripper.
  mjModel* m = welds.model;
  const auto k = static_cast<std::size_t>(object);
  const int body = welds.object_body[k];
  for (int g = m->body_geomadr[body]; g < m->body_geomadr[body] + m->body_geomnum[body]; ++g) {
    if (collides) {
      m->geom_contype[g] = welds.object_contype[k];
      m->geom_conaffinity[g] = welds.object_conaffinity[k];
    } else {
      m->geom_contype[g] = m->geom_conaffinity[g] = 0;
    }
  }
}

}  // namespace conchrc::twin
