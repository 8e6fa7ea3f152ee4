// The twin as the scenario's backend (scenario_loop.h): MuJoCo's physics loop on simulated time
// (one Step is one physics step; the planners plan every control period), the inspection camera
// rendered off-screen from the twin's state, and the simulated operator.
#ifndef CONCHRC_APP_SCENARIO_TWIN_BACKEND_H_
#define CONCHRC_APP_SCENARIO_TWIN_BACKEND_H_

#include <memory>
#include <string>

#include "app/scenario/scenario_loop.h"
#include "twin/egl_context.h"
#include "twin/offscreen_renderer.h"
#include "twin/physics_loop.h"

namespace conchrc::app {

// twin::PhysicsLoop behind ScenarioLoop. Keeps a reference to `loop`.
class TwinLoop final : public ScenarioLoop {
 public:
  // `control_period` [s]: the planners' period, rounded to whole physics steps (at least one).
  TwinLoop(twin::PhysicsLoop& loop, double control_period);
  const twin::Cell& cell() const override { return loop_.cell(); }
  const mjModel& model() const override { return loop_.model(); }
  mjModel* mutable_model() override { return loop_.mutable_model(); }
  mjData* data() override { return loop_.data(); }
  control::ControllerManager& controllers() override { return loop_.controllers(); }
  double time() const override { return loop_.time(); }
  long long steps() const override { return loop_.steps(); }
  LoopStatus Step() override;
  bool plan_due() const override { return loop_.steps() % decimation_ == 0; }
  std::string status_text() const override;
  twin::PhysicsLoop& physics() { return loop_; }

 private:
  twin::PhysicsLoop& loop_;
  long long decimation_ = 1;
};

// Renders the twin's state (the loop's model and data) through an off-screen renderer made at
// the first view, with a buffer of the views' size. Keeps a reference to `loop`.
class TwinCamera final : public CameraSource {
 public:
  explicit TwinCamera(twin::PhysicsLoop& loop) : loop_(loop) {}
  ~TwinCamera() override;
  twin::Frame View(const std::string& camera, int width, int height) override;

 private:
  twin::PhysicsLoop& loop_;
  std::unique_ptr<twin::EglContext> context_;
  std::unique_ptr<twin::OffscreenRenderer> renderer_;
};

// The simulated operator (simulated_operator.h) over the twin's loop.
OperatorFactory SimulatedOperatorFactory();

// The whole twin backend of one run: its physics loop from `cell`, the loop, camera and
// operator above. Non-movable (the parts refer to each other).
class TwinBackend {
 public:
  TwinBackend(const twin::Cell& cell, double control_period);
  TwinBackend(const TwinBackend&) = delete;
  TwinBackend& operator=(const TwinBackend&) = delete;
  ScenarioBackend backend() { return {loop_, camera_, SimulatedOperatorFactory()}; }

 private:
  twin::PhysicsLoop physics_;
  TwinLoop loop_;
  TwinCamera camera_;
};

}  // namespace conchrc::app

#endif  // CONCHRC_APP_SCENARIO_TWIN_BACKEND_H_
