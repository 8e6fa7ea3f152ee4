#include "twin/urdf_to_mjcf.h"

#include <gtest/gtest.h>

#include <cmath>
#include <string>

#include "tests/mujoco_fixture.h"
#include "twin/mujoco_handles.h"

namespace conchrc::twin {
namespace {

using UrdfToMjcfTest = testing::MujocoTest;

// A holonomic base (two virtual links) carrying a one-joint arm with a rotated inertial frame.
constexpr const char* kRobot = R"(<?xml version="1.0"?>
<robot name="rover">
  <link name="footprint"/>
  <link name="x_link"/>
  <link name="y_link"/>
  <link name="body">
    <inertial><origin xyz="0 0 0.05"/><mass value="10"/>
      <inertia ixx="0.1" ixy="0" ixz="0" iyy="0.2" iyz="0" izz="0.3"/></inertial>
    <visual><geometry><box size="0.4 0.2 0.1"/></geometry>
      <material name="orange"><color rgba="1 0.5 0 1"/></material></visual>
    <collision><geometry><box size="0.4 0.2 0.1"/></geometry></collision>
  </link>
  <link name="arm">
    <inertial><origin xyz="0 0 0.1" rpy="0 0 1.5707963267948966"/><mass value="1"/>
      <inertia ixx="0.01" ixy="0" ixz="0" iyy="0.02" iyz="0" izz="0.03"/></inertial>
    <collision><origin xyz="0 0 0.1"/><geometry><cylinder radius="0.02" length="0.2"/></geometry>
    </collision>
  </link>
  <link name="tip"/>
  <joint name="base_x" type="prismatic"><parent link="footprint"/><child link="x_link"/>
    <axis xyz="1 0 0"/><limit lower="-10" upper="10" effort="0" velocity="1"/></joint>
  <joint name="base_y" type="prismatic"><parent link="x_link"/><child link="y_link"/>
    <axis xyz="0 1 0"/><limit lower="-10" upper="10" effort="0" velocity="1"/></joint>
  <joint name="base_theta" type="continuous"><parent link="y_link"/><child link="body"/>
    <origin xyz="0 0 0.08"/><axis xyz="0 0 1"/></joint>
  <joint name="shoulder" type="revolute"><parent link="body"/><child link="arm"/>
    <origin xyz="0.1 0 0.05" rpy="0 0 0.5"/><axis xyz="0 1 0"/>
    <limit lower="-1" upper="2" effort="5" velocity="1.5"/><dynamics damping="0.7"/></joint>
  <joint name="tip_joint" type="fixed"><parent link="arm"/><child link="tip"/>
    <origin xyz="0 0 0.2"/></joint>
</robot>)";

std::string Wrap(const ConvertedRobot& robot) {
  return "<mujoco><worldbody>" + robot.body_xml + "</worldbody><contact>" + robot.contact_xml +
         "</contact></mujoco>";
}

TEST_F(UrdfToMjcfTest, MergesVirtualLinksIntoOneBodyWithSeveralJoints) {
  const ConvertedRobot robot = ConvertUrdfString(kRobot, "rover.urdf", {});
  MjModelPtr model = LoadModelFromString(Wrap(robot));
  const int body = mj_name2id(model.get(), mjOBJ_BODY, "body");
  ASSERT_GE(body, 0);
  EXPECT_EQ(mj_name2id(model.get(), mjOBJ_BODY, "x_link"), -1);
  EXPECT_EQ(model->body_jntnum[body], 3);
  EXPECT_EQ(model->jnt_type[mj_name2id(model.get(), mjOBJ_JOINT, "base_x")], mjJNT_SLIDE);
  EXPECT_EQ(model->jnt_type[mj_name2id(model.get(), mjOBJ_JOINT, "base_theta")], mjJNT_HINGE);
  ASSERT_EQ(robot.joints.size(), 4u);
  EXPECT_EQ(robot.joints[3].name, "shoulder");
  EXPECT_DOUBLE_EQ(robot.joints[3].upper, 2.0);
  EXPECT_DOUBLE_EQ(robot.joints[3].damping, 0.7);
  EXPECT_DOUBLE_EQ(robot.total_mass, 11.0);
}

TEST_F(UrdfToMjcfTest, MergedChainMovesLikeTheUrdfChain) {
  const ConvertedRobot robot = ConvertUrdfString(kRobot, "rover.urdf", {});
  MjModelPtr model = LoadModelFromString(Wrap(robot));
  MjDataPtr data = MakeData(*model);
  // Drive x, y and theta; the tip frame must be where the URDF chain puts it.
  const double x = 0.7, y = -0.4, theta = 0.9, shoulder = 0.3;
  data->qpos[model->jnt_qposadr[mj_name2id(model.get(), mjOBJ_JOINT, "base_x")]] = x;
  data->qpos[model->jnt_qposadr[mj_name2id(model.get(), mjOBJ_JOINT, "base_y")]] = y;
  data->qpos[model->jnt_qposadr[mj_name2id(model.get(), mjOBJ_JOINT, "base_theta")]] = theta;
  data->qpos[model->jnt_qposadr[mj_name2id(model.get(), mjOBJ_JOINT, "shoulder")]] = shoulder;
  mj_forward(model.get(), data.get());
  const Eigen::Isometry3d base =
      Eigen::Translation3d(x, y, 0.08) * Eigen::AngleAxisd(theta, Eigen::Vector3d::UnitZ());
  const Eigen::Isometry3d arm = base * Eigen::Translation3d(0.1, 0, 0.05) *
                                Eigen::AngleAxisd(0.5, Eigen::Vector3d::UnitZ()) *
                                Eigen::AngleAxisd(shoulder, Eigen::Vector3d::UnitY());
  const Eigen::Vector3d tip = arm * Eigen::Vector3d(0, 0, 0.2);
  const int tip_body = mj_name2id(model.get(), mjOBJ_BODY, "tip");
  for (int i = 0; i < 3; ++i) EXPECT_NEAR(data->xpos[3 * tip_body + i], tip[i], 1e-9);
}

TEST_F(UrdfToMjcfTest, InertiaIsRotatedIntoTheBodyFrame) {
  const ConvertedRobot robot = ConvertUrdfString(kRobot, "rover.urdf", {});
  MjModelPtr model = LoadModelFromString(Wrap(robot));
  const int arm = mj_name2id(model.get(), mjOBJ_BODY, "arm");
  EXPECT_NEAR(model->body_mass[arm], 1.0, 1e-12);
  // Principal moments are preserved whatever frame MuJoCo diagonalises in.
  double moments[3] = {model->body_inertia[3 * arm], model->body_inertia[3 * arm + 1],
                       model->body_inertia[3 * arm + 2]};
  std::sort(moments, moments + 3);
  EXPECT_NEAR(moments[0], 0.01, 1e-9);
  EXPECT_NEAR(moments[1], 0.02, 1e-9);
  EXPECT_NEAR(moments[2], 0.03, 1e-9);
}

TEST_F(UrdfToMjcfTest, IdenticalVisualAndCollisionBecomeOneColouredGeom) {
  const ConvertedRobot robot = ConvertUrdfString(kRobot, "rover.urdf", {});
  MjModelPtr model = LoadModelFromString(Wrap(robot));
  const int body = mj_name2id(model.get(), mjOBJ_BODY, "body");
  EXPECT_EQ(model->body_geomnum[body], 1);
  const int geom = model->body_geomadr[body];
  EXPECT_FLOAT_EQ(model->geom_rgba[4 * geom + 1], 0.5f);
  EXPECT_EQ(model->geom_contype[geom], 2);
}

TEST(UrdfToMjcfErrorsTest, BadInputNamesTheFile) {
  EXPECT_THROW(ConvertUrdfFile("/nonexistent/robot.urdf", {}), UrdfError);
  try {
    ConvertUrdfString(
        "<robot name='r'><link name='a'/><joint name='j' type='revolute'>"
        "<parent link='a'/><child link='missing'/></joint></robot>",
        "broken.urdf", {});
    FAIL();
  } catch (const std::invalid_argument& error) {
    EXPECT_NE(std::string(error.what()).find("broken.urdf"), std::string::npos) << error.what();
  }
  try {
    ConvertUrdfString(
        "<robot name='r'><link name='a'><visual><geometry><mesh filename='x.stl'/>"
        "</geometry></visual></link></robot>",
        "mesh.urdf", {});
    FAIL();
  } catch (const UrdfError& error) {
    EXPECT_NE(std::string(error.what()).find("primitive geometry"), std::string::npos);
  }
}

}  // namespace
}  // namespace conchrc::twin
