// app/video/codec_module: the encoders come from the module, and the `conchrc` executable itself
// does not load OpenCV's videoio and imgcodecs or FFmpeg (issue 19: ~58 MB of resident memory).
#include "app/video/codec_module.h"

#include <gtest/gtest.h>

#include <filesystem>
#include <opencv2/imgcodecs.hpp>
#include <opencv2/imgproc.hpp>
#include <string>

#include "app/bench/process.h"

namespace conchrc::app::video {
namespace {

TEST(CodecModule, EncodesStillsLikeOpenCvAndIsLoadedOnce) {
  ASSERT_TRUE(std::filesystem::is_regular_file(CodecModulePath())) << CodecModulePath();
  cv::Mat image(24, 32, CV_8UC3, cv::Scalar(10, 120, 240));
  cv::circle(image, {16, 12}, 7, cv::Scalar(200, 30, 5), cv::FILLED);
  const Codecs& codecs = LoadCodecs();
  EXPECT_EQ(&codecs, &LoadCodecs());
  for (const std::string extension : {".png", ".ppm"}) {  // lossless: the same pixels back
    const std::vector<unsigned char> bytes = codecs.encode_image(extension, image);
    std::vector<unsigned char> expected;
    ASSERT_TRUE(cv::imencode(extension, image, expected));
    EXPECT_EQ(bytes, expected) << extension;
    EXPECT_EQ(cv::norm(cv::imdecode(bytes, cv::IMREAD_COLOR), image, cv::NORM_INF), 0.0);
  }
  EXPECT_FALSE(codecs.encode_image(".jpg", image).empty());
  EXPECT_THROW(codecs.encode_image(".png", cv::Mat()), std::exception);
}

// What the dynamic loader maps for `conchrc` (LD_TRACE_LOADED_OBJECTS: ldd's own mechanism):
// neither the libraries the module keeps out nor any of their codec dependencies.
TEST(CodecModule, TheExecutableDoesNotLoadTheEncoders) {
  const bench::ProcessResult listing =
      bench::RunProcess({"env", "LD_TRACE_LOADED_OBJECTS=1", CONCHRC_EXECUTABLE});
  ASSERT_EQ(listing.exit_code, 0);
  ASSERT_NE(listing.output.find("libmujoco"), std::string::npos) << listing.output;
  for (const char* library : {"libopencv_imgcodecs", "libopencv_videoio", "libavcodec",
                              "libavformat", "libgdal", "libgstreamer"}) {
    EXPECT_EQ(listing.output.find(library), std::string::npos) << library;
  }
}

}  // namespace
}  // namespace conchrc::app::video
