// Reading a rendered view back from MuJoCo's offscreen framebuffer, faster than mjr_readPixels
// on Mesa's software renderer and giving the same pixels.
//
// Why: mjr_readPixels (MuJoCo 2.2.2) resolves the multisampled buffer with one blit of colour
// AND depth, whether depth is asked for or not, then reads colour as GL_RGB, a format the
// buffer (RGBA8) does not have, which Mesa converts pixel by pixel on the calling thread. Here
// the blit resolves only what is read, colour is read as GL_BGRA (4 bytes a pixel, the layout
// OpenCV's BGR images want but for the alpha byte), and the flip to upright rows and the drop of
// alpha are one vectorised pass (OpenCV's cvtColor per row). Depth, when asked for, is read as
// mjr_readPixels reads it (GL_DEPTH_COMPONENT, GL_FLOAT). The pixels are those of
// mjr_readPixels, byte for byte (tests/twin/pixel_readback_test.cc).
//
// GL entry points come from eglGetProcAddress (the library has no link-time dependency on
// libOpenGL, as in egl_context.cc); they are the ones of the context current on the calling
// thread, which must be the one MuJoCo's mjrContext was made in.
#ifndef CONCHRC_TWIN_PIXEL_READBACK_H_
#define CONCHRC_TWIN_PIXEL_READBACK_H_

#include <mujoco/mujoco.h>

#include <memory>
#include <opencv2/core.hpp>

namespace conchrc::twin {

class PixelReadback {
 public:
  // Precondition: an EGL context is current on this thread. Aborts with a message when the
  // context lacks an entry point (any OpenGL 3.0 context has them).
  PixelReadback();
  ~PixelReadback();
  PixelReadback(const PixelReadback&) = delete;
  PixelReadback& operator=(const PixelReadback&) = delete;

  // Reads the lower-left width x height pixels of `gpu`'s offscreen buffer (mjFB_OFFSCREEN, just
  // drawn by mjr_render): colour into `*bgr` (CV_8UC3, bgr->cols x bgr->rows = width x height,
  // allocated by the caller, possibly a region of a larger image) upright and BGR; depth, when
  // `depth` is not null, into it as OpenGL window depth in [0, 1], rows bottom-up (the layout
  // mjr_readPixels writes; width * height floats). Leaves the offscreen framebuffer bound, as
  // mjr_readPixels does.
  void Read(const mjrContext& gpu, cv::Mat* bgr, float* depth);

 private:
  struct Gl;
  std::unique_ptr<Gl> gl_;
  cv::Mat bgra_;  // the rows as read (bottom-up), reused from frame to frame
};

}  // namespace conchrc::twin

#endif  // CONCHRC_TWIN_PIXEL_READBACK_H_
