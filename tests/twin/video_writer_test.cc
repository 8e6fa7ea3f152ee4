#include "twin/video_writer.h"

#include <gtest/gtest.h>
#include <unistd.h>

#include <filesystem>
#include <fstream>
#include <memory>
#include <opencv2/imgcodecs.hpp>
#include <opencv2/videoio.hpp>
#include <stdexcept>
#include <string>

#include "tests/mujoco_fixture.h"
#include "twin/egl_context.h"
#include "twin/mujoco_handles.h"
#include "twin/offscreen_renderer.h"

namespace conchrc::twin {
namespace {

// A top-down camera over a red box at world (-0.3, +0.3): upper left in the image.
constexpr const char* kScene = R"(
<mujoco>
  <option timestep="0.002"/>
  <visual><global offwidth="160" offheight="120"/><quality shadowsize="512"/></visual>
  <worldbody>
    <light pos="0 0 3" dir="0 0 -1" directional="true"/>
    <geom type="plane" size="3 3 0.1" rgba="0.5 0.5 0.5 1"/>
    <geom type="box" pos="-0.3 0.3 0.1" size="0.1 0.1 0.1" rgba="1 0 0 1"/>
    <camera name="top" pos="0 0 2"/>
  </worldbody>
</mujoco>)";

// Fraction of strongly red pixels in the upper-left and in the other three quadrants.
void ExpectRedUpperLeftOnly(const cv::Mat& bgr) {
  ASSERT_FALSE(bgr.empty());
  int upper_left = 0;
  int elsewhere = 0;
  for (int r = 0; r < bgr.rows; ++r) {
    for (int c = 0; c < bgr.cols; ++c) {
      const cv::Vec3b p = bgr.at<cv::Vec3b>(r, c);
      if (p[2] > 120 && p[1] < p[2] / 3 && p[0] < p[2] / 3) {
        (r < bgr.rows / 2 && c < bgr.cols / 2 ? upper_left : elsewhere) += 1;
      }
    }
  }
  EXPECT_GT(upper_left, 50);
  EXPECT_EQ(elsewhere, 0);
}

class VideoWriterTest : public testing::MujocoTest {
 protected:
  void SetUp() override {
    MujocoTest::SetUp();
    model_ = LoadModelFromString(kScene);
    data_ = MakeData(*model_);
    mj_forward(model_.get(), data_.get());
    renderer_ = std::make_unique<OffscreenRenderer>(context_, *model_);
    dir_ = std::filesystem::temp_directory_path() /
           ("conchrc_video_test_" + std::to_string(::getpid()) + "_" +
            ::testing::UnitTest::GetInstance()->current_test_info()->name());
    std::filesystem::remove_all(dir_);
    std::filesystem::create_directories(dir_);
  }
  void TearDown() override {
    std::filesystem::remove_all(dir_);
    MujocoTest::TearDown();
  }
  // Steps until `seconds` of simulated time, calling Update before the first step and after each.
  void Run(VideoWriter& writer, double seconds) {
    writer.Update(data_.get());
    while (data_->time < seconds - 1e-9) {
      mj_step(model_.get(), data_.get());
      writer.Update(data_.get());
    }
  }
  VideoConfig Config(double fps) const {
    VideoConfig config;
    config.camera = "top";
    config.width = 160;
    config.height = 120;
    config.fps = fps;
    return config;
  }

  EglContext context_;
  MjModelPtr model_;
  MjDataPtr data_;
  std::unique_ptr<OffscreenRenderer> renderer_;
  std::filesystem::path dir_;
};

TEST_F(VideoWriterTest, PngFolderHasOneUprightFramePerSimulatedFramePeriod) {
  const std::filesystem::path out = dir_ / "frames";
  {
    VideoWriter writer(*renderer_, out, Config(10.0));
    Run(writer, 0.5);
    EXPECT_EQ(writer.frames_written(), 6);  // t = 0, 0.1, ..., 0.5
    EXPECT_FALSE(std::filesystem::exists(out)) << "only the partial output exists before Close";
  }
  ASSERT_TRUE(std::filesystem::is_directory(out));
  int files = 0;
  for ([[maybe_unused]] const auto& entry : std::filesystem::directory_iterator(out)) ++files;
  EXPECT_EQ(files, 6);
  ExpectRedUpperLeftOnly(cv::imread((out / "frame_000000.png").string()));
  EXPECT_TRUE(std::filesystem::exists(out / "frame_000005.png"));
  EXPECT_FALSE(std::filesystem::exists(dir_ / "frames.partial"));
}

TEST_F(VideoWriterTest, AviDecodesWithTheRightFrameCountSizeAndOrientation) {
  const std::filesystem::path out = dir_ / "run.avi";
  VideoWriter writer(*renderer_, out, Config(20.0));
  Run(writer, 1.0);
  writer.Close();
  EXPECT_EQ(writer.frames_written(), 21);
  EXPECT_FALSE(std::filesystem::exists(dir_ / "run.partial.avi"));

  cv::VideoCapture capture(out.string());
  ASSERT_TRUE(capture.isOpened());
  EXPECT_NEAR(capture.get(cv::CAP_PROP_FPS), 20.0, 1e-6);
  cv::Mat first;
  ASSERT_TRUE(capture.read(first));
  EXPECT_EQ(first.cols, 160);
  EXPECT_EQ(first.rows, 120);
  ExpectRedUpperLeftOnly(first);
  int frames = 1;
  cv::Mat frame;
  while (capture.read(frame)) ++frames;
  EXPECT_EQ(frames, 21);
}

TEST_F(VideoWriterTest, StepsLongerThanTheFramePeriodRepeatTheCurrentState) {
  model_->opt.timestep = 0.25;  // each step crosses two or three frame times at 10 fps
  VideoWriter writer(*renderer_, dir_ / "frames", Config(10.0));
  EXPECT_EQ(writer.Update(data_.get()), 1);  // t = 0
  mj_step(model_.get(), data_.get());
  EXPECT_EQ(writer.Update(data_.get()), 2);  // t = 0.25: frames for 0.1 and 0.2
  mj_step(model_.get(), data_.get());
  EXPECT_EQ(writer.Update(data_.get()), 3);  // t = 0.5: frames for 0.3, 0.4 and 0.5
  EXPECT_NEAR(writer.next_frame_time(), 0.6, 1e-12);
}

TEST_F(VideoWriterTest, BadSettingsAreClearErrorsAndLeaveNothingBehind) {
  EXPECT_THROW(VideoWriter(*renderer_, dir_ / "a.avi", Config(0.0)), VideoError);
  EXPECT_THROW(VideoWriter(*renderer_, dir_ / "a.gif", Config(10.0)), VideoError);
  EXPECT_THROW(VideoWriter(*renderer_, dir_ / "missing" / "a.avi", Config(10.0)), VideoError);
  VideoConfig unknown = Config(10.0);
  unknown.camera = "overview";
  EXPECT_THROW(VideoWriter(*renderer_, dir_ / "a.avi", unknown), UnknownCameraError);
  VideoConfig oversize = Config(10.0);
  oversize.width = 1280;
  EXPECT_THROW(VideoWriter(*renderer_, dir_ / "a.avi", oversize), RenderSizeError);
  std::filesystem::create_directories(dir_ / "taken");
  std::ofstream(dir_ / "taken" / "keep.txt") << "user data";
  EXPECT_THROW(VideoWriter(*renderer_, dir_ / "taken", Config(10.0)), VideoError);
  EXPECT_TRUE(std::filesystem::exists(dir_ / "taken" / "keep.txt"));
  try {
    VideoWriter(*renderer_, dir_ / "a.gif", Config(10.0));
  } catch (const std::invalid_argument& error) {
    EXPECT_NE(std::string(error.what()).find(".avi"), std::string::npos) << error.what();
  }
  int entries = 0;
  for ([[maybe_unused]] const auto& entry : std::filesystem::directory_iterator(dir_)) ++entries;
  EXPECT_EQ(entries, 1);  // only the user's folder
}

TEST_F(VideoWriterTest, AnExceptionDuringRecordingDiscardsThePartialOutput) {
  const std::filesystem::path out = dir_ / "run.avi";
  try {
    VideoWriter writer(*renderer_, out, Config(10.0));
    Run(writer, 0.2);
    throw std::runtime_error("simulated failure");
  } catch (const std::runtime_error&) {
  }
  EXPECT_FALSE(std::filesystem::exists(out));
  EXPECT_FALSE(std::filesystem::exists(dir_ / "run.partial.avi"));
}

}  // namespace
}  // namespace conchrc::twin
