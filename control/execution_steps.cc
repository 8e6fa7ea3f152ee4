// Running the steps of an action (execution_manager.h): each step's controller goals when it is
// entered, and, polled at every tick, when it is done or why it failed.
#include <algorithm>
#include <cmath>
#include <numbers>

#include "control/attachment.h"
#include "control/execution_manager.h"
#include "control/site_kinematics.h"

namespace conchrc::control {
namespace {

// [s] an arm over a box at rest this long within box_tolerance has arrived
constexpr double kRestBeforeRelease = 0.2;
// a kView step's index when it only turns the wrist back to view 0's angle, without a view,
// after the views ended at another view
constexpr int kWristBack = -1;
// The place of view `index` among `views` angles spread evenly over the wrist's range (0: the
// spread's first angle). View 0 is one step before the spread's end, view 1 the end, then
// backwards. Near the end the inspection leaves the wrist where a full inspection did before
// (the views ran first to last then, and the carries after it, the hand-over and the boxes,
// are reached from there; left at the spread's lower end, at the wrist's limit, the null-space
// push kept the arm moving, session 10). One step before the end rather than the
// end: with the default 6 views 60 degrees apart and 3 tags a row (120 degrees apart), the end
// faces the camera between two tags (11 of 43 first views read, seeds 1-12) and the step before
// it a tag (26 of 43).
int ViewSlot(int index, int views) {
  if (views < 3) return index;
  if (index == 0) return views - 2;
  if (index == 1) return views - 1;
  return views - 1 - index;
}

}  // namespace

void ExecutionManager::EnterStep(Agent agent, const Step& step, double t, const mjModel& model,
                                 mjData* data) {
  (void)t;
  const int a = static_cast<int>(agent);
  Running& run = running_[a];
  run.ticks = 0;
  run.still_since = -1.0;
  run.done_since = -1.0;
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
      // Every inspection ends at view 0's angle (ViewSlot), so one confident at view 0 leaves
      // the wrist there with no turn back; the others turn back to it after their last view.
      if (step.index == kWristBack) {
        q[n - 1] = run.view_first + ViewSlot(0, config_.inspection_views) * run.view_step;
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
      q[n - 1] = run.view_first + ViewSlot(step.index, config_.inspection_views) * run.view_step;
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

// The youBot's waited-for gripper steps and its base's moves hold on once done (the calibrated
// dwells, execution_config.h); nothing else does. Only steps whose done is free of side effects.
double ExecutionManager::StepDwell(Agent agent, const Step& step) const {
  switch (step.kind) {
    case StepKind::kClose:
      return agent == Agent::kYoubotArm ? config_.youbot_gripper_dwell : 0.0;
    case StepKind::kOpen:
      return agent == Agent::kYoubotArm && step.distance > 0.0 ? config_.youbot_gripper_dwell : 0.0;
    case StepKind::kBase:
      return config_.base_settle_time;
    default:
      return 0.0;
  }
}

Status ExecutionManager::PollStep(Agent agent, const Step& step, double t, const mjModel& model,
                                  mjData* data, FailReason* reason) {
  const Status status = PollStepOnce(agent, step, t, model, data, reason);
  const double dwell = StepDwell(agent, step);
  if (status != Status::kDone || dwell <= 0.0) return status;
  Running& run = running_[static_cast<int>(agent)];
  if (run.done_since < 0) run.done_since = t;
  return t - run.done_since + 1e-9 >= dwell ? Status::kDone : Status::kRunning;
}

Status ExecutionManager::PollStepOnce(Agent agent, const Step& step, double t, const mjModel& model,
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
      // Without a callback (a prediction) the views are not judged: the forecast is of the
      // usual inspection, confident at its first view.
      bool enough = true;
      if (view_callback_) {
        const ServoGroup& group = slot(agent).arm->group();
        InspectionView view;
        view.object = holding_[a].object;
        view.index = step.index;
        view.angle = data->qpos[group.qpos_address(group.size() - 1)];
        const std::optional<bool> answer = view_callback_(view);
        if (!answer) return Status::kRunning;  // no image yet: asked again at the next tick
        enough = *answer;
      }
      // a pipeline that reads more of the rotation goes on to inspection_min_views views
      enough = enough && step.index + 1 >= config_.inspection_min_views;
      int last = run.current;
      while (last + 1 < run.count &&
             run.steps[static_cast<size_t>(last + 1)].kind == StepKind::kView) {
        ++last;
      }
      if (step.index == 0 && (enough || last == run.current)) {
        run.current = last;  // done at the end angle: the action ends here, no turn
      } else if (enough || last == run.current) {
        // No more views (a confident reading, or the last view taken): the wrist turns back
        // to view 0's angle, where every inspection ends (left at another view's angle the
        // hand-over was found out of reach); the last view's slot is reused for that turn.
        run.steps[static_cast<size_t>(last)].index = kWristBack;
        run.current = last - 1;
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

}  // namespace conchrc::control
