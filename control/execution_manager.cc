#include "control/execution_manager.h"

#include <cmath>
#include <memory>
#include <string>
#include <utility>

#include "control/attachment.h"

namespace conchrc::control {
namespace {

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

}  // namespace

ExecutionManager::ExecutionManager(ExecutionConfig config, mjModel* model, const mjData& data,
                                   ControllerManager* manager, std::mt19937_64* random,
                                   std::shared_ptr<KinematicsScratch> scratch)
    : config_(std::move(config)),
      model_(model),
      manager_(manager),
      random_(random),
      scratch_(std::move(scratch)) {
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
  for (const auto& [time, key] : {std::pair{config_.gripper_settle_time, "gripper_settle_time"},
                                  std::pair{config_.youbot_gripper_dwell, "youbot_gripper_dwell"},
                                  std::pair{config_.base_settle_time, "base_settle_time"}}) {
    if (!(time >= 0.0 && std::isfinite(time))) {
      throw ControllerConfigError(std::string("execution manager: ") + key + " must be >= 0");
    }
  }
  if (config_.inspection_min_views < 1) {
    throw ControllerConfigError("execution manager: inspection_min_views must be >= 1");
  }
  if (!(config_.action_timeout > 0.0)) {
    throw ControllerConfigError("execution manager: action_timeout must be > 0");
  }

  manager_->Add(std::make_unique<Supervisor>(this), *model_, data);
  if (!scratch_ || !scratch_->Fits(*model_))
    scratch_ = std::make_shared<KinematicsScratch>(*model_);
  const ArmNames* names[3] = {&config_.names.baxter_left, &config_.names.baxter_right,
                              &config_.names.youbot_arm};
  const char* labels[3] = {"baxter_left", "baxter_right", "youbot_arm"};
  for (int i = 0; i < 3; ++i) {
    if (names[i]->actuators.empty()) {
      throw ControllerConfigError(
          std::string("execution manager: no controllers named for agent '") + labels[i] +
          "' (the cell file's robots[].controllers)");
    }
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
    auto controller = std::make_unique<ArmController>(arm);
    controller->ShareScratch(scratch_);
    arms_[i].arm = &manager_->Add(std::move(controller), *model_, data);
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
    const ServoGroup& joints = arms_[i].arm->group();
    for (int j = 0; j < joints.size() && j < kMaxGroupJoints; ++j) {
      start_joints_[static_cast<std::size_t>(i)][static_cast<std::size_t>(j)] =
          data.qpos[joints.qpos_address(j)];
    }
  }
  if (config_.names.youbot_base.actuators.empty()) {
    throw ControllerConfigError(
        "execution manager: no controllers named for agent 'youbot_base' (the cell file's "
        "robots[].controllers)");
  }
  BaseControllerConfig base;
  base.name = "youbot_base";
  base.actuators = config_.names.youbot_base.actuators;
  base.speed_margin *= config_.youbot_speed_scale;
  base.stall_time /= config_.youbot_speed_scale;
  base_ = &manager_->Add(std::make_unique<BaseController>(base), *model_, data);
  base_index_ = manager_->size() - 1;
  base_body_ = mj_name2id(model_, mjOBJ_BODY, config_.names.youbot_base.body.c_str());
  if (base_body_ < 0) {
    throw ControllerConfigError("execution manager: no base body named '" +
                                config_.names.youbot_base.body + "'");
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
  SetHoldingState(other.holding_state());
}

ExecutionManager::HoldingState ExecutionManager::holding_state() const {
  return {holding_, retreat_first_, regrasp_, side_grasp_, repose_};
}

void ExecutionManager::SetHoldingState(const HoldingState& state) {
  holding_ = state.holding;
  retreat_first_ = state.retreat_first;
  regrasp_ = state.regrasp;
  side_grasp_ = state.side_grasp;
  repose_ = state.repose;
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
  if (IsArm(agent) && reason == FailReason::kUnreachable) repose_[static_cast<int>(agent)] = true;
  Push(ack);
}

void ExecutionManager::Release(Agent agent) {
  Holding& held = holding_[static_cast<int>(agent)];
  if (held.weld >= 0) Detach(model_, held.weld);
  held = Holding{};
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
