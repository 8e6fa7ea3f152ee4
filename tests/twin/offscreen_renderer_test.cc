#include "twin/offscreen_renderer.h"

#include <gtest/gtest.h>

#include <opencv2/core.hpp>
#include <opencv2/imgproc.hpp>
#include <string>
#include <thread>

#include "tests/mujoco_fixture.h"
#include "twin/egl_context.h"
#include "twin/mujoco_handles.h"

namespace conchrc::twin {
namespace {

// A camera 2 m above a floor, looking straight down (a MuJoCo camera looks along its -z axis with
// +y up in the image), so world +x is image right and world +y is image up. A red box sits at
// world (-0.3, +0.3), upper left in the image; a blue one at (+0.3, -0.3), lower right. Both are
// 0.2 m cubes resting on the floor, so their tops are 1.8 m from the camera plane.
constexpr const char* kMarkers = R"(
<mujoco>
  <visual>
    <global offwidth="400" offheight="300"/>
    <quality shadowsize="512"/>  <!-- the default 4096 shadow map makes each renderer cost ~1 s -->
  </visual>
  <worldbody>
    <light pos="0 0 3" dir="0 0 -1" directional="true"/>
    <geom name="floor" type="plane" size="3 3 0.1" rgba="0.5 0.5 0.5 1"/>
    <geom name="red" type="box" pos="-0.3 0.3 0.1" size="0.1 0.1 0.1" rgba="1 0 0 1"/>
    <geom name="blue" type="box" pos="0.3 -0.3 0.1" size="0.1 0.1 0.1" rgba="0 0 1 1"/>
    <camera name="top" pos="0 0 2"/>
    <camera name="side" pos="2 0 0.5" xyaxes="0 1 0 0 0 1"/>
  </worldbody>
</mujoco>)";

enum class Quadrant { kUpperLeft, kUpperRight, kLowerLeft, kLowerRight };

// Pixels of one strong colour (BGR channel index) in a quadrant of a BGR image.
int CountColour(const cv::Mat& bgr, int channel, Quadrant quadrant) {
  const int half_rows = bgr.rows / 2;
  const int half_cols = bgr.cols / 2;
  const bool upper = quadrant == Quadrant::kUpperLeft || quadrant == Quadrant::kUpperRight;
  const bool left = quadrant == Quadrant::kUpperLeft || quadrant == Quadrant::kLowerLeft;
  int count = 0;
  for (int r = upper ? 0 : half_rows; r < (upper ? half_rows : bgr.rows); ++r) {
    for (int c = left ? 0 : half_cols; c < (left ? half_cols : bgr.cols); ++c) {
      const cv::Vec3b pixel = bgr.at<cv::Vec3b>(r, c);
      bool strong = pixel[channel] > 120;
      for (int other = 0; other < 3; ++other) {
        if (other != channel) strong = strong && pixel[other] < pixel[channel] / 3;
      }
      count += strong ? 1 : 0;
    }
  }
  return count;
}

constexpr int kBlue = 0;  // BGR channel indices
constexpr int kRed = 2;

void ExpectMarkersUpright(const cv::Mat& bgr) {
  ASSERT_EQ(bgr.type(), CV_8UC3);
  EXPECT_GT(CountColour(bgr, kRed, Quadrant::kUpperLeft), 100);
  EXPECT_EQ(CountColour(bgr, kRed, Quadrant::kUpperRight), 0);
  EXPECT_EQ(CountColour(bgr, kRed, Quadrant::kLowerLeft), 0);
  EXPECT_EQ(CountColour(bgr, kRed, Quadrant::kLowerRight), 0);
  EXPECT_GT(CountColour(bgr, kBlue, Quadrant::kLowerRight), 100);
  EXPECT_EQ(CountColour(bgr, kBlue, Quadrant::kUpperLeft), 0);
  EXPECT_EQ(CountColour(bgr, kBlue, Quadrant::kUpperRight), 0);
  EXPECT_EQ(CountColour(bgr, kBlue, Quadrant::kLowerLeft), 0);
}

class OffscreenRendererTest : public testing::MujocoTest {
 protected:
  void SetUp() override {
    MujocoTest::SetUp();
    model_ = LoadModelFromString(kMarkers);
    data_ = MakeData(*model_);
    mj_forward(model_.get(), data_.get());
  }
  EglContext context_;
  MjModelPtr model_;
  MjDataPtr data_;
};

TEST_F(OffscreenRendererTest, NamedCameraFrameIsUprightBgrWithMarkersInTheirQuadrants) {
  OffscreenRenderer renderer(context_, *model_);
  EXPECT_EQ(renderer.max_width(), 400);
  EXPECT_EQ(renderer.max_height(), 300);
  const Frame frame = renderer.Render(data_.get(), "top", 400, 300);
  ASSERT_EQ(frame.bgr.cols, 400);
  ASSERT_EQ(frame.bgr.rows, 300);
  EXPECT_TRUE(frame.depth.empty());
  ExpectMarkersUpright(frame.bgr);
}

TEST_F(OffscreenRendererTest, SmallerThanTheBufferIsStillUpright) {
  OffscreenRenderer renderer(context_, *model_);
  const Frame frame = renderer.Render(data_.get(), "top", 160, 100);
  ASSERT_EQ(frame.bgr.cols, 160);
  ASSERT_EQ(frame.bgr.rows, 100);
  ExpectMarkersUpright(frame.bgr);
}

// A renderer that only draws small views can ask for a small buffer (inspection: 640x480 views
// of a 1280x960 model buffer); its images must be the very pixels the full buffer gives.
TEST_F(OffscreenRendererTest, ASmallerBufferRendersTheSamePixels) {
  const Frame full = [&] {
    OffscreenRenderer renderer(context_, *model_);
    return renderer.Render(data_.get(), "top", 160, 100, /*with_depth=*/true);
  }();
  OffscreenRenderer small(context_, *model_, 160, 100);
  EXPECT_EQ(small.max_width(), 160);
  EXPECT_EQ(small.max_height(), 100);
  const Frame frame = small.Render(data_.get(), "top", 160, 100, /*with_depth=*/true);
  EXPECT_EQ(cv::norm(frame.bgr, full.bgr, cv::NORM_INF), 0.0);
  EXPECT_EQ(cv::norm(frame.depth, full.depth, cv::NORM_INF), 0.0);
  EXPECT_THROW(small.Render(data_.get(), "top", 161, 100), RenderSizeError);
}

// Without a light that casts shadows the renderer makes no shadow map (16 MB at the cell's
// 2048): the pixels and depth are those of a renderer with the model's map. With one, the
// model's map is kept (a 16-texel map draws other shadows).
TEST_F(OffscreenRendererTest, NoShadowMapWithoutShadowCastingLightsSamePixels) {
  std::string unlit = kMarkers;
  const std::string light = R"(directional="true")";
  unlit.replace(unlit.find(light), light.size(), light + R"( castshadow="false")");
  const MjModelPtr model = LoadModelFromString(unlit);
  const MjDataPtr data = MakeData(*model);
  mj_forward(model.get(), data.get());
  const auto render = [&](const mjModel& m, mjData* d, int shadow_size) {
    OffscreenRenderer renderer(context_, m, 400, 300, RenderQuality{-1, shadow_size});
    return renderer.Render(d, "side", 400, 300, /*with_depth=*/true);
  };
  const Frame none = render(*model, data.get(), -1), mapped = render(*model, data.get(), 512);
  EXPECT_EQ(cv::norm(none.bgr, mapped.bgr, cv::NORM_INF), 0.0);
  EXPECT_EQ(cv::norm(none.depth, mapped.depth, cv::NORM_INF), 0.0);
  const Frame kept = render(*model_, data_.get(), -1), coarse = render(*model_, data_.get(), 16);
  EXPECT_GT(cv::norm(kept.bgr, coarse.bgr, cv::NORM_INF), 0.0);
}

TEST_F(OffscreenRendererTest, ABufferBeyondTheModelsIsRefused) {
  EXPECT_THROW(OffscreenRenderer(context_, *model_, 401, 300), RenderSizeError);
  EXPECT_THROW(OffscreenRenderer(context_, *model_, 400, 0), RenderSizeError);
}

TEST_F(OffscreenRendererTest, DepthIsMetricZDistance) {
  OffscreenRenderer renderer(context_, *model_);
  const Frame frame = renderer.Render(data_.get(), "top", 400, 300, /*with_depth=*/true);
  ASSERT_EQ(frame.depth.type(), CV_32F);
  ASSERT_EQ(frame.depth.size(), frame.bgr.size());
  // The image centre sees the floor 2 m below the camera.
  EXPECT_NEAR(frame.depth.at<float>(150, 200), 2.0f, 1e-3f);
  // The red box top is 1.8 m away. Its pixels are found through the colour image: brightly lit
  // red is the top face (the light points straight down, the sides are dark). Edge pixels are
  // eroded away: multisampling blends colour there, but depth comes from a single sample.
  cv::Mat top_face(frame.bgr.size(), CV_8U, cv::Scalar(0));
  for (int r = 0; r < frame.bgr.rows; ++r) {
    for (int c = 0; c < frame.bgr.cols; ++c) {
      const cv::Vec3b pixel = frame.bgr.at<cv::Vec3b>(r, c);
      if (pixel[kRed] > 120 && pixel[1] < pixel[kRed] / 3 && pixel[kBlue] < pixel[kRed] / 3) {
        top_face.at<unsigned char>(r, c) = 255;
      }
    }
  }
  cv::erode(top_face, top_face, cv::Mat(), cv::Point(-1, -1), 2);
  int box_pixels = 0;
  for (int r = 0; r < frame.bgr.rows; ++r) {
    for (int c = 0; c < frame.bgr.cols; ++c) {
      if (top_face.at<unsigned char>(r, c) == 0) continue;
      EXPECT_NEAR(frame.depth.at<float>(r, c), 1.8f, 1e-3f) << "at row " << r << " col " << c;
      ++box_pixels;
    }
  }
  EXPECT_GT(box_pixels, 100);
}

TEST_F(OffscreenRendererTest, FreeCameraLooksAtTheScene) {
  OffscreenRenderer renderer(context_, *model_);
  FreeCamera camera;
  camera.lookat = {0.0, 0.0, 0.0};
  camera.distance = 2.0;
  camera.elevation_deg = -89.0;
  const Frame frame = renderer.Render(data_.get(), camera, 320, 240, /*with_depth=*/true);
  int red = 0;
  int blue = 0;
  for (Quadrant q :
       {Quadrant::kUpperLeft, Quadrant::kUpperRight, Quadrant::kLowerLeft, Quadrant::kLowerRight}) {
    red += CountColour(frame.bgr, kRed, q);
    blue += CountColour(frame.bgr, kBlue, q);
  }
  EXPECT_GT(red, 100);
  EXPECT_GT(blue, 100);
  EXPECT_NEAR(frame.depth.at<float>(120, 160), 2.0f, 0.01f);  // lookat is on the floor
}

TEST_F(OffscreenRendererTest, OversizeRequestIsAClearInvalidArgument) {
  OffscreenRenderer renderer(context_, *model_);
  try {
    renderer.Render(data_.get(), "top", 1280, 720);
    FAIL() << "expected RenderSizeError";
  } catch (const std::invalid_argument& error) {
    const std::string message = error.what();
    EXPECT_NE(message.find("1280x720"), std::string::npos) << message;
    EXPECT_NE(message.find("400x300"), std::string::npos) << message;
    EXPECT_NE(message.find("offwidth=\"1280\""), std::string::npos) << message;
    EXPECT_NE(message.find("offheight=\"720\""), std::string::npos) << message;
  }
  EXPECT_THROW(renderer.Render(data_.get(), "top", 0, 10), RenderSizeError);
  // The renderer still works after the refusal.
  ExpectMarkersUpright(renderer.Render(data_.get(), "top", 400, 300).bgr);
}

TEST_F(OffscreenRendererTest, UnknownCameraNamesItAndListsTheModelsCameras) {
  OffscreenRenderer renderer(context_, *model_);
  try {
    renderer.Render(data_.get(), "overview", 100, 100);
    FAIL() << "expected UnknownCameraError";
  } catch (const std::invalid_argument& error) {
    const std::string message = error.what();
    EXPECT_NE(message.find("'overview'"), std::string::npos) << message;
    EXPECT_NE(message.find("'top'"), std::string::npos) << message;
    EXPECT_NE(message.find("'side'"), std::string::npos) << message;
  }
  EXPECT_THROW(renderer.RenderCameraId(data_.get(), 2, 100, 100), UnknownCameraError);
  EXPECT_EQ(renderer.CameraId("side"), 1);
}

TEST_F(OffscreenRendererTest, RenderingOnAThreadWithoutTheContextIsRefused) {
  OffscreenRenderer renderer(context_, *model_);
  bool refused = false;
  std::thread([&] {
    try {
      renderer.Render(data_.get(), "top", 100, 100);
    } catch (const std::logic_error&) {
      refused = true;
    }
  }).join();
  EXPECT_TRUE(refused);
}

}  // namespace
}  // namespace conchrc::twin
