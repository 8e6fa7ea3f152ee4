// What the scenario's run loop (scenario_run.cc) runs on: the loop's clock and stepping, the
// camera the inspection looks through, and the operator agent. Two backends implement them:
//  - the twin (twin_backend.h): MuJoCo's physics steps on simulated time, the inspection camera
//    is rendered from the twin's state, the operator is the simulated one (its body a controller
//    in the loop);
//  - the real cell over ROS (app/bridge_backend.h, `conchrc bridge`): one cycle is one control
//    period on the robots' clock, the mjData mirrors the measured states (control/
//    mirror_hardware.h), the image comes from the robots' camera, the operator is a person
//    (or serve-ros) following published instructions.
// The planners, the task planner, the execution manager and perception run unchanged over
// either: nothing above these interfaces knows which backend runs.
#ifndef CONCHRC_APP_SCENARIO_SCENARIO_LOOP_H_
#define CONCHRC_APP_SCENARIO_SCENARIO_LOOP_H_

#include <mujoco/mujoco.h>

#include <cstdint>
#include <functional>
#include <memory>
#include <random>
#include <string>

#include "app/scenario/operator_agent.h"
#include "app/scenario/scenario_config.h"
#include "control/controller_manager.h"
#include "twin/cell.h"
#include "twin/offscreen_renderer.h"

namespace conchrc::app {

enum class LoopStatus {
  kOk,      // one step done: the scenario senses, polls and (when due) plans
  kPaused,  // the robots are held (the watchdog: no fresh states, or not yet confirmed): the
            // controllers did not run and the planners pause until it clears
  kFailed   // the loop cannot go on (failure() says why): the run ends as stalled
};

class ScenarioLoop {
 public:
  virtual ~ScenarioLoop() = default;
  // The cell the run is about (objects, labels, places).
  virtual const twin::Cell& cell() const = 0;
  // The model and data the controllers run on (the twin's own copy, or the mirror's): grasps
  // switch welds in the mutable model. Kinematics current after each Step.
  virtual const mjModel& model() const = 0;
  virtual mjModel* mutable_model() = 0;
  virtual mjData* data() = 0;
  virtual control::ControllerManager& controllers() = 0;
  // [s] the run's clock (data()->time): simulated time, or the robots' time since the start.
  virtual double time() const = 0;
  virtual long long steps() const = 0;
  // One step: a physics step of the twin, or a control period of the real robots.
  virtual LoopStatus Step() = 0;
  // Whether the planners plan after the present step (at the control rate).
  virtual bool plan_due() const = 0;
  // Why the last Step failed or paused ("" otherwise), for the log.
  virtual std::string status_text() const = 0;
  // Where the loop's own events go (the run's log; the run adds the time). The twin has none;
  // the real cell's are the watchdog's trips and the divergence monitor's reports.
  virtual void AttachEvents(EventFn /*event*/) {}
  // The loop's facts for the log at the end of the run (a `loop` event), null for none.
  virtual nlohmann::json Summary() const { return nullptr; }
  // Whether the simulator's forecasts run on a worker thread while the loop steps on (the real
  // robots' commands must go out every period), the planners deferring what needs them; the
  // twin's loop waits for them (simulated time stands still meanwhile).
  virtual bool forecasts_in_background() const { return false; }
};

// One view of the inspection camera `camera` at width x height: the colour image (BGR) and the
// depth (m, CV_32F, for the presented object's mask). Called at a settled view, inside the
// control tick. An empty bgr means no image could be had (the view is skipped).
class CameraSource {
 public:
  virtual ~CameraSource() = default;
  // Whether View can give the present settled view's image now. False: it is not there yet (a
  // real camera's image stamped at or after the view, over the network); the arm holds the view
  // and Ready is asked again at the next control tick, so that waiting for it does not hold the
  // control cycle up. A rendered camera is always ready.
  virtual bool Ready() { return true; }
  virtual twin::Frame View(const std::string& camera, int width, int height) = 0;
};

// What an operator agent is made with: the scenario, its random streams (kept by reference:
// they outlive the agent), the event log and the finish callback.
struct OperatorContext {
  const ScenarioConfig& config;
  std::mt19937_64& body;       // the simulated body's draws and deviations
  std::mt19937_64& judgement;  // the operator's own calls on na objects
  std::uint64_t watch_seed;    // the simulated watch's noise
  EventFn event;
  OperatorFinishFn finish;
};

// Makes the operator agent over `loop` (called once, before the robots' controllers are
// registered: the simulated body is the first controller after the loop's own).
using OperatorFactory =
    std::function<std::unique_ptr<OperatorAgent>(ScenarioLoop& loop, const OperatorContext&)>;

struct ScenarioBackend {
  ScenarioLoop& loop;
  CameraSource& camera;
  OperatorFactory make_operator;
};

}  // namespace conchrc::app

#endif  // CONCHRC_APP_SCENARIO_SCENARIO_LOOP_H_
