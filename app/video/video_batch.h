// `conchrc run --video ...` across a batch: checks the options once before any run, opens one
// RunVideo per seed and mode, and lists the videos in the run folder's manifest.json.
//
// One run (one seed, one mode, --video not an existing folder): the video is --video itself.
// Otherwise --video is a folder (created when missing) receiving video-<seed>.mp4 (or
// video-<seed>-<mode>.mp4 when both modes run; .rgb with --video-raw). Child processes of
// --jobs get the same --video and, the folder existing by then, write video-<seed>.mp4 there.
// manifest.json gains "videos": [{"seed", "mode", "file", "codec", "width", "height", "fps",
// "speed", "frames", "cameras", "start", "end"}] (the children's entries gathered from their
// seed-<seed>/manifest.json).
#ifndef CONCHRC_APP_VIDEO_VIDEO_BATCH_H_
#define CONCHRC_APP_VIDEO_VIDEO_BATCH_H_

#include <cstdint>
#include <filesystem>
#include <memory>
#include <nlohmann/json.hpp>
#include <string>
#include <vector>

#include "app/scenario/scenario_config.h"
#include "app/video/run_video.h"
#include "app/video/video_options.h"
#include "twin/cell.h"

namespace conchrc::app::video {

class VideoBatch {
 public:
  // Checks `options` (if a --video was given) against the cell `cell` builds (any seed's: its
  // cameras and offscreen buffer do not depend on it) and the output folder. Throws
  // VideoOptionError.
  VideoBatch(const VideoOptions& options, const twin::CellConfig& cell, int runs,
             const std::vector<report::PlanningMode>& modes, const ScenarioConfig& scenario);

  bool enabled() const { return !options_.path.empty(); }

  // The recorder of one run (null when no --video), its file opened.
  std::unique_ptr<RunVideo> Open(std::uint64_t seed, report::PlanningMode mode,
                                 const twin::Cell& cell) const;

  // Closes `video` and keeps its manifest entry.
  void Finish(std::unique_ptr<RunVideo> video, std::uint64_t seed, report::PlanningMode mode);

  // Adds "videos" to <folder>/manifest.json (rewritten atomically); no-op without --video.
  void AddToManifest(const std::filesystem::path& folder) const;

 private:
  VideoOptions options_;
  ResolvedVideo resolved_;
  bool batch_ = false;
  bool several_modes_ = false;
  ScenarioConfig scenario_;
  nlohmann::json entries_ = nlohmann::json::array();
};

}  // namespace conchrc::app::video

#endif  // CONCHRC_APP_VIDEO_VIDEO_BATCH_H_
