// An owning, headless EGL context with desktop OpenGL, for MuJoCo's off-screen renderer.
//
// Works with no display server and no environment variable: it tries, in order, the EGL device
// platform (EGL_EXT_platform_device; on a machine without a GPU Mesa offers a software device
// served by llvmpipe), Mesa's surfaceless platform (EGL_MESA_platform_surfaceless), and
// eglGetDisplay(EGL_DEFAULT_DISPLAY) (which needs a display server). The first route that yields
// a desktop-OpenGL context wins; if none does, EglError names every route tried and why it
// failed.
//
// MuJoCo 2.2.2's mjr_makeContext needs OpenGL 1.5 with ARB_framebuffer_object and
// ARB_vertex_buffer_object and uses fixed-function calls (glBegin, display lists), so the
// context is desktop OpenGL (eglBindAPI(EGL_OPENGL_API)) with the compatibility profile, never
// OpenGL ES or a core profile. MuJoCo finds the GL entry points itself: it looks for a loaded
// libEGL in the process and asks eglGetProcAddress.
//
// Threads: an OpenGL context is current on at most one thread at a time. The constructor makes
// the context current on the creating thread; everything that renders with it (MuJoCo's
// mjrContext, OffscreenRenderer) must run on that thread, or call ReleaseCurrent() there and
// MakeCurrent() on the new owner first.
#ifndef CONCHRC_TWIN_EGL_CONTEXT_H_
#define CONCHRC_TWIN_EGL_CONTEXT_H_

#include <array>
#include <memory>
#include <span>
#include <stdexcept>
#include <string>
#include <string_view>

namespace conchrc::twin {

// The ways to reach an EGL display, in the order the default constructor tries them.
enum class EglRoute {
  kDevice,          // EGL_EXT_platform_device: eglQueryDevicesEXT + EGL_PLATFORM_DEVICE_EXT
  kSurfaceless,     // EGL_MESA_platform_surfaceless: EGL_PLATFORM_SURFACELESS_MESA
  kDefaultDisplay,  // eglGetDisplay(EGL_DEFAULT_DISPLAY): X11 or Wayland, needs a display
};
inline constexpr std::array<EglRoute, 3> kAllEglRoutes = {EglRoute::kDevice, EglRoute::kSurfaceless,
                                                          EglRoute::kDefaultDisplay};

// Human-readable route name, as used in EglError messages ("EGL device platform", ...).
std::string_view ToString(EglRoute route);

// No route gave a usable context (a property of the machine, not of user input). The message
// names every route tried and the reason each failed.
class EglError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

class EglContext {
 public:
  // Tries `routes` in order (each at most once) and makes the first working context current on
  // the calling thread. Throws EglError if none works, std::invalid_argument if `routes` is empty.
  explicit EglContext(std::span<const EglRoute> routes = kAllEglRoutes);
  ~EglContext();
  EglContext(const EglContext&) = delete;
  EglContext& operator=(const EglContext&) = delete;
  EglContext(EglContext&&) = delete;
  EglContext& operator=(EglContext&&) = delete;

  // The route that produced this context.
  EglRoute route() const;
  // For logs and benchmark records, e.g. "EGL device platform (device 0 of 1: EGL_MESA_device_
  // software ...); GL_RENDERER llvmpipe (LLVM 15.0.6, 256 bits); GL_VERSION 4.5 (Compatibility
  // Profile) Mesa 22.3.6".
  const std::string& description() const;
  // GL_RENDERER and GL_VERSION strings of the context.
  const std::string& gl_renderer() const;
  const std::string& gl_version() const;

  // Makes the context current on the calling thread. Throws EglError if EGL refuses (for example
  // because the context is still current on another thread).
  void MakeCurrent() const;
  // Releases the context from the calling thread (no-op if it is not current here).
  void ReleaseCurrent() const;
  // True if this context is the calling thread's current context.
  bool IsCurrent() const;

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

}  // namespace conchrc::twin

#endif  // CONCHRC_TWIN_EGL_CONTEXT_H_
