#include "app/har_record.h"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdint>
#include <filesystem>
#include <iostream>
#include <limits>
#include <memory>
#include <stdexcept>
#include <string>
#include <vector>

#include "app/cell_options.h"
#include "app/cli_checks.h"
#include "app/evaluation/lookalike_trials.h"
#include "app/evaluation/operator_trials.h"
#include "perception/gesture_classifier.h"
#include "perception/gesture_model.h"
#include "perception/har_evaluation.h"
#include "twin/cell.h"

namespace conchrc::app {
namespace {

struct RecordOptions {
  CellOptions cell;
  std::string out;
  int trials = 12;
  int test_trials = 6;
  int sessions = 1;
  std::uint64_t seed = 1;
  double accel_noise_g = 0.01;
  std::string activities = "gestures";  // gestures | lookalike
};

// The recording of `--activities`: the scenario's gestures with unrelated motions
// (operator_trials.h) or the look-alike set (lookalike_trials.h).
std::vector<perception::ActivityTrials> RecordTrials(const twin::Cell& cell,
                                                     const RecordOptions& options) {
  if (options.activities == "lookalike") {
    LookalikeTrialsConfig config;
    config.model_trials = options.trials;
    config.test_trials = options.test_trials;
    config.sessions = options.sessions;
    config.seed = options.seed;
    config.imu.accel_noise_sd_g = options.accel_noise_g;
    return RecordLookalikeTrials(cell, config);
  }
  OperatorTrialsConfig config;
  config.model_trials = options.trials;
  config.test_trials = options.test_trials;
  config.sessions = options.sessions;
  config.seed = options.seed;
  config.imu.accel_noise_sd_g = options.accel_noise_g;
  return RecordOperatorTrials(cell, config);
}

void Record(const RecordOptions& options) {
  if (options.activities != "gestures" && options.activities != "lookalike") {
    throw std::invalid_argument("--activities: expected 'gestures' or 'lookalike', got '" +
                                options.activities + "'");
  }
  // a look-alike recording of held-out sessions has no model trials at all
  if (options.trials < 3 && !(options.activities == "lookalike" && options.trials == 0)) {
    throw std::invalid_argument(
        "--trials: expected at least 3 (a gesture model needs 3 trials; 0 with --activities "
        "lookalike: test trials only)");
  }
  if (options.test_trials < 0) throw std::invalid_argument("--test-trials: expected >= 0");
  if (options.trials + options.test_trials < 1)
    throw std::invalid_argument("--trials, --test-trials: expected some trials to record");
  if (options.sessions < 1) throw std::invalid_argument("--sessions: expected >= 1");
  if (!(options.accel_noise_g >= 0)) throw std::invalid_argument("--noise: expected >= 0");
  const std::filesystem::path out(options.out);
  if (std::filesystem::exists(out) &&
      (!std::filesystem::is_directory(out) || !std::filesystem::is_empty(out))) {
    throw std::invalid_argument(options.out + ": expected a new or empty folder");
  }
  const twin::Cell cell = twin::Cell::Build(ResolveCellConfig(options.cell));
  const auto start = std::chrono::steady_clock::now();
  const auto trials = RecordTrials(cell, options);
  const double seconds =
      std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  // write into a temporary sibling folder, renamed at the end: all or nothing
  const std::filesystem::path staging = out.string() + ".partial";
  std::filesystem::remove_all(staging);
  WriteOperatorTrials(trials, staging.string());
  if (std::filesystem::exists(out)) std::filesystem::remove(out);  // empty (checked above)
  std::filesystem::rename(staging, out);
  double simulated = 0.0;
  for (const auto& activity : trials) {
    std::cout << activity.activity << ": " << activity.model_trials.size() << " model trials, "
              << activity.test_trials.size() << " held-out trials\n";
    for (const auto& t : activity.model_trials) simulated += t.size() / t.sample_rate_hz;
    for (const auto& t : activity.test_trials) simulated += t.size() / t.sample_rate_hz;
  }
  std::cout << "recorded " << simulated << " s of trials in " << seconds << " s, "
            << options.sessions << " session(s) from seed " << options.seed << ", written to "
            << options.out << '\n';
}

struct LiveOptions {
  CellOptions cell;
  std::string models;
  int rounds = 10;
  std::uint64_t seed = 1;
  double sloppy = 0.0;
  bool events = false;
  perception::StreamClassifierConfig stream;
  std::string compare = "relative";
};

void Live(const LiveOptions& options) {
  if (options.rounds < 1) throw std::invalid_argument("--rounds: expected >= 1");
  if (!(options.sloppy >= 0 && options.sloppy <= 1))
    throw std::invalid_argument("--sloppy: expected a probability 0 .. 1");
  if (options.compare != "relative" && options.compare != "raw") {
    throw std::invalid_argument("--compare: expected 'relative' or 'raw', got '" + options.compare +
                                "'");
  }
  if (!(options.stream.decision.margin >= 0.0) || !std::isfinite(options.stream.decision.margin))
    throw std::invalid_argument("--margin: expected a finite number >= 0");
  perception::StreamClassifierConfig stream = options.stream;
  stream.decision.relative = options.compare == "relative";
  perception::StreamingGestureClassifier classifier(perception::LoadGestureModels(options.models),
                                                    stream);
  const twin::Cell cell = twin::Cell::Build(ResolveCellConfig(options.cell));
  LiveSessionConfig config;
  config.rounds = options.rounds;
  config.seed = options.seed;
  config.operator_config.sloppy_gesture_probability = options.sloppy;
  const auto start = std::chrono::steady_clock::now();
  const LiveSession session = RecordLiveSession(cell, config);
  const auto recorded = std::chrono::steady_clock::now();
  const perception::StreamEvaluation evaluation =
      perception::EvaluateStream(classifier, session.samples, session.labels);
  const double classify_s =
      std::chrono::duration<double>(std::chrono::steady_clock::now() - recorded).count();
  const double record_s = std::chrono::duration<double>(recorded - start).count();
  if (options.events) {
    for (std::size_t i = 0; i < evaluation.events.size(); ++i) {
      const perception::GestureEvent& e = evaluation.events[i];
      std::cout << "event " << e.gesture << " at " << e.time_s << " s, window " << e.window_start_s
                << " .. " << e.window_end_s << " s, distance " << e.distance << " / " << e.threshold
                << (evaluation.matched[i] ? "" : "  FALSE") << '\n';
    }
    std::cout << '\n';
  }
  std::cout << perception::FormatStreamEvaluation(evaluation);
  if (session.sloppy_gestures > 0)
    std::cout << session.sloppy_gestures << " gestures were performed sloppily (too small)\n";
  std::cout << "live session seed " << options.seed << ": " << session.samples.size()
            << " watch samples (" << evaluation.stream_seconds << " s) simulated in " << record_s
            << " s; classified in " << classify_s << " s ("
            << 1e6 * classify_s /
                   static_cast<double>(std::max<std::size_t>(1, session.samples.size()))
            << " us per sample, every model's window ending at it)\n";
}

}  // namespace

void RegisterHarRecordCommand(CLI::App* har) {
  auto options = std::make_shared<RecordOptions>();
  CLI::App* record = har->add_subcommand(
      "record",
      "record twin trials of the simulated operator (pick_up, put_down, and unrelated "
      "idle/reach/walk) in the wrist-accelerometer dataset format");
  record->add_option("--out", options->out, "dataset folder to create")->required();
  // Parse-time checks name the option; the rules across options (--trials with --activities)
  // stay in Record, still before the cell is built or anything is written.
  record->add_option("--trials", options->trials, "model trials per gesture and session (>= 3)")
      ->check(UnsignedInteger());
  record
      ->add_option("--test-trials", options->test_trials,
                   "held-out trials per gesture and per unrelated activity and session")
      ->check(UnsignedInteger());
  record
      ->add_option("--sessions", options->sessions,
                   "sessions (fresh twin and watch each, seeds SEED, SEED+1, ...)")
      ->check(UnsignedInteger())
      ->check(FiniteNumberIn(1, std::numeric_limits<double>::infinity()));
  record->add_option("--seed", options->seed, "seed of the operator's variability and the noise")
      ->check(UnsignedInteger());
  record->add_option("--noise", options->accel_noise_g, "accelerometer white noise sd [g]")
      ->check(NonNegativeNumber());
  record->add_option("--activities", options->activities,
                     "gestures (pick_up, put_down; idle, reach, walk) or lookalike (7 modelled "
                     "look-alike activities and 6 unmodelled ones, app/evaluation/"
                     "lookalike_trials.h)");
  AddCellOptions(record, &options->cell);
  record->callback([options] { Record(*options); });

  auto live = std::make_shared<LiveOptions>();
  CLI::App* live_command = har->add_subcommand(
      "live",
      "run the twin operator continuously (gestures among walking, reaching, standing), stream "
      "the simulated watch into the streaming classifier with MODELS, and count per activity the "
      "gestures recognised and the false events");
  live_command->add_option("MODELS", live->models, "model file (from `har train`)")->required();
  live_command->add_option("--rounds", live->rounds, "rounds (one pick_up and one put_down each)")
      ->check(UnsignedInteger())
      ->check(FiniteNumberIn(1, std::numeric_limits<double>::infinity()));
  live_command->add_option("--seed", live->seed, "seed of the operator's variability and noise")
      ->check(UnsignedInteger());
  live_command
      ->add_option("--sloppy", live->sloppy,
                   "probability of a gesture performed too small (default 0)")
      ->check(FiniteNumberIn(0, 1));
  live_command->add_flag("--events", live->events, "list every event");
  live_command
      ->add_option("--compare", live->compare,
                   "the stream's decision: relative (default) or raw distances")
      ->check(CLI::IsMember({"relative", "raw"}));
  live_command
      ->add_option("--margin", live->stream.decision.margin,
                   "the stream's decision margin (>= 0, see `har eval --margin`)")
      ->check(NonNegativeNumber());
  AddCellOptions(live_command, &live->cell);
  live_command->callback([live] { Live(*live); });
}

}  // namespace conchrc::app
