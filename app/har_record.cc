#include "app/har_record.h"

#include <chrono>
#include <cstdint>
#include <filesystem>
#include <iostream>
#include <memory>
#include <stdexcept>
#include <string>

#include "app/cell_options.h"
#include "twin/cell.h"
#include "twin/operator_trials.h"

namespace conchrc::app {
namespace {

struct RecordOptions {
  CellOptions cell;
  std::string out;
  int trials = 12;
  int test_trials = 6;
  std::uint64_t seed = 1;
  double accel_noise_g = 0.01;
};

void Record(const RecordOptions& options) {
  if (options.trials < 3) {
    throw std::invalid_argument("--trials: expected at least 3 (a gesture model needs 3 trials)");
  }
  if (options.test_trials < 0) throw std::invalid_argument("--test-trials: expected >= 0");
  if (!(options.accel_noise_g >= 0)) throw std::invalid_argument("--noise: expected >= 0");
  const std::filesystem::path out(options.out);
  if (std::filesystem::exists(out) &&
      (!std::filesystem::is_directory(out) || !std::filesystem::is_empty(out))) {
    throw std::invalid_argument(options.out + ": expected a new or empty folder");
  }
  const twin::Cell cell = twin::Cell::Build(ResolveCellConfig(options.cell));
  twin::OperatorTrialsConfig config;
  config.model_trials = options.trials;
  config.test_trials = options.test_trials;
  config.seed = options.seed;
  config.imu.accel_noise_sd_g = options.accel_noise_g;
  const auto start = std::chrono::steady_clock::now();
  const auto trials = twin::RecordOperatorTrials(cell, config);
  const double seconds =
      std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  // write into a temporary sibling folder, renamed at the end: all or nothing
  const std::filesystem::path staging = out.string() + ".partial";
  std::filesystem::remove_all(staging);
  twin::WriteOperatorTrials(trials, staging.string());
  if (std::filesystem::exists(out)) std::filesystem::remove(out);  // empty (checked above)
  std::filesystem::rename(staging, out);
  double simulated = 0.0;
  for (const auto& activity : trials) {
    std::cout << activity.activity << ": " << activity.model_trials.size() << " model trials, "
              << activity.test_trials.size() << " held-out trials\n";
    for (const auto& t : activity.model_trials) simulated += t.size() / t.sample_rate_hz;
    for (const auto& t : activity.test_trials) simulated += t.size() / t.sample_rate_hz;
  }
  std::cout << "recorded " << simulated << " s of trials in " << seconds << " s, seed "
            << options.seed << ", written to " << options.out << '\n';
}

}  // namespace

void RegisterHarRecordCommand(CLI::App* har) {
  auto options = std::make_shared<RecordOptions>();
  CLI::App* record = har->add_subcommand(
      "record",
      "record twin trials of the simulated operator (pick_up, put_down, and unrelated "
      "idle/reach/walk) in the wrist-accelerometer dataset format");
  record->add_option("--out", options->out, "dataset folder to create")->required();
  record->add_option("--trials", options->trials, "model trials per gesture (>= 3)");
  record->add_option("--test-trials", options->test_trials,
                     "held-out trials per gesture and per unrelated activity");
  record->add_option("--seed", options->seed, "seed of the operator's variability and the noise");
  record->add_option("--noise", options->accel_noise_g, "accelerometer white noise sd [g]");
  AddCellOptions(record, &options->cell);
  record->callback([options] { Record(*options); });
}

}  // namespace conchrc::app
