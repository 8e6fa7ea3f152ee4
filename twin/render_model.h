// What a renderer draws: a compiled model and, when that model was compiled with small stand-ins
// for its texture images, where the full images are.
//
// Why apart: the cell's object textures are 24 cube faces of 512^2 (19.7 MB in a model's
// tex_rgb) that only the GPU context reads, when they are uploaded (mjv_updateScene and
// mjr_render read the model's texture ids and types, never its images). Cell::model() is compiled
// with an 8x8 grey stand-in for each face, and a renderer of the cell uploads the full images
// from the cell's PNG assets instead (Cell::render_model()), each when a frame may show its
// object (twin/texture_residency.h), so no full copy of them stays in memory for the run.
#ifndef CONCHRC_TWIN_RENDER_MODEL_H_
#define CONCHRC_TWIN_RENDER_MODEL_H_

#include <mujoco/mujoco.h>

#include <optional>
#include <vector>

namespace conchrc::twin {

// One texture's pixels laid out as MuJoCo's mjModel::tex_rgb holds them: 8-bit RGB, row-major,
// width x height; a cube texture from six files is width x 6 width, its faces one below the other
// in MuJoCo's file order (right, left, up, down, front, back).
struct TextureImage {
  int width = 0;
  int height = 0;
  std::vector<unsigned char> rgb;  // 3 * width * height bytes
};

// The full images of a model's textures.
class TextureSource {
 public:
  virtual ~TextureSource() = default;
  // The full image of texture `id` (0 <= id < ntex) of the model this source belongs to, or
  // nullopt when the model's own image is the full one. Its type (2D, cube) is the model's.
  virtual std::optional<TextureImage> Image(int id) const = 0;
  // Whether Image(id) has a full image, without decoding it.
  virtual bool HasImage(int id) const = 0;
};

struct RenderModel {
  // A model whose texture images are its own (any model compiled from its full files).
  RenderModel(const mjModel& own) : model(&own) {}  // NOLINT(google-explicit-constructor)
  // A model compiled with stand-ins, with the source of its full images; both must outlive the
  // renderer (it uploads an image when a frame may show it: twin/texture_residency.h).
  RenderModel(const mjModel& stand_ins, const TextureSource& full)
      : model(&stand_ins), textures(&full) {}

  const mjModel* model;
  const TextureSource* textures = nullptr;
};

// Uploads the full images of `textures` into `context` (made by mjr_makeContext from `model`, or
// from a copy of its struct, in the OpenGL context current on this thread) over the stand-ins it
// uploaded: each texture is re-specified with mjr_uploadTexture, mipmaps regenerated, the images
// decoded one texture at a time and freed. Throws std::logic_error when an image does not fit
// its texture's type (a bug of the source).
void UploadTextureImages(const mjModel& model, const TextureSource& textures,
                         const mjrContext& context);

// The same for one texture `id` and its full image. Throws std::logic_error as above.
void UploadTextureImage(const mjModel& model, int id, const TextureImage& image,
                        const mjrContext& context);

}  // namespace conchrc::twin

#endif  // CONCHRC_TWIN_RENDER_MODEL_H_
