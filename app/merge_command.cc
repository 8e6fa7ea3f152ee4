#include "app/merge_command.h"

#include <iostream>
#include <memory>
#include <set>
#include <string>
#include <system_error>
#include <utility>

#include "app/report/event_log.h"
#include "app/report/manifest.h"
#include "app/report/run_folder.h"
#include "app/report/table_one.h"

namespace conchrc::app {
namespace {

namespace fs = std::filesystem;
using nlohmann::json;

struct Source {
  fs::path folder;
  report::RunRecord record;
};

void CopyAtomically(const fs::path& from, const fs::path& to) {
  fs::path partial = to;
  partial += ".partial";
  std::error_code error;
  fs::copy_file(from, partial, fs::copy_options::overwrite_existing, error);
  if (!error) fs::rename(partial, to, error);
  if (error) {
    throw std::runtime_error("cannot copy " + from.string() + " to " + to.string() + ": " +
                             error.message());
  }
}

struct MergeOptions {
  std::vector<std::string> folders;
  std::string out;
  bool force = false;
};

}  // namespace

report::Summary MergeRunFolders(const std::vector<fs::path>& sources, const fs::path& folder,
                                const json& batch) {
  if (sources.empty()) throw report::ReportFileError("merge: no run folders given");
  std::vector<Source> runs;
  json first_manifest;
  std::string first_name;
  std::error_code error;
  for (const fs::path& source : sources) {
    if (fs::equivalent(source, folder, error)) {
      throw report::ReportFileError("merge: --out " + folder.string() +
                                    " is one of the merged folders");
    }
    const fs::path manifest_path = source / "manifest.json";
    const json manifest = report::ReadManifest(manifest_path);
    if (first_name.empty()) {
      first_manifest = manifest;
      first_name = manifest_path.string();
    } else {
      report::RequireSameConfiguration(first_manifest, first_name, manifest,
                                       manifest_path.string());
    }
    for (report::RunRecord& record : report::ReadSummaryRecords(source / "summary.json")) {
      if (!fs::is_regular_file(source / record.events_file)) {
        throw report::ReportFileError((source / "summary.json").string() + ": run seed " +
                                      std::to_string(record.seed) + " lists " + record.events_file +
                                      ", which is missing");
      }
      runs.push_back({source, std::move(record)});
    }
  }
  // Refuse duplicates before anything is copied.
  {
    std::vector<report::RunRecord> records;
    for (const Source& run : runs) records.push_back(run.record);
    report::ComputeSummary(std::move(records));
  }
  std::set<std::uint64_t> seeds;
  std::set<report::PlanningMode> modes;
  for (const Source& run : runs) {
    seeds.insert(run.record.seed);
    modes.insert(run.record.mode);
  }
  std::vector<report::RunRecord> records;
  for (Source& run : runs) {
    const std::string name = report::EventsFileName(run.record.mode, run.record.seed,
                                                    seeds.size() > 1, modes.size() > 1);
    CopyAtomically(run.folder / run.record.events_file, folder / name);
    run.record.events_file = name;
    records.push_back(run.record);
  }
  report::Summary summary = report::ComputeSummary(std::move(records));
  json manifest =
      report::MakeManifest(first_manifest.value("config", json::object()), summary.runs, batch);
  // The versions are those the runs were made with, not those of the merging binary.
  for (const char* key : {"project_version", "mujoco_version", "mujoco_version_number"}) {
    if (first_manifest.contains(key)) manifest[key] = first_manifest[key];
  }
  report::WriteFolderReports(folder, summary, manifest);
  return summary;
}

void RegisterMergeCommand(CLI::App& app) {
  auto options = std::make_shared<MergeOptions>();
  CLI::App* command = app.add_subcommand(
      "merge", "combine run folders (e.g. the shards of a batch) into one summary");
  command->add_option("folders", options->folders, "run folders to merge")->required();
  command->add_option("--out", options->out,
                      "folder of the merged run (default runs/<UTC timestamp>)");
  command->add_flag("--force", options->force,
                    "replace the run outputs in a non-empty --out folder");
  command->callback([options] {
    std::vector<fs::path> sources(options->folders.begin(), options->folders.end());
    for (const fs::path& source : sources) {
      if (!fs::is_directory(source)) {
        throw report::ReportFileError("merge: " + source.string() + " is not a folder");
      }
      // Checked before --force may delete anything.
      if (!options->out.empty() &&
          fs::weakly_canonical(source) == fs::weakly_canonical(options->out)) {
        throw report::ReportFileError("merge: --out " + options->out +
                                      " is one of the merged folders");
      }
    }
    std::error_code error;
    const bool existed = !options->out.empty() && fs::exists(options->out, error);
    const fs::path folder = report::PrepareRunFolder(options->out, options->force);
    report::Summary summary;
    try {
      summary = MergeRunFolders(sources, folder, json{{"merged_from", options->folders}});
    } catch (...) {
      // nothing half-written: a folder this merge made goes with it (issue 20: a bad source
      // left an empty --out behind)
      if (!existed) fs::remove_all(folder, error);
      throw;
    }
    std::cout << report::FormatTableOne(summary) << "merged " << summary.runs.size()
              << " run(s) into " << folder.string() << "\n";
  });
}

}  // namespace conchrc::app
