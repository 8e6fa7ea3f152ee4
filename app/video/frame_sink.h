// Where video frames go: an MP4 file, or raw rgb24 frames.
//
// MP4: through the codec module (app/video/codec_module.h, loaded when the first MP4 sink opens):
// H.264 through FFmpeg's libx264 at the given x264 preset (H264Encoder) when libavcodec has it;
// else OpenCV's FFmpeg back end: H.264 (fourcc avc1, x264's default preset) when it can open it,
// else MPEG-4 part 2 (fourcc mp4v), with a warning on stderr naming the codec used.
// Raw: the frames back to back, rows top-down, 3 bytes per pixel R, G, B (ffmpeg's rawvideo
// rgb24), and beside it "<path>.json": {"format": "rgb24", "width", "height", "fps", "frames",
// "frame_bytes", "ffmpeg": a command line that encodes the file}.
//
// Nothing half-written: frames go to "<stem>.partial<ext>"; Close() renames it (and writes the
// header) into place. A sink destroyed without Close() deletes the partial file.
//
// Encoding on a second thread (`threaded`, the default): Write copies the frame into one of a
// few reused buffers and returns; one worker encodes them in the order written, so the file is
// the one the run's thread would have written itself (tested byte for byte). Write blocks while
// kQueueDepth frames wait. An encoder or disk error on the worker is thrown by the next Write or
// by Close.
#ifndef CONCHRC_APP_VIDEO_FRAME_SINK_H_
#define CONCHRC_APP_VIDEO_FRAME_SINK_H_

#include <condition_variable>
#include <cstdio>
#include <deque>
#include <exception>
#include <filesystem>
#include <memory>
#include <mutex>
#include <opencv2/core.hpp>
#include <string>
#include <thread>
#include <vector>

#include "app/video/codec_module.h"
#include "app/video/h264_encoder.h"

namespace conchrc::app::video {

class FrameSink {
 public:
  // Opens the partial output. Throws VideoOptionError naming --video when it cannot be created
  // (no usable encoder, an unwritable folder).
  // `preset`: x264's speed preset for H.264 (kH264Presets); `crf` its constant rate factor.
  FrameSink(std::filesystem::path path, bool raw, int width, int height, double fps,
            bool threaded = true, const std::string& preset = kDefaultH264Preset,
            int crf = kDefaultH264Crf);
  ~FrameSink();
  FrameSink(const FrameSink&) = delete;
  FrameSink& operator=(const FrameSink&) = delete;

  // The recording's x264 settings unless told otherwise (docs/benchmarks.md: what each costs).
  static constexpr const char* kDefaultH264Preset = "veryfast";
  static constexpr int kDefaultH264Crf = 23;  // x264's default

  // Frames waiting for the encoder at most (threaded).
  static constexpr std::size_t kQueueDepth = 2;

  // Appends one frame (CV_8UC3 BGR of the constructor's size; copied, `bgr` may be reused at
  // once). Throws std::runtime_error when the disk refuses.
  void Write(const cv::Mat& bgr);

  // Finishes the file and moves it into place; idempotent. Throws std::runtime_error on failure
  // (the partial file is then deleted).
  void Close();

  const std::filesystem::path& path() const { return path_; }
  const std::string& codec() const { return codec_; }  // "avc1", "mp4v" or "rgb24"
  long long frames() const { return frames_; }

 private:
  void Open();  // the partial file and the encoder
  void Discard() noexcept;
  void Encode(const cv::Mat& bgr);  // the frame into the file (the worker's, or Write's)
  void Work();                      // the worker's loop
  void StopWorker() noexcept;

  std::filesystem::path path_, partial_;
  bool raw_ = false;
  int width_ = 0, height_ = 0;
  double fps_ = 0.0;
  std::string preset_;
  int crf_ = kDefaultH264Crf;
  std::string codec_;
  std::unique_ptr<Mp4Encoder> mp4_;  // the codec module's encoder (not raw)
  std::FILE* file_ = nullptr;
  cv::Mat rgb_;
  long long frames_ = 0;
  bool closed_ = false;
  // the worker and what it shares with Write
  std::thread worker_;
  std::mutex mutex_;
  std::condition_variable changed_;
  std::deque<cv::Mat> queue_;   // written, not yet encoded, oldest first
  std::vector<cv::Mat> spare_;  // encoded buffers for the next frames
  bool stopping_ = false;
  std::exception_ptr error_;
};

}  // namespace conchrc::app::video

#endif  // CONCHRC_APP_VIDEO_FRAME_SINK_H_
