#include "twin/tag_texture.h"

#include <algorithm>
#include <cmath>
#include <numbers>
#include <opencv2/imgproc.hpp>
#include <opencv2/objdetect.hpp>
#include <stdexcept>

#include "twin/surface_texture.h"

// libpng directly, not cv::imencode: OpenCV's imgcodecs costs 44 MB of resident memory at load
// (docs/benchmarks.md, issue 19)
#include <png.h>

namespace conchrc::twin {
namespace {

constexpr double kTwoPi = 2.0 * std::numbers::pi;

void Require(bool condition, const std::string& what) {
  if (!condition) throw std::invalid_argument("tag texture: " + what);
}

}  // namespace

cv::Mat EncodeQrModules(const std::string& payload) {
  Require(!payload.empty(), "empty QR payload");
  cv::QRCodeEncoder::Params params;
  params.correction_level = cv::QRCodeEncoder::CORRECT_LEVEL_M;
  const cv::Ptr<cv::QRCodeEncoder> encoder = cv::QRCodeEncoder::create(params);
  cv::Mat code;
  try {
    encoder->encode(payload, code);
  } catch (const cv::Exception& e) {
    throw std::invalid_argument("tag texture: cannot encode QR payload '" + payload +
                                "': " + e.what());
  }
  Require(!code.empty() && code.type() == CV_8UC1,
          "QR encoder returned no code for '" + payload + "'");
  // the encoder adds its own white border: crop to the dark modules, the caller sets the quiet
  // zone
  cv::Mat dark = code < 128;
  const cv::Rect box = cv::boundingRect(dark);
  Require(box.area() > 0, "QR encoder returned a blank code for '" + payload + "'");
  cv::Mat modules = code(box).clone();
  modules.setTo(255, modules >= 128);
  modules.setTo(0, modules < 128);
  return modules;
}

namespace {

struct PixelLayout {
  int width = 0, height = 0, side = 0, module_px = 0;
  cv::Mat modules;
};

PixelLayout Pixels(const TagTextureSpec& spec) {
  Require(spec.radius_m > 0.0 && spec.height_m > 0.0, "radius_m and height_m must be > 0");
  Require(spec.tags >= 1, "tags must be >= 1, got " + std::to_string(spec.tags));
  Require(spec.pixels_per_metre >= 1000.0, "pixels_per_metre must be >= 1000");
  Require(spec.quiet_zone_modules >= 1, "quiet_zone_modules must be >= 1");
  Require(spec.tag_side_m >= 0.0, "tag_side_m must be >= 0");
  const int width = static_cast<int>(std::lround(kTwoPi * spec.radius_m * spec.pixels_per_metre));
  const int height = static_cast<int>(std::lround(spec.height_m * spec.pixels_per_metre));
  Require(width >= 64 && height >= 64, "texture smaller than 64 px: raise pixels_per_metre");

  const int share = width / spec.tags;
  const int side = spec.tag_side_m > 0.0
                       ? static_cast<int>(std::lround(spec.tag_side_m * spec.pixels_per_metre))
                       : static_cast<int>(std::min(0.62 * share, 0.8 * height));
  Require(side <= share, "tags overlap: " + std::to_string(spec.tags) + " tags of " +
                             std::to_string(spec.tag_side_m) + " m do not fit the circumference");
  Require(side <= height, "tag taller than the cylinder");
  Require(spec.rows == 1 || spec.rows == 2, "rows must be 1 or 2");
  if (spec.rows == 2) {
    const double offset = spec.row_offset * height;
    Require(2.0 * offset >= side && offset + side / 2.0 <= height / 2.0,
            "row_offset must keep the two rows apart and on the cylinder");
  }

  const cv::Mat modules = EncodeQrModules(spec.payload);
  const int total_modules = modules.cols + 2 * spec.quiet_zone_modules;
  const int module_px = side / total_modules;
  Require(module_px >= 3, "tag of " + std::to_string(side) + " px cannot print " +
                              std::to_string(total_modules) +
                              " modules at >= 3 px each: raise pixels_per_metre or tag_side_m");
  return PixelLayout{width, height, side, module_px, modules};
}

}  // namespace

TagLayout DescribeTagLayout(const TagTextureSpec& spec) {
  const PixelLayout p = Pixels(spec);
  TagLayout layout;
  for (int k = 0; k < spec.tags; ++k) {
    // as MakeTagTexture centres them: column round(k width / tags) of width columns
    layout.centre_phi_rad.push_back(
        kTwoPi * static_cast<double>(std::lround(static_cast<double>(k) * p.width / spec.tags)) /
        p.width);
  }
  if (spec.rows == 1) {
    layout.centre_z_m = {0.0};
  } else {
    layout.centre_z_m = {spec.row_offset * spec.height_m, -spec.row_offset * spec.height_m};
  }
  layout.side_m = p.side / spec.pixels_per_metre;
  layout.module_m = p.module_px / spec.pixels_per_metre;
  layout.modules = p.modules.cols;
  return layout;
}

cv::Mat MakeTagTexture(const TagTextureSpec& spec) {
  const PixelLayout layout = Pixels(spec);
  const int width = layout.width, height = layout.height, side = layout.side;
  const int module_px = layout.module_px;
  const cv::Mat& modules = layout.modules;

  // the printed tag: crisp modules, white quiet zone, centred in its square
  cv::Mat code;
  cv::resize(modules, code, cv::Size(), module_px, module_px, cv::INTER_NEAREST);
  const int pad = (side - code.cols) / 2;
  cv::Mat tag(side, side, CV_8UC1, cv::Scalar(255));
  code.copyTo(tag(cv::Rect(pad, pad, code.cols, code.rows)));

  SurfaceTextureSpec wood_spec;
  wood_spec.width = width;
  wood_spec.height = height;
  cv::Mat texture = GenerateSurfaceTexture(wood_spec, spec.wood_seed).image;

  std::vector<int> tops = {(height - side) / 2};
  if (spec.rows == 2) {
    // row 0 towards the top (row 0 of the image), row 1 towards the bottom
    const int offset = static_cast<int>(std::lround(spec.row_offset * height));
    tops = {height / 2 - offset - side / 2, height / 2 + offset - side / 2};
  }
  for (const int top : tops) {
    for (int k = 0; k < spec.tags; ++k) {
      // tag k centred at phi = 2 pi k / tags; columns wrap around the seam at u = 0
      const int centre = static_cast<int>(std::lround(static_cast<double>(k) * width / spec.tags));
      const int left = centre - side / 2;
      for (int r = 0; r < side; ++r) {
        for (int c = 0; c < side; ++c) {
          const uchar value = tag.at<uchar>(r, c) >= 128 ? 250 : 15;
          const int u = ((left + c) % width + width) % width;
          texture.at<cv::Vec3b>(top + r, u) = cv::Vec3b(value, value, value);
        }
      }
    }
  }
  return texture;
}

std::array<cv::Mat, 6> CylinderCubeFaces(const cv::Mat& unwrapped, int face_size) {
  Require(face_size >= 16, "face_size must be >= 16");
  std::array<cv::Mat, 6> faces;
  for (cv::Mat& face : faces) face.create(face_size, face_size, CV_8UC3);
  CylinderCubeFacesInto(unwrapped, faces);
  return faces;
}

void CylinderCubeFacesInto(const cv::Mat& unwrapped, const std::array<cv::Mat, 6>& faces) {
  Require(!unwrapped.empty() && unwrapped.type() == CV_8UC3,
          "CylinderCubeFaces needs a CV_8UC3 unwrapped texture");
  const int face_size = faces[0].cols;
  Require(face_size >= 16, "face_size must be >= 16");
  for (const cv::Mat& face : faces) {
    Require(face.type() == CV_8UC3 && face.rows == face_size && face.cols == face_size,
            "CylinderCubeFacesInto needs six square CV_8UC3 faces of one size");
  }
  const double width = unwrapped.cols;
  const double height = unwrapped.rows;
  for (int face = 0; face < 6; ++face) {
    cv::Mat map_u(face_size, face_size, CV_32F);
    cv::Mat map_v(face_size, face_size, CV_32F);
    for (int row = 0; row < face_size; ++row) {
      const double tc = (2.0 * row + 1.0) / face_size - 1.0;
      for (int col = 0; col < face_size; ++col) {
        const double sc = (2.0 * col + 1.0) / face_size - 1.0;
        // the object-space direction OpenGL samples at this face pixel (inverse of the face
        // selection table; MuJoCo order +X, -X, +Y, -Y, +Z, -Z)
        double x = 0.0;
        double y = 0.0;
        double z = 0.0;
        switch (face) {
          case 0:
            x = 1.0;
            y = -tc;
            z = -sc;
            break;
          case 1:
            x = -1.0;
            y = -tc;
            z = sc;
            break;
          case 2:
            x = sc;
            y = 1.0;
            z = tc;
            break;
          case 3:
            x = sc;
            y = -1.0;
            z = -tc;
            break;
          case 4:
            x = sc;
            y = -tc;
            z = 1.0;
            break;
          default:
            x = -sc;
            y = -tc;
            z = -1.0;
            break;
        }
        // the unit cylinder (radius 1, half-height 1) point in that direction: on the side if
        // |z| <= rho, else on a cap, which takes the colour of the nearest texture row
        const double rho = std::hypot(x, y);
        const double z_unit = rho > 1e-9 ? std::clamp(z / rho, -1.0, 1.0) : (z > 0 ? 1.0 : -1.0);
        double phi = std::atan2(y, x);
        if (phi < 0.0) phi += kTwoPi;
        map_u.at<float>(row, col) = static_cast<float>(phi / kTwoPi * width - 0.5);
        map_v.at<float>(row, col) =
            static_cast<float>(std::clamp((1.0 - z_unit) / 2.0 * height - 0.5, 0.0, height - 1.0));
      }
    }
    // wrap around the circumference; rows are clamped above (into the face's own pixels: remap
    // keeps a destination of the right size and type)
    cv::Mat out = faces[static_cast<std::size_t>(face)];
    cv::remap(unwrapped, out, map_u, map_v, cv::INTER_LINEAR, cv::BORDER_WRAP);
  }
}

std::array<cv::Mat, 6> MakeTagCubeFaces(const TagTextureSpec& spec, int face_size) {
  return CylinderCubeFaces(MakeTagTexture(spec), face_size);
}

std::vector<unsigned char> EncodePng(const cv::Mat& image) {
  Require(!image.empty() && image.depth() == CV_8U, "EncodePng needs a non-empty 8-bit image");
  const int channels = image.channels();
  Require(channels == 1 || channels == 3 || channels == 4,
          "EncodePng needs a grey, BGR or BGRA image");
  const cv::Mat pixels = image.isContinuous() ? image : image.clone();
  png_image png{};
  png.version = PNG_IMAGE_VERSION;
  png.width = static_cast<png_uint_32>(pixels.cols);
  png.height = static_cast<png_uint_32>(pixels.rows);
  png.format = channels == 1 ? PNG_FORMAT_GRAY : channels == 3 ? PNG_FORMAT_BGR : PNG_FORMAT_BGRA;
  png.flags = PNG_IMAGE_FLAG_FAST;  // no filters, zlib level 3: these bytes are decoded at once
  const auto stride = static_cast<png_int_32>(pixels.cols * channels);
  // one pass into a buffer of libpng's bound (the pixels plus the format's overhead)
  std::vector<unsigned char> bytes(PNG_IMAGE_PNG_SIZE_MAX(png));
  png_alloc_size_t size = bytes.size();
  if (png_image_write_to_memory(&png, bytes.data(), &size, 0, pixels.data, stride, nullptr) == 0) {
    const std::string message = png.message;
    png_image_free(&png);
    throw std::runtime_error("EncodePng: libpng: " + message);
  }
  png_image_free(&png);
  // the bound is the raw pixels' size (0.9 MB a 512^2 face, all zeroed and so resident) and the
  // cell keeps its 24 faces for the whole run: return the PNG's bytes alone, not the bound
  return std::vector<unsigned char>(bytes.begin(),
                                    bytes.begin() + static_cast<std::ptrdiff_t>(size));
}

}  // namespace conchrc::twin
