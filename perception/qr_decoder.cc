#include "perception/qr_decoder.h"

#include <zbar.h>

#include <opencv2/imgproc.hpp>
#include <stdexcept>
#include <utility>

namespace conchrc::perception {
namespace {

zbar::zbar_image_scanner_t* AsScanner(void* handle) {
  return static_cast<zbar::zbar_image_scanner_t*>(handle);
}

// zbar's fourcc for 8-bit grey, spelled out (zbar's macro uses C-style casts)
constexpr unsigned long kY800 =
    'Y' | ('8' << 8) | ('0' << 16) | (static_cast<unsigned long>('0') << 24);

// Owns a zbar image header for the duration of one scan; the pixels stay owned by OpenCV.
struct ImageDeleter {
  void operator()(zbar::zbar_image_t* image) const { zbar::zbar_image_destroy(image); }
};

}  // namespace

void QrDecoder::ScannerDeleter::operator()(void* scanner) const {
  if (scanner != nullptr) zbar::zbar_image_scanner_destroy(AsScanner(scanner));
}

QrDecoder::QrDecoder() : scanner_(zbar::zbar_image_scanner_create()) {
  if (!scanner_) throw std::runtime_error("QrDecoder: zbar_image_scanner_create failed");
  // only QR codes: other symbologies cost time and give false positives on wood grain
  zbar::zbar_image_scanner_set_config(AsScanner(scanner_.get()), zbar::ZBAR_NONE,
                                      zbar::ZBAR_CFG_ENABLE, 0);
  zbar::zbar_image_scanner_set_config(AsScanner(scanner_.get()), zbar::ZBAR_QRCODE,
                                      zbar::ZBAR_CFG_ENABLE, 1);
  // the scanner keeps no inter-frame cache: each call is independent
  zbar::zbar_image_scanner_enable_cache(AsScanner(scanner_.get()), 0);
}

QrDecoder::~QrDecoder() = default;
QrDecoder::QrDecoder(QrDecoder&&) noexcept = default;
QrDecoder& QrDecoder::operator=(QrDecoder&&) noexcept = default;

std::vector<QrSymbol> QrDecoder::Decode(const cv::Mat& image) {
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
  std::vector<QrSymbol> symbols = Scan(grey);
  if (!symbols.empty()) return symbols;

  // dim or low-contrast renders: stretch the grey levels to the full range and try once more
  double lo = 0.0;
  double hi = 0.0;
  cv::minMaxLoc(grey, &lo, &hi);
  if (hi - lo < 8.0) return symbols;  // blank image: nothing to stretch
  cv::Mat stretched;
  grey.convertTo(stretched, CV_8U, 255.0 / (hi - lo), -lo * 255.0 / (hi - lo));
  return Scan(stretched);
}

std::vector<QrSymbol> QrDecoder::Scan(const cv::Mat& grey) {
  std::unique_ptr<zbar::zbar_image_t, ImageDeleter> zimage(zbar::zbar_image_create());
  if (!zimage) throw std::runtime_error("QrDecoder: zbar_image_create failed");
  zbar::zbar_image_set_format(zimage.get(), kY800);
  zbar::zbar_image_set_size(zimage.get(), static_cast<unsigned>(grey.cols),
                            static_cast<unsigned>(grey.rows));
  // no cleanup handler: the pixels belong to `grey`, which outlives the zbar image
  zbar::zbar_image_set_data(zimage.get(), grey.data, grey.total(), nullptr);

  std::vector<QrSymbol> out;
  const int n = zbar::zbar_scan_image(AsScanner(scanner_.get()), zimage.get());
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

}  // namespace conchrc::perception
