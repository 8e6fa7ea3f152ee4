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

// The largest connected region of `mask` after an opening that removes strands a few pixels
// wide. A given mask can carry such strands besides the object: the scenario's (depth band and
// colour, app/scenario/object_mask.h) keeps the anti-aliased outline of the gripper's fingers,
// one or two pixels wide, as long as the object; the silhouette's minimum-area rectangle then
// spans the fingers, its radius came out 144 instead of 90 px, the unwrap sampled the wrong
// arc and sound wood read as a defect (scenario seeds 3, 5, 6, 7, 8 of issue 17).
cv::Mat LargestSolidRegion(const cv::Mat& mask) {
  cv::Mat opened;
  cv::morphologyEx(mask, opened, cv::MORPH_OPEN,
                   cv::getStructuringElement(cv::MORPH_ELLIPSE, cv::Size(7, 7)));
  cv::Mat labels, stats, centroids;
  const int n = cv::connectedComponentsWithStats(opened, labels, stats, centroids, 8);
  int largest = 0;
  for (int i = 1; i < n; ++i) {
    if (largest == 0 ||
        stats.at<int>(i, cv::CC_STAT_AREA) > stats.at<int>(largest, cv::CC_STAT_AREA)) {
      largest = i;
    }
  }
  if (largest == 0) return cv::Mat::zeros(mask.size(), CV_8U);
  return labels == largest;
}

}  // namespace

VisualDefectClassifier::VisualDefectClassifier(VisualDefectConfig config) : config_(config) {
  const auto require = [](bool ok, const std::string& what) {
    if (!ok) throw std::invalid_argument("VisualDefectConfig: " + what);
  };
  require(config_.normalised_width >= 32, "normalised_width must be >= 32");
  require(config_.max_angle_rad > 0.0 && config_.max_angle_rad < 1.5,
          "max_angle_rad must be in (0, 1.5)");
  require(config_.trim_fraction >= 0.0 && config_.trim_fraction < 0.4,
          "trim_fraction must be in [0, 0.4)");
  require(config_.dark_threshold > 0.0 && config_.dark_threshold < 1.0,
          "dark_threshold must be in (0, 1)");
  require(config_.desaturation_threshold > 0.0 && config_.desaturation_threshold < 1.0,
          "desaturation_threshold must be in (0, 1)");
  require(config_.min_blob_area >= 1, "min_blob_area must be >= 1");
  require(config_.evidence_midpoint > 0.0 && config_.evidence_slope > 0.0,
          "evidence_midpoint and evidence_slope must be > 0");
  require(config_.faint_fraction > 0.0 && config_.faint_fraction < 1.0,
          "faint_fraction must be in (0, 1)");
  require(config_.min_object_area >= 1, "min_object_area must be >= 1");
  require(config_.object_aspect >= 0.0, "object_aspect must be >= 0");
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
  const cv::Mat mask = object_mask.empty() ? SegmentWoodObject(image, config_.wood)
                                           : LargestSolidRegion(object_mask != 0);
  if (cv::countNonZero(mask) < config_.min_object_area) return evidence;
  const auto silhouette = FitCylinderSilhouette(mask);
  if (!silhouette || silhouette->radius_px < 4.0) return evidence;
  evidence.object_box = cv::boundingRect(mask);

  // the visible surface, unwrapped and scaled so the diameter is normalised_width pixels:
  // columns across the axis (uniform in arc length), rows along it
  const double scale = config_.normalised_width / (2.0 * silhouette->radius_px);
  // The oblique model (a camera above the object's upper end, its cap at the top of the
  // silhouette) holds for an axis upright in the image only. With the axis across the image (the
  // scenario's presentation) the silhouette is longer than the aspect by perspective alone (the
  // caps' rims show), its ratio fell where EstimateAxisViewCos reads an axis turned some 75
  // degrees from the line of sight, and the unwrap left out a "cap" of about half a radius at
  // whichever end the fitted axis pointed to: a stain there was never analysed (eval-visual
  // seed 9001, object 65, a severity 0.91 stain read 0.00 in every view).
  const bool upright = std::abs(silhouette->axis.y) > std::abs(silhouette->axis.x);
  const double axis_cos = config_.object_aspect > 0.0 && upright
                              ? EstimateAxisViewCos(*silhouette, config_.object_aspect)
                              : 0.0;
  const cv::Mat patch = UnwrapCylinder(image, *silhouette, config_.max_angle_rad, scale, axis_cos);
  cv::Mat inner = UnwrapCylinder(mask, *silhouette, config_.max_angle_rad, scale, axis_cos) > 128;
  const int trim_rows = static_cast<int>(config_.trim_fraction * patch.rows);
  inner.rowRange(0, std::min(trim_rows, inner.rows)).setTo(0);
  inner.rowRange(std::max(0, inner.rows - trim_rows), inner.rows).setTo(0);
  cv::erode(inner, inner, cv::getStructuringElement(cv::MORPH_RECT, cv::Size(5, 5)));
  const int inner_area = cv::countNonZero(inner);
  if (inner_area < config_.min_blob_area * 20) return evidence;
  evidence.object_found = true;

  cv::Mat lab;
  cv::cvtColor(patch, lab, cv::COLOR_BGR2Lab);
  std::vector<cv::Mat> channels;
  cv::split(lab, channels);
  cv::Mat lum;
  channels[0].convertTo(lum, CV_32F);
  cv::Mat hsv;
  cv::cvtColor(patch, hsv, cv::COLOR_BGR2HSV);
  cv::Mat saturation;
  cv::extractChannel(hsv, saturation, 1);
  const double desaturated =
      (1.0 - config_.desaturation_threshold) * MaskedMedian(saturation, inner);

  // separable background: column medians, then row medians of the remaining ratio (medians
  // ignore the defects, which cover a minority of any column or row)
  std::vector<float> column(lum.cols, 0.0f), row(lum.rows, 1.0f), values;
  std::vector<bool> row_seen(static_cast<size_t>(lum.rows), false);
  for (int c = 0; c < lum.cols; ++c) {
    values.clear();
    for (int r = 0; r < lum.rows; ++r) {
      if (inner.at<uchar>(r, c) != 0) values.push_back(lum.at<float>(r, c));
    }
    if (values.empty()) continue;
    std::nth_element(values.begin(), values.begin() + values.size() / 2, values.end());
    column[c] = values[values.size() / 2];
  }
  for (int r = 0; r < lum.rows; ++r) {
    values.clear();
    for (int c = 0; c < lum.cols; ++c) {
      if (inner.at<uchar>(r, c) != 0 && column[c] > 0.0f) {
        values.push_back(lum.at<float>(r, c) / column[c]);
      }
    }
    if (values.empty()) continue;
    std::nth_element(values.begin(), values.begin() + values.size() / 2, values.end());
    row[r] = values[values.size() / 2];
    row_seen[static_cast<size_t>(r)] = true;
  }

  // The along-axis factor is the light's slow fall-off: each row's median taken over the
  // rows around it (a fifth of the length either side). A defect as wide as most of the
  // analysed arc (a stain facing the camera) is the majority of its own rows and set their
  // medians: the raw row factors absorbed it and a severity 0.91 stain read sound (seed 9001,
  // object 65); it covers a minority of the window's rows.
  std::vector<float> smooth(row.size(), 1.0f);
  const int half = std::max(3, lum.rows / 5);
  for (int r = 0; r < lum.rows; ++r) {
    values.clear();
    for (int k = std::max(0, r - half); k <= std::min(lum.rows - 1, r + half); ++k) {
      if (row_seen[static_cast<size_t>(k)]) values.push_back(row[static_cast<size_t>(k)]);
    }
    if (values.empty()) continue;
    std::nth_element(values.begin(), values.begin() + values.size() / 2, values.end());
    smooth[static_cast<size_t>(r)] = values[values.size() / 2];
  }
  row.swap(smooth);

  // the anomalous pixels at the thresholds (255) and at faint_fraction of them (faint)
  cv::Mat anomalous = cv::Mat::zeros(lum.size(), CV_8U);
  cv::Mat faint = cv::Mat::zeros(lum.size(), CV_8U);
  const double f = config_.faint_fraction;
  for (int r = 0; r < lum.rows; ++r) {
    const float* l = lum.ptr<float>(r);
    const uchar* in = inner.ptr<uchar>(r);
    const uchar* sat = saturation.ptr<uchar>(r);
    uchar* out = anomalous.ptr<uchar>(r);
    uchar* weak = faint.ptr<uchar>(r);
    for (int c = 0; c < lum.cols; ++c) {
      const double background = column[c] * row[r];
      if (in[c] == 0 || background <= 1.0) continue;
      const double darkness = 1.0 - l[c] / background;
      const bool grey = sat[c] < desaturated;
      if (darkness > config_.dark_threshold || (darkness > 0.5 * config_.dark_threshold && grey)) {
        out[c] = 255;
      }
      if (darkness > f * config_.dark_threshold ||
          (darkness > 0.5 * f * config_.dark_threshold && grey)) {
        weak[c] = 255;
      }
    }
  }

  const auto probability = [this](double area) {
    if (area <= 0.0) return 0.0;
    const double x = std::log(area / config_.evidence_midpoint);
    return 1.0 / (1.0 + std::exp(-config_.evidence_slope * x));
  };
  cv::Mat labels, stats, centroids;
  int n = cv::connectedComponentsWithStats(anomalous, labels, stats, centroids, 8);
  int anomalous_area = 0;
  for (int i = 1; i < n; ++i) {
    const int area = stats.at<int>(i, cv::CC_STAT_AREA);
    if (area < config_.min_blob_area) continue;
    ++evidence.blobs;
    anomalous_area += area;
    evidence.largest_blob_area = std::max(evidence.largest_blob_area, static_cast<double>(area));
  }
  n = cv::connectedComponentsWithStats(faint, labels, stats, centroids, 8);
  for (int i = 1; i < n; ++i) {
    const int area = stats.at<int>(i, cv::CC_STAT_AREA);
    if (area < config_.min_blob_area) continue;
    evidence.largest_faint_blob_area =
        std::max(evidence.largest_faint_blob_area, static_cast<double>(area));
  }
  evidence.anomalous_fraction = static_cast<double>(anomalous_area) / inner_area;
  evidence.patch = patch;
  evidence.anomalies = anomalous;
  evidence.defect_probability = probability(evidence.largest_blob_area);
  evidence.faint_probability =
      std::max(evidence.defect_probability, probability(evidence.largest_faint_blob_area));
  return evidence;
}

}  // namespace conchrc::perception
