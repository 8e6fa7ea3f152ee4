// The full images of the cell's object textures, made again from each object's recipe (its tag
// or surface spec) when a renderer asks for them (twin/render_model.h says why Cell::model() holds
// stand-ins). The cell keeps no image of its own: its PNG faces were 1.1 MB an object, kept for
// the whole run though a renderer uploads an object's image a few times (twin/texture_residency.h).
#ifndef CONCHRC_TWIN_CELL_TEXTURES_H_
#define CONCHRC_TWIN_CELL_TEXTURES_H_

#include <array>
#include <map>
#include <set>
#include <span>
#include <string>
#include <vector>

#include "perception/inspection_label.h"
#include "twin/cell_config.h"
#include "twin/render_model.h"
#include "twin/tag_texture.h"

namespace conchrc::twin {

// A cube texture's six face files, in MuJoCo's order (fileright, fileleft, fileup, filedown,
// filefront, fileback).
using CubeFaceFiles = std::array<std::string, 6>;

// What an object's cube texture is made from: its tags (objects.surface tag) or its wood and
// defects (visual), both drawn from spec.wood_seed.
struct ObjectTexture {
  ObjectSurface surface = ObjectSurface::kTag;
  perception::InspectionLabel label = perception::InspectionLabel::kNa;
  TagTextureSpec spec;  // payload, radius, height and wood_seed set
  CubeFaceFiles files;  // the MJCF's face file names
};

// The six 512 x 512 BGR faces of the object's cube texture, in MuJoCo's order (deterministic: the
// same recipe gives the same pixels).
std::array<cv::Mat, 6> ObjectCubeFaces(const ObjectTexture& texture);

class CellTextures final : public TextureSource {
 public:
  CellTextures() = default;
  // texture id -> its recipe
  explicit CellTextures(std::map<int, ObjectTexture> textures);

  // The six faces made and stacked as MuJoCo's LoadCubeSeparate stacks them from the PNG files
  // (RGB, no flips: the cell's textures ask for none); nullopt for a texture with no recipe.
  std::optional<TextureImage> Image(int id) const override;
  bool HasImage(int id) const override { return textures_.count(id) != 0; }

  // Every face as the PNG file the MJCF names (file name -> bytes), for an export; the textures
  // whose ids are in `except` are left out (a caller that brings its own faces for them).
  std::map<std::string, std::vector<unsigned char>> EncodeFaces(
      const std::set<int>& except = {}) const;

 private:
  std::map<int, ObjectTexture> textures_;
};

// PNG bytes to 8-bit RGB (libpng's simplified reader; the cell's faces are RGB PNGs already).
// Throws std::logic_error naming `what` when the bytes are not a PNG.
TextureImage DecodePngRgb(std::span<const unsigned char> png, const std::string& what);

}  // namespace conchrc::twin

#endif  // CONCHRC_TWIN_CELL_TEXTURES_H_
