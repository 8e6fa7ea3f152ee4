// QR code decoding with zbar (OpenCV 4.6 as packaged by Debian 12 is built without its QR decoder).
#pragma once

#include <opencv2/core.hpp>
#include <string>
#include <vector>

namespace conchrc::perception {

// One decoded QR symbol.
struct QrSymbol {
  // The payload bytes as zbar returns them (the tags of the cell carry ASCII text).
  std::string payload;
  // Corner points of the symbol in image pixels (x right, y down, origin at the top-left pixel),
  // in zbar's order (usually 4 points, counter-clockwise starting at the top-left finder pattern
  // as zbar located it). May be empty if zbar reports no location.
  std::vector<cv::Point2f> corners;
  // zbar's relative quality (higher is better; for QR symbols zbar reports 1).
  int quality = 0;
};

// QR decoding with a zbar image scanner configured for QR codes only. Every Decode is a function
// of its image alone: zbar's QR reader draws from a random generator (its RANSAC fits) seeded
// when the scanner is made, so one long-lived scanner read an image differently depending on
// every image scanned before it (an inspection's views decided by the objects before them).
// Each Decode therefore makes a scanner of its own. Thread-compatible: distinct decoders may be
// used on distinct threads.
class QrDecoder {
 public:
  // Decodes every QR symbol in `image`: 8-bit, 1 channel (grey), 3 channels (BGR) or 4 channels
  // (BGRA), any size. Returns the symbols in zbar's order (possibly empty). If nothing is found
  // in the image as given, one retry runs on a contrast-stretched copy (dim renders).
  // Throws std::invalid_argument for an empty image or another depth/channel count.
  std::vector<QrSymbol> Decode(const cv::Mat& image) const;
};

}  // namespace conchrc::perception
