#include "control/predictor.h"

#include <stdexcept>

namespace conchrc::control {

Predictor::Predictor(const mjModel& model, const mjData& data, PredictorConfig config)
    : config_(std::move(config)) {
  if (!(config_.horizon > 0.0)) {
    throw ControllerConfigError("predictor: horizon must be > 0");
  }
  model_.reset(mj_copyModel(nullptr, &model));
  data_.reset(mj_makeData(model_.get()));
  if (!model_ || !data_) throw std::runtime_error("predictor: out of memory copying the model");
  CopyState(model, data);
  ExecutionConfig execution = config_.execution;
  execution.youbot_grasp_failure = 0.0;  // the deterministic outcome; faults as probabilities
  execution.youbot_drop = 0.0;
  controllers_ = std::make_unique<ControllerManager>(*model_, config_.control_period);
  manager_ = std::make_unique<ExecutionManager>(std::move(execution), model_.get(), *data_,
                                                controllers_.get(), &random_);
}

void Predictor::CopyState(const mjModel& twin_model, const mjData& twin_data) {
  mjModel* m = model_.get();
  mjData* d = data_.get();
  // the welds (what is attached, and how) live in the model in 2.2.2
  mju_copy(m->eq_data, twin_model.eq_data, mjNEQDATA * m->neq);
  for (int i = 0; i < m->neq; ++i) m->eq_active[i] = twin_model.eq_active[i];
  // the state, by hand (no mj_getState in 2.2.2)
  d->time = twin_data.time;
  mju_copy(d->qpos, twin_data.qpos, m->nq);
  mju_copy(d->qvel, twin_data.qvel, m->nv);
  mju_copy(d->act, twin_data.act, m->na);
  mju_copy(d->ctrl, twin_data.ctrl, m->nu);
  mju_copy(d->mocap_pos, twin_data.mocap_pos, 3 * m->nmocap);
  mju_copy(d->mocap_quat, twin_data.mocap_quat, 4 * m->nmocap);
  mju_copy(d->qacc_warmstart, twin_data.qacc_warmstart, m->nv);
  mju_copy(d->qfrc_applied, twin_data.qfrc_applied, m->nv);
  mj_forward(m, d);
}

double Predictor::FaultProbability(Agent agent, const ActionRequest& request,
                                   const ExecutionManager& twin) const {
  const ExecutionConfig& c = twin.config();
  if (agent == Agent::kYoubotArm && request.kind == ActionKind::kGrasp) {
    return c.youbot_grasp_failure;
  }
  if (agent == Agent::kYoubotBase && request.kind == ActionKind::kMoveTo &&
      twin.held_object(Agent::kYoubotArm) >= 0) {
    return c.youbot_drop;
  }
  return 0.0;
}

Prediction Predictor::Simulate(const mjModel& twin_model, const mjData& twin_data,
                               const ExecutionManager& twin, Agent agent,
                               const ActionRequest& request) {
  Prediction prediction;
  CopyState(twin_model, twin_data);
  manager_->knowledge() = twin.knowledge();
  manager_->CopyHoldingFrom(twin);
  manager_->Reset(*data_);
  mjModel* m = model_.get();
  mjData* d = data_.get();
  if (!manager_->Start(agent, request, d->time)) return prediction;
  prediction.accepted = true;
  const double start = d->time;
  const double end = start + config_.horizon;
  Acknowledgement ack;
  while (d->time < end) {
    // the twin's physics step (twin/physics_loop.cc): gravity compensation, controllers
    mj_step1(m, d);
    for (const int dof : config_.gravity_compensated_dofs) d->qfrc_applied[dof] = d->qfrc_bias[dof];
    controllers_->UpdateIfDue(*m, d);
    mj_step2(m, d);
    ++prediction.steps;
    bool found = false;
    while (manager_->PollAcknowledgement(&ack)) {
      if (ack.agent == agent) found = true;
      if (found) break;
    }
    if (found) {
      prediction.finished = true;
      prediction.result = ack.result;
      prediction.reason = ack.reason;
      prediction.duration = ack.duration;
      break;
    }
  }
  if (!prediction.finished) {
    prediction.reason = FailReason::kTimedOut;
    prediction.duration = d->time - start;
  }
  const double success = prediction.finished && prediction.result == ActionResult::kDone;
  prediction.success_probability = success * (1.0 - FaultProbability(agent, request, twin));
  return prediction;
}

}  // namespace conchrc::control
