#include "twin/egl_context.h"

#include <EGL/egl.h>
#include <EGL/eglext.h>

#include <cstdio>
#include <cstdlib>
#include <map>
#include <mutex>
#include <optional>
#include <set>
#include <sstream>
#include <vector>

namespace conchrc::twin {

namespace {

// What a successful route produces.
struct Handles {
  EGLDisplay display = EGL_NO_DISPLAY;
  EGLContext context = EGL_NO_CONTEXT;
  EGLSurface surface = EGL_NO_SURFACE;  // stays EGL_NO_SURFACE with EGL_KHR_surfaceless_context
  std::string description;
  std::string gl_renderer;
  std::string gl_version;
};

// GL constants and the one GL entry point needed here; MuJoCo loads its own GL functions, so the
// library needs no link-time dependency on libOpenGL.
constexpr unsigned kGlVendor = 0x1F00;
constexpr unsigned kGlRenderer = 0x1F01;
constexpr unsigned kGlVersion = 0x1F02;
using GlGetStringFn = const unsigned char* (*)(unsigned name);

std::string EglErrorName(EGLint code) {
  switch (code) {
    case EGL_SUCCESS:
      return "EGL_SUCCESS";
    case EGL_NOT_INITIALIZED:
      return "EGL_NOT_INITIALIZED";
    case EGL_BAD_ACCESS:
      return "EGL_BAD_ACCESS";
    case EGL_BAD_ALLOC:
      return "EGL_BAD_ALLOC";
    case EGL_BAD_ATTRIBUTE:
      return "EGL_BAD_ATTRIBUTE";
    case EGL_BAD_CONFIG:
      return "EGL_BAD_CONFIG";
    case EGL_BAD_CONTEXT:
      return "EGL_BAD_CONTEXT";
    case EGL_BAD_CURRENT_SURFACE:
      return "EGL_BAD_CURRENT_SURFACE";
    case EGL_BAD_DISPLAY:
      return "EGL_BAD_DISPLAY";
    case EGL_BAD_MATCH:
      return "EGL_BAD_MATCH";
    case EGL_BAD_NATIVE_PIXMAP:
      return "EGL_BAD_NATIVE_PIXMAP";
    case EGL_BAD_NATIVE_WINDOW:
      return "EGL_BAD_NATIVE_WINDOW";
    case EGL_BAD_PARAMETER:
      return "EGL_BAD_PARAMETER";
    case EGL_BAD_SURFACE:
      return "EGL_BAD_SURFACE";
    case EGL_CONTEXT_LOST:
      return "EGL_CONTEXT_LOST";
    case EGL_BAD_DEVICE_EXT:
      return "EGL_BAD_DEVICE_EXT";
    default: {
      char buffer[32];
      std::snprintf(buffer, sizeof buffer, "EGL error 0x%x", static_cast<unsigned>(code));
      return buffer;
    }
  }
}

// "<what> failed (<EGL error name>)", reading and clearing the thread's EGL error.
std::string Failed(std::string_view what) {
  return std::string(what) + " failed (" + EglErrorName(eglGetError()) + ")";
}

bool HasExtension(const char* extensions, std::string_view name) {
  if (extensions == nullptr) return false;
  std::istringstream words{std::string(extensions)};
  std::string word;
  while (words >> word) {
    if (word == name) return true;
  }
  return false;
}

// eglInitialize is idempotent but eglTerminate is not reference counted (EGL 1.5 without
// EGL_KHR_display_reference), and the same native display yields the same EGLDisplay handle: two
// EglContexts on one display must not terminate it under each other. Count users per display.
std::mutex& DisplayMutex() {
  static std::mutex mutex;
  return mutex;
}
std::map<EGLDisplay, int>& DisplayUsers() {
  static std::map<EGLDisplay, int> users;
  return users;
}

std::optional<std::string> AcquireDisplay(EGLDisplay display) {
  std::lock_guard lock(DisplayMutex());
  int& users = DisplayUsers()[display];
  if (users == 0) {
    EGLint major = 0;
    EGLint minor = 0;
    if (eglInitialize(display, &major, &minor) != EGL_TRUE) {
      DisplayUsers().erase(display);
      return Failed("eglInitialize");
    }
  }
  ++users;
  return std::nullopt;
}

void ReleaseDisplay(EGLDisplay display) {
  std::lock_guard lock(DisplayMutex());
  auto found = DisplayUsers().find(display);
  if (found == DisplayUsers().end()) return;
  if (--found->second == 0) {
    eglTerminate(display);
    DisplayUsers().erase(found);
  }
}

std::string GlString(GlGetStringFn get_string, unsigned name) {
  const unsigned char* text = get_string(name);
  return text == nullptr ? std::string("(unknown)")
                         : std::string(reinterpret_cast<const char*>(text));
}

// Creates a desktop-OpenGL compatibility context on `display` (initialized here) and makes it
// current. On failure releases everything it made and returns the reason.
std::optional<std::string> CreateOnDisplay(EGLDisplay display, Handles* out) {
  if (auto failure = AcquireDisplay(display)) return failure;
  auto fail = [&](std::string reason) -> std::optional<std::string> {
    ReleaseDisplay(display);
    return reason;
  };

  if (eglBindAPI(EGL_OPENGL_API) != EGL_TRUE) {
    return fail(Failed("eglBindAPI(EGL_OPENGL_API), desktop OpenGL") + " on this display");
  }
  const char* extensions = eglQueryString(display, EGL_EXTENSIONS);
  const bool surfaceless = HasExtension(extensions, "EGL_KHR_surfaceless_context");

  // MuJoCo renders into its own framebuffer object (mjFB_OFFSCREEN), so the config only needs
  // desktop OpenGL; a pbuffer bit keeps a 1x1 pbuffer possible where surfaceless contexts are not.
  // clang-format off
  const EGLint config_attributes[] = {
      EGL_SURFACE_TYPE, EGL_PBUFFER_BIT,
      EGL_RENDERABLE_TYPE, EGL_OPENGL_BIT,
      EGL_RED_SIZE, 8, EGL_GREEN_SIZE, 8, EGL_BLUE_SIZE, 8, EGL_ALPHA_SIZE, 8,
      EGL_DEPTH_SIZE, 24, EGL_STENCIL_SIZE, 8,
      EGL_NONE};
  // clang-format on
  EGLConfig config = nullptr;
  EGLint config_count = 0;
  if (eglChooseConfig(display, config_attributes, &config, 1, &config_count) != EGL_TRUE) {
    return fail(Failed("eglChooseConfig"));
  }
  if (config_count < 1) {
    return fail("no EGL config with desktop OpenGL, RGBA8, depth 24, stencil 8 and pbuffers");
  }

  // The compatibility profile: MuJoCo 2.2.2 draws with fixed-function OpenGL. Without a version
  // request Mesa returns its highest compatibility version.
  std::vector<EGLint> context_attributes;
  if (HasExtension(extensions, "EGL_KHR_create_context")) {
    context_attributes = {EGL_CONTEXT_OPENGL_PROFILE_MASK_KHR,
                          EGL_CONTEXT_OPENGL_COMPATIBILITY_PROFILE_BIT_KHR};
  }
  context_attributes.push_back(EGL_NONE);
  EGLContext context = eglCreateContext(display, config, EGL_NO_CONTEXT, context_attributes.data());
  if (context == EGL_NO_CONTEXT) return fail(Failed("eglCreateContext (desktop OpenGL)"));

  EGLSurface surface = EGL_NO_SURFACE;
  if (!surfaceless) {
    const EGLint pbuffer_attributes[] = {EGL_WIDTH, 1, EGL_HEIGHT, 1, EGL_NONE};
    surface = eglCreatePbufferSurface(display, config, pbuffer_attributes);
    if (surface == EGL_NO_SURFACE) {
      std::string reason = Failed("eglCreatePbufferSurface (no EGL_KHR_surfaceless_context)");
      eglDestroyContext(display, context);
      return fail(reason);
    }
  }
  if (eglMakeCurrent(display, surface, surface, context) != EGL_TRUE) {
    std::string reason = Failed("eglMakeCurrent");
    eglDestroyContext(display, context);
    if (surface != EGL_NO_SURFACE) eglDestroySurface(display, surface);
    return fail(reason);
  }

  // The strings also prove the context answers GL calls (llvmpipe is expected without a GPU).
  auto get_string = reinterpret_cast<GlGetStringFn>(eglGetProcAddress("glGetString"));
  if (get_string == nullptr) {
    eglMakeCurrent(display, EGL_NO_SURFACE, EGL_NO_SURFACE, EGL_NO_CONTEXT);
    eglDestroyContext(display, context);
    if (surface != EGL_NO_SURFACE) eglDestroySurface(display, surface);
    return fail("eglGetProcAddress(\"glGetString\") returned null");
  }
  out->display = display;
  out->context = context;
  out->surface = surface;
  out->gl_renderer = GlString(get_string, kGlRenderer);
  out->gl_version = GlString(get_string, kGlVersion);
  out->description = (surfaceless ? "surfaceless context" : "1x1 pbuffer") +
                     std::string("; GL_VENDOR ") + GlString(get_string, kGlVendor) +
                     "; GL_RENDERER " + out->gl_renderer + "; GL_VERSION " + out->gl_version;
  return std::nullopt;
}

using QueryDevicesFn = PFNEGLQUERYDEVICESEXTPROC;
using QueryDeviceStringFn = PFNEGLQUERYDEVICESTRINGEXTPROC;
using GetPlatformDisplayFn = PFNEGLGETPLATFORMDISPLAYEXTPROC;

const char* ClientExtensions() {
  // Null (with EGL_BAD_DISPLAY) when EGL_EXT_client_extensions is missing.
  const char* extensions = eglQueryString(EGL_NO_DISPLAY, EGL_EXTENSIONS);
  if (extensions == nullptr) eglGetError();
  return extensions;
}

std::optional<std::string> TryDevice(Handles* out) {
  const char* client = ClientExtensions();
  if (!HasExtension(client, "EGL_EXT_platform_device")) {
    return "client extension EGL_EXT_platform_device is not offered";
  }
  if (!HasExtension(client, "EGL_EXT_device_enumeration") &&
      !HasExtension(client, "EGL_EXT_device_base")) {
    return "client extension EGL_EXT_device_enumeration is not offered";
  }
  auto query_devices = reinterpret_cast<QueryDevicesFn>(eglGetProcAddress("eglQueryDevicesEXT"));
  auto get_platform_display =
      reinterpret_cast<GetPlatformDisplayFn>(eglGetProcAddress("eglGetPlatformDisplayEXT"));
  auto query_device_string =
      reinterpret_cast<QueryDeviceStringFn>(eglGetProcAddress("eglQueryDeviceStringEXT"));
  if (query_devices == nullptr || get_platform_display == nullptr) {
    return "eglQueryDevicesEXT or eglGetPlatformDisplayEXT is missing";
  }
  EGLint count = 0;
  if (query_devices(0, nullptr, &count) != EGL_TRUE) return Failed("eglQueryDevicesEXT");
  if (count <= 0) return "eglQueryDevicesEXT found no device";
  std::vector<EGLDeviceEXT> devices(static_cast<size_t>(count));
  if (query_devices(count, devices.data(), &count) != EGL_TRUE) {
    return Failed("eglQueryDevicesEXT");
  }

  // Every device is tried; the first that gives a context wins.
  std::string reasons;
  for (EGLint i = 0; i < count; ++i) {
    std::string name = "device " + std::to_string(i) + " of " + std::to_string(count);
    if (query_device_string != nullptr) {
      if (const char* device_extensions = query_device_string(devices[i], EGL_EXTENSIONS)) {
        name += " [" + std::string(device_extensions) + "]";
      } else {
        eglGetError();
      }
    }
    EGLDisplay display = get_platform_display(EGL_PLATFORM_DEVICE_EXT, devices[i], nullptr);
    std::optional<std::string> failure;
    if (display == EGL_NO_DISPLAY) {
      failure = Failed("eglGetPlatformDisplayEXT(EGL_PLATFORM_DEVICE_EXT)");
    } else {
      failure = CreateOnDisplay(display, out);
    }
    if (!failure) {
      out->description = name + "; " + out->description;
      return std::nullopt;
    }
    reasons += (reasons.empty() ? "" : "; ") + name + ": " + *failure;
  }
  return reasons;
}

std::optional<std::string> TrySurfaceless(Handles* out) {
  const char* client = ClientExtensions();
  if (!HasExtension(client, "EGL_MESA_platform_surfaceless")) {
    return "client extension EGL_MESA_platform_surfaceless is not offered";
  }
  auto get_platform_display =
      reinterpret_cast<GetPlatformDisplayFn>(eglGetProcAddress("eglGetPlatformDisplayEXT"));
  if (get_platform_display == nullptr) return "eglGetPlatformDisplayEXT is missing";
  EGLDisplay display =
      get_platform_display(EGL_PLATFORM_SURFACELESS_MESA, EGL_DEFAULT_DISPLAY, nullptr);
  if (display == EGL_NO_DISPLAY) {
    return Failed("eglGetPlatformDisplayEXT(EGL_PLATFORM_SURFACELESS_MESA)");
  }
  return CreateOnDisplay(display, out);
}

std::optional<std::string> TryDefaultDisplay(Handles* out) {
  EGLDisplay display = eglGetDisplay(EGL_DEFAULT_DISPLAY);
  std::optional<std::string> failure;
  if (display == EGL_NO_DISPLAY) {
    failure = Failed("eglGetDisplay(EGL_DEFAULT_DISPLAY)");
  } else {
    failure = CreateOnDisplay(display, out);
  }
  if (failure && std::getenv("DISPLAY") == nullptr && std::getenv("WAYLAND_DISPLAY") == nullptr) {
    *failure += " (neither DISPLAY nor WAYLAND_DISPLAY is set: no display server to reach)";
  }
  return failure;
}

}  // namespace

struct EglContext::Impl : Handles {
  EglRoute route = EglRoute::kDevice;
};

std::string_view ToString(EglRoute route) {
  switch (route) {
    case EglRoute::kDevice:
      return "EGL device platform (EGL_EXT_platform_device)";
    case EglRoute::kSurfaceless:
      return "Mesa surfaceless platform (EGL_MESA_platform_surfaceless)";
    case EglRoute::kDefaultDisplay:
      return "default display (eglGetDisplay(EGL_DEFAULT_DISPLAY))";
  }
  return "unknown EGL route";
}

EglContext::EglContext(std::span<const EglRoute> routes) : impl_(std::make_unique<Impl>()) {
  if (routes.empty()) throw std::invalid_argument("EglContext: no EGL route to try");
  std::string report;
  std::set<EglRoute> tried;
  for (EglRoute route : routes) {
    if (!tried.insert(route).second) continue;
    std::optional<std::string> failure;
    switch (route) {
      case EglRoute::kDevice:
        failure = TryDevice(impl_.get());
        break;
      case EglRoute::kSurfaceless:
        failure = TrySurfaceless(impl_.get());
        break;
      case EglRoute::kDefaultDisplay:
        failure = TryDefaultDisplay(impl_.get());
        break;
    }
    if (!failure) {
      impl_->route = route;
      impl_->description = std::string(ToString(route)) + ": " + impl_->description;
      return;
    }
    report += "\n  " + std::string(ToString(route)) + ": " + *failure;
  }
  throw EglError("no headless OpenGL context could be created through EGL; routes tried:" + report);
}

EglContext::~EglContext() {
  if (IsCurrent()) ReleaseCurrent();
  eglDestroyContext(impl_->display, impl_->context);
  if (impl_->surface != EGL_NO_SURFACE) eglDestroySurface(impl_->display, impl_->surface);
  ReleaseDisplay(impl_->display);
}

EglRoute EglContext::route() const { return impl_->route; }
const std::string& EglContext::description() const { return impl_->description; }
const std::string& EglContext::gl_renderer() const { return impl_->gl_renderer; }
const std::string& EglContext::gl_version() const { return impl_->gl_version; }

// The current context is tracked per client API: bind desktop OpenGL on the calling thread first.
void EglContext::MakeCurrent() const {
  eglBindAPI(EGL_OPENGL_API);
  if (eglMakeCurrent(impl_->display, impl_->surface, impl_->surface, impl_->context) != EGL_TRUE) {
    throw EglError(Failed("eglMakeCurrent") +
                   ": is the context still current on another thread? (release it there first)");
  }
}

void EglContext::ReleaseCurrent() const {
  if (!IsCurrent()) return;
  eglMakeCurrent(impl_->display, EGL_NO_SURFACE, EGL_NO_SURFACE, EGL_NO_CONTEXT);
}

bool EglContext::IsCurrent() const {
  eglBindAPI(EGL_OPENGL_API);
  return eglGetCurrentContext() == impl_->context;
}

}  // namespace conchrc::twin
