#include "twin/render_model.h"

#include <cstddef>
#include <stdexcept>
#include <string>
#include <vector>

namespace conchrc::twin {

void UploadTextureImages(const mjModel& model, const TextureSource& textures,
                         const mjrContext& context) {
  for (int id = 0; id < model.ntex; ++id) {
    const std::optional<TextureImage> image = textures.Image(id);
    if (image) UploadTextureImage(model, id, *image, context);
  }
}

void UploadTextureImage(const mjModel& model, int id, const TextureImage& image,
                        const mjrContext& context) {
  const bool cube = model.tex_type[id] != mjTEXTURE_2D;
  if (image.width <= 0 || image.height <= 0 ||
      image.rgb.size() !=
          3 * static_cast<std::size_t>(image.width) * static_cast<std::size_t>(image.height) ||
      (cube && image.height != image.width && image.height != 6 * image.width)) {
    throw std::logic_error("UploadTextureImages: texture " + std::to_string(id) + "'s image of " +
                           std::to_string(image.width) + "x" + std::to_string(image.height) +
                           " pixels does not fit its type");
  }
  // mjr_uploadTexture reads the size, address and pixels of texture `id` from the model it is
  // given: a copy of the struct whose texture arrays are ours for this one texture re-specifies
  // the GL texture mjr_makeContext made (every level: it regenerates the mipmaps).
  std::vector<int> widths(model.tex_width, model.tex_width + model.ntex);
  std::vector<int> heights(model.tex_height, model.tex_height + model.ntex);
  std::vector<int> addresses(model.tex_adr, model.tex_adr + model.ntex);
  widths[static_cast<std::size_t>(id)] = image.width;
  heights[static_cast<std::size_t>(id)] = image.height;
  addresses[static_cast<std::size_t>(id)] = 0;
  mjModel full = model;
  full.tex_width = widths.data();
  full.tex_height = heights.data();
  full.tex_adr = addresses.data();
  full.tex_rgb = const_cast<mjtByte*>(image.rgb.data());  // read only
  mjr_uploadTexture(&full, &context, id);
}

}  // namespace conchrc::twin
