#include "app/report/run_folder.h"

#include <cerrno>
#include <cstdio>
#include <cstring>
#include <ctime>
#include <system_error>
#include <vector>

#include "app/report/event_log.h"
#include "app/report/timeline_svg.h"

namespace conchrc::report {
namespace {

namespace fs = std::filesystem;

bool StartsWith(const std::string& text, const char* prefix) { return text.rfind(prefix, 0) == 0; }
bool EndsWith(const std::string& text, const std::string& suffix) {
  return text.size() >= suffix.size() &&
         text.compare(text.size() - suffix.size(), suffix.size(), suffix) == 0;
}

// What a run or a batch writes into its folder (see PrepareRunFolder).
bool IsRunOutput(const fs::directory_entry& entry) {
  const std::string name = entry.path().filename().string();
  if (entry.is_directory()) return name == "graphs" || StartsWith(name, "seed-");
  return name == "summary.json" || name == "manifest.json" || name == "timeline.svg" ||
         (StartsWith(name, "events") && EndsWith(name, ".jsonl")) || EndsWith(name, ".partial") ||
         (StartsWith(name, "seed-") && EndsWith(name, ".log"));
}

std::string Timestamp(std::chrono::system_clock::time_point now) {
  const std::time_t seconds = std::chrono::system_clock::to_time_t(now);
  std::tm utc{};
  gmtime_r(&seconds, &utc);
  char buffer[32];
  std::strftime(buffer, sizeof buffer, "%Y%m%d-%H%M%S", &utc);
  return buffer;
}

void CreateDirectories(const fs::path& path) {
  std::error_code error;
  fs::create_directories(path, error);
  if (error) {
    throw RunFolderError("--out " + path.string() +
                         ": cannot create the folder: " + error.message());
  }
}

}  // namespace

fs::path PrepareRunFolder(const std::string& out, bool force,
                          std::chrono::system_clock::time_point now, const fs::path& runs_root) {
  if (out.empty()) {
    const std::string stamp = Timestamp(now);
    fs::path folder = runs_root / stamp;
    for (int suffix = 2; fs::exists(folder); ++suffix) {
      folder = runs_root / (stamp + "-" + std::to_string(suffix));
    }
    CreateDirectories(folder);
    return folder;
  }
  const fs::path folder(out);
  std::error_code error;
  if (fs::exists(folder, error)) {
    if (!fs::is_directory(folder, error)) {
      throw RunFolderError("--out " + out + ": exists and is not a folder");
    }
    if (!fs::is_empty(folder, error)) {
      if (!force) {
        throw RunFolderError("--out " + out +
                             ": the folder is not empty (pass --force to replace the run "
                             "outputs in it)");
      }
      std::vector<fs::path> doomed;
      for (const fs::directory_entry& entry : fs::directory_iterator(folder)) {
        if (IsRunOutput(entry)) doomed.push_back(entry.path());
      }
      for (const fs::path& path : doomed) fs::remove_all(path);
    }
    return folder;
  }
  CreateDirectories(folder);
  return folder;
}

void WriteFileAtomically(const fs::path& path, const std::string& content) {
  fs::path partial = path;
  partial += ".partial";
  std::FILE* file = std::fopen(partial.c_str(), "wb");
  if (file == nullptr) {
    throw std::runtime_error("cannot create " + partial.string() + ": " + std::strerror(errno));
  }
  const bool written = std::fwrite(content.data(), 1, content.size(), file) == content.size();
  const bool closed = std::fclose(file) == 0;
  if (!written || !closed) {
    std::remove(partial.c_str());
    throw std::runtime_error("cannot write " + partial.string());
  }
  std::error_code error;
  // never renamed over anything but a regular file or nothing (a device, a folder)
  const fs::file_status target = fs::symlink_status(path, error);
  if (target.type() != fs::file_type::not_found && target.type() != fs::file_type::regular) {
    std::remove(partial.c_str());
    throw std::runtime_error("cannot write " + path.string() + ": it is not a regular file");
  }
  fs::rename(partial, path, error);
  if (error) {
    std::remove(partial.c_str());
    throw std::runtime_error("cannot rename " + partial.string() + " to " + path.string() + ": " +
                             error.message());
  }
}

std::string EventsFileName(PlanningMode mode, std::uint64_t seed, bool several_seeds,
                           bool several_modes) {
  // Appended piecewise: GCC 12's -Wrestrict misfires on "literal" + std::string.
  std::string name = "events";
  if (several_modes) name.append("-").append(ToString(mode));
  if (several_seeds) name.append("-").append(std::to_string(seed));
  name.append(".jsonl");
  return name;
}

void WriteFolderReports(const fs::path& folder, const Summary& summary,
                        const nlohmann::json& manifest) {
  WriteFileAtomically(folder / "summary.json", SummaryText(summary));
  WriteFileAtomically(folder / "manifest.json", FormatJson(manifest, 2, kSummaryDecimals) + "\n");
  std::vector<TimelinePanel> panels;
  if (!summary.runs.empty()) {
    std::uint64_t lowest = summary.runs.front().seed;
    for (const RunRecord& run : summary.runs) lowest = std::min(lowest, run.seed);
    // summary.runs is sorted by mode: "concurrent" comes before "sequential".
    for (const RunRecord& run : summary.runs) {
      if (run.seed != lowest || !fs::exists(folder / run.events_file)) continue;
      panels.push_back({ToString(run.mode) + ", seed " + std::to_string(run.seed),
                        ReadEventLog(folder / run.events_file)});
    }
  }
  WriteFileAtomically(folder / "timeline.svg", RenderTimelineSvg(panels));
}

}  // namespace conchrc::report
