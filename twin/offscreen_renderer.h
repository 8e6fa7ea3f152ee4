// Off-screen rendering of a MuJoCo model into OpenCV images, through an EglContext.
//
// Owns MuJoCo's visualisation state (mjvScene, mjvOption, mjvCamera) and the GPU-side mjrContext,
// rendering into MuJoCo's offscreen framebuffer (mjFB_OFFSCREEN). mjr_readPixels returns rows
// bottom-up and RGB; this class reads through PixelReadback instead (the same pixels, faster),
// which flips and converts once, so every image it returns is upright (row 0 is the top of the
// view) and BGR like the rest of OpenCV.
//
// Threads: MuJoCo's mjrContext lives in the EglContext's OpenGL context, which is current on one
// thread at a time. Construct, render and destroy an OffscreenRenderer on the thread where the
// EglContext is current (the thread that created it, unless it was moved with ReleaseCurrent /
// MakeCurrent). Render throws std::logic_error when called on another thread. The EglContext and
// the mjModel must outlive the renderer.
#ifndef CONCHRC_TWIN_OFFSCREEN_RENDERER_H_
#define CONCHRC_TWIN_OFFSCREEN_RENDERER_H_

#include <mujoco/mujoco.h>

#include <array>
#include <memory>
#include <opencv2/core.hpp>
#include <stdexcept>
#include <string>
#include <string_view>

#include "twin/egl_context.h"
#include "twin/pixel_readback.h"
#include "twin/render_model.h"
#include "twin/texture_residency.h"

namespace conchrc::twin {

// A requested image size the model's offscreen buffer cannot hold (or a non-positive size). The
// message names the size, the limit and the MJCF attribute that raises it.
class RenderSizeError : public std::invalid_argument {
 public:
  using std::invalid_argument::invalid_argument;
};

// A camera name the model does not have. The message lists the model's cameras.
class UnknownCameraError : public std::invalid_argument {
 public:
  using std::invalid_argument::invalid_argument;
};

// A free (orbiting) camera, as in MuJoCo's viewer: it looks at `lookat` (world frame, metres)
// from `distance` metres away, at `azimuth_deg` about the world z axis and `elevation_deg` above
// the horizontal plane (negative looks down). Vertical field of view: model->vis.global.fovy.
struct FreeCamera {
  std::array<double, 3> lookat = {0.0, 0.0, 0.0};
  double distance = 2.0;
  double azimuth_deg = 90.0;
  double elevation_deg = -45.0;
};

// MuJoCo's default free camera of `model` (mjv_defaultFreeCamera): it looks at the model's centre
// (model.stat.center) from 1.5 extents away, at the model's default azimuth and elevation; the
// view MuJoCo's `simulate` opens with and `mujoco-record` records.
FreeCamera DefaultFreeCamera(const mjModel& model);

// One rendered view. `bgr` is CV_8UC3, upright. `depth`, when requested, is CV_32F, upright, the
// same size: per pixel the distance in metres from the camera plane along the viewing axis
// (z-depth, not distance along the ray); pixels where nothing was drawn read as the far clipping
// distance (model->vis.map.zfar * model->stat.extent). Empty when not requested.
struct Frame {
  cv::Mat bgr;
  cv::Mat depth;
};

// MuJoCo's visual quality settings of a renderer's buffer (<visual><quality/>), for renderers
// that may trade picture for speed (video): -1 keeps the model's value. `samples`: the offscreen
// buffer's multisampling (offsamples, 0 = none); `shadow_size`: the shadow map's side in pixels
// (shadowsize; only lights with castshadow draw into it). With -1 and no light that casts
// shadows, no shadow map is made (it would never be used: the same pixels, 16 MB less at 2048).
struct RenderQuality {
  int samples = -1;
  int shadow_size = -1;
};

class OffscreenRenderer {
 public:
  // Precondition: `context` is current on the calling thread. `max_geoms` bounds the geoms per
  // frame (mjvScene capacity; extra geoms are dropped with a MuJoCo warning). Throws
  // std::logic_error if the context is not current here, twin::MujocoError if MuJoCo rejects
  // the OpenGL context.
  //
  // `model` is a model (its own texture images drawn) or a RenderModel with the source of its
  // full texture images (Cell::render_model()), uploaded in place of the model's stand-ins when a
  // frame may show them (twin/texture_residency.h): the same pixels as a model compiled from the
  // full files, with no copy of them kept here and the GPU memory of a few, not of every object.
  OffscreenRenderer(const EglContext& context, const RenderModel& model, int max_geoms = 5000);
  // Same, with an offscreen buffer of `buffer_width` x `buffer_height` pixels instead of the
  // model's (<visual><global offwidth offheight/>), for renderers that only ever draw smaller
  // views: the buffer is multisampled colour and depth, about 40 bytes a pixel on the software
  // renderer (1280x960: 49 MB), and the image of a view does not depend on the buffer around it.
  // Throws RenderSizeError when the size is not positive or exceeds the model's buffer.
  OffscreenRenderer(const EglContext& context, const RenderModel& model, int buffer_width,
                    int buffer_height, int max_geoms = 5000);
  // Same, with the buffer's quality settings changed (the model itself is not touched). Throws
  // RenderSizeError as above, std::invalid_argument for samples above 16 or a shadow size
  // outside 16..8192.
  OffscreenRenderer(const EglContext& context, const RenderModel& model, int buffer_width,
                    int buffer_height, const RenderQuality& quality, int max_geoms = 5000);
  ~OffscreenRenderer();
  OffscreenRenderer(const OffscreenRenderer&) = delete;
  OffscreenRenderer& operator=(const OffscreenRenderer&) = delete;
  OffscreenRenderer(OffscreenRenderer&&) = delete;
  OffscreenRenderer& operator=(OffscreenRenderer&&) = delete;

  // Renders `data` (of the constructor's model, with kinematics computed by mj_forward or
  // mj_step; non-const because mjv_updateScene uses its scratch stack, the simulation state is
  // not changed) from the model camera `camera`, at width x height pixels.
  // Throws UnknownCameraError, RenderSizeError, std::logic_error (wrong thread).
  Frame Render(mjData* data, std::string_view camera, int width, int height,
               bool with_depth = false);
  // Same from a free camera.
  Frame Render(mjData* data, const FreeCamera& camera, int width, int height,
               bool with_depth = false);
  // Same from a camera id (0 <= id < model.ncam), for loops that resolved the name once.
  Frame RenderCameraId(mjData* data, int camera_id, int width, int height, bool with_depth = false);

  // Renders model camera `camera_id` at bgr->cols x bgr->rows straight into `*bgr` (CV_8UC3,
  // allocated by the caller; it may be a region of a larger image), upright and BGR: the pixels
  // RenderCameraId returns, without allocating. For loops that render every frame (video).
  // Throws as RenderCameraId, std::invalid_argument when `bgr` is not CV_8UC3.
  void RenderInto(mjData* data, int camera_id, cv::Mat* bgr);
  // Same from a free camera; with `depth` (CV_32F of the same size, or empty: allocated) the
  // depth as in Frame.
  void RenderInto(mjData* data, const FreeCamera& camera, cv::Mat* bgr, cv::Mat* depth = nullptr);

  // The id of the model camera `name`; throws UnknownCameraError listing the model's cameras.
  int CameraId(std::string_view name) const;

  // Throws RenderSizeError unless 0 < width <= max_width() and 0 < height <= max_height().
  void CheckSize(int width, int height) const;

  // The largest image this renderer can produce: its offscreen buffer (the model's
  // <visual><global offwidth offheight/>, default 640 x 480, unless the constructor was given a
  // smaller one).
  int max_width() const;
  int max_height() const;

  // What is drawn (geom groups, frames, contact points...). Defaults: mjv_defaultOption.
  mjvOption& option() { return option_; }

  // Which full texture images the context holds; null for a model drawn with its own images.
  const TextureResidency* textures() const { return textures_.get(); }
  TextureResidency* textures() { return textures_.get(); }

 private:
  Frame RenderCurrentCamera(mjData* data, int width, int height, bool with_depth);
  // Draws the current camera into the offscreen buffer (read back by readback_).
  void Draw(mjData* data, int width, int height);
  // From depth_buffer_ (window depth, rows bottom-up) to upright metric depth.
  void ConvertDepth(cv::Mat* depth) const;
  void SetFreeCamera(const FreeCamera& camera);

  const EglContext& context_;
  const mjModel& model_;
  mjvScene scene_;
  mjvOption option_;
  mjvCamera camera_;
  mjrContext gpu_;
  std::unique_ptr<PixelReadback> readback_;  // colour and depth out of the offscreen buffer
  std::unique_ptr<float[]> depth_buffer_;
  std::unique_ptr<TextureResidency> textures_;
};

}  // namespace conchrc::twin

#endif  // CONCHRC_TWIN_OFFSCREEN_RENDERER_H_
