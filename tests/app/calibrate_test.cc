// `conchrc calibrate` (app/calibrate_*.h): the targets it accepts and refuses, the optimiser's
// steps, and, end to end through the executable, a fit that recovers parameters the twin itself
// was run with (the answer is known).
#include <cmath>
#include <filesystem>
#include <fstream>
#include <nlohmann/json.hpp>
#include <string>
#include <vector>

#include "app/bench/process.h"
#include "app/calibrate_fit.h"
#include "app/calibrate_report.h"
#include "app/calibrate_target.h"
#include "app/report/run_summary.h"
#include "gtest/gtest.h"
#include "temp_folder.h"

namespace conchrc::app {
namespace {

namespace fs = std::filesystem;
using nlohmann::json;
using testing::TempFolder;

void Write(const fs::path& path, const std::string& text) { std::ofstream(path) << text; }

std::string Message(const std::string& yaml) {
  try {
    ParseTargetYaml(yaml, "target.yaml");
  } catch (const CalibrationTargetError& error) {
    return error.what();
  }
  return "";
}

TEST(CalibrationTarget, ThePaperTableShipsAsATarget) {
  const CalibrationTarget target =
      LoadCalibrationTarget(fs::path(CONCHRC_MODELS_DIR) / "calibration/paper_table1.yaml");
  EXPECT_EQ(target.runs, 5);
  ASSERT_TRUE(target.row(TargetRow::kBaxterActions));
  EXPECT_DOUBLE_EQ(target.row(TargetRow::kBaxterActions)->mean, 203.0);
  // one sd or 10 %, whichever is larger
  EXPECT_DOUBLE_EQ(target.row(TargetRow::kBaxterActions)->Tolerance(), 20.3);
  EXPECT_DOUBLE_EQ(target.row(TargetRow::kHumanActions)->Tolerance(), 6.0);
  EXPECT_DOUBLE_EQ(target.row(TargetRow::kYoubotActions)->Tolerance(), 26.8);
  EXPECT_DOUBLE_EQ(target.row(TargetRow::kCollaboration)->mean, 310.19);
}

TEST(CalibrationTarget, AnUnknownRowIsNamedWithItsLine) {
  const std::string message =
      Message("rows:\n  baxter_actions: {mean: 203, sd: 5}\n  makespan: {mean: 300, sd: 1}\n");
  EXPECT_NE(message.find("target.yaml:3"), std::string::npos) << message;
  EXPECT_NE(message.find("rows.makespan"), std::string::npos) << message;
  EXPECT_NE(message.find("unknown row"), std::string::npos) << message;
}

TEST(CalibrationTarget, NegativeOrMissingTimesAreNamed) {
  std::string message = Message("rows:\n  human_actions: {mean: -39, sd: 6}\n");
  EXPECT_NE(message.find("rows.human_actions.mean"), std::string::npos) << message;
  EXPECT_NE(message.find("above 0"), std::string::npos) << message;
  message = Message("rows:\n  youbot_actions: {mean: 268, sd: -1}\n");
  EXPECT_NE(message.find("rows.youbot_actions.sd"), std::string::npos) << message;
  message = Message("rows:\n  youbot_actions: {sd: 14}\n");
  EXPECT_NE(message.find("rows.youbot_actions.mean"), std::string::npos) << message;
  message = Message("rows:\n  youbot_actions: {mean: 268, sd: 14, median: 3}\n");
  EXPECT_NE(message.find("rows.youbot_actions.median"), std::string::npos) << message;
  message = Message("runs: 5\n");
  EXPECT_NE(message.find("rows"), std::string::npos) << message;
}

TEST(CalibrationFit, StepsProportionallyThenBySecantWithinBounds) {
  CalibrationTarget target;
  target.rows[static_cast<int>(TargetRow::kBaxterActions)] = RowTarget{160.0, 5.0};
  target.rows[static_cast<int>(TargetRow::kHumanActions)] = RowTarget{60.0, 5.0};
  Evaluation first;
  first.parameters = DefaultParameters();
  first.mean = {100.0, 50.0, 80.0, 130.0};
  // Baxter time ~ 1 / speed: half the speed for twice the time; the pace ~ time; no youBot row
  ParameterVector next = NextCandidate(target, {first});
  EXPECT_DOUBLE_EQ(next[0], 0.625);
  EXPECT_DOUBLE_EQ(next[1], 1.0);
  EXPECT_DOUBLE_EQ(next[2], 0.75);
  // second point: Baxter took 150 s at 0.625 (a fixed part): the secant through (1, 100) and
  // (1.6, 150) in 1 / speed reaches 160 s at 1 / speed 1.72
  Evaluation second;
  second.parameters = next;
  second.mean = {150.0, 50.0, 66.0, 116.0};
  next = NextCandidate(target, {first, second});
  EXPECT_DOUBLE_EQ(next[0], 0.581);
  // pace: (1, 80), (0.75, 66): 60 s at 0.643, below the bound 0.7
  EXPECT_DOUBLE_EQ(next[2], 0.7);
}

// A candidate with a stalled run is followed by the midpoint back to the best one that
// completed; the secant after it leaves the stalled candidate out.
TEST(CalibrationFit, AStalledCandidateBacktracksHalfwayToTheBestCompletedOne) {
  CalibrationTarget target;
  target.rows[static_cast<int>(TargetRow::kBaxterActions)] = RowTarget{200.0, 5.0};
  target.rows[static_cast<int>(TargetRow::kYoubotActions)] = RowTarget{260.0, 5.0};
  Evaluation first;
  first.parameters = DefaultParameters();
  first.mean = {80.0, 100.0, 80.0, 180.0};
  first.runs = first.completed = 3;
  first.loss = Loss(target, first);
  Evaluation stalled;
  stalled.parameters = NextCandidate(target, {first});  // both speeds to the bound 0.5
  EXPECT_DOUBLE_EQ(stalled.parameters[0], 0.5);
  EXPECT_DOUBLE_EQ(stalled.parameters[1], 0.5);
  stalled.mean = {120.0, 200.0, 110.0, 310.0};
  stalled.runs = 3;
  stalled.completed = 2;
  stalled.loss = Loss(target, stalled);
  const ParameterVector back = NextCandidate(target, {first, stalled});
  EXPECT_DOUBLE_EQ(back[0], 0.75);
  EXPECT_DOUBLE_EQ(back[1], 0.75);
  EXPECT_DOUBLE_EQ(back[2], 1.0);
  // from the midpoint the secant runs through the first candidate, not the stalled one:
  // Baxter (1, 80) and (1.333, 100) in 1 / speed reach 200 s at 3, the bound 0.5, and the
  // youBot's likewise; that is the stalled candidate, so the step goes halfway there
  Evaluation middle;
  middle.parameters = back;
  middle.mean = {100.0, 140.0, 85.0, 225.0};
  middle.runs = middle.completed = 3;
  middle.loss = Loss(target, middle);
  const ParameterVector after = NextCandidate(target, {first, stalled, middle});
  EXPECT_DOUBLE_EQ(after[0], 0.625);
  EXPECT_DOUBLE_EQ(after[1], 0.625);
  EXPECT_DOUBLE_EQ(after[2], 1.0);
}

// A row's parameters form a ladder: the speed moves first; once it is pinned at its bound the
// dwells move, one after the other, and a row that then needs less time takes it off the last
// dwell that moved, not the speed.
TEST(CalibrationFit, ARowsDwellsMoveOnlyOnceItsSpeedIsPinned) {
  CalibrationTarget target;
  target.rows[static_cast<int>(TargetRow::kYoubotActions)] = RowTarget{260.0, 14.0};
  FitOptions options;
  const int speed = static_cast<int>(CalibrationParameter::kYoubotSpeed);
  const int gripper = static_cast<int>(CalibrationParameter::kYoubotGripperDwell);
  const int base = static_cast<int>(CalibrationParameter::kBaseSettle);
  options.low[speed] = 0.563;  // the speed kept where the cell works
  const auto evaluated = [](ParameterVector parameters, double youbot) {
    Evaluation e;
    e.parameters = parameters;
    e.mean = {80.0, youbot, 80.0, youbot + 80.0};
    e.runs = e.completed = 3;
    return e;
  };
  ParameterVector p = DefaultParameters();
  p[speed] = 0.563;
  std::vector<Evaluation> history = {evaluated(p, 180.0)};
  // the speed is at its bound: the gripper's dwell goes halfway to its upper bound, 4 s
  ParameterVector next = NextCandidate(target, history, options);
  EXPECT_DOUBLE_EQ(next[speed], 0.563);
  EXPECT_DOUBLE_EQ(next[gripper], 2.0);
  EXPECT_DOUBLE_EQ(next[base], 0.0);
  // 8 dwells a run: the secant through (0, 180) and (2, 196) wants 10 s, clamped to 4
  history.push_back(evaluated(next, 196.0));
  next = NextCandidate(target, history, options);
  EXPECT_DOUBLE_EQ(next[gripper], 4.0);
  EXPECT_DOUBLE_EQ(next[base], 0.0);
  // the gripper's dwell at its bound: the base's settle moves, halfway to 3 s
  history.push_back(evaluated(next, 212.0));
  next = NextCandidate(target, history, options);
  EXPECT_DOUBLE_EQ(next[gripper], 4.0);
  EXPECT_DOUBLE_EQ(next[base], 1.5);
  // a target below: less time comes off the last parameter that can give it (the gripper's
  // dwell, the base's settle being at 0), by the secant through (2, 196) and (4, 212)
  CalibrationTarget lower;
  lower.rows[static_cast<int>(TargetRow::kYoubotActions)] = RowTarget{190.0, 5.0};
  next = NextCandidate(lower, {history[0], history[1], history[2]}, options);
  EXPECT_DOUBLE_EQ(next[speed], 0.563);
  EXPECT_DOUBLE_EQ(next[gripper], 1.25);
  EXPECT_DOUBLE_EQ(next[base], 0.0);
  // a parameter left out of the fit stays where it is
  options.fitted[gripper] = false;
  next = NextCandidate(target, {history[0]}, options);
  EXPECT_DOUBLE_EQ(next[gripper], 0.0);
  EXPECT_DOUBLE_EQ(next[base], 1.5);
}

TEST(CalibrationFit, BoundsOutsideThePhysicalOnesAreRefusedNamingTheKey) {
  FitOptions options;
  const int settle = static_cast<int>(CalibrationParameter::kViewSettle);
  options.high[settle] = 5.0;  // above the 2 s bound
  try {
    CheckFitOptions(options);
    ADD_FAILURE() << "accepted";
  } catch (const std::invalid_argument& error) {
    EXPECT_NE(std::string(error.what()).find("timing.view_settle"), std::string::npos)
        << error.what();
  }
  options = FitOptions{};
  options.start[static_cast<int>(CalibrationParameter::kBaseSettle)] = -1.0;
  try {
    CheckFitOptions(options);
    ADD_FAILURE() << "accepted";
  } catch (const std::invalid_argument& error) {
    EXPECT_NE(std::string(error.what()).find("timing.base_settle"), std::string::npos)
        << error.what();
  }
}

TEST(CalibrationFit, LossIsInToleranceUnitsAndInfiniteForAStalledCandidate) {
  CalibrationTarget target;
  target.rows[static_cast<int>(TargetRow::kBaxterActions)] = RowTarget{200.0, 5.0};  // tol 20
  target.rows[static_cast<int>(TargetRow::kHumanActions)] = RowTarget{40.0, 6.0};    // tol 6
  Evaluation e;
  e.runs = 2;
  e.completed = 2;
  e.mean = {220.0, 0.0, 46.0, 0.0};
  EXPECT_DOUBLE_EQ(Loss(target, e), 2.0);
  // a row no fitted parameter drives is not counted (the pace held: the human row)
  ParameterMask fitted = {true, true, false, true, true, true};
  EXPECT_DOUBLE_EQ(Loss(target, e, fitted), 1.0);
  e.completed = 1;
  EXPECT_TRUE(std::isinf(Loss(target, e)));
}

TEST(CalibrationReport, TheScenarioFileReadsBackToTheSameConfiguration) {
  TempFolder temp;
  ScenarioConfig config = LoadScenarioConfig("");
  config = WithParameters(config, {0.612, 0.53, 0.8, 0.35, 1.5, 0.75});
  const fs::path file = temp.path() / "calibrated.yaml";
  Write(file, ScenarioYaml(config, file, {"a header", ""}));
  const ScenarioConfig back = LoadScenarioConfig(file.string());
  json a = ToJson(config);
  json b = ToJson(back);
  a.erase("source");
  b.erase("source");
  EXPECT_EQ(a, b);
  EXPECT_DOUBLE_EQ(back.baxter_speed, 0.612);
  EXPECT_DOUBLE_EQ(back.operator_pace, 0.8);
  EXPECT_DOUBLE_EQ(back.view_settle, 0.35);
  EXPECT_DOUBLE_EQ(back.youbot_gripper_dwell, 1.5);
  EXPECT_DOUBLE_EQ(back.base_settle, 0.75);
}

// --- end to end, through the executable -------------------------------------------------

bench::ProcessResult Conchrc(const std::vector<std::string>& arguments,
                             const fs::path& stderr_file) {
  std::vector<std::string> argv = {CONCHRC_EXECUTABLE};
  argv.reserve(arguments.size() + 1);
  for (const std::string& argument : arguments) argv.push_back(argument);
  bench::ProcessOptions options;
  options.stderr_file = stderr_file.string();
  return bench::RunProcess(argv, options);
}

std::string ReadText(const fs::path& path) { return testing::ReadFile(path); }

// The calibrated paper-cell scenario is the default scenario file with the fit's keys changed,
// nothing else (a key left out would take scenario_config.h's default, not always the file's):
// a change of the defaults must be made in both files.
TEST(CalibrationReport, TheShippedCalibratedScenarioIsTheDefaultsWithTheFittedTiming) {
  const fs::path scenarios = fs::path(CONCHRC_MODELS_DIR) / "scenario";
  const auto settings = [](const fs::path& file) {
    std::vector<std::string> lines;
    std::ifstream in(file);
    for (std::string line; std::getline(in, line);) {
      if (!line.empty() && line[0] != '#') lines.push_back(line.substr(0, line.find('#')));
    }
    return lines;
  };
  const std::vector<std::string> defaults = settings(scenarios / "inspection.yaml");
  const std::vector<std::string> calibrated = settings(scenarios / "inspection_calibrated.yaml");
  ASSERT_EQ(defaults.size(), calibrated.size());
  const std::vector<std::string> fitted = {"min_views: 6", "youbot_speed: 0.563",
                                           "view_settle: 2.0", "youbot_gripper_dwell: 4.0",
                                           "base_settle: 1.5"};
  std::size_t changed = 0;
  for (std::size_t i = 0; i < defaults.size(); ++i) {
    if (defaults[i] == calibrated[i]) continue;
    ASSERT_LT(changed, fitted.size()) << calibrated[i];
    EXPECT_NE(calibrated[i].find(fitted[changed]), std::string::npos) << calibrated[i];
    ++changed;
  }
  EXPECT_EQ(changed, fitted.size());
  const ScenarioConfig loaded =
      LoadScenarioConfig((scenarios / "inspection_calibrated.yaml").string());
  const ScenarioConfig shipped = LoadScenarioConfig((scenarios / "inspection.yaml").string());
  EXPECT_EQ(loaded.min_views, 6);
  EXPECT_DOUBLE_EQ(loaded.youbot_speed, 0.563);
  EXPECT_DOUBLE_EQ(loaded.view_settle, 2.0);
  EXPECT_DOUBLE_EQ(loaded.youbot_gripper_dwell, 4.0);
  EXPECT_DOUBLE_EQ(loaded.base_settle, 1.5);
  EXPECT_DOUBLE_EQ(loaded.baxter_speed, shipped.baxter_speed);
  EXPECT_DOUBLE_EQ(loaded.operator_pace, shipped.operator_pace);
  EXPECT_DOUBLE_EQ(loaded.deviation, shipped.deviation);
  // the defaults' new keys are the twin's behaviour before them
  EXPECT_EQ(shipped.min_views, 1);
  EXPECT_DOUBLE_EQ(shipped.youbot_gripper_dwell, 0.0);
  EXPECT_DOUBLE_EQ(shipped.base_settle, 0.0);
}

TEST(CalibrateCommand, BadTargetsExitTwoNamingTheRowOrFile) {
  TempFolder temp;
  const fs::path err = temp.path() / "stderr.txt";
  Write(temp.path() / "unknown.yaml", "rows:\n  makespan: {mean: 300, sd: 2}\n");
  bench::ProcessResult result = Conchrc(
      {"calibrate", (temp.path() / "unknown.yaml").string(), "--out", (temp.path() / "a").string()},
      err);
  EXPECT_EQ(result.exit_code, 2);
  EXPECT_NE(ReadText(err).find("rows.makespan: unknown row"), std::string::npos) << ReadText(err);
  EXPECT_FALSE(fs::exists(temp.path() / "a"));  // refused before anything was made

  Write(temp.path() / "negative.yaml", "rows:\n  baxter_actions: {mean: -203, sd: 5}\n");
  result = Conchrc({"calibrate", (temp.path() / "negative.yaml").string(), "--out",
                    (temp.path() / "b").string()},
                   err);
  EXPECT_EQ(result.exit_code, 2);
  EXPECT_NE(ReadText(err).find("rows.baxter_actions.mean"), std::string::npos) << ReadText(err);

  // a run folder whose run used another model (the hash of a cell that is not this one)
  report::RunRecord run;
  run.seed = 1;
  run.mode = report::PlanningMode::kConcurrent;
  run.status = "completed";
  run.makespan = 100.0;
  run.baxter_actions = 50.0;
  run.youbot_actions = 60.0;
  run.human_actions = 20.0;
  run.events_file = "events.jsonl";
  run.model_hash = "0123456789abcdef";
  const fs::path folder = temp.path() / "other-cell";
  fs::create_directories(folder);
  Write(folder / "summary.json", report::SummaryText(report::ComputeSummary({run})));
  result = Conchrc({"calibrate", folder.string(), "--out", (temp.path() / "c").string()}, err);
  EXPECT_EQ(result.exit_code, 2);
  const std::string message = ReadText(err);
  EXPECT_NE(message.find((folder / "summary.json").string()), std::string::npos) << message;
  EXPECT_NE(message.find("another cell"), std::string::npos) << message;
}

// --fit and --bound name a parameter of the fit and stay within its physical bounds; else exit
// 2 naming the key, before anything is made.
TEST(CalibrateCommand, BadParametersOrBoundsExitTwoNamingTheKey) {
  TempFolder temp;
  const fs::path err = temp.path() / "stderr.txt";
  const std::string target =
      (fs::path(CONCHRC_MODELS_DIR) / "calibration/paper_table1.yaml").string();
  const fs::path out = temp.path() / "out";
  bench::ProcessResult result =
      Conchrc({"calibrate", target, "--out", out.string(), "--fit", "timing.arm_speed"}, err);
  EXPECT_EQ(result.exit_code, 2);
  EXPECT_NE(ReadText(err).find("--fit timing.arm_speed"), std::string::npos) << ReadText(err);
  result = Conchrc(
      {"calibrate", target, "--out", out.string(), "--bound", "timing.view_settle=0.01:1"}, err);
  EXPECT_EQ(result.exit_code, 2);
  EXPECT_NE(ReadText(err).find("timing.view_settle must lie within 0.050 .. 2.000"),
            std::string::npos)
      << ReadText(err);
  result = Conchrc(
      {"calibrate", target, "--out", out.string(), "--bound", "timing.youbot_speed=0.9"}, err);
  EXPECT_EQ(result.exit_code, 2);
  EXPECT_NE(ReadText(err).find("expected timing.youbot_speed=LOW:HIGH"), std::string::npos)
      << ReadText(err);
  result =
      Conchrc({"calibrate", target, "--out", out.string(), "--bound", "timing.speed=0.5:1"}, err);
  EXPECT_EQ(result.exit_code, 2);
  EXPECT_NE(ReadText(err).find("timing.speed is not a parameter"), std::string::npos)
      << ReadText(err);
  EXPECT_FALSE(fs::exists(out));
}

// The twin run at known parameters on a one-object cell, without faults, is the target: Baxter
// at 0.6, the operator's pace 1.0 and the youBot's gripper held 1.5 s after each close and
// hand-over open (a dwell), the youBot's speed at 1. The fit moves Baxter's speed, the pace and
// the gripper's dwell (--fit: the youBot's speed held, else the youBot row's ladder would move
// the speed first and find another answer of the same row time) from speed 1, pace 1.2 and no
// dwell (the scenario's values, given with --set) on the same seed, and must find them again:
// the speed within 0.03, the pace within 0.05, the dwell within 0.1 s, every row within 2 % of
// the target's. Measured (2026-12-18): the dwell is found at the 3rd evaluation (1.500; the
// youBot row is 22.45 s + 2 x the dwell), the rest at the 4th (0.600, 1.002); 6 are given.
TEST(CalibrateCommand, RecoversKnownParametersFromATwinMadeTarget) {
  TempFolder temp;
  const std::vector<std::string> cell = {"--set", "objects.count=1",
                                         "--set", "objects.labels=FAULTY",
                                         "--set", "faults.youbot_grasp_failure=0",
                                         "--set", "faults.youbot_drop=0",
                                         "--set", "faults.sloppy_gesture=0",
                                         "--set", "operator.deviation=0"};
  std::vector<std::string> run = {
      "run", "--runs", "1", "--seed", "3", "--out", (temp.path() / "target").string()};
  run.insert(run.end(), cell.begin(), cell.end());
  for (const char* known :
       {"timing.baxter_speed=0.6", "timing.youbot_gripper_dwell=1.5", "operator.pace=1.0"}) {
    run.insert(run.end(), {"--set", known});
  }
  const fs::path err = temp.path() / "stderr.txt";
  ASSERT_EQ(Conchrc(run, err).exit_code, 0) << ReadText(err);

  std::vector<std::string> calibrate = {"calibrate",     (temp.path() / "target").string(),
                                        "--seed",        "3",
                                        "--seeds",       "1",
                                        "--jobs",        "1",
                                        "--evaluations", "6",
                                        "--out",         (temp.path() / "fit").string()};
  calibrate.insert(calibrate.end(), cell.begin(), cell.end());
  calibrate.insert(calibrate.end(),
                   {"--set", "operator.pace=1.2", "--fit",
                    "timing.baxter_speed,operator.pace,timing.youbot_gripper_dwell"});
  const bench::ProcessResult result = Conchrc(calibrate, err);
  ASSERT_EQ(result.exit_code, 0) << ReadText(err);
  // progress went to standard error, one line per evaluation
  EXPECT_NE(ReadText(err).find("calibrate: evaluation 1/6"), std::string::npos);

  const json fit = json::parse(ReadText(temp.path() / "fit/calibration.json"));
  const json& best = fit.at("best").at("parameters");
  EXPECT_NEAR(best.at("timing.baxter_speed").get<double>(), 0.6, 0.03) << fit.dump(2);
  EXPECT_NEAR(best.at("timing.youbot_gripper_dwell").get<double>(), 1.5, 0.1) << fit.dump(2);
  EXPECT_NEAR(best.at("operator.pace").get<double>(), 1.0, 0.05) << fit.dump(2);
  EXPECT_DOUBLE_EQ(best.at("timing.youbot_speed").get<double>(), 1.0);  // held
  const json& evaluation = fit.at("evaluations").at(fit.at("best").at("index").get<int>());
  for (const auto& [row, wanted] : fit.at("target").at("rows").items()) {
    const double mean = wanted.at("mean").get<double>();
    EXPECT_NEAR(evaluation.at("mean").at(row).get<double>(), mean, 0.02 * mean) << row;
  }
  // the calibrated scenario runs as it is
  const ScenarioConfig calibrated =
      LoadScenarioConfig((temp.path() / "fit/scenario.yaml").string());
  EXPECT_DOUBLE_EQ(calibrated.youbot_gripper_dwell,
                   best.at("timing.youbot_gripper_dwell").get<double>());
}

}  // namespace
}  // namespace conchrc::app
