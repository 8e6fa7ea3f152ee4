#include "app/scenario/twin_backend.h"

#include <algorithm>
#include <cmath>

#include "app/scenario/simulated_operator.h"

namespace conchrc::app {

TwinLoop::TwinLoop(twin::PhysicsLoop& loop, double control_period)
    : loop_(loop),
      decimation_(std::max(
          1L, static_cast<long>(std::lround(control_period / loop.model().opt.timestep)))) {}

LoopStatus TwinLoop::Step() { return loop_.Step() ? LoopStatus::kOk : LoopStatus::kFailed; }

std::string TwinLoop::status_text() const {
  return loop_.warnings().empty() ? std::string() : "MuJoCo warning: " + loop_.warnings();
}

TwinCamera::~TwinCamera() = default;

// Runs inside the physics step (the execution manager's tick, after mj_step1): the kinematics
// the renderer draws are current, no mj_forward needed.
twin::Frame TwinCamera::View(const std::string& camera, int width, int height) {
  if (!renderer_) {
    context_ = std::make_unique<twin::EglContext>();
    // a buffer of the views' size: the model's is sized for videos (49 MB at 1280x960); the
    // cell's model with its full texture images (twin/render_model.h)
    renderer_ = std::make_unique<twin::OffscreenRenderer>(*context_, loop_.cell().render_model(),
                                                          width, height);
  } else if (!context_->IsCurrent()) {
    context_->MakeCurrent();  // an observer's renderer may have its own context current
  }
  return renderer_->Render(loop_.data(), camera, width, height, /*with_depth=*/true);
}

OperatorFactory SimulatedOperatorFactory() {
  return [](ScenarioLoop& loop, const OperatorContext& context) -> std::unique_ptr<OperatorAgent> {
    return std::make_unique<SimulatedOperator>(loop, context.config, context.body,
                                               context.judgement, context.watch_seed, context.event,
                                               context.finish);
  };
}

TwinBackend::TwinBackend(const twin::Cell& cell, double control_period)
    : physics_(cell, control_period), loop_(physics_, control_period), camera_(physics_) {}

}  // namespace conchrc::app
