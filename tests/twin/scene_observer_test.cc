#include "twin/scene_observer.h"

#include <gtest/gtest.h>

#include <limits>
#include <string>

#include "tests/mujoco_fixture.h"
#include "twin/mujoco_handles.h"

namespace conchrc::twin {
namespace {

constexpr char kModel[] = R"(
<mujoco>
  <compiler angle="radian"/>
  <worldbody>
    <body name="box" pos="0.4 -0.7 0.1" euler="0 0 0.5">
      <geom type="box" size="0.1 0.1 0.1"/>
    </body>
    <body name="object_0" pos="1 2 0.05">
      <freejoint/>
      <geom type="cylinder" size="0.02 0.05"/>
    </body>
  </worldbody>
</mujoco>)";

class SceneObserverTest : public testing::MujocoTest {};

TEST_F(SceneObserverTest, ReadsTheBodiesWorldPosesAndPassesThemThroughScenePerception) {
  const MjModelPtr model = LoadModelFromString(kModel);
  const MjDataPtr data = MakeData(*model);
  data->qpos[0] = 1.5;  // move the free object
  data->qpos[3] = std::cos(0.2);
  data->qpos[6] = std::sin(0.2);  // 0.4 rad about z
  mj_forward(model.get(), data.get());

  SceneObserver exact(*model, {"object_0", "box"}, perception::ScenePerceptionConfig{}, 1);
  const auto seen = exact.Observe(*data, 0.0);
  ASSERT_EQ(seen.size(), 2u);
  EXPECT_EQ(exact.index("box"), 1);
  EXPECT_EQ(exact.index("nothing"), -1);
  EXPECT_TRUE(seen[0].pose.position.isApprox(Eigen::Vector3d(1.5, 2, 0.05)));
  EXPECT_NEAR(seen[0].pose.orientation.angularDistance(
                  Eigen::Quaterniond(Eigen::AngleAxisd(0.4, Eigen::Vector3d::UnitZ()))),
              0.0, 1e-9);
  EXPECT_TRUE(seen[1].pose.position.isApprox(Eigen::Vector3d(0.4, -0.7, 0.1)));
  EXPECT_NEAR(seen[1].pose.orientation.angularDistance(
                  Eigen::Quaterniond(Eigen::AngleAxisd(0.5, Eigen::Vector3d::UnitZ()))),
              0.0, 1e-9);

  perception::ScenePerceptionConfig noisy;
  noisy.position_std_m = 0.01;
  SceneObserver observer(*model, {"object_0"}, noisy, 5);
  const auto sample = observer.Observe(*data, 0.0);
  const double error = (sample[0].pose.position - Eigen::Vector3d(1.5, 2, 0.05)).norm();
  EXPECT_GT(error, 0.0);
  EXPECT_LT(error, 0.1);  // 10 std: never with this seed
}

TEST_F(SceneObserverTest, UnknownBodyOrBadConfigIsBadInputNamingIt) {
  const MjModelPtr model = LoadModelFromString(kModel);
  try {
    SceneObserver observer(*model, {"box", "youbot"}, perception::ScenePerceptionConfig{}, 1);
    ADD_FAILURE() << "no throw";
  } catch (const std::invalid_argument& error) {
    EXPECT_NE(std::string(error.what()).find("youbot"), std::string::npos) << error.what();
  }
  perception::ScenePerceptionConfig bad;
  bad.drop_probability = 2.0;
  EXPECT_THROW(SceneObserver(*model, {"box"}, bad, 1), perception::ScenePerceptionConfigError);
}

// A free body gliding at 1 m/s along x without gravity: its true x at any time is that time.
constexpr char kGlidingModel[] = R"(
<mujoco>
  <option timestep="0.002" gravity="0 0 0"/>
  <worldbody>
    <body name="puck" pos="0 0 1">
      <freejoint/>
      <geom type="sphere" size="0.02"/>
    </body>
  </worldbody>
</mujoco>)";

TEST_F(SceneObserverTest, PollSamplesAtTheRateStampedWithTheTimeOfTheKinematics) {
  const MjModelPtr model = LoadModelFromString(kGlidingModel);
  const MjDataPtr data = MakeData(*model);
  data->qvel[0] = 1.0;
  SceneObserver observer(*model, {"puck"}, perception::ScenePerceptionConfig{}, 1, 120.0);
  EXPECT_DOUBLE_EQ(observer.rate_hz(), 120.0);
  int samples = 0;
  double last_stamp = -1.0;
  for (int step = 0; step < 500; ++step) {  // 1 s of simulated time
    mj_step(model.get(), data.get());
    if (!observer.Poll(*data)) continue;
    const perception::PoseObservation& seen = observer.observations()[0];
    // the k-th sample at the first step at or after k / 120 s
    const double due = samples / 120.0;
    EXPECT_GE(seen.stamp_s, due - 1e-9) << "sample " << samples;
    EXPECT_LT(seen.stamp_s, due + model->opt.timestep) << "sample " << samples;
    // after mj_step the kinematics are one step old: the stamp is their time
    EXPECT_NEAR(seen.pose.position.x(), seen.stamp_s, 1e-9) << "sample " << samples;
    EXPECT_GT(seen.stamp_s, last_stamp);
    last_stamp = seen.stamp_s;
    ++samples;
  }
  // the kinematics' times run 0 .. 0.998 s: samples 0/120 .. 119/120
  EXPECT_EQ(samples, 120);

  // a caller that skipped 50 ms of steps gets one sample, not a burst
  for (int step = 0; step < 25; ++step) mj_step(model.get(), data.get());
  EXPECT_TRUE(observer.Poll(*data));
  EXPECT_FALSE(observer.Poll(*data));  // the other missed samples are not delivered late
}

TEST_F(SceneObserverTest, RateNotPositiveOrAboveThePhysicsRateIsBadInputNamingIt) {
  const MjModelPtr model = LoadModelFromString(kGlidingModel);  // 500 Hz physics
  for (const double rate : {0.0, -10.0, 501.0, std::numeric_limits<double>::quiet_NaN()}) {
    try {
      SceneObserver observer(*model, {"puck"}, perception::ScenePerceptionConfig{}, 1, rate);
      ADD_FAILURE() << "no throw for " << rate;
    } catch (const perception::ScenePerceptionConfigError& error) {
      EXPECT_NE(std::string(error.what()).find("rate_hz"), std::string::npos) << error.what();
    }
  }
  EXPECT_NO_THROW(SceneObserver(*model, {"puck"}, perception::ScenePerceptionConfig{}, 1, 500.0));
}

}  // namespace
}  // namespace conchrc::twin
