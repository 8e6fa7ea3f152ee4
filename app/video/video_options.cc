#include "app/video/video_options.h"

#include <unistd.h>

#include <algorithm>
#include <charconv>
#include <cmath>
#include <sstream>
#include <system_error>

#include "app/video/frame_sink.h"
#include "app/video/h264_encoder.h"

namespace conchrc::app::video {
namespace {

namespace fs = std::filesystem;

// Frame rates beyond this are no video any player shows.
constexpr double kMaxFps = 240.0;

std::string Number(double value) {
  std::ostringstream text;
  text << value;
  return text.str();
}

std::vector<std::string> SplitCommas(const std::string& text) {
  std::vector<std::string> parts;
  std::string part;
  std::istringstream in(text);
  while (std::getline(in, part, ',')) parts.push_back(part);
  if (!text.empty() && text.back() == ',') parts.push_back("");
  return parts;
}

std::string CameraList(const mjModel& model) {
  std::string names;
  for (int i = 0; i < model.ncam; ++i) {
    const char* name = mj_id2name(&model, mjOBJ_CAMERA, i);
    if (name == nullptr || name[0] == '\0') continue;
    names += (names.empty() ? "" : ", ") + std::string(name);
  }
  return (names.empty() ? "the model has no named camera" : "the model's cameras are " + names) +
         " (and '" + kFreeCameraName + "', MuJoCo's default free camera)";
}

}  // namespace

void AddVideoOptions(CLI::App* command, VideoOptions* options) {
  command->add_option("--video", options->path,
                      "record the run into FILE (H.264 MP4); in a batch, or when FILE is a "
                      "folder: FOLDER/video-<seed>.mp4");
  command->add_flag("--video-raw", options->raw,
                    "write raw rgb24 frames (no container) and a JSON header FILE.json instead");
  command
      ->add_option("--video-camera", options->cameras,
                   std::string("model camera(s), comma-separated; several are tiled in one "
                               "frame; '") +
                       kFreeCameraName + "': MuJoCo's default free camera (mujoco-record's view)")
      ->capture_default_str();
  command->add_option("--video-fps", options->fps, "video frames per second")
      ->capture_default_str();
  command->add_option("--video-size", options->size, "frame size WxH in pixels")
      ->capture_default_str();
  command->add_option("--video-start", options->start, "simulated second of the first frame")
      ->capture_default_str();
  command->add_option("--video-end", options->end,
                      "simulated second after which no frame is recorded (default: the run's end)");
  command
      ->add_option("--video-speed", options->speed,
                   "time-lapse factor: simulated seconds shown per video second")
      ->capture_default_str();
  command->add_flag("--video-no-overlay{false}", options->overlay,
                    "no overlay (time, actions, nodes, inspection, gesture, fault)");
  command->add_option("--video-samples", options->samples,
                      "multisampling of the recording's renderer, 0 (none) .. 16; default: the "
                      "model's (MuJoCo's 4)");
  command->add_option("--video-preset", options->preset,
                      std::string("x264's speed preset for H.264, ultrafast .. veryslow (faster: "
                                  "less CPU, a larger file); default ") +
                          FrameSink::kDefaultH264Preset);
  command->add_flag("--video-sync-encode{false}", options->encoder_thread,
                    "encode on the run's thread instead of a second one (same file; for "
                    "measurements)");
}

void ParseVideoSize(const std::string& text, int* width, int* height) {
  const auto x = text.find('x');
  const auto parse = [](std::string_view part, int* value) {
    const auto [end, error] = std::from_chars(part.data(), part.data() + part.size(), *value);
    return error == std::errc() && end == part.data() + part.size() && *value > 0;
  };
  if (x == std::string::npos || !parse(std::string_view(text).substr(0, x), width) ||
      !parse(std::string_view(text).substr(x + 1), height)) {
    throw VideoOptionError("--video-size " + text +
                           ": expected WxH with positive integers, e.g. 640x360");
  }
}

ResolvedVideo ResolveVideoOptions(const VideoOptions& options, const mjModel& model) {
  ResolvedVideo video;
  if (!std::isfinite(options.fps) || options.fps <= 0.0 || options.fps > kMaxFps) {
    throw VideoOptionError("--video-fps " + Number(options.fps) +
                           ": expected frames per second in (0, " + Number(kMaxFps) + "]");
  }
  if (!std::isfinite(options.speed) || options.speed <= 0.0) {
    throw VideoOptionError("--video-speed " + Number(options.speed) +
                           ": expected a positive time-lapse factor (simulated s per video s)");
  }
  if (!std::isfinite(options.start) || options.start < 0.0) {
    throw VideoOptionError("--video-start " + Number(options.start) +
                           ": expected simulated seconds >= 0");
  }
  if (!std::isfinite(options.end) || (options.end >= 0.0 && options.end < options.start)) {
    throw VideoOptionError("--video-end " + Number(options.end) +
                           ": expected simulated seconds >= --video-start (" +
                           Number(options.start) + ")");
  }
  video.fps = options.fps;
  video.speed = options.speed;
  video.start = options.start;
  video.end = options.end;
  video.raw = options.raw;
  video.overlay = options.overlay;
  video.encoder_thread = options.encoder_thread;
  if (options.samples < -1 || options.samples > 16) {
    throw VideoOptionError("--video-samples " + std::to_string(options.samples) +
                           ": expected 0 (no multisampling) to 16");
  }
  video.quality.samples = options.samples;
  video.preset = options.preset.empty() ? FrameSink::kDefaultH264Preset : options.preset;
  if (std::find(kH264Presets.begin(), kH264Presets.end(), video.preset) == kH264Presets.end()) {
    std::string presets;
    for (std::string_view preset : kH264Presets) {
      presets += (presets.empty() ? "" : ", ") + std::string(preset);
    }
    throw VideoOptionError("--video-preset " + options.preset + ": expected one of x264's " +
                           presets);
  }

  for (const std::string& name : SplitCommas(options.cameras)) {
    int id = name.empty() ? -1 : mj_name2id(&model, mjOBJ_CAMERA, name.c_str());
    const bool free = id < 0 && name == kFreeCameraName;  // a model camera of the name wins
    if (free) id = kFreeCameraId;
    if (id < 0 && !free) {
      throw VideoOptionError("--video-camera " + options.cameras + ": unknown camera '" + name +
                             "'; " + CameraList(model));
    }
    video.camera_names.push_back(name);
    video.camera_ids.push_back(id);
  }
  if (video.camera_ids.empty()) {
    throw VideoOptionError("--video-camera: expected at least one camera; " + CameraList(model));
  }

  ParseVideoSize(options.size, &video.width, &video.height);
  // H.264 in 4:2:0 needs even sizes; the raw output would not, but one rule is simpler to state.
  if (video.width % 2 != 0 || video.height % 2 != 0) {
    throw VideoOptionError("--video-size " + options.size +
                           ": expected even width and height (H.264 encodes 2x2 colour blocks)");
  }
  // cameras on a grid as square as the count allows, wider than tall
  const int n = static_cast<int>(video.camera_ids.size());
  video.columns = static_cast<int>(std::ceil(std::sqrt(static_cast<double>(n))));
  video.rows = (n + video.columns - 1) / video.columns;
  video.tile_width = video.width / video.columns;
  video.tile_height = video.height / video.rows;
  if (video.tile_width < 16 || video.tile_height < 16) {
    throw VideoOptionError("--video-size " + options.size + ": too small for " + std::to_string(n) +
                           " cameras (each tile needs at least 16x16)");
  }
  const int max_width = model.vis.global.offwidth, max_height = model.vis.global.offheight;
  if (video.tile_width > max_width || video.tile_height > max_height) {
    throw VideoOptionError(
        "--video-size " + options.size + ": " +
        (n > 1 ? "each camera's tile of " + std::to_string(video.tile_width) + "x" +
                     std::to_string(video.tile_height) + " "
               : std::string()) +
        "exceeds the model's offscreen buffer of " + std::to_string(max_width) + "x" +
        std::to_string(max_height) +
        " pixels (raise render.offscreen_width / offscreen_height in the cell file)");
  }
  return video;
}

fs::path VideoPathFor(const VideoOptions& options, bool batch, std::uint64_t seed,
                      const std::string& mode, bool several_modes) {
  if (!batch) return options.path;
  std::string name = "video-" + std::to_string(seed);
  if (several_modes) name += "-" + mode;
  name += options.raw ? ".rgb" : ".mp4";
  return fs::path(options.path) / name;
}

void CheckVideoOutput(const VideoOptions& options, bool batch) {
  std::error_code error;
  const fs::path path(options.path);
  fs::path folder = batch ? path : path.parent_path();
  if (folder.empty()) folder = ".";
  if (batch && !fs::is_directory(folder, error)) {
    fs::create_directories(folder, error);
    if (error) {
      throw VideoOptionError("--video " + options.path + ": cannot create the folder (" +
                             error.message() + ")");
    }
  }
  if (!fs::is_directory(folder, error)) {
    throw VideoOptionError("--video " + options.path + ": folder " + folder.string() +
                           " does not exist");
  }
  if (::access(folder.c_str(), W_OK) != 0) {
    throw VideoOptionError("--video " + options.path + ": folder " + folder.string() +
                           " is not writable");
  }
  if (!batch && fs::is_directory(path, error)) {
    throw VideoOptionError("--video " + options.path + " is a folder: expected a file name");
  }
  if (!batch && !options.raw && path.extension() != ".mp4") {
    throw VideoOptionError("--video " + options.path +
                           ": expected a .mp4 file (or --video-raw for raw rgb24 frames)");
  }
}

}  // namespace conchrc::app::video
