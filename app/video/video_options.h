// The recording options of `conchrc run --video ...` and their checks.
//
// Every check happens before the run starts and before any output file is created, so a bad
// option costs nothing and leaves nothing behind: VideoOptionError (a std::invalid_argument, exit
// code 2) names the option and what was expected.
#ifndef CONCHRC_APP_VIDEO_VIDEO_OPTIONS_H_
#define CONCHRC_APP_VIDEO_VIDEO_OPTIONS_H_

#include <mujoco/mujoco.h>

#include <CLI/CLI.hpp>
#include <cstdint>
#include <filesystem>
#include <stdexcept>
#include <string>
#include <vector>

#include "twin/offscreen_renderer.h"

namespace conchrc::app::video {

class VideoOptionError : public std::invalid_argument {
 public:
  using std::invalid_argument::invalid_argument;
};

inline constexpr const char* kFreeCameraName = "free";
// ResolvedVideo::camera_ids of the free camera
inline constexpr int kFreeCameraId = -1;

struct VideoOptions {
  // --video: the output file (one run), or a folder receiving video-<seed>.mp4 per seed (a batch,
  // or a path that is an existing folder); empty: no recording.
  std::string path;
  bool raw = false;  // --video-raw: rgb24 frames (no container) + "<path>.json" header
  // --video-camera: model camera names, comma-separated; several are tiled in one frame.
  // kFreeCameraName (unless the model has a camera of that name): MuJoCo's default free camera,
  // the view mujoco-record records (twin::DefaultFreeCamera).
  std::string cameras = "overview";
  double fps = 30.0;             // --video-fps: video frames per second, in (0, 240]
  std::string size = "640x360";  // --video-size WxH: the whole frame, pixels
  double start = 0.0;            // --video-start: simulated s of the first frame, >= 0
  double end = -1.0;             // --video-end: simulated s after which no frame; < 0: run's end
  double speed = 1.0;            // --video-speed: simulated seconds per video second, > 0
  bool overlay = true;           // --video-no-overlay clears it
  // --video-samples: multisampling of the recording renderer's buffer, 0..16; -1: the model's
  // (<visual><quality offsamples/>, MuJoCo's default 4)
  int samples = -1;
  bool encoder_thread = true;  // --video-sync-encode clears it: encode on the run's thread
  // --video-preset: x264's speed preset for H.264 (kH264Presets); empty: FrameSink's default
  std::string preset;
};

// Registers the options above on `command`.
void AddVideoOptions(CLI::App* command, VideoOptions* options);

// The options after their checks against the model (the cameras resolved to ids).
struct ResolvedVideo {
  std::vector<std::string> camera_names;
  std::vector<int> camera_ids;
  int width = 0, height = 0;            // the whole frame
  int columns = 1, rows = 1;            // the tiling of the cameras
  int tile_width = 0, tile_height = 0;  // one camera's image
  double fps = 30.0, start = 0.0, end = -1.0, speed = 1.0;
  bool raw = false;
  bool overlay = true;
  twin::RenderQuality quality;  // the recording renderer's buffer (see AddVideoOptions)
  bool encoder_thread = true;
  std::string preset;  // x264's, checked against kH264Presets
};

// Parses "WxH" (positive integers). Throws VideoOptionError naming --video-size.
void ParseVideoSize(const std::string& text, int* width, int* height);

// Checks every option against `model` (its cameras, its offscreen buffer
// <visual><global offwidth offheight>): an unknown camera names --video-camera and lists the
// model's cameras; a tile larger than the buffer names --video-size; a non-positive or
// non-finite fps names --video-fps; likewise --video-start, --video-end, --video-speed; an
// unknown x264 preset names --video-preset.
ResolvedVideo ResolveVideoOptions(const VideoOptions& options, const mjModel& model);

// Where the video of `seed` in `mode` goes: `options.path` itself for a single run, else
// <path>/video-<seed>.mp4 (video-<seed>-<mode>.mp4 when both modes run; .rgb when raw).
// `batch` is true when several runs share the option (or the path is an existing folder).
std::filesystem::path VideoPathFor(const VideoOptions& options, bool batch, std::uint64_t seed,
                                   const std::string& mode, bool several_modes);

// Checks that the output can be created: its folder exists (or, for a batch folder, can be
// created) and is writable. Throws VideoOptionError naming --video. Creates nothing but the
// batch folder.
void CheckVideoOutput(const VideoOptions& options, bool batch);

}  // namespace conchrc::app::video

#endif  // CONCHRC_APP_VIDEO_VIDEO_OPTIONS_H_
