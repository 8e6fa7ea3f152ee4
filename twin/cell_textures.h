// The full images of the cell's object textures, decoded from the assembled cell's PNG faces
// when a renderer asks for them (twin/render_model.h says why Cell::model() holds stand-ins).
#ifndef CONCHRC_TWIN_CELL_TEXTURES_H_
#define CONCHRC_TWIN_CELL_TEXTURES_H_

#include <array>
#include <map>
#include <span>
#include <string>
#include <vector>

#include "twin/render_model.h"

namespace conchrc::twin {

// A cube texture's six face files, in MuJoCo's order (fileright, fileleft, fileup, filedown,
// filefront, fileback).
using CubeFaceFiles = std::array<std::string, 6>;

class CellTextures final : public TextureSource {
 public:
  CellTextures() = default;
  // `assets`: file name -> PNG bytes (the assembled cell's); it must outlive this object.
  // `cube_faces`: texture id -> its face files, each a square PNG of one size in `assets`.
  CellTextures(const std::map<std::string, std::vector<unsigned char>>* assets,
               std::map<int, CubeFaceFiles> cube_faces);

  // The six faces decoded and stacked as MuJoCo's LoadCubeSeparate stacks them (no flips: the
  // cell's textures ask for none); nullopt for a texture that is not one of `cube_faces`.
  // Throws std::logic_error if a face is missing, not a PNG, or not square of the first's size:
  // the cell made them, so that is a bug, not bad input.
  std::optional<TextureImage> Image(int id) const override;
  bool HasImage(int id) const override { return cube_faces_.count(id) != 0; }

 private:
  const std::map<std::string, std::vector<unsigned char>>* assets_ = nullptr;
  std::map<int, CubeFaceFiles> cube_faces_;
};

// PNG bytes to 8-bit RGB (libpng's simplified reader; the cell's faces are RGB PNGs already).
// Throws std::logic_error naming `what` when the bytes are not a PNG.
TextureImage DecodePngRgb(std::span<const unsigned char> png, const std::string& what);

}  // namespace conchrc::twin

#endif  // CONCHRC_TWIN_CELL_TEXTURES_H_
