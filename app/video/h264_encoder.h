// H.264 in an MP4 file through FFmpeg's own libraries (libavformat's mp4 muxer, libavcodec's
// libx264 encoder; BGR -> YUV 4:2:0 by OpenCV), with x264's speed preset chosen by the caller.
//
// Why not OpenCV's VideoWriter: OpenCV 4.6 opens the encoder without options (no preset, no
// rate factor; OPENCV_FFMPEG_WRITER_OPTIONS only feeds its hardware-acceleration choice), so x264
// runs its default "medium" preset in bitrate mode: measured 5-7 ms of CPU a 640x480 frame, about
// a tenth of a recorded frame on the software renderer (docs/benchmarks.md). OpenCV's writer
// stays the fallback when libx264 is missing (FrameSink).
//
// The stream: yuv420p, BT.601 limited range (what OpenCV's writer wrote and its reader assumes),
// constant rate factor `crf`, frame k at pts k in a time base of 1/fps (the frame rate as a
// rational within 1e-6), one encoder thread (x264's own threads would make a file depend on timing
// less obviously and cost CPU in synchronisation; the caller runs the encoder on a thread of its
// own), so the same frames give the same file, byte for byte.
#ifndef CONCHRC_APP_VIDEO_H264_ENCODER_H_
#define CONCHRC_APP_VIDEO_H264_ENCODER_H_

#include <array>
#include <filesystem>
#include <memory>
#include <opencv2/core.hpp>
#include <stdexcept>
#include <string>
#include <string_view>

namespace conchrc::app::video {

// x264's speed presets, fastest first (x264 --help).
inline constexpr std::array<std::string_view, 10> kH264Presets = {
    "ultrafast", "superfast", "veryfast", "faster",   "fast",
    "medium",    "slow",      "slower",   "veryslow", "placebo"};

class H264Encoder {
 public:
  // True when FFmpeg's libavcodec has the libx264 encoder.
  static bool Available();

  // Creates `path` (MP4) for width x height (even, positive) frames at `fps` (> 0). `preset`: one
  // of kH264Presets; `crf`: 0..51 (x264's constant rate factor; 23 is its default). Throws
  // std::runtime_error naming the file when the encoder or the file cannot be opened (the file
  // is then removed).
  H264Encoder(const std::filesystem::path& path, int width, int height, double fps,
              const std::string& preset, int crf);
  // Without Finish() the file is closed as far as written (not a playable MP4); the caller
  // deletes it.
  ~H264Encoder();
  H264Encoder(const H264Encoder&) = delete;
  H264Encoder& operator=(const H264Encoder&) = delete;

  // Encodes one CV_8UC3 BGR frame of the constructor's size. Throws std::runtime_error when the
  // encoder or the disk refuses.
  void Write(const cv::Mat& bgr);
  // Drains the encoder, writes the MP4 index and closes the file; idempotent. Throws
  // std::runtime_error on failure.
  void Finish();

 private:
  struct Av;  // FFmpeg's contexts (kept out of this header)
  void Drain(bool flushing);

  std::filesystem::path path_;
  int width_ = 0, height_ = 0;
  long long next_pts_ = 0;
  cv::Mat yuv_;  // the frame in I420, reused
  bool finished_ = false;
  std::unique_ptr<Av> av_;
};

}  // namespace conchrc::app::video

#endif  // CONCHRC_APP_VIDEO_H264_ENCODER_H_
