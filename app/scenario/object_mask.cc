#include "app/scenario/object_mask.h"

#include <opencv2/imgproc.hpp>

namespace conchrc::app {

cv::Mat DepthBandMask(const cv::Mat& depth, double distance, double band) {
  cv::Mat mask;
  cv::inRange(depth, distance - band, distance + band, mask);
  return mask;
}

cv::Mat PresentedObjectMask(const twin::Frame& frame, double distance, bool tags) {
  const cv::Mat near = DepthBandMask(frame.depth, distance, kPresentedDepthBand);
  cv::Mat hsv, coloured, tag_ink, tag_paper;
  cv::cvtColor(frame.bgr, hsv, cv::COLOR_BGR2HSV);
  cv::inRange(hsv, cv::Scalar(0, 40, 0), cv::Scalar(180, 255, 255), coloured);
  cv::Mat mask = near & coloured;
  if (tags) {
    cv::inRange(hsv, cv::Scalar(0, 0, 0), cv::Scalar(180, 255, 50), tag_ink);
    cv::inRange(hsv, cv::Scalar(0, 0, 190), cv::Scalar(180, 255, 255), tag_paper);
    mask |= near & (tag_ink | tag_paper);
  }
  return mask;
}

}  // namespace conchrc::app
