#include "control/site_kinematics.h"

#include <gtest/gtest.h>

#include <Eigen/Geometry>
#include <algorithm>
#include <random>
#include <vector>

#include "control/servo_group.h"
#include "tests/control/test_models.h"
#include "tests/mujoco_fixture.h"
#include "twin/mujoco_handles.h"

namespace conchrc::control {
namespace {

using SiteKinematicsTest = conchrc::testing::MujocoTest;

// Central differences of the site pose against GetSiteJacobian at random configurations.
template <size_t N>
void CheckJacobian(const char* mjcf, const std::array<std::string, N>& actuators, uint64_t seed) {
  auto model = twin::LoadModelFromString(mjcf);
  auto data = twin::MakeData(*model);
  ServoGroup group;
  group.Resolve(*model, actuators, "test");
  const int site = mj_name2id(model.get(), mjOBJ_SITE, "ee");
  ASSERT_GE(site, 0);
  std::vector<mjtNum> jacp(static_cast<size_t>(3 * model->nv));
  std::vector<mjtNum> jacr(static_cast<size_t>(3 * model->nv));
  std::mt19937_64 rng(seed);
  for (int trial = 0; trial < 5; ++trial) {
    for (int i = 0; i < group.size(); ++i) {
      std::uniform_real_distribution<double> uniform(group.lower(i), group.upper(i));
      data->qpos[group.qpos_address(i)] = uniform(rng);
    }
    mj_kinematics(model.get(), data.get());
    mj_comPos(model.get(), data.get());
    SiteJacobian jacobian;
    GetSiteJacobian(*model, *data, site, group, jacp, jacr, &jacobian);
    ASSERT_EQ(jacobian.cols(), group.size());
    constexpr double kStep = 1e-6;
    for (int i = 0; i < group.size(); ++i) {
      const int adr = group.qpos_address(i);
      const double q0 = data->qpos[adr];
      data->qpos[adr] = q0 + kStep;
      mj_kinematics(model.get(), data.get());
      const SitePose plus = GetSitePose(*data, site);
      data->qpos[adr] = q0 - kStep;
      mj_kinematics(model.get(), data.get());
      const SitePose minus = GetSitePose(*data, site);
      data->qpos[adr] = q0;
      const Eigen::Vector3d linear = (plus.position - minus.position) / (2 * kStep);
      const Eigen::Vector3d angular = RotationError(plus.rotation, minus.rotation) / (2 * kStep);
      EXPECT_LT((linear - jacobian.col(i).head<3>()).norm(), 1e-6) << "joint " << i;
      EXPECT_LT((angular - jacobian.col(i).tail<3>()).norm(), 1e-6) << "joint " << i;
    }
  }
}

TEST_F(SiteKinematicsTest, BaxterArmJacobianMatchesFiniteDifferences) {
  CheckJacobian(control::testing::kBaxterArmMjcf, control::testing::kBaxterActuators, 11);
}

TEST_F(SiteKinematicsTest, YoubotArmJacobianMatchesFiniteDifferences) {
  CheckJacobian(control::testing::kYoubotArmMjcf, control::testing::kYoubotActuators, 12);
}

TEST(RotationError, InvertsRotationFromVector) {
  std::mt19937_64 rng(3);
  std::uniform_real_distribution<double> uniform(-1.0, 1.0);
  for (int trial = 0; trial < 50; ++trial) {
    const Eigen::Vector3d axis = Eigen::Vector3d(uniform(rng), uniform(rng), uniform(rng));
    const Eigen::Vector3d w = axis.normalized() * 3.0 * std::abs(uniform(rng));
    const Eigen::Matrix3d from =
        Eigen::Quaterniond(uniform(rng), uniform(rng), uniform(rng), uniform(rng))
            .normalized()
            .toRotationMatrix();
    const Eigen::Matrix3d to = RotationFromVector(w) * from;
    EXPECT_LT((RotationError(to, from) - w).norm(), 1e-9);
  }
}

}  // namespace
}  // namespace conchrc::control
