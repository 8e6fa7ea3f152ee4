#include "perception/har_evaluation.h"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <limits>
#include <sstream>
#include <stdexcept>

#include "perception/gesture_classifier.h"

namespace conchrc::perception {

std::vector<GestureModel> TrainModelsFromDataset(const std::vector<ActivityTrials>& dataset,
                                                 const GestureTrainingConfig& config) {
  std::vector<GestureModel> models;
  for (const ActivityTrials& activity : dataset) {
    if (activity.model_trials.empty()) continue;
    models.push_back(TrainGestureModel(activity.activity, activity.model_trials, config));
  }
  if (models.empty()) {
    throw std::invalid_argument(
        "the dataset has no <Activity>_MODEL folder with trials to train from");
  }
  return models;
}

double ModelRates::true_positive_rate() const {
  return positives > 0 ? static_cast<double>(true_positives) / positives
                       : std::numeric_limits<double>::quiet_NaN();
}

double ModelRates::true_negative_rate() const {
  return negatives > 0 ? static_cast<double>(true_negatives) / negatives
                       : std::numeric_limits<double>::quiet_NaN();
}

HarEvaluation EvaluateModels(const std::vector<GestureModel>& models,
                             const std::vector<ActivityTrials>& dataset) {
  ValidateModelSet(models);
  HarEvaluation out;
  for (const GestureModel& m : models) {
    out.models.push_back(m.name());
    out.rates.push_back(ModelRates{m.name()});
  }
  for (const ActivityTrials& activity : dataset) {
    if (activity.test_trials.empty()) continue;
    out.activities.push_back(activity.activity);
    std::vector<int> row(models.size() + 1, 0);
    for (const AccelTrial& trial : activity.test_trials) {
      const TrialClassification result = ClassifyTrial(models, trial);
      row[result.model ? *result.model : models.size()] += 1;
      for (std::size_t i = 0; i < models.size(); ++i) {
        const bool recognised = result.model && *result.model == i;
        ModelRates& r = out.rates[i];
        if (models[i].name() == activity.activity) {
          ++r.positives;
          r.true_positives += recognised ? 1 : 0;
        } else {
          ++r.negatives;
          r.true_negatives += recognised ? 0 : 1;
        }
      }
    }
    out.confusion.push_back(std::move(row));
  }
  return out;
}

std::string FormatEvaluation(const HarEvaluation& evaluation) {
  std::ostringstream out;
  std::size_t width = 8;
  for (const std::string& name : evaluation.models) width = std::max(width, name.size() + 2);
  for (const std::string& name : evaluation.activities) width = std::max(width, name.size() + 2);
  const auto cell = [&out](const std::string& text, std::size_t w) {
    out << text << std::string(w > text.size() ? w - text.size() : 1, ' ');
  };
  const auto rate = [](int num, int den) {
    if (den == 0) return std::string("n/a");
    char buffer[48];
    std::snprintf(buffer, sizeof buffer, "%.3f (%d/%d)", static_cast<double>(num) / den, num, den);
    return std::string(buffer);
  };
  constexpr std::size_t kRateWidth = 20;
  cell("model", width);
  cell("TP rate", kRateWidth);
  out << "TN rate\n";
  for (const ModelRates& r : evaluation.rates) {
    cell(r.model, width);
    cell(rate(r.true_positives, r.positives), kRateWidth);
    out << rate(r.true_negatives, r.negatives) << '\n';
  }
  out << "\nconfusion matrix (rows: true activity, columns: recognised as)\n";
  cell("", width);
  for (const std::string& name : evaluation.models) cell(name, width);
  out << "none\n";
  for (std::size_t a = 0; a < evaluation.activities.size(); ++a) {
    cell(evaluation.activities[a], width);
    const std::vector<int>& row = evaluation.confusion[a];
    for (std::size_t c = 0; c + 1 < row.size(); ++c) cell(std::to_string(row[c]), width);
    out << row.back() << '\n';
  }
  return out.str();
}

}  // namespace conchrc::perception
