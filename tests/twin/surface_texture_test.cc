#include "twin/surface_texture.h"

#include <gtest/gtest.h>

#include <opencv2/imgproc.hpp>
#include <stdexcept>

namespace conchrc::twin {
namespace {

TEST(SurfaceTextureTest, SameSeedSamePixelsOtherSeedOther) {
  SurfaceTextureSpec spec;
  spec.defects = {SurfaceDefectKind::kKnot};
  const SurfaceTexture a = GenerateSurfaceTexture(spec, 7);
  const SurfaceTexture b = GenerateSurfaceTexture(spec, 7);
  const SurfaceTexture c = GenerateSurfaceTexture(spec, 8);
  EXPECT_EQ(cv::norm(a.image, b.image, cv::NORM_INF), 0.0);
  EXPECT_GT(cv::norm(a.image, c.image, cv::NORM_L1), 0.0);
  ASSERT_EQ(a.defects.size(), 1u);
  EXPECT_EQ(a.defects[0].box, b.defects[0].box);
}

TEST(SurfaceTextureTest, SoundWoodIsWoodColouredAndWrapsAroundTheSeam) {
  const SurfaceTexture t = GenerateSurfaceTexture({}, 3);
  EXPECT_FALSE(t.faulty());
  ASSERT_EQ(t.image.type(), CV_8UC3);
  EXPECT_EQ(t.image.size(), cv::Size(512, 256));
  const cv::Scalar mean = cv::mean(t.image);
  EXPECT_GT(mean[2], mean[1]);  // red > green > blue: a brown-orange tone
  EXPECT_GT(mean[1], mean[0]);
  // the last column continues into the first like any two neighbouring columns
  cv::Mat img;
  t.image.convertTo(img, CV_32FC3);
  const double seam = cv::norm(img.col(0), img.col(img.cols - 1), cv::NORM_L1);
  const double inner = cv::norm(img.col(100), img.col(101), cv::NORM_L1);
  EXPECT_LT(seam, 3.0 * inner + 1e-6);
}

TEST(SurfaceTextureTest, DefectsDarkenTheirRegion) {
  for (SurfaceDefectKind kind :
       {SurfaceDefectKind::kCrack, SurfaceDefectKind::kKnot, SurfaceDefectKind::kStain}) {
    SurfaceTextureSpec spec;
    spec.defects = {kind};
    spec.min_severity = 1.0;
    const SurfaceTexture sound = GenerateSurfaceTexture({}, 11);
    const SurfaceTexture bad = GenerateSurfaceTexture(spec, 11);
    ASSERT_TRUE(bad.faulty());
    const SurfaceDefect& d = bad.defects[0];
    EXPECT_EQ(d.kind, kind);
    cv::Rect box = d.box & cv::Rect(0, 0, bad.image.cols, bad.image.rows);
    ASSERT_GT(box.area(), 0) << ToString(kind);
    cv::Mat grey;
    cv::cvtColor(bad.image(box), grey, cv::COLOR_BGR2GRAY);
    double lo = 0.0;
    cv::minMaxLoc(grey, &lo);
    const double wood = cv::mean(sound.image)[1];
    EXPECT_LT(lo, 0.75 * wood) << ToString(kind);
  }
}

TEST(SurfaceTextureTest, RandomSpecsMixSoundAndFaulty) {
  int faulty = 0;
  for (std::uint64_t seed = 0; seed < 200; ++seed) {
    if (!RandomSurfaceSpec(seed, 0.5).defects.empty()) ++faulty;
  }
  EXPECT_GT(faulty, 70);
  EXPECT_LT(faulty, 130);
  EXPECT_EQ(RandomSurfaceSpec(5).defects, RandomSurfaceSpec(5).defects);
}

TEST(SurfaceTextureTest, RejectsBadSpecs) {
  SurfaceTextureSpec spec;
  spec.width = 10;
  EXPECT_THROW(GenerateSurfaceTexture(spec, 1), std::invalid_argument);
  spec.width = 512;
  spec.min_severity = 0.0;
  EXPECT_THROW(GenerateSurfaceTexture(spec, 1), std::invalid_argument);
  spec.min_severity = 0.5;
  spec.max_severity = 0.4;  // an empty range
  EXPECT_THROW(GenerateSurfaceTexture(spec, 1), std::invalid_argument);
  spec.max_severity = 1.5;
  EXPECT_THROW(GenerateSurfaceTexture(spec, 1), std::invalid_argument);
}

// A fixed severity (min = max, for the curve of detection against severity) gives every defect
// that contrast and changes nothing else: the same places as a drawn severity.
TEST(SurfaceTextureTest, AFixedSeverityGivesEveryDefectThatContrast) {
  SurfaceTextureSpec spec;
  spec.defects = {SurfaceDefectKind::kKnot, SurfaceDefectKind::kStain};
  const SurfaceTexture drawn = GenerateSurfaceTexture(spec, 5);
  spec.min_severity = 0.3;
  spec.max_severity = 0.3;
  const SurfaceTexture fixed = GenerateSurfaceTexture(spec, 5);
  ASSERT_EQ(fixed.defects.size(), 2u);
  for (std::size_t i = 0; i < 2; ++i) {
    EXPECT_DOUBLE_EQ(fixed.defects[i].severity, 0.3);
    EXPECT_GT(drawn.defects[i].severity, 0.6 - 1e-12);
    EXPECT_EQ(fixed.defects[i].box, drawn.defects[i].box);
  }
}

}  // namespace
}  // namespace conchrc::twin
