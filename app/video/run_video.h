// The video of one run (`conchrc run --video`): a RunObserver that samples the run at exact
// simulated times and writes overlay-annotated frames to a FrameSink.
//
// Frame k stands for simulated time t_k = start + k * speed / fps (k = 0, 1, ...; speed is the
// time-lapse factor) and shows the physics state nearest t_k: the step whose time is within half
// a timestep of it (a step that crosses several frame times gives each of them its state). The
// same seed gives the same frames. Frames stop after --video-end or at the run's end.
//
// Progress on stderr: when stderr is a terminal a line rewritten in place (frames written,
// simulated time, estimated wall time left); otherwise one line per 10 % of the estimated
// simulated length (--video-end when given, else extrapolated from the objects inspected so far).
#ifndef CONCHRC_APP_VIDEO_RUN_VIDEO_H_
#define CONCHRC_APP_VIDEO_RUN_VIDEO_H_

#include <chrono>
#include <filesystem>
#include <memory>
#include <nlohmann/json.hpp>
#include <string>

#include "app/scenario/scenario_run.h"
#include "app/video/frame_composer.h"
#include "app/video/frame_sink.h"
#include "app/video/overlay.h"
#include "app/video/video_options.h"
#include "planning/model.h"

namespace conchrc::app::video {

class RunVideo : public RunObserver {
 public:
  // Opens the output (FrameSink) at once; the renderer is made at the first step, on the run's
  // model, with the full texture images of `textures` (may be null: the model's own; the
  // cell's: Cell::textures(), outliving this). `video` must have been resolved against the
  // cell's model. `graphs` (may be null) names the nodes solved arcs reach
  // (OverlayState::SetGraphs).
  RunVideo(const ResolvedVideo& video, std::filesystem::path path,
           const twin::TextureSource* textures, const planning::Model* graphs = nullptr);

  bool OnStep(const mjModel& model, const mjData& data) override;
  void OnEvent(const nlohmann::json& event) override;

  // Closes the file and returns its manifest entry: {"file", "codec", "width", "height", "fps",
  // "speed", "frames", "start", "end"} (end: the last frame's simulated time).
  nlohmann::json Finish();

  long long frames() const { return frames_; }

 private:
  double FrameTime(long long k) const { return video_.start + k * video_.speed / video_.fps; }
  void Progress(double time, bool last);

  ResolvedVideo video_;
  const twin::TextureSource* textures_ = nullptr;
  FrameSink sink_;
  OverlayState overlay_;
  std::unique_ptr<FrameComposer> composer_;
  long long frames_ = 0;
  bool terminal_ = false;
  int last_decile_ = 0;
  std::chrono::steady_clock::time_point wall_start_;
  std::chrono::steady_clock::time_point last_line_;
};

}  // namespace conchrc::app::video

#endif  // CONCHRC_APP_VIDEO_RUN_VIDEO_H_
