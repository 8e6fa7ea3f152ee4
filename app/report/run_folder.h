// The run folder (docs/scenario.md): `runs/<timestamp>/` or `--out DIR`, and writing its files
// so that none is ever half-written under its final name.
#ifndef CONCHRC_APP_REPORT_RUN_FOLDER_H_
#define CONCHRC_APP_REPORT_RUN_FOLDER_H_

#include <chrono>
#include <cstdint>
#include <filesystem>
#include <nlohmann/json.hpp>
#include <stdexcept>
#include <string>

#include "app/report/run_summary.h"

namespace conchrc::report {

// A run folder that cannot be used (not a directory, not empty without --force, not creatable).
class RunFolderError : public std::invalid_argument {
 public:
  using std::invalid_argument::invalid_argument;
};

// Creates and returns the run folder. With `out` empty: `<runs_root>/<UTC YYYYMMDD-HHMMSS>` of
// `now` (with "-2", "-3", ... appended when that exists). With `out` given: that folder, created
// with its parents if missing; an existing non-empty folder is refused (RunFolderError naming
// --out) unless `force`, which deletes only what a run writes there (summary.json,
// manifest.json, timeline.svg, events*.jsonl, *.partial, graphs/, seed-*/ and seed-*.log) so no
// stale file of an earlier batch survives, and leaves anything else alone.
std::filesystem::path PrepareRunFolder(
    const std::string& out, bool force,
    std::chrono::system_clock::time_point now = std::chrono::system_clock::now(),
    const std::filesystem::path& runs_root = "runs");

// Writes `content` to `path` + ".partial" and renames it to `path`. Throws std::runtime_error
// naming the file when the file system refuses.
void WriteFileAtomically(const std::filesystem::path& path, const std::string& content);

// The events file of one run in a folder: `events.jsonl` for a single run, `events-<seed>.jsonl`
// when the folder holds several seeds, `events-<mode>.jsonl` / `events-<mode>-<seed>.jsonl` when
// it holds both modes.
std::string EventsFileName(PlanningMode mode, std::uint64_t seed, bool several_seeds,
                           bool several_modes);

// Writes summary.json, manifest.json and timeline.svg into `folder`. The timeline shows the
// lowest seed's runs, read back from their events files in the folder, concurrent above
// sequential; a run whose events file is missing is left out of the chart.
void WriteFolderReports(const std::filesystem::path& folder, const Summary& summary,
                        const nlohmann::json& manifest);

}  // namespace conchrc::report

#endif  // CONCHRC_APP_REPORT_RUN_FOLDER_H_
