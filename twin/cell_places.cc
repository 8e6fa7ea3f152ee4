#include "twin/cell_places.h"

#include <array>
#include <cmath>
#include <numbers>
#include <utility>

#include "twin/yaml_reader.h"

namespace conchrc::twin {
namespace {

// `key` of `reader`'s mapping must be given.
void Require(YamlReader& reader, const YAML::Node& node, const std::string& key,
             const std::string& what) {
  if (!reader.Get(key)) reader.Fail(node, reader.Key(key), "missing (expected " + what + ")");
}

std::array<double, 5> Joints(const Eigen::Matrix<double, 5, 1>& q) {
  return {q(0), q(1), q(2), q(3), q(4)};
}

}  // namespace

void ParsePlaces(const YAML::Node& node, const std::string& source, PlacesConfig* places) {
  YamlReader reader(node, source, "places");
  if (!node.IsMap()) reader.Fail(node, "places", "expected a mapping");
  const std::string point = "a world point [x, y, z] in m";
  const std::string joints = "5 joint positions in rad (arm_joint_1..5)";
  const std::string offset = "[dx, dy] in m from the operator and a world yaw in rad";
  const std::string length = "a length in m";
  const std::pair<const char*, const std::string*> required[] = {
      {"arm_handover", &point},
      {"youbot_carry_joints", &joints},
      {"youbot_handover_joints", &joints},
      {"youbot_handover_from_operator", &offset},
      {"operator_at_youbot_from_operator", &offset},
      {"table_setback", &length},
      {"table_spots_y", &length},
      {"spare_table_spot_y", &length},
      {"hand_back_from_operator_y", &length},
      {"hand_back_above_table", &length}};
  for (const auto& [key, what] : required) Require(reader, node, key, *what);
  reader.ReadVector<3>("arm_handover", &places->arm_handover);
  reader.ReadVector<5>("youbot_carry_joints", &places->youbot_carry_joints);
  reader.ReadVector<5>("youbot_handover_joints", &places->youbot_handover_joints);
  reader.ReadVector<3>("youbot_handover_from_operator", &places->youbot_handover_from_operator);
  reader.ReadVector<3>("operator_at_youbot_from_operator",
                       &places->operator_at_youbot_from_operator);
  reader.ReadNumber("table_setback", &places->table_setback, -5, 5);
  reader.ReadVector<2>("table_spots_y", &places->table_spots_y);
  reader.ReadNumber("spare_table_spot_y", &places->spare_table_spot_y, -10, 10);
  reader.ReadNumber("hand_back_from_operator_y", &places->hand_back_from_operator_y, -5, 5);
  reader.ReadNumber("hand_back_above_table", &places->hand_back_above_table, 0, 2);
  // positions, not turns: a joint beyond a full turn is a typo (degrees for radians)
  const auto within_a_turn = [&](const char* key, double largest) {
    if (largest > 2 * std::numbers::pi)
      reader.Fail(reader.Get(key), reader.Key(key), "expected at most 2 pi rad");
  };
  within_a_turn("youbot_carry_joints", places->youbot_carry_joints.cwiseAbs().maxCoeff());
  within_a_turn("youbot_handover_joints", places->youbot_handover_joints.cwiseAbs().maxCoeff());
  within_a_turn("youbot_handover_from_operator",
                std::abs(places->youbot_handover_from_operator.z()));
  within_a_turn("operator_at_youbot_from_operator",
                std::abs(places->operator_at_youbot_from_operator.z()));
  reader.Finish();
}

CellPlaces ResolvePlaces(const CellConfig& config) {
  if (!config.places) {
    throw CellConfigError(config.source +
                          ": places: missing (the cell file must say where the robots and the "
                          "operator meet: see models/cell/inspection_cell.yaml)");
  }
  const PlacesConfig& given = *config.places;
  const Eigen::Vector3d& human = config.human.position;
  CellPlaces places;
  places.table_top = config.table_size.z();
  places.object_height = config.objects.height;
  places.table_spot_x = config.table_position.x() - given.table_setback;
  places.table_spots_y = given.table_spots_y;
  places.spare_table_spot_y = given.spare_table_spot_y;
  places.operator_base = {human.x(), human.y(), config.human.yaw};
  const Eigen::Vector3d& at_youbot = given.operator_at_youbot_from_operator;
  places.operator_at_youbot = {human.x() + at_youbot.x(), human.y() + at_youbot.y(), at_youbot.z()};
  for (const BoxConfig& box : config.boxes) {
    const Eigen::Vector3d top = box.position + Eigen::Vector3d(0, 0, box.size.z());
    if (box.name == "faulty_box") places.faulty_box_top = top;
    if (box.name == "non_faulty_box") places.non_faulty_box_top = top;
  }
  control::RobotPlaces& robots = places.robots;
  robots.arm_handover = given.arm_handover;
  robots.operator_handback = {places.table_spot_x, human.y() + given.hand_back_from_operator_y,
                              places.table_top + given.hand_back_above_table};
  const Eigen::Vector3d& spot = given.youbot_handover_from_operator;
  robots.youbot_handover_spot = {human.x() + spot.x(), human.y() + spot.y(), spot.z()};
  robots.youbot_carry_joints = Joints(given.youbot_carry_joints);
  robots.youbot_handover_joints = Joints(given.youbot_handover_joints);
  return places;
}

Eigen::Vector3d CellPlaces::table_spot(int object) const {
  return {table_spot_x, table_spots_y(object % 2 == 0 ? 0 : 1), table_top + object_height / 2};
}

Eigen::Vector3d CellPlaces::spare_table_spot() const {
  return {table_spot_x, spare_table_spot_y, table_top + object_height / 2};
}

}  // namespace conchrc::twin
