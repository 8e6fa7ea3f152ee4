// Training a model set from a dataset and measuring it: what `conchrc har train` and `conchrc har
// eval` do, kept here so the benchmark and the tests measure exactly the same thing.
#pragma once

#include <string>
#include <vector>

#include "perception/accel_dataset.h"
#include "perception/gesture_model.h"

namespace conchrc::perception {

// One model per activity that has model trials (<Activity>_MODEL), in activity order.
// Throws std::invalid_argument if no activity has model trials, or a model cannot be trained
// (the message names the activity).
std::vector<GestureModel> TrainModelsFromDataset(const std::vector<ActivityTrials>& dataset,
                                                 const GestureTrainingConfig& config = {});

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
                             const std::vector<ActivityTrials>& dataset);

// The per-model rates and the confusion matrix as an aligned text table.
std::string FormatEvaluation(const HarEvaluation& evaluation);

}  // namespace conchrc::perception
