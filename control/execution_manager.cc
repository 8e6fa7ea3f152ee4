#include "control/execution_manager.h"

#include <Eigen/Geometry>
#include <algorithm>
#include <cmath>
#include <memory>
#include <numbers>
#include <utility>

#include "control/attachment.h"
#include "control/site_kinematics.h"

namespace conchrc::control {
namespace {

// [s] an arm over a box at rest this long within box_tolerance has arrived
constexpr double kRestBeforeRelease = 0.2;
// a kView step's index when it only turns the wrist to the last view's angle, without a view,
// after the views ended early
constexpr int kWristBack = -1;

// Runs the manager's actions at the control rate: registered first, so the goals it sets are
// used by the controllers in the same tick.
class Supervisor final : public Controller {
 public:
  explicit Supervisor(ExecutionManager* owner) : owner_(owner) {}
  std::string_view name() const override { return "execution_manager"; }
  std::span<const std::string> claimed_actuators() const override { return {}; }
  void Start(const mjModel&, const mjData&) override {}
  UpdateResult Update(double t, double, const mjModel& model, mjData* data) override {
    owner_->Tick(t, model, data);
    return {};
  }

 private:
  ExecutionManager* owner_;
};

// Gripper site rotations (columns x, y, z; z out of the gripper, y the closing axis).
Eigen::Matrix3d Columns(const Eigen::Vector3d& x, const Eigen::Vector3d& y,
                        const Eigen::Vector3d& z) {
  Eigen::Matrix3d r;
  r.col(0) = x;
  r.col(1) = y;
  r.col(2) = z;
  return r;
}
// Pointing down, x along `forward` (horizontal, unit).
Eigen::Matrix3d TopDown(const Eigen::Vector3d& forward) {
  const Eigen::Vector3d z(0, 0, -1);
  return Columns(forward, z.cross(forward), z);
}
// Baxter's left arm grasping from its side (+y), pointing -y, fingers closing along x.
Eigen::Matrix3d SideFromLeft() {
  return Columns(Eigen::Vector3d(0, 0, -1), Eigen::Vector3d(1, 0, 0), Eigen::Vector3d(0, -1, 0));
}
// The same grasp turned about world z so the gripper points along `yaw` (0 = +x), for
// reaching over a box.
Eigen::Matrix3d SidePointing(double yaw) {
  const Eigen::Vector3d z(std::cos(yaw), std::sin(yaw), 0), x(0, 0, -1);
  return Columns(x, z.cross(x), z);
}

bool Finite(const Eigen::Vector3d& v) { return v.allFinite(); }

// The top-down gripper's x axis of Baxter's arms in their neutral pose (45 degrees outwards
// and back): top-down goals keep it, so the wrist need not turn far.
Eigen::Vector3d BaxterForward(Agent agent) {
  const double h = std::sqrt(0.5);
  return agent == Agent::kBaxterLeft ? Eigen::Vector3d(-h, -h, 0) : Eigen::Vector3d(-h, h, 0);
}

}  // namespace

std::string_view ToString(Agent agent) {
  switch (agent) {
    case Agent::kBaxterLeft:
      return "baxter_left";
    case Agent::kBaxterRight:
      return "baxter_right";
    case Agent::kYoubotBase:
      return "youbot_base";
    case Agent::kYoubotArm:
      return "youbot_arm";
  }
  return "?";
}

std::optional<Agent> AgentFromName(std::string_view name) {
  for (int i = 0; i < kAgentCount; ++i) {
    if (ToString(static_cast<Agent>(i)) == name) return static_cast<Agent>(i);
  }
  return std::nullopt;
}

std::string_view ToString(ActionKind kind) {
  switch (kind) {
    case ActionKind::kApproach:
      return "approach";
    case ActionKind::kGrasp:
      return "grasp";
    case ActionKind::kUngrasp:
      return "ungrasp";
    case ActionKind::kHoldOn:
      return "hold_on";
    case ActionKind::kStop:
      return "stop";
    case ActionKind::kCheckStatus:
      return "check_status";
    case ActionKind::kPlaceInBox:
      return "place_in_box";
    case ActionKind::kMoveTo:
      return "move_to";
  }
  return "?";
}

std::string_view ToString(Target target) {
  switch (target) {
    case Target::kNone:
      return "none";
    case Target::kObject:
      return "object";
    case Target::kInspection:
      return "inspection";
    case Target::kFaultyBox:
      return "faulty_box";
    case Target::kNonFaultyBox:
      return "non_faulty_box";
    case Target::kHandover:
      return "handover";
    case Target::kOperator:
      return "operator";
    case Target::kCarry:
      return "carry";
  }
  return "?";
}

std::string_view ToString(Rejection rejection) {
  switch (rejection) {
    case Rejection::kNone:
      return "";
    case Rejection::kBusy:
      return "busy";
    case Rejection::kUnknownAction:
      return "unknown_action";
    case Rejection::kBadParameter:
      return "bad_parameter";
  }
  return "?";
}

std::string_view ToString(ActionResult result) {
  return result == ActionResult::kDone ? "done" : "failed";
}

std::string_view ToString(FailReason reason) {
  switch (reason) {
    case FailReason::kNone:
      return "";
    case FailReason::kUnreachable:
      return "unreachable";
    case FailReason::kGraspFailed:
      return "grasp_failed";
    case FailReason::kObjectDropped:
      return "object_dropped";
    case FailReason::kTimedOut:
      return "timed_out";
    case FailReason::kStopped:
      return "stopped";
  }
  return "?";
}

ExecutionManager::ExecutionManager(ExecutionConfig config, mjModel* model, const mjData& data,
                                   ControllerManager* manager, std::mt19937_64* random)
    : config_(std::move(config)), model_(model), manager_(manager), random_(random) {
  if (model_ == nullptr || manager_ == nullptr || random_ == nullptr) {
    throw ControllerConfigError(
        "execution manager: model, controller manager and random "
        "generator are required");
  }
  auto check_probability = [](double p, const char* key) {
    if (!(p >= 0.0 && p <= 1.0)) {
      throw ControllerConfigError(std::string("execution manager: ") + key + " must be in [0, 1]");
    }
  };
  check_probability(config_.youbot_grasp_failure, "youbot_grasp_failure");
  check_probability(config_.youbot_drop, "youbot_drop");
  check_probability(config_.baxter_grasp_failure, "baxter_grasp_failure");
  if (config_.inspection_views < 1) {
    throw ControllerConfigError("execution manager: inspection_views must be >= 1");
  }
  for (const auto& [scale, key] : {std::pair{config_.baxter_speed_scale, "baxter_speed_scale"},
                                   std::pair{config_.youbot_speed_scale, "youbot_speed_scale"}}) {
    if (!(scale > 0.0 && scale <= 1.0)) {
      throw ControllerConfigError(std::string("execution manager: ") + key + " must be in (0, 1]");
    }
  }
  if (!(config_.gripper_settle_time >= 0.0)) {
    throw ControllerConfigError("execution manager: gripper_settle_time must be >= 0");
  }
  if (!(config_.action_timeout > 0.0)) {
    throw ControllerConfigError("execution manager: action_timeout must be > 0");
  }

  manager_->Add(std::make_unique<Supervisor>(this), *model_, data);
  const ArmNames* names[3] = {&config_.baxter_left, &config_.baxter_right, &config_.youbot_arm};
  const char* labels[3] = {"baxter_left", "baxter_right", "youbot_arm"};
  for (int i = 0; i < 3; ++i) {
    ArmControllerConfig arm;
    arm.name = std::string(labels[i]) + "_arm";
    arm.actuators = names[i]->actuators;
    arm.site = names[i]->site;
    arm.position_tolerance =
        i == 2 ? config_.youbot_arm_position_tolerance : config_.arm_position_tolerance;
    const double scale = i == 2 ? config_.youbot_speed_scale : config_.baxter_speed_scale;
    arm.speed_margin *= scale;
    // a slower arm takes longer through the parts of a joint-space move where its Cartesian
    // error does not shrink: the no-progress window grows with it
    arm.stall_time /= scale;
    arms_[i].arm = &manager_->Add(std::make_unique<ArmController>(arm), *model_, data);
    arms_[i].arm_index = manager_->size() - 1;
    GripperControllerConfig gripper;
    gripper.name = std::string(labels[i]) + "_gripper";
    gripper.actuators = names[i]->finger_actuators;
    gripper.finger_bodies = names[i]->finger_bodies;
    gripper.open_position = names[i]->finger_open;
    gripper.closed_position = names[i]->finger_closed;
    gripper.settle_time = config_.gripper_settle_time;
    arms_[i].gripper = &manager_->Add(std::make_unique<GripperController>(gripper), *model_, data);
    arms_[i].gripper_index = manager_->size() - 1;
    arms_[i].holder_body = model_->site_bodyid[arms_[i].arm->site()];
    arms_[i].grasp_depth = i == 2 ? config_.youbot_grasp_depth : config_.baxter_grasp_depth;
  }
  BaseControllerConfig base;
  base.name = "youbot_base";
  base.actuators = config_.base_actuators;
  base.speed_margin *= config_.youbot_speed_scale;
  base.stall_time /= config_.youbot_speed_scale;
  base_ = &manager_->Add(std::make_unique<BaseController>(base), *model_, data);
  base_index_ = manager_->size() - 1;
  base_body_ = mj_name2id(model_, mjOBJ_BODY, config_.base_body.c_str());
  if (base_body_ < 0) {
    throw ControllerConfigError("execution manager: no base body named '" + config_.base_body +
                                "'");
  }
  // origin: the base body's world pose minus its joint coordinates (slides along world x, y)
  const ServoGroup& group = base_->group();
  base_origin_.x = data.xpos[3 * base_body_] - data.qpos[group.qpos_address(0)];
  base_origin_.y = data.xpos[3 * base_body_ + 1] - data.qpos[group.qpos_address(1)];
  const double* m = data.xmat + 9 * base_body_;
  base_origin_.yaw = std::atan2(m[3], m[0]) - data.qpos[group.qpos_address(2)];
  base_now_ = BasePose(data);
}

int ExecutionManager::ArmIndex(Agent agent) {
  switch (agent) {
    case Agent::kBaxterLeft:
      return 0;
    case Agent::kBaxterRight:
      return 1;
    case Agent::kYoubotArm:
      return 2;
    case Agent::kYoubotBase:
      break;
  }
  return 2;  // never used for the base (callers check IsArm)
}

ArmController& ExecutionManager::arm(Agent agent) { return *slot(agent).arm; }
GripperController& ExecutionManager::gripper(Agent agent) { return *slot(agent).gripper; }

PlanarPose ExecutionManager::BasePose(const mjData& data) const {
  const ServoGroup& group = base_->group();
  return {base_origin_.x + data.qpos[group.qpos_address(0)],
          base_origin_.y + data.qpos[group.qpos_address(1)],
          base_origin_.yaw + data.qpos[group.qpos_address(2)]};
}

int ExecutionManager::WeldFor(int holder_body, int object_body) const {
  for (int i = 0; i < model_->neq; ++i) {
    if (IsWeld(*model_, i) && model_->eq_obj1id[i] == holder_body &&
        model_->eq_obj2id[i] == object_body) {
      return i;
    }
  }
  return -1;
}

bool ExecutionManager::busy(Agent agent) const { return running_[static_cast<int>(agent)].active; }

int ExecutionManager::held_object(Agent agent) const {
  return holding_[static_cast<int>(agent)].object;
}

bool ExecutionManager::PollAcknowledgement(Acknowledgement* out) {
  const std::optional<Acknowledgement> ack = queue_.Pop();
  if (!ack) return false;
  *out = *ack;
  return true;
}

void ExecutionManager::CopyHoldingFrom(const ExecutionManager& other) {
  holding_ = other.holding_;
  retreat_first_ = other.retreat_first_;
  regrasp_ = other.regrasp_;
  side_grasp_ = other.side_grasp_;
}

void ExecutionManager::Reset(const mjData& data) {
  for (Running& run : running_) run = Running{};
  queue_.Clear();
  for (ArmSlot& arm : arms_) {
    arm.arm->HoldCurrent(data);  // Start would make a new scratch mjData (slow)
    arm.gripper->Start(*model_, data);
  }
  base_->Start(*model_, data);
  base_now_ = BasePose(data);
}

bool ExecutionManager::AddStep(Running* run, const Step& step) {
  if (run->count >= kMaxSteps) return false;
  run->steps[static_cast<size_t>(run->count++)] = step;
  return true;
}

SiteGoal ExecutionManager::CarryPose(Agent agent, const Eigen::Vector3d& point,
                                     const Eigen::Matrix3d& rotation) const {
  const Holding& held = holding_[static_cast<int>(agent)];
  SiteGoal goal;
  goal.rotation = rotation;
  goal.position = point - rotation * held.offset;
  return goal;
}

void ExecutionManager::AddApproachSteps(Agent agent, Target target, int object, Running* run) {
  const int a = static_cast<int>(agent);
  const bool holding = holding_[a].object >= 0;
  Step step;
  if (retreat_first_[a]) {
    step.kind = StepKind::kRetreat;
    step.distance = config_.retreat_distance;
    AddStep(run, step);
  }
  if (agent == Agent::kYoubotArm && (target == Target::kCarry || target == Target::kOperator)) {
    step = Step{};
    step.kind = StepKind::kJoints;
    const auto& q = target == Target::kCarry ? knowledge_.youbot_carry_joints
                                             : knowledge_.youbot_handover_joints;
    for (size_t i = 0; i < q.size(); ++i) step.joints[i] = q[i];
    AddStep(run, step);
    return;
  }
  if (target == Target::kObject ||
      (target == Target::kHandover && agent == Agent::kBaxterLeft && !holding)) {
    // open while moving, then the pre-grasp pose, then straight in
    step = Step{};
    step.kind = StepKind::kOpen;
    step.distance = 0.0;  // do not wait
    AddStep(run, step);
    SiteGoal grasp, pre;
    if (target == Target::kHandover) {
      // the left arm takes the lower half of the object the right arm presents, from its side
      const Eigen::Matrix3d r = SideFromLeft();
      grasp.rotation = pre.rotation = r;
      grasp.position = knowledge_.handover_point + Eigen::Vector3d(0, 0, -0.025) + 0.02 * r.col(2);
      pre.position = grasp.position - config_.pregrasp_height * r.col(2);
    } else {
      const Eigen::Vector3d centre = knowledge_.objects[static_cast<size_t>(object)].position;
      Eigen::Vector3d forward = BaxterForward(agent);
      if (agent == Agent::kYoubotArm) {
        // the arm's plane: from the base towards the object
        const double yaw = std::atan2(centre.y() - base_now_.y, centre.x() - base_now_.x);
        // The palm's x axis pointing back towards the base: the same grasp as pointing away
        // (two symmetric fingers), but with arm_joint_5 mid-range instead of at its end stop.
        forward = -Eigen::Vector3d(std::cos(yaw), std::sin(yaw), 0);
      } else {
        // Baxter's fingers (closing along the gripper's y, across `forward`) where they hide the
        // least of the object's tags from the inspection camera: with an even number of tags
        // the finger axis passes between tags at both ends; with an odd number one end is
        // bound to meet a tag, so the axis passes through a tag's centre and the other end
        // between two tags, clear of the rest. Of those headings the one nearest the arm's own
        // forward direction.
        const int tags = std::max(1, knowledge_.object_tags);
        const double share = 2.0 * std::numbers::pi / tags;
        const double yaw = knowledge_.objects[static_cast<size_t>(object)].yaw;
        const double axis = yaw + (tags % 2 == 0 ? share / 2 : 0.0);
        // a half turn swaps the fingers: for an odd count it gives the headings half-way
        const double spacing = tags % 2 == 0 ? share : share / 2;
        const double first = axis - std::numbers::pi / 2;
        const double base_yaw = std::atan2(forward.y(), forward.x());
        const double best = first + spacing * std::round((base_yaw - first) / spacing);
        forward = Eigen::Vector3d(std::cos(best), std::sin(best), 0);
      }
      grasp.rotation = pre.rotation = TopDown(forward);
      grasp.position =
          centre + Eigen::Vector3d(0, 0, knowledge_.object_height / 2 - slot(agent).grasp_depth);
      pre.position = grasp.position + Eigen::Vector3d(0, 0, config_.pregrasp_height);
    }
    step = Step{};
    step.kind = StepKind::kPose;
    step.pose = pre;
    if (target == Target::kObject) {
      // an object standing free can have moved by the time the step starts (pushed, or
      // creeping on the table after the operator put it down): the step reads where it is then
      step.object = object;
      step.from_object = pre.position - knowledge_.objects[static_cast<size_t>(object)].position;
    }
    AddStep(run, step);
    step.pose = grasp;
    step.straight = true;
    if (step.object >= 0) {
      step.from_object = grasp.position - knowledge_.objects[static_cast<size_t>(object)].position;
    }
    AddStep(run, step);
    return;
  }
  // a named point: with an object, its centre goes there; without, the gripper site does
  Eigen::Vector3d point = Eigen::Vector3d::Zero();
  switch (target) {
    case Target::kInspection:
      point = knowledge_.inspection_point;
      break;
    case Target::kFaultyBox:
      point = knowledge_.faulty_box_drop;
      break;
    case Target::kNonFaultyBox:
      point = knowledge_.non_faulty_box_drop;
      break;

    case Target::kHandover:
      point = knowledge_.handover_point;
      break;
    case Target::kOperator:
      point = knowledge_.operator_handback_point;
      break;
    default:
      break;
  }
  Eigen::Matrix3d rotation = TopDown(BaxterForward(agent));
  if (target == Target::kInspection && !side_grasp_[a]) {
    // the object's axis across the image, its side (the tags) towards the camera; the views
    // then turn it about its axis with the last wrist joint
    // the gripper points inwards (the right arm comes from its side), its x axis to the camera
    const Eigen::Vector3d z = -knowledge_.inspection_right;
    const Eigen::Vector3d back = -knowledge_.inspection_view;
    const Eigen::Vector3d x = (back - back.dot(z) * z).normalized();
    rotation = Columns(x, z.cross(x), z);
  }
  if (side_grasp_[a]) {
    rotation = target == Target::kNonFaultyBox || target == Target::kFaultyBox
                   ? SidePointing(config_.side_grasp_box_yaw)
                   : SideFromLeft();
  }
  step = Step{};
  step.kind = StepKind::kPose;
  step.accept_at_rest = target == Target::kFaultyBox || target == Target::kNonFaultyBox;
  step.accept_within = step.accept_at_rest ? config_.box_tolerance : config_.point_tolerance;
  if (holding) {
    step.pose = CarryPose(agent, point, rotation);
  } else {
    step.pose.position = point;
    step.pose.rotation = rotation;
  }
  AddStep(run, step);
}

bool ExecutionManager::Ground(Agent agent, const ActionRequest& request, Running* run) {
  const int a = static_cast<int>(agent);
  const bool arm = IsArm(agent);
  const bool youbot_arm = agent == Agent::kYoubotArm;
  const bool object_ok = request.object >= 0 && request.object < knowledge_.object_count &&
                         knowledge_.objects[static_cast<size_t>(request.object)].body >= 0 &&
                         Finite(knowledge_.objects[static_cast<size_t>(request.object)].position);
  const bool holding = arm && holding_[a].object >= 0;
  run->count = 0;
  Step step;
  switch (request.kind) {
    case ActionKind::kApproach: {
      const Target t = request.target;
      if (youbot_arm) {
        if (t == Target::kObject) {
          if (!object_ok || holding) return false;
        } else if (t != Target::kCarry && t != Target::kOperator) {
          return false;
        }
      } else {
        if (t == Target::kCarry || t == Target::kNone) return false;
        if (t == Target::kObject && (!object_ok || holding)) return false;
        if (t == Target::kInspection && agent != Agent::kBaxterRight) return false;
      }
      AddApproachSteps(agent, t, request.object, run);
      return true;
    }
    case ActionKind::kGrasp: {
      if (!object_ok || holding) return false;
      // after a failed grasp the gripper is not where the object is (it opened, the object may
      // have moved or fallen): approach it again from where it is now
      // (not in a hand-over, where the other arm holds it: that arm's pose is the approach)
      bool held_by_other = false;
      for (const Holding& other : holding_) held_by_other |= other.object == request.object;
      if (regrasp_[a] && !held_by_other) {
        AddApproachSteps(agent, Target::kObject, request.object, run);
      }
      const double miss = youbot_arm                     ? config_.youbot_grasp_failure
                          : agent == Agent::kBaxterRight ? config_.baxter_grasp_failure
                                                         : 0.0;
      if (random_fault(miss)) {
        // the fingers miss: the youBot's open gripper shifts sideways (across the fingers'
        // faces); Baxter's closes too high (its long fingers shifted sideways knock the standing
        // object over)
        run->fault = true;
        step.kind = youbot_arm ? StepKind::kShift : StepKind::kRetreat;
        step.distance = youbot_arm ? config_.grasp_miss_offset : config_.baxter_grasp_depth + 0.015;
        step.accept_within = 1.0;  // anywhere off the object will do
        AddStep(run, step);
      }
      step = Step{};
      step.kind = StepKind::kClose;
      AddStep(run, step);
      step.kind = StepKind::kCheckGrasp;
      AddStep(run, step);
      if (youbot_arm) {
        // pick it up: lift straight, then the carry configuration
        step = Step{};
        step.kind = StepKind::kRetreat;
        step.distance = config_.retreat_distance;
        AddStep(run, step);
        step = Step{};
        step.kind = StepKind::kJoints;
        for (size_t i = 0; i < knowledge_.youbot_carry_joints.size(); ++i) {
          step.joints[i] = knowledge_.youbot_carry_joints[i];
        }
        AddStep(run, step);
      }
      return true;
    }
    case ActionKind::kUngrasp:
      step.kind = StepKind::kOpen;
      step.distance = 1.0;  // wait until open
      AddStep(run, step);
      return true;
    case ActionKind::kHoldOn:
      return arm;
    case ActionKind::kCheckStatus: {
      if (agent != Agent::kBaxterRight || !holding) return false;
      AddApproachSteps(agent, Target::kInspection, -1, run);
      for (int k = 0; k < config_.inspection_views; ++k) {
        step = Step{};
        step.kind = StepKind::kView;
        step.index = k;
        AddStep(run, step);
      }
      return true;
    }
    case ActionKind::kPlaceInBox: {
      if (!holding || youbot_arm) return false;
      if (request.target != Target::kFaultyBox && request.target != Target::kNonFaultyBox) {
        return false;
      }
      AddApproachSteps(agent, request.target, -1, run);
      step = Step{};
      step.kind = StepKind::kOpen;
      step.distance = 1.0;
      AddStep(run, step);
      return true;
    }
    case ActionKind::kMoveTo: {
      if (agent != Agent::kYoubotBase) return false;
      step.kind = StepKind::kBase;
      if (request.target == Target::kObject) {
        if (!object_ok) return false;
        const Eigen::Vector3d o = knowledge_.objects[static_cast<size_t>(request.object)].position;
        const double dx = o.x() - base_now_.x, dy = o.y() - base_now_.y;
        const double yaw = std::atan2(dy, dx);
        step.planar = {o.x() - config_.youbot_reach_ahead * std::cos(yaw),
                       o.y() - config_.youbot_reach_ahead * std::sin(yaw), yaw};
      } else if (request.target == Target::kOperator) {
        step.planar = knowledge_.youbot_handover_spot;
      } else {
        return false;
      }
      AddStep(run, step);
      if (holding_[static_cast<int>(Agent::kYoubotArm)].object >= 0 &&
          random_fault(config_.youbot_drop)) {
        run->fault = true;
        const double length = std::hypot(step.planar.x - base_now_.x, step.planar.y - base_now_.y);
        std::uniform_real_distribution<double> where(0.3, 0.7);
        run->drop_after = where(*random_) * length;
      }
      return true;
    }
    case ActionKind::kStop:
      return true;
  }
  return false;
}

bool ExecutionManager::random_fault(double probability) {
  if (probability <= 0.0) return false;
  std::uniform_real_distribution<double> u(0.0, 1.0);
  return u(*random_) < probability;
}

StartResult ExecutionManager::Start(Agent agent, const ActionRequest& request, double t) {
  const int a = static_cast<int>(agent);
  const bool arm = IsArm(agent);
  // which kinds each agent can do
  bool known = false;
  switch (request.kind) {
    case ActionKind::kApproach:
    case ActionKind::kGrasp:
    case ActionKind::kUngrasp:
    case ActionKind::kHoldOn:
      known = arm;
      break;
    case ActionKind::kCheckStatus:
      known = agent == Agent::kBaxterRight;
      break;
    case ActionKind::kPlaceInBox:
      known = agent == Agent::kBaxterRight || agent == Agent::kBaxterLeft;
      break;
    case ActionKind::kMoveTo:
      known = agent == Agent::kYoubotBase;
      break;
    case ActionKind::kStop:
      known = true;
      break;
  }
  if (!known) return {false, Rejection::kUnknownAction};
  if (request.kind == ActionKind::kStop) {
    Halt(agent, t);
    Acknowledgement ack;
    ack.agent = agent;
    ack.request = request;
    ack.start_time = t;
    Push(ack);
    return {true, Rejection::kNone};
  }
  if (running_[a].active) return {false, Rejection::kBusy};
  Running& run = running_[a];
  run = Running{};
  if (!Ground(agent, request, &run)) {
    run = Running{};
    return {false, Rejection::kBadParameter};
  }
  run.active = true;
  run.request = request;
  run.start_time = t;
  return {true, Rejection::kNone};
}

void ExecutionManager::Halt(Agent agent, double t) {
  const int a = static_cast<int>(agent);
  if (!running_[a].active) {
    HoldAgent(agent);
    return;
  }
  HoldAgent(agent);
  Finish(agent, ActionResult::kFailed, FailReason::kStopped, t, false);
}

void ExecutionManager::HoldAgent(Agent agent) {
  if (IsArm(agent)) {
    slot(agent).arm->Hold();
  } else {
    base_->Hold();
  }
}

void ExecutionManager::Push(const Acknowledgement& ack) {
  // full: the app stopped polling; the oldest is dropped rather than allocate
  queue_.Push(ack);
}

void ExecutionManager::Finish(Agent agent, ActionResult result, FailReason reason, double t,
                              bool injected) {
  Running& run = running_[static_cast<int>(agent)];
  Acknowledgement ack;
  ack.agent = agent;
  ack.request = run.request;
  ack.result = result;
  ack.reason = reason;
  ack.injected_fault = injected;
  ack.start_time = run.start_time;
  ack.duration = t - run.start_time;
  run.active = false;
  Push(ack);
}

void ExecutionManager::Release(Agent agent) {
  Holding& held = holding_[static_cast<int>(agent)];
  if (held.weld >= 0) Detach(model_, held.weld);
  held = Holding{};
}

void ExecutionManager::EnterStep(Agent agent, const Step& step, double t, const mjModel& model,
                                 mjData* data) {
  (void)t;
  const int a = static_cast<int>(agent);
  Running& run = running_[a];
  run.ticks = 0;
  run.still_since = -1.0;
  switch (step.kind) {
    case StepKind::kPose: {
      const Eigen::Vector3d position =
          step.object >= 0
              ? Eigen::Vector3d(knowledge_.objects[static_cast<size_t>(step.object)].position +
                                step.from_object)
              : step.pose.position;
      // (the arm's default motion; short final approaches come out nearly straight)
      slot(agent).arm->SetPoseGoal(position, step.pose.rotation);
      break;
    }
    case StepKind::kRetreat:
    case StepKind::kShift: {
      const SitePose here = GetSitePose(*data, slot(agent).arm->site());
      // retreat: back along the gripper axis (up, for a top-down grasp); shift: along x
      const Eigen::Vector3d direction = step.kind == StepKind::kRetreat
                                            ? Eigen::Vector3d(-here.rotation.col(2))
                                            : Eigen::Vector3d(here.rotation.col(0));
      slot(agent).arm->SetPoseGoal(here.position + step.distance * direction, here.rotation);
      retreat_first_[a] = false;
      break;
    }
    case StepKind::kJoints: {
      const int n = slot(agent).arm->group().size();
      GroupVector q(n);
      for (int i = 0; i < n; ++i) q[i] = step.joints[static_cast<size_t>(i)];
      slot(agent).arm->SetJointGoal(q);
      break;
    }
    case StepKind::kView: {
      ArmController& arm = *slot(agent).arm;
      const ServoGroup& group = arm.group();
      const int n = group.size();
      GroupVector q = group.reference();
      if (step.index == kWristBack) {
        q[n - 1] = run.view_first + (config_.inspection_views - 1) * run.view_step;
        arm.SetJointGoal(q);
        break;
      }
      if (step.index == 0) {
        // spread the views over the wrist's range around where it is
        const int views = config_.inspection_views;
        const double span = views > 1 ? 2.0 * std::numbers::pi * (views - 1) / views : 0.0;
        double first = q[n - 1] - span / 2;
        const double lo = group.lower(n - 1) + 0.05, hi = group.upper(n - 1) - 0.05;
        if (first < lo) first = lo;
        if (first + span > hi) first = std::max(lo, hi - span);
        run.view_first = first;
        run.view_step = views > 1 ? span / (views - 1) : 0.0;
      }
      q[n - 1] = run.view_first + step.index * run.view_step;
      arm.SetJointGoal(q);
      break;
    }
    case StepKind::kBase:
      base_->SetGoal(step.planar.x - base_origin_.x, step.planar.y - base_origin_.y,
                     step.planar.yaw - base_origin_.yaw);
      run.base_start = BasePose(*data);
      break;
    case StepKind::kOpen:
      slot(agent).gripper->Open();
      Release(agent);
      retreat_first_[a] = true;
      break;
    case StepKind::kClose:
      slot(agent).gripper->Close(knowledge_.objects[static_cast<size_t>(run.request.object)].body);
      break;
    case StepKind::kCheckGrasp:
    case StepKind::kNone:
      break;
  }
  (void)model;
}

Status ExecutionManager::PollStep(Agent agent, const Step& step, double t, const mjModel& model,
                                  mjData* data, FailReason* reason) {
  const int a = static_cast<int>(agent);
  Running& run = running_[a];
  auto controller_status = [&](int index) {
    if (run.ticks < 1) return Status::kRunning;  // the result of the goal's first update
    return manager_->last_result(index).status;
  };
  switch (step.kind) {
    case StepKind::kPose:
    case StepKind::kRetreat:
    case StepKind::kShift:
    case StepKind::kJoints: {
      const Status s = controller_status(slot(agent).arm_index);
      if (step.kind == StepKind::kShift && s == Status::kFailed) return Status::kDone;
      if (step.accept_at_rest && s == Status::kRunning) {
        const ArmController& arm = *slot(agent).arm;
        const double error = arm.position_error();
        if (error <= step.accept_within && arm.orientation_error() <= 0.1 && run.still_since >= 0 &&
            std::abs(error - run.still_error) < 5e-4) {
          if (t - run.still_since >= kRestBeforeRelease) return Status::kDone;
        } else {
          run.still_since = t;
          run.still_error = error;
        }
      }
      if (s == Status::kFailed) {
        const ArmController& arm = *slot(agent).arm;
        if (step.accept_within > 0.0 && arm.position_error() <= step.accept_within &&
            arm.orientation_error() <= 0.1) {
          return Status::kDone;
        }
        *reason = FailReason::kUnreachable;
      }
      return s;
    }
    case StepKind::kView: {
      const Status s = controller_status(slot(agent).arm_index);
      if (s == Status::kFailed) {
        *reason = FailReason::kUnreachable;
        return s;
      }
      if (s != Status::kDone) return Status::kRunning;
      if (step.index == kWristBack) return Status::kDone;  // no view: the wrist is back
      if (run.still_since < 0) run.still_since = t;
      if (t - run.still_since + 1e-9 < config_.inspection_settle_time) return Status::kRunning;
      if (view_callback_) {
        const ServoGroup& group = slot(agent).arm->group();
        InspectionView view;
        view.object = holding_[a].object;
        view.index = step.index;
        view.angle = data->qpos[group.qpos_address(group.size() - 1)];
        if (view_callback_(view)) {
          // No more views needed: the views still planned are skipped, the last of them turning
          // the wrist straight to the last view's angle, where a full inspection leaves it (the
          // configuration the next actions start from; left at an earlier view's angle, or
          // turned back to where the views began, the hand-over was found out of reach).
          int last = run.current;
          while (last + 1 < run.count &&
                 run.steps[static_cast<size_t>(last + 1)].kind == StepKind::kView) {
            ++last;
          }
          if (last > run.current) {
            run.steps[static_cast<size_t>(last)].index = kWristBack;
            run.current = last - 1;
          }
        }
      }
      return Status::kDone;
    }
    case StepKind::kBase: {
      const int arm_holder = static_cast<int>(Agent::kYoubotArm);
      if (run.fault && !run.dropped_injected && holding_[arm_holder].object >= 0) {
        const PlanarPose now = BasePose(*data);
        if (std::hypot(now.x - run.base_start.x, now.y - run.base_start.y) >= run.drop_after) {
          // the injected drop: the object slips out (weld off, fingers open)
          Detach(model_, holding_[arm_holder].weld);
          arms_[2].gripper->Open();
          run.dropped_injected = true;
          ++injected_faults_;
        }
      }
      const Status s = controller_status(base_index_);
      if (s == Status::kFailed) *reason = FailReason::kUnreachable;
      return s;
    }
    case StepKind::kOpen: {
      if (step.distance <= 0.0) return Status::kDone;  // opening while the arm moves
      return controller_status(slot(agent).gripper_index);
    }
    case StepKind::kClose: {
      // done once both fingers have touched the object for a moment (a squeezed object on a
      // surface keeps the fingers trembling, so "stopped" may never come), or the gripper is
      // done (closed on nothing)
      if (run.ticks >= 1 && slot(agent).gripper->contact() == ContactState::kAllFingers) {
        if (run.still_since < 0) run.still_since = t;
        if (t - run.still_since >= 0.15) return Status::kDone;
      } else {
        run.still_since = -1.0;
      }
      return controller_status(slot(agent).gripper_index);
    }
    case StepKind::kCheckGrasp: {
      ArmSlot& arm = slot(agent);
      const ObjectKnowledge& object = knowledge_.objects[static_cast<size_t>(run.request.object)];
      const int weld = WeldFor(arm.holder_body, object.body);
      if (arm.gripper->contact() != ContactState::kAllFingers || weld < 0) {
        if (run.fault) ++injected_faults_;
        arm.gripper->Open();
        retreat_first_[a] = true;
        regrasp_[a] = true;
        *reason = FailReason::kGraspFailed;
        return Status::kFailed;
      }
      Attach(model_, *data, weld);
      regrasp_[a] = false;
      Holding& held = holding_[a];
      held.object = run.request.object;
      held.weld = weld;
      const SitePose site = GetSitePose(*data, arm.arm->site());
      held.offset = site.rotation.transpose() *
                    (Eigen::Vector3d(data->xpos + 3 * object.body) - site.position);
      // a grasp whose gripper axis is horizontal is a side grasp (the left arm's hand-over)
      side_grasp_[a] = std::abs(site.rotation(2, 2)) < 0.5;
      retreat_first_[a] = true;
      return Status::kDone;
    }
    case StepKind::kNone:
      return Status::kDone;
  }
  (void)model;
  return Status::kDone;
}

void ExecutionManager::Tick(double t, const mjModel& model, mjData* data) {
  base_now_ = BasePose(*data);
  for (int a = 0; a < kAgentCount; ++a) {
    const Agent agent = static_cast<Agent>(a);
    Running& run = running_[a];
    if (!run.active) continue;

    // a held object that left its gripper (the arm's own, or the youBot's during a carry)
    const int holder = agent == Agent::kYoubotBase ? static_cast<int>(Agent::kYoubotArm) : a;
    Holding& held = holding_[holder];
    if (held.object >= 0) {
      const int body = knowledge_.objects[static_cast<size_t>(held.object)].body;
      const int site = arms_[static_cast<size_t>(ArmIndex(static_cast<Agent>(holder)))].arm->site();
      const Eigen::Vector3d d =
          Eigen::Vector3d(data->xpos + 3 * body) - Eigen::Vector3d(data->site_xpos + 3 * site);
      if (d.norm() > config_.drop_distance && run.request.kind == ActionKind::kUngrasp &&
          holder == a) {
        // letting go of an object another hand has already taken (and pulled away) is the
        // ungrasp's outcome, not a drop
        Release(agent);
      } else if (d.norm() > config_.drop_distance) {
        const bool injected = run.dropped_injected;
        Release(static_cast<Agent>(holder));
        HoldAgent(agent);
        Finish(agent, ActionResult::kFailed, FailReason::kObjectDropped, t, injected);
        continue;
      }
    }
    if (t - run.start_time > config_.action_timeout) {
      HoldAgent(agent);
      Finish(agent, ActionResult::kFailed, FailReason::kTimedOut, t, false);
      continue;
    }
    if (run.count == 0) {  // hold on: keeps the pose
      HoldAgent(agent);
      Finish(agent, ActionResult::kDone, FailReason::kNone, t, false);
      continue;
    }
    if (run.current < 0) {
      run.current = 0;
      EnterStep(agent, run.steps[0], t, model, data);
      continue;
    }
    ++run.ticks;
    FailReason reason = FailReason::kNone;
    const Status s =
        PollStep(agent, run.steps[static_cast<size_t>(run.current)], t, model, data, &reason);
    if (s == Status::kFailed) {
      HoldAgent(agent);
      Finish(agent, ActionResult::kFailed, reason, t,
             reason == FailReason::kGraspFailed && run.fault);
    } else if (s == Status::kDone) {
      if (++run.current >= run.count) {
        Finish(agent, ActionResult::kDone, FailReason::kNone, t, false);
      } else {
        EnterStep(agent, run.steps[static_cast<size_t>(run.current)], t, model, data);
      }
    }
  }
}

}  // namespace conchrc::control
