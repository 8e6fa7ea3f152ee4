#include "app/video/run_video.h"

#include <unistd.h>

#include <cmath>
#include <cstdio>

namespace conchrc::app::video {
namespace {

using Clock = std::chrono::steady_clock;

// A frame time within this of the nearest-state boundary counts as reached (the rounding of
// accumulated time steps).
constexpr double kTimeSlack = 1e-9;

double Seconds(Clock::duration duration) { return std::chrono::duration<double>(duration).count(); }

}  // namespace

RunVideo::RunVideo(const ResolvedVideo& video, std::filesystem::path path,
                   const twin::TextureSource* textures, const planning::Model* graphs)
    : video_(video),
      textures_(textures),
      sink_(std::move(path), video.raw, video.width, video.height, video.fps, video.encoder_thread,
            video.preset),
      terminal_(isatty(STDERR_FILENO) != 0),
      wall_start_(Clock::now()),
      last_line_(wall_start_) {
  if (graphs != nullptr) overlay_.SetGraphs(*graphs);
}

bool RunVideo::OnStep(const mjModel& model, const mjData& data) {
  // frame k shows the state nearest t_k: this step's, once t_k is less than half a step ahead
  const double reach = data.time + 0.5 * model.opt.timestep + kTimeSlack;
  cv::Mat* frame = nullptr;  // rendered once per step, however many frame times it stands for
  while (FrameTime(frames_) < reach &&
         (video_.end < 0.0 || FrameTime(frames_) <= video_.end + kTimeSlack)) {
    if (frame == nullptr) {
      if (!composer_) {
        composer_ = std::make_unique<FrameComposer>(
            textures_ != nullptr ? twin::RenderModel(model, *textures_) : twin::RenderModel(model),
            video_);
      }
      frame = &composer_->Compose(data);
      if (video_.overlay) DrawOverlay(*frame, overlay_, data.time);
    }
    sink_.Write(*frame);
    ++frames_;
    Progress(data.time, false);
  }
  return true;
}

void RunVideo::OnEvent(const nlohmann::json& event) { overlay_.Apply(event); }

void RunVideo::Progress(double time, bool last) {
  const Clock::time_point now = Clock::now();
  const double wall = Seconds(now - wall_start_);
  // the simulated length: --video-end, else extrapolated from the objects inspected so far
  double length = video_.end;
  if (length < 0.0 && overlay_.objects_done > 0 && overlay_.objects > 0) {
    length = time * overlay_.objects / overlay_.objects_done;
  }
  const double covered = time - video_.start;
  const double fraction =
      length > video_.start && covered > 0 ? std::min(1.0, covered / (length - video_.start)) : 0;
  char left[32] = "?";
  if (fraction > 0.0) std::snprintf(left, sizeof left, "%.0f s", wall * (1 - fraction) / fraction);
  if (terminal_) {
    if (!last && Seconds(now - last_line_) < 0.25) return;
    last_line_ = now;
    std::fprintf(stderr, "\rvideo %s: %lld frames, %.1f s simulated, about %s left   %s",
                 sink_.path().filename().c_str(), frames_, time, last ? "0 s" : left,
                 last ? "\n" : "");
    return;
  }
  const int decile = last ? 10 : static_cast<int>(fraction * 10.0);
  if (decile <= last_decile_) return;
  last_decile_ = decile;
  std::fprintf(stderr, "video %s: %d %%, %lld frames, %.1f s simulated, about %s left\n",
               sink_.path().filename().c_str(), 10 * decile, frames_, time, last ? "0 s" : left);
}

nlohmann::json RunVideo::Finish() {
  Progress(frames_ > 0 ? FrameTime(frames_ - 1) : video_.start, true);
  sink_.Close();
  if (frames_ == 0) {
    std::fprintf(stderr,
                 "conchrc: warning: --video %s has no frame (the run ended before %.3f s)\n",
                 sink_.path().c_str(), video_.start);
  }
  return {{"file", sink_.path().string()},
          {"codec", sink_.codec()},
          {"width", video_.width},
          {"height", video_.height},
          {"fps", video_.fps},
          {"speed", video_.speed},
          {"frames", frames_},
          {"cameras", video_.camera_names},
          {"start", video_.start},
          {"end", frames_ > 0 ? FrameTime(frames_ - 1) : video_.start}};
}

}  // namespace conchrc::app::video
