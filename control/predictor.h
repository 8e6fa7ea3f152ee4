// The paper's Simulator: predicts the duration and success of an action an agent could take
// next, from the twin's present state, without disturbing the twin.
//
// Two tiers, both running the SAME ExecutionManager grounding and the same controllers
// (resolved_rate, base_controller, gripper_controller: velocity limits, ramps, tolerances,
// stall detection) as the twin, each on its own mjModel copy (mj_copyModel: MuJoCo 2.2.2 keeps
// the weld switches eq_active/eq_data in the model) and its own mjData; neither touches the
// twin's model or data.
//  - Predict (fast, kinematic): no dynamics. Every control period (kinematic_period 0.04 s for
//    motions, 4x the twin's; gripper_period 0.01 s for grasp and ungrasp) the controllers run
//    on mj_kinematics/mj_comPos and the arm and base joints are put where their servos are
//    commanded (qpos = the servo reference, qvel = its rate: the twin's servos track with
//    feed-forward, so ideal tracking is close; no gravity sag, so the static offsets are zero).
//    The fingers, whose servo lag is a large part of a 0.5 s gripper action, are integrated as
//    1-dof servos (the model's kp, kv, damping, inertia) at the twin's timestep. Welded (held)
//    objects follow their holder kinematically. Contacts are skipped except during a grasp,
//    when mj_collision runs every tick: a closing finger stops where it touches something
//    outside its hand, and the grasp check counts the fingers really touching the object, as
//    in the twin. Outside a grasp a finger never closes (one squeezing a held object stays).
//    Unreachable targets fail as in the twin (inverse kinematics misses, the Cartesian law
//    stalls at a joint limit or singularity: stall_time without progress).
//  - Simulate (exact, slow): the full closed loop (physics, contacts, gravity compensation) at
//    the twin's timestep, qpos, qvel, act, ctrl, mocap, time and qacc_warmstart copied by hand
//    (2.2.2 has no mj_getState), stepping until the action is acknowledged or the horizon
//    passes. For validation of Predict and where contacts matter beyond the grasp.
// Both start the action NOW on an idle agent from the present configuration (a running action
// of the twin is not continued); the other agents hold still. Faults are not injected; the
// configured fault probability of the action is reported beside the deterministic outcome.
//
// Calling it (e.g. from the planner's cost hook), between twin steps, on the thread that owns
// the twin:
//   Predictor predictor(*loop.mutable_model(), *loop.data(), config);   // once
//   Prediction p = predictor.Predict(*twin_model, *twin_data, twin_manager, agent, request);
//   cost = p.duration;  usable = p.accepted && p.success_probability > 0;
// Not thread-safe (one predictor per thread). Predict does not allocate (tested); neither tier
// makes an mjData per call. Cost: about 6.4 us of CPU per Predict tick (mj_kinematics +
// mj_comPos of the whole cell dominate), so an 18 s behaviour takes about 3 ms of CPU
// (docs/benchmarks.md, Predictive simulator).
#ifndef CONCHRC_CONTROL_PREDICTOR_H_
#define CONCHRC_CONTROL_PREDICTOR_H_

#include <mujoco/mujoco.h>

#include <atomic>
#include <memory>
#include <random>
#include <span>
#include <vector>

#include "control/controller_manager.h"
#include "control/execution_manager.h"
#include "control/knowledge.h"
#include "control/mujoco_ptr.h"

namespace conchrc::control {

struct PredictorConfig {
  // The twin's control period (s) and the dofs whose gravity load it cancels (the physics loop
  // does qfrc_applied = qfrc_bias on them every step). Used by Simulate.
  double control_period = 0.01;
  std::vector<int> gravity_compensated_dofs;
  // Control periods of Predict, s, > 0 and < 1 / (the controllers' gain 20), so the
  // proportional tails stay stable: for motions, and for the short gripper actions (grasp,
  // ungrasp). Coarser is faster; durations are quantised to them.
  double kinematic_period = 0.04;
  double gripper_period = 0.01;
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
  long long steps = 0;               // physics steps (Simulate) or control ticks (Predict)
};

// One step of a plan to predict: an agent and its request.
struct PlannedAction {
  Agent agent = Agent::kBaxterRight;
  ActionRequest request;
};

// The configured fault probabilities a prediction reports beside its deterministic outcome
// (ExecutionConfig's).
struct FaultRates {
  double youbot_grasp_failure = 0.0;
  double youbot_drop = 0.0;
  double baxter_grasp_failure = 0.0;
  static FaultRates Of(const ExecutionConfig& config) {
    return {config.youbot_grasp_failure, config.youbot_drop, config.baxter_grasp_failure};
  }
};

// What a kinematic prediction starts from, copied out of the twin by Predictor::Capture: the
// configuration, the motion-capture poses, the fingers' loads, the welds (what is attached, and
// how), what the agents hold, the knowledge the actions are grounded in and the fault rates.
// A prediction from it reads nothing of the twin, so it may run later or on another thread
// (control/forecast_worker.h) while the twin steps on. Sizes are the twin model's.
struct PredictionStart {
  std::vector<mjtNum> qpos, mocap_pos, mocap_quat;
  // per finger dof of the predictor (its finger_dofs_ order): bias, applied, constraint force
  std::vector<mjtNum> finger_bias, finger_applied, finger_constraint;
  std::vector<mjtNum> eq_data;
  std::vector<mjtByte> eq_active;
  ExecutionManager::HoldingState holding;
  KnowledgeBase knowledge;
  FaultRates faults;
};

class Predictor {
 public:
  // Copies `model` (the twin's: same layout) twice and makes each tier's data and controllers.
  // Throws ControllerConfigError (std::invalid_argument) for bad options or names.
  // The tiers' arm controllers run their inverse kinematics on `scratch` if given (e.g. the
  // twin's ExecutionManager's: the predictor runs between its ticks, on its thread), else on
  // one the predictor makes for its tiers.
  Predictor(const mjModel& model, const mjData& data, PredictorConfig config,
            std::shared_ptr<KinematicsScratch> scratch = nullptr);
  Predictor(const Predictor&) = delete;
  Predictor& operator=(const Predictor&) = delete;

  // Fast kinematic prediction of `request` on `agent` from the twin's state: `twin_model` (for
  // the welds), `twin_data` (qpos, mocap and the fingers' loads are read), and `twin` (what
  // each arm holds, and the knowledge base the action is grounded in, unless `knowledge` is
  // given: e.g. the planner's belief). Reads the twin, never writes it.
  Prediction Predict(const mjModel& twin_model, const mjData& twin_data,
                     const ExecutionManager& twin, Agent agent, const ActionRequest& request,
                     const KnowledgeBase* knowledge = nullptr);

  // Fast kinematic prediction of a plan: `actions` one after another, the first from the twin's
  // state, each next one from where the previous left the predicted world (what was grasped is
  // held, the base is where it drove, arms stay where they went), as the twin would run them
  // back to back; for the time a whole operation would take. Fills out[i] for each predicted
  // action and returns how many were predicted: the sequence ends early after the first action
  // not accepted or not done (the rest depends on it), and at out.size(). Reads the twin, never
  // writes it. Does not allocate.
  std::size_t PredictSequence(const mjModel& twin_model, const mjData& twin_data,
                              const ExecutionManager& twin, std::span<const PlannedAction> actions,
                              std::span<Prediction> out, const KnowledgeBase* knowledge = nullptr);

  // Copies what a kinematic prediction reads of the twin (`twin_model`'s welds, `twin_data`'s
  // qpos, mocap poses and finger loads, what `twin` holds and its fault rates) and `knowledge`
  // into `start`. Reads only the predictor's layout, never its tiers: it may run on the twin's
  // thread while another thread predicts. Does not allocate once `start` has the sizes.
  void Capture(const mjModel& twin_model, const mjData& twin_data, const ExecutionManager& twin,
               const KnowledgeBase& knowledge, PredictionStart* start) const;
  // PredictSequence from a captured start: the same prediction as from the twin it was captured
  // from, at the moment of the capture. Does not allocate.
  std::size_t PredictSequence(const PredictionStart& start, std::span<const PlannedAction> actions,
                              std::span<Prediction> out);

  // Full closed-loop prediction, same arguments (see the file comment). The first call copies
  // the model once more (allocates).
  Prediction Simulate(const mjModel& twin_model, const mjData& twin_data,
                      const ExecutionManager& twin, Agent agent, const ActionRequest& request);

  // A kinematic prediction under way ends at its next tick, unfinished, once `*cancel` is true
  // (a worker thread told to stop: control/forecast_worker.h); null: never.
  void SetCancel(const std::atomic<bool>* cancel) { cancel_ = cancel; }

  // The fast tier's model copy (the same layout as the twin's).
  const mjModel& model() const { return *motion_.model; }
  const PredictorConfig& config() const { return config_; }

 private:
  // A servo group the kinematic plant moves to its reference; fingers stop on contact.
  struct PlantGroup {
    const ServoGroup* group = nullptr;
    bool finger = false;
    double closing_sign = 0.0;  // sign of (closed - open) for fingers
    int hand_body = -1;         // fingers: contacts inside this subtree do not stop them
    std::vector<int> finger_bodies;
  };

  // One tier's private world: model copy, data, controllers and execution manager.
  struct Tier {
    MjModelPtr model;
    MjDataPtr data;
    std::unique_ptr<ControllerManager> controllers;
    std::unique_ptr<ExecutionManager> manager;
    std::vector<PlantGroup> plant;  // kinematic tiers: what the plant moves
  };
  // A kinematic tier's model and data hold no constraint rows (njmax 0): its plant only ever
  // runs mj_kinematics, mj_comPos and mj_collision, whose contacts keep their full size.
  void MakeTier(const mjModel& model, const mjData& data, double timestep, double control_period,
                bool kinematic, Tier* tier);
  void MakeKinematicTier(const mjModel& model, const mjData& data, double period, Tier* tier);
  static void CopyWelds(const mjModel& twin_model, mjModel* m);
  void CopyState(const mjModel& twin_model, const mjData& twin_data);
  void CopyKinematicState(const PredictionStart& start);
  // The kinematic plant: joints to their servo references, held objects with their holders.
  void AdvanceKinematics(double dt, bool contacts);
  void AdvanceFingers(const PlantGroup& plant, double dt, bool contacts);
  bool FingerBlocked(const PlantGroup& plant, int finger) const;
  // The configured fault probability of the action given what `holding` holds at its start.
  static double FaultProbability(Agent agent, const ActionRequest& request,
                                 const FaultRates& faults, const ExecutionManager& holding);
  static bool TakeAcknowledgement(ExecutionManager* manager, Agent agent, Prediction* prediction);
  static void Finalise(double fault_probability, double elapsed, Prediction* prediction);
  // The kinematic tier for the request, made the present one (k_) by BeginKinematic, which
  // copies the world of `start` (captured from the twin, or from the other tier) into it.
  Tier* KinematicTierFor(const ActionRequest& request);
  void BeginKinematic(Tier* tier, const PredictionStart& start);
  // Runs `request` in the present kinematic tier from its present state until acknowledged or
  // the horizon; `faults` gives the fault probabilities.
  Prediction RunKinematic(Agent agent, const ActionRequest& request, const FaultRates& faults);

  PredictorConfig config_;
  std::mt19937_64 random_{0};
  const std::atomic<bool>* cancel_ = nullptr;
  std::shared_ptr<KinematicsScratch> scratch_;  // the tiers' inverse kinematics
  Tier exact_;
  Tier motion_;                 // kinematic, kinematic_period
  Tier gripper_;                // kinematic, gripper_period
  Tier* k_ = &motion_;          // the kinematic tier of the present prediction
  std::vector<int> free_qpos_;  // per body: qpos address of its free joint, or -1
  std::vector<int> finger_dofs_;
  // Predict's and PredictSequence's capture of the twin, and a sequence's hand-over between the
  // tiers (sized at construction: capturing into them does not allocate)
  PredictionStart start_, handover_;
  double servo_step_ = 0.002;  // the twin's physics timestep: the finger servos' substep, s
};

}  // namespace conchrc::control

#endif  // CONCHRC_CONTROL_PREDICTOR_H_
