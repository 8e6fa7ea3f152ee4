// RobotCommands, serve-ros's command messages acted on in the twin, without ROS: on the default
// cell and the paper cell's bridge file, a command is checked whole (rejected and counted, nothing
// moved) or applied to its servo set; Baxter disabled refuses commands; brics units are checked
// per value; gripper commands echo into its status; the bridge file's mappings are checked
// against the cell.
#include "bridge/robot_commands.h"

#include <gtest/gtest.h>

#include <cmath>
#include <limits>
#include <string>

#include "twin/cell.h"
#include "twin/physics_loop.h"

namespace conchrc::bridge {
namespace {

class RobotCommandsTest : public ::testing::Test {
 protected:
  static void SetUpTestSuite() {
    cell_ = new twin::Cell(twin::Cell::Build(twin::LoadCellConfig(twin::DefaultCellPath())));
  }
  static void TearDownTestSuite() { delete cell_; }

  RobotCommandsTest()
      : config_(LoadBridgeConfig(DefaultBridgeConfigPath(CONCHRC_MODELS_DIR))),
        loop_(*cell_, 1.0 / config_.control_rate),
        commands_(*cell_, config_, loop_) {}

  double Position(const std::string& twin_joint) const {
    return loop_.data().qpos[cell_->model().jnt_qposadr[cell_->JointId(twin_joint)]];
  }
  static void StepFor(twin::PhysicsLoop& loop, RobotCommands& commands, double seconds) {
    const double end = loop.time() + seconds;
    while (loop.time() < end - 1e-9) {
      commands.ApplyTwist();
      ASSERT_TRUE(loop.Step()) << loop.warnings();
    }
  }
  void StepFor(double seconds) { StepFor(loop_, commands_, seconds); }
  static JointCommandMsg Velocity(const std::string& joint, double value) {
    JointCommandMsg m;
    m.mode = JointCommandMsg::kVelocityMode;
    m.names = {joint};
    m.command = {value};
    return m;
  }

  static twin::Cell* cell_;
  BridgeConfig config_;
  twin::PhysicsLoop loop_;
  RobotCommands commands_;
};
twin::Cell* RobotCommandsTest::cell_ = nullptr;

TEST_F(RobotCommandsTest, MalformedLimbCommandsAreRejectedWholeAndCounted) {
  JointCommandMsg lengths = Velocity("left_e1", 0.3);
  lengths.command.push_back(0.1);  // two values for one name
  commands_.OnLimb(0, lengths);
  commands_.OnLimb(0, Velocity("right_e1", 0.3));  // a joint of the other limb
  commands_.OnLimb(0, Velocity("left_e1", std::numeric_limits<double>::quiet_NaN()));
  JointCommandMsg torque = Velocity("left_e1", 0.3);
  torque.mode = JointCommandMsg::kTorqueMode;
  commands_.OnLimb(0, torque);
  commands_.OnHeadPan({std::numeric_limits<float>::infinity(), 0.5f, 1});
  commands_.OnTwist({{0.1, std::nan(""), 0.0}, {0.0, 0.0, 0.0}});
  EXPECT_EQ(commands_.rejected(), 6);
  EXPECT_EQ(commands_.accepted(), 0);
  // nothing moved: the same state as a loop that was sent no command at all
  twin::PhysicsLoop idle_loop(*cell_, 1.0 / config_.control_rate);
  RobotCommands idle(*cell_, config_, idle_loop);
  StepFor(0.1);
  StepFor(idle_loop, idle, 0.1);
  const mjModel& model = cell_->model();
  for (int i = 0; i < model.nq; ++i) {
    ASSERT_EQ(loop_.data()->qpos[i], idle_loop.data()->qpos[i]) << "qpos " << i;
  }
}

TEST_F(RobotCommandsTest, AVelocityCommandMovesItsJointAndDisabledBaxterRefuses) {
  const double before = Position("left_e1");
  commands_.OnLimb(0, Velocity("left_e1", 0.3));
  StepFor(0.15);  // within the command timeout (0.2 s)
  EXPECT_GT(Position("left_e1") - before, 0.01);
  EXPECT_EQ(commands_.accepted(), 1);

  commands_.OnEnable({false});
  commands_.OnLimb(0, Velocity("left_e1", 0.3));
  commands_.OnGripper(0, {config_.baxter.gripper_id, "grip", "", "test", 1});
  EXPECT_EQ(commands_.rejected(), 2);
  commands_.OnEnable({true});
  commands_.OnLimb(0, Velocity("left_e1", 0.3));
  EXPECT_EQ(commands_.accepted(), 4);  // the command, both enables, the command again
}

TEST_F(RobotCommandsTest, GripperCommandsEchoIntoItsStatus) {
  commands_.OnGripper(1, {config_.baxter.gripper_id, "grip", "", "bridge", 7});
  EXPECT_TRUE(commands_.gripper_status(1).closing);
  EXPECT_EQ(commands_.gripper_status(1).last.command, "grip");
  EXPECT_EQ(commands_.gripper_status(1).last.command_sender, "bridge");
  EXPECT_EQ(commands_.gripper_status(1).last.command_sequence, 7u);
  EXPECT_FALSE(commands_.gripper_status(0).closing);
  commands_.OnGripper(1, {config_.baxter.gripper_id, "go", R"({"position": 100})", "bridge", 8});
  EXPECT_FALSE(commands_.gripper_status(1).closing);
  EXPECT_EQ(commands_.accepted(), 2);
  commands_.OnGripper(1, {config_.baxter.gripper_id + 1, "grip", "", "bridge", 9});  // wrong id
  commands_.OnGripper(1, {config_.baxter.gripper_id, "go", R"({"position": 101})", "b", 10});
  commands_.OnGripper(1, {config_.baxter.gripper_id, "squeeze", "", "bridge", 11});
  EXPECT_EQ(commands_.rejected(), 3);
  EXPECT_EQ(commands_.gripper(1).robot_names.size(), 2u);
}

TEST_F(RobotCommandsTest, BricsValuesOfAnotherUnitAreDroppedOneByOne) {
  JointVelocitiesMsg m;
  m.velocities = {{0.0, "arm_joint_1", config_.youbot.velocity_unit, 0.2},
                  {0.0, "arm_joint_2", "rad", 0.2}};  // a position unit on a velocity
  commands_.OnArmVelocities(m);
  EXPECT_EQ(commands_.accepted(), 1);
  EXPECT_EQ(commands_.rejected(), 1);
  JointPositionsMsg unknown;
  unknown.positions = {{0.0, "arm_joint_1", "rad", 0.5}, {0.0, "arm_joint_9", "rad", 0.5}};
  commands_.OnArmPositions(unknown);  // an unknown joint rejects the whole message
  EXPECT_EQ(commands_.accepted(), 1);
  EXPECT_EQ(commands_.rejected(), 2);
}

TEST_F(RobotCommandsTest, CmdVelMovesTheBase) {
  const PlanarBase& base = commands_.base_joints();
  const mjData& d = *loop_.data();
  const double x = d.qpos[base.x_qpos], y = d.qpos[base.y_qpos];
  commands_.OnTwist({{0.2, 0.0, 0.0}, {0.0, 0.0, 0.0}});
  StepFor(0.15);
  EXPECT_GT(std::hypot(d.qpos[base.x_qpos] - x, d.qpos[base.y_qpos] - y), 0.005);
  EXPECT_EQ(commands_.accepted(), 1);
}

TEST_F(RobotCommandsTest, AMappingToAJointOfAnotherRobotNamesTheKey) {
  BridgeConfig config = config_;
  config.baxter.joints[0].twin = "arm_joint_1";  // a youBot joint
  config.baxter.joints[0].line = 42;
  twin::PhysicsLoop loop(*cell_, 1.0 / config.control_rate);
  try {
    RobotCommands commands(*cell_, config, loop);
    FAIL() << "accepted a Baxter mapping to a youBot joint";
  } catch (const BridgeConfigError& error) {
    EXPECT_NE(std::string(error.what()).find(":42: baxter.joints.arm_joint_1"), std::string::npos)
        << error.what();
  }
}

}  // namespace
}  // namespace conchrc::bridge
