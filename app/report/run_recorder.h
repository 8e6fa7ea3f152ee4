// What one run (one seed in one mode) hands its results to: the event log, the measured module
// times and the model hash. The scenario calls Event() for every event of docs/scenario.md and
// AddModuleTime() after each timed call of a module; RunBatch calls Finish().
//
//   recorder.Event({{"t", 0.0}, {"type", "run_started"}, {"mode", "concurrent"}, ...});
//   const auto start = std::chrono::steady_clock::now();
//   planner.Update(...);
//   recorder.AddModuleTime(report::Side::kYoubot, report::Module::kTaskPlanner,
//                          std::chrono::duration<double>(steady_clock::now() - start).count());
#ifndef CONCHRC_APP_REPORT_RUN_RECORDER_H_
#define CONCHRC_APP_REPORT_RUN_RECORDER_H_

#include <array>
#include <cstdint>
#include <filesystem>
#include <nlohmann/json.hpp>
#include <string>
#include <vector>

#include "app/report/event_log.h"
#include "app/report/run_summary.h"

namespace conchrc::report {

class RunRecorder {
 public:
  // Opens `folder / events_file` (through its .partial file, see EventLogWriter).
  RunRecorder(std::filesystem::path folder, std::string events_file, std::uint64_t seed,
              PlanningMode mode);
  RunRecorder(const RunRecorder&) = delete;
  RunRecorder& operator=(const RunRecorder&) = delete;

  // Writes the event (preconditions of EventLogWriter::Write) and keeps it for the accounting.
  void Event(const nlohmann::json& event);

  // Adds measured seconds (wall clock of the module's calls in this run, >= 0, else aborts).
  void AddModuleTime(Side side, Module module, double seconds);

  // The assembled model's hash (twin::Cell::ModelHash), for the manifest.
  void SetModelHash(std::string hash) { model_hash_ = std::move(hash); }

  // Closes the event log under its final name and returns the run's record.
  RunRecord Finish();

  const std::filesystem::path& folder() const { return folder_; }  // for graphs/*.dot
  std::uint64_t seed() const { return seed_; }
  PlanningMode mode() const { return mode_; }
  const std::vector<nlohmann::json>& events() const { return events_; }

 private:
  std::filesystem::path folder_;
  std::string events_file_;
  std::uint64_t seed_;
  PlanningMode mode_;
  EventLogWriter log_;
  std::vector<nlohmann::json> events_;
  std::array<std::array<double, 3>, 2> module_seconds_{};
  std::string model_hash_;
};

}  // namespace conchrc::report

#endif  // CONCHRC_APP_REPORT_RUN_RECORDER_H_
