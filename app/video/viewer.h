// `conchrc view`: the scenario played in a GLFW window while it runs, like MuJoCo's `simulate`.
//
// A RunObserver on the run's thread: after each physics step it paces the run to the real-time
// factor and redraws the window (at most ~60 times per wall second). It draws from a private copy
// of the state (as FrameComposer does), never the run's mjData.
//
// Mouse (MuJoCo's default camera control, free camera): left drag rotates (shift: about the
// vertical), right drag moves (shift: horizontally), middle drag or the wheel zooms.
// Keys: space pauses / resumes; right arrow advances one physics step while paused; [ and ]
// halve / double the real-time factor (shown in the overlay); c cycles the free camera and the
// model's cameras; o toggles the overlay (app/video/overlay.h, the videos' drawing code); Esc or
// closing the window ends the run, which then writes its folder as far as it got.
//
// What a key or the mouse changed is reported on stderr once the window shows it (after the
// buffer swap of the first frame drawn with it), one line each, with the simulated time of the
// state shown: "view: paused at t=1.234000 s", "view: resumed ...", "view: stepped ...",
// "view: real-time factor x2 ...", "view: camera overview ..." (or "free"), "view: overlay on
// ...", "view: free camera azimuth A elevation E distance D ..." (a drag, at the button's
// release, or a wheel turn), "view: quit ...". The window title carries the simulated time, the
// factor and "paused". Scripts (and the viewer's test) wait on these.
//
// The OpenGL context is GLFW's, made with EGL where GLFW can (MuJoCo 2.2.2 finds GL functions
// through the process's libEGL), else GLX.
#ifndef CONCHRC_APP_VIDEO_VIEWER_H_
#define CONCHRC_APP_VIDEO_VIEWER_H_

#include <mujoco/mujoco.h>

#include <chrono>
#include <memory>
#include <nlohmann/json.hpp>
#include <opencv2/core.hpp>
#include <stdexcept>
#include <string>
#include <vector>

#include "app/scenario/scenario_run.h"
#include "app/video/overlay.h"
#include "planning/model.h"
#include "twin/mujoco_handles.h"
#include "twin/render_model.h"

struct GLFWwindow;

namespace conchrc::app::video {

// No display to open a window on: the message names `conchrc run --video` as the headless way.
class NoDisplayError : public std::invalid_argument {
 public:
  using std::invalid_argument::invalid_argument;
};

struct ViewerOptions {
  int width = 1280, height = 720;  // window size, screen pixels
  double real_time_factor = 1.0;   // simulated s per wall s at the start
  bool overlay = true;
  bool paused = false;  // start paused
  std::string camera;   // the model camera shown first; empty: the free camera
};

class Viewer : public RunObserver {
 public:
  // Opens the window at once. Throws NoDisplayError when there is no display or GLFW cannot
  // open a window there.
  explicit Viewer(const ViewerOptions& options, const planning::Model* graphs = nullptr);
  ~Viewer() override;
  Viewer(const Viewer&) = delete;
  Viewer& operator=(const Viewer&) = delete;

  // The run's graphs, for the overlay (OverlayState::SetGraphs).
  void SetGraphs(const planning::Model& graphs) { overlay_.SetGraphs(graphs); }
  // The full images of the run's model's textures when it holds stand-ins (the cell's:
  // Cell::textures(), outliving the run; twin/render_model.h), uploaded at the first step.
  void SetTextures(const twin::TextureSource* textures) { textures_ = textures; }

  bool OnStep(const mjModel& model, const mjData& data) override;
  void OnEvent(const nlohmann::json& event) override;

  long long frames_drawn() const { return frames_drawn_; }

 private:
  struct Gl;
  void Draw(const mjData& data);
  void OnKey(int key, int action, int mods);
  void OnCursor(double x, double y);
  void OnScroll(double dy);
  void CycleCamera();
  // Reports `what` once the next frame is on screen (see the header comment).
  void Announce(const std::string& what);
  void AnnounceFreeCamera();

  ViewerOptions options_;
  GLFWwindow* window_ = nullptr;
  std::unique_ptr<Gl> gl_;
  const mjModel* model_ = nullptr;
  const twin::TextureSource* textures_ = nullptr;
  twin::MjDataPtr scratch_;
  OverlayState overlay_;
  double rtf_ = 1.0;
  bool paused_ = false;
  bool step_once_ = false;
  bool stepped_ = false;  // the step asked for by the right arrow was taken: draw it at once
  bool quit_ = false;
  int camera_ = -1;  // -1: the free camera, else a model camera id
  double cursor_x_ = 0, cursor_y_ = 0;
  bool left_ = false, right_ = false, middle_ = false;
  bool dragged_ = false;  // the free camera moved since the last button press
  long long frames_drawn_ = 0;
  bool announced_ = false;
  // pacing: the simulated time at `pace_wall_` and the wall clock then
  double pace_sim_ = 0.0;
  std::chrono::steady_clock::time_point pace_wall_, last_draw_;
  cv::Mat pixels_;
  std::vector<std::string> announcements_;  // reported after the next swap
  std::string title_;
};

}  // namespace conchrc::app::video

#endif  // CONCHRC_APP_VIDEO_VIEWER_H_
