// Averaging the observations of poses at rest (perception/static_pose_filter.h).
#include "perception/static_pose_filter.h"

#include <gtest/gtest.h>

#include <cmath>
#include <random>
#include <vector>

#include "perception/scene_perception.h"

namespace conchrc::perception {
namespace {

PoseObservation Fresh(const Eigen::Vector3d& position,
                      const Eigen::Quaterniond& orientation = Eigen::Quaterniond::Identity()) {
  PoseObservation seen;
  seen.pose.position = position;
  seen.pose.orientation = orientation;
  seen.valid = seen.fresh = true;
  seen.age_s = 0.0;
  return seen;
}

TEST(StaticPoseFilterTest, AveragingAPoseAtRestShrinksTheNoiseBySqrtOfTheWindow) {
  const Eigen::Vector3d truth(0.8, 0.1, 0.8);
  ScenePerceptionConfig noise;
  noise.position_std_m = 0.005;  // issue 20's depth camera
  ScenePerception scene(1, noise, 7);
  StaticPoseFilter filter(1, {.window = 30, .gate_m = NoiseGate(0.005)});
  double raw = 0.0, filtered = 0.0;
  int counted = 0;
  const Pose pose{truth, Eigen::Quaterniond::Identity()};
  for (int k = 0; k < 3000; ++k) {
    const auto seen = scene.Observe(std::span<const Pose>(&pose, 1), k / 120.0);
    filter.Update(seen);
    if (k < 30) continue;  // the window filled
    raw += (seen[0].pose.position - truth).squaredNorm();
    filtered += (filter.pose(0).position - truth).squaredNorm();
    ++counted;
  }
  raw = std::sqrt(raw / counted);
  filtered = std::sqrt(filtered / counted);
  EXPECT_NEAR(raw, 0.005 * std::sqrt(3.0), 0.0005);
  // 1 / sqrt(30) = 0.18 for the mean of 30
  EXPECT_LT(filtered, 0.25 * raw) << "raw " << raw << " m, filtered " << filtered << " m";
  EXPECT_EQ(filter.samples(0), 30);
  // the noise never restarted the mean: 5 sd + 2 mm is beyond every draw of 3000
}

TEST(StaticPoseFilterTest, AMoveBeyondTheGateRestartsTheMean) {
  StaticPoseFilter filter(2, {.window = 10, .gate_m = 0.01});
  const Eigen::Vector3d a(0, 0, 0), b(0.5, 0, 0);
  for (int k = 0; k < 10; ++k) {
    const std::vector<PoseObservation> seen = {Fresh(a + Eigen::Vector3d(0.001 * (k % 2), 0, 0)),
                                               Fresh(b)};
    filter.Update(seen);
  }
  EXPECT_NEAR(filter.pose(0).position.x(), 0.0005, 1e-4);
  EXPECT_EQ(filter.samples(0), 10);
  // object 0 put down 5 cm away: the mean starts again there, not dragged by the old samples
  const std::vector<PoseObservation> moved = {Fresh(Eigen::Vector3d(0.05, 0, 0)), Fresh(b)};
  filter.Update(moved);
  EXPECT_EQ(filter.samples(0), 1);
  EXPECT_DOUBLE_EQ(filter.pose(0).position.x(), 0.05);
  EXPECT_DOUBLE_EQ(filter.pose(1).position.x(), 0.5);
}

TEST(StaticPoseFilterTest, APoseLoweredSlowlyIsKnownWhereItStandsOneWindowAfterItStopped) {
  // a hand lowering an object 2 cm in 40 samples (0.5 mm a sample, inside the 10 mm gate), then
  // still: the window lags while it moves and holds only the resting samples once full again
  StaticPoseFilter filter(1, {.window = 12, .gate_m = 0.01});
  for (int k = 0; k <= 40; ++k) {
    filter.Update(std::vector<PoseObservation>{Fresh(Eigen::Vector3d(0, 0, 0.02 - 0.0005 * k))});
  }
  EXPECT_GT(filter.pose(0).position.z(), 0.002);  // 5.5 samples behind
  for (int k = 0; k < 11; ++k) {
    filter.Update(std::vector<PoseObservation>{Fresh(Eigen::Vector3d::Zero())});
  }
  EXPECT_DOUBLE_EQ(filter.pose(0).position.z(), 0.0);
}

TEST(StaticPoseFilterTest, StaleOrNeverSeenObservationsChangeNothing) {
  StaticPoseFilter filter(1, {.window = 5, .gate_m = 0.01});
  PoseObservation never;
  filter.Update(std::vector<PoseObservation>{never});
  EXPECT_EQ(filter.samples(0), 0);
  filter.Update(std::vector<PoseObservation>{Fresh(Eigen::Vector3d(1, 2, 3))});
  PoseObservation dropped = Fresh(Eigen::Vector3d(1.004, 2, 3));
  dropped.fresh = false;  // a dropped sample repeats the last observation: not a new one
  filter.Update(std::vector<PoseObservation>{dropped});
  EXPECT_EQ(filter.samples(0), 1);
  EXPECT_DOUBLE_EQ(filter.pose(0).position.x(), 1.0);
}

TEST(StaticPoseFilterTest, AWindowOfOneIsTheLatestObservation) {
  StaticPoseFilter filter(1, {.window = 1, .gate_m = 1.0});
  const Eigen::Quaterniond turned(Eigen::AngleAxisd(0.3, Eigen::Vector3d::UnitZ()));
  filter.Update(std::vector<PoseObservation>{Fresh(Eigen::Vector3d(0, 0, 0))});
  filter.Update(std::vector<PoseObservation>{Fresh(Eigen::Vector3d(0.003, 0, 0), turned)});
  EXPECT_DOUBLE_EQ(filter.pose(0).position.x(), 0.003);
  EXPECT_NEAR(filter.pose(0).orientation.angularDistance(turned), 0.0, 1e-12);
}

TEST(StaticPoseFilterTest, OrientationsAreAveragedWhicheverSignTheQuaternionHas) {
  StaticPoseFilter filter(1, {.window = 2, .gate_m = 1.0});
  const Eigen::Quaterniond plus(Eigen::AngleAxisd(0.02, Eigen::Vector3d::UnitZ()));
  const Eigen::Quaterniond minus(Eigen::AngleAxisd(-0.02, Eigen::Vector3d::UnitZ()));
  filter.Update(std::vector<PoseObservation>{Fresh(Eigen::Vector3d::Zero(), plus)});
  // the same rotation as `minus`, written as its negative quaternion
  const Eigen::Quaterniond negated(-minus.w(), -minus.x(), -minus.y(), -minus.z());
  filter.Update(std::vector<PoseObservation>{Fresh(Eigen::Vector3d::Zero(), negated)});
  EXPECT_NEAR(filter.pose(0).orientation.angularDistance(Eigen::Quaterniond::Identity()), 0.0,
              1e-9);
}

TEST(StaticPoseFilterTest, BadSettingsAndSizesAreErrorsNamingWhatIsWrong) {
  try {
    StaticPoseFilter filter(1, {.window = 0, .gate_m = 0.01});
    ADD_FAILURE() << "window 0 accepted";
  } catch (const ScenePerceptionConfigError& e) {
    EXPECT_NE(std::string(e.what()).find("window"), std::string::npos) << e.what();
  }
  EXPECT_THROW(StaticPoseFilter(1, {.window = 3, .gate_m = 0.0}), ScenePerceptionConfigError);
  EXPECT_THROW(StaticPoseFilter(1, {.window = 3, .gate_m = std::nan("")}),
               ScenePerceptionConfigError);
  StaticPoseFilter filter(2, {.window = 3, .gate_m = 0.01});
  EXPECT_THROW(filter.Update(std::vector<PoseObservation>(1)), std::invalid_argument);
  EXPECT_THROW(filter.pose(2), std::out_of_range);
  EXPECT_DOUBLE_EQ(NoiseGate(0.0), 0.002);
  EXPECT_DOUBLE_EQ(NoiseGate(0.005), 0.027);
}

}  // namespace
}  // namespace conchrc::perception
