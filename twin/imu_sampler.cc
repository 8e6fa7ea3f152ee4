#include "twin/imu_sampler.h"

#include <cmath>
#include <stdexcept>
#include <string>

#include "twin/operator_body.h"

namespace conchrc::twin {
namespace {

// site frame -> watch frame (see the header)
Eigen::Vector3d ToWatch(const mjtNum* v) { return Eigen::Vector3d(-v[2], v[1], v[0]); }

}  // namespace

ImuSampler::ImuSampler(const mjModel& model, ImuSamplerConfig config, double start_time)
    : config_(config), rng_(config.seed) {
  if (!(config.rate_hz > 0) || !(config.accel_noise_sd_g >= 0) || !(config.accel_bias_sd_g >= 0) ||
      !(config.gyro_noise_sd >= 0) || !(config.gyro_bias_sd >= 0)) {
    throw std::invalid_argument("imu sampler: rate_hz must be > 0 and noise sds >= 0");
  }
  if (1.0 / config.rate_hz <= model.opt.timestep) {
    throw std::invalid_argument("imu sampler: rate_hz " + std::to_string(config.rate_hz) +
                                " must be below the physics rate");
  }
  const int accel = mj_name2id(&model, mjOBJ_SENSOR, kOperatorAccelerometer);
  const int gyro = mj_name2id(&model, mjOBJ_SENSOR, kOperatorGyro);
  if (accel < 0 || gyro < 0 || model.sensor_type[accel] != mjSENS_ACCELEROMETER ||
      model.sensor_type[gyro] != mjSENS_GYRO) {
    throw std::invalid_argument(std::string("imu sampler: the model has no accelerometer `") +
                                kOperatorAccelerometer + "` and gyro `" + kOperatorGyro + "`");
  }
  timestep_ = model.opt.timestep;
  accel_adr_ = model.sensor_adr[accel];
  gyro_adr_ = model.sensor_adr[gyro];
  for (int i = 0; i < 3; ++i) accel_bias_[i] = config.accel_bias_sd_g * normal_(rng_);
  for (int i = 0; i < 3; ++i) gyro_bias_[i] = config.gyro_bias_sd * normal_(rng_);
  next_index_ = static_cast<long long>(std::ceil(start_time * config.rate_hz - 1e-9));
}

Eigen::Vector3d ImuSampler::AccelG(const mjData& data) const {
  return ToWatch(data.sensordata + accel_adr_) / kStandardGravity;
}

Eigen::Vector3d ImuSampler::Gyro(const mjData& data) const {
  return ToWatch(data.sensordata + gyro_adr_);
}

std::optional<perception::ImuSample> ImuSampler::Poll(const mjData& data) {
  const Eigen::Vector3d accel = AccelG(data), gyro = Gyro(data);
  const double now = data.time - timestep_;  // when the readings were taken
  const double due = static_cast<double>(next_index_) / config_.rate_hz;
  std::optional<perception::ImuSample> sample;
  if (due <= now + 1e-12) {
    // interpolate between the previous step and this one (or take this one at the start)
    double w = 1.0;
    if (have_previous_ && now - previous_time_ > 1e-12) {
      w = std::clamp((due - previous_time_) / (now - previous_time_), 0.0, 1.0);
    }
    perception::ImuSample s;
    s.time_s = due;
    s.accel_g =
        have_previous_ ? Eigen::Vector3d(previous_accel_ + w * (accel - previous_accel_)) : accel;
    Eigen::Vector3d g =
        have_previous_ ? Eigen::Vector3d(previous_gyro_ + w * (gyro - previous_gyro_)) : gyro;
    for (int i = 0; i < 3; ++i) {
      s.accel_g[i] += accel_bias_[i] + config_.accel_noise_sd_g * normal_(rng_);
      g[i] += gyro_bias_[i] + config_.gyro_noise_sd * normal_(rng_);
    }
    s.gyro_rad_s = g;
    sample = s;
    ++next_index_;
    // a caller that skipped steps: do not emit a burst of stale samples
    while (static_cast<double>(next_index_) / config_.rate_hz <= now + 1e-12) ++next_index_;
  }
  have_previous_ = true;
  previous_time_ = now;
  previous_accel_ = accel;
  previous_gyro_ = gyro;
  return sample;
}

bool ImuSampler::NeedsReadingsAt(double step_time) const {
  const double due = static_cast<double>(next_index_) / config_.rate_hz;
  return due <= step_time + 2.0 * timestep_ + 1e-12;
}

void SetSensorsForNextStep(const ImuSampler& sampler, const mjData& data, mjModel* model) {
  if (sampler.NeedsReadingsAt(data.time)) {
    model->opt.disableflags &= ~mjDSBL_SENSOR;
  } else {
    model->opt.disableflags |= mjDSBL_SENSOR;
  }
}

}  // namespace conchrc::twin
