#include "perception/qr_decoder.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <opencv2/imgproc.hpp>
#include <opencv2/objdetect.hpp>
#include <stdexcept>
#include <string>

namespace conchrc::perception {
namespace {

// A printed code: `module_px` pixels per module, with the encoder's white border.
cv::Mat PrintedCode(const std::string& payload, int module_px) {
  cv::Mat code;
  cv::QRCodeEncoder::create()->encode(payload, code);
  cv::Mat big;
  cv::resize(code, big, cv::Size(), module_px, module_px, cv::INTER_NEAREST);
  cv::copyMakeBorder(big, big, 4 * module_px, 4 * module_px, 4 * module_px, 4 * module_px,
                     cv::BORDER_CONSTANT, cv::Scalar(255));
  return big;
}

TEST(QrDecoderTest, DecodesPayloadAndCornersFromGrey) {
  QrDecoder decoder;
  cv::Mat image(480, 640, CV_8UC1, cv::Scalar(128));
  const cv::Mat code = PrintedCode("NON_FAULTY", 6);
  const cv::Rect where(200, 100, code.cols, code.rows);
  code.copyTo(image(where));
  const auto symbols = decoder.Decode(image);
  ASSERT_EQ(symbols.size(), 1u);
  EXPECT_EQ(symbols[0].payload, "NON_FAULTY");
  ASSERT_EQ(symbols[0].corners.size(), 4u);
  // the corners lie on the code (inside its printed square, quiet zone included)
  for (const cv::Point2f& p : symbols[0].corners) {
    EXPECT_TRUE(cv::Rect2f(where).contains(p)) << p;
  }
}

TEST(QrDecoderTest, DecodesEverySymbolInBgrAndBgra) {
  QrDecoder decoder;
  cv::Mat grey(480, 640, CV_8UC1, cv::Scalar(200));
  const cv::Mat a = PrintedCode("FAULTY", 5);
  const cv::Mat b = PrintedCode("NA", 5);
  a.copyTo(grey(cv::Rect(20, 40, a.cols, a.rows)));
  b.copyTo(grey(cv::Rect(340, 200, b.cols, b.rows)));
  cv::Mat bgr, bgra;
  cv::cvtColor(grey, bgr, cv::COLOR_GRAY2BGR);
  cv::cvtColor(grey, bgra, cv::COLOR_GRAY2BGRA);
  for (const cv::Mat* image : {&bgr, &bgra}) {
    auto symbols = decoder.Decode(*image);
    std::vector<std::string> payloads;
    for (const auto& s : symbols) payloads.push_back(s.payload);
    std::sort(payloads.begin(), payloads.end());
    EXPECT_EQ(payloads, (std::vector<std::string>{"FAULTY", "NA"}));
  }
}

TEST(QrDecoderTest, DecodesALowContrastRender) {
  QrDecoder decoder;
  cv::Mat code = PrintedCode("FAULTY", 4);
  cv::Mat dim;
  code.convertTo(dim, CV_8U, 25.0 / 255.0, 90.0);  // black 90, white 115
  EXPECT_EQ(decoder.Decode(dim).size(), 1u);
}

TEST(QrDecoderTest, BlankAndNoiseImagesGiveNoSymbol) {
  QrDecoder decoder;
  EXPECT_TRUE(decoder.Decode(cv::Mat(480, 640, CV_8UC3, cv::Scalar(90, 90, 90))).empty());
  cv::Mat noise(480, 640, CV_8UC1);
  cv::randu(noise, 0, 255);
  EXPECT_TRUE(decoder.Decode(noise).empty());
}

TEST(QrDecoderTest, RejectsEmptyAndNonByteImages) {
  QrDecoder decoder;
  EXPECT_THROW(decoder.Decode(cv::Mat()), std::invalid_argument);
  EXPECT_THROW(decoder.Decode(cv::Mat(10, 10, CV_32FC1, cv::Scalar(0))), std::invalid_argument);
  EXPECT_THROW(decoder.Decode(cv::Mat(10, 10, CV_8UC2, cv::Scalar(0))), std::invalid_argument);
}

TEST(QrDecoderTest, IsMovable) {
  QrDecoder a;
  QrDecoder b(std::move(a));
  EXPECT_EQ(b.Decode(PrintedCode("NA", 4)).size(), 1u);
}

}  // namespace
}  // namespace conchrc::perception
