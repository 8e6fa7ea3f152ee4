#include "twin/tag_texture.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <numbers>
#include <opencv2/imgcodecs.hpp>
#include <opencv2/imgproc.hpp>
#include <stdexcept>
#include <string>

#include "perception/defect_inspector.h"
#include "perception/qr_decoder.h"
#include "tests/include/cylinder_view.h"

namespace conchrc::twin {
namespace {

constexpr double kPi = std::numbers::pi;

bool DecodesTo(perception::QrDecoder& decoder, const cv::Mat& image, const std::string& payload) {
  for (const auto& s : decoder.Decode(image)) {
    if (s.payload == payload) return true;
  }
  return false;
}

TEST(TagTextureTest, SizeFollowsTheCylinderAndResolution) {
  TagTextureSpec spec;
  spec.payload = "FAULTY";
  spec.radius_m = 0.03;
  spec.height_m = 0.1;
  spec.pixels_per_metre = 5000.0;
  const cv::Mat texture = MakeTagTexture(spec);
  EXPECT_EQ(texture.type(), CV_8UC3);
  EXPECT_EQ(texture.cols, static_cast<int>(std::lround(2.0 * kPi * 0.03 * 5000.0)));
  EXPECT_EQ(texture.rows, 500);
}

TEST(TagTextureTest, EveryTagDecodesFromTheFlatTexture) {
  perception::QrDecoder decoder;
  for (const std::string payload : {"FAULTY", "NON_FAULTY", "NA"}) {
    TagTextureSpec spec;
    spec.payload = payload;
    const cv::Mat texture = MakeTagTexture(spec);
    // each tag's share of the circumference holds one decodable code (tag k at phi = 2 pi k / n;
    // tag 0 straddles the seam, so shift the image by half a share first)
    const int share = texture.cols / spec.tags;
    cv::Mat shifted;
    cv::hconcat(texture(cv::Rect(texture.cols - share / 2, 0, share / 2, texture.rows)),
                texture(cv::Rect(0, 0, texture.cols - share / 2, texture.rows)), shifted);
    for (int k = 0; k < spec.tags; ++k) {
      const cv::Mat one = shifted(cv::Rect(k * share, 0, share, texture.rows));
      EXPECT_TRUE(DecodesTo(decoder, one, payload)) << payload << " tag " << k;
    }
  }
}

TEST(TagTextureTest, QuietZoneIsWhite) {
  TagTextureSpec spec;
  spec.payload = "NA";
  spec.tags = 1;
  spec.rows = 1;  // one tag at mid-height
  const cv::Mat texture = MakeTagTexture(spec);
  // with one tag centred on the seam (phi = 0), roll the texture so the tag starts at column 0
  const int side = static_cast<int>(std::min(0.7 * texture.cols, 0.8 * texture.rows));
  cv::Mat rolled;
  cv::hconcat(texture(cv::Rect(texture.cols - side / 2, 0, side / 2, texture.rows)),
              texture(cv::Rect(0, 0, texture.cols - side / 2, texture.rows)), rolled);
  const cv::Mat modules = EncodeQrModules("NA");
  const int module_px = side / (modules.cols + 2 * spec.quiet_zone_modules);
  const int quiet = spec.quiet_zone_modules * module_px;
  const int top = (texture.rows - side) / 2;
  const int code = modules.cols * module_px;
  const int pad = (side - code) / 2;
  ASSERT_GE(pad, quiet);
  cv::Mat grey;
  cv::cvtColor(rolled(cv::Rect(0, top, side, side)), grey, cv::COLOR_BGR2GRAY);
  // the frame between the code and the tag's edge is white; the code has black modules
  cv::Mat frame_mask(side, side, CV_8U, cv::Scalar(255));
  frame_mask(cv::Rect(pad, pad, code, code)).setTo(0);
  double lo = 0.0;
  cv::minMaxLoc(grey, &lo, nullptr, nullptr, nullptr, frame_mask);
  EXPECT_GE(lo, 240.0);
  cv::minMaxLoc(grey(cv::Rect(pad, pad, code, code)), &lo);
  EXPECT_LE(lo, 20.0);
}

// Two rows repeat the tags towards either end, where DescribeTagLayout says they are: a hand
// holding one end leaves the other row whole.
TEST(TagTextureTest, TwoRowsRepeatTheTagsTowardsEitherEnd) {
  perception::QrDecoder decoder;
  TagTextureSpec spec;
  spec.payload = "NON_FAULTY";
  spec.radius_m = 0.02;
  const cv::Mat texture = MakeTagTexture(spec);
  const TagLayout layout = DescribeTagLayout(spec);
  ASSERT_EQ(layout.centre_z_m.size(), 2u);
  ASSERT_EQ(layout.centre_phi_rad.size(), 3u);
  EXPECT_NEAR(layout.centre_z_m[0], 0.22 * spec.height_m, 1e-12);
  EXPECT_NEAR(layout.centre_phi_rad[1], 2.0 * kPi / 3.0, 0.01);
  EXPECT_NEAR(layout.module_m, 8.0 / 8100.0, 1e-12);  // 8 texture pixels at 8100 px/m
  // tag 1 (phi = 120 degrees): its column band, each half of the height alone
  const int share = texture.cols / spec.tags;
  const cv::Mat band = texture(cv::Rect(share / 2, 0, share, texture.rows));
  const cv::Mat top = band(cv::Rect(0, 0, band.cols, band.rows / 2));
  const cv::Mat bottom = band(cv::Rect(0, band.rows / 2, band.cols, band.rows - band.rows / 2));
  EXPECT_TRUE(DecodesTo(decoder, top, spec.payload));
  EXPECT_TRUE(DecodesTo(decoder, bottom, spec.payload));
  // mid-height, where a single row used to be, is bare wood: no dark or white module there
  cv::Mat grey;
  cv::cvtColor(band(cv::Rect(0, band.rows / 2 - 4, band.cols, 8)), grey, cv::COLOR_BGR2GRAY);
  double lo = 0.0, hi = 0.0;
  cv::minMaxLoc(grey, &lo, &hi);
  EXPECT_GT(lo, 20.0);
  EXPECT_LT(hi, 245.0);
}

TEST(TagTextureTest, PngBytesRoundTrip) {
  TagTextureSpec spec;
  spec.payload = "NON_FAULTY";
  const cv::Mat texture = MakeTagTexture(spec);
  const std::vector<unsigned char> png = EncodePng(texture);
  ASSERT_GT(png.size(), 8u);
  EXPECT_EQ(png[1], 'P');
  // the cell keeps every face's bytes for the run: no spare room of libpng's bound (the pixels)
  EXPECT_EQ(png.capacity(), png.size());
  const cv::Mat back = cv::imdecode(png, cv::IMREAD_COLOR);
  ASSERT_EQ(back.size(), texture.size());
  EXPECT_EQ(cv::norm(back, texture, cv::NORM_INF), 0.0);
}

// Grey, BGRA and a view into a larger image (rows not contiguous) come back pixel for pixel.
TEST(TagTextureTest, PngKeepsGreyBgraAndViewsIntoLargerImages) {
  cv::Mat bgra(30, 40, CV_8UC4);
  cv::randu(bgra, cv::Scalar::all(0), cv::Scalar::all(256));
  cv::Mat grey;
  cv::cvtColor(bgra, grey, cv::COLOR_BGRA2GRAY);
  const cv::Mat view = bgra(cv::Rect(3, 5, 17, 11));
  ASSERT_FALSE(view.isContinuous());
  for (const cv::Mat& image : {bgra, grey, view}) {
    const cv::Mat back = cv::imdecode(EncodePng(image), cv::IMREAD_UNCHANGED);
    ASSERT_EQ(back.size(), image.size());
    ASSERT_EQ(back.type(), image.type());
    EXPECT_EQ(cv::norm(back, image, cv::NORM_INF), 0.0);
  }
  EXPECT_THROW(EncodePng(cv::Mat(4, 4, CV_16UC1, cv::Scalar(0))), std::invalid_argument);
}

// The cube faces sample the same surface as the unwrapped texture: a view of a primitive
// cylinder with the cube texture (MuJoCo 2.2.2's texgen + OpenGL face selection) matches the
// view of the unwrapped texture on a mesh cylinder.
TEST(TagTextureTest, CubeFacesShowTheUnwrappedSurface) {
  TagTextureSpec spec;
  spec.payload = "FAULTY";
  const cv::Mat texture = MakeTagTexture(spec);
  const auto faces = CylinderCubeFaces(texture, 512);
  for (const cv::Mat& f : faces) {
    EXPECT_EQ(f.size(), cv::Size(512, 512));
  }
  testing::CylinderViewParams view;
  for (double spin : {0.0, 0.4, 1.3, 2.9}) {
    view.spin_rad = spin;
    const cv::Mat a = testing::RenderCylinderView(texture, view);
    const cv::Mat b = testing::RenderCylinderViewCube(faces, view);
    cv::Mat diff;
    cv::absdiff(a, b, diff);
    // mean difference small (resampling blur at module edges only)
    EXPECT_LT(cv::mean(diff)[0], 6.0) << "spin " << spin;
  }
}

// A tag faces the camera at several rotations of the object, in both layouts: straight on, a
// tag reads as rendered; off-axis, the perception side reads it on the unwrapped cylinder.
TEST(TagTextureTest, DecodesOnACylinderAtSeveralRotations) {
  perception::QrDecoder decoder;
  for (const std::string payload : {"FAULTY", "NON_FAULTY", "NA"}) {
    TagTextureSpec spec;
    spec.payload = payload;
    const cv::Mat texture = MakeTagTexture(spec);
    const auto faces = CylinderCubeFaces(texture);
    testing::CylinderViewParams view;
    // tag centres (every 360 / tags degrees) within 6 degrees of the camera
    const double step = 2.0 * kPi / spec.tags;
    for (double spin : {0.1, step - 0.05, 2 * step, 3 * step + 0.08}) {
      view.spin_rad = spin;
      EXPECT_TRUE(DecodesTo(decoder, testing::RenderCylinderView(texture, view), payload))
          << payload << " mesh layout, spin " << spin;
      EXPECT_TRUE(DecodesTo(decoder, testing::RenderCylinderViewCube(faces, view), payload))
          << payload << " cube layout, spin " << spin;
    }
    // tag centres 20 to 35 degrees off the camera
    perception::DefectInspector inspector;
    for (double spin : {0.45, step - 0.6, 2 * step + 0.35}) {
      view.spin_rad = spin;
      for (bool cube : {false, true}) {
        const cv::Mat image = cube ? testing::RenderCylinderViewCube(faces, view)
                                   : testing::RenderCylinderView(texture, view);
        const auto& read = inspector.AddView(image, 0);
        // one symbol per row of tags at most, every one the object's payload
        ASSERT_GE(read.symbols.size(), 1u)
            << payload << (cube ? " cube" : " mesh") << " spin " << spin;
        ASSERT_LE(read.symbols.size(), 2u);
        for (const auto& symbol : read.symbols) EXPECT_EQ(symbol.payload, payload);
      }
    }
  }
}

TEST(TagTextureTest, RejectsBadSpecs) {
  TagTextureSpec spec;
  EXPECT_THROW(MakeTagTexture(spec), std::invalid_argument);  // empty payload
  spec.payload = "FAULTY";
  spec.tags = 0;
  EXPECT_THROW(MakeTagTexture(spec), std::invalid_argument);
  spec.tags = 4;
  spec.tag_side_m = 0.06;  // four 6 cm tags do not fit an 18.8 cm circumference
  EXPECT_THROW(MakeTagTexture(spec), std::invalid_argument);
  spec.tag_side_m = 0.002;  // too small to print the modules
  EXPECT_THROW(MakeTagTexture(spec), std::invalid_argument);
  spec.tag_side_m = 0.0;
  spec.rows = 3;
  EXPECT_THROW(MakeTagTexture(spec), std::invalid_argument);
  spec.rows = 2;
  spec.row_offset = 0.05;  // the two rows would overlap
  EXPECT_THROW(MakeTagTexture(spec), std::invalid_argument);
  spec.row_offset = 0.45;  // off the cylinder's end
  EXPECT_THROW(MakeTagTexture(spec), std::invalid_argument);
  spec.row_offset = 0.22;
  spec.radius_m = -1.0;
  EXPECT_THROW(MakeTagTexture(spec), std::invalid_argument);
  EXPECT_THROW(EncodeQrModules(""), std::invalid_argument);
}

}  // namespace
}  // namespace conchrc::twin
