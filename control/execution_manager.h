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
#include <optional>
#include <random>
#include <string>
#include <string_view>

#include "control/ack_ring.h"
#include "control/base_controller.h"
#include "control/controller.h"
#include "control/controller_manager.h"
#include "control/gripper_controller.h"
#include "control/knowledge.h"
#include "control/resolved_rate.h"

namespace conchrc::control {

enum class Agent { kBaxterLeft = 0, kBaxterRight = 1, kYoubotBase = 2, kYoubotArm = 3 };
inline constexpr int kAgentCount = 4;
std::string_view ToString(Agent agent);  // the graph's agent names: baxter_left, ...
// The agent of a graph's agent name; nullopt for others (the operator is not a robot agent).
// (The graph's action names become requests in the app: app/scenario/action_table.h.)
std::optional<Agent> AgentFromName(std::string_view name);

enum class ActionKind {
  kApproach,     // arms: move the gripper to `target` (carrying what it holds)
  kGrasp,        // arms: close on `object`; done only with both fingers on it, then attached
  kUngrasp,      // arms: open and detach (the youBot's `release`)
  kHoldOn,       // arms: keep the present pose (done at the next tick)
  kStop,         // any agent: halt what runs (acknowledged as stopped) and hold
  kCheckStatus,  // right arm: to the inspection pose, then N views turning wrist w2
  kPlaceInBox,   // arms: approach above the box `target`, release (the object falls in)
  kMoveTo,       // youBot base: to `target` (kObject: next to it; kOperator: the hand-over spot)
};
std::string_view ToString(ActionKind kind);

enum class Target {
  kNone,
  kObject,        // object `object` where it stands (Baxter: on the table; youBot: on the floor)
  kInspection,    // before the inspection camera
  kFaultyBox,     // above the faulty box
  kNonFaultyBox,  // above the non-faulty box
  kHandover,      // arm-to-arm hand-over (right presents; left grasps what the right holds)
  kOperator,      // Baxter: the hand-back point; youBot base: the spot by the operator;
                  // youBot arm: the hand-over configuration
  kCarry,         // youBot arm: the carry configuration
};
std::string_view ToString(Target target);

struct ActionRequest {
  ActionKind kind = ActionKind::kHoldOn;
  Target target = Target::kNone;
  int object = -1;  // index into KnowledgeBase::objects, for kObject targets and grasps
};

enum class Rejection { kNone, kBusy, kUnknownAction, kBadParameter };
std::string_view ToString(Rejection rejection);

struct StartResult {
  bool accepted = false;
  Rejection reason = Rejection::kNone;
  explicit operator bool() const { return accepted; }
};

enum class ActionResult { kDone, kFailed };
enum class FailReason { kNone, kUnreachable, kGraspFailed, kObjectDropped, kTimedOut, kStopped };
std::string_view ToString(ActionResult result);
std::string_view ToString(FailReason reason);  // unreachable, grasp_failed, ... ("" for kNone)

struct Acknowledgement {
  Agent agent = Agent::kBaxterLeft;
  ActionRequest request;
  ActionResult result = ActionResult::kDone;
  FailReason reason = FailReason::kNone;
  bool injected_fault = false;  // the failure was an injected fault (grasp miss, drop)
  double start_time = 0.0;      // simulated s
  double duration = 0.0;        // simulated s
};

// A settled inspection view: the app renders the inspection camera and classifies.
struct InspectionView {
  int object = -1;
  int index = 0;       // 0 .. views-1
  double angle = 0.0;  // wrist w2 angle, rad
};

struct ArmNames {
  std::vector<std::string> actuators;
  std::string site;
  std::vector<std::string> finger_actuators;
  std::vector<std::string> finger_bodies;
  double finger_open = 0.020833;  // m
  double finger_closed = 0.0;     // m
};

struct ExecutionConfig {
  // Controller names of the cell (defaults: the inspection cell's).
  ArmNames baxter_left{
      {"left_s0", "left_s1", "left_e0", "left_e1", "left_w0", "left_w1", "left_w2"},
      "left_gripper_site",
      {"left_gripper_l_finger_joint", "left_gripper_r_finger_joint"},
      {"left_gripper_l_finger", "left_gripper_r_finger"}};
  ArmNames baxter_right{
      {"right_s0", "right_s1", "right_e0", "right_e1", "right_w0", "right_w1", "right_w2"},
      "right_gripper_site",
      {"right_gripper_l_finger_joint", "right_gripper_r_finger_joint"},
      {"right_gripper_l_finger", "right_gripper_r_finger"}};
  ArmNames youbot_arm{{"arm_joint_1", "arm_joint_2", "arm_joint_3", "arm_joint_4", "arm_joint_5"},
                      "youbot_gripper_site",
                      {"gripper_finger_joint_l", "gripper_finger_joint_r"},
                      {"gripper_finger_link_l", "gripper_finger_link_r"},
                      0.0115,
                      0.0};
  std::vector<std::string> base_actuators = {"base_x", "base_y", "base_theta"};
  // The body whose world pose the base joints move (its pose at zero joints is the origin).
  std::string base_body = "base_link";

  // Controller tuning (the arm/base structs' defaults otherwise; the paper's speed limits).
  double arm_position_tolerance = 0.002;  // m
  double youbot_arm_position_tolerance = 0.003;

  // Grasp geometry (top-down grasps of standing cylinders). Depth of the fingertip site below
  // the object's top, m: Baxter's fingers are 0.113 m long, the youBot's 0.046 m.
  double baxter_grasp_depth = 0.045;
  double youbot_grasp_depth = 0.03;
  double pregrasp_height = 0.12;   // approach from this far above (or behind, for side grasps), m
  double retreat_distance = 0.10;  // back off along the gripper axis before leaving an object, m
  // youBot: the object's distance ahead of the base centre when the base stops next to it, m.
  double youbot_reach_ahead = 0.40;

  int inspection_views = 4;             // N views of check object status, >= 1
  double inspection_settle_time = 0.2;  // s still before each view
  // Named points (camera, boxes, hand-over, operator): a stalled approach this close (m)
  // counts as arrived.
  double point_tolerance = 0.02;
  // Above a box (0.3 m wide; the object falls in): a stalled approach this close counts, m.
  double box_tolerance = 0.06;
  // Where a side-grasping gripper (the left arm after the hand-over) points over a box: yaw of
  // its axis about world z, rad (0 = +x).
  double side_grasp_box_yaw = 0.0;
  double drop_distance = 0.06;   // m from the gripper site: the object has left it
  double action_timeout = 60.0;  // s of simulated time per action, > 0

  // Timing (the parameters `conchrc calibrate` fits, app/calibrate_fit.h): the fraction of the
  // paper's speed limits the references cruise at, in (0, 1]; it multiplies the controllers'
  // speed_margin (0.95 of the limit at 1), so the limits themselves, the governors and the
  // command limiter stay the paper's and a scale never takes a robot above them. Baxter's arms;
  // the youBot's arm and base.
  double baxter_speed_scale = 1.0;
  double youbot_speed_scale = 1.0;
  // Fingers still this long before an open or close is done, s, >= 0 (a real gripper's time to
  // report its state).
  double gripper_settle_time = 0.05;

  // Fault probabilities in [0, 1].
  double youbot_grasp_failure = 0.0;
  double youbot_drop = 0.0;
  double baxter_grasp_failure = 0.0;
  double grasp_miss_offset = 0.045;  // m, sideways shift of a failing grasp
};

class ExecutionManager {
 public:
  // Builds and registers the controllers in `manager` (which must step `model`). `model` is the
  // mutable model the manager attaches objects in (eq_active/eq_data). The manager keeps
  // pointers to `model`, `manager` and `random`, which must outlive it. Throws
  // ControllerConfigError (std::invalid_argument) for names that do not fit the model or
  // invalid options.
  ExecutionManager(ExecutionConfig config, mjModel* model, const mjData& data,
                   ControllerManager* manager, std::mt19937_64* random);
  ExecutionManager(const ExecutionManager&) = delete;
  ExecutionManager& operator=(const ExecutionManager&) = delete;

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
  // It returns true when no more views are needed (the classifier is confident): the action
  // then skips the remaining views, turns the wrist straight to the last view's angle (where
  // a full inspection leaves it) and ends done. Without a callback every view happens
  // (predictions run without one, so they forecast the longest inspection).
  using ViewCallback = std::function<bool(const InspectionView&)>;
  void SetViewCallback(ViewCallback callback) { view_callback_ = std::move(callback); }

  // The supervisor tick (run by the registered supervisor controller; public for tests).
  void Tick(double t, const mjModel& model, mjData* data);

  // Copies what agents hold from `other` (a manager of the same layout): for predictions.
  void CopyHoldingFrom(const ExecutionManager& other);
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
    bool fault = false;        // an injected fault is armed
    double drop_after = 0.0;   // m of base travel before the injected drop
    PlanarPose base_start;
    bool dropped_injected = false;
    double view_first = 0.0;  // wrist angle of view 0, rad
    double view_step = 0.0;   // between views, rad
  };
  struct Holding {
    int object = -1;  // index
    int weld = -1;
    Eigen::Vector3d offset = Eigen::Vector3d::Zero();  // object centre in the site frame, m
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

  // Grounding: fills the steps of `run`; false for a bad parameter.
  bool Ground(Agent agent, const ActionRequest& request, Running* run);
  void AddApproachSteps(Agent agent, Target target, int object, Running* run);
  bool AddStep(Running* run, const Step& step);
  // Site pose that puts the held object's centre at `point` with gripper rotation `rotation`.
  SiteGoal CarryPose(Agent agent, const Eigen::Vector3d& point,
                     const Eigen::Matrix3d& rotation) const;

  void Finish(Agent agent, ActionResult result, FailReason reason, double t, bool injected);
  void EnterStep(Agent agent, const Step& step, double t, const mjModel& model, mjData* data);
  // Polls the current step: kRunning, kDone (next step) or kFailed with *reason.
  Status PollStep(Agent agent, const Step& step, double t, const mjModel& model, mjData* data,
                  FailReason* reason);
  void HoldAgent(Agent agent);
  void Release(Agent agent);
  void Push(const Acknowledgement& ack);
  bool random_fault(double probability);

  ExecutionConfig config_;
  mjModel* model_;
  ControllerManager* manager_;
  std::mt19937_64* random_;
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
  PlanarPose base_now_;  // at the last tick
  ViewCallback view_callback_;
  static constexpr int kQueueCapacity = 64;
  AckRing<Acknowledgement, kQueueCapacity> queue_;
  int injected_faults_ = 0;
};

}  // namespace conchrc::control

#endif  // CONCHRC_CONTROL_EXECUTION_MANAGER_H_
