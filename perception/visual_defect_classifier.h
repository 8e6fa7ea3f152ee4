// Visual defect evidence from one camera view of a wooden object (the visual defect mode, beyond
// the paper's QR surrogate): finds the object, normalises its scale, and looks for surface
// anomalies that are much darker or greyer than the wood around them (cracks, knots, stains),
// while sound wood grain stays under the thresholds. Pure OpenCV, no learned weights.
#pragma once

#include <opencv2/core.hpp>

#include "perception/cylinder_unwrap.h"

namespace conchrc::perception {

struct VisualDefectConfig {
  // The object's width in the image (its short side) is resampled to this many pixels; the
  // other pixel quantities below are in that normalised frame. >= 32.
  int normalised_width = 160;
  // Fraction of the object's width trimmed from each side of its silhouette (shading falls off
  // at the limbs of a cylinder), in [0, 0.4).
  double trim_fraction = 0.12;
  // Local background: median of the luminance over a window of this fraction of the width.
  double background_window_fraction = 0.35;
  // A pixel is anomalous when it is darker than its local background by this fraction ...
  double dark_threshold = 0.24;
  // ... or darker by half that and this far (CIE Lab a*b* distance, 8-bit Lab units) from the
  // object's median colour (greyish stains).
  double chroma_threshold = 10.0;
  // Anomalous blobs smaller than this (normalised pixels) are noise.
  int min_blob_area = 6;
  // The defect probability of a view is a logistic function of log(largest blob area):
  // 0.5 at `evidence_midpoint` normalised pixels, steepness `evidence_slope` per unit of log.
  double evidence_midpoint = 30.0;
  double evidence_slope = 3.0;
  // Segmentation by colour when no mask is given.
  WoodColourRange wood;
  // The object must cover at least this many image pixels to be analysed.
  int min_object_area = 400;
};

struct ViewDefectEvidence {
  bool object_found = false;
  cv::Rect object_box;              // image pixels
  double largest_blob_area = 0.0;   // normalised pixels
  double anomalous_fraction = 0.0;  // of the analysed (trimmed) object area
  int blobs = 0;                    // anomalous blobs above min_blob_area
  double defect_probability = 0.0;  // in [0, 1]; 0 when no object was found
};

class VisualDefectClassifier {
 public:
  // Throws std::invalid_argument for a config outside the documented ranges.
  explicit VisualDefectClassifier(VisualDefectConfig config = {});

  // `image`: 8-bit BGR. `object_mask` (optional): 8-bit, same size, non-zero on the object; when
  // empty the object is segmented by wood colour (largest wood-coloured region, convex hull).
  // Throws std::invalid_argument for a wrong image type or a mask of another size.
  ViewDefectEvidence Analyse(const cv::Mat& image, const cv::Mat& object_mask = cv::Mat()) const;

  const VisualDefectConfig& config() const { return config_; }

 private:
  VisualDefectConfig config_;
};

}  // namespace conchrc::perception
