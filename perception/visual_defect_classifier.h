// Visual defect evidence from one camera view of a wooden object (the visual defect mode, beyond
// the paper's QR surrogate): finds the object, normalises its scale, and looks for surface
// anomalies that are much darker or greyer than the wood around them (cracks, knots, stains),
// while sound wood grain stays under the thresholds. Pure OpenCV, no learned weights.
#pragma once

#include <opencv2/core.hpp>

#include "perception/cylinder_unwrap.h"

namespace conchrc::perception {

struct VisualDefectConfig {
  // The object's diameter in the image is resampled to this many pixels; the other pixel
  // quantities below are in that normalised frame. >= 32.
  int normalised_width = 160;
  // The visible half-cylinder is unwrapped (cylinder_unwrap.h) over |angle| <= this, radians,
  // in (0, pi/2): beyond it the limbs are too foreshortened and shaded to judge.
  double max_angle_rad = 0.8;
  // Fraction of the object's length trimmed at each end (caps, gripper fingers), in [0, 0.4).
  double trim_fraction = 0.1;
  // Shading is separable on the unwrapped patch (across the axis it follows the light, along
  // it it is constant): the background luminance is the median of each column times the median
  // of each row of the ratio, taken over the rows within a fifth of the length (a running
  // median: a defect wider than half the arc is the majority of its own rows). A pixel is anomalous
  // when it is darker than that by this fraction ...
  double dark_threshold = 0.24;
  // ... or darker by half that and desaturated: HSV saturation below (1 - this) times the
  // object's median saturation (greyish stains; multiplicative shading and grain keep the
  // saturation), in (0, 1).
  double desaturation_threshold = 0.3;
  // Anomalous blobs smaller than this (normalised pixels) are noise.
  int min_blob_area = 6;
  // The defect probability of a view is a logistic function of log(largest blob area):
  // 0.5 at `evidence_midpoint` normalised pixels, steepness `evidence_slope` per unit of log.
  double evidence_midpoint = 30.0;
  double evidence_slope = 3.0;
  // Faint evidence: the same test at this fraction of the thresholds above, in (0, 1). Its
  // largest blob, through the same logistic, is how near the view came to showing a defect: a
  // sound reading's confidence is 1 minus the strongest such evidence (a defect too faint to
  // cross the thresholds but plain at this fraction is sent to the operator, na, rather than
  // called sound with confidence 1).
  double faint_fraction = 0.8;
  // The objects' height / diameter (the cell's cylinders: 0.10 / 0.04 = 2.5), > 0 for views
  // from above the object (a camera looking down on an upright object: the cap shows at the top
  // of the silhouette): the angle between axis and line of sight is estimated from the
  // silhouette's proportions and the oblique unwrap of cylinder_unwrap.h leaves the cap out.
  // Applied only when the silhouette's axis is nearer the image's vertical than its horizontal
  // (an axis across the image is a side view). 0: side views assumed.
  double object_aspect = 0.0;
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
  // The same for the faint evidence (faint_fraction of the thresholds), >= the above.
  double largest_faint_blob_area = 0.0;
  double faint_probability = 0.0;
  // The normalised object patch (BGR) and its anomalous pixels (CV_8U, 255), for display and
  // reports; empty when no object was found.
  cv::Mat patch;
  cv::Mat anomalies;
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
