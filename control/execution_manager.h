// The Robot Execution Manager: receives the planner's symbolic actions for the four robot agents
// (Baxter's left and right arms, the youBot base and arm), grounds them in the knowledge base,
// runs them as sequences of controller goals inside the physics loop, and acknowledges each
// when it ends (done, or failed with a reason).
//
// Shaped like BehaviorTree.CPP's StatefulActionNode: Start() is OnStart (checks the request and
// grounds it; the goals are sent at the next control tick), the manager's tick inside the loop
// is OnRunning (polls the controllers and moves through the action's steps), Halt() is OnHalted
// (cancels; safe to call twice). Results are enums.
//
// The manager owns nine controllers (three arms, the base, three grippers) registered in the
// loop's ControllerManager, plus one supervisor controller (no actuators, registered first so
// the goals it sets in a tick are used by the controllers in the same tick) that runs the
// actions. Inside the loop nothing allocates, throws or reads the wall clock; Start, Halt and
// the constructor run between steps.
//
// Grasping: a grasp succeeds only when both fingers touch the object once the gripper has
// closed (finger_contact.h); the object is then welded to the holder (attachment.h), which
// mutates the MODEL's eq_active/eq_data in MuJoCo 2.2.2: the manager is given the mutable model
// it steps (the twin's, or a predictor's private copy). A held object that leaves the gripper
// (farther than drop_distance from the gripper site) fails the running action with
// kObjectDropped.
//
// Recovery from a stalled arm: an arm action that failed unreachable leaves the arm where its
// local (resolved-rate) controller got stuck; the arm's next approach first moves it in joint
// space to the configuration it started the run in, then approaches as usual.
//
// Faults (seeded, deterministic): with probability youbot_grasp_failure the youBot's grasp (and
// with baxter_grasp_failure Baxter's right-arm grasp of an object) first shifts the open gripper
// sideways so the fingers miss (detected by the contact check); with
// probability youbot_drop a carry (youbot_base move_to with an object held) releases the object
// part-way (weld off, fingers open), detected by the distance check.
#ifndef CONCHRC_CONTROL_EXECUTION_MANAGER_H_
#define CONCHRC_CONTROL_EXECUTION_MANAGER_H_

#include <mujoco/mujoco.h>

#include <Eigen/Core>
#include <array>
#include <functional>
#include <memory>
#include <optional>
#include <random>
#include <string>
#include <string_view>

#include "control/ack_ring.h"
#include "control/base_controller.h"
#include "control/controller.h"
#include "control/controller_manager.h"
#include "control/execution_config.h"
#include "control/gripper_controller.h"
#include "control/kinematics_scratch.h"
#include "control/knowledge.h"
#include "control/resolved_rate.h"
#include "control/robot_action.h"

namespace conchrc::control {

class ExecutionManager {
 public:
  // Builds and registers the controllers in `manager` (which must step `model`). `model` is the
  // mutable model the manager attaches objects in (eq_active/eq_data). The manager keeps
  // pointers to `model`, `manager` and `random`, which must outlive it. Throws
  // ControllerConfigError (std::invalid_argument) for names that do not fit the model or
  // invalid options.
  // The three arm controllers run their inverse kinematics on one KinematicsScratch, `scratch`
  // if given (shared with other controllers of the same thread, e.g. a Predictor's), else one
  // the manager makes.
  ExecutionManager(ExecutionConfig config, mjModel* model, const mjData& data,
                   ControllerManager* manager, std::mt19937_64* random,
                   std::shared_ptr<KinematicsScratch> scratch = nullptr);
  ExecutionManager(const ExecutionManager&) = delete;
  ExecutionManager& operator=(const ExecutionManager&) = delete;

  // The arm controllers' inverse-kinematics scratch, to share with others on this thread.
  const std::shared_ptr<KinematicsScratch>& kinematics_scratch() const { return scratch_; }

  // The knowledge the actions are grounded in; the app updates it between steps.
  KnowledgeBase& knowledge() { return knowledge_; }
  const KnowledgeBase& knowledge() const { return knowledge_; }

  // OnStart: accepted, or rejected (agent busy, an action the agent cannot do, a bad object
  // index or target). Grounding happens now; the goals are sent at the next control tick.
  // `t` is the present simulated time. Does not allocate.
  StartResult Start(Agent agent, const ActionRequest& request, double t);
  // OnHalted: cancels the running action (acknowledged failed/stopped) and holds. Safe to call
  // twice or on an idle agent. Does not allocate.
  void Halt(Agent agent, double t);

  bool busy(Agent agent) const;
  // The object the agent holds (attached), or -1.
  int held_object(Agent agent) const;

  // Pops the oldest acknowledgement; false when none is pending. Does not allocate.
  bool PollAcknowledgement(Acknowledgement* out);

  // Called (inside the physics step, at each settled view of check object status) when set.
  // True when no more views are needed (the classifier is confident): the action ends done,
  // at once at view 0 (near the spread's end, ViewSlot), else after the wrist turns back to
  // view 0's angle, where every inspection ends. Without a callback only view 0 happens
  // (predictions run without one: they forecast an inspection confident at its first view).
  // std::nullopt: the view's image is not there yet (a real camera's, over the network); the
  // arm holds the view and the callback is asked again at the next tick, so that the control
  // cycle goes on commanding every robot instead of waiting inside the tick.
  using ViewCallback = std::function<std::optional<bool>(const InspectionView&)>;
  void SetViewCallback(ViewCallback callback) { view_callback_ = std::move(callback); }

  // The supervisor tick (run by the registered supervisor controller; public for tests).
  void Tick(double t, const mjModel& model, mjData* data);

  // Copies what agents hold from `other` (a manager of the same layout): for predictions.
  void CopyHoldingFrom(const ExecutionManager& other);
  // What CopyHoldingFrom copies, as a value (a predictor's snapshot of the twin, taken on the
  // twin's thread and predicted from later or elsewhere: control/predictor.h's PredictionStart).
  struct Holding {
    int object = -1;  // index
    int weld = -1;
    Eigen::Vector3d offset = Eigen::Vector3d::Zero();  // object centre in the site frame, m
  };
  struct HoldingState {
    std::array<Holding, kAgentCount> holding{};
    // per agent: back off before the next approach, the last grasp failed, held by a side
    // grasp, the last action failed unreachable (see the members below)
    std::array<bool, kAgentCount> retreat_first{}, regrasp{}, side_grasp{}, repose{};
  };
  HoldingState holding_state() const;
  void SetHoldingState(const HoldingState& state);
  // Forgets running actions and pending acknowledgements and restarts every controller holding
  // the configuration in `data` (kinematics current). For predictions.
  void Reset(const mjData& data);

  const ExecutionConfig& config() const { return config_; }
  ArmController& arm(Agent agent);
  GripperController& gripper(Agent agent);
  BaseController& base() { return *base_; }
  // World planar pose of the youBot base.
  PlanarPose BasePose(const mjData& data) const;
  // Number of faults injected so far.
  int injected_faults() const { return injected_faults_; }

 private:
  enum class StepKind {
    kNone,
    kPose,        // arm pose goal (pose), straight line if `straight`
    kRetreat,     // arm: back off along the gripper axis by `distance`, from where it is
    kJoints,      // arm joint goal (joints)
    kView,        // arm: wrist to `angle` (the last joint), settle, view `index`
    kBase,        // base to `planar`
    kOpen,        // gripper open (and detach)
    kClose,       // gripper close on the object
    kCheckGrasp,  // both fingers on the object: attach; else fail grasp_failed
    kShift,       // arm: move sideways along the gripper's x by `distance` (a failing grasp)
  };
  struct Step {
    StepKind kind = StepKind::kNone;
    SiteGoal pose;
    bool straight = false;
    // a stalled pose goal within this distance (m) and 0.1 rad counts as reached (points to
    // release or present at, where a few cm do not matter); 0: exact
    double accept_within = 0.0;
    // over a box: the gripper come to rest within accept_within (its error steady to 0.5 mm
    // for kRestBeforeRelease) counts at once, not only after the arm's stall time (an arm
    // sagging under the object's weight stops short of a point the predictor's stiffer tier
    // reaches; both now drop the object as soon as it is still)
    bool accept_at_rest = false;
    double distance = 0.0;
    std::array<double, kMaxGroupJoints> joints{};
    double angle = 0.0;
    int index = 0;
    PlanarPose planar;
    // kPose on an object (pre-grasp, grasp): the object, and the pose's position relative to
    // its centre; the position is taken from the knowledge when the step starts. -1: fixed.
    int object = -1;
    Eigen::Vector3d from_object = Eigen::Vector3d::Zero();
  };
  static constexpr int kMaxSteps = 16;
  struct Running {
    bool active = false;
    ActionRequest request;
    double start_time = 0.0;
    std::array<Step, kMaxSteps> steps{};
    int count = 0;
    int current = -1;  // -1: not entered yet
    int ticks = 0;     // ticks since the current step was entered
    double still_since = -1.0;
    double still_error = 0.0;  // the position error when the arm was last seen moving
    double done_since = -1.0;  // when the current step was first done (its dwell runs from it)
    bool fault = false;        // an injected fault is armed
    double drop_after = 0.0;   // m of base travel before the injected drop
    PlanarPose base_start;
    bool dropped_injected = false;
    double view_first = 0.0;  // wrist angle of view 0, rad
    double view_step = 0.0;   // between views, rad
  };
  struct ArmSlot {
    ArmController* arm = nullptr;
    GripperController* gripper = nullptr;
    int arm_index = -1;
    int gripper_index = -1;
    int holder_body = -1;  // body of the gripper site
    double grasp_depth = 0.0;
  };

  bool IsArm(Agent agent) const { return agent != Agent::kYoubotBase; }
  ArmSlot& slot(Agent agent) { return arms_[ArmIndex(agent)]; }
  const ArmSlot& slot(Agent agent) const { return arms_[ArmIndex(agent)]; }
  static int ArmIndex(Agent agent);
  int WeldFor(int holder_body, int object_body) const;

  // Grounding (execution_grounding.cc): fills the steps of `run`; false for a bad parameter.
  bool Ground(Agent agent, const ActionRequest& request, Running* run);
  void AddApproachSteps(Agent agent, Target target, int object, Running* run);
  bool AddStep(Running* run, const Step& step);
  // Site pose that puts the held object's centre at `point` with gripper rotation `rotation`.
  SiteGoal CarryPose(Agent agent, const Eigen::Vector3d& point,
                     const Eigen::Matrix3d& rotation) const;

  void Finish(Agent agent, ActionResult result, FailReason reason, double t, bool injected);
  // Running one step (execution_steps.cc): its controller goals, then its end.
  void EnterStep(Agent agent, const Step& step, double t, const mjModel& model, mjData* data);
  // Polls the current step: kRunning, kDone (next step) or kFailed with *reason.
  Status PollStep(Agent agent, const Step& step, double t, const mjModel& model, mjData* data,
                  FailReason* reason);
  // PollStep without the step's dwell (StepDwell: held this long once done).
  Status PollStepOnce(Agent agent, const Step& step, double t, const mjModel& model, mjData* data,
                      FailReason* reason);
  double StepDwell(Agent agent, const Step& step) const;
  void HoldAgent(Agent agent);
  void Release(Agent agent);
  void Push(const Acknowledgement& ack);
  bool random_fault(double probability);

  ExecutionConfig config_;
  mjModel* model_;
  ControllerManager* manager_;
  std::mt19937_64* random_;
  std::shared_ptr<KinematicsScratch> scratch_;
  KnowledgeBase knowledge_;
  std::array<ArmSlot, 3> arms_;
  BaseController* base_ = nullptr;
  int base_index_ = -1;
  int base_body_ = -1;
  PlanarPose base_origin_;  // world pose of the base at zero joints
  std::array<Running, kAgentCount> running_{};
  std::array<Holding, kAgentCount> holding_{};
  // per agent: back off from the object before the next approach; holds by a side grasp
  std::array<bool, kAgentCount> retreat_first_{};
  std::array<bool, kAgentCount> regrasp_{};  // the arm's last grasp failed
  std::array<bool, kAgentCount> side_grasp_{};
  // per agent: the arm's last action failed unreachable (its resolved-rate controller stalled,
  // e.g. against a joint limit with a held object's offset): its next approach first turns the
  // arm back to its starting joints (holding what it holds), where every cell point was reached
  std::array<bool, kAgentCount> repose_{};
  std::array<std::array<double, kMaxGroupJoints>, 3> start_joints_{};  // per arm slot, rad
  PlanarPose base_now_;                                                // at the last tick
  ViewCallback view_callback_;
  static constexpr int kQueueCapacity = 64;
  AckRing<Acknowledgement, kQueueCapacity> queue_;
  int injected_faults_ = 0;
};

}  // namespace conchrc::control

#endif  // CONCHRC_CONTROL_EXECUTION_MANAGER_H_
