#include "app/bridge_backend.h"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <cstring>
#include <functional>
#include <future>
#include <opencv2/imgproc.hpp>
#include <optional>
#include <utility>

namespace conchrc::app {
namespace {

using WallClock = std::chrono::steady_clock;

double Seconds(WallClock::duration d) { return std::chrono::duration<double>(d).count(); }

}  // namespace

BridgeLoop::BridgeLoop(const twin::Cell& cell, const bridge::BridgeConfig& config,
                       bridge::RosNode& node, BridgeLoopOptions options)
    : cell_(cell),
      config_(config),
      node_(node),
      options_(std::move(options)),
      model_(mj_copyModel(nullptr, &cell.model())),
      data_(twin::MakeData(*model_, cell.home_key())),
      controllers_(*model_, 1.0 / config.control_rate),
      period_(1.0 / config.control_rate) {
  mj_forward(model_.get(), data_.get());
  data_->time = 0.0;
  hardware_ = std::make_unique<bridge::RosHardware>(node_, config_, options_.dry_run,
                                                    options_.confirm_topic);
  mirror_ = std::make_unique<control::MirrorHardware>(
      *model_, *data_, bridge::MirrorConfigFromBridge(config_, cell.controller_names(), *model_),
      hardware_.get());
  hardware_->Connect(mirror_.get(), *model_, *data_);
  cycle_ = std::make_unique<control::ControlCycle>(*model_, &controllers_, mirror_.get());
}

BridgeLoop::~BridgeLoop() = default;

double BridgeLoop::Clock() {
  const double ros = node_.Now();
  const WallClock::time_point wall = WallClock::now();
  if (ros < last_ros_ - 1e-9) {
    // the robots' clock went back (serve-ros restarted): carry on from the run clock
    ++clock_restarts_;
    last_ros_ = ros;
    base_ = run_;
    last_advance_ = wall;
    extrapolating_ = false;
  } else if (ros > last_ros_) {
    if (extrapolating_) {
      base_ = run_;  // the clock is back: from where the wall time took it
      extrapolating_ = false;
    } else {
      base_ += ros - last_ros_;
    }
    last_ros_ = ros;
    last_advance_ = wall;
  } else if (Seconds(wall - last_advance_) > options_.clock_timeout) {
    extrapolating_ = true;  // the clock stands still: the robots' side is gone
  }
  const double run =
      extrapolating_ ? base_ + Seconds(wall - last_advance_) - options_.clock_timeout : base_;
  run_ = std::max(run_, run);
  origin_ = last_ros_ - base_;
  return run_;
}

LoopStatus BridgeLoop::Step() {
  if (!started_) {
    started_ = true;
    last_ros_ = node_.Now();
    last_advance_ = last_master_check_ = WallClock::now();
    base_ = run_ = 0.0;
    origin_ = last_ros_;
  }
  // The run clock is a sum of /clock's differences, which carry the rounding of seconds as
  // doubles (8.84 - 8.83 = 0.0099999999999998): a cycle due at exactly one period was put off to
  // the next /clock message, and a third of the cycles took two periods (the loop at 74 Hz, its
  // references at 74 % of their speed). A microsecond is far below any clock's quantum.
  constexpr double kClockSlack = 1e-6;
  const double target = data_->time + period_ - kClockSlack;
  double now = Clock();
  while (now < target) {
    if (!node_.ok()) {
      status_ = "ROS shut down";
      return LoopStatus::kFailed;
    }
    // messages are checked against the clock as it is when they are handled
    hardware_->SetClockOrigin(origin_);
    hardware_->SetTime(now);
    node_.SpinFor(std::min(0.002, std::max(1e-4, target - now)));
    now = Clock();
  }
  const WallClock::time_point wall = WallClock::now();
  if (Seconds(wall - last_master_check_) >= options_.master_check_period) {
    last_master_check_ = wall;
    if (!node_.MasterReachable()) {
      status_ = "lost the ROS master";
      return LoopStatus::kFailed;
    }
  }
  const double gap = now - data_->time;
  ++gaps_[static_cast<std::size_t>(
      std::lower_bound(kCycleGapBounds.begin(), kCycleGapBounds.end(), gap) -
      kCycleGapBounds.begin())];
  longest_gap_ = std::max(longest_gap_, gap);
  if (gap > longest_.back().first) {
    longest_.back() = {gap, now};
    std::sort(longest_.begin(), longest_.end(), std::greater<>());
  }
  // Held up longer than the watchdog age (a view): the messages in flight are as old as the
  // hold-up; the robots' newest states arrive within a few periods of wall time.
  if (gap > config_.watchdog_age) {
    ++late_cycles_;
    const long long before = hardware_->counts().joint_states;
    const auto until = WallClock::now() + std::chrono::duration<double>(options_.catch_up);
    while (hardware_->counts().joint_states < before + 4 && WallClock::now() < until) {
      hardware_->SetClockOrigin(origin_);
      hardware_->SetTime(Clock());
      node_.SpinFor(0.002);
    }
  }
  now = Clock();
  hardware_->SetClockOrigin(origin_);
  hardware_->SetTime(now);
  node_.Spin();
  mirror_->SetTime(now);
  ++steps_;
  if (!cycle_->Run(*model_, data_.get())) {
    status_ = "the mirror cannot go on";
    return LoopStatus::kFailed;
  }
  ReportEvents();
  if (cycle_->last_read() == control::ReadStatus::kStale) {
    const control::StateWatchdog& watchdog = mirror_->watchdog();
    status_ = "robots held: watchdog " + std::string(control::ToString(watchdog.state()));
    if (watchdog.stale_source() >= 0) {
      status_ += " (" + watchdog.source_name(watchdog.stale_source()) + " stale)";
    }
    return LoopStatus::kPaused;
  }
  status_.clear();
  return LoopStatus::kOk;
}

void BridgeLoop::ReportEvents() {
  const control::StateWatchdog& watchdog = mirror_->watchdog();
  if (watchdog.state() != watchdog_state_) {
    watchdog_state_ = watchdog.state();
    nlohmann::json fields = {{"state", std::string(control::ToString(watchdog_state_))},
                             {"trips", watchdog.trips()}};
    if (watchdog.stale_source() >= 0) {
      fields["stale"] = watchdog.source_name(watchdog.stale_source());
    }
    // The person at the cell learns here why the robots stand and what resumes them (the run's
    // events say it too, but nobody reads a file while a robot stands).
    if (watchdog_state_ == control::WatchdogState::kTripped) {
      std::fprintf(stderr,
                   "bridge: warning: watchdog tripped at %.2f s (%s stale): every robot "
                   "commanded to stand still, the planners paused\n",
                   data_->time,
                   watchdog.stale_source() >= 0
                       ? watchdog.source_name(watchdog.stale_source()).c_str()
                       : "a robot's states");
    } else if (watchdog_state_ == control::WatchdogState::kAwaitingConfirm) {
      std::fprintf(stderr,
                   "bridge: fresh states again at %.2f s: the robots move on once the "
                   "operator confirms (std_msgs/Bool true on %s)\n",
                   data_->time, options_.confirm_topic.c_str());
    } else if (watchdog_state_ == control::WatchdogState::kRunning && watchdog.trips() > 0) {
      std::fprintf(stderr, "bridge: confirmed at %.2f s: the robots move on\n", data_->time);
    }
  }
  while (const std::optional<control::DivergenceEvent> e = mirror_->divergence().Poll()) {
    if (e->started) {
      ++divergences_;
      std::fprintf(stderr,
                   "bridge: warning: %s diverged at %.2f s: measured %.3f off the twin's "
                   "prediction one period ahead since %.2f s (bound %.3f)\n",
                   mirror_->divergence().name(e->joint).c_str(), e->time, e->error, e->since,
                   config_.divergence_bound);
    }
    if (event_) {
      event_("divergence", {{"joint", mirror_->divergence().name(e->joint)},
                            {"started", e->started},
                            {"error", e->error},
                            {"since", e->since}});
    }
  }
}

nlohmann::json BridgeLoop::Summary() const {
  const bridge::RosHardwareCounts& c = hardware_->counts();
  nlohmann::json longest = nlohmann::json::array();  // [gap, at] (s, run time)
  for (const auto& [gap, at] : longest_) {
    if (gap > 0.0) longest.push_back({std::round(gap * 1e6) / 1e6, std::round(at * 1e6) / 1e6});
  }
  return {{"backend", "ros"},
          {"dry_run", options_.dry_run},
          {"cycles", steps_},
          {"frames", c.frames},
          {"published", c.published},
          {"joint_states", c.joint_states},
          {"odometry", c.odometry},
          {"poses", c.poses},
          {"rejected", hardware_->rejected_total()},
          {"malformed", node_.malformed()},
          {"watchdog_trips", mirror_->watchdog().trips()},
          {"confirmations", c.confirmations},
          {"divergences", divergences_},
          {"clock_restarts", clock_restarts_},
          {"late_cycles", late_cycles_},
          {"longest_gap", std::round(longest_gap_ * 1e6) / 1e6},
          {"forecasts_in_background", options_.forecasts_in_background},
          {"cycle_gaps", {{"upper", kCycleGapBounds}, {"cycles", gaps_}}},
          {"longest_gaps", longest}};
}

void BridgeLoop::SpinFor(double seconds) {
  const auto end = std::chrono::steady_clock::now() + std::chrono::duration<double>(seconds);
  do {
    hardware_->SetClockOrigin(origin_);
    hardware_->SetTime(Clock());
    node_.SpinFor(0.001);
  } while (std::chrono::steady_clock::now() < end);
}

void BridgeLoop::StopRobots() {
  control::CycleCommands stop;
  stop.read = control::ReadStatus::kStale;
  mirror_->Write(*model_, data_.get(), stop);
}

BridgeCamera::BridgeCamera(BridgeLoop& loop, int width, int height, double wait)
    : loop_(loop),
      wait_(wait),
      width_(width),
      height_(height),
      context_(std::make_unique<twin::EglContext>()),
      renderer_(std::make_unique<twin::OffscreenRenderer>(*context_, loop.cell().render_model(),
                                                          width, height)),
      depth_data_(twin::MakeData(loop.model())) {
  // the depth renders on a thread of its own (StartDepth), which makes the context current there
  context_->ReleaseCurrent();
}

BridgeCamera::~BridgeCamera() { DiscardDepth(); }

void BridgeCamera::StartDepth() {
  if (depth_.valid()) return;
  // the mirror and the image as they are now (the view held, its image in): the job renders the
  // copy while the loop goes on with the mirror itself, and View shows this image with that depth
  // (a newer image may come in meanwhile; the pair stays of one moment)
  mj_copyData(depth_data_.get(), &loop_.model(), loop_.data());
  view_image_ = latest_;
  depth_ = std::async(std::launch::async, [this, camera = loop_.config().baxter.camera] {
    context_->MakeCurrent();
    // released on this thread however the render ends (a throw reaches View through get()),
    // so that the loop's thread can make it current again (the next render, the destructor)
    struct Release {
      const twin::EglContext& context;
      ~Release() { context.ReleaseCurrent(); }
    } release{*context_};
    return renderer_->Render(depth_data_.get(), camera, width_, height_, /*with_depth=*/true).depth;
  });
}

void BridgeCamera::DiscardDepth() {
  if (!depth_.valid()) return;
  depth_.wait();
  depth_ = {};
}

void BridgeCamera::Open() {
  if (open_) return;
  open_ = true;
  have_ = false;
  subscription_ = loop_.node().Subscribe<bridge::ImageMsg>(loop_.config().baxter.head_camera, 1,
                                                           [this](const bridge::ImageMsg& image) {
                                                             latest_ = image;
                                                             have_ = true;
                                                             ++images_;
                                                           });
}

void BridgeCamera::Close() {
  subscription_.Reset();
  open_ = false;
  have_ = false;
  waiting_ = false;
}

void BridgeCamera::BeginWait() {
  // A wait not asked about for two cycles was of a view that ended otherwise (the action failed,
  // or the robots were held): this is another view, which waits for an image of its own.
  const long long step = loop_.steps();
  const bool asked_on = step <= last_asked_ + 2;
  last_asked_ = step;
  if (waiting_ && asked_on) return;
  DiscardDepth();  // of another view
  Open();
  waiting_ = true;
  // an image taken at or after the settled view (on the ROS clock)
  wanted_ = loop_.time() + loop_.origin() - 1e-6;
  deadline_ = std::chrono::steady_clock::now() +
              std::chrono::duration_cast<std::chrono::steady_clock::duration>(
                  std::chrono::duration<double>(wait_));
}

bool BridgeCamera::Ready() {
  BeginWait();
  if (have_ && latest_.header.stamp >= wanted_) {
    // the image is in: the mirror's depth of the same view renders off the loop's thread
    StartDepth();
    if (depth_.wait_for(std::chrono::seconds(0)) == std::future_status::ready) return true;
    ++depth_cycles_;
  } else if (std::chrono::steady_clock::now() > deadline_ || !loop_.node().ok()) {
    return true;  // View counts the miss
  }
  ++waited_cycles_;
  return false;
}

twin::Frame BridgeCamera::View(const std::string& camera, int width, int height) {
  BeginWait();
  waiting_ = false;  // the next view waits for an image of its own
  ++views_;
  while (!(have_ && latest_.header.stamp >= wanted_)) {
    if (std::chrono::steady_clock::now() > deadline_ || !loop_.node().ok()) {
      ++missed_;
      DiscardDepth();
      return {};
    }
    loop_.SpinFor(0.005);
  }
  // the depth of the same camera in the mirror (the measured arm, the tracked object): rendered
  // while Ready waited, or now (View without Ready), with the image it was started with
  StartDepth();
  bridge::ImageMsg& image = view_image_;
  const bool rgb = image.encoding == "rgb8", bgr = image.encoding == "bgr8";
  if (static_cast<int>(image.width) != width || static_cast<int>(image.height) != height ||
      width != width_ || height != height_ || camera != loop_.config().baxter.camera ||
      !(rgb || bgr) || image.step < 3 * image.width ||
      image.data.size() < static_cast<std::size_t>(image.step) * image.height) {
    ++rejected_;
    DiscardDepth();
    return {};
  }
  twin::Frame frame;
  // the message's bytes, not copied (cvtColor and clone make the frame's own)
  const cv::Mat pixels(height, width, CV_8UC3, image.data.data(), image.step);
  if (rgb) {
    cv::cvtColor(pixels, frame.bgr, cv::COLOR_RGB2BGR);
  } else {
    frame.bgr = pixels.clone();
  }
  frame.depth = depth_.get();
  return frame;
}

}  // namespace conchrc::app
