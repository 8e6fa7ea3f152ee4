#include <cmath>

#include "app/scenario/execution_adapter.h"

namespace conchrc::app {

// Places derived from the cell description (models/cell/inspection_cell.yaml), world frame.
CellPlaces MakeCellPlaces(const twin::Cell& cell) {
  const twin::CellConfig& config = cell.config();
  CellPlaces places;
  places.table_top = config.table_size.z();
  // 5 cm short of the table's centre line: Baxter's right arm grasps top-down up to about
  // x 0.8 (measured: x 0.85 at y -0.06 is out of reach), the operator leans over from the other
  // side
  places.table_spot_x = config.table_position.x() - 0.05;
  places.object_height = config.objects.height;
  const Eigen::Vector3d& human = config.human.position;
  places.operator_base = {human.x(), human.y(), config.human.yaw};
  // The youBot stops beside the table on the operator's left (seen from Baxter: +y), its arm
  // towards the operator; the operator turns left to take the object. Its gripper (about 0.2 m
  // ahead of the base's centre in the candle pose) ends up in line with the operator's right
  // shoulder (0.19 m to the right of the body's centre) and 0.3 m in front of them.
  places.youbot_handover = {human.x() + 0.19, human.y() + 0.9, -M_PI / 2};
  places.operator_at_youbot = {human.x(), human.y() + 0.40, M_PI / 2};
  for (const twin::BoxConfig& box : config.boxes) {
    const Eigen::Vector3d top = box.position + Eigen::Vector3d(0, 0, box.size.z());
    if (box.name == "faulty_box") places.faulty_box_top = top;
    if (box.name == "non_faulty_box") places.non_faulty_box_top = top;
  }
  // Baxter's right gripper holds an na object up over the table (where it grasps top-down), towards
  // the operator's right hand (0.19 m to the right of their centre: +y when facing Baxter)
  places.baxter_hand_back = {config.table_position.x() - 0.05, human.y() + 0.05,
                             config.table_size.z() + 0.25};
  return places;
}

Eigen::Vector3d CellPlaces::table_spot(int object) const {
  // Two spots where the operator (leaning over the table) and Baxter's right arm both reach,
  // alternating, so a new object never lands on one Baxter has not picked yet.
  const double y = (object % 2 == 0) ? 0.0 : -0.12;
  return {table_spot_x, y, table_top + object_height / 2};
}

Eigen::Vector3d CellPlaces::spare_table_spot() const {
  return {table_spot_x, -0.24, table_top + object_height / 2};
}

}  // namespace conchrc::app
