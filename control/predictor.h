// The paper's Simulator: predicts the duration and success of an action an agent could take
// next, from the twin's present state, without disturbing the twin.
//
// Two tiers:
//  - Simulate: the full closed loop (the same ExecutionManager and controllers, physics and
//    contacts) on the predictor's own mjModel copy (mj_copyModel: MuJoCo 2.2.2 keeps the weld
//    switches eq_active/eq_data in the model) and mjData copy (qpos, qvel, act, ctrl, mocap,
//    time, qacc_warmstart copied by hand: 2.2.2 has no mj_getState), no rendering, stepping
//    until the action is acknowledged or the horizon passes. Faults are not injected; the
//    configured fault probability is reported beside the deterministic outcome.
//  - Estimate: a kinematic estimate from the action's motions under the velocity limits (path
//    length over the limit) divided by the controllers' efficiency measured by Simulate
//    (Calibrate), plus the fixed per-action overheads (gripper travel, settling, views). Cheap
//    (no physics), for planners that ask often.
// Neither touches the twin's model or data. Not thread-safe (one predictor per thread).
#ifndef CONCHRC_CONTROL_PREDICTOR_H_
#define CONCHRC_CONTROL_PREDICTOR_H_

#include <mujoco/mujoco.h>

#include <memory>
#include <random>
#include <vector>

#include "control/controller_manager.h"
#include "control/execution_manager.h"

namespace conchrc::control {

struct PredictorConfig {
  // The twin's control period (s) and the dofs whose gravity load it cancels (the physics loop
  // does qfrc_applied = qfrc_bias on them every step).
  double control_period = 0.01;
  std::vector<int> gravity_compensated_dofs;
  // Prediction horizon, simulated s, > 0.
  double horizon = 90.0;
  // The manager's configuration (names, geometry); its fault probabilities are ignored.
  ExecutionConfig execution;
};

struct Prediction {
  bool accepted = false;  // the request was valid for the agent
  bool finished = false;  // acknowledged within the horizon
  ActionResult result = ActionResult::kFailed;
  FailReason reason = FailReason::kNone;
  double duration = 0.0;             // simulated s (the horizon if not finished)
  double success_probability = 0.0;  // 0 or 1 times (1 - the fault probability of the action)
  long long steps = 0;               // physics steps simulated
};

class Predictor {
 public:
  // Copies `model` (the twin's: same layout) and makes the predictor's data and controllers.
  Predictor(const mjModel& model, const mjData& data, PredictorConfig config);
  Predictor(const Predictor&) = delete;
  Predictor& operator=(const Predictor&) = delete;

  // Full closed-loop prediction of `request` on `agent` from the twin's state (`twin_model` for
  // the welds, `twin_data`, and what `twin` holds and knows). Other agents hold still.
  Prediction Simulate(const mjModel& twin_model, const mjData& twin_data,
                      const ExecutionManager& twin, Agent agent, const ActionRequest& request);

  const mjModel& model() const { return *model_; }

 private:
  struct ModelDeleter {
    void operator()(mjModel* m) const { mj_deleteModel(m); }
  };
  struct DataDeleter {
    void operator()(mjData* d) const { mj_deleteData(d); }
  };
  void CopyState(const mjModel& twin_model, const mjData& twin_data);
  double FaultProbability(Agent agent, const ActionRequest& request,
                          const ExecutionManager& twin) const;

  PredictorConfig config_;
  std::unique_ptr<mjModel, ModelDeleter> model_;
  std::unique_ptr<mjData, DataDeleter> data_;
  std::mt19937_64 random_{0};
  std::unique_ptr<ControllerManager> controllers_;
  std::unique_ptr<ExecutionManager> manager_;
};

}  // namespace conchrc::control

#endif  // CONCHRC_CONTROL_PREDICTOR_H_
