#include "twin/offscreen_renderer.h"

#include <algorithm>
#include <optional>
#include <string>
#include <vector>

#include "twin/mujoco_hooks.h"

namespace conchrc::twin {
namespace {

void RequireCurrent(const EglContext& context, std::string_view what) {
  if (!context.IsCurrent()) {
    throw std::logic_error(std::string(what) +
                           ": the EGL context is not current on this thread; the renderer must "
                           "be used on the thread that owns its OpenGL context");
  }
}

std::string CameraNames(const mjModel& model) {
  if (model.ncam == 0) return "the model has no cameras";
  std::string names = "the model's cameras are:";
  for (int i = 0; i < model.ncam; ++i) {
    const char* name = mj_id2name(&model, mjOBJ_CAMERA, i);
    names += (i == 0 ? " " : ", ");
    names += (name != nullptr && name[0] != '\0') ? "'" + std::string(name) + "'"
                                                  : "#" + std::to_string(i) + " (unnamed)";
  }
  return names;
}

}  // namespace

FreeCamera DefaultFreeCamera(const mjModel& model) {
  mjvCamera defaults;
  mjv_defaultFreeCamera(&model, &defaults);
  FreeCamera camera;
  for (int i = 0; i < 3; ++i) camera.lookat[i] = defaults.lookat[i];
  camera.distance = defaults.distance;
  camera.azimuth_deg = defaults.azimuth;
  camera.elevation_deg = defaults.elevation;
  return camera;
}

OffscreenRenderer::OffscreenRenderer(const EglContext& context, const RenderModel& model,
                                     int max_geoms)
    : OffscreenRenderer(context, model, model.model->vis.global.offwidth,
                        model.model->vis.global.offheight, max_geoms) {}

OffscreenRenderer::OffscreenRenderer(const EglContext& context, const RenderModel& model,
                                     int buffer_width, int buffer_height, int max_geoms)
    : OffscreenRenderer(context, model, buffer_width, buffer_height, RenderQuality{}, max_geoms) {}

OffscreenRenderer::OffscreenRenderer(const EglContext& context, const RenderModel& render,
                                     int buffer_width, int buffer_height,
                                     const RenderQuality& quality, int max_geoms)
    : context_(context), model_(*render.model) {
  const mjModel& model = model_;
  RequireCurrent(context_, "OffscreenRenderer");
  if (quality.samples > 16 ||
      (quality.shadow_size >= 0 && (quality.shadow_size < 16 || quality.shadow_size > 8192))) {
    throw std::invalid_argument("render quality: samples " + std::to_string(quality.samples) +
                                ", shadow size " + std::to_string(quality.shadow_size) +
                                "; expected samples 0..16 and a shadow size 16..8192 (or -1)");
  }
  if (buffer_width <= 0 || buffer_height <= 0 || buffer_width > model.vis.global.offwidth ||
      buffer_height > model.vis.global.offheight) {
    throw RenderSizeError("offscreen buffer of " + std::to_string(buffer_width) + "x" +
                          std::to_string(buffer_height) +
                          " pixels requested; expected a positive size within the model's " +
                          std::to_string(model.vis.global.offwidth) + "x" +
                          std::to_string(model.vis.global.offheight) +
                          " (<visual><global offwidth offheight/>)");
  }
  // mjr_makeContext sizes the buffer from the model's visual options and keeps no pointer to
  // the model: a copy of the struct with the smaller size (its arrays still the model's) asks
  // for the smaller buffer without touching the model.
  mjModel sized = model;
  sized.vis.global.offwidth = buffer_width;
  sized.vis.global.offheight = buffer_height;
  if (quality.samples >= 0) sized.vis.quality.offsamples = quality.samples;
  if (quality.shadow_size >= 0) {
    sized.vis.quality.shadowsize = quality.shadow_size;
  } else if (std::none_of(model.light_castshadow, model.light_castshadow + model.nlight,
                          [](mjtByte casts) { return casts != 0; })) {
    // mjr_render draws into and reads the shadow map only for lights that cast shadows (the
    // headlight never does): with none, the map (shadowsize^2 depth texels, 16 MB at the cell's
    // 2048) would never be used, so none is made; the pixels are the same (tested).
    sized.vis.quality.shadowsize = 0;
  }
  InstallMujocoHooks();  // mjr_makeContext reports unusable OpenGL through mju_error
  mjv_defaultScene(&scene_);
  mjv_defaultOption(&option_);
  mjv_defaultCamera(&camera_);
  mjr_defaultContext(&gpu_);
  mjv_makeScene(&model_, &scene_, max_geoms);
  try {
    // The font is only used for overlays, which are not drawn here: the smallest scale is fastest.
    mjr_makeContext(&sized, &gpu_, mjFONTSCALE_100);
  } catch (...) {
    mjr_freeContext(&gpu_);
    mjv_freeScene(&scene_);
    throw;
  }
  mjr_setBuffer(mjFB_OFFSCREEN, &gpu_);
  if (gpu_.currentBuffer != mjFB_OFFSCREEN) {
    mjr_freeContext(&gpu_);
    mjv_freeScene(&scene_);
    throw MujocoError("MuJoCo could not bind its offscreen framebuffer (mjFB_OFFSCREEN)");
  }
  const size_t pixels = static_cast<size_t>(gpu_.offWidth) * static_cast<size_t>(gpu_.offHeight);
  readback_ = std::make_unique<PixelReadback>();
  depth_buffer_ = std::make_unique<float[]>(pixels);
  if (render.textures != nullptr) {
    textures_ = std::make_unique<TextureResidency>(model_, *render.textures);
  }
}

OffscreenRenderer::~OffscreenRenderer() {
  mjv_freeScene(&scene_);
  // mjr_freeContext issues GL calls: it needs the context current here. If it is current on
  // another thread, leave the GL objects to be freed with the context rather than crash.
  if (!context_.IsCurrent()) {
    try {
      context_.MakeCurrent();
    } catch (const EglError&) {
      return;
    }
  }
  mjr_freeContext(&gpu_);
}

int OffscreenRenderer::max_width() const { return gpu_.offWidth; }
int OffscreenRenderer::max_height() const { return gpu_.offHeight; }

int OffscreenRenderer::CameraId(std::string_view name) const {
  const int id = mj_name2id(&model_, mjOBJ_CAMERA, std::string(name).c_str());
  if (id < 0) {
    throw UnknownCameraError("unknown camera '" + std::string(name) + "': " + CameraNames(model_));
  }
  return id;
}

void OffscreenRenderer::CheckSize(int width, int height) const {
  const std::string requested = std::to_string(width) + "x" + std::to_string(height);
  if (width <= 0 || height <= 0) {
    throw RenderSizeError("image size " + requested +
                          " is invalid: width and height must be "
                          "positive");
  }
  if (width > gpu_.offWidth || height > gpu_.offHeight) {
    throw RenderSizeError("image size " + requested + " exceeds the model's offscreen buffer of " +
                          std::to_string(gpu_.offWidth) + "x" + std::to_string(gpu_.offHeight) +
                          " pixels; raise it in the model with <visual><global offwidth=\"" +
                          std::to_string(std::max(width, gpu_.offWidth)) + "\" offheight=\"" +
                          std::to_string(std::max(height, gpu_.offHeight)) + "\"/></visual>");
  }
}

Frame OffscreenRenderer::Render(mjData* data, std::string_view camera, int width, int height,
                                bool with_depth) {
  return RenderCameraId(data, CameraId(camera), width, height, with_depth);
}

Frame OffscreenRenderer::RenderCameraId(mjData* data, int camera_id, int width, int height,
                                        bool with_depth) {
  if (camera_id < 0 || camera_id >= model_.ncam) {
    throw UnknownCameraError("camera id " + std::to_string(camera_id) +
                             " is out of range: " + CameraNames(model_));
  }
  camera_.type = mjCAMERA_FIXED;
  camera_.fixedcamid = camera_id;
  return RenderCurrentCamera(data, width, height, with_depth);
}

void OffscreenRenderer::SetFreeCamera(const FreeCamera& camera) {
  camera_.type = mjCAMERA_FREE;
  camera_.fixedcamid = -1;
  camera_.trackbodyid = -1;
  for (int i = 0; i < 3; ++i) camera_.lookat[i] = camera.lookat[i];
  camera_.distance = camera.distance;
  camera_.azimuth = camera.azimuth_deg;
  camera_.elevation = camera.elevation_deg;
}

Frame OffscreenRenderer::Render(mjData* data, const FreeCamera& camera, int width, int height,
                                bool with_depth) {
  SetFreeCamera(camera);
  return RenderCurrentCamera(data, width, height, with_depth);
}

void OffscreenRenderer::RenderInto(mjData* data, int camera_id, cv::Mat* bgr) {
  if (camera_id < 0 || camera_id >= model_.ncam) {
    throw UnknownCameraError("camera id " + std::to_string(camera_id) +
                             " is out of range: " + CameraNames(model_));
  }
  if (bgr == nullptr || bgr->type() != CV_8UC3) {
    throw std::invalid_argument("OffscreenRenderer::RenderInto: expected a CV_8UC3 image");
  }
  camera_.type = mjCAMERA_FIXED;
  camera_.fixedcamid = camera_id;
  Draw(data, bgr->cols, bgr->rows);
  readback_->Read(gpu_, bgr, nullptr);
}

void OffscreenRenderer::RenderInto(mjData* data, const FreeCamera& camera, cv::Mat* bgr,
                                   cv::Mat* depth) {
  if (bgr == nullptr || bgr->type() != CV_8UC3) {
    throw std::invalid_argument("OffscreenRenderer::RenderInto: expected a CV_8UC3 image");
  }
  SetFreeCamera(camera);
  Draw(data, bgr->cols, bgr->rows);
  readback_->Read(gpu_, bgr, depth != nullptr ? depth_buffer_.get() : nullptr);
  if (depth != nullptr) {
    depth->create(bgr->rows, bgr->cols, CV_32F);
    ConvertDepth(depth);
  }
}

void OffscreenRenderer::Draw(mjData* data, int width, int height) {
  RequireCurrent(context_, "OffscreenRenderer::Render");
  CheckSize(width, height);
  // build the abstract scene, draw it into the offscreen buffer
  mjv_updateScene(&model_, data, &option_, nullptr, &camera_, mjCAT_ALL, &scene_);
  const mjrRect viewport = {0, 0, width, height};
  if (textures_ != nullptr) textures_->Prepare(scene_, viewport, gpu_);
  mjr_setBuffer(mjFB_OFFSCREEN, &gpu_);
  mjr_render(viewport, &scene_, &gpu_);
}

void OffscreenRenderer::ConvertDepth(cv::Mat* depth) const {
  // MuJoCo 2.2.2 uses the standard OpenGL depth range: a window depth d in [0, 1] of a
  // perspective frustum [near, far] is d = (1 - near / z) * far / (far - near), hence
  // z = near / (1 - d * (1 - near / far)). near and far are those mjr_render used.
  const float near = scene_.camera[0].frustum_near;
  const float far = scene_.camera[0].frustum_far;
  const float k = 1.0f - near / far;
  const int width = depth->cols, height = depth->rows;
  for (int y = 0; y < height; ++y) {
    const float* from = depth_buffer_.get() + static_cast<size_t>(height - 1 - y) * width;
    float* to = depth->ptr<float>(y);
    for (int x = 0; x < width; ++x) to[x] = near / (1.0f - from[x] * k);
  }
}

Frame OffscreenRenderer::RenderCurrentCamera(mjData* data, int width, int height, bool with_depth) {
  Draw(data, width, height);
  // fresh images: callers may keep them
  Frame frame;
  frame.bgr.create(height, width, CV_8UC3);
  readback_->Read(gpu_, &frame.bgr, with_depth ? depth_buffer_.get() : nullptr);
  if (with_depth) {
    frame.depth.create(height, width, CV_32F);
    ConvertDepth(&frame.depth);
  }
  return frame;
}

}  // namespace conchrc::twin
