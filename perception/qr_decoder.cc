#include "perception/qr_decoder.h"

#include <zbar.h>

#include <memory>
#include <opencv2/imgproc.hpp>
#include <stdexcept>
#include <utility>

namespace conchrc::perception {
namespace {

// zbar's fourcc for 8-bit grey, spelled out (zbar's macro uses C-style casts)
constexpr unsigned long kY800 =
    'Y' | ('8' << 8) | ('0' << 16) | (static_cast<unsigned long>('0') << 24);

// Owns a zbar image header for the duration of one scan; the pixels stay owned by OpenCV.
struct ImageDeleter {
  void operator()(zbar::zbar_image_t* image) const { zbar::zbar_image_destroy(image); }
};

struct ScannerDeleter {
  void operator()(zbar::zbar_image_scanner_t* scanner) const {
    zbar::zbar_image_scanner_destroy(scanner);
  }
};

// A scanner as zbar makes it (its QR reader's random generator freshly seeded), for QR codes only.
std::unique_ptr<zbar::zbar_image_scanner_t, ScannerDeleter> MakeQrScanner() {
  std::unique_ptr<zbar::zbar_image_scanner_t, ScannerDeleter> scanner(
      zbar::zbar_image_scanner_create());
  if (!scanner) throw std::runtime_error("QrDecoder: zbar_image_scanner_create failed");
  // only QR codes: other symbologies cost time and give false positives on wood grain
  zbar::zbar_image_scanner_set_config(scanner.get(), zbar::ZBAR_NONE, zbar::ZBAR_CFG_ENABLE, 0);
  zbar::zbar_image_scanner_set_config(scanner.get(), zbar::ZBAR_QRCODE, zbar::ZBAR_CFG_ENABLE, 1);
  // no inter-frame cache: a symbol is reported from the image it is in
  zbar::zbar_image_scanner_enable_cache(scanner.get(), 0);
  return scanner;
}

std::vector<QrSymbol> Scan(zbar::zbar_image_scanner_t* scanner, const cv::Mat& grey) {
  std::unique_ptr<zbar::zbar_image_t, ImageDeleter> zimage(zbar::zbar_image_create());
  if (!zimage) throw std::runtime_error("QrDecoder: zbar_image_create failed");
  zbar::zbar_image_set_format(zimage.get(), kY800);
  zbar::zbar_image_set_size(zimage.get(), static_cast<unsigned>(grey.cols),
                            static_cast<unsigned>(grey.rows));
  // no cleanup handler: the pixels belong to `grey`, which outlives the zbar image
  zbar::zbar_image_set_data(zimage.get(), grey.data, grey.total(), nullptr);

  std::vector<QrSymbol> out;
  const int n = zbar::zbar_scan_image(scanner, zimage.get());
  if (n <= 0) return out;
  for (const zbar::zbar_symbol_t* s = zbar::zbar_image_first_symbol(zimage.get()); s != nullptr;
       s = zbar::zbar_symbol_next(s)) {
    if (zbar::zbar_symbol_get_type(s) != zbar::ZBAR_QRCODE) continue;
    QrSymbol symbol;
    symbol.payload.assign(zbar::zbar_symbol_get_data(s), zbar::zbar_symbol_get_data_length(s));
    symbol.quality = zbar::zbar_symbol_get_quality(s);
    const unsigned points = zbar::zbar_symbol_get_loc_size(s);
    for (unsigned i = 0; i < points; ++i) {
      symbol.corners.emplace_back(static_cast<float>(zbar::zbar_symbol_get_loc_x(s, i)),
                                  static_cast<float>(zbar::zbar_symbol_get_loc_y(s, i)));
    }
    out.push_back(std::move(symbol));
  }
  return out;
}

}  // namespace

std::vector<QrSymbol> QrDecoder::Decode(const cv::Mat& image) const {
  if (image.empty()) throw std::invalid_argument("QrDecoder::Decode: empty image");
  if (image.depth() != CV_8U ||
      (image.channels() != 1 && image.channels() != 3 && image.channels() != 4)) {
    throw std::invalid_argument(
        "QrDecoder::Decode: expected an 8-bit grey, BGR or BGRA image, got type " +
        cv::typeToString(image.type()));
  }
  cv::Mat grey;
  if (image.channels() == 3) {
    cv::cvtColor(image, grey, cv::COLOR_BGR2GRAY);
  } else if (image.channels() == 4) {
    cv::cvtColor(image, grey, cv::COLOR_BGRA2GRAY);
  } else {
    grey = image.isContinuous() ? image : image.clone();
  }
  const auto scanner = MakeQrScanner();
  std::vector<QrSymbol> symbols = Scan(scanner.get(), grey);
  if (!symbols.empty()) return symbols;

  // dim or low-contrast renders: stretch the grey levels to the full range and try once more
  double lo = 0.0;
  double hi = 0.0;
  cv::minMaxLoc(grey, &lo, &hi);
  if (hi - lo < 8.0) return symbols;  // blank image: nothing to stretch
  // An image of the full range (a binarised one always is) stretches to the same pixels: its
  // second scan is still worth it, as the reader's random generator has moved on, and zbar's
  // grouping of finder lines (a random sample) may succeed where the first one did not.
  cv::Mat stretched;
  grey.convertTo(stretched, CV_8U, 255.0 / (hi - lo), -lo * 255.0 / (hi - lo));
  return Scan(scanner.get(), stretched);
}

}  // namespace conchrc::perception
