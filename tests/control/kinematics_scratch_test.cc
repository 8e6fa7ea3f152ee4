// One KinematicsScratch shared by controllers that never use it at once: arms sharing it move
// exactly as with scratches of their own, and the twin's execution manager, its three arms and
// a predictor's tiers run on one.
#include "control/kinematics_scratch.h"

#include <gtest/gtest.h>

#include <memory>
#include <random>
#include <vector>

#include "control/controller_manager.h"
#include "control/predictor.h"
#include "control/resolved_rate.h"
#include "control/site_kinematics.h"
#include "tests/control/cell_fixture.h"
#include "tests/control/test_models.h"
#include "tests/mujoco_fixture.h"
#include "twin/mujoco_handles.h"

namespace conchrc::control {
namespace {

using testing::kBaxterActuators;
using testing::kBaxterArmMjcf;
using testing::kYoubotArmMjcf;
using KinematicsScratchTest = conchrc::testing::MujocoTest;

constexpr double kControlPeriod = 0.004;

// One arm on data of its own, driven to pose goals; the arm's scratch is `scratch` if given.
struct ArmWorld {
  ArmWorld(const mjModel& model, std::shared_ptr<KinematicsScratch> scratch)
      : data(twin::MakeData(model, 0)), manager(model, kControlPeriod) {
    ArmControllerConfig config;
    config.actuators.assign(kBaxterActuators.begin(), kBaxterActuators.end());
    config.site = "ee";
    auto controller = std::make_unique<ArmController>(config);
    if (scratch) controller->ShareScratch(std::move(scratch));
    arm = &manager.Add(std::move(controller), model, *data);
  }
  // A reachable goal: the site's pose at a random configuration near home.
  void SetRandomGoal(const mjModel& model, std::mt19937_64* rng) {
    const twin::MjDataPtr probe = twin::MakeData(model, 0);
    const ServoGroup& group = arm->group();
    for (int i = 0; i < group.size(); ++i) {
      probe->qpos[group.qpos_address(i)] += std::uniform_real_distribution<double>(-0.4, 0.4)(*rng);
    }
    mj_kinematics(&model, probe.get());
    const SitePose goal = GetSitePose(*probe, arm->site());
    arm->SetPoseGoal(goal.position, goal.rotation, PoseMotion::kJointInterpolated);
  }
  void Step(const mjModel& model) {
    manager.UpdateIfDue(model, data.get());
    mj_step(&model, data.get());
  }
  twin::MjDataPtr data;
  ControllerManager manager;
  ArmController* arm = nullptr;
};

TEST_F(KinematicsScratchTest, FitsModelsOfItsLayoutOnly) {
  const twin::MjModelPtr baxter = twin::LoadModelFromString(kBaxterArmMjcf);
  const twin::MjModelPtr youbot = twin::LoadModelFromString(kYoubotArmMjcf);
  KinematicsScratch scratch(*baxter);
  ASSERT_NE(scratch.data(), nullptr);
  EXPECT_TRUE(scratch.Fits(*baxter));
  const twin::MjModelPtr copy(mj_copyModel(nullptr, baxter.get()));
  EXPECT_TRUE(scratch.Fits(*copy));
  EXPECT_FALSE(scratch.Fits(*youbot));
}

TEST_F(KinematicsScratchTest, HoldsNoConstraintRowsAndComputesKinematicsAsFullData) {
  const twin::MjModelPtr model = twin::LoadModelFromString(kBaxterArmMjcf);
  KinematicsScratch scratch(*model);
  const twin::MjDataPtr full = twin::MakeData(*model);
  EXPECT_LT(scratch.data()->nbuffer, full->nbuffer);
  std::mt19937_64 rng(5);
  for (int i = 0; i < model->nq; ++i) {
    full->qpos[i] = scratch.data()->qpos[i] =
        std::uniform_real_distribution<double>(-0.5, 0.5)(rng);
  }
  for (mjData* d : {scratch.data(), full.get()}) {
    mj_kinematics(model.get(), d);
    mj_comPos(model.get(), d);
  }
  const int site = mj_name2id(model.get(), mjOBJ_SITE, "ee");
  ASSERT_GE(site, 0);
  std::vector<mjtNum> jacp(3 * model->nv), jacr(3 * model->nv), full_jacp = jacp, full_jacr = jacr;
  mj_jacSite(model.get(), scratch.data(), jacp.data(), jacr.data(), site);
  mj_jacSite(model.get(), full.get(), full_jacp.data(), full_jacr.data(), site);
  EXPECT_EQ(jacp, full_jacp);
  EXPECT_EQ(jacr, full_jacr);
  for (int i = 0; i < 3; ++i) {
    EXPECT_EQ(scratch.data()->site_xpos[3 * site + i], full->site_xpos[3 * site + i]);
  }
  for (int i = 0; i < 9; ++i) {
    EXPECT_EQ(scratch.data()->site_xmat[9 * site + i], full->site_xmat[9 * site + i]);
  }
}

TEST_F(KinematicsScratchTest, ArmsSharingOneScratchMoveExactlyAsWithTheirOwn) {
  const twin::MjModelPtr model = twin::LoadModelFromString(kBaxterArmMjcf);
  // alone, with a scratch of its own
  ArmWorld alone(*model, nullptr);
  // beside another arm on another world, both solving their inverse kinematics on one scratch
  // at the same ticks, with different goals (so the other leaves its own iterate there)
  auto shared = std::make_shared<KinematicsScratch>(*model);
  ArmWorld first(*model, shared), second(*model, shared);
  std::mt19937_64 rng_alone(3), rng_first(3), rng_other(11);
  constexpr int kGoals = 3, kStepsPerGoal = 750;  // 1.5 s each: mostly in motion
  for (int g = 0; g < kGoals; ++g) {
    alone.SetRandomGoal(*model, &rng_alone);
    first.SetRandomGoal(*model, &rng_first);
    second.SetRandomGoal(*model, &rng_other);
    for (int s = 0; s < kStepsPerGoal; ++s) {
      alone.Step(*model);
      first.Step(*model);
      second.Step(*model);
    }
  }
  for (int i = 0; i < model->nq; ++i) {
    EXPECT_EQ(first.data->qpos[i], alone.data->qpos[i]) << "qpos " << i;
    EXPECT_NE(second.data->qpos[i], alone.data->qpos[i]) << "qpos " << i << " (other goals)";
  }
  for (int i = 0; i < model->nu; ++i) {
    EXPECT_EQ(first.data->ctrl[i], alone.data->ctrl[i]) << "ctrl " << i;
  }
}

TEST_F(KinematicsScratchTest, TheTwinsArmsAndAPredictorsTiersShareOneScratch) {
  testing::Twin twin(testing::SharedCell(0.02));
  const std::shared_ptr<KinematicsScratch> scratch = twin.manager->kinematics_scratch();
  ASSERT_NE(scratch, nullptr);
  // the test's copy, the manager and its three arms
  EXPECT_EQ(scratch.use_count(), 5);
  PredictorConfig config;
  config.gravity_compensated_dofs = twin.cell.gravity_compensated_dofs();
  config.execution.names = twin.cell.controller_names();
  Predictor shared(*twin.model, *twin.loop.data(), config, scratch);
  // + the predictor, and each kinematic tier's manager and three arms
  EXPECT_EQ(scratch.use_count(), 5 + 1 + 2 * 4);

  // a prediction on the shared scratch is the one on a scratch of its own
  Predictor own(*twin.model, *twin.loop.data(), config);
  const ActionRequest approach{ActionKind::kApproach, Target::kObject, 0};
  const Prediction a =
      own.Predict(*twin.model, *twin.loop.data(), *twin.manager, Agent::kBaxterRight, approach);
  const Prediction b =
      shared.Predict(*twin.model, *twin.loop.data(), *twin.manager, Agent::kBaxterRight, approach);
  ASSERT_TRUE(a.accepted);
  EXPECT_TRUE(a.finished);
  EXPECT_EQ(b.accepted, a.accepted);
  EXPECT_EQ(b.finished, a.finished);
  EXPECT_EQ(b.result, a.result);
  EXPECT_EQ(b.duration, a.duration);
  EXPECT_EQ(b.steps, a.steps);
}

}  // namespace
}  // namespace conchrc::control
