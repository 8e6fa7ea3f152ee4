// app/video/frame_sink: the encoder on a second thread writes the very file the run's thread
// writes, frames in order, and a sink dropped without Close leaves nothing.
#include "app/video/frame_sink.h"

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

constexpr int kWidth = 320, kHeight = 180, kFrames = 24;

// Frame k: a grey level of its own (8 + 10 k) and a moving bar, so order and content show.
cv::Mat FrameNumber(int k) {
  cv::Mat frame(kHeight, kWidth, CV_8UC3, cv::Scalar::all(8 + 10 * k));
  cv::rectangle(frame, cv::Rect(10 * k, 40, 12, 100), cv::Scalar(0, 0, 255), cv::FILLED);
  return frame;
}

// Writes the frames through one reused image, as RunVideo does (the sink must copy it).
void WriteAll(const fs::path& path, bool raw, bool threaded) {
  FrameSink sink(path, raw, kWidth, kHeight, 30.0, threaded);
  cv::Mat reused(kHeight, kWidth, CV_8UC3);
  for (int k = 0; k < kFrames; ++k) {
    FrameNumber(k).copyTo(reused);
    sink.Write(reused);
    reused.setTo(cv::Scalar::all(0));  // overwritten at once, as the next frame would be
  }
  EXPECT_EQ(sink.frames(), kFrames);
  sink.Close();
}

TEST(FrameSink, SecondThreadWritesTheSameRawFileInOrder) {
  const TempFolder folder;
  WriteAll(folder / "sync.rgb", true, false);
  WriteAll(folder / "thread.rgb", true, true);
  const std::string sync = ReadFile(folder / "sync.rgb");
  ASSERT_EQ(sync.size(), std::size_t{3} * kWidth * kHeight * kFrames);
  EXPECT_TRUE(sync == ReadFile(folder / "thread.rgb"));
  for (int k = 0; k < kFrames; ++k) {  // frame k's grey level, in RGB at its first pixel
    EXPECT_EQ(static_cast<unsigned char>(sync[std::size_t{3} * kWidth * kHeight * k]), 8 + 10 * k);
  }
}

TEST(FrameSink, SecondThreadWritesTheSameMp4InOrder) {
  const TempFolder folder;
  WriteAll(folder / "sync.mp4", false, false);
  WriteAll(folder / "thread.mp4", false, true);
  const std::string sync = ReadFile(folder / "sync.mp4");
  EXPECT_GT(sync.size(), 1000u);
  EXPECT_TRUE(sync == ReadFile(folder / "thread.mp4")) << "the two MP4 files differ";
  cv::VideoCapture capture((folder / "thread.mp4").string(), cv::CAP_FFMPEG);
  ASSERT_TRUE(capture.isOpened());
  cv::Mat frame;
  int k = 0;
  for (; capture.read(frame); ++k) {
    ASSERT_LT(k, kFrames);
    EXPECT_NEAR(frame.at<cv::Vec3b>(5, kWidth - 5)[1], 8 + 10 * k, 3) << "frame " << k;
  }
  EXPECT_EQ(k, kFrames);
}

TEST(FrameSink, DroppedWithoutCloseLeavesNoFile) {
  const TempFolder folder;
  {
    FrameSink sink(folder / "v.mp4", false, kWidth, kHeight, 30.0, true);
    for (int k = 0; k < 3; ++k) sink.Write(FrameNumber(k));
  }
  EXPECT_TRUE(fs::is_empty(folder.path()));
}

}  // namespace
}  // namespace conchrc::app::video
