#include "perception/har_evaluation.h"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <limits>
#include <optional>
#include <sstream>
#include <stdexcept>

#include "perception/gesture_classifier.h"

namespace conchrc::perception {

std::vector<GestureModel> TrainModelsFromDataset(const std::vector<ActivityTrials>& dataset,
                                                 const GestureTrainingConfig& config,
                                                 std::vector<GestureTrainingReport>* reports) {
  std::vector<GestureModel> models;
  if (reports != nullptr) reports->clear();
  for (const ActivityTrials& activity : dataset) {
    if (activity.model_trials.empty()) continue;
    GestureTrainingReport report;
    models.push_back(TrainGestureModel(activity.activity, activity.model_trials, config, &report));
    if (reports != nullptr) reports->push_back(std::move(report));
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
                             const std::vector<ActivityTrials>& dataset,
                             const GestureDecisionConfig& decision) {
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
      const TrialClassification result = ClassifyTrial(models, trial, decision);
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

StreamEvaluation EvaluateStream(StreamingGestureClassifier& classifier,
                                const std::vector<ImuSample>& samples,
                                const std::vector<StreamLabel>& labels,
                                const StreamMatchConfig& match) {
  if (!(match.early_s >= 0.0) || !(match.late_s >= 0.0)) {
    throw std::invalid_argument("stream match: early_s and late_s must be >= 0");
  }
  for (std::size_t i = 0; i < labels.size(); ++i) {
    if (!(labels[i].end_s >= labels[i].start_s) ||
        (i > 0 && labels[i].start_s < labels[i - 1].start_s)) {
      throw std::invalid_argument("stream labels: expected intervals in time order, label " +
                                  std::to_string(i) + " (" + labels[i].activity + ") is not");
    }
  }
  StreamEvaluation out;
  classifier.Reset();
  for (const ImuSample& sample : samples) {
    if (std::optional<GestureEvent> event = classifier.Push(sample)) out.events.push_back(*event);
  }
  if (!samples.empty()) out.stream_seconds = samples.back().time_s - samples.front().time_s;
  out.matched.assign(out.events.size(), false);

  const auto count_for = [&out](const std::string& activity) -> StreamActivityCount& {
    for (StreamActivityCount& c : out.activities)
      if (c.activity == activity) return c;
    out.activities.push_back(StreamActivityCount{activity});
    return out.activities.back();
  };
  const auto is_gesture = [&classifier](const std::string& activity) {
    for (const GestureModel& m : classifier.models())
      if (m.name() == activity) return true;
    return false;
  };
  for (const StreamLabel& label : labels) {
    StreamActivityCount& c = count_for(label.activity);
    ++c.performed;
    c.seconds += label.end_s - label.start_s;
    c.gesture = is_gesture(label.activity);
    if (!c.gesture) continue;
    out.gesture_seconds += label.end_s - label.start_s;
    std::optional<std::size_t> best;
    for (std::size_t e = 0; e < out.events.size(); ++e) {
      const GestureEvent& event = out.events[e];
      if (out.matched[e] || event.gesture != label.activity) continue;
      if (event.window_end_s >= label.start_s - match.early_s &&
          event.time_s <= label.end_s + match.late_s &&
          (!best || event.distance < out.events[*best].distance)) {
        best = e;
      }
    }
    if (best) {
      out.matched[*best] = true;
      ++c.recognised;
    }
  }
  for (std::size_t e = 0; e < out.events.size(); ++e) {
    if (out.matched[e]) continue;
    ++out.false_events;
    // the activity in which the event's window ended (the last label starting before it)
    std::string where = "unlabelled";
    for (const StreamLabel& label : labels) {
      if (label.start_s <= out.events[e].window_end_s && out.events[e].window_end_s <= label.end_s)
        where = label.activity;
    }
    ++count_for(where).false_events;
  }
  return out;
}

std::string FormatStreamEvaluation(const StreamEvaluation& evaluation) {
  std::ostringstream out;
  char line[160];
  std::snprintf(line, sizeof line, "%-12s %9s %9s %-18s %12s %14s\n", "activity", "performed",
                "seconds", "recognised", "false events", "false per min");
  out << line;
  for (const StreamActivityCount& c : evaluation.activities) {
    char recognised[48] = "";
    if (c.gesture) {
      std::snprintf(recognised, sizeof recognised, "%.3f (%d/%d)",
                    c.performed > 0 ? static_cast<double>(c.recognised) / c.performed : 0.0,
                    c.recognised, c.performed);
    }
    std::snprintf(line, sizeof line, "%-12s %9d %9.1f %-18s %12d %14.2f\n", c.activity.c_str(),
                  c.performed, c.seconds, recognised, c.false_events,
                  c.seconds > 0 ? 60.0 * c.false_events / c.seconds : 0.0);
    out << line;
  }
  const double unrelated = evaluation.stream_seconds - evaluation.gesture_seconds;
  std::snprintf(line, sizeof line,
                "\n%zu events; %d false (%.2f per minute of stream outside gestures, %.0f s)\n",
                evaluation.events.size(), evaluation.false_events,
                unrelated > 0 ? 60.0 * evaluation.false_events / unrelated : 0.0, unrelated);
  out << line;
  return out.str();
}

}  // namespace conchrc::perception
