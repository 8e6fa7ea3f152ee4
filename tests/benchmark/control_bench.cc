// Controller benchmarks: efficiency and accuracy of reaching motions, and Update() cost.
//
// Efficiency = the simulated time a reaching motion takes until the controller reports done,
// divided by its kinematic lower bound under the paper's limits: for an arm the largest joint
// displacement between start and end over 0.6 rad/s (no joint can go faster, and every joint
// path is at least that long); for the base max(planar distance / 0.4 m/s, |yaw| / 0.3 rad/s).
// Accuracy = measured end-effector error when done. The models are the inline test models of
// tests/control/test_models.h (the cell's robots come from the twin).
#include <benchmark/benchmark.h>
#include <mujoco/mujoco.h>

#include <Eigen/Core>
#include <algorithm>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <memory>
#include <numbers>
#include <random>
#include <stdexcept>
#include <string>

#include "control/base_controller.h"
#include "control/controller_manager.h"
#include "control/gripper_controller.h"
#include "control/mujoco_ptr.h"
#include "control/resolved_rate.h"
#include "control/site_kinematics.h"
#include "tests/control/test_models.h"

namespace conchrc::control {
namespace {

using ModelPtr = MjModelPtr;
using DataPtr = MjDataPtr;

// Compiles MJCF text through a VFS (the benchmark links only conchrc::control).
ModelPtr Load(const std::string& mjcf) {
  auto vfs = std::make_unique<mjVFS>();
  mj_defaultVFS(vfs.get());
  mj_makeEmptyFileVFS(vfs.get(), "model.xml", static_cast<int>(mjcf.size()));
  const int index = mj_findFileVFS(vfs.get(), "model.xml");
  std::memcpy(vfs->filedata[index], mjcf.data(), mjcf.size());
  char error[1000] = "";
  ModelPtr model(mj_loadXML("model.xml", vfs.get(), error, sizeof(error)));
  mj_deleteVFS(vfs.get());
  if (!model) throw std::runtime_error(std::string("benchmark model: ") + error);
  return model;
}

DataPtr MakeData(const mjModel& model, int key) {
  DataPtr data(mj_makeData(&model));
  if (key >= 0) mj_resetDataKeyframe(&model, data.get(), key);
  mj_forward(&model, data.get());
  return data;
}

constexpr double kControlPeriod = 0.004;

struct Reach {
  double duration = 0.0;
  bool done = false;
  double joint_path = 0.0;  // integral of the largest joint speed (rad): time at full speed * limit
};

Reach RunToDone(ControllerManager* manager, const mjModel& model, mjData* data, double timeout) {
  const double start = data->time;
  double path = 0.0;
  while (data->time - start < timeout) {
    const bool ran = manager->UpdateIfDue(model, data);
    mj_step(&model, data);
    double fastest = 0.0;
    for (int i = 0; i < model.nv; ++i) fastest = std::max(fastest, std::abs(data->qvel[i]));
    path += fastest * model.opt.timestep;
    if (ran && manager->last_result(0).status != Status::kRunning) {
      return {data->time - start, manager->last_result(0).status == Status::kDone, path};
    }
  }
  return {data->time - start, false, path};
}

template <size_t N>
void ArmReaching(benchmark::State& state, const char* mjcf,
                 const std::array<std::string, N>& actuators, double spread, bool joint_goals) {
  const ModelPtr model = Load(mjcf);
  constexpr int kTargets = 20;
  double sum_ratio = 0.0, max_ratio = 0.0, max_position = 0.0, max_orientation = 0.0;
  double max_joint = 0.0;
  int failures = 0;
  for (auto _ : state) {
    DataPtr data = MakeData(*model, 0);
    DataPtr scratch = MakeData(*model, 0);
    ControllerManager manager(*model, kControlPeriod);
    ArmControllerConfig config;
    config.actuators.assign(actuators.begin(), actuators.end());
    config.site = "ee";
    auto& arm = manager.Add(std::make_unique<ArmController>(config), *model, *data);
    const ServoGroup& group = arm.group();
    std::mt19937_64 rng(1234);
    sum_ratio = max_ratio = max_position = max_orientation = max_joint = 0.0;
    failures = 0;
    for (int k = 0; k < kTargets; ++k) {
      Eigen::VectorXd goal(group.size()), start(group.size());
      for (int i = 0; i < group.size(); ++i) {
        const double home = model->key_qpos[group.qpos_address(i)];
        const double lo = std::max(group.lower(i) + 0.1, home - spread);
        const double hi = std::min(group.upper(i) - 0.1, home + spread);
        goal[i] = std::uniform_real_distribution<double>(lo, hi)(rng);
        scratch->qpos[group.qpos_address(i)] = goal[i];
        start[i] = data->qpos[group.qpos_address(i)];
      }
      mj_kinematics(model.get(), scratch.get());
      const SitePose target = GetSitePose(*scratch, arm.site());
      if (joint_goals) {
        arm.SetJointGoal(goal);
      } else {
        arm.SetPoseGoal(target.position, target.rotation);
      }
      const Reach reach = RunToDone(&manager, *model, data.get(), 20.0);
      if (!reach.done) {
        ++failures;
        continue;
      }
      double largest = 0.0;
      for (int i = 0; i < group.size(); ++i) {
        largest = std::max(largest, std::abs(data->qpos[group.qpos_address(i)] - start[i]));
      }
      const double ratio = reach.duration / (largest / kArmJointSpeedLimit);
      if (std::getenv("CONCHRC_BENCH_VERBOSE") != nullptr) {
        std::fprintf(stderr, "target %d: %.3f s, bound %.3f s, ratio %.2f, joint path %.3f s\n", k,
                     reach.duration, largest / kArmJointSpeedLimit, ratio,
                     reach.joint_path / kArmJointSpeedLimit);
      }
      sum_ratio += ratio;
      max_ratio = std::max(max_ratio, ratio);
      mj_kinematics(model.get(), data.get());
      const SitePose reached = GetSitePose(*data, arm.site());
      if (joint_goals) {
        for (int i = 0; i < group.size(); ++i) {
          max_joint = std::max(max_joint, std::abs(data->qpos[group.qpos_address(i)] - goal[i]));
        }
      }
      max_position = std::max(max_position, (reached.position - target.position).norm());
      max_orientation =
          std::max(max_orientation, RotationError(target.rotation, reached.rotation).norm());
    }
  }
  const int reached = kTargets - failures;
  state.counters["efficiency_mean"] = reached > 0 ? sum_ratio / reached : 0.0;
  state.counters["efficiency_max"] = max_ratio;
  state.counters["failures"] = failures;
  state.counters["targets"] = kTargets;
  state.counters["pos_err_max_mm"] = 1000.0 * max_position;
  state.counters["rot_err_max_deg"] = max_orientation * 180.0 / std::numbers::pi;
  if (joint_goals) state.counters["joint_err_max_mrad"] = 1000.0 * max_joint;
}

void BM_BaxterArmPoseReaching(benchmark::State& state) {
  ArmReaching(state, testing::kBaxterArmMjcf, testing::kBaxterActuators, 0.8, false);
}
void BM_BaxterArmJointReaching(benchmark::State& state) {
  ArmReaching(state, testing::kBaxterArmMjcf, testing::kBaxterActuators, 0.8, true);
}
void BM_YoubotArmPoseReaching(benchmark::State& state) {
  ArmReaching(state, testing::kYoubotArmMjcf, testing::kYoubotActuators, 0.5, false);
}
BENCHMARK(BM_BaxterArmPoseReaching)->Iterations(1)->Unit(benchmark::kMillisecond);
BENCHMARK(BM_BaxterArmJointReaching)->Iterations(1)->Unit(benchmark::kMillisecond);
BENCHMARK(BM_YoubotArmPoseReaching)->Iterations(1)->Unit(benchmark::kMillisecond);

void BM_BaseReaching(benchmark::State& state) {
  const ModelPtr model = Load(testing::kBaseMjcf);
  constexpr int kTargets = 20;
  double sum_ratio = 0.0, max_ratio = 0.0, max_position = 0.0, max_yaw = 0.0;
  int failures = 0;
  for (auto _ : state) {
    DataPtr data = MakeData(*model, -1);
    ControllerManager manager(*model, kControlPeriod);
    BaseControllerConfig config;
    config.actuators.assign(testing::kBaseActuators.begin(), testing::kBaseActuators.end());
    auto& base = manager.Add(std::make_unique<BaseController>(config), *model, *data);
    std::mt19937_64 rng(99);
    std::uniform_real_distribution<double> position(-2.0, 2.0);
    std::uniform_real_distribution<double> yaw(-std::numbers::pi, std::numbers::pi);
    sum_ratio = max_ratio = max_position = max_yaw = 0.0;
    failures = 0;
    for (int k = 0; k < kTargets; ++k) {
      const double gx = position(rng), gy = position(rng), gyaw = yaw(rng);
      const double bound =
          std::max(std::hypot(gx - data->qpos[0], gy - data->qpos[1]) / kBaseLinearSpeedLimit,
                   std::abs(WrapAngle(gyaw - data->qpos[2])) / kBaseAngularSpeedLimit);
      base.SetGoal(gx, gy, gyaw);
      const Reach reach = RunToDone(&manager, *model, data.get(), 40.0);
      if (!reach.done) {
        ++failures;
        continue;
      }
      const double ratio = reach.duration / bound;
      sum_ratio += ratio;
      max_ratio = std::max(max_ratio, ratio);
      max_position = std::max(max_position, std::hypot(data->qpos[0] - gx, data->qpos[1] - gy));
      max_yaw = std::max(max_yaw, std::abs(WrapAngle(data->qpos[2] - gyaw)));
    }
  }
  const int reached = kTargets - failures;
  state.counters["efficiency_mean"] = reached > 0 ? sum_ratio / reached : 0.0;
  state.counters["efficiency_max"] = max_ratio;
  state.counters["failures"] = failures;
  state.counters["pos_err_max_mm"] = 1000.0 * max_position;
  state.counters["yaw_err_max_deg"] = max_yaw * 180.0 / std::numbers::pi;
}
BENCHMARK(BM_BaseReaching)->Iterations(1)->Unit(benchmark::kMillisecond);

// Cost of one ArmController::Update with a pose goal, excluding the physics step. `with_ik`:
// every call is the first after a kJointInterpolated goal, so it includes the inverse
// kinematics; otherwise a straight-line (pure resolved-rate) step.
template <size_t N>
void ArmUpdateCost(benchmark::State& state, const char* mjcf,
                   const std::array<std::string, N>& actuators, bool with_ik) {
  const ModelPtr model = Load(mjcf);
  DataPtr data = MakeData(*model, 0);
  ArmControllerConfig config;
  config.actuators.assign(actuators.begin(), actuators.end());
  config.site = "ee";
  ArmController arm(config);
  arm.Start(*model, *data);
  mj_kinematics(model.get(), data.get());
  mj_comPos(model.get(), data.get());
  const SitePose here = GetSitePose(*data, arm.site());
  const Eigen::Vector3d goal = here.position + Eigen::Vector3d(0.2, 0.1, -0.1);
  const PoseMotion motion = with_ik ? PoseMotion::kJointInterpolated : PoseMotion::kStraightLine;
  double t = 0.0;
  for (auto _ : state) {
    // a fresh goal each call (cheap) keeps the stall clock and the IK request fresh
    arm.SetPoseGoal(goal, here.rotation, motion);
    benchmark::DoNotOptimize(arm.Update(t, kControlPeriod, *model, data.get()));
    t += kControlPeriod;
  }
}
void BM_BaxterArmUpdate(benchmark::State& state) {
  ArmUpdateCost(state, testing::kBaxterArmMjcf, testing::kBaxterActuators, false);
}
void BM_BaxterArmUpdateWithIk(benchmark::State& state) {
  ArmUpdateCost(state, testing::kBaxterArmMjcf, testing::kBaxterActuators, true);
}
void BM_YoubotArmUpdate(benchmark::State& state) {
  ArmUpdateCost(state, testing::kYoubotArmMjcf, testing::kYoubotActuators, false);
}
BENCHMARK(BM_BaxterArmUpdate);
BENCHMARK(BM_BaxterArmUpdateWithIk);
BENCHMARK(BM_YoubotArmUpdate);

void BM_BaseUpdate(benchmark::State& state) {
  const ModelPtr model = Load(testing::kBaseMjcf);
  DataPtr data = MakeData(*model, -1);
  BaseControllerConfig config;
  config.actuators.assign(testing::kBaseActuators.begin(), testing::kBaseActuators.end());
  BaseController base(config);
  base.Start(*model, *data);
  double t = 0.0;
  for (auto _ : state) {
    base.SetGoal(1e6, 1e6, 1.0);  // far away, and fresh: every call does the full work
    benchmark::DoNotOptimize(base.Update(t, kControlPeriod, *model, data.get()));
    t += kControlPeriod;
  }
}
BENCHMARK(BM_BaseUpdate);

void BM_GripperUpdate(benchmark::State& state) {
  const ModelPtr model = Load(testing::GripperMjcf(0.0));
  DataPtr data = MakeData(*model, 0);
  GripperControllerConfig config;
  config.actuators = {"a_left", "a_right"};
  config.finger_bodies = {"left_finger", "right_finger"};
  GripperController gripper(config);
  gripper.Start(*model, *data);
  gripper.Close(mj_name2id(model.get(), mjOBJ_BODY, "object"));
  double t = 0.0;
  for (auto _ : state) {
    benchmark::DoNotOptimize(gripper.Update(t, kControlPeriod, *model, data.get()));
    t += kControlPeriod;
  }
}
BENCHMARK(BM_GripperUpdate);

}  // namespace
}  // namespace conchrc::control
