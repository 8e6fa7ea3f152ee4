// Training a model set from a dataset and measuring it: what `conchrc har train` and `conchrc har
// eval` do, kept here so the benchmark and the tests measure exactly the same thing.
#pragma once

#include <string>
#include <vector>

#include "perception/accel_dataset.h"
#include "perception/gesture_classifier.h"
#include "perception/gesture_model.h"
#include "perception/imu_trial.h"

namespace conchrc::perception {

// One model per activity that has model trials (<Activity>_MODEL), in activity order.
// Throws std::invalid_argument if no activity has model trials, or a model cannot be trained
// (the message names the activity).
// reports, if given, receives one training report per model.
std::vector<GestureModel> TrainModelsFromDataset(
    const std::vector<ActivityTrials>& dataset, const GestureTrainingConfig& config = {},
    std::vector<GestureTrainingReport>* reports = nullptr);

struct ModelRates {
  std::string model;
  int positives = 0;       // test trials of the model's activity
  int true_positives = 0;  // ... recognised as it
  int negatives = 0;       // test trials of every other activity (with a model or not)
  int true_negatives = 0;  // ... not recognised as it
  [[nodiscard]] double true_positive_rate() const;  // NaN without positives
  [[nodiscard]] double true_negative_rate() const;  // NaN without negatives
};

struct HarEvaluation {
  std::vector<std::string> models;          // confusion columns, then a last column "none"
  std::vector<std::string> activities;      // confusion rows: every activity with test trials
  std::vector<std::vector<int>> confusion;  // [activity][model, or models.size() for none]
  std::vector<ModelRates> rates;            // per model
};

// Classifies every test trial of the dataset (ClassifyTrial) and counts. Activities without a
// model are negatives for every model (unrelated motion the recogniser must reject).
HarEvaluation EvaluateModels(const std::vector<GestureModel>& models,
                             const std::vector<ActivityTrials>& dataset,
                             const GestureDecisionConfig& decision = {});

// The per-model rates and the confusion matrix as an aligned text table.
std::string FormatEvaluation(const HarEvaluation& evaluation);

// ---------------------------------------------------------------------------------------------
// Recognition on a continuous stream (the scenario's situation): what the operator did, as
// labelled intervals of stream time, and the events a StreamingGestureClassifier emitted.

// One labelled interval [start_s, end_s] of stream time. For a gesture, activity is the model's
// name and the interval is the stroke and the return (OperatorAck::gesture_start .. gesture_end in
// the twin); anything else (walk, reach, idle, ...) is unrelated motion.
struct StreamLabel {
  std::string activity;
  double start_s = 0.0;
  double end_s = 0.0;
};

// When an event counts for a gesture, as the scenario checks it (app/scenario): the event's best
// window ends no earlier than early_s before the gesture starts, and the event is decided no
// later than late_s after it ends (the scenario's recognition_window). Both >= 0.
struct StreamMatchConfig {
  double early_s = 0.25;
  double late_s = 1.5;
};

struct StreamActivityCount {
  std::string activity;
  bool gesture = false;  // a model of the classifier has this name
  int performed = 0;     // labelled intervals of this activity
  double seconds = 0.0;  // their total duration
  int recognised = 0;    // gestures only: an event of this gesture matched the interval
  int false_events = 0;  // events matching no performance of their gesture, by the activity
                         // in which their window ended
};

struct StreamEvaluation {
  std::vector<StreamActivityCount> activities;  // in order of first appearance in the labels,
                                                // then "unlabelled" if some event fell outside
  std::vector<GestureEvent> events;             // every event, in stream order
  std::vector<bool> matched;                    // per event: it counted for a performance
  double stream_seconds = 0.0;
  double gesture_seconds = 0.0;  // time inside gesture intervals (the rest is unrelated motion)
  int false_events = 0;
};

// Pushes every sample into `classifier` (in order, after Reset) and matches its events with the
// labels: a gesture interval is recognised if some event of that gesture matches it (match; of
// several, the nearest one counts); each event counts for at most one interval; an event that
// counts for none is a false event (several events for one performance: all but one are false).
// Labels must be in time order (throws std::invalid_argument otherwise, or for a negative match
// period).
StreamEvaluation EvaluateStream(StreamingGestureClassifier& classifier,
                                const std::vector<ImuSample>& samples,
                                const std::vector<StreamLabel>& labels,
                                const StreamMatchConfig& match = {});

// Per activity: performed, recognised (gestures), false events and their rate per minute.
std::string FormatStreamEvaluation(const StreamEvaluation& evaluation);

}  // namespace conchrc::perception
