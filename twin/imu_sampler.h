// The operator's smartwatch: samples the wrist accelerometer and gyro of the twin
// (twin/operator_body.h: sensors operator_wrist_acc, operator_wrist_gyro on site operator_wrist)
// at a fixed rate on simulated time, as a watch would, and delivers perception::ImuSample.
//
// Sign convention. MuJoCo's accelerometer reads the site's proper acceleration (specific force)
// in the site frame, a - g: at rest it reads +9.81 m/s^2 along the site axis pointing up. The
// HAR dataset format (perception/accel_dataset.h) and perception::ImuSample record the same
// quantity in g (a watch at rest on a hanging arm reads -1 g on the axis that points towards the
// hand, +1 g on an axis pointing up): gravity is included, with that sign, and only the unit
// changes (divide by 9.80665). No sign flip.
//
// Watch frame. The dataset's watch (on the right wrist, Bruno et al.) has x pointing towards the
// hand, y to the left (as seen with the arm hanging and the palm facing the thigh) and z out of
// the back of the hand. The wrist site's frame is the forearm's: z along the forearm towards the
// elbow, y to the body's left with the arm hanging, x forward. So
//   watch x = -site z,  watch y = site y,  watch z = site x.
//
// Timing. After mj_step, sensordata holds the readings of the state before the integration,
// at data.time - timestep: the sampler dates them so. Samples are at k / rate_hz of simulated time
// (k = 0, 1, ...), linearly interpolated between the two physics steps around that time (the
// physics step, 5 ms in the shipped cell, does not divide 1/32 s). Call Poll after every physics
// step; it returns at most one sample per call, and the rate must be below the physics rate.
//
// Noise (configurable, seeded): a constant bias per axis drawn once at construction (normal,
// bias_sd) and white noise per sample (normal, noise_sd), for the accelerometer in g and the
// gyro in rad/s. The HAR dataset's quantisation (1.5 g / 31.5 per code) is applied when trials
// are written, not here.
#ifndef CONCHRC_TWIN_IMU_SAMPLER_H_
#define CONCHRC_TWIN_IMU_SAMPLER_H_

#include <mujoco/mujoco.h>

#include <Eigen/Core>
#include <cstdint>
#include <optional>
#include <random>

// perception/imu_trial.h is a header of plain data types (no library symbols): the watch hands
// perception the same samples a real watch would.
#include "perception/imu_trial.h"

namespace conchrc::twin {

inline constexpr double kStandardGravity = 9.80665;  // m/s^2 per g

// Defaults and valid values: rate_hz > 0 (32, the HAR dataset's rate); noise and bias sds >= 0.
// The defaults are those of a consumer MEMS accelerometer (~0.01 g rms noise at tens of Hz, bias
// ~0.02 g after factory calibration) and gyro (~0.005 rad/s noise, ~0.01 rad/s bias).
struct ImuSamplerConfig {
  double rate_hz = 32.0;
  double accel_noise_sd_g = 0.01;
  double accel_bias_sd_g = 0.02;
  double gyro_noise_sd = 0.005;  // rad/s
  double gyro_bias_sd = 0.01;    // rad/s
  std::uint64_t seed = 1;
};

class ImuSampler {
 public:
  // Resolves the wrist sensors in `model`. Throws std::invalid_argument if they are missing or
  // the config is invalid. The first sample is due at the present simulated time `start_time`
  // rounded up to the sample grid.
  ImuSampler(const mjModel& model, ImuSamplerConfig config, double start_time = 0.0);

  // After each physics step: the sample whose time fell in the last step, if any. data's
  // sensordata must be that of the step (PhysicsLoop::Step and mj_step leave it so). Does not
  // allocate.
  std::optional<perception::ImuSample> Poll(const mjData& data);

  // Whether the readings of the physics step that starts at simulated time `step_time` [s] (the
  // state before its integration, which Poll dates them at) can reach a sample: the step in which
  // the next sample falls and the one before it (the other end of the interpolation), with a
  // margin of a step. Sensors are the accelerometer's whole-body pass (mj_rnePostConstraint): a
  // loop that only feeds this sampler may skip them on the other steps (mjDSBL_SENSOR, see
  // SetSensorsForNextStep), about 5 of every 6 steps at 32 Hz and 500 Hz, about half at 200 Hz;
  // Poll then keeps stale readings it never uses, so the samples are bit-identical.
  bool NeedsReadingsAt(double step_time) const;

  // Noise-free reading of the present sensordata in the watch frame (g, rad/s).
  Eigen::Vector3d AccelG(const mjData& data) const;
  Eigen::Vector3d Gyro(const mjData& data) const;

  const Eigen::Vector3d& accel_bias_g() const { return accel_bias_; }
  double period() const { return 1.0 / config_.rate_hz; }

 private:
  ImuSamplerConfig config_;
  int accel_adr_ = -1, gyro_adr_ = -1;
  double timestep_ = 0.0;
  std::mt19937_64 rng_;
  std::normal_distribution<double> normal_{0.0, 1.0};
  Eigen::Vector3d accel_bias_ = Eigen::Vector3d::Zero(), gyro_bias_ = Eigen::Vector3d::Zero();
  long long next_index_ = 0;
  bool have_previous_ = false;
  double previous_time_ = 0.0;
  Eigen::Vector3d previous_accel_ = Eigen::Vector3d::Zero(),
                  previous_gyro_ = Eigen::Vector3d::Zero();
};

// Clears mjDSBL_SENSOR in `model` when `sampler` needs the readings of the step that starts at
// data.time, sets it otherwise. For a loop whose only sensor reader is `sampler` (the cell's
// only sensors are the watch's); call it after Poll, before the next step.
void SetSensorsForNextStep(const ImuSampler& sampler, const mjData& data, mjModel* model);

}  // namespace conchrc::twin

#endif  // CONCHRC_TWIN_IMU_SAMPLER_H_
