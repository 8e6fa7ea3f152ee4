// The robots' execution layer of the twin: control::ExecutionManager behind RobotAgents, with
// the cell's knowledge base (object, box, hand-over and inspection poses) filled in, the poses a
// motion-capture system tracks coming from scene perception (SceneFeed).
#ifndef CONCHRC_APP_SCENARIO_EXECUTION_ADAPTER_H_
#define CONCHRC_APP_SCENARIO_EXECUTION_ADAPTER_H_

#include <mujoco/mujoco.h>

#include <cstdint>
#include <memory>
#include <nlohmann/json.hpp>
#include <random>
#include <string>
#include <vector>

#include "app/scenario/robot_agents.h"
#include "app/scenario/scenario_config.h"
#include "app/scenario/scenario_loop.h"
#include "control/execution_manager.h"
#include "control/knowledge.h"
#include "perception/static_pose_filter.h"
#include "twin/cell.h"
#include "twin/scene_observer.h"

namespace conchrc::app {

// Scene perception for the robots' knowledge base: the twin's stand-in for the paper's
// motion-capture system (Section V). A twin::SceneObserver tracks the cell's objects (bodies
// object_0, object_1, ...) and the boxes (the bodies carrying the knowledge base's box drop
// sites) with the scenario's scene.position_noise, orientation_noise and dropout, sampled at
// scene.rate on simulated time. The robots' actions are grounded in the latest observations,
// never in the simulation's exact state: an object's centre and heading (yaw of its observed x
// axis) and each box's drop point (the drop site's offset from the observed box position,
// turned by the box's observed heading: a box stands on the floor). Each pose is the average of
// its last n fresh samples while it stands still (perception::StaticPoseFilter, gated at
// perception::NoiseGate of scene.position_noise: a larger jump is a move and restarts the
// average), n = (position_noise / 0.5 mm)^2 (the precision the execution layer tolerates; 1 at
// the default 0.5 mm: no averaging), at most scene.average seconds of samples.
//
// Staleness. An observation is usable while it is at most scene.max_age old. A dropped sample
// keeps the last observation (the knowledge base then holds a pose up to max_age old, as a real
// tracker's last-known pose would); a pose never observed, or older than max_age, grounds
// nothing: the action waits for a fresh sample (ExecutionAgents, up to scene.max_wait) and then
// fails with a reason naming the pose and its age.
//
// Not tracked: the youBot's base (the execution manager reads it from the state it controls),
// the operator's hand (the operator model's own), and the fixed places of the cell layout
// (inspection, hand-over and hand-back points).
class SceneFeed {
 public:
  // Throws twin::ConfigError naming scene.max_age when it is shorter than one sample period
  // (every pose would be stale between samples), and std::invalid_argument (from the observer)
  // for a rate above the physics rate or a missing box body. `seed`: the run's scene stream.
  // Allocates.
  SceneFeed(const mjModel& model, const ScenarioConfig& config, std::uint64_t seed);

  // After each physics step: the motion-capture frame due in that step, if any (returns
  // whether one was taken). Does not allocate.
  bool Poll(const mjData& data);

  // "" when every pose `request` is grounded in (its object, for an approach of or a move to an
  // object; the box, for a box target) was observed at most max_age before `now`; otherwise
  // which pose and why ("object_1 never observed", "faulty_box last observed 0.31 s ago ...").
  std::string Stale(const control::ActionRequest& request, double now) const;

  // Writes the latest observations into `knowledge` (every object and box observed so far; the
  // others keep what the knowledge base had), e.g. for a forecast. Records nothing.
  void WriteObservations(control::KnowledgeBase* knowledge) const;
  // WriteObservations, then, for the poses `request` uses, records the grounding error against
  // the true poses in `truth` (the summary's statistics).
  void Ground(const control::ActionRequest& request, const mjData& truth,
              control::KnowledgeBase* knowledge);

  // Facts for the run's event log: samples and dropped samples (over all tracked poses), poses
  // grounded, their position error against the truth (rms, max; m), actions that waited for the
  // scene and those that failed waiting.
  nlohmann::json Summary() const;
  void CountWait(bool failed) { failed ? ++wait_failures_ : ++waits_; }

  const twin::SceneObserver& observer() const { return observer_; }
  double max_age() const { return max_age_; }
  double max_wait() const { return max_wait_; }
  int object_count() const { return objects_; }

 private:
  struct Box {
    int index = -1;                                  // in the observer's poses
    Eigen::Vector3d drop = Eigen::Vector3d::Zero();  // the drop site in the box's frame [m]
    Eigen::Vector3d control::KnowledgeBase::*slot = nullptr;
  };
  static std::vector<std::string> Bodies(const mjModel& model, int* objects,
                                         std::vector<Box>* boxes);
  std::string StaleAt(int index, double now) const;
  const Box* BoxFor(control::Target target) const;

  int objects_ = 0;
  std::vector<Box> boxes_;  // faulty, non-faulty
  twin::SceneObserver observer_;
  // the observations averaged while a pose stands still: what the knowledge base is given
  perception::StaticPoseFilter filter_;
  double max_age_, max_wait_;
  long long groundings_ = 0, waits_ = 0, wait_failures_ = 0;
  double squared_error_ = 0.0, max_error_ = 0.0;
};

// Registers the robots' controllers in `loop` and returns the agents. Fault draws come from
// `faults` (kept by reference); actions are grounded through `scene` (kept by reference; the
// caller polls it after every physics step). The agents' PopAck, polled every physics step, also
// starts the actions that wait for the scene, or fails them after scene.max_wait.
std::unique_ptr<RobotAgents> MakeRobotAgents(ScenarioLoop& loop, const ScenarioConfig& config,
                                             std::mt19937_64& faults, SceneFeed& scene);

}  // namespace conchrc::app

#endif  // CONCHRC_APP_SCENARIO_EXECUTION_ADAPTER_H_
