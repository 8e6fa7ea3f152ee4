// The presented object's pixels in an inspection view, from the rendered depth (an RGB-D
// camera's segmentation) and colour: what the defect inspector is given as the object's mask.
#ifndef CONCHRC_APP_SCENARIO_OBJECT_MASK_H_
#define CONCHRC_APP_SCENARIO_OBJECT_MASK_H_

#include <opencv2/core.hpp>

#include "twin/offscreen_renderer.h"

namespace conchrc::app {

// Pixels whose depth (CV_32F, metres from the camera) lies within `band` of `distance`:
// CV_8U, 255 inside.
cv::Mat DepthBandMask(const cv::Mat& depth, double distance, double band);

// The depth band kept for the object presented at `distance` m in the scenario's views, m.
inline constexpr double kPresentedDepthBand = 0.12;

// The object alone in a view rendered with depth: pixels within kPresentedDepthBand of
// `distance` (not the wooden table behind, further than 0.5 m from the camera) that are not
// the gripper's grey fingers. Wood has colour (saturation above about 15 %); with `tags`, a
// tag's black and white modules are kept too (the fingers are mid-grey). CV_8U, 255 inside.
cv::Mat PresentedObjectMask(const twin::Frame& frame, double distance, bool tags);

}  // namespace conchrc::app

#endif  // CONCHRC_APP_SCENARIO_OBJECT_MASK_H_
