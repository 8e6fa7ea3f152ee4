#include "app/scenario/run_audit.h"

#include <Eigen/Core>
#include <algorithm>
#include <cmath>
#include <cstdio>

namespace conchrc::app {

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

void AuditObjects(const twin::Cell& cell, const mjData& data, const EventFn& event) {
  for (std::size_t i = 0; i < cell.objects().size(); ++i) {
    const twin::CellObject& object = cell.objects()[i];
    const Eigen::Vector3d p(data.xpos[3 * object.body], data.xpos[3 * object.body + 1],
                            data.xpos[3 * object.body + 2]);
    std::string where = BoxHolding(cell, data, static_cast<int>(i)), why;
    if (where.empty()) where = "operator";
    if (where == "operator") {
      // the axis's tilt from the vertical (either way up) tells a fallen object from a standing
      // one
      const double tilt =
          std::acos(std::min(std::abs(data.xmat[9 * object.body + 8]), 1.0)) * 180.0 / M_PI;
      char at[96];
      std::snprintf(at, sizeof(at), "(at %.3f, %.3f, %.3f, tilted %.0f deg)", p.x(), p.y(), p.z(),
                    tilt);
      why = std::string("left with the operator: not in a box at the end of the run ") + at;
    } else if ((where == "faulty_box") != (object.label == perception::InspectionLabel::kFaulty) &&
               object.label != perception::InspectionLabel::kNa) {
      why = "in the wrong box";
    }
    event("object_final", {{"object", static_cast<int>(i)},
                           {"label", perception::Payload(object.label)},
                           {"where", where},
                           {"why", why}});
  }
}

}  // namespace conchrc::app
