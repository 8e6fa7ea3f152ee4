#include "twin/cell_assembly.h"

#include <gtest/gtest.h>

#include <cmath>
#include <string>

#include "twin/cell_config.h"

namespace conchrc::twin {
namespace {

int Count(const std::string& text, const std::string& what) {
  int count = 0;
  for (std::size_t at = text.find(what); at != std::string::npos; at = text.find(what, at + 1)) {
    ++count;
  }
  return count;
}

TEST(CellAssembly, EveryJointOfEveryRobotAndTheOperatorHasAServoOfItsName) {
  const CellAssembly assembly = AssembleCell(LoadCellConfig(DefaultCellPath()));
  ASSERT_FALSE(assembly.robot_joints.empty());
  EXPECT_EQ(assembly.robot_joints.back().first, "operator");
  std::size_t joints = 0;
  for (const auto& [robot, names] : assembly.robot_joints) {
    EXPECT_FALSE(names.empty()) << robot;
    for (const std::string& joint : names) {
      EXPECT_EQ(
          Count(assembly.cell.mjcf, "<general name=\"" + joint + "\" joint=\"" + joint + "\""), 1)
          << robot << " " << joint;
    }
    joints += names.size();
  }
  EXPECT_EQ(static_cast<std::size_t>(Count(assembly.cell.mjcf, "<general ")), joints);
  EXPECT_EQ(assembly.home_qpos.size(), joints);
}

TEST(CellAssembly, LeavesTheKeyframeAndTheClosingTagToTheCompile) {
  const CellAssembly assembly = AssembleCell(LoadCellConfig(DefaultCellPath()));
  EXPECT_EQ(assembly.cell.mjcf.find("<keyframe>"), std::string::npos);
  EXPECT_EQ(assembly.cell.mjcf.find("</mujoco>"), std::string::npos);
  EXPECT_NE(assembly.cell.mjcf.rfind("</sensor>"), std::string::npos);
}

TEST(CellAssembly, EachHolderHasAnInactiveWeldToEachObjectAndEachObjectSixTextureFaces) {
  CellConfig config = LoadCellConfig(DefaultCellPath());
  config.objects.count = 3;
  config.objects.labels.clear();
  const CellAssembly assembly = AssembleCell(config);
  ASSERT_EQ(assembly.labels.size(), 3u);
  ASSERT_EQ(assembly.object_positions.size(), 3u);
  ASSERT_FALSE(assembly.holder_sites.empty());
  EXPECT_EQ(Count(assembly.cell.mjcf, "<weld name=\"hold_"),
            static_cast<int>(assembly.holder_sites.size()) * 3);
  EXPECT_EQ(Count(assembly.cell.mjcf, "active=\"false\""),
            static_cast<int>(assembly.holder_sites.size()) * 3);
  EXPECT_EQ(assembly.cell.assets.size(), 3u * 6u);
  for (int i = 0; i < 3; ++i) {
    EXPECT_EQ(assembly.object_positions[i].z(), config.objects.height / 2);
    EXPECT_EQ(assembly.cell.assets.count("object_" + std::to_string(i) + "_px.png"), 1u);
  }
}

TEST(CellAssembly, CapacitiesGrowWithTheObjects) {
  EXPECT_GT(ContactCapacity(8), ContactCapacity(4));
  EXPECT_GT(ConstraintRowCapacity(8), ConstraintRowCapacity(4));
  CellConfig config = LoadCellConfig(DefaultCellPath());
  const CellAssembly assembly = AssembleCell(config);
  EXPECT_NE(assembly.cell.mjcf.find(
                "nconmax=\"" + std::to_string(ContactCapacity(config.objects.count)) +
                "\" njmax=\"" + std::to_string(ConstraintRowCapacity(config.objects.count)) + "\""),
            std::string::npos);
}

TEST(CellAssembly, LabelsAndPlacesFollowTheSeed) {
  CellConfig config = LoadCellConfig(DefaultCellPath());
  config.objects.count = 4;
  config.objects.labels.clear();
  const CellAssembly first = AssembleCell(config);
  const CellAssembly same = AssembleCell(config);
  config.objects.seed += 1;
  const CellAssembly other = AssembleCell(config);
  EXPECT_EQ(first.labels, same.labels);
  EXPECT_EQ(first.object_positions, same.object_positions);
  EXPECT_EQ(first.cell.mjcf, same.cell.mjcf);
  EXPECT_NE(first.object_positions, other.object_positions);
  for (const Eigen::Vector3d& position : first.object_positions) {
    EXPECT_LE(std::abs(position.x() - config.warehouse_center.x()), config.warehouse_size.x() / 2);
    EXPECT_LE(std::abs(position.y() - config.warehouse_center.y()), config.warehouse_size.y() / 2);
  }
}

TEST(CellAssembly, AServoGainThatMatchesNoJointNamesTheRobotsKey) {
  CellConfig config = LoadCellConfig(DefaultCellPath());
  config.robots[0].servo_gains.clear();
  try {
    AssembleCell(config);
    FAIL();
  } catch (const CellConfigError& error) {
    EXPECT_NE(std::string(error.what()).find("robots[0].servo_gains: no entry matches joint"),
              std::string::npos)
        << error.what();
  }
}

}  // namespace
}  // namespace conchrc::twin
