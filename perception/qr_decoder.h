// QR code decoding with zbar (OpenCV 4.6 as packaged by Debian 12 is built without its QR decoder).
#pragma once

#include <memory>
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

// Owning wrapper around a zbar image scanner configured for QR codes only. Non-copyable (it owns
// the C scanner handle), movable. Not thread-safe: use one decoder per thread.
class QrDecoder {
 public:
  QrDecoder();
  ~QrDecoder();
  QrDecoder(QrDecoder&&) noexcept;
  QrDecoder& operator=(QrDecoder&&) noexcept;
  QrDecoder(const QrDecoder&) = delete;
  QrDecoder& operator=(const QrDecoder&) = delete;

  // Decodes every QR symbol in `image`: 8-bit, 1 channel (grey), 3 channels (BGR) or 4 channels
  // (BGRA), any size. Returns the symbols in zbar's order (possibly empty). If nothing is found
  // in the image as given, one retry runs on a contrast-stretched copy (dim renders).
  // Throws std::invalid_argument for an empty image or another depth/channel count.
  std::vector<QrSymbol> Decode(const cv::Mat& image);

 private:
  std::vector<QrSymbol> Scan(const cv::Mat& grey);

  struct ScannerDeleter {
    void operator()(void* scanner) const;
  };
  std::unique_ptr<void, ScannerDeleter> scanner_;
};

}  // namespace conchrc::perception
