#include "twin/cell_textures.h"

#include <png.h>

#include <algorithm>
#include <cmath>
#include <opencv2/imgproc.hpp>
#include <stdexcept>
#include <utility>

#include "twin/surface_texture.h"

namespace conchrc::twin {

namespace {

constexpr int kFaceSize = 512;  // px, each of the six faces

// The object's unwrapped lateral surface (twin/tag_texture.h's frame), BGR.
cv::Mat ObjectSurfaceImage(const ObjectTexture& texture) {
  cv::Mat surface;
  if (texture.surface == ObjectSurface::kVisual) {
    // the visual evaluation's texture density (twin/inspection_evaluation.h: 640 px round)
    const int width = 640;
    const int height =
        std::max(64, static_cast<int>(std::lround(width * texture.spec.height_m /
                                                  (2 * M_PI * texture.spec.radius_m))));
    // FAULTY: one or two defects of random kinds; NON_FAULTY: sound wood
    const SurfaceTextureSpec visual = RandomSurfaceSpec(
        texture.spec.wood_seed, texture.label == perception::InspectionLabel::kFaulty ? 1.0 : 0.0,
        width, height);
    surface = GenerateSurfaceTexture(visual, texture.spec.wood_seed).image;
  } else {
    surface = MakeTagTexture(texture.spec);
  }
  return surface;
}

}  // namespace

std::array<cv::Mat, 6> ObjectCubeFaces(const ObjectTexture& texture) {
  return CylinderCubeFaces(ObjectSurfaceImage(texture), kFaceSize);
}

CellTextures::CellTextures(std::map<int, ObjectTexture> textures)
    : textures_(std::move(textures)) {}

std::optional<TextureImage> CellTextures::Image(int id) const {
  const auto found = textures_.find(id);
  if (found == textures_.end()) return std::nullopt;
  const cv::Mat surface = ObjectSurfaceImage(found->second);
  TextureImage cube;
  cube.width = kFaceSize;
  cube.height = 6 * kFaceSize;
  const std::size_t face_bytes = static_cast<std::size_t>(kFaceSize) * kFaceSize * 3;
  cube.rgb.resize(6 * face_bytes);
  // the faces are made straight into the stacked image (no second copy of 4.7 MB at an upload)
  std::array<cv::Mat, 6> faces;
  for (std::size_t f = 0; f < faces.size(); ++f) {
    faces[f] = cv::Mat(kFaceSize, kFaceSize, CV_8UC3, cube.rgb.data() + f * face_bytes);
  }
  CylinderCubeFacesInto(surface, faces);
  // what MuJoCo reads from the face's PNG: RGB, rows top to bottom
  for (cv::Mat& face : faces) cv::cvtColor(face, face, cv::COLOR_BGR2RGB);
  return cube;
}

std::map<std::string, std::vector<unsigned char>> CellTextures::EncodeFaces(
    const std::set<int>& except) const {
  std::map<std::string, std::vector<unsigned char>> files;
  for (const auto& [id, texture] : textures_) {
    if (except.count(id) != 0) continue;
    const std::array<cv::Mat, 6> faces = ObjectCubeFaces(texture);
    for (std::size_t f = 0; f < faces.size(); ++f) files[texture.files[f]] = EncodePng(faces[f]);
  }
  return files;
}

TextureImage DecodePngRgb(std::span<const unsigned char> png, const std::string& what) {
  png_image image{};
  image.version = PNG_IMAGE_VERSION;
  if (png_image_begin_read_from_memory(&image, png.data(), png.size()) == 0) {
    const std::string message = image.message;
    png_image_free(&image);
    throw std::logic_error(what + ": not a PNG (libpng: " + message + ")");
  }
  image.format = PNG_FORMAT_RGB;
  TextureImage out;
  out.width = static_cast<int>(image.width);
  out.height = static_cast<int>(image.height);
  out.rgb.resize(PNG_IMAGE_SIZE(image));
  if (png_image_finish_read(&image, nullptr, out.rgb.data(), 0, nullptr) == 0) {
    const std::string message = image.message;
    png_image_free(&image);
    throw std::logic_error(what + ": libpng could not decode it: " + message);
  }
  return out;
}

}  // namespace conchrc::twin
