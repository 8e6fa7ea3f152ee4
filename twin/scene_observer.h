// The twin's motion-capture system: reads the true world poses of named bodies from mjData and
// passes them through perception::ScenePerception (noise, dropped samples), standing in for the
// paper's motion capture of the objects, boxes and robots.
//
// Model and data apart: the body names are resolved to ids once, against the mjModel; Observe
// reads an mjData of that model. Frames: world (x from Baxter towards the table, z up), metres;
// a body's pose is its frame's origin (mjData::xpos) and orientation (mjData::xquat, w x y z),
// e.g. the centre of an object's cylinder, a box's bottom-face centre, a robot's base link.
//
// Rate. A motion-capture system delivers frames at a fixed rate (the paper, Section V: eight
// OptiTrack Flex 13 cameras, a camera that runs at 120 frames per second), so Poll samples at k /
// rate_hz of simulated time (k = 0, 1, ...), each at the first physics step at or after its time
// (no interpolation: a frame is one instant; the jitter is under one step, 5 ms at the shipped
// cell's step, within the 8.3 ms between two frames at 120 Hz). After PhysicsLoop::Step / mj_step,
// xpos and xquat are those of the state before the integration, at data.time - timestep: Poll
// stamps the observation with that time.
//
// How to call it:
//   twin::SceneObserver observer(cell.model(), {"object_0", "faulty_box", "base_footprint"},
//                                config, seed, /*rate_hz=*/120);
//   ... after every physics step:
//   if (observer.Poll(*data)) { a new sample in observer.observations() }
//   ... or, sampling by hand after mj_forward (xpos and xquat current):
//   std::span<const perception::PoseObservation> seen = observer.Observe(*data, data->time);
//   observer.index("object_0") -> position of that body in `seen`.
#ifndef CONCHRC_TWIN_SCENE_OBSERVER_H_
#define CONCHRC_TWIN_SCENE_OBSERVER_H_

#include <mujoco/mujoco.h>

#include <cstdint>
#include <span>
#include <stdexcept>
#include <string>
#include <vector>

#include "perception/scene_perception.h"

namespace conchrc::twin {

// A body name the model does not have.
class UnknownBodyError : public std::invalid_argument {
 public:
  using std::invalid_argument::invalid_argument;
};

class SceneObserver {
 public:
  // Throws UnknownBodyError naming the first unknown body, and
  // perception::ScenePerceptionConfigError naming a bad config key, or "rate_hz" when the rate
  // is not finite, not > 0 or above the physics rate (1 / model.opt.timestep: Poll takes at
  // most one sample per physics step). Allocates.
  SceneObserver(const mjModel& model, std::vector<std::string> bodies,
                const perception::ScenePerceptionConfig& config, std::uint64_t seed,
                double rate_hz = kDefaultRateHz);

  // The frame rate of the paper's motion-capture cameras (OptiTrack Flex 13), Hz.
  static constexpr double kDefaultRateHz = 120.0;

  // The true poses of the bodies in `data` (kinematics computed), in the constructor's order.
  // Does not allocate after construction.
  std::span<const perception::Pose> TruePoses(const mjData& data);

  // One motion-capture sample at `time_s` (usually data.time). Does not allocate.
  std::span<const perception::PoseObservation> Observe(const mjData& data, double time_s);

  // After each physics step (see the file comment for the timing): takes the sample due in that
  // step, if any, and returns whether it did. A caller that skipped steps gets one sample, not
  // a burst of stale ones. Does not allocate.
  bool Poll(const mjData& data);

  // The latest observations (as returned by the last Observe or sample of Poll).
  std::span<const perception::PoseObservation> observations() const {
    return perception_.observations();
  }
  double rate_hz() const { return rate_hz_; }

  // Index of `body` in the poses, or -1.
  int index(const std::string& body) const;
  const std::vector<std::string>& bodies() const { return names_; }
  const perception::ScenePerception& perception() const { return perception_; }

 private:
  std::vector<std::string> names_;
  std::vector<int> ids_;
  std::vector<perception::Pose> truth_;
  perception::ScenePerception perception_;
  double rate_hz_;
  double timestep_;
  long long next_index_ = -1;  // the next sample is due at next_index_ / rate_hz_; -1: unset
};

}  // namespace conchrc::twin

#endif  // CONCHRC_TWIN_SCENE_OBSERVER_H_
