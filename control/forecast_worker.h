// The predictor on a thread of its own, for a control loop that must not wait for it (the
// bridge to real robots, issue 14: a robot's velocity commands are re-sent every control period,
// and a cycle held up for a forecast trips the robots' own command timeouts).
//
// Submit runs on the loop's thread, between its cycles: it captures what the forecast starts
// from (Predictor::Capture: the configuration, welds, what is held, the knowledge) and hands the
// plans to the worker, which predicts each with PredictSequence from that capture, on a
// Predictor of its own (its own model copies, mjData, controllers and inverse-kinematics scratch:
// it shares nothing with the loop's). The loop goes on stepping its mjData meanwhile and polls
// Take each cycle; the forecasts come back on the loop's thread, the same as a Predictor on
// that thread would have predicted from the state at the Submit. One forecast at a time.
#ifndef CONCHRC_CONTROL_FORECAST_WORKER_H_
#define CONCHRC_CONTROL_FORECAST_WORKER_H_

#include <mujoco/mujoco.h>

#include <atomic>
#include <condition_variable>
#include <mutex>
#include <optional>
#include <thread>
#include <vector>

#include "control/execution_manager.h"
#include "control/knowledge.h"
#include "control/predictor.h"

namespace conchrc::control {

// One plan's forecast: what PredictSequence predicted (its count of entries) and the wall-clock
// time it took on the worker [s].
struct PlanForecast {
  std::vector<Prediction> predictions;
  double seconds = 0.0;
};

class ForecastWorker {
 public:
  // The worker's predictor copies `model` (the twin's layout) as Predictor does; throws what
  // Predictor throws. Starts the thread, which waits for a Submit.
  ForecastWorker(const mjModel& model, const mjData& data, PredictorConfig config);
  // Ends a forecast under way (at its predictor's next tick), then the thread.
  ~ForecastWorker();
  ForecastWorker(const ForecastWorker&) = delete;
  ForecastWorker& operator=(const ForecastWorker&) = delete;

  // On the loop's thread: captures the start from `twin_model`, `twin_data`, `twin` and
  // `knowledge` (read now, never later) and starts forecasting `plans` on the worker. False,
  // and nothing done, while an earlier forecast is pending (not yet taken).
  bool Submit(const mjModel& twin_model, const mjData& twin_data, const ExecutionManager& twin,
              const KnowledgeBase& knowledge, std::vector<std::vector<PlannedAction>> plans);
  // Submitted and not yet taken.
  bool pending() const { return pending_; }
  // The forecasts of the pending Submit, one per plan in its order, once all are done (the
  // forecast is then no longer pending); nullopt while the worker runs or nothing is pending.
  std::optional<std::vector<PlanForecast>> Take();
  // Blocks until the pending forecast is done, then Take (nullopt when nothing is pending).
  std::optional<std::vector<PlanForecast>> Wait();

 private:
  void Work();

  Predictor predictor_;  // used by the worker only (Capture, const, reads its layout only)
  PredictionStart start_;
  std::vector<std::vector<PlannedAction>> plans_;
  std::vector<PlanForecast> results_;
  bool pending_ = false;  // the loop's own view: submitted, not taken

  std::mutex mutex_;
  std::condition_variable wake_, done_;
  bool submitted_ = false;  // guarded: a forecast for the worker
  bool finished_ = false;   // guarded: the worker is done with it
  // set under the mutex (for the wait), read between plans and by the predictor's ticks
  std::atomic<bool> stop_ = false;
  std::thread thread_;  // last: starts when everything above exists
};

}  // namespace conchrc::control

#endif  // CONCHRC_CONTROL_FORECAST_WORKER_H_
