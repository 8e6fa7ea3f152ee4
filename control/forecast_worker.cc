#include "control/forecast_worker.h"

#include <chrono>
#include <utility>

namespace conchrc::control {

ForecastWorker::ForecastWorker(const mjModel& model, const mjData& data, PredictorConfig config)
    // no scratch given: the worker's tiers run their inverse kinematics on one of their own
    : predictor_(model, data, std::move(config)), thread_([this] { Work(); }) {
  predictor_.SetCancel(&stop_);
}

ForecastWorker::~ForecastWorker() {
  {
    const std::lock_guard<std::mutex> lock(mutex_);
    stop_ = true;
  }
  wake_.notify_one();  // (a forecast under way ends at its next tick: SetCancel)
  thread_.join();
}

bool ForecastWorker::Submit(const mjModel& twin_model, const mjData& twin_data,
                            const ExecutionManager& twin, const KnowledgeBase& knowledge,
                            std::vector<std::vector<PlannedAction>> plans) {
  if (pending_) return false;
  // the worker is idle (nothing pending): start_ and plans_ are the loop's until it is woken
  predictor_.Capture(twin_model, twin_data, twin, knowledge, &start_);
  plans_ = std::move(plans);
  pending_ = true;
  {
    const std::lock_guard<std::mutex> lock(mutex_);
    submitted_ = true;
    finished_ = false;
  }
  wake_.notify_one();
  return true;
}

std::optional<std::vector<PlanForecast>> ForecastWorker::Take() {
  if (!pending_) return std::nullopt;
  {
    const std::lock_guard<std::mutex> lock(mutex_);
    if (!finished_) return std::nullopt;
    finished_ = false;
  }
  pending_ = false;
  return std::move(results_);
}

std::optional<std::vector<PlanForecast>> ForecastWorker::Wait() {
  if (!pending_) return std::nullopt;
  {
    std::unique_lock<std::mutex> lock(mutex_);
    done_.wait(lock, [this] { return finished_; });
  }
  return Take();
}

void ForecastWorker::Work() {
  while (true) {
    {
      std::unique_lock<std::mutex> lock(mutex_);
      wake_.wait(lock, [this] { return submitted_ || stop_; });
      if (stop_) return;
      submitted_ = false;
    }
    std::vector<PlanForecast> results(plans_.size());
    for (std::size_t i = 0; i < plans_.size() && !stop_; ++i) {
      const auto start = std::chrono::steady_clock::now();
      results[i].predictions.resize(plans_[i].size());
      const std::size_t count =
          predictor_.PredictSequence(start_, plans_[i], results[i].predictions);
      results[i].predictions.resize(count);
      results[i].seconds =
          std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
    }
    {
      const std::lock_guard<std::mutex> lock(mutex_);
      results_ = std::move(results);
      finished_ = true;
    }
    done_.notify_all();
  }
}

}  // namespace conchrc::control
