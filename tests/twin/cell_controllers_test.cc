#include "twin/cell_controllers.h"

#include <gtest/gtest.h>

#include <string>

#include "tests/twin/cell_config_error.h"
#include "twin/cell.h"

namespace conchrc::twin {
namespace {

// A robot with one controllers mapping, as a cell file gives it.
std::string Robot(const std::string& controllers) {
  return "robots:\n  - name: baxter\n    urdf: b.urdf\n    controllers:\n" + controllers;
}

constexpr char kLeftArm[] = R"(      baxter_left:
        joints: [a, b]
        site: s
        fingers: [f1, f2]
        finger_bodies: [b1, b2]
        finger_open: 0.02
)";

std::string ErrorOf(const std::string& yaml) { return testing::CellConfigErrorOf(yaml); }

const Cell& ShippedCell() {
  static const Cell* cell = new Cell(Cell::Build(LoadCellConfig(DefaultCellPath())));
  return *cell;
}

// What Cell::Build reports for `config`'s chains, checked in the shipped cell's model.
std::string ResolveErrorOf(const CellConfig& config) {
  try {
    ResolveControllerNames(config, ShippedCell().model());
  } catch (const CellConfigError& error) {
    return error.what();
  }
  return "";
}

TEST(CellControllersTest, ReadsAnArmAndTheBase) {
  const CellConfig config =
      ParseCellConfig(Robot(std::string(kLeftArm) +
                            "      youbot_base: {joints: [x, y, theta], body: base_link}\n"),
                      "cell.yaml", "");
  const std::vector<ControllerChainConfig>& chains = config.robots.at(0).controllers;
  ASSERT_EQ(chains.size(), 2u);
  EXPECT_EQ(chains[0].agent, control::Agent::kBaxterLeft);
  EXPECT_EQ(chains[0].joints, (std::vector<std::string>{"a", "b"}));
  EXPECT_EQ(chains[0].site, "s");
  EXPECT_EQ(chains[0].finger_bodies[1], "b2");
  EXPECT_DOUBLE_EQ(chains[0].finger_open, 0.02);
  EXPECT_DOUBLE_EQ(chains[0].finger_closed, 0.0);
  EXPECT_EQ(chains[1].agent, control::Agent::kYoubotBase);
  EXPECT_EQ(chains[1].body, "base_link");
}

TEST(CellControllersTest, BadChainsNameFileLineAndKey) {
  const std::string unknown = ErrorOf(Robot("      operator: {joints: [a]}\n"));
  EXPECT_NE(unknown.find("cell.yaml:5: robots[0].controllers.operator: unknown agent"),
            std::string::npos)
      << unknown;
  const std::string no_site =
      ErrorOf(Robot("      baxter_right: {joints: [a], fingers: [f, g], finger_bodies: [b, c], "
                    "finger_open: 0.02}\n"));
  EXPECT_NE(no_site.find("robots[0].controllers.baxter_right.site: missing"), std::string::npos)
      << no_site;
  const std::string one_finger = ErrorOf(
      Robot("      baxter_right: {joints: [a], site: s, fingers: [f], finger_bodies: [b, c], "
            "finger_open: 0.02}\n"));
  EXPECT_NE(one_finger.find("baxter_right.fingers: expected a list of 2 names"), std::string::npos)
      << one_finger;
  const std::string base = ErrorOf(Robot("      youbot_base: {joints: [x, y], body: b}\n"));
  EXPECT_NE(base.find("youbot_base.joints: expected a list of 3 names"), std::string::npos) << base;
  // a site belongs to arms: the base refuses it as an unknown key
  const std::string base_site =
      ErrorOf(Robot("      youbot_base: {joints: [x, y, t], body: b, site: s}\n"));
  EXPECT_NE(base_site.find("youbot_base.site: unknown key"), std::string::npos) << base_site;
  const std::string twice = ErrorOf(
      Robot(kLeftArm) + "  - name: youbot\n    urdf: y.urdf\n    controllers:\n" + kLeftArm);
  EXPECT_NE(twice.find("robots[1].controllers.baxter_left: the agent's controllers are given "
                       "already in robots[0]"),
            std::string::npos)
      << twice;
}

TEST(CellControllersTest, TheShippedCellNamesEveryAgentsChain) {
  const control::ControllerNames& names = ShippedCell().controller_names();
  EXPECT_EQ(names.baxter_left.actuators.size(), 7u);
  EXPECT_EQ(names.baxter_right.site, "right_gripper_site");
  EXPECT_EQ(names.youbot_arm.actuators.size(), 5u);
  EXPECT_DOUBLE_EQ(names.youbot_arm.finger_open, 0.0115);
  EXPECT_EQ(names.youbot_base.actuators,
            (std::vector<std::string>{"base_x", "base_y", "base_theta"}));
  EXPECT_EQ(names.youbot_base.body, "base_link");
}

TEST(CellControllersTest, NamesTheModelLacksAreRefused) {
  CellConfig config = LoadCellConfig(DefaultCellPath());
  ASSERT_FALSE(config.robots.at(0).controllers.empty());
  config.robots[0].controllers[0].joints[1] = "left_elbow";
  const std::string joint = ResolveErrorOf(config);
  EXPECT_NE(joint.find(": robots[0].controllers.baxter_left.joints[1]: no "
                       "joint servo 'left_elbow'"),
            std::string::npos)
      << joint;
  config = LoadCellConfig(DefaultCellPath());
  config.robots[0].controllers[0].site = "left_gripper";  // a body, not a site
  EXPECT_NE(ResolveErrorOf(config).find("baxter_left.site: no site 'left_gripper'"),
            std::string::npos);
}

// The names are checked at Cell::Build, after the YAML is gone: the chain keeps each name's line.
TEST(CellControllersTest, ANameTheModelLacksIsReportedAtItsLine) {
  const CellConfig config = ParseCellConfig(Robot(R"(      baxter_left:
        joints: [left_s0, left_s1, left_e0, left_e1, left_w0, left_w1, left_w2]
        site: left_gripper_site
        fingers: [left_gripper_l_finger_joint, left_gripper_r_finger_joint]
        finger_bodies:
          - left_gripper_l_finger
          - no_such_finger
        finger_open: 0.02
)"),
                                            "cell.yaml", "");
  EXPECT_EQ(ResolveErrorOf(config),
            "cell.yaml:11: robots[0].controllers.baxter_left.finger_bodies[1]: no body "
            "'no_such_finger' in the cell's model");
}

}  // namespace
}  // namespace conchrc::twin
