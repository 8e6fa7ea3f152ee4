#include "app/evaluation/operator_session.h"

#include <cstdio>
#include <cstdlib>
#include <memory>
#include <utility>

namespace conchrc::app {
namespace {

twin::ImuSamplerConfig SessionImu(const twin::ImuSamplerConfig& base, std::uint64_t seed) {
  twin::ImuSamplerConfig config = base;
  config.seed = base.seed ^ (seed * 0x9E3779B97F4A7C15ull);
  return config;
}

}  // namespace

OperatorSession::OperatorSession(const twin::Cell& cell, std::uint64_t seed,
                                 const twin::ImuSamplerConfig& imu_base,
                                 const twin::OperatorModelConfig& operator_config)
    : rng_(seed), loop_(cell), imu_(loop_.model(), SessionImu(imu_base, seed), loop_.time()) {
  op_ = &loop_.controllers().Add(std::make_unique<twin::OperatorModel>(operator_config, rng_),
                                 loop_.model(), *loop_.data());
}

std::optional<twin::OperatorAck> OperatorSession::TryRun(const twin::OperatorRequest& request) {
  if (!op_->Start(request, *loop_.data()).accepted) return std::nullopt;
  for (;;) {
    Step();
    if (auto ack = op_->PopAck()) return *ack;
  }
}

twin::OperatorAck OperatorSession::Run(const twin::OperatorRequest& request) {
  const twin::StartResult start = op_->Start(request, *loop_.data());
  if (!start.accepted) {
    std::fprintf(stderr, "operator session: %s rejected: %s\n",
                 std::string(twin::ToString(request.behaviour)).c_str(), start.reason.c_str());
    std::abort();
  }
  for (;;) {
    Step();
    if (auto ack = op_->PopAck()) return *ack;
  }
}

void OperatorSession::Step() {
  if (!loop_.Step()) {
    std::fprintf(stderr, "operator session: MuJoCo warning: %s\n", loop_.warnings().c_str());
    std::abort();
  }
  if (auto sample = imu_.Poll(*loop_.data())) samples_.push_back(*sample);
}

void OperatorSession::StepUntil(double time) {
  while (loop_.time() < time) Step();
}

perception::AccelTrial OperatorSession::Cut(double from, double to,
                                            const std::string& source) const {
  std::vector<const perception::ImuSample*> picked;
  for (const auto& s : samples_) {
    if (s.time_s >= from - 1e-9 && s.time_s <= to + 1e-9) picked.push_back(&s);
  }
  perception::AccelTrial trial;
  trial.sample_rate_hz = imu_.period() > 0 ? 1.0 / imu_.period() : 32.0;
  trial.source = source;
  trial.accel_g.resize(3, static_cast<Eigen::Index>(picked.size()));
  trial.gyro_rad_s.resize(3, static_cast<Eigen::Index>(picked.size()));
  for (std::size_t i = 0; i < picked.size(); ++i) {
    trial.accel_g.col(static_cast<Eigen::Index>(i)) = picked[i]->accel_g;
    trial.gyro_rad_s.col(static_cast<Eigen::Index>(i)) = *picked[i]->gyro_rad_s;
  }
  return trial;
}

double OperatorSession::Uniform(double lo, double hi) {
  return std::uniform_real_distribution<double>(lo, hi)(rng_);
}

}  // namespace conchrc::app
