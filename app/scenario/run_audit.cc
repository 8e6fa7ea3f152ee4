#include "app/scenario/run_audit.h"

#include <Eigen/Core>
#include <algorithm>
#include <cmath>
#include <cstdio>

#include "control/attachment.h"

namespace conchrc::app {
namespace {

// Below this height (m, the object's centre) an object in no box lies on the floor: the
// cylinders are about 0.1 m tall, the table top is 0.75 m up (models/cell/inspection_cell.yaml).
constexpr double kFloorHeight = 0.1;

}  // namespace

std::string BoxHolding(const twin::Cell& cell, const mjData& data, int index) {
  const int body = cell.objects()[static_cast<std::size_t>(index)].body;
  const Eigen::Vector3d p(data.xpos[3 * body], data.xpos[3 * body + 1], data.xpos[3 * body + 2]);
  for (const twin::BoxConfig& box : cell.config().boxes) {
    if (std::abs(p.x() - box.position.x()) < box.size.x() / 2 &&
        std::abs(p.y() - box.position.y()) < box.size.y() / 2 && p.z() < box.size.z()) {
      return box.name;
    }
  }
  return "";
}

std::string Holder(const twin::Cell& cell, const mjModel& model, int index) {
  const control::ControllerNames& names = cell.controller_names();
  for (const twin::CellWeld& weld : cell.welds()) {
    if (weld.object != index || !control::IsAttached(model, weld.equality)) continue;
    if (weld.holder_site == names.baxter_left.site) return "baxter_left";
    if (weld.holder_site == names.baxter_right.site) return "baxter_right";
    if (weld.holder_site == names.youbot_arm.site) return "youbot_arm";
    return "operator";  // the other holders are the operator's hands (twin/operator_body.h)
  }
  return "";
}

std::vector<std::string> AuditObjects(const twin::Cell& cell, const mjModel& model,
                                      const mjData& data, const EventFn& event) {
  std::vector<std::string> problems;
  for (std::size_t i = 0; i < cell.objects().size(); ++i) {
    const twin::CellObject& object = cell.objects()[i];
    const Eigen::Vector3d p(data.xpos[3 * object.body], data.xpos[3 * object.body + 1],
                            data.xpos[3 * object.body + 2]);
    std::string where = BoxHolding(cell, data, static_cast<int>(i)), why;
    if (where.empty()) {
      const std::string holder = Holder(cell, model, static_cast<int>(i));
      // the axis's tilt from the vertical (either way up) tells a fallen object from a standing
      // one
      const double tilt =
          std::acos(std::min(std::abs(data.xmat[9 * object.body + 8]), 1.0)) * 180.0 / M_PI;
      char at[96];
      std::snprintf(at, sizeof(at), "(at %.3f, %.3f, %.3f, tilted %.0f deg)", p.x(), p.y(), p.z(),
                    tilt);
      if (holder == "operator") {
        where = holder;
        why = std::string("in the operator's hand, not in a box at the end of the run ") + at;
      } else if (!holder.empty()) {
        where = holder;
        why = "held by " + holder + "'s gripper, not in a box at the end of the run " + at;
      } else {
        const twin::CellConfig& c = cell.config();
        const bool over_table = std::abs(p.x() - c.table_position.x()) < c.table_size.x() / 2 &&
                                std::abs(p.y() - c.table_position.y()) < c.table_size.y() / 2 &&
                                p.z() > c.table_size.z();
        where = p.z() < kFloorHeight ? "floor" : over_table ? "table" : "elsewhere";
        why = (where == "elsewhere" ? std::string("off the floor, on something not the table")
                                    : "on the " + where) +
              ", in no box and held by nobody at the end of the run " + at;
      }
    } else if ((where == "faulty_box") != (object.label == perception::InspectionLabel::kFaulty) &&
               object.label != perception::InspectionLabel::kNa) {
      why = "in the wrong box";
    }
    event("object_final", {{"object", static_cast<int>(i)},
                           {"label", perception::Payload(object.label)},
                           {"where", where},
                           {"why", why}});
    if (!why.empty()) problems.push_back("object " + std::to_string(i) + " " + why);
  }
  return problems;
}

}  // namespace conchrc::app
