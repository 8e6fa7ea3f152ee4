#include "app/evaluation/lookalike_trials.h"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <functional>
#include <map>
#include <random>
#include <stdexcept>
#include <string>

#include "app/evaluation/operator_session.h"

namespace conchrc::app {

using twin::ArmPose;
using twin::Behaviour;
using twin::OperatorAck;
using twin::OperatorRequest;
using twin::Posture;

namespace {

constexpr ArmPose kRest = {0.15, 0.08, 0.35, 0.0};  // hanging (operator_behaviours.cc)
constexpr Posture kUpright = {0.0, 0.0};
constexpr double kPi = 3.14159265358979323846;

// One session of look-alike performances (see RecordLookalikeTrials).
class LookalikeSession {
 public:
  LookalikeSession(const twin::Cell& cell, const LookalikeTrialsConfig& config, std::uint64_t seed,
                   std::map<std::string, perception::ActivityTrials>* out)
      : config_(config),
        session_(cell, seed, config.imu,
                 [&] {
                   twin::OperatorModelConfig c = config.operator_config;
                   c.sloppy_gesture_probability = 0.0;
                   return c;
                 }()),
        tag_("twin operator session " + std::to_string(seed) + " "),
        out_(out) {
    // this session's pace: every drawn duration times one log-normal factor, as the operator
    // model's own pace (operator_model.h: log-sigma 0.12, clamped 0.7 .. 1.4)
    pace_ = std::clamp(std::exp(0.12 * Gaussian()), 0.7, 1.4);
    station_ = session_.op().BasePose(session_.data());
    // turn away from the table: leaning forward and sitting meet nothing
    facing_ = station_.z() + kPi;
    OperatorRequest turn;
    turn.behaviour = Behaviour::kWalk;
    turn.react = false;
    turn.base = Eigen::Vector3d(station_.x(), station_.y(), facing_);
    session_.Run(turn);
  }

  void Round(int i) {
    const bool model = i < config_.model_trials;
    const bool test = !model;
    Perform("sit_down", model, [&] { SitDown(); });
    Perform("stand_up", model, [&] { StandUp(); });
    // lie_down is also how the operator gets onto the low seat for get_up
    Perform(test ? "lie_down" : "", false, [&] { LieDown(); });
    Perform("get_up", model, [&] { GetUp(); });
    Perform("walk", model, [&] { WalkAhead(Uniform(1.2, 2.0)); });
    WalkBack();
    Perform("step", model, [&] { WalkAhead(Uniform(0.25, 0.45)); });
    WalkBack();
    Perform("pour", model, [&] { Pour(true); });
    Perform("drink", model, [&] { Drink(); });
    if (!test) return;
    Perform("reach", false, [&] { Pour(false); });
    Perform("idle", false, [&] {
      OperatorRequest idle;
      idle.behaviour = Behaviour::kIdle;
      idle.react = false;
      idle.duration = Uniform(2.0, 3.5);
      session_.Run(idle);
    });
    Perform("look_around", false, [&] {
      OperatorRequest look;
      look.behaviour = Behaviour::kFinalCheck;
      look.react = false;
      session_.Run(look);
    });
    for (const Behaviour g : {Behaviour::kPickUpGesture, Behaviour::kPutDownGesture}) {
      Perform(std::string(twin::ToString(g)), false, [&] {
        OperatorRequest gesture;
        gesture.behaviour = g;
        gesture.react = false;
        session_.Run(gesture);
      });
      Pose(kUpright, kRest, Normal(0.6, 0.08));  // the arm back down (not in the trial)
    }
  }

 private:
  // Performs `motion` after a drawn pause; records it as a trial of `activity` (a model trial
  // if `model`, else a test trial) unless activity is empty.
  void Perform(const std::string& activity, bool model, const std::function<void()>& motion) {
    OperatorRequest pause;
    pause.behaviour = Behaviour::kIdle;
    pause.react = false;
    pause.duration = Uniform(0.4, 1.0);
    session_.Run(pause);
    const double from = session_.time() - Uniform(0.0, config_.lead_s);
    motion();
    const double to = session_.time() + config_.tail_s;
    session_.StepUntil(to + 0.05);
    if (activity.empty()) return;
    perception::ActivityTrials& trials = (*out_)[activity];
    auto& list = model ? trials.model_trials : trials.test_trials;
    list.push_back(session_.Cut(from, to, tag_ + activity + " " + std::to_string(list.size())));
  }

  OperatorAck Pose(const Posture& posture, const ArmPose& arm, double seconds) {
    OperatorRequest pose;
    pose.behaviour = Behaviour::kPose;
    pose.react = false;
    pose.posture = posture;
    pose.arm = arm;
    pose.duration = seconds;
    return session_.Run(pose);
  }
  // `q` with a little per-joint scatter: no two performances hold the arm exactly alike
  ArmPose Scatter(const ArmPose& q) {
    ArmPose out = q;
    for (double& v : out) v += std::clamp(0.04 * Gaussian(), -0.1, 0.1);
    return out;
  }
  void Hold(double seconds) {
    OperatorRequest hold;
    hold.behaviour = Behaviour::kIdle;
    hold.react = false;
    hold.duration = seconds;
    session_.Run(hold);
  }

  void SitDown() {
    seat_ = {-Uniform(0.36, 0.42), Uniform(0.05, 0.2)};
    const double lean = Uniform(0.45, 0.65);
    Pose({0.4 * seat_[0], lean}, Scatter({0.35, 0.1, 0.6, 0.0}), Normal(0.8, 0.1));
    Pose(seat_, Scatter({0.55, 0.1, 0.95, 0.0}), Normal(0.7, 0.1));  // hands on the thighs
  }
  void StandUp() {
    const double lean = Uniform(0.45, 0.65);
    Pose({seat_[0], lean}, Scatter({0.3, 0.1, 0.5, 0.0}), Normal(0.6, 0.08));
    Pose({0.0, 0.3 * lean}, Scatter(kRest), Normal(0.9, 0.12));
    Pose(kUpright, kRest, Normal(0.5, 0.08));
  }
  void LieDown() {
    seat_ = {-Uniform(0.42, 0.45), Uniform(0.8, 1.05)};
    Pose({0.5 * seat_[0], 0.5}, Scatter({0.4, 0.15, 0.5, 0.0}), Normal(0.8, 0.1));
    Pose(seat_, Scatter({0.5, 0.15, 0.35, 0.6}), Normal(0.9, 0.12));  // the hand on the bed
  }
  void GetUp() {
    // push off with the right hand, rise with the trunk still forward, straighten up
    Pose({seat_[0], 0.8 * seat_[1]}, Scatter({0.45, 0.15, 0.3, 0.8}), Normal(0.5, 0.08));
    Pose({0.4 * seat_[0], 0.5 * seat_[1]}, Scatter({0.3, 0.1, 0.5, 0.0}), Normal(1.1, 0.15));
    Pose(kUpright, kRest, Normal(0.7, 0.1));
  }
  // straight ahead (away from the table), `distance` [m]: up to side_step_max a step without a
  // turn, farther a walk (operator_model.h); either way the body faces where it goes, as in the
  // dataset's walking and stair steps
  void WalkAhead(double distance) {
    OperatorRequest walk;
    walk.behaviour = Behaviour::kWalk;
    walk.react = false;
    walk.base = Eigen::Vector3d(station_.x() + distance * std::cos(facing_),
                                station_.y() + distance * std::sin(facing_), facing_);
    session_.Run(walk);
  }
  // back to the station, facing away from the table again (not part of any trial)
  void WalkBack() {
    Hold(Uniform(0.3, 0.8));
    WalkAhead(0.0);
  }
  // the hand forward over the table; `tilt`: the jug is tilted (pouring), held, and back, else
  // the reach is held as long. The body has no forearm roll, and the watch sits on the forearm
  // (a wrist flexion alone would not move it): the pour tilts the hand down with the elbow
  // raised sideways (shoulder abduction), as one pours from a jug, which turns the forearm.
  void Pour(bool tilt) {
    const Posture lean = {0.0, Uniform(0.05, 0.15)};
    const ArmPose forward = {Uniform(0.85, 1.05), Uniform(0.05, 0.2), Uniform(0.45, 0.7), 0.0};
    Pose(lean, forward, Normal(0.8, 0.1));
    if (tilt) {
      ArmPose tilted = forward;
      tilted[1] += Uniform(0.45, 0.65);
      tilted[3] = -Uniform(0.8, 1.05);
      Pose(lean, tilted, Normal(0.6, 0.08));
      Hold(Uniform(0.8, 1.4) * pace_);
      Pose(lean, forward, Normal(0.5, 0.08));
    } else {
      Hold(Uniform(1.8, 2.6) * pace_);
    }
    Pose(kUpright, kRest, Normal(0.8, 0.1));
  }
  void Drink() {
    const ArmPose mouth = {Uniform(0.55, 0.75), Uniform(0.2, 0.35), Uniform(2.0, 2.3),
                           Uniform(0.2, 0.4)};
    Pose(kUpright, mouth, Normal(0.9, 0.1));
    ArmPose sip = mouth;
    sip[3] += Uniform(0.3, 0.5);
    Pose(kUpright, sip, Uniform(0.8, 1.3) * pace_);
    Pose(kUpright, mouth, Normal(0.4, 0.06));
    Pose(kUpright, kRest, Normal(0.9, 0.1));
  }

  double Gaussian() { return std::normal_distribution<double>(0.0, 1.0)(session_.rng()); }
  double Uniform(double lo, double hi) { return session_.Uniform(lo, hi); }
  // a duration [s]: normal(mean, sd) clamped to +-3 sd, times the session's pace
  double Normal(double mean, double sd) {
    return pace_ * std::clamp(mean + sd * Gaussian(), mean - 3 * sd, mean + 3 * sd);
  }

  const LookalikeTrialsConfig& config_;
  OperatorSession session_;
  std::string tag_;
  std::map<std::string, perception::ActivityTrials>* out_;
  double pace_ = 1.0;
  Eigen::Vector3d station_ = Eigen::Vector3d::Zero();
  double facing_ = 0.0;
  Posture seat_ = {0.0, 0.0};  // the seat the operator sits on (crouch, bend)
};

}  // namespace

std::vector<perception::ActivityTrials> RecordLookalikeTrials(const twin::Cell& cell,
                                                              const LookalikeTrialsConfig& config) {
  if (!(config.model_trials == 0 || config.model_trials >= 3) || config.test_trials < 0 ||
      config.model_trials + config.test_trials < 1 || config.sessions < 1 ||
      !(config.lead_s >= 0) || !(config.tail_s >= 0)) {
    throw std::invalid_argument(
        "look-alike trials: model trials 0 or >= 3, test trials >= 0 (not both 0), sessions "
        ">= 1, lead and tail >= 0");
  }
  std::map<std::string, perception::ActivityTrials> by_name;
  for (const std::string_view name : kLookalikeModelled) by_name[std::string(name)];
  for (const std::string_view name : kLookalikeUnmodelled) by_name[std::string(name)];
  for (int s = 0; s < config.sessions; ++s) {
    LookalikeSession session(cell, config, config.seed + static_cast<std::uint64_t>(s), &by_name);
    for (int i = 0; i < config.model_trials + config.test_trials; ++i) session.Round(i);
  }
  std::vector<perception::ActivityTrials> out;
  for (auto& [name, trials] : by_name) {
    trials.activity = name;
    out.push_back(std::move(trials));
  }
  return out;
}

}  // namespace conchrc::app
