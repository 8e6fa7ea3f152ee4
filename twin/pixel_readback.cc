#include "twin/pixel_readback.h"

#include <EGL/egl.h>

#include <cstdio>
#include <cstdlib>
#include <opencv2/imgproc.hpp>

namespace conchrc::twin {
namespace {

// The OpenGL constants used here (values from the OpenGL 4.5 core specification's tables).
constexpr unsigned kGlFramebuffer = 0x8D40;
constexpr unsigned kGlReadFramebuffer = 0x8CA8;
constexpr unsigned kGlDrawFramebuffer = 0x8CA9;
constexpr unsigned kGlColorAttachment0 = 0x8CE0;
constexpr unsigned kGlColorBufferBit = 0x4000;
constexpr unsigned kGlDepthBufferBit = 0x0100;
constexpr int kGlNearest = 0x2600;
constexpr unsigned kGlBgra = 0x80E1;
constexpr unsigned kGlUnsignedByte = 0x1401;
constexpr unsigned kGlDepthComponent = 0x1902;
constexpr unsigned kGlFloat = 0x1406;

template <typename Fn>
Fn Load(const char* name) {
  auto fn = reinterpret_cast<Fn>(eglGetProcAddress(name));
  if (fn == nullptr) {
    std::fprintf(stderr, "PixelReadback: the OpenGL context has no %s\n", name);
    std::abort();
  }
  return fn;
}

}  // namespace

struct PixelReadback::Gl {
  void (*bind_framebuffer)(unsigned target, unsigned framebuffer);
  void (*blit_framebuffer)(int, int, int, int, int, int, int, int, unsigned mask, int filter);
  void (*read_buffer)(unsigned mode);
  void (*read_pixels)(int x, int y, int width, int height, unsigned format, unsigned type,
                      void* pixels);
};

PixelReadback::PixelReadback() : gl_(std::make_unique<Gl>()) {
  using BindFn = void (*)(unsigned, unsigned);
  using BlitFn = void (*)(int, int, int, int, int, int, int, int, unsigned, int);
  using ReadBufferFn = void (*)(unsigned);
  using ReadPixelsFn = void (*)(int, int, int, int, unsigned, unsigned, void*);
  gl_->bind_framebuffer = Load<BindFn>("glBindFramebuffer");
  gl_->blit_framebuffer = Load<BlitFn>("glBlitFramebuffer");
  gl_->read_buffer = Load<ReadBufferFn>("glReadBuffer");
  gl_->read_pixels = Load<ReadPixelsFn>("glReadPixels");
}

PixelReadback::~PixelReadback() = default;

void PixelReadback::Read(const mjrContext& gpu, cv::Mat* bgr, float* depth) {
  const int width = bgr->cols, height = bgr->rows;
  if (gpu.offSamples > 0) {
    // resolve the multisampled buffer into the single-sampled one, only what is read
    gl_->bind_framebuffer(kGlReadFramebuffer, gpu.offFBO);
    gl_->bind_framebuffer(kGlDrawFramebuffer, gpu.offFBO_r);
    const unsigned mask = kGlColorBufferBit | (depth != nullptr ? kGlDepthBufferBit : 0u);
    gl_->blit_framebuffer(0, 0, width, height, 0, 0, width, height, mask, kGlNearest);
    gl_->bind_framebuffer(kGlReadFramebuffer, gpu.offFBO_r);
  } else {
    gl_->bind_framebuffer(kGlReadFramebuffer, gpu.offFBO);
  }
  gl_->read_buffer(kGlColorAttachment0);
  bgra_.create(height, width, CV_8UC4);
  gl_->read_pixels(0, 0, width, height, kGlBgra, kGlUnsignedByte, bgra_.data);
  if (depth != nullptr) {
    gl_->read_pixels(0, 0, width, height, kGlDepthComponent, kGlFloat, depth);
  }
  gl_->bind_framebuffer(kGlFramebuffer, gpu.offFBO);
  // upright and without alpha: row y of the image is row height-1-y as read
  for (int y = 0; y < height; ++y) {
    cv::Mat to = bgr->row(y);
    cv::cvtColor(bgra_.row(height - 1 - y), to, cv::COLOR_BGRA2BGR);
  }
}

}  // namespace conchrc::twin
