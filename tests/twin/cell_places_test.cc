#include "twin/cell_places.h"

#include <gtest/gtest.h>

#include <string>

#include "tests/twin/cell_config_error.h"
#include "twin/cell.h"

namespace conchrc::twin {
namespace {

constexpr char kPlaces[] = R"(places:
  arm_handover: [0.7, 0.1, 1.0]
  youbot_carry_joints: [1, 2, -2, 1.5, 2.5]
  youbot_handover_joints: [0.5, 1, -1, 1, 2]
  youbot_handover_from_operator: [0.2, 0.9, -1.5]
  operator_at_youbot_from_operator: [0.0, 0.4, 1.5]
  table_setback: 0.05
  table_spots_y: [0.0, -0.12]
  spare_table_spot_y: -0.24
  hand_back_from_operator_y: 0.05
  hand_back_above_table: 0.25
)";

constexpr char kLayout[] = R"(table: {position: [0.85, 0, 0], size: [0.5, 1.2, 0.75]}
operator: {position: [1.3, -0.12, 0], yaw: 3.0}
boxes:
  - {name: faulty_box, position: [0.45, -0.78, 0], size: [0.3, 0.3, 0.6]}
  - {name: non_faulty_box, position: [0.45, 0.78, 0], size: [0.3, 0.3, 0.5]}
objects: {height: 0.1}
)";

std::string ErrorOf(const std::string& yaml) { return testing::CellConfigErrorOf(yaml); }

// kPlaces with the line holding `key` replaced by `line` (or removed when `line` is empty).
std::string With(const std::string& key, const std::string& line) {
  std::string text = kPlaces;
  const std::size_t at = text.find("  " + key + ":");
  const std::size_t end = text.find('\n', at);
  text.replace(at, end - at + 1, line.empty() ? "" : "  " + key + ": " + line + "\n");
  return text;
}

TEST(CellPlacesTest, PlacesFollowTheOperatorTheTableAndTheBoxes) {
  const CellPlaces places = ResolvePlaces(ParseCellConfig(kLayout + std::string(kPlaces), "c", ""));
  EXPECT_EQ(places.robots.arm_handover, Eigen::Vector3d(0.7, 0.1, 1.0));
  EXPECT_DOUBLE_EQ(places.robots.youbot_handover_spot.x, 1.3 + 0.2);
  EXPECT_DOUBLE_EQ(places.robots.youbot_handover_spot.y, -0.12 + 0.9);
  EXPECT_DOUBLE_EQ(places.robots.youbot_handover_spot.yaw, -1.5);
  EXPECT_EQ(places.robots.youbot_carry_joints[3], 1.5);
  EXPECT_EQ(places.robots.youbot_handover_joints[0], 0.5);
  EXPECT_EQ(places.operator_base, Eigen::Vector3d(1.3, -0.12, 3.0));
  EXPECT_TRUE(places.operator_at_youbot.isApprox(Eigen::Vector3d(1.3, 0.28, 1.5)));
  EXPECT_EQ(places.faulty_box_top, Eigen::Vector3d(0.45, -0.78, 0.6));
  EXPECT_EQ(places.non_faulty_box_top, Eigen::Vector3d(0.45, 0.78, 0.5));
  // the spots alternate, 5 cm short of the table's centre line, objects standing on the top
  EXPECT_TRUE(places.table_spot(0).isApprox(Eigen::Vector3d(0.8, 0.0, 0.8)));
  EXPECT_TRUE(places.table_spot(1).isApprox(Eigen::Vector3d(0.8, -0.12, 0.8)));
  EXPECT_EQ(places.table_spot(2), places.table_spot(0));
  EXPECT_TRUE(places.spare_table_spot().isApprox(Eigen::Vector3d(0.8, -0.24, 0.8)));
  EXPECT_TRUE(places.robots.operator_handback.isApprox(Eigen::Vector3d(0.8, -0.07, 1.0)));
}

TEST(CellPlacesTest, TheShippedCellGivesThePlacesItsRunsUse) {
  const Cell cell = Cell::Build(LoadCellConfig(DefaultCellPath()));
  const CellPlaces places = cell.places();
  // the default run's figures were measured with these (session 9's control/knowledge.cc and
  // app/scenario/cell_places.cc, where they were written before)
  EXPECT_EQ(places.robots.arm_handover, Eigen::Vector3d(0.72, 0.05, 1.0));
  EXPECT_DOUBLE_EQ(places.robots.youbot_handover_spot.x, 1.3 + 0.19);
  EXPECT_DOUBLE_EQ(places.robots.youbot_handover_spot.y, -0.12 + 0.9);
  // where Baxter's right arm holds an unassessed object out to the operator: above the table
  // spots' line, 8 cm short of the table's centre line since the spots moved into the arm's
  // reach (models/cell/inspection_cell.yaml)
  EXPECT_TRUE(places.robots.operator_handback.isApprox(Eigen::Vector3d(0.77, -0.07, 1.0)));
  // the knowledge the execution manager grounds actions in takes them
  const control::KnowledgeBase knowledge =
      control::DefaultKnowledge(cell.model(), *cell.MakeHomeData(), places.robots);
  EXPECT_EQ(knowledge.handover_point, places.robots.arm_handover);
  EXPECT_EQ(knowledge.operator_handback_point, places.robots.operator_handback);
  EXPECT_EQ(knowledge.youbot_carry_joints, places.robots.youbot_carry_joints);
}

TEST(CellPlacesTest, ACellWithoutPlacesIsRefusedWhenThePlacesAreAskedFor) {
  const CellConfig config = ParseCellConfig(kLayout, "cell.yaml", "");
  try {
    ResolvePlaces(config);
    FAIL() << "no error";
  } catch (const CellConfigError& error) {
    EXPECT_NE(std::string(error.what()).find("cell.yaml: places: missing"), std::string::npos)
        << error.what();
  }
}

TEST(CellPlacesTest, BadPlacesNameFileLineAndKey) {
  EXPECT_EQ(ErrorOf(With("table_setback", "")),
            "cell.yaml:2: places.table_setback: missing (expected a length in m)");
  EXPECT_EQ(ErrorOf(With("arm_handover", "[0.7, 0.1]")),
            "cell.yaml:2: places.arm_handover: expected a list of 3 numbers");
  EXPECT_EQ(ErrorOf(With("youbot_carry_joints", "[1, 2, -2, 1.5, .nan]")),
            "cell.yaml:3: places.youbot_carry_joints: expected a list of 5 finite numbers");
  EXPECT_EQ(ErrorOf(With("youbot_handover_joints", "[0, 0, 170, 0, 0]")),
            "cell.yaml:4: places.youbot_handover_joints: expected at most 2 pi rad");
  EXPECT_EQ(ErrorOf(std::string(kPlaces) + "  spare_spot: 1\n"),
            "cell.yaml:12: places.spare_spot: unknown key (expected one of: arm_handover, "
            "hand_back_above_table, hand_back_from_operator_y, operator_at_youbot_from_operator, "
            "spare_table_spot_y, table_setback, table_spots_y, youbot_carry_joints, "
            "youbot_handover_from_operator, youbot_handover_joints)");
  EXPECT_EQ(ErrorOf("places: [1, 2]\n"), "cell.yaml:1: places: expected a mapping");
}

}  // namespace
}  // namespace conchrc::twin
