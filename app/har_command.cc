#include "app/har_command.h"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdint>
#include <cstdlib>
#include <iostream>
#include <limits>
#include <memory>
#include <sstream>
#include <stdexcept>
#include <string>
#include <vector>

#include "app/cli_checks.h"
#include "app/har_record.h"
#include "perception/accel_dataset.h"
#include "perception/gesture_classifier.h"
#include "perception/gesture_model.h"
#include "perception/har_evaluation.h"

namespace conchrc::app {
namespace {

namespace perception = conchrc::perception;

struct HarOptions {
  std::string dataset;
  std::string models;
  std::uint64_t seed = 1;
  perception::GestureTrainingConfig training;
  bool distances = false;
  std::string compare = "relative";  // relative | raw (GestureDecisionConfig::relative)
  double margin = perception::GestureDecisionConfig{}.margin;
};

// The decision options as a config; bad values name the option.
perception::GestureDecisionConfig DecisionOf(const HarOptions& options) {
  if (options.compare != "relative" && options.compare != "raw") {
    throw std::invalid_argument("--compare: expected 'relative' or 'raw', got '" + options.compare +
                                "'");
  }
  if (!(options.margin >= 0.0) || !std::isfinite(options.margin)) {
    throw std::invalid_argument("--margin: expected a finite number >= 0");
  }
  perception::GestureDecisionConfig decision;
  decision.relative = options.compare == "relative";
  decision.margin = options.margin;
  return decision;
}

// Sorted values, 3 significant digits.
std::string Sorted(std::vector<double> values) {
  std::sort(values.begin(), values.end());
  std::ostringstream out;
  out.precision(3);
  for (std::size_t i = 0; i < values.size(); ++i) out << (i ? " " : "") << values[i];
  return out.str();
}

// Every test trial's distance to every model, and the answer.
void PrintDistances(const std::vector<perception::GestureModel>& models,
                    const std::vector<perception::ActivityTrials>& dataset,
                    const perception::GestureDecisionConfig& decision, std::ostream& out) {
  for (const auto& activity : dataset) {
    for (const perception::AccelTrial& trial : activity.test_trials) {
      const perception::TrialClassification result =
          perception::ClassifyTrial(models, trial, decision);
      out << trial.source << ':';
      for (std::size_t i = 0; i < models.size(); ++i)
        out << ' ' << models[i].name() << ' ' << result.distances[i];
      out << " -> " << (result.model ? models[*result.model].name() : std::string("none"))
          << (result.ambiguous ? " (ambiguous)" : "") << '\n';
    }
  }
  out << '\n';
}

std::size_t TestTrials(const std::vector<perception::ActivityTrials>& dataset) {
  std::size_t count = 0;
  for (const auto& activity : dataset) count += activity.test_trials.size();
  return count;
}

void PrintModels(const std::vector<perception::GestureModel>& models,
                 const std::vector<perception::GestureTrainingReport>& reports,
                 const std::vector<perception::ActivityTrials>& dataset, std::ostream& out) {
  for (std::size_t k = 0; k < models.size(); ++k) {
    const perception::GestureModel& m = models[k];
    std::size_t trials = 0;
    for (const auto& activity : dataset) {
      if (activity.activity == m.name()) trials = activity.model_trials.size();
    }
    out << "model " << m.name() << ": " << trials << " trials, window " << m.window_samples()
        << " samples (" << m.window_samples() / m.sample_rate_hz() << " s), "
        << m.gravity_gmm().components().size() << " gravity + " << m.body_gmm().components().size()
        << " body Gaussians, threshold " << m.threshold() << '\n'
        << "  cross-validated distances of its training trials: " << Sorted(reports[k].cv_distances)
        << '\n';
  }
}

void Train(const HarOptions& options) {
  const perception::GestureDecisionConfig decision = DecisionOf(options);
  const auto dataset = perception::ReadAccelDataset(options.dataset);
  perception::GestureTrainingConfig config = options.training;
  config.seed = options.seed;
  const auto start = std::chrono::steady_clock::now();
  std::vector<perception::GestureTrainingReport> reports;
  const std::vector<perception::GestureModel> models =
      perception::TrainModelsFromDataset(dataset, config, &reports);
  const double seconds =
      std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  perception::SaveGestureModels(options.models, models);
  PrintModels(models, reports, dataset, std::cout);
  std::cout << "trained " << models.size() << " models in " << seconds << " s, saved to "
            << options.models << "\n\n";
  if (TestTrials(dataset) == 0) {
    std::cout << "no held-out trials (activity folders without _MODEL) to evaluate on\n";
    return;
  }
  std::cout << "held-out trials of " << options.dataset << ":\n"
            << perception::FormatEvaluation(perception::EvaluateModels(models, dataset, decision));
}

void Eval(const HarOptions& options) {
  const perception::GestureDecisionConfig decision = DecisionOf(options);
  const std::vector<perception::GestureModel> models =
      perception::LoadGestureModels(options.models);
  const auto dataset = perception::ReadAccelDataset(options.dataset);
  if (TestTrials(dataset) == 0) {
    throw std::invalid_argument(options.dataset +
                                ": no trials to evaluate (activity folders without _MODEL)");
  }
  if (options.distances) PrintDistances(models, dataset, decision, std::cout);
  std::cout << perception::FormatEvaluation(perception::EvaluateModels(models, dataset, decision));
}

// A watch bias spread as GestureModel accepts it (perception::ValidWatchBiasSd): 0 or within
// its bounds, checked at parse time so training never starts with one it refuses.
CLI::Validator WatchBiasSd() {
  return CLI::Validator(
      [](std::string& text) -> std::string {
        char* end = nullptr;
        const double value = std::strtod(text.c_str(), &end);
        if (end != text.c_str() && *end == '\0' && perception::ValidWatchBiasSd(value)) return "";
        std::ostringstream message;
        message << "expected 0 or a number from " << perception::kMinWatchBiasSdG << " to "
                << perception::kMaxWatchBiasSdG << ", got '" << text << "'";
        return message.str();
      },
      "0 or [1e-06 .. 1]");
}

void AddDecisionOptions(CLI::App* command, HarOptions* options) {
  command
      ->add_option("--compare", options->compare,
                   "compare the models' distances relative to their thresholds (relative, "
                   "the default) or raw (the rule before issue 17)")
      ->check(CLI::IsMember({"relative", "raw"}));
  command
      ->add_option("--margin", options->margin,
                   "the nearest accepting model wins only if the next is this much farther "
                   "(relative: 0.1 is 10 %); else no decision (0: the nearest wins)")
      ->check(NonNegativeNumber());
}

}  // namespace

void RegisterHarCommand(CLI::App& app) {
  auto options = std::make_shared<HarOptions>();
  CLI::App* har = app.add_subcommand(
      "har",
      "human activity recognition: train gesture models from a wrist-accelerometer "
      "dataset, evaluate them");
  har->require_subcommand(1);

  CLI::App* train = har->add_subcommand(
      "train",
      "train one model per <Activity>_MODEL folder of DIR, save them to MODELS, and "
      "report on DIR's other (held-out) trials");
  train->add_option("DIR", options->dataset, "dataset folder")->required();
  train->add_option("--out", options->models, "model file to write")->required();
  // The ranges are GestureTrainingConfig's (perception/gesture_model.cc), checked here so a bad
  // value is refused by its option's name before the dataset is read.
  const double unbounded = std::numeric_limits<double>::infinity();
  train->add_option("--seed", options->seed, "seed of the k-means initialisation")
      ->check(UnsignedInteger());
  train
      ->add_option("--max-components", options->training.max_components,
                   "cap on the Gaussians per GMM (the number is chosen by cross-validation)")
      ->check(UnsignedInteger())
      ->check(FiniteNumberIn(options->training.min_components, unbounded));
  train
      ->add_option("--window-quantile", options->training.window_quantile,
                   "model window: this quantile of the training trials' lengths (0 .. 1]")
      ->check(FiniteNumberIn(0, 1, /*low_open=*/true));
  train
      ->add_option("--threshold-quantile", options->training.threshold_quantile,
                   "threshold from this quantile of the cross-validated distances (0 .. 1]")
      ->check(FiniteNumberIn(0, 1, /*low_open=*/true));
  train
      ->add_option("--threshold-margin", options->training.threshold_margin,
                   "threshold = margin * that quantile (>= 1)")
      ->check(FiniteNumberIn(1, unbounded));
  train
      ->add_option("--watch-bias-sd", options->training.watch_bias_sd_g,
                   "factor out a watch's constant accelerometer bias of this prior spread per "
                   "axis [g] (0, the default: none; else 1e-06 .. 1)")
      ->check(WatchBiasSd());
  AddDecisionOptions(train, options.get());
  train->callback([options] { Train(*options); });

  CLI::App* eval = har->add_subcommand(
      "eval",
      "classify every trial of DIR's activity folders with MODELS; print per activity "
      "the true-positive and true-negative rates and the confusion matrix");
  eval->add_option("MODELS", options->models, "model file (from `har train`)")->required();
  eval->add_option("DIR", options->dataset, "dataset folder")->required();
  eval->add_flag("--distances", options->distances,
                 "also list every trial's distance to every model");
  AddDecisionOptions(eval, options.get());
  eval->callback([options] { Eval(*options); });

  RegisterHarRecordCommand(har);
}

}  // namespace conchrc::app
