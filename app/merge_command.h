// `conchrc merge DIRS... --out DIR`: combines run folders (shards of a batch run on several
// machines, or any folders of one configuration) into one run folder with the same reports.
//
// The merged folder gets every run's events file (renamed by report::EventsFileName for the
// merged set of seeds and modes), summary.json with every run record and the statistics
// recomputed from them, manifest.json and timeline.svg: the summary of K merged shards is
// byte-identical to the summary of one machine running all their seeds.
#ifndef CONCHRC_APP_MERGE_COMMAND_H_
#define CONCHRC_APP_MERGE_COMMAND_H_

#include <CLI/CLI.hpp>
#include <filesystem>
#include <nlohmann/json.hpp>
#include <vector>

#include "app/report/run_summary.h"

namespace conchrc::app {

// Merges `sources` (each with summary.json, manifest.json and the events files they list) into
// the prepared, empty folder `folder`; `batch` becomes the manifest's "batch". Throws
// report::ReportFileError (std::invalid_argument) naming the folder and file when a source is
// not a run folder, when two sources hold the same (mode, seed), when their configurations
// differ (report::RequireSameConfiguration), or when `folder` is one of the sources.
report::Summary MergeRunFolders(const std::vector<std::filesystem::path>& sources,
                                const std::filesystem::path& folder, const nlohmann::json& batch);

void RegisterMergeCommand(CLI::App& app);

}  // namespace conchrc::app

#endif  // CONCHRC_APP_MERGE_COMMAND_H_
