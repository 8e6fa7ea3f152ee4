#include "twin/cell_textures.h"

#include <png.h>

#include <cstring>
#include <stdexcept>
#include <utility>

namespace conchrc::twin {

CellTextures::CellTextures(const std::map<std::string, std::vector<unsigned char>>* assets,
                           std::map<int, CubeFaceFiles> cube_faces)
    : assets_(assets), cube_faces_(std::move(cube_faces)) {}

std::optional<TextureImage> CellTextures::Image(int id) const {
  const auto found = cube_faces_.find(id);
  if (found == cube_faces_.end()) return std::nullopt;
  TextureImage cube;
  std::size_t face_bytes = 0;
  for (std::size_t f = 0; f < found->second.size(); ++f) {
    const std::string& file = found->second[f];
    if (assets_ == nullptr || assets_->find(file) == assets_->end()) {
      throw std::logic_error("CellTextures: no asset '" + file + "' for texture " +
                             std::to_string(id));
    }
    const std::vector<unsigned char>& bytes = assets_->at(file);
    const TextureImage face = DecodePngRgb(bytes, file);
    if (f == 0) {
      cube.width = face.width;
      cube.height = 6 * face.width;
      face_bytes = face.rgb.size();
      cube.rgb.resize(6 * face_bytes);
    }
    if (face.width != face.height || face.width != cube.width) {
      throw std::logic_error("CellTextures: face '" + file + "' is " + std::to_string(face.width) +
                             "x" + std::to_string(face.height) + ", expected " +
                             std::to_string(cube.width) + " square");
    }
    std::memcpy(cube.rgb.data() + f * face_bytes, face.rgb.data(), face_bytes);
  }
  return cube;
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
