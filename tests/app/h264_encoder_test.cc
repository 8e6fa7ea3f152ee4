// app/video/h264_encoder: H.264 MP4 files OpenCV reads back with their frame count, size, frame
// rate (also one that is no integer) and content; the same frames give the same bytes; a bad
// preset or an uncreatable file is refused and leaves nothing.
#include "app/video/h264_encoder.h"

#include <gtest/gtest.h>

#include <filesystem>
#include <opencv2/imgproc.hpp>
#include <opencv2/videoio.hpp>
#include <string>

#include "temp_folder.h"

namespace conchrc::app::video {
namespace {

namespace fs = std::filesystem;
using testing::ReadFile;
using testing::TempFolder;

constexpr int kWidth = 320, kHeight = 240, kFrames = 20;

// Frame k: a grey level of its own and a red bar moving right.
cv::Mat FrameNumber(int k) {
  cv::Mat frame(kHeight, kWidth, CV_8UC3, cv::Scalar::all(20 + 10 * k));
  cv::rectangle(frame, cv::Rect(12 * k, 60, 16, 120), cv::Scalar(0, 0, 255), cv::FILLED);
  return frame;
}

void Encode(const fs::path& path, double fps, const std::string& preset) {
  H264Encoder encoder(path, kWidth, kHeight, fps, preset, 23);
  for (int k = 0; k < kFrames; ++k) encoder.Write(FrameNumber(k));
  encoder.Finish();
}

TEST(H264Encoder, WritesAnMp4OpenCvReadsBackFrameByFrame) {
  if (!H264Encoder::Available()) GTEST_SKIP() << "libavcodec has no libx264";
  const TempFolder folder;
  for (const char* preset : {"ultrafast", "veryfast", "medium"}) {
    const fs::path path = folder / (std::string(preset) + ".mp4");
    const double fps = 1.0 / 0.034;  // mujoco-record's rate at 2 ms steps: no integer
    Encode(path, fps, preset);
    cv::VideoCapture capture(path.string(), cv::CAP_FFMPEG);
    ASSERT_TRUE(capture.isOpened()) << preset;
    EXPECT_EQ(capture.get(cv::CAP_PROP_FRAME_WIDTH), kWidth);
    EXPECT_EQ(capture.get(cv::CAP_PROP_FRAME_HEIGHT), kHeight);
    EXPECT_NEAR(capture.get(cv::CAP_PROP_FPS), fps, 1e-3) << preset;
    cv::Mat frame, difference;
    int k = 0;
    for (; capture.read(frame); ++k) {
      ASSERT_LT(k, kFrames);
      cv::absdiff(frame, FrameNumber(k), difference);
      EXPECT_LT(cv::mean(difference)[2], 3.0) << preset << " frame " << k;
      EXPECT_NEAR(frame.at<cv::Vec3b>(5, kWidth - 5)[1], 20 + 10 * k, 3) << preset << " " << k;
    }
    EXPECT_EQ(k, kFrames) << preset;
  }
  // a faster preset writes a larger file for the same frames
  EXPECT_GT(fs::file_size(folder / "ultrafast.mp4"), fs::file_size(folder / "medium.mp4"));
}

TEST(H264Encoder, TheSameFramesGiveTheSameBytes) {
  if (!H264Encoder::Available()) GTEST_SKIP() << "libavcodec has no libx264";
  const TempFolder folder;
  Encode(folder / "a.mp4", 30.0, "veryfast");
  Encode(folder / "b.mp4", 30.0, "veryfast");
  const std::string a = ReadFile(folder / "a.mp4");
  EXPECT_GT(a.size(), 1000u);
  EXPECT_TRUE(a == ReadFile(folder / "b.mp4"));
}

TEST(H264Encoder, RefusesABadPresetOrFileAndLeavesNothing) {
  if (!H264Encoder::Available()) GTEST_SKIP() << "libavcodec has no libx264";
  const TempFolder folder;
  try {
    H264Encoder encoder(folder / "v.mp4", kWidth, kHeight, 30.0, "warp", 23);
    ADD_FAILURE() << "a preset x264 does not have was accepted";
  } catch (const std::runtime_error& error) {
    EXPECT_NE(std::string(error.what()).find("'warp'"), std::string::npos) << error.what();
  }
  EXPECT_THROW(H264Encoder(folder / "missing" / "v.mp4", kWidth, kHeight, 30.0, "veryfast", 23),
               std::runtime_error);
  EXPECT_THROW(H264Encoder(folder / "odd.mp4", kWidth + 1, kHeight, 30.0, "veryfast", 23),
               std::runtime_error);
  EXPECT_TRUE(fs::is_empty(folder.path()));
}

}  // namespace
}  // namespace conchrc::app::video
