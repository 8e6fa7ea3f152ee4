// Gesture recognition with a set of gesture models: whole trials (evaluation, `conchrc har eval`)
// and a live stream taken one sample at a time (the twin's simulated watch, the bridge's topic).
// The answer is the model DecideGesture picks (gesture_decision.h), else nothing.
#pragma once

#include <Eigen/Core>
#include <optional>
#include <string>
#include <vector>

#include "perception/gesture_decision.h"
#include "perception/gesture_model.h"
#include "perception/imu_trial.h"
#include "perception/signal_filter.h"

namespace conchrc::perception {

struct TrialClassification {
  std::optional<std::size_t> model;  // index of the recognised model, none if no model accepts
  std::vector<double> distances;     // TrialDistance to every model, in model order
  bool ambiguous = false;            // accepted, but a look-alike model was within the margin
};

// Throws std::invalid_argument if models is empty or the models disagree on the filter (a
// stream is filtered once, for every model).
void ValidateModelSet(const std::vector<GestureModel>& models);

// Classifies a whole trial: per model the best window's distance; then DecideGesture. Throws
// std::invalid_argument for an empty trial, a sample rate differing from the models' or an
// invalid decision config.
TrialClassification ClassifyTrial(const std::vector<GestureModel>& models, const AccelTrial& trial,
                                  const GestureDecisionConfig& decision = {});

// Stream settings. Defaults, and valid values (all >= 0, in seconds of stream time):
// - confirm_s 0.25: once some model accepts a window, the best (smallest-distance) window is kept
//   until no better one came for this long, or until no model accepts any more; then the event is
//   emitted. This picks the window that fits best, not the first that crossed a threshold.
// - refractory_s 1.0: after an event no other event is emitted for this long, so one gesture is
//   one event even though many overlapping windows match it.
// - decision: how a window's distances decide between the models (gesture_decision.h).
struct StreamClassifierConfig {
  double confirm_s = 0.25;
  double refractory_s = 1.0;
  GestureDecisionConfig decision;
};

struct GestureEvent {
  std::string gesture;          // the model's name, e.g. "pick_up"
  double time_s = 0.0;          // stream time of the sample at which the event was decided
  double window_start_s = 0.0;  // stream time of the first sample of the best window
  double window_end_s = 0.0;    // stream time of its last sample
  double distance = 0.0;        // its mean Mahalanobis distance
  double threshold = 0.0;       // the model's threshold
};

// Streaming recogniser. Push one sample at a time, in time order, at the models' sample rate
// (the samples' times are used for reporting and for the confirm/refractory periods; the filter
// assumes the constant rate). Classification runs on every sample once the longest model window
// is full, on each model's window ending at that sample, and that window is filtered from its
// own first sample (SplitGravityBodyWindow), exactly as a recorded trial starting there is
// filtered for training or ClassifyTrial: the stream's earlier motion does not leak into the
// window's gravity estimate through the low-pass filter's memory. A window ending at sample k
// therefore gets exactly the distance ClassifyTrial gives the same samples cut as a trial.
// The cost is one filter pass over each model's window per sample (a few microseconds).
// Copyable state; a sample costs no allocation (the buffers are sized at construction), apart
// from the event's copy of a long model name.
//
// Feeding it from the twin: call Push with every sample twin::ImuSampler::Poll returns (once
// per physics step), in order, with nothing skipped; events come confirm_s after the best
// window's end, i.e. about 0.25 .. 0.5 s after the gesture's return stroke ends.
class StreamingGestureClassifier {
 public:
  // Throws std::invalid_argument if the model set is invalid (ValidateModelSet) or config has a
  // negative period.
  explicit StreamingGestureClassifier(std::vector<GestureModel> models,
                                      StreamClassifierConfig config = {});

  // Returns the event decided at this sample, if any.
  std::optional<GestureEvent> Push(const ImuSample& sample);
  // Forgets the stream (filters, window, pending candidate, refractory period).
  void Reset();

  [[nodiscard]] const std::vector<GestureModel>& models() const { return models_; }
  // Distances of the windows ending at the last sample (empty entries before the window fills).
  [[nodiscard]] const std::vector<double>& last_distances() const { return last_distances_; }

 private:
  struct Candidate {
    std::size_t model = 0;
    double distance = 0.0;
    double time_s = 0.0;
    double window_start_s = 0.0;
  };
  std::optional<GestureEvent> Emit(double now);

  std::vector<GestureModel> models_;
  StreamClassifierConfig config_;
  GravityBodySplitter splitter_;
  int longest_window_ = 0;
  // the last raw samples, contiguous: columns [begin_, begin_ + count_) of a buffer twice the
  // longest window, shifted back to 0 when the end is reached (amortised O(1), no allocation).
  Eigen::Matrix3Xd accel_;
  Eigen::VectorXd times_;
  // one window's gravity and body, filtered from its first sample (longest window columns)
  Eigen::Matrix3Xd gravity_;
  Eigen::Matrix3Xd body_;
  Eigen::Index begin_ = 0;
  Eigen::Index count_ = 0;
  std::optional<Candidate> candidate_;
  std::optional<double> refractory_until_s_;
  std::vector<double> last_distances_;
};

}  // namespace conchrc::perception
