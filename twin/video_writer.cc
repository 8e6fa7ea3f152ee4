#include "twin/video_writer.h"

#include <algorithm>
#include <cctype>
#include <cmath>
#include <cstdio>
#include <exception>
#include <opencv2/imgcodecs.hpp>
#include <opencv2/videoio.hpp>
#include <system_error>

namespace conchrc::twin {

struct VideoWriter::Sink {
  bool folder = false;  // numbered PNG frames instead of a video file
  cv::VideoWriter video;
};

namespace {

std::string Lower(std::string text) {
  std::transform(text.begin(), text.end(), text.begin(),
                 [](unsigned char c) { return static_cast<char>(std::tolower(c)); });
  return text;
}

// A frame is due when data->time has reached its time; the slack absorbs the rounding of
// accumulated time steps (500 steps of 2 ms end a hair below 1 s).
constexpr double kTimeSlack = 1e-9;

}  // namespace

VideoWriter::VideoWriter(OffscreenRenderer& renderer, const std::filesystem::path& path,
                         const VideoConfig& config)
    : renderer_(renderer),
      path_(path),
      config_(config),
      uncaught_at_construction_(std::uncaught_exceptions()),
      sink_(std::make_unique<Sink>()) {
  if (!std::isfinite(config_.fps) || config_.fps <= 0.0 || config_.fps > 1000.0) {
    throw VideoError("video fps " + std::to_string(config_.fps) + " for " + path_.string() +
                     " is invalid: expected frames per simulated second in (0, 1000]");
  }
  if (config_.camera.empty()) {
    throw VideoError("video " + path_.string() + ": no camera given; " +
                     "expected the name of a model camera");
  }
  camera_id_ = renderer_.CameraId(config_.camera);
  renderer_.CheckSize(config_.width, config_.height);

  const std::string extension = Lower(path_.extension().string());
  int fourcc = 0;
  if (extension == ".avi") {
    fourcc = cv::VideoWriter::fourcc('M', 'J', 'P', 'G');
  } else if (extension == ".mp4") {
    fourcc = cv::VideoWriter::fourcc('m', 'p', '4', 'v');
  } else if (extension.empty()) {
    sink_->folder = true;
  } else {
    throw VideoError("video output " + path_.string() + ": unsupported extension '" + extension +
                     "'; expected .avi (Motion-JPEG), .mp4 (MPEG-4) or a folder name without "
                     "extension (PNG frames)");
  }

  const std::filesystem::path parent =
      path_.has_parent_path() ? path_.parent_path() : std::filesystem::path(".");
  std::error_code error;
  if (!std::filesystem::is_directory(parent, error)) {
    throw VideoError("video output " + path_.string() + ": folder " + parent.string() +
                     " does not exist");
  }
  // Never replace a folder of the user's (or a file, in folder mode): only our own outputs.
  if (std::filesystem::exists(path_, error)) {
    const bool is_folder = std::filesystem::is_directory(path_, error);
    if (is_folder != sink_->folder || (is_folder && !std::filesystem::is_empty(path_, error))) {
      throw VideoError("video output " + path_.string() +
                       (is_folder ? " is an existing non-empty folder" : " is an existing file") +
                       "; choose a new path");
    }
  }
  partial_path_ = parent / (path_.stem().string() + ".partial" + path_.extension().string());
  std::filesystem::remove_all(partial_path_, error);  // left over by a killed earlier run

  if (sink_->folder) {
    if (!std::filesystem::create_directory(partial_path_, error)) {
      throw VideoError("video output " + path_.string() + ": cannot create folder " +
                       partial_path_.string() + " (" + error.message() + ")");
    }
  } else {
    sink_->video.open(partial_path_.string(), fourcc, config_.fps,
                      cv::Size(config_.width, config_.height), /*isColor=*/true);
    if (!sink_->video.isOpened()) {
      std::filesystem::remove(partial_path_, error);
      throw VideoError("video output " + path_.string() + ": OpenCV cannot open " +
                       partial_path_.string() + " for writing with codec " +
                       (extension == ".avi" ? "MJPG" : "mp4v"));
    }
  }
}

VideoWriter::~VideoWriter() {
  if (closed_) return;
  if (std::uncaught_exceptions() > uncaught_at_construction_) {
    Discard();
    return;
  }
  try {
    Close();
  } catch (const std::exception& error) {
    std::fprintf(stderr, "video writer: %s\n", error.what());
    Discard();
  }
}

double VideoWriter::next_frame_time() const { return frames_written_ / config_.fps; }

int VideoWriter::Update(mjData* data) {
  if (closed_) throw std::logic_error("VideoWriter::Update after Close for " + path_.string());
  int written = 0;
  cv::Mat bgr;  // rendered at most once per call, however many frame times were crossed
  while (data->time + kTimeSlack >= next_frame_time()) {
    if (bgr.empty()) {
      bgr = renderer_.RenderCameraId(data, camera_id_, config_.width, config_.height).bgr;
    }
    if (sink_->folder) {
      char name[32];
      std::snprintf(name, sizeof name, "frame_%06d.png", frames_written_);
      const std::filesystem::path file = partial_path_ / name;
      if (!cv::imwrite(file.string(), bgr)) {
        throw VideoError("video output " + path_.string() + ": cannot write " + file.string());
      }
    } else {
      sink_->video.write(bgr);
    }
    ++frames_written_;
    ++written;
  }
  return written;
}

void VideoWriter::Close() {
  if (closed_) return;
  closed_ = true;
  if (!sink_->folder) sink_->video.release();
  std::error_code error;
  if (sink_->folder) std::filesystem::remove(path_, error);  // only an empty folder (checked)
  std::filesystem::rename(partial_path_, path_, error);
  if (error) {
    const std::string reason = error.message();
    std::filesystem::remove_all(partial_path_, error);
    throw VideoError("video output " + path_.string() + ": cannot move " + partial_path_.string() +
                     " into place (" + reason + ")");
  }
}

void VideoWriter::Discard() noexcept {
  closed_ = true;
  if (!sink_->folder) sink_->video.release();
  std::error_code error;
  std::filesystem::remove_all(partial_path_, error);
}

}  // namespace conchrc::twin
