#include "perception/visual_defect_classifier.h"

#include <algorithm>
#include <cmath>
#include <opencv2/imgproc.hpp>
#include <stdexcept>
#include <string>
#include <vector>

namespace conchrc::perception {
namespace {

// Median of the 8-bit values of `values` under `mask`.
double MaskedMedian(const cv::Mat& values, const cv::Mat& mask) {
  int histogram[256] = {};
  int count = 0;
  for (int r = 0; r < values.rows; ++r) {
    const uchar* v = values.ptr<uchar>(r);
    const uchar* m = mask.ptr<uchar>(r);
    for (int c = 0; c < values.cols; ++c) {
      if (m[c] != 0) {
        ++histogram[v[c]];
        ++count;
      }
    }
  }
  int seen = 0;
  for (int i = 0; i < 256; ++i) {
    seen += histogram[i];
    if (2 * seen >= count) return i;
  }
  return 0.0;
}

}  // namespace

VisualDefectClassifier::VisualDefectClassifier(VisualDefectConfig config) : config_(config) {
  const auto require = [](bool ok, const std::string& what) {
    if (!ok) throw std::invalid_argument("VisualDefectConfig: " + what);
  };
  require(config_.normalised_width >= 32, "normalised_width must be >= 32");
  require(config_.trim_fraction >= 0.0 && config_.trim_fraction < 0.4,
          "trim_fraction must be in [0, 0.4)");
  require(config_.background_window_fraction > 0.0 && config_.background_window_fraction <= 1.0,
          "background_window_fraction must be in (0, 1]");
  require(config_.dark_threshold > 0.0 && config_.dark_threshold < 1.0,
          "dark_threshold must be in (0, 1)");
  require(config_.chroma_threshold > 0.0, "chroma_threshold must be > 0");
  require(config_.min_blob_area >= 1, "min_blob_area must be >= 1");
  require(config_.evidence_midpoint > 0.0 && config_.evidence_slope > 0.0,
          "evidence_midpoint and evidence_slope must be > 0");
  require(config_.min_object_area >= 1, "min_object_area must be >= 1");
}

ViewDefectEvidence VisualDefectClassifier::Analyse(const cv::Mat& image,
                                                   const cv::Mat& object_mask) const {
  if (image.empty() || image.type() != CV_8UC3) {
    throw std::invalid_argument("VisualDefectClassifier::Analyse: expected an 8-bit BGR image");
  }
  if (!object_mask.empty() && (object_mask.size() != image.size() || object_mask.type() != CV_8U)) {
    throw std::invalid_argument(
        "VisualDefectClassifier::Analyse: object_mask must be 8-bit and the image's size");
  }
  ViewDefectEvidence evidence;
  const cv::Mat mask =
      object_mask.empty() ? SegmentWoodObject(image, config_.wood) : (object_mask != 0);
  if (cv::countNonZero(mask) < config_.min_object_area) return evidence;
  const cv::Rect box = cv::boundingRect(mask);
  evidence.object_box = box;

  // normalise scale: the object's short side (a cylinder's diameter) becomes normalised_width
  std::vector<cv::Point> points;
  cv::findNonZero(mask, points);
  const cv::RotatedRect extent = cv::minAreaRect(points);
  const double short_side = std::max(1.0f, std::min(extent.size.width, extent.size.height));
  const double scale = config_.normalised_width / short_side;
  cv::Mat patch, patch_mask;
  cv::resize(image(box), patch, cv::Size(), scale, scale, cv::INTER_AREA);
  cv::resize(mask(box), patch_mask, patch.size(), 0, 0, cv::INTER_NEAREST);

  // trim the limbs, where the shading falls off steeply
  const int trim = static_cast<int>(std::lround(config_.trim_fraction * config_.normalised_width));
  cv::Mat inner = patch_mask.clone();
  if (trim > 0) {
    cv::erode(patch_mask, inner,
              cv::getStructuringElement(cv::MORPH_ELLIPSE, cv::Size(2 * trim + 1, 2 * trim + 1)));
  }
  const int inner_area = cv::countNonZero(inner);
  if (inner_area < config_.min_blob_area * 10) return evidence;
  evidence.object_found = true;

  cv::Mat lab;
  cv::cvtColor(patch, lab, cv::COLOR_BGR2Lab);
  std::vector<cv::Mat> channels;
  cv::split(lab, channels);
  const cv::Mat& lum = channels[0];

  // local background luminance: a wide median, with everything off the object set to the
  // object's median so the background does not leak in
  const double median_l = MaskedMedian(lum, inner);
  const double median_a = MaskedMedian(channels[1], inner);
  const double median_b = MaskedMedian(channels[2], inner);
  cv::Mat filled(lum.size(), CV_8U, cv::Scalar(median_l));
  lum.copyTo(filled, inner);
  int window = static_cast<int>(config_.background_window_fraction * config_.normalised_width);
  window = std::max(3, window | 1);
  cv::Mat background;
  cv::medianBlur(filled, background, window);

  cv::Mat anomalous = cv::Mat::zeros(lum.size(), CV_8U);
  for (int r = 0; r < lum.rows; ++r) {
    const uchar* l = lum.ptr<uchar>(r);
    const uchar* bg = background.ptr<uchar>(r);
    const uchar* in = inner.ptr<uchar>(r);
    const uchar* a = channels[1].ptr<uchar>(r);
    const uchar* b = channels[2].ptr<uchar>(r);
    uchar* out = anomalous.ptr<uchar>(r);
    for (int c = 0; c < lum.cols; ++c) {
      if (in[c] == 0 || bg[c] == 0) continue;
      const double darkness = (bg[c] - static_cast<double>(l[c])) / bg[c];
      const double chroma = std::hypot(a[c] - median_a, b[c] - median_b);
      if (darkness > config_.dark_threshold ||
          (darkness > 0.5 * config_.dark_threshold && chroma > config_.chroma_threshold)) {
        out[c] = 255;
      }
    }
  }

  cv::Mat labels, stats, centroids;
  const int n = cv::connectedComponentsWithStats(anomalous, labels, stats, centroids, 8);
  int anomalous_area = 0;
  for (int i = 1; i < n; ++i) {
    const int area = stats.at<int>(i, cv::CC_STAT_AREA);
    if (area < config_.min_blob_area) continue;
    ++evidence.blobs;
    anomalous_area += area;
    evidence.largest_blob_area = std::max(evidence.largest_blob_area, static_cast<double>(area));
  }
  evidence.anomalous_fraction = static_cast<double>(anomalous_area) / inner_area;
  if (evidence.largest_blob_area > 0.0) {
    const double x = std::log(evidence.largest_blob_area / config_.evidence_midpoint);
    evidence.defect_probability = 1.0 / (1.0 + std::exp(-config_.evidence_slope * x));
  }
  return evidence;
}

}  // namespace conchrc::perception
