// Which full texture images a renderer's GPU context holds, frame by frame.
//
// Why: every object of the cell has its own cube texture (six 512^2 faces: its tags and defects),
// which the software renderer stores as RGBX with mipmaps, 8.4 MB an object. Uploaded all at once
// (what UploadTextureImages does) the renderer's memory grows with the object count, 270 MB at
// the cell's 32, although a view shows a few objects. A TextureResidency uploads an object's full
// image when a frame may show it (its bounding sphere meets the camera's frustum) and puts the
// model's small stand-in back for the least recently shown ones beyond a budget. A geom outside
// the frustum adds no pixel, so the pictures are those of a renderer holding every full image.
// Mirror reflections draw geoms from outside the frustum: when a frame has a reflecting geom,
// every full image is made resident for it.
#ifndef CONCHRC_TWIN_TEXTURE_RESIDENCY_H_
#define CONCHRC_TWIN_TEXTURE_RESIDENCY_H_

#include <mujoco/mujoco.h>

#include <cstdint>
#include <memory>
#include <vector>

#include "twin/render_model.h"

namespace conchrc::twin {

class TextureResidency {
 public:
  // The number of full images kept resident beyond those the current frame needs. One: a run's
  // renderer draws an object in a few views one after another (its inspection) and then others;
  // a renderer that alternates views of many objects (video tiles) sets a larger one.
  static constexpr int kDefaultBudget = 1;

  // `model`: the stand-in model the context was made from; `source`: its full images. Both must
  // outlive this object. No image is uploaded here.
  TextureResidency(const mjModel& model, const TextureSource& source, int budget = kDefaultBudget);
  ~TextureResidency();
  TextureResidency(const TextureResidency&) = delete;
  TextureResidency& operator=(const TextureResidency&) = delete;

  // Before mjr_render draws `scene` (filled by mjv_updateScene) into `viewport`: uploads the full
  // image of every source texture a geom of the frame may show that is not resident, then puts
  // stand-ins back for the least recently needed ones while more than max(budget, needed) are
  // resident. `context` is the one made from the model, current on this thread.
  void Prepare(const mjvScene& scene, const mjrRect& viewport, const mjrContext& context);

  // How many full images are resident now, and how many uploads there were (for tests and the
  // memory report).
  int resident() const;
  void set_budget(int budget) { budget_ = budget < 0 ? 0 : budget; }
  int budget() const { return budget_; }
  std::int64_t uploads() const { return uploads_; }

 private:
  // Whether the geom's bounding sphere meets the frustum of the scene's camera over `viewport`.
  static bool MayShow(const mjvGeom& geom, const mjvScene& scene, const mjrRect& viewport);
  // Puts texture `id`'s stand-in back and frees every level of its full image.
  void Release(int id, const mjrContext& context);
  struct Gl;  // the two OpenGL entry points Release needs

  const mjModel& model_;
  const TextureSource& source_;
  int budget_;
  std::vector<bool> has_full_;          // per texture id: the source has a full image for it
  std::vector<std::int64_t> shown_at_;  // per texture id: the frame that last needed it, -1 never
  std::vector<bool> resident_;          // per texture id: its full image is in the context
  std::vector<int> full_size_;          // per texture id: the full image's side (cube: a face's)
  std::unique_ptr<Gl> gl_;
  std::int64_t frame_ = 0;
  std::int64_t uploads_ = 0;
};

}  // namespace conchrc::twin

#endif  // CONCHRC_TWIN_TEXTURE_RESIDENCY_H_
