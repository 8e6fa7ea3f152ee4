// One recording session of the simulated operator for HAR trials: a fresh physics loop of the
// cell with the operator model and the simulated smartwatch (twin/imu_sampler.h), stepped one
// physics step at a time while every watch sample is kept, so that performances can be cut out
// of the continuous recording as trials (app/evaluation/operator_trials.h, lookalike_trials.h).
#ifndef CONCHRC_APP_EVALUATION_OPERATOR_SESSION_H_
#define CONCHRC_APP_EVALUATION_OPERATOR_SESSION_H_

#include <cstdint>
#include <optional>
#include <random>
#include <string>
#include <vector>

#include "perception/imu_trial.h"
#include "twin/cell.h"
#include "twin/imu_sampler.h"
#include "twin/operator_model.h"
#include "twin/physics_loop.h"

namespace conchrc::app {

// Not copyable or movable: the operator model keeps a reference to `rng`, the loop owns it.
class OperatorSession {
 public:
  // `seed` drives the operator's draws and (mixed into imu_base.seed) the watch's bias and noise.
  OperatorSession(const twin::Cell& cell, std::uint64_t seed,
                  const twin::ImuSamplerConfig& imu_base,
                  const twin::OperatorModelConfig& operator_config);
  OperatorSession(const OperatorSession&) = delete;
  OperatorSession& operator=(const OperatorSession&) = delete;

  // Steps until the behaviour is acknowledged; none if the operator rejects it.
  std::optional<twin::OperatorAck> TryRun(const twin::OperatorRequest& request);
  // As TryRun, but a rejection is a broken invariant of the caller's plan: aborts with the reason.
  twin::OperatorAck Run(const twin::OperatorRequest& request);
  // One physics step, keeping the watch's sample if one is due; aborts on a MuJoCo warning.
  void Step();
  // Steps until the simulated time reaches `time` [s].
  void StepUntil(double time);

  // The recorded samples with time in [from, to] [s], as one trial named `source`.
  perception::AccelTrial Cut(double from, double to, const std::string& source) const;

  double Uniform(double lo, double hi);
  double time() const { return loop_.time(); }
  const mjData& data() const { return loop_.data(); }
  twin::OperatorModel& op() { return *op_; }
  std::mt19937_64& rng() { return rng_; }
  // Every sample so far, in time order; moved out by TakeSamples.
  std::vector<perception::ImuSample> TakeSamples() { return std::move(samples_); }

 private:
  std::mt19937_64 rng_;
  twin::PhysicsLoop loop_;
  twin::ImuSampler imu_;
  twin::OperatorModel* op_ = nullptr;
  std::vector<perception::ImuSample> samples_;
};

}  // namespace conchrc::app

#endif  // CONCHRC_APP_EVALUATION_OPERATOR_SESSION_H_
