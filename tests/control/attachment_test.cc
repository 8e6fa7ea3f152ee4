// Attach/Detach through a weld's eq_data: a welded object follows its holder without jumping,
// and falls once released. Inline model: a holder on three joints (slide x, slide z, hinge y)
// driven by position servos, and a free box hovering beside it with gravity on.
#include "control/attachment.h"

#include <gtest/gtest.h>
#include <mujoco/mujoco.h>

#include <Eigen/Core>
#include <Eigen/Geometry>
#include <algorithm>

#include "tests/mujoco_fixture.h"
#include "twin/mujoco_handles.h"

namespace conchrc::control {
namespace {

constexpr const char* kMjcf = R"(
<mujoco model="attach">
  <option timestep="0.002" gravity="0 0 -9.81"/>
  <worldbody>
    <body name="holder" pos="0 0 1" euler="0.3 0.2 0.5">
      <joint name="hx" type="slide" axis="1 0 0" damping="20"/>
      <joint name="hz" type="slide" axis="0 0 1" damping="20"/>
      <joint name="hr" type="hinge" axis="0 1 0" damping="5"/>
      <geom type="box" size="0.03 0.03 0.03" mass="1" contype="0" conaffinity="0"/>
    </body>
    <body name="object" pos="0.12 0.05 0.93" euler="0.1 -0.4 0.7">
      <freejoint/>
      <geom type="box" size="0.02 0.02 0.05" mass="0.1" contype="0" conaffinity="0"/>
    </body>
  </worldbody>
  <equality>
    <weld name="hold" body1="holder" body2="object" active="false"/>
    <connect name="not_a_weld" body1="holder" body2="object" anchor="0 0 0" active="false"/>
  </equality>
  <actuator>
    <position name="ax" joint="hx" kp="2000"/>
    <position name="az" joint="hz" kp="2000"/>
    <position name="ar" joint="hr" kp="200"/>
  </actuator>
</mujoco>
)";

using AttachmentTest = conchrc::testing::MujocoTest;

// The object's pose in the holder's frame: position (m) and orientation.
struct Relative {
  Eigen::Vector3d position;
  Eigen::Quaterniond rotation;
};

Relative RelativePose(const mjData& d, int holder, int object) {
  const Eigen::Map<const Eigen::Vector3d> p1(d.xpos + 3 * holder), p2(d.xpos + 3 * object);
  const Eigen::Quaterniond q1(d.xquat[4 * holder], d.xquat[4 * holder + 1], d.xquat[4 * holder + 2],
                              d.xquat[4 * holder + 3]);
  const Eigen::Quaterniond q2(d.xquat[4 * object], d.xquat[4 * object + 1], d.xquat[4 * object + 2],
                              d.xquat[4 * object + 3]);
  return {q1.conjugate() * (p2 - p1), q1.conjugate() * q2};
}

TEST_F(AttachmentTest, WeldedObjectFollowsHolderWithoutJumping) {
  auto model = twin::LoadModelFromString(kMjcf);
  auto data = twin::MakeData(*model);
  mj_forward(model.get(), data.get());
  const int weld = mj_name2id(model.get(), mjOBJ_EQUALITY, "hold");
  const int holder = mj_name2id(model.get(), mjOBJ_BODY, "holder");
  const int object = mj_name2id(model.get(), mjOBJ_BODY, "object");
  ASSERT_FALSE(IsAttached(*model, weld));

  const Relative before = RelativePose(*data, holder, object);
  const Eigen::Vector3d start(data->xpos + 3 * object);
  ASSERT_TRUE(Attach(model.get(), *data, weld));
  EXPECT_TRUE(IsAttached(*model, weld));
  EXPECT_DOUBLE_EQ(model->eq_data[mjNEQDATA * weld + kWeldTorqueScale], 1.0);

  // the first steps: the constraint is satisfied as it switches on, so the object does not
  // jump (gravity pulls it; the weld holds it in place relative to the holder)
  for (int i = 0; i < 50; ++i) mj_step(model.get(), data.get());
  EXPECT_LT((RelativePose(*data, holder, object).position - before.position).norm(), 1e-3);
  EXPECT_LT((Eigen::Vector3d(data->xpos + 3 * object) - start).norm(), 0.01);  // servo sag only

  // move and turn the holder at robot-like speeds (0.2 m/s, 0.5 rad/s, ramped): the object
  // keeps its relative pose
  double worst_position = 0, worst_angle = 0;
  for (int i = 0; i < 1500; ++i) {
    const double u = std::min(1.0, i / 750.0);
    const double s = u * u * (3 - 2 * u);  // smooth start and stop
    data->ctrl[0] = 0.3 * s;
    data->ctrl[1] = 0.2 * s;
    data->ctrl[2] = 0.8 * s;
    mj_step(model.get(), data.get());
    const Relative now = RelativePose(*data, holder, object);
    worst_position = std::max(worst_position, (now.position - before.position).norm());
    worst_angle = std::max(worst_angle, now.rotation.angularDistance(before.rotation));
  }
  EXPECT_GT(Eigen::Vector3d(data->xpos + 3 * holder).x(), 0.25);  // it really moved
  EXPECT_LT(worst_position, 5e-3);  // the weld is soft: mm under acceleration
  EXPECT_LT(worst_angle, 0.03);

  // released: the object falls away from the holder
  ASSERT_TRUE(Detach(model.get(), weld));
  EXPECT_FALSE(IsAttached(*model, weld));
  EXPECT_TRUE(Detach(model.get(), weld));  // safe twice
  const double z = data->xpos[3 * object + 2];
  for (int i = 0; i < 200; ++i) mj_step(model.get(), data.get());
  EXPECT_LT(data->xpos[3 * object + 2], z - 0.1);
}

TEST_F(AttachmentTest, ZeroRelativePoseWouldJump) {
  // The check above is sensitive: a weld switched on without the relative pose pulls the object
  // onto the holder's origin. Without gravity, so any motion is the weld's doing.
  auto model = twin::LoadModelFromString(kMjcf);
  mju_zero3(model->opt.gravity);
  auto data = twin::MakeData(*model);
  mj_forward(model.get(), data.get());
  const int weld = mj_name2id(model.get(), mjOBJ_EQUALITY, "hold");
  const int object = mj_name2id(model.get(), mjOBJ_BODY, "object");
  const Eigen::Vector3d start(data->xpos + 3 * object);
  mjtNum* eq = model->eq_data + mjNEQDATA * weld;
  for (int i = 0; i < mjNEQDATA; ++i) eq[i] = 0;
  eq[kWeldRelQuat] = 1;
  eq[kWeldTorqueScale] = 1;
  model->eq_active[weld] = 1;
  for (int i = 0; i < 200; ++i) mj_step(model.get(), data.get());
  EXPECT_GT((Eigen::Vector3d(data->xpos + 3 * object) - start).norm(), 0.05);
}

TEST_F(AttachmentTest, RejectsNonWeldsAndDetachesByObject) {
  auto model = twin::LoadModelFromString(kMjcf);
  auto data = twin::MakeData(*model);
  mj_forward(model.get(), data.get());
  const int connect = mj_name2id(model.get(), mjOBJ_EQUALITY, "not_a_weld");
  EXPECT_FALSE(Attach(model.get(), *data, connect));
  EXPECT_FALSE(Attach(model.get(), *data, -1));
  EXPECT_FALSE(Attach(model.get(), *data, model->neq));
  EXPECT_FALSE(Detach(model.get(), connect));
  EXPECT_EQ(model->eq_active[connect], 0);
  const int weld = mj_name2id(model.get(), mjOBJ_EQUALITY, "hold");
  const int object = mj_name2id(model.get(), mjOBJ_BODY, "object");
  ASSERT_TRUE(Attach(model.get(), *data, weld));
  EXPECT_EQ(DetachObject(model.get(), object), 1);
  EXPECT_FALSE(IsAttached(*model, weld));
  EXPECT_EQ(DetachObject(model.get(), object), 0);
}

}  // namespace
}  // namespace conchrc::control
