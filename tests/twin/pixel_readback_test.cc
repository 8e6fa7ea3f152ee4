#include "twin/pixel_readback.h"

#include <gtest/gtest.h>

#include <opencv2/core.hpp>
#include <vector>

#include "twin/egl_context.h"
#include "twin/mujoco_handles.h"

namespace conchrc::twin {
namespace {

// Coloured shapes with slanted edges (where multisampling mixes colours) and a textured floor, so
// a wrong channel, row or resolve shows.
constexpr const char* kScene = R"(
<mujoco>
  <visual>
    <global offwidth="160" offheight="120"/>
    <quality shadowsize="512" offsamples="%d"/>
  </visual>
  <asset>
    <texture name="grid" type="2d" builtin="checker" rgb1="0.9 0.8 0.1" rgb2="0.1 0.2 0.7"
             width="64" height="64"/>
    <material name="grid" texture="grid" texrepeat="4 4"/>
  </asset>
  <worldbody>
    <light pos="0 0 3" dir="0 0 -1" directional="true"/>
    <geom type="plane" size="3 3 0.1" material="grid"/>
    <geom type="box" pos="-0.3 0.3 0.1" size="0.1 0.2 0.1" euler="0 0 30" rgba="1 0 0 1"/>
    <geom type="sphere" pos="0.3 -0.2 0.2" size="0.15" rgba="0 1 0.5 1"/>
    <camera name="view" pos="1.2 -1.2 1.2" xyaxes="1 1 0 -0.4 0.4 0.8"/>
  </worldbody>
</mujoco>)";

std::string Scene(int samples) {
  char text[2048];
  std::snprintf(text, sizeof text, kScene, samples);
  return text;
}

// Renders the scene's camera into the offscreen buffer at width x height.
class Rendered {
 public:
  Rendered(const EglContext& context, int samples, int width, int height)
      : model_(LoadModelFromString(Scene(samples))), data_(MakeData(*model_)) {
    (void)context;
    mj_forward(model_.get(), data_.get());
    mjv_defaultScene(&scene_);
    mjv_defaultOption(&option_);
    mjv_defaultCamera(&camera_);
    mjr_defaultContext(&gpu_);
    mjv_makeScene(model_.get(), &scene_, 100);
    mjr_makeContext(model_.get(), &gpu_, mjFONTSCALE_100);
    mjr_setBuffer(mjFB_OFFSCREEN, &gpu_);
    camera_.type = mjCAMERA_FIXED;
    camera_.fixedcamid = 0;
    mjv_updateScene(model_.get(), data_.get(), &option_, nullptr, &camera_, mjCAT_ALL, &scene_);
    mjr_render({0, 0, width, height}, &scene_, &gpu_);
  }
  ~Rendered() {
    mjr_freeContext(&gpu_);
    mjv_freeScene(&scene_);
  }
  const mjrContext& gpu() const { return gpu_; }

 private:
  MjModelPtr model_;
  MjDataPtr data_;
  mjvScene scene_;
  mjvOption option_;
  mjvCamera camera_;
  mjrContext gpu_;
};

// What mjr_readPixels gives, flipped upright and swapped to BGR.
cv::Mat MujocoPixels(const mjrContext& gpu, int width, int height, std::vector<float>* depth) {
  std::vector<unsigned char> rgb(3 * width * height);
  depth->assign(width * height, -1.0f);
  mjr_readPixels(rgb.data(), depth->data(), {0, 0, width, height}, &gpu);
  cv::Mat bgr(height, width, CV_8UC3);
  for (int y = 0; y < height; ++y) {
    for (int x = 0; x < width; ++x) {
      const unsigned char* p = &rgb[3 * ((height - 1 - y) * width + x)];
      bgr.at<cv::Vec3b>(y, x) = cv::Vec3b(p[2], p[1], p[0]);
    }
  }
  return bgr;
}

class PixelReadbackTest : public ::testing::TestWithParam<int> {};

TEST_P(PixelReadbackTest, GivesMujocosPixelsByteForByte) {
  EglContext context;
  const int width = 150, height = 100;  // smaller than the buffer: the lower-left region
  Rendered rendered(context, GetParam(), width, height);
  std::vector<float> mujoco_depth;
  const cv::Mat mujoco = MujocoPixels(rendered.gpu(), width, height, &mujoco_depth);
  ASSERT_EQ(rendered.gpu().offSamples, GetParam());

  PixelReadback readback;
  cv::Mat bgr(height, width, CV_8UC3, cv::Scalar(7, 7, 7));
  std::vector<float> depth(width * height, -1.0f);
  readback.Read(rendered.gpu(), &bgr, depth.data());
  EXPECT_EQ(cv::norm(bgr, mujoco, cv::NORM_INF), 0.0);
  EXPECT_EQ(depth, mujoco_depth);
  // the picture is not flat: the test would catch a wrong row or channel
  cv::Scalar mean, spread;
  cv::meanStdDev(mujoco, mean, spread);
  EXPECT_GT(spread[0] + spread[1] + spread[2], 30.0);

  // colour only, into a region of a larger image: the same pixels, the rest untouched
  cv::Mat large(height + 20, width + 30, CV_8UC3, cv::Scalar(1, 2, 3));
  cv::Mat region = large(cv::Rect(30, 20, width, height));
  readback.Read(rendered.gpu(), &region, nullptr);
  EXPECT_EQ(cv::norm(region, mujoco, cv::NORM_INF), 0.0);
  EXPECT_EQ(large.at<cv::Vec3b>(0, 0), cv::Vec3b(1, 2, 3));
  EXPECT_EQ(large.at<cv::Vec3b>(19, 29), cv::Vec3b(1, 2, 3));
}

INSTANTIATE_TEST_SUITE_P(Multisampling, PixelReadbackTest, ::testing::Values(4, 0),
                         [](const ::testing::TestParamInfo<int>& param) {
                           return std::to_string(param.param) + "Samples";
                         });

}  // namespace
}  // namespace conchrc::twin
