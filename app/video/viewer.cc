#include "app/video/viewer.h"

#include <GLFW/glfw3.h>

#include <cstdio>
#include <cstdlib>
#include <opencv2/imgproc.hpp>
#include <thread>

#include "app/video/frame_composer.h"

namespace conchrc::app::video {
namespace {

using Clock = std::chrono::steady_clock;

constexpr double kDrawPeriod = 1.0 / 60.0;   // wall s between redraws while running
constexpr double kPausePeriod = 1.0 / 30.0;  // and while paused
constexpr int kMaxGeoms = 10000;
constexpr int kWindowSamples = 4;  // mjVisual's default offsamples

double Seconds(Clock::duration duration) { return std::chrono::duration<double>(duration).count(); }

// GLFW reports errors through a callback; the last one goes into the NoDisplayError message.
std::string& LastGlfwError() {
  static std::string error;
  return error;
}

void OnGlfwError(int code, const char* description) {
  LastGlfwError() = std::to_string(code) + ": " + (description != nullptr ? description : "");
}

Viewer* Self(GLFWwindow* window) { return static_cast<Viewer*>(glfwGetWindowUserPointer(window)); }

const char* kHeadless =
    "; on a machine without a display record the run instead: conchrc run --video FILE "
    "(same options)";

}  // namespace

struct Viewer::Gl {
  mjvScene scene;
  mjvOption option;
  mjvCamera camera;
  mjrContext context;
  bool made = false;
};

Viewer::Viewer(const ViewerOptions& options, const planning::Model* graphs)
    : options_(options),
      gl_(std::make_unique<Gl>()),
      rtf_(options.real_time_factor),
      paused_(options.paused) {
  const char* display = std::getenv("DISPLAY");
  const char* wayland = std::getenv("WAYLAND_DISPLAY");
  if ((display == nullptr || display[0] == '\0') && (wayland == nullptr || wayland[0] == '\0')) {
    throw NoDisplayError(std::string("conchrc view: no display (DISPLAY is not set)") + kHeadless);
  }
  glfwSetErrorCallback(OnGlfwError);
  if (glfwInit() != GLFW_TRUE) {
    throw NoDisplayError("conchrc view: GLFW cannot use the display (" + LastGlfwError() + ")" +
                         kHeadless);
  }
  // EGL first: MuJoCo 2.2.2 asks the process's libEGL for GL functions (see the header). 4x
  // multisampling as MuJoCo's offscreen buffer has by default (and its `simulate`): the window
  // shows what `conchrc render` and the videos show.
  glfwWindowHint(GLFW_CONTEXT_CREATION_API, GLFW_EGL_CONTEXT_API);
  glfwWindowHint(GLFW_SAMPLES, kWindowSamples);
  window_ = glfwCreateWindow(options_.width, options_.height, "conchrc view", nullptr, nullptr);
  if (window_ == nullptr) {
    glfwDefaultWindowHints();
    glfwWindowHint(GLFW_SAMPLES, kWindowSamples);
    window_ = glfwCreateWindow(options_.width, options_.height, "conchrc view", nullptr, nullptr);
  }
  if (window_ == nullptr) {
    glfwDefaultWindowHints();
    window_ = glfwCreateWindow(options_.width, options_.height, "conchrc view", nullptr, nullptr);
  }
  if (window_ == nullptr) {
    glfwTerminate();
    throw NoDisplayError("conchrc view: GLFW cannot open a window (" + LastGlfwError() + ")" +
                         kHeadless);
  }
  glfwMakeContextCurrent(window_);
  glfwSwapInterval(0);  // the viewer paces itself to the real-time factor
  glfwSetWindowUserPointer(window_, this);
  glfwSetKeyCallback(window_, [](GLFWwindow* w, int key, int, int action, int mods) {
    Self(w)->OnKey(key, action, mods);
  });
  glfwSetCursorPosCallback(window_,
                           [](GLFWwindow* w, double x, double y) { Self(w)->OnCursor(x, y); });
  glfwSetMouseButtonCallback(window_, [](GLFWwindow* w, int, int action, int) {
    Viewer* self = Self(w);
    self->left_ = glfwGetMouseButton(w, GLFW_MOUSE_BUTTON_LEFT) == GLFW_PRESS;
    self->right_ = glfwGetMouseButton(w, GLFW_MOUSE_BUTTON_RIGHT) == GLFW_PRESS;
    self->middle_ = glfwGetMouseButton(w, GLFW_MOUSE_BUTTON_MIDDLE) == GLFW_PRESS;
    // no glfwGetCursorPos here: on X11 it asks the server where the pointer is now, which may
    // already be past the motion events still queued; the drag starts where the last one left
    if (action == GLFW_PRESS) {
      self->dragged_ = false;
    } else if (self->dragged_) {
      self->dragged_ = false;
      self->AnnounceFreeCamera();
    }
  });
  glfwSetScrollCallback(window_, [](GLFWwindow* w, double, double dy) { Self(w)->OnScroll(dy); });
  mjv_defaultScene(&gl_->scene);
  mjv_defaultOption(&gl_->option);
  mjv_defaultCamera(&gl_->camera);
  mjr_defaultContext(&gl_->context);
  if (graphs != nullptr) overlay_.SetGraphs(*graphs);
}

Viewer::~Viewer() {
  if (gl_->made) {
    glfwMakeContextCurrent(window_);
    mjr_freeContext(&gl_->context);
    mjv_freeScene(&gl_->scene);
  }
  glfwDestroyWindow(window_);
  glfwTerminate();
}

void Viewer::OnEvent(const nlohmann::json& event) { overlay_.Apply(event); }

bool Viewer::OnStep(const mjModel& model, const mjData& data) {
  if (!gl_->made) {
    model_ = &model;
    scratch_ = twin::MakeData(model);
    glfwMakeContextCurrent(window_);
    mjv_makeScene(&model, &gl_->scene, kMaxGeoms);
    mjr_makeContext(&model, &gl_->context, mjFONTSCALE_150);
    if (textures_ != nullptr) twin::UploadTextureImages(model, *textures_, gl_->context);
    mjv_defaultFreeCamera(&model, &gl_->camera);
    if (!options_.camera.empty())
      camera_ = mj_name2id(&model, mjOBJ_CAMERA, options_.camera.c_str());
    gl_->made = true;
    pace_sim_ = data.time;
    pace_wall_ = Clock::now();
    Draw(data);
  }
  if (stepped_) {  // the state after the step the right arrow asked for
    stepped_ = false;
    Announce("stepped");
    Draw(data);
  }
  while (true) {
    glfwPollEvents();
    if (quit_ || glfwWindowShouldClose(window_)) {
      std::fprintf(stderr, "view: quit at t=%.6f s\n", data.time);
      std::fflush(stderr);
      return false;
    }
    const Clock::time_point now = Clock::now();
    if (paused_) {
      if (step_once_) {
        step_once_ = false;
        stepped_ = true;
        pace_sim_ = data.time;
        pace_wall_ = now;
        return true;
      }
      if (Seconds(now - last_draw_) >= kPausePeriod) Draw(data);
      std::this_thread::sleep_for(std::chrono::milliseconds(5));
      pace_sim_ = data.time;
      pace_wall_ = Clock::now();
      continue;
    }
    // the wall time at which this state is due at the real-time factor
    const double due = (data.time - pace_sim_) / rtf_ - Seconds(now - pace_wall_);
    if (Seconds(now - last_draw_) >= kDrawPeriod) Draw(data);
    if (due <= 0.0) return true;
    std::this_thread::sleep_for(std::chrono::duration<double>(std::min(due, kDrawPeriod / 2)));
  }
}

void Viewer::Draw(const mjData& data) {
  last_draw_ = Clock::now();
  CopyStateForRendering(*model_, data, scratch_.get());
  mjvCamera& camera = gl_->camera;
  if (camera_ >= 0) {
    camera.type = mjCAMERA_FIXED;
    camera.fixedcamid = camera_;
  } else {
    camera.type = mjCAMERA_FREE;
  }
  int width = 0, height = 0;
  glfwGetFramebufferSize(window_, &width, &height);
  const mjrRect viewport = {0, 0, width, height};
  mjv_updateScene(model_, scratch_.get(), &gl_->option, nullptr, &camera, mjCAT_ALL, &gl_->scene);
  mjr_setBuffer(mjFB_WINDOW, &gl_->context);
  mjr_render(viewport, &gl_->scene, &gl_->context);
  if (options_.overlay && width > 0 && height > 0) {
    // the videos' overlay, drawn by OpenCV on the rendered pixels and put back
    pixels_.create(height, width, CV_8UC3);
    mjr_readPixels(pixels_.data, nullptr, viewport, &gl_->context);
    cv::Mat image;
    cv::flip(pixels_, image, 0);
    cv::cvtColor(image, image, cv::COLOR_RGB2BGR);
    DrawOverlay(image, overlay_, data.time);
    char status[160];
    const char* name = camera_ >= 0 ? mj_id2name(model_, mjOBJ_CAMERA, camera_) : "free";
    std::snprintf(status, sizeof status, "x%.3g real time%s   camera %s   [space] [->] [ ] c o Esc",
                  rtf_, paused_ ? " (paused)" : "", name != nullptr ? name : "?");
    const double scale = std::max(1.0, height / 360.0);
    cv::putText(image, status,
                cv::Point(static_cast<int>(6 * scale), height - static_cast<int>(8 * scale)),
                cv::FONT_HERSHEY_SIMPLEX, 0.42 * scale, cv::Scalar(255, 255, 255),
                scale >= 2.0 ? 2 : 1, cv::LINE_AA);
    cv::cvtColor(image, image, cv::COLOR_BGR2RGB);
    cv::flip(image, pixels_, 0);
    mjr_drawPixels(pixels_.data, nullptr, viewport, &gl_->context);
  }
  glfwSwapBuffers(window_);
  ++frames_drawn_;
  char title[96];
  std::snprintf(title, sizeof title, "conchrc view - t %.3f s - x%g real time%s", data.time, rtf_,
                paused_ ? " - paused" : "");
  if (title_ != title) {
    title_ = title;
    glfwSetWindowTitle(window_, title);
  }
  if (!announcements_.empty()) {
    for (const std::string& what : announcements_) {
      std::fprintf(stderr, "view: %s at t=%.6f s\n", what.c_str(), data.time);
    }
    std::fflush(stderr);
    announcements_.clear();
  }
  if (frames_drawn_ == 10 && !announced_) {
    announced_ = true;
    std::fprintf(stderr, "view: window open, %lld frames drawn\n", frames_drawn_);
    std::fflush(stderr);
  }
}

void Viewer::OnKey(int key, int action, int /*mods*/) {
  if (action == GLFW_RELEASE) return;
  char factor[48];
  switch (key) {
    case GLFW_KEY_SPACE:
      paused_ = !paused_;
      Announce(paused_ ? "paused" : "resumed");
      break;
    case GLFW_KEY_RIGHT:
      if (paused_) step_once_ = true;  // announced once the step is drawn
      break;
    case GLFW_KEY_LEFT_BRACKET:
    case GLFW_KEY_RIGHT_BRACKET:
      rtf_ = key == GLFW_KEY_LEFT_BRACKET ? std::max(rtf_ / 2.0, 1.0 / 64.0)
                                          : std::min(rtf_ * 2.0, 64.0);
      std::snprintf(factor, sizeof factor, "real-time factor x%g", rtf_);
      Announce(factor);
      break;
    case GLFW_KEY_C:
      CycleCamera();
      break;
    case GLFW_KEY_O:
      options_.overlay = !options_.overlay;
      Announce(options_.overlay ? "overlay on" : "overlay off");
      break;
    case GLFW_KEY_ESCAPE:
      quit_ = true;
      break;
    default:
      return;
  }
  // a new factor or a resume counts from now
  pace_wall_ = Clock::now();
  pace_sim_ = scratch_ ? scratch_->time : 0.0;
}

void Viewer::CycleCamera() {
  if (model_ == nullptr) return;
  camera_ = camera_ + 1 < model_->ncam ? camera_ + 1 : -1;
  const char* name = camera_ >= 0 ? mj_id2name(model_, mjOBJ_CAMERA, camera_) : "free";
  Announce(std::string("camera ") + (name != nullptr ? name : "#" + std::to_string(camera_)));
}

void Viewer::Announce(const std::string& what) { announcements_.push_back(what); }

void Viewer::AnnounceFreeCamera() {
  char what[128];
  std::snprintf(what, sizeof what, "free camera azimuth %.1f elevation %.1f distance %.3f",
                gl_->camera.azimuth, gl_->camera.elevation, gl_->camera.distance);
  Announce(what);
}

void Viewer::OnCursor(double x, double y) {
  const double dx = x - cursor_x_, dy = y - cursor_y_;
  cursor_x_ = x;
  cursor_y_ = y;
  if (model_ == nullptr || camera_ >= 0 || !(left_ || right_ || middle_)) return;
  int width = 0, height = 0;
  glfwGetWindowSize(window_, &width, &height);
  if (height <= 0) return;
  const bool shift = glfwGetKey(window_, GLFW_KEY_LEFT_SHIFT) == GLFW_PRESS ||
                     glfwGetKey(window_, GLFW_KEY_RIGHT_SHIFT) == GLFW_PRESS;
  const int action = right_  ? (shift ? mjMOUSE_MOVE_H : mjMOUSE_MOVE_V)
                     : left_ ? (shift ? mjMOUSE_ROTATE_H : mjMOUSE_ROTATE_V)
                             : mjMOUSE_ZOOM;
  mjv_moveCamera(model_, action, dx / height, dy / height, &gl_->scene, &gl_->camera);
  dragged_ = true;
}

void Viewer::OnScroll(double dy) {
  if (model_ == nullptr || camera_ >= 0) return;
  mjv_moveCamera(model_, mjMOUSE_ZOOM, 0.0, -0.05 * dy, &gl_->scene, &gl_->camera);
  AnnounceFreeCamera();
}

}  // namespace conchrc::app::video
