#include "app/har_command.h"

#include <chrono>
#include <cstdint>
#include <iostream>
#include <memory>
#include <stdexcept>
#include <string>
#include <vector>

#include "app/har_record.h"
#include "perception/accel_dataset.h"
#include "perception/gesture_model.h"
#include "perception/har_evaluation.h"

namespace conchrc::app {
namespace {

namespace perception = conchrc::perception;

struct HarOptions {
  std::string dataset;
  std::string models;
  std::uint64_t seed = 1;
};

std::size_t TestTrials(const std::vector<perception::ActivityTrials>& dataset) {
  std::size_t count = 0;
  for (const auto& activity : dataset) count += activity.test_trials.size();
  return count;
}

void PrintModels(const std::vector<perception::GestureModel>& models,
                 const std::vector<perception::ActivityTrials>& dataset, std::ostream& out) {
  for (const perception::GestureModel& m : models) {
    std::size_t trials = 0;
    for (const auto& activity : dataset) {
      if (activity.activity == m.name()) trials = activity.model_trials.size();
    }
    out << "model " << m.name() << ": " << trials << " trials, window " << m.window_samples()
        << " samples (" << m.window_samples() / m.sample_rate_hz() << " s), "
        << m.gravity_gmm().components().size() << " gravity + " << m.body_gmm().components().size()
        << " body Gaussians, threshold " << m.threshold() << '\n';
  }
}

void Train(const HarOptions& options) {
  const auto dataset = perception::ReadAccelDataset(options.dataset);
  perception::GestureTrainingConfig config;
  config.seed = options.seed;
  const auto start = std::chrono::steady_clock::now();
  const std::vector<perception::GestureModel> models =
      perception::TrainModelsFromDataset(dataset, config);
  const double seconds =
      std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  perception::SaveGestureModels(options.models, models);
  PrintModels(models, dataset, std::cout);
  std::cout << "trained " << models.size() << " models in " << seconds << " s, saved to "
            << options.models << "\n\n";
  if (TestTrials(dataset) == 0) {
    std::cout << "no held-out trials (activity folders without _MODEL) to evaluate on\n";
    return;
  }
  std::cout << "held-out trials of " << options.dataset << ":\n"
            << perception::FormatEvaluation(perception::EvaluateModels(models, dataset));
}

void Eval(const HarOptions& options) {
  const std::vector<perception::GestureModel> models =
      perception::LoadGestureModels(options.models);
  const auto dataset = perception::ReadAccelDataset(options.dataset);
  if (TestTrials(dataset) == 0) {
    throw std::invalid_argument(options.dataset +
                                ": no trials to evaluate (activity folders without _MODEL)");
  }
  std::cout << perception::FormatEvaluation(perception::EvaluateModels(models, dataset));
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
  train->add_option("--seed", options->seed, "seed of the k-means initialisation");
  train->callback([options] { Train(*options); });

  CLI::App* eval = har->add_subcommand(
      "eval",
      "classify every trial of DIR's activity folders with MODELS; print per activity "
      "the true-positive and true-negative rates and the confusion matrix");
  eval->add_option("MODELS", options->models, "model file (from `har train`)")->required();
  eval->add_option("DIR", options->dataset, "dataset folder")->required();
  eval->callback([options] { Eval(*options); });

  RegisterHarRecordCommand(har);
}

}  // namespace conchrc::app
