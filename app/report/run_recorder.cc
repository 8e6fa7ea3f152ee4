#include "app/report/run_recorder.h"

#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <utility>

namespace conchrc::report {

RunRecorder::RunRecorder(std::filesystem::path folder, std::string events_file, std::uint64_t seed,
                         PlanningMode mode)
    : folder_(std::move(folder)),
      events_file_(std::move(events_file)),
      seed_(seed),
      mode_(mode),
      log_(folder_ / events_file_) {}

void RunRecorder::Event(const nlohmann::json& event) {
  log_.Write(event);
  events_.push_back(event);
}

void RunRecorder::AddModuleTime(Side side, Module module, double seconds) {
  if (!(seconds >= 0.0) || !std::isfinite(seconds)) {
    std::fprintf(stderr, "RunRecorder::AddModuleTime: invalid seconds %g\n", seconds);
    std::abort();
  }
  module_seconds_[static_cast<int>(side)][static_cast<int>(module)] += seconds;
}

RunRecord RunRecorder::Finish() {
  log_.Close();
  RunRecord record = MakeRunRecord(seed_, mode_, events_, module_seconds_);
  record.events_file = events_file_;
  record.model_hash = model_hash_;
  return record;
}

}  // namespace conchrc::report
