#include "twin/texture_residency.h"

#include <EGL/egl.h>
#include <malloc.h>

#include <algorithm>
#include <cmath>
#include <cstddef>
#include <optional>

namespace conchrc::twin {
namespace {

float Dot(const float* a, const float* b) { return a[0] * b[0] + a[1] * b[1] + a[2] * b[2]; }

// Whether a sphere at camera coordinates (x right, y up, z along the view) of radius r lies on the
// inner side of (or across) the side plane through the eye and the line x = edge * z / near
// (`sign` +1 for the right or top edge, -1 for the left or bottom one).
bool InsideSide(float lateral, float z, float r, float edge, float near, float sign) {
  // the plane's outward normal in the (lateral, z) plane is sign * (near, -edge), normalised
  const float distance = sign * (near * lateral - edge * z) / std::hypot(near, edge);
  return distance < r;
}

// The OpenGL constants used here (values from the OpenGL 4.5 core specification's tables).
constexpr unsigned kGlTexture2d = 0x0DE1;
constexpr unsigned kGlTextureCubeMap = 0x8513;
constexpr unsigned kGlTextureCubeMapPositiveX = 0x8515;  // the six faces follow it
constexpr int kGlRgb = 0x1907;
constexpr unsigned kGlUnsignedByte = 0x1401;

int Levels(int size) {
  int levels = 1;
  while (size > 1) {
    size /= 2;
    ++levels;
  }
  return levels;
}

}  // namespace

struct TextureResidency::Gl {
  void (*bind_texture)(unsigned target, unsigned texture) = nullptr;
  void (*tex_image_2d)(unsigned target, int level, int internal_format, int width, int height,
                       int border, unsigned format, unsigned type, const void* pixels) = nullptr;
};

TextureResidency::TextureResidency(const mjModel& model, const TextureSource& source, int budget)
    : model_(model),
      source_(source),
      budget_(std::max(budget, 0)),
      has_full_(static_cast<std::size_t>(model.ntex)),
      shown_at_(static_cast<std::size_t>(model.ntex), -1),
      resident_(static_cast<std::size_t>(model.ntex), false),
      full_size_(static_cast<std::size_t>(model.ntex), 0),
      gl_(std::make_unique<Gl>()) {
  using BindFn = void (*)(unsigned, unsigned);
  using TexImageFn = void (*)(unsigned, int, int, int, int, int, unsigned, unsigned, const void*);
  gl_->bind_texture = reinterpret_cast<BindFn>(eglGetProcAddress("glBindTexture"));
  gl_->tex_image_2d = reinterpret_cast<TexImageFn>(eglGetProcAddress("glTexImage2D"));
  for (int id = 0; id < model.ntex; ++id)
    has_full_[static_cast<std::size_t>(id)] = source.HasImage(id);
}

TextureResidency::~TextureResidency() = default;

void TextureResidency::Release(int id, const mjrContext& context) {
  const std::size_t i = static_cast<std::size_t>(id);
  mjr_uploadTexture(&model_, &context, id);  // the stand-in at level 0, its mipmaps regenerated
  // The full image's smaller levels are still defined and keep the driver's storage of the whole
  // full texture alive (Mesa's images hold their mipmap tree): each is re-specified empty.
  if (gl_->bind_texture == nullptr || gl_->tex_image_2d == nullptr) return;
  const bool cube = model_.tex_type[id] != mjTEXTURE_2D;
  const int stand_in =
      cube ? model_.tex_width[id] : std::max(model_.tex_width[id], model_.tex_height[id]);
  const unsigned target = cube ? kGlTextureCubeMap : kGlTexture2d;
  gl_->bind_texture(target, context.texture[id]);
  for (int level = Levels(stand_in); level < Levels(full_size_[i]); ++level) {
    for (int face = 0; face < (cube ? 6 : 1); ++face) {
      const unsigned face_target =
          cube ? kGlTextureCubeMapPositiveX + static_cast<unsigned>(face) : kGlTexture2d;
      gl_->tex_image_2d(face_target, level, kGlRgb, 0, 0, 0, kGlRgb, kGlUnsignedByte, nullptr);
    }
  }
}

int TextureResidency::resident() const {
  return static_cast<int>(std::count(resident_.begin(), resident_.end(), true));
}

bool TextureResidency::MayShow(const mjvGeom& geom, const mjvScene& scene,
                               const mjrRect& viewport) {
  const float r = geom.modelrbound;
  if (r <= 0.0f || viewport.height <= 0 || viewport.width <= 0) return true;  // no bound: assume
  // mjr_render draws the mean of the scene's two cameras (they differ only in stereo); testing
  // both is conservative in stereo and the same in mono.
  for (const mjvGLCamera& camera : scene.camera) {
    const float offset[3] = {geom.pos[0] - camera.pos[0], geom.pos[1] - camera.pos[1],
                             geom.pos[2] - camera.pos[2]};
    const float* forward = camera.forward;
    const float* up = camera.up;
    const float right[3] = {forward[1] * up[2] - forward[2] * up[1],
                            forward[2] * up[0] - forward[0] * up[2],
                            forward[0] * up[1] - forward[1] * up[0]};
    const float x = Dot(offset, right), y = Dot(offset, up), z = Dot(offset, forward);
    const float near = camera.frustum_near;
    if (z + r < near || z - r > camera.frustum_far) continue;
    // mjr_render widens the frustum's width to the viewport's aspect about frustum_center; the
    // 10 % margin keeps the test on the safe side of how it rounds.
    const float aspect = static_cast<float>(viewport.width) / static_cast<float>(viewport.height);
    const float half_width = 0.55f * aspect * (camera.frustum_top - camera.frustum_bottom);
    const float half_height = 0.05f * (camera.frustum_top - camera.frustum_bottom);
    const float left = camera.frustum_center - half_width;
    const float right_edge = camera.frustum_center + half_width;
    if (InsideSide(x, z, r, right_edge, near, 1.0f) && InsideSide(x, z, r, left, near, -1.0f) &&
        InsideSide(y, z, r, camera.frustum_top + half_height, near, 1.0f) &&
        InsideSide(y, z, r, camera.frustum_bottom - half_height, near, -1.0f)) {
      return true;
    }
  }
  return false;
}

void TextureResidency::Prepare(const mjvScene& scene, const mjrRect& viewport,
                               const mjrContext& context) {
  ++frame_;
  bool reflects = false;
  if (scene.flags[mjRND_REFLECTION] != 0) {
    for (int g = 0; g < scene.ngeom; ++g) reflects = reflects || scene.geoms[g].reflectance > 0.0f;
  }
  int needed = 0;
  auto need = [&](int id) {
    const std::size_t i = static_cast<std::size_t>(id);
    if (shown_at_[i] == frame_) return;
    shown_at_[i] = frame_;
    ++needed;
    if (resident_[i]) return;
    const std::optional<TextureImage> image = source_.Image(id);
    if (!image) return;  // the model's own image is the full one
    UploadTextureImage(model_, id, *image, context);
    resident_[i] = true;
    full_size_[i] =
        model_.tex_type[id] != mjTEXTURE_2D ? image->width : std::max(image->width, image->height);
    ++uploads_;
  };
  if (reflects) {
    for (int id = 0; id < model_.ntex; ++id) {
      if (has_full_[static_cast<std::size_t>(id)]) need(id);
    }
  } else {
    for (int g = 0; g < scene.ngeom; ++g) {
      const mjvGeom& geom = scene.geoms[g];
      if (geom.texid < 0 || geom.texid >= model_.ntex ||
          !has_full_[static_cast<std::size_t>(geom.texid)]) {
        continue;
      }
      if (shown_at_[static_cast<std::size_t>(geom.texid)] != frame_ &&
          MayShow(geom, scene, viewport)) {
        need(geom.texid);
      }
    }
  }
  // Beyond the budget, the least recently needed full images give their memory back: the
  // model's stand-in is specified again in their place (mjr_uploadTexture from the model).
  const int keep = std::max(budget_, needed);
  int count = resident();
  bool released = false;
  while (count > keep) {
    int oldest = -1;
    for (int id = 0; id < model_.ntex; ++id) {
      const std::size_t i = static_cast<std::size_t>(id);
      if (resident_[i] && shown_at_[i] != frame_ &&
          (oldest < 0 || shown_at_[i] < shown_at_[static_cast<std::size_t>(oldest)])) {
        oldest = id;
      }
    }
    if (oldest < 0) break;
    Release(oldest, context);
    resident_[static_cast<std::size_t>(oldest)] = false;
    --count;
    released = true;
  }
  // The freed full images (the driver's 8.4 MB and the decoded 4.7 MB of each) are holes in the
  // heap that glibc keeps resident, since its mmap threshold has grown past their size after the
  // first large free; giving their pages back here (once per evicted object) keeps the resident
  // memory bounded by the budget rather than by the objects seen so far.
  if (released) malloc_trim(0);
}

}  // namespace conchrc::twin
