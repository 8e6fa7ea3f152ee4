// Where the robots and the operator meet and where objects are put down: the cell file's
// `places:` section (twin::PlacesConfig) read, and resolved with the rest of the cell (the
// operator's standing place, the table, the boxes, the objects' size) into world places.
//
// Frames and units: world frame (x from Baxter towards the table, z up), metres, radians. A
// planar pose (x, y, yaw) is an Eigen::Vector3d.
#ifndef CONCHRC_TWIN_CELL_PLACES_H_
#define CONCHRC_TWIN_CELL_PLACES_H_

#include <yaml-cpp/yaml.h>

#include <Eigen/Core>
#include <string>

#include "control/knowledge.h"
#include "twin/cell_config.h"

namespace conchrc::twin {

// Reads `node` (the file's `places:`) into `places`. Every key is required. Throws
// CellConfigError naming the file, line and key of a missing, unknown or malformed entry.
void ParsePlaces(const YAML::Node& node, const std::string& source, PlacesConfig* places);

struct CellPlaces {
  // The robots' meeting places, as the execution manager's knowledge takes them.
  control::RobotPlaces robots;
  Eigen::Vector3d operator_base = Eigen::Vector3d::Zero();       // the operator's standing place
  Eigen::Vector3d operator_at_youbot = Eigen::Vector3d::Zero();  // where they take from the youBot
  Eigen::Vector3d faulty_box_top = Eigen::Vector3d::Zero();      // top centre of the faulty box
  Eigen::Vector3d non_faulty_box_top = Eigen::Vector3d::Zero();
  double table_top = 0.0;
  double object_height = 0.0;
  double table_spot_x = 0.0;  // where objects are put down on the table, world x
  Eigen::Vector2d table_spots_y = Eigen::Vector2d::Zero();
  double spare_table_spot_y = 0.0;

  // Object centre on the table for the `object`-th put-down: two spots where the operator
  // (leaning over the table) and Baxter's right arm both reach, alternating, so a new object
  // never lands on one Baxter has not picked yet.
  Eigen::Vector3d table_spot(int object) const;
  // A third spot, for when a recovery left both others occupied.
  Eigen::Vector3d spare_table_spot() const;
};

// The places of `config`, which must have its `places:` (throws CellConfigError naming the file
// otherwise). Boxes are found by their names, faulty_box and non_faulty_box.
CellPlaces ResolvePlaces(const CellConfig& config);

}  // namespace conchrc::twin

#endif  // CONCHRC_TWIN_CELL_PLACES_H_
