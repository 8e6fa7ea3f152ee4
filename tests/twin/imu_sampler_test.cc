// The watch's sampler (twin/imu_sampler.h): skipping the sensors on the steps no sample uses
// (SetSensorsForNextStep, what the scenario's simulated operator does) leaves every sample
// bit-identical.
#include "twin/imu_sampler.h"

#include <gtest/gtest.h>

#include <cstdint>
#include <memory>
#include <random>
#include <vector>

#include "tests/mujoco_fixture.h"
#include "twin/cell.h"
#include "twin/operator_model.h"
#include "twin/physics_loop.h"

namespace conchrc::twin {
namespace {

class ImuSamplerTest : public conchrc::testing::MujocoTest {
 protected:
  static void SetUpTestSuite() { cell_ = new Cell(Cell::Build(LoadCellConfig(DefaultCellPath()))); }
  static void TearDownTestSuite() {
    delete cell_;
    cell_ = nullptr;
  }

  struct Recording {
    std::vector<double> values;  // accel (g) and gyro (rad/s) of every sample, in order
    int steps = 0;
    int steps_without_sensors = 0;
  };

  // The pick-up gesture (the wrist moves fast) sampled by the watch at `rate_hz`; with
  // `skip_sensors` the loop computes sensors only on the steps the sampler asks for.
  static Recording Record(bool skip_sensors, double rate_hz) {
    PhysicsLoop loop(*cell_);
    std::mt19937_64 rng(5);
    auto& op = loop.controllers().Add(std::make_unique<OperatorModel>(OperatorModelConfig{}, rng),
                                      loop.model(), *loop.data());
    ImuSamplerConfig config;
    config.rate_hz = rate_hz;
    config.seed = 9;
    ImuSampler imu(loop.model(), config, loop.time());
    OperatorRequest request;
    request.behaviour = Behaviour::kPickUpGesture;
    EXPECT_TRUE(op.Start(request, *loop.data()).accepted);
    Recording out;
    while (op.busy() && out.steps < 20000) {
      if (loop.model().opt.disableflags & mjDSBL_SENSOR) ++out.steps_without_sensors;
      EXPECT_TRUE(loop.Step()) << loop.warnings();
      ++out.steps;
      if (auto s = imu.Poll(*loop.data())) {
        for (int k = 0; k < 3; ++k) out.values.push_back(s->accel_g[k]);
        for (int k = 0; k < 3; ++k) out.values.push_back(s->gyro_rad_s.value()[k]);
      }
      if (skip_sensors) SetSensorsForNextStep(imu, *loop.data(), loop.mutable_model());
    }
    return out;
  }

  static Cell* cell_;
};

Cell* ImuSamplerTest::cell_ = nullptr;

TEST_F(ImuSamplerTest, SkippingUnusedSensorStepsKeepsEverySampleBitIdentical) {
  // the watch's rate, and one just below half the physics rate (a sample in every other step,
  // so the steps a sample needs overlap the next one's): 249 Hz at 2 ms, 99.6 Hz at 5 ms
  const double dt = cell_->model().opt.timestep;
  for (const double rate : {32.0, 0.498 / dt}) {
    const Recording all = Record(false, rate);
    const Recording skipped = Record(true, rate);
    ASSERT_GT(all.values.size(), 60u) << rate;
    EXPECT_EQ(all.values, skipped.values) << "rate " << rate << " Hz";
    EXPECT_EQ(all.steps, skipped.steps);
    EXPECT_EQ(all.steps_without_sensors, 0);
    // a sample needs the readings of at most three steps (the two it lies between and the
    // margin step), the first step's included: at 32 Hz that is about 3 steps in 15.6 at 2 ms,
    // 3 in 6.25 at 5 ms; the rest are skipped
    const int samples = static_cast<int>(skipped.values.size() / 6);
    EXPECT_LE(skipped.steps - skipped.steps_without_sensors, 3 * samples + 1) << rate;
  }
}

TEST_F(ImuSamplerTest, NeedsTheReadingsOfTheSampleStepAndTheOneBefore) {
  const double dt = cell_->model().opt.timestep;
  ImuSamplerConfig config;
  config.rate_hz = 50.0;  // samples at 0, 0.02, 0.04 s
  ImuSampler imu(cell_->model(), config, 0.001);
  // the next sample is at 0.02 s: the step whose readings are dated just before it and the one
  // before that are needed (a margin of a step), steps further before are not
  EXPECT_TRUE(imu.NeedsReadingsAt(0.02 - dt));
  EXPECT_TRUE(imu.NeedsReadingsAt(0.02 - 1.5 * dt));
  EXPECT_FALSE(imu.NeedsReadingsAt(0.02 - 3 * dt));
  EXPECT_FALSE(imu.NeedsReadingsAt(0.002));
}

}  // namespace
}  // namespace conchrc::twin
