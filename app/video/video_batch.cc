#include "app/video/video_batch.h"

#include <fstream>
#include <system_error>

#include "app/report/event_log.h"
#include "app/report/manifest.h"
#include "app/report/run_folder.h"
#include "app/report/run_summary.h"
#include "planning/yaml_format.h"

namespace conchrc::app::video {

namespace fs = std::filesystem;
using nlohmann::json;

VideoBatch::VideoBatch(const VideoOptions& options, const twin::CellConfig& cell, int runs,
                       const std::vector<report::PlanningMode>& modes,
                       const ScenarioConfig& scenario)
    : options_(options), scenario_(scenario) {
  if (!enabled()) return;
  std::error_code error;
  several_modes_ = modes.size() > 1;
  batch_ = runs > 1 || several_modes_ || fs::is_directory(options_.path, error);
  resolved_ = ResolveVideoOptions(options_, twin::Cell::Build(cell).model());
  CheckVideoOutput(options_, batch_);
}

std::unique_ptr<RunVideo> VideoBatch::Open(std::uint64_t seed, report::PlanningMode mode,
                                           const twin::Cell& cell) const {
  if (!enabled()) return nullptr;
  // the graphs the scenario loads, for the names of the nodes solved arcs reach
  const planning::Model graphs =
      planning::LoadModel(scenario_.GraphFor(mode), static_cast<int>(cell.objects().size()));
  return std::make_unique<RunVideo>(
      resolved_, VideoPathFor(options_, batch_, seed, report::ToString(mode), several_modes_),
      &cell.textures(), &graphs);
}

void VideoBatch::Finish(std::unique_ptr<RunVideo> video, std::uint64_t seed,
                        report::PlanningMode mode) {
  if (!video) return;
  json entry = video->Finish();
  entry["seed"] = seed;
  entry["mode"] = report::ToString(mode);
  entries_.push_back(std::move(entry));
}

void VideoBatch::AddToManifest(const fs::path& folder) const {
  if (!enabled()) return;
  const fs::path path = folder / "manifest.json";
  json manifest = report::ReadManifest(path);
  json videos = entries_;
  // seeds run by child processes (--jobs): their entries are in their own folders' manifests
  const auto runs = manifest.find("runs");
  if (runs != manifest.end() && runs->is_array()) {
    for (const json& run : *runs) {
      const std::uint64_t seed = run.value("seed", std::uint64_t{0});
      const std::string mode = run.value("mode", std::string());
      bool known = false;
      for (const json& entry : videos) {
        known = known || (entry["seed"] == seed && entry["mode"] == mode);
      }
      const fs::path child = folder / ("seed-" + std::to_string(seed)) / "manifest.json";
      std::error_code error;
      if (known || !fs::exists(child, error)) continue;
      const json child_manifest = report::ReadManifest(child);
      for (const json& entry : child_manifest.value("videos", json::array())) {
        if (entry.value("mode", std::string()) == mode) videos.push_back(entry);
      }
    }
  }
  manifest["videos"] = videos;
  report::WriteFileAtomically(path,
                              report::FormatJson(manifest, 2, report::kSummaryDecimals) + "\n");
}

}  // namespace conchrc::app::video
