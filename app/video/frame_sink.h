// Where video frames go: an MP4 file through OpenCV's FFmpeg back end, or raw rgb24 frames.
//
// MP4: H.264 (fourcc avc1, FFmpeg's libx264 encoder in Debian) when OpenCV's FFmpeg can open it,
// else MPEG-4 part 2 (fourcc mp4v) with a warning on stderr naming the codec used.
// Raw: the frames back to back, rows top-down, 3 bytes per pixel R, G, B (ffmpeg's rawvideo
// rgb24), and beside it "<path>.json": {"format": "rgb24", "width", "height", "fps", "frames",
// "frame_bytes", "ffmpeg": a command line that encodes the file}.
//
// Nothing half-written: frames go to "<stem>.partial<ext>"; Close() renames it (and writes the
// header) into place. A sink destroyed without Close() deletes the partial file.
#ifndef CONCHRC_APP_VIDEO_FRAME_SINK_H_
#define CONCHRC_APP_VIDEO_FRAME_SINK_H_

#include <cstdio>
#include <filesystem>
#include <opencv2/core.hpp>
#include <opencv2/videoio.hpp>
#include <string>

namespace conchrc::app::video {

class FrameSink {
 public:
  // Opens the partial output. Throws VideoOptionError naming --video when it cannot be created
  // (no usable encoder, an unwritable folder).
  FrameSink(std::filesystem::path path, bool raw, int width, int height, double fps);
  ~FrameSink();
  FrameSink(const FrameSink&) = delete;
  FrameSink& operator=(const FrameSink&) = delete;

  // Appends one frame (CV_8UC3 BGR of the constructor's size). Throws std::runtime_error when
  // the disk refuses.
  void Write(const cv::Mat& bgr);

  // Finishes the file and moves it into place; idempotent. Throws std::runtime_error on failure
  // (the partial file is then deleted).
  void Close();

  const std::filesystem::path& path() const { return path_; }
  const std::string& codec() const { return codec_; }  // "avc1", "mp4v" or "rgb24"
  long long frames() const { return frames_; }

 private:
  void Discard() noexcept;

  std::filesystem::path path_, partial_;
  bool raw_ = false;
  int width_ = 0, height_ = 0;
  double fps_ = 0.0;
  std::string codec_;
  cv::VideoWriter writer_;
  std::FILE* file_ = nullptr;
  cv::Mat rgb_;
  long long frames_ = 0;
  bool closed_ = false;
};

}  // namespace conchrc::app::video

#endif  // CONCHRC_APP_VIDEO_FRAME_SINK_H_
