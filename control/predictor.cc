#include "control/predictor.h"

#include <algorithm>
#include <cmath>
#include <span>
#include <stdexcept>

#include "control/attachment.h"
#include "control/finger_contact.h"

namespace conchrc::control {
namespace {

// The state, by hand (no mj_getState in 2.2.2): time, qpos, qvel, act, ctrl, the mocap poses and
// the applied forces (gravity compensation), with the solver's warm start when `warm_start`;
// then mj_forward. `m` is the model of `to` (same sizes as the model of `from`).
void CopyPhysicsState(const mjModel& m, const mjData& from, mjData* to, bool warm_start) {
  to->time = from.time;
  mju_copy(to->qpos, from.qpos, m.nq);
  mju_copy(to->qvel, from.qvel, m.nv);
  mju_copy(to->act, from.act, m.na);
  mju_copy(to->ctrl, from.ctrl, m.nu);
  mju_copy(to->mocap_pos, from.mocap_pos, 3 * m.nmocap);
  mju_copy(to->mocap_quat, from.mocap_quat, 4 * m.nmocap);
  if (warm_start) mju_copy(to->qacc_warmstart, from.qacc_warmstart, m.nv);
  mju_copy(to->qfrc_applied, from.qfrc_applied, m.nv);
  mj_forward(&m, to);
}

}  // namespace

Predictor::Predictor(const mjModel& model, const mjData& data, PredictorConfig config,
                     std::shared_ptr<KinematicsScratch> scratch)
    : config_(std::move(config)), scratch_(std::move(scratch)) {
  if (!(config_.horizon > 0.0)) {
    throw ControllerConfigError("predictor: horizon must be > 0");
  }
  // the controllers' proportional tails (gain 20 1/s) need gain * period < 1
  for (const double period : {config_.kinematic_period, config_.gripper_period}) {
    if (!(period > 0.0 && period < 0.05)) {
      throw ControllerConfigError(
          "predictor: kinematic_period and gripper_period must be in (0, 0.05) s");
    }
  }
  servo_step_ = model.opt.timestep;
  // one inverse-kinematics scratch for every tier's arm controllers (and the twin's, if given)
  if (!scratch_ || !scratch_->Fits(model)) scratch_ = std::make_shared<KinematicsScratch>(model);
  // (the exact tier is made at the first Simulate: a model copy and an mjData of the cell are
  // tens of MB, and the planner's forecasts use the kinematic tiers only)

  // the kinematic tiers: one "physics step" per control tick, no dynamics
  MakeKinematicTier(model, data, config_.kinematic_period, &motion_);
  MakeKinematicTier(model, data, config_.gripper_period, &gripper_);
  const mjModel* m = motion_.model.get();
  free_qpos_.assign(static_cast<size_t>(m->nbody), -1);
  for (int b = 0; b < m->nbody; ++b) {
    const int j = m->body_jntadr[b];
    if (m->body_jntnum[b] == 1 && m->jnt_type[j] == mjJNT_FREE) {
      free_qpos_[static_cast<size_t>(b)] = m->jnt_qposadr[j];
    }
  }
  // the captures' sizes, so that capturing into them does not allocate
  for (PredictionStart* start : {&start_, &handover_}) {
    Capture(*m, *motion_.data, *motion_.manager, motion_.manager->knowledge(), start);
  }
}

void Predictor::MakeKinematicTier(const mjModel& model, const mjData& data, double period,
                                  Tier* tier) {
  MakeTier(model, data, period, period, /*kinematic=*/true, tier);
  mjModel* m = tier->model.get();
  mjData* d = tier->data.get();
  // ideal servos: no load, so every static offset is zero (qpos = reference at rest); qM from
  // the forward pass of MakeTier stays for the servos' feed-forward (ctrl is never used here)
  mju_zero(d->qfrc_bias, m->nv);
  mju_zero(d->qfrc_applied, m->nv);
  mju_zero(d->qfrc_constraint, m->nv);
  mju_zero(d->qvel, m->nv);
  tier->manager->Reset(*d);

  // what the plant moves: every servo group of the manager's controllers
  ExecutionManager& em = *tier->manager;
  const ExecutionConfig& ec = em.config();
  const Agent arms[3] = {Agent::kBaxterLeft, Agent::kBaxterRight, Agent::kYoubotArm};
  const ArmNames* names[3] = {&ec.names.baxter_left, &ec.names.baxter_right, &ec.names.youbot_arm};
  for (int i = 0; i < 3; ++i) {
    PlantGroup arm;
    arm.group = &em.arm(arms[i]).group();
    tier->plant.push_back(arm);
    PlantGroup fingers;
    const GripperController& gripper = em.gripper(arms[i]);
    fingers.group = &gripper.group();
    fingers.finger = true;
    fingers.closing_sign = names[i]->finger_closed < names[i]->finger_open ? -1.0 : 1.0;
    const std::span<const int> ids = gripper.finger_body_ids();
    if (ids.empty()) throw ControllerConfigError("predictor: a gripper without fingers");
    fingers.finger_bodies.assign(ids.begin(), ids.end());
    fingers.hand_body = m->body_parentid[ids[0]];
    if (tier == &motion_) {
      for (int f = 0; f < fingers.group->size(); ++f) {
        finger_dofs_.push_back(fingers.group->dof_address(f));
      }
    }
    tier->plant.push_back(std::move(fingers));
  }
  PlantGroup base;
  base.group = &em.base().group();
  tier->plant.push_back(base);
}

void Predictor::MakeTier(const mjModel& model, const mjData& data, double timestep,
                         double control_period, bool kinematic, Tier* tier) {
  tier->model.reset(mj_copyModel(nullptr, &model));
  if (!tier->model) throw std::runtime_error("predictor: out of memory copying the model");
  mjModel* m = tier->model.get();
  m->opt.timestep = timestep;
  // the constraint arrays (njmax rows: 3.6 of the cell's 3.75 MB of data, zeroed by
  // mj_makeData) are never used by a kinematic tier
  if (kinematic) m->njmax = 0;
  tier->data.reset(mj_makeData(m));
  if (!tier->data) throw std::runtime_error("predictor: out of memory making data");
  mjData* d = tier->data.get();
  CopyWelds(model, m);
  // a tier of its own timestep: the twin's warm start (accelerations of another step) is no guess.
  // A kinematic tier's forward pass solves no constraints (it has no rows for them; what it
  // keeps of the pass, qM, does not depend on them, and the forces are zeroed after it)
  const int disabled = m->opt.disableflags;
  if (kinematic) m->opt.disableflags |= mjDSBL_CONSTRAINT;
  CopyPhysicsState(*m, data, d, /*warm_start=*/false);
  m->opt.disableflags = disabled;
  ExecutionConfig execution = config_.execution;
  execution.youbot_grasp_failure = 0.0;  // the deterministic outcome; faults as probabilities
  execution.youbot_drop = 0.0;
  execution.baxter_grasp_failure = 0.0;
  tier->controllers = std::make_unique<ControllerManager>(*m, control_period);
  tier->manager = std::make_unique<ExecutionManager>(std::move(execution), m, *d,
                                                     tier->controllers.get(), &random_, scratch_);
}

void Predictor::CopyWelds(const mjModel& twin_model, mjModel* m) {
  // the welds (what is attached, and how) live in the model in 2.2.2
  mju_copy(m->eq_data, twin_model.eq_data, mjNEQDATA * m->neq);
  for (int i = 0; i < m->neq; ++i) m->eq_active[i] = twin_model.eq_active[i];
}

void Predictor::CopyState(const mjModel& twin_model, const mjData& twin_data) {
  mjModel* m = exact_.model.get();
  mjData* d = exact_.data.get();
  CopyWelds(twin_model, m);
  // the exact tier steps as the twin does: its warm start too
  CopyPhysicsState(*m, twin_data, d, /*warm_start=*/true);
}

void Predictor::Capture(const mjModel& twin_model, const mjData& twin_data,
                        const ExecutionManager& twin, const KnowledgeBase& knowledge,
                        PredictionStart* start) const {
  const mjModel& m = twin_model;
  start->qpos.assign(twin_data.qpos, twin_data.qpos + m.nq);
  start->mocap_pos.assign(twin_data.mocap_pos, twin_data.mocap_pos + 3 * m.nmocap);
  start->mocap_quat.assign(twin_data.mocap_quat, twin_data.mocap_quat + 4 * m.nmocap);
  start->finger_bias.resize(finger_dofs_.size());
  start->finger_applied.resize(finger_dofs_.size());
  start->finger_constraint.resize(finger_dofs_.size());
  for (std::size_t i = 0; i < finger_dofs_.size(); ++i) {
    const int dof = finger_dofs_[i];
    start->finger_bias[i] = twin_data.qfrc_bias[dof];
    start->finger_applied[i] = twin_data.qfrc_applied[dof];
    start->finger_constraint[i] = twin_data.qfrc_constraint[dof];
  }
  // the welds (what is attached, and how) live in the model in 2.2.2
  start->eq_data.assign(m.eq_data, m.eq_data + mjNEQDATA * m.neq);
  start->eq_active.assign(m.eq_active, m.eq_active + m.neq);
  start->holding = twin.holding_state();
  if (&start->knowledge != &knowledge) start->knowledge = knowledge;
  start->faults = FaultRates::Of(twin.config());
}

void Predictor::CopyKinematicState(const PredictionStart& start) {
  mjModel* m = k_->model.get();
  mjData* d = k_->data.get();
  std::copy(start.eq_data.begin(), start.eq_data.end(), m->eq_data);
  std::copy(start.eq_active.begin(), start.eq_active.end(), m->eq_active);
  // the configuration only, at rest, on the tier's own clock from zero (time is only ever used
  // relative to the action's start; the controllers' tick clock restarts when time goes back),
  // so that a prediction depends on the state it starts from, not on earlier predictions
  d->time = 0.0;
  std::copy(start.qpos.begin(), start.qpos.end(), d->qpos);
  mju_zero(d->qvel, m->nv);
  std::copy(start.mocap_pos.begin(), start.mocap_pos.end(), d->mocap_pos);
  std::copy(start.mocap_quat.begin(), start.mocap_quat.end(), d->mocap_quat);
  d->ncon = 0;
  mj_kinematics(m, d);
  mj_comPos(m, d);
  // the fingers' loads (a squeeze on a held object), so that the grippers' references come out
  // where the twin's are when Reset holds the present configuration (q_ref = q + offset)
  for (std::size_t i = 0; i < finger_dofs_.size(); ++i) {
    const int dof = finger_dofs_[i];
    d->qfrc_bias[dof] = start.finger_bias[i];
    d->qfrc_applied[dof] = start.finger_applied[i];
    d->qfrc_constraint[dof] = start.finger_constraint[i];
  }
}

bool Predictor::FingerBlocked(const PlantGroup& plant, int finger) const {
  const mjModel& m = *k_->model;
  const mjData& d = *k_->data;
  const int body = plant.finger_bodies[static_cast<size_t>(finger)];
  for (int c = 0; c < d.ncon; ++c) {
    const mjContact& contact = d.contact[c];
    if (contact.dist > 0.0) continue;  // within the margin only: not touching
    const int b1 = m.geom_bodyid[contact.geom1];
    const int b2 = m.geom_bodyid[contact.geom2];
    const bool on1 = IsInSubtree(m, b1, body);
    const bool on2 = IsInSubtree(m, b2, body);
    if (on1 == on2) continue;
    if (!IsInSubtree(m, on1 ? b2 : b1, plant.hand_body)) return true;
  }
  return false;
}

void Predictor::AdvanceFingers(const PlantGroup& plant, double dt, bool contacts) {
  const mjModel& m = *k_->model;
  mjData* d = k_->data.get();
  const ServoGroup& group = *plant.group;
  const int substeps = std::max(1, static_cast<int>(std::lround(dt / servo_step_)));
  const double h = dt / substeps;
  for (int i = 0; i < group.size(); ++i) {
    const int adr = group.qpos_address(i);
    const int dof = group.dof_address(i);
    const int act = group.actuator(i);
    // the finger's position servo on its own (the twin's actuator: force = kp ctrl - kp gear q -
    // kv gear qdot, through the gear, joint damping; mass from the joint-space inertia),
    // implicit in velocity, the joint range as a hard stop
    const double gear = m.actuator_gear[6 * act];
    const double kp = m.actuator_gainprm[mjNGAIN * act];
    const double stiffness = -m.actuator_biasprm[mjNBIAS * act + 1] * gear * gear;
    const double viscous =
        -m.actuator_biasprm[mjNBIAS * act + 2] * gear * gear + m.dof_damping[dof];
    const double mass = d->qM[m.dof_Madr[dof]];
    const double drive = gear * kp * d->ctrl[act];
    const double from = d->qpos[adr];
    double q = from, v = d->qvel[dof];
    // at rest and balanced, or squeezing outside a grasp: nothing moves
    const double force = drive - stiffness * q;
    if (v == 0.0 &&
        (std::abs(force) < 1e-9 * kp || (!contacts && force * plant.closing_sign > 0.0))) {
      continue;
    }
    const bool blocked = contacts && FingerBlocked(plant, i);
    for (int k = 0; k < substeps; ++k) {
      v = (mass * v + h * (drive - stiffness * q)) / (mass + h * viscous);
      q += h * v;
      if (m.jnt_limited[group.joint(i)]) {
        const double lo = m.jnt_range[2 * group.joint(i)], hi = m.jnt_range[2 * group.joint(i) + 1];
        if (q < lo || q > hi) {
          q = std::clamp(q, lo, hi);
          v = 0.0;
        }
      }
    }
    // a closing finger stops on what it touches; outside a grasp a finger never closes (one
    // squeezing a held object stays on it)
    if ((q - from) * plant.closing_sign > 0.0 && (!contacts || blocked)) {
      q = from;
      v = 0.0;
    }
    d->qpos[adr] = q;
    d->qvel[dof] = v;
  }
}

void Predictor::AdvanceKinematics(double dt, bool contacts) {
  const mjModel& m = *k_->model;
  mjData* d = k_->data.get();
  // the arm and base servos track their references exactly (their feed-forward makes them do
  // so in the twin); the fingers follow their servos
  for (const PlantGroup& plant : k_->plant) {
    if (plant.finger) {
      AdvanceFingers(plant, dt, contacts);
      continue;
    }
    const ServoGroup& group = *plant.group;
    const GroupVector& reference = group.reference();
    for (int i = 0; i < group.size(); ++i) {
      const int adr = group.qpos_address(i);
      d->qvel[group.dof_address(i)] = (reference[i] - d->qpos[adr]) / dt;
      d->qpos[adr] = reference[i];
    }
  }
  // held objects go with their holders (the weld's relative pose; one tick behind the holder)
  for (int i = 0; i < m.neq; ++i) {
    if (!m.eq_active[i] || m.eq_type[i] != mjEQ_WELD) continue;
    const int holder = m.eq_obj1id[i];
    const int object = m.eq_obj2id[i];
    if (holder < 0 || object < 0) continue;
    const int adr = free_qpos_[static_cast<size_t>(object)];
    if (adr < 0) continue;
    const mjtNum* eq = m.eq_data + mjNEQDATA * i;
    mjtNum offset[3];
    mju_rotVecMat(offset, eq + kWeldRelPos, d->xmat + 9 * holder);
    mju_add3(d->qpos + adr, d->xpos + 3 * holder, offset);
    mju_mulQuat(d->qpos + adr + 3, d->xquat + 4 * holder, eq + kWeldRelQuat);
  }
  if (contacts) {
    mj_kinematics(&m, d);
    mj_collision(&m, d);
  }
}

double Predictor::FaultProbability(Agent agent, const ActionRequest& request,
                                   const FaultRates& faults, const ExecutionManager& holding) {
  if (agent == Agent::kYoubotArm && request.kind == ActionKind::kGrasp) {
    return faults.youbot_grasp_failure;
  }
  if (agent == Agent::kBaxterRight && request.kind == ActionKind::kGrasp) {
    return faults.baxter_grasp_failure;
  }
  if (agent == Agent::kYoubotBase && request.kind == ActionKind::kMoveTo &&
      holding.held_object(Agent::kYoubotArm) >= 0) {
    return faults.youbot_drop;
  }
  return 0.0;
}

bool Predictor::TakeAcknowledgement(ExecutionManager* manager, Agent agent,
                                    Prediction* prediction) {
  Acknowledgement ack;
  while (manager->PollAcknowledgement(&ack)) {
    if (ack.agent != agent) continue;
    prediction->finished = true;
    prediction->result = ack.result;
    prediction->reason = ack.reason;
    prediction->duration = ack.duration;
    return true;
  }
  return false;
}

void Predictor::Finalise(double fault_probability, double elapsed, Prediction* prediction) {
  if (!prediction->finished) {
    prediction->reason = FailReason::kTimedOut;
    prediction->duration = elapsed;
  }
  const double success = prediction->finished && prediction->result == ActionResult::kDone;
  prediction->success_probability = success * (1.0 - fault_probability);
}

void Predictor::BeginKinematic(Tier* tier, const PredictionStart& start) {
  k_ = tier;
  CopyKinematicState(start);
  ExecutionManager& manager = *k_->manager;
  manager.knowledge() = start.knowledge;
  manager.SetHoldingState(start.holding);
  manager.Reset(*k_->data);
  mjData* d = k_->data.get();
  for (const int dof : finger_dofs_) {
    d->qfrc_bias[dof] = d->qfrc_applied[dof] = d->qfrc_constraint[dof] = 0.0;
  }
}

Prediction Predictor::RunKinematic(Agent agent, const ActionRequest& request,
                                   const FaultRates& faults) {
  Prediction prediction;
  ExecutionManager& manager = *k_->manager;
  const double fault_probability = FaultProbability(agent, request, faults, manager);
  const mjModel* m = k_->model.get();
  mjData* d = k_->data.get();
  if (!manager.Start(agent, request, d->time)) return prediction;
  prediction.accepted = true;
  // contacts matter to a grasp only (fingers stop on the object; both must touch it)
  const bool contacts = request.kind == ActionKind::kGrasp;
  if (contacts) mj_collision(m, d);
  const double dt = m->opt.timestep;
  const double start = d->time;
  const auto ticks = static_cast<long long>(std::ceil(config_.horizon / dt));
  for (long long i = 0; i < ticks; ++i) {
    if (cancel_ && cancel_->load(std::memory_order_relaxed)) break;
    k_->controllers->UpdateIfDue(*m, d);
    ++prediction.steps;
    if (TakeAcknowledgement(&manager, agent, &prediction)) break;
    AdvanceKinematics(dt, contacts);
    d->time += dt;
  }
  Finalise(fault_probability, d->time - start, &prediction);
  return prediction;
}

Predictor::Tier* Predictor::KinematicTierFor(const ActionRequest& request) {
  // gripper actions are short: the fine tier keeps their quantisation small
  const bool gripper = request.kind == ActionKind::kGrasp || request.kind == ActionKind::kUngrasp;
  return gripper ? &gripper_ : &motion_;
}

Prediction Predictor::Predict(const mjModel& twin_model, const mjData& twin_data,
                              const ExecutionManager& twin, Agent agent,
                              const ActionRequest& request, const KnowledgeBase* knowledge) {
  Capture(twin_model, twin_data, twin, knowledge ? *knowledge : twin.knowledge(), &start_);
  BeginKinematic(KinematicTierFor(request), start_);
  return RunKinematic(agent, request, start_.faults);
}

std::size_t Predictor::PredictSequence(const mjModel& twin_model, const mjData& twin_data,
                                       const ExecutionManager& twin,
                                       std::span<const PlannedAction> actions,
                                       std::span<Prediction> out, const KnowledgeBase* knowledge) {
  Capture(twin_model, twin_data, twin, knowledge ? *knowledge : twin.knowledge(), &start_);
  return PredictSequence(start_, actions, out);
}

std::size_t Predictor::PredictSequence(const PredictionStart& start,
                                       std::span<const PlannedAction> actions,
                                       std::span<Prediction> out) {
  const std::size_t count = std::min(actions.size(), out.size());
  Tier* previous = nullptr;
  for (std::size_t i = 0; i < count; ++i) {
    const PlannedAction& action = actions[i];
    Tier* tier = KinematicTierFor(action.request);
    if (previous == nullptr) {
      BeginKinematic(tier, start);
    } else if (tier != previous) {
      // the other tier takes over the predicted world: configuration, welds, what is held
      Capture(*previous->model, *previous->data, *previous->manager, previous->manager->knowledge(),
              &handover_);
      BeginKinematic(tier, handover_);
    }
    // (same tier: the manager goes on from where its last action left it, as the twin's does;
    // restarting its controllers there shortened a youBot approach after a drive by a third)
    out[i] = RunKinematic(action.agent, action.request, start.faults);
    previous = tier;
    if (!out[i].accepted || out[i].result != ActionResult::kDone) return i + 1;
  }
  return count;
}

Prediction Predictor::Simulate(const mjModel& twin_model, const mjData& twin_data,
                               const ExecutionManager& twin, Agent agent,
                               const ActionRequest& request) {
  Prediction prediction;
  if (!exact_.model) {
    MakeTier(twin_model, twin_data, twin_model.opt.timestep, config_.control_period,
             /*kinematic=*/false, &exact_);
  }
  CopyState(twin_model, twin_data);
  ExecutionManager& manager = *exact_.manager;
  manager.knowledge() = twin.knowledge();
  manager.CopyHoldingFrom(twin);
  const double fault_probability =
      FaultProbability(agent, request, FaultRates::Of(twin.config()), twin);
  manager.Reset(*exact_.data);
  const mjModel* m = exact_.model.get();
  mjData* d = exact_.data.get();
  if (!manager.Start(agent, request, d->time)) return prediction;
  prediction.accepted = true;
  const double start = d->time;
  const double end = start + config_.horizon;
  while (d->time < end) {
    // the twin's physics step (twin/physics_loop.cc): gravity compensation, controllers
    mj_step1(m, d);
    for (const int dof : config_.gravity_compensated_dofs) d->qfrc_applied[dof] = d->qfrc_bias[dof];
    exact_.controllers->UpdateIfDue(*m, d);
    mj_step2(m, d);
    ++prediction.steps;
    if (TakeAcknowledgement(&manager, agent, &prediction)) break;
  }
  Finalise(fault_probability, d->time - start, &prediction);
  return prediction;
}

}  // namespace conchrc::control
