#include "perception/gesture_classifier.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <sstream>
#include <stdexcept>
#include <utility>

namespace conchrc::perception {
namespace {

bool SameFilter(const LowPassConfig& a, const LowPassConfig& b) {
  return a.order == b.order && a.ripple_db == b.ripple_db && a.cutoff_hz == b.cutoff_hz &&
         a.sample_rate_hz == b.sample_rate_hz;
}

}  // namespace

void ValidateModelSet(const std::vector<GestureModel>& models) {
  if (models.empty()) throw std::invalid_argument("the gesture model set is empty");
  for (const GestureModel& m : models) {
    if (!SameFilter(m.filter(), models.front().filter())) {
      throw std::invalid_argument("gesture models '" + models.front().name() + "' and '" +
                                  m.name() + "' were trained with different filters or rates");
    }
  }
}

TrialClassification ClassifyTrial(const std::vector<GestureModel>& models, const AccelTrial& trial,
                                  const GestureDecisionConfig& decision) {
  ValidateModelSet(models);
  ValidateDecisionConfig(decision);
  if (trial.size() < 1) throw std::invalid_argument(trial.source + ": the trial has no samples");
  if (std::abs(trial.sample_rate_hz - models.front().sample_rate_hz()) > 1e-9) {
    std::ostringstream message;
    message << trial.source << ": sample rate " << trial.sample_rate_hz
            << " Hz differs from the models' " << models.front().sample_rate_hz() << " Hz";
    throw std::invalid_argument(message.str());
  }
  TrialClassification out;
  for (const GestureModel& m : models) out.distances.push_back(m.TrialDistance(trial));
  const GestureDecision decided = DecideGesture(models, out.distances, decision);
  out.model = decided.model;
  out.ambiguous = decided.ambiguous;
  return out;
}

StreamingGestureClassifier::StreamingGestureClassifier(std::vector<GestureModel> models,
                                                       StreamClassifierConfig config)
    : models_(std::move(models)), config_(config) {
  ValidateModelSet(models_);
  if (!(config_.confirm_s >= 0.0) || !(config_.refractory_s >= 0.0)) {
    throw std::invalid_argument("stream classifier confirm_s and refractory_s must be >= 0");
  }
  ValidateDecisionConfig(config_.decision);
  splitter_ = GravityBodySplitter(models_.front().filter());
  for (const GestureModel& m : models_)
    longest_window_ = std::max(longest_window_, m.window_samples());
  accel_.resize(3, 2 * longest_window_);
  times_.resize(2 * longest_window_);
  gravity_.resize(3, longest_window_);
  body_.resize(3, longest_window_);
  last_distances_.assign(models_.size(), std::numeric_limits<double>::quiet_NaN());
}

void StreamingGestureClassifier::Reset() {
  splitter_.Reset();
  begin_ = 0;
  count_ = 0;
  candidate_.reset();
  refractory_until_s_.reset();
  std::fill(last_distances_.begin(), last_distances_.end(),
            std::numeric_limits<double>::quiet_NaN());
}

std::optional<GestureEvent> StreamingGestureClassifier::Emit(double now) {
  const Candidate c = *candidate_;
  candidate_.reset();
  refractory_until_s_ = now + config_.refractory_s;
  const GestureModel& m = models_[c.model];
  return GestureEvent{m.name(), now, c.window_start_s, c.time_s, c.distance, m.threshold()};
}

std::optional<GestureEvent> StreamingGestureClassifier::Push(const ImuSample& sample) {
  // append to the contiguous buffer, shifting the last window back to the front when full.
  if (begin_ + count_ == accel_.cols()) {
    const Eigen::Index keep = longest_window_ - 1;
    const Eigen::Index from = begin_ + count_ - keep;
    for (Eigen::Index i = 0; i < keep; ++i) {
      accel_.col(i) = accel_.col(from + i);
      times_[i] = times_[from + i];
    }
    begin_ = 0;
    count_ = keep;
  }
  const Eigen::Index end = begin_ + count_;
  accel_.col(end) = sample.accel_g;
  times_[end] = sample.time_s;
  ++count_;
  if (count_ > longest_window_) {
    ++begin_;
    --count_;
  }

  const double now = sample.time_s;
  if (refractory_until_s_ && now < *refractory_until_s_) return std::nullopt;
  if (count_ < longest_window_) return std::nullopt;

  // the window of each model ends at this sample.
  for (std::size_t i = 0; i < models_.size(); ++i) {
    const Eigen::Index w = models_[i].window_samples();
    const Eigen::Index start = begin_ + count_ - w;
    last_distances_[i] =
        models_[i].RawWindowDistance(accel_.middleCols(start, w), &splitter_, &gravity_, &body_);
  }
  const std::optional<std::size_t> best =
      DecideGesture(models_, last_distances_, config_.decision).model;
  if (best) {
    const double distance = last_distances_[*best];
    if (!candidate_ || distance < candidate_->distance) {
      const Eigen::Index start = begin_ + count_ - models_[*best].window_samples();
      candidate_ = Candidate{*best, distance, now, times_[start]};
    }
  }
  if (candidate_ && (!best || now - candidate_->time_s >= config_.confirm_s)) return Emit(now);
  return std::nullopt;
}

}  // namespace conchrc::perception
