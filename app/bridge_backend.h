// The real cell over ROS 1 as the scenario's backend (app/scenario/scenario_loop.h), for
// `conchrc bridge` (issue 14):
//  - BridgeLoop: one Step is one control period on the robots' clock (the ROS clock: /clock
//    from serve-ros when /use_sim_time is set, else wall time). The twin's mjData mirrors the
//    measured states (control::MirrorHardware over bridge::RosHardware): the controllers of the
//    unchanged execution manager run on it and their commands go out, limited. While the
//    watchdog holds the robots (no fresh states, or fresh again but not yet confirmed on the
//    confirmation topic) Step reports kPaused: every robot is commanded to stand still and the
//    planners pause.
//  - BridgeCamera: the robots' head camera image (sensor_msgs/Image, subscribed only while an
//    inspection needs it), with the depth of the mirror's view of the same camera for the
//    presented object's mask.
//
// The run clock starts at 0 at the first Step. It follows the ROS clock; when that goes back
// (the robots' side restarted) the run clock carries on from where it was; when it stands still
// for longer than clock_timeout in wall time (the robots' side is gone and /clock with it) the
// run clock goes on in wall time, so that their last states grow stale and the watchdog stops
// the robots. (On wall time, with real robots, the clock never stands still: their states go
// stale after watchdog_age.)
#ifndef CONCHRC_APP_BRIDGE_BACKEND_H_
#define CONCHRC_APP_BRIDGE_BACKEND_H_

#include <mujoco/mujoco.h>

#include <array>
#include <chrono>
#include <future>
#include <memory>
#include <string>
#include <utility>

#include "app/scenario/scenario_loop.h"
#include "bridge/bridge_config.h"
#include "bridge/ros_hardware.h"
#include "bridge/ros_node.h"
#include "control/controller_manager.h"
#include "control/hardware_interface.h"
#include "control/mirror_hardware.h"
#include "twin/egl_context.h"
#include "twin/mujoco_handles.h"
#include "twin/offscreen_renderer.h"

namespace conchrc::app {

struct BridgeLoopOptions {
  bool dry_run = false;                            // publish nothing to the robots
  std::string confirm_topic = "/conchrc/confirm";  // std_msgs/Bool true: resume after a stop
  double master_check_period = 1.0;                // s wall between checks that the master answers
  // s wall: a ROS clock (/clock) standing still this long means the robots' side is gone (a
  // stall of a loaded simulator is not: its robots stand still with its clock)
  double clock_timeout = 2.0;
  // s wall: after a cycle held up longer than the watchdog age, how long the loop waits for the
  // robots' newest states before the cycle (the watchdog would stop the robots otherwise)
  double catch_up = 0.1;
  // the simulator's forecasts on a worker thread while the loop goes on commanding (false: on
  // the loop's thread, which they hold up; for comparison)
  bool forecasts_in_background = true;
};

// The run clock's gaps between cycles [s] (one control period when the loop keeps up): a
// histogram over kCycleGapBounds, the last bin open.
inline constexpr std::array<double, 10> kCycleGapBounds = {0.0125, 0.015, 0.02, 0.05, 0.1,
                                                           0.2,    0.5,   1.0,  2.0,  5.0};

class BridgeLoop final : public ScenarioLoop {
 public:
  // The mirror of `cell` (its home keyframe until states arrive) with the bridge file's topics,
  // limits, watchdog and divergence settings; advertises the command topics (none dry-run) and
  // subscribes the state topics. `node` and `cell` must outlive the loop. Throws
  // bridge::BridgeConfigError naming a mapping the cell does not have.
  BridgeLoop(const twin::Cell& cell, const bridge::BridgeConfig& config, bridge::RosNode& node,
             BridgeLoopOptions options);
  ~BridgeLoop() override;

  const twin::Cell& cell() const override { return cell_; }
  const mjModel& model() const override { return *model_; }
  mjModel* mutable_model() override { return model_.get(); }
  mjData* data() override { return data_.get(); }
  control::ControllerManager& controllers() override { return controllers_; }
  double time() const override { return data_->time; }
  long long steps() const override { return steps_; }
  // Waits for the next period on the run clock (handling messages as they come), then one
  // control cycle. kFailed when roscpp shut down or the master stopped answering.
  LoopStatus Step() override;
  bool plan_due() const override { return true; }
  std::string status_text() const override { return status_; }
  // `divergence` events (a joint's measurement off the twin's one-period prediction for longer
  // than divergence_time, and back), and `watchdog` events (its state changes).
  void AttachEvents(EventFn event) override { event_ = std::move(event); }
  // Frames, messages published and rejected, watchdog trips, clock restarts, the cycles held
  // up and the histogram of the gaps between cycles.
  nlohmann::json Summary() const override;
  bool forecasts_in_background() const override { return options_.forecasts_in_background; }

  // Handles messages for `seconds` of wall time between cycles (stamps checked against the
  // run clock as it goes on).
  void SpinFor(double seconds);
  // Commands every robot to stand still now (a stop frame; nothing dry-run).
  void StopRobots();

  bridge::RosNode& node() { return node_; }
  const control::MirrorHardware& mirror() const { return *mirror_; }
  control::MirrorHardware& mirror() { return *mirror_; }
  const bridge::RosHardware& hardware() const { return *hardware_; }
  const bridge::BridgeConfig& config() const { return config_; }
  // The run clock's zero on the ROS clock (s), for stamps: run time = stamp - origin.
  double origin() const { return origin_; }
  int clock_restarts() const { return clock_restarts_; }

 private:
  double Clock();  // the run clock now (see the file comment)
  void ReportEvents();

  const twin::Cell& cell_;
  bridge::BridgeConfig config_;
  bridge::RosNode& node_;
  BridgeLoopOptions options_;
  twin::MjModelPtr model_;
  twin::MjDataPtr data_;
  control::ControllerManager controllers_;
  std::unique_ptr<bridge::RosHardware> hardware_;
  std::unique_ptr<control::MirrorHardware> mirror_;
  std::unique_ptr<control::ControlCycle> cycle_;
  double period_ = 0.01;
  bool started_ = false;
  // the run clock: run = base_ + (ros - last_ros_) while the ROS clock advances
  double last_ros_ = 0.0, base_ = 0.0, run_ = 0.0, origin_ = 0.0;
  std::chrono::steady_clock::time_point last_advance_, last_master_check_;
  bool extrapolating_ = false;
  int clock_restarts_ = 0;
  long long steps_ = 0;
  std::string status_;
  EventFn event_;
  control::WatchdogState watchdog_state_ = control::WatchdogState::kWaiting;
  int divergences_ = 0;
  long long late_cycles_ = 0;  // cycles held up longer than the watchdog age
  double longest_gap_ = 0.0;   // s on the run clock between two cycles
  std::array<long long, kCycleGapBounds.size() + 1> gaps_{};  // cycles per gap bin
  // the longest gaps: (gap, the run time of the cycle after it), longest first
  std::array<std::pair<double, double>, 5> longest_{};
};

// The head camera over ROS (see the file comment). Keeps references to `loop`.
class BridgeCamera final : public CameraSource {
 public:
  // `wait`: seconds of wall time a view waits for an image stamped at or after it. Makes the
  // render context for the views' depth now (at width x height), so that the first view does
  // not hold the loop up for it, and releases it from this thread: the depth is rendered on a
  // thread of its own.
  BridgeCamera(BridgeLoop& loop, int width, int height, double wait = 5.0);
  ~BridgeCamera() override;
  // Subscribes the image topic (the robots' side renders only while someone subscribes);
  // View opens it, Close (after an inspection) unsubscribes.
  void Open();
  void Close();
  // True once an image stamped at or after the present view (the first Ready of the view) has
  // arrived, or the wait is over (View then counts it missed). The loop goes on commanding every
  // period meanwhile: the image comes in with the cycles' messages (BridgeLoop::Step spins).
  bool Ready() override;
  // The image Ready waited for (without Ready first: waits for it here, holding the cycle up).
  twin::Frame View(const std::string& camera, int width, int height) override;
  long long images() const { return images_; }
  long long views() const { return views_; }
  // cycles in which a view's image was not there yet (Ready false), the loop commanding on
  long long waited_cycles() const { return waited_cycles_; }
  // of those, the cycles in which the image was in and the mirror's depth still rendering
  long long depth_cycles() const { return depth_cycles_; }
  long long rejected() const { return rejected_; }  // wrong size or encoding
  long long missed() const { return missed_; }      // no image in time

 private:
  void BeginWait();  // the present view's wait, unless it began
  // The depth of the view (the mirror's, `baxter.camera` at the views' size) rendered on a thread
  // of its own from a copy of the mirror: at 640x480 a render held the loop 75-125 ms here.
  // Ready and View run on the loop's thread inside the control tick (the kinematics of the
  // mirror current), so the copy is of one consistent state; the context is current on the
  // render's thread only while it renders.
  void StartDepth();    // unless it is under way; takes the image in with the copy
  void DiscardDepth();  // waits for a render under way and drops it

  BridgeLoop& loop_;
  double wait_;
  bridge::Subscription subscription_;
  bridge::ImageMsg latest_;
  bool open_ = false;
  bool have_ = false;
  // the present view's wait (from its first Ready to its View): the stamp wanted, until when
  bool waiting_ = false;
  double wanted_ = 0.0;
  std::chrono::steady_clock::time_point deadline_;
  long long last_asked_ = -10;  // the loop's step at the last Ready or View
  int width_, height_;
  std::unique_ptr<twin::EglContext> context_;
  std::unique_ptr<twin::OffscreenRenderer> renderer_;
  twin::MjDataPtr depth_data_;   // the mirror copied for the render under way
  bridge::ImageMsg view_image_;  // the image in when it was copied: the view's
  long long images_ = 0, rejected_ = 0, missed_ = 0, views_ = 0, waited_cycles_ = 0,
            depth_cycles_ = 0;
  std::future<cv::Mat> depth_;  // last: a render under way ends before what it uses goes
};

}  // namespace conchrc::app

#endif  // CONCHRC_APP_BRIDGE_BACKEND_H_
