#include "app/scenario/execution_adapter.h"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <deque>
#include <map>
#include <memory>
#include <span>
#include <string>
#include <utility>

#include "app/report/event_log.h"
#include "control/execution_manager.h"
#include "control/forecast_worker.h"
#include "control/knowledge.h"
#include "control/predictor.h"
#include "perception/scene_perception.h"
#include "twin/operator_body.h"
#include "twin/tag_texture.h"
#include "twin/yaml_reader.h"

namespace conchrc::app {
namespace {

using report::Round6;

std::string Seconds(double value) {
  char text[32];
  std::snprintf(text, sizeof text, "%.3f s", value);
  return text;
}

perception::ScenePerceptionConfig PerceptionConfig(const ScenarioConfig& config) {
  perception::ScenePerceptionConfig scene;
  scene.position_std_m = config.position_noise;
  scene.orientation_std_rad = config.orientation_noise;
  scene.drop_probability = config.dropout;
  return scene;
}

// The object an action is grounded in by its pose: an approach of it or a move to it (a grasp
// closes on whatever the preceding approach reached; other targets are places).
bool UsesObjectPose(const control::ActionRequest& request) {
  return (request.kind == control::ActionKind::kApproach ||
          request.kind == control::ActionKind::kMoveTo) &&
         request.target == control::Target::kObject;
}

// The heading of a body's x axis about world z [rad] (as control::UpdateObjectPositions reads
// it from xmat).
double Yaw(const Eigen::Quaterniond& orientation) {
  const Eigen::Matrix3d r = orientation.toRotationMatrix();
  return std::atan2(r(1, 0), r(0, 0));
}

// A box's drop point from its pose: the box stands on the floor, so only its position and
// heading are taken from the observation. Its observed tilt is noise, which the drop site's
// lever (about 0.3 m above the box's origin) would turn into centimetres (0.04 rad, a 2.5 sd
// draw at 0.01 rad per axis, moved it 14 mm).
Eigen::Vector3d DropPoint(const perception::Pose& box, const Eigen::Vector3d& drop) {
  return box.position + Eigen::AngleAxisd(Yaw(box.orientation), Eigen::Vector3d::UnitZ()) * drop;
}

// scene.rate, at most one sample per physics step (the observer's limit, named by the
// scenario's key)
double SceneRate(const mjModel& model, const ScenarioConfig& config) {
  const double physics_rate = 1.0 / model.opt.timestep;
  if (config.scene_rate > physics_rate * (1.0 + 1e-9)) {
    throw twin::ConfigError("scene.rate: expected at most the physics rate " +
                            std::to_string(physics_rate) + " Hz (1 / the cell's timestep), got " +
                            std::to_string(config.scene_rate));
  }
  return config.scene_rate;
}

// The precision (sd per axis, m) the averaged poses aim at: the noise the execution layer was
// measured to tolerate (docs/scenario.md: the default run completes at 0.5 mm, stalled at 2 mm).
constexpr double kTargetPrecision = 0.0005;

// Samples averaged: as many as bring position_noise down to kTargetPrecision ((sd / target)^2:
// 1, no averaging, at the default 0.5 mm; 16 at 2 mm; 100 at 5 mm), at most scene.average
// seconds of samples (30 at the default 0.25 s and 120 Hz), at least 1.
int AverageWindow(const ScenarioConfig& config) {
  const double ratio = config.position_noise / kTargetPrecision;
  const double wanted = std::ceil(ratio * ratio - 1e-9);
  const double most = std::floor(config.scene_average * config.scene_rate + 1e-9);
  return static_cast<int>(std::clamp(std::min(wanted, most), 1.0, 1000.0));
}

}  // namespace

std::vector<std::string> SceneFeed::Bodies(const mjModel& model, int* objects,
                                           std::vector<Box>* boxes) {
  const control::KnowledgeNames names;
  std::vector<std::string> bodies;
  // the objects as control::DefaultKnowledge numbers them: object_0, object_1, ... while they
  // exist
  for (int i = 0; i < control::kMaxObjects; ++i) {
    const std::string name = names.object_prefix + std::to_string(i);
    if (mj_name2id(&model, mjOBJ_BODY, name.c_str()) < 0) break;
    bodies.push_back(name);
  }
  *objects = static_cast<int>(bodies.size());
  for (auto [site_name, slot] :
       {std::pair{names.faulty_box_drop_site, &control::KnowledgeBase::faulty_box_drop},
        std::pair{names.non_faulty_box_drop_site, &control::KnowledgeBase::non_faulty_box_drop}}) {
    const int site = mj_name2id(&model, mjOBJ_SITE, site_name.c_str());
    if (site < 0 || model.site_bodyid[site] <= 0) {
      throw std::invalid_argument("scene perception: the box drop site '" + site_name +
                                  "' is missing or not on a box body (nothing to track)");
    }
    Box box;
    box.index = static_cast<int>(bodies.size());
    // MuJoCo's site_pos is the site's position in its body's frame
    box.drop = Eigen::Vector3d(model.site_pos + 3 * site);
    box.slot = slot;
    boxes->push_back(box);
    bodies.push_back(mj_id2name(&model, mjOBJ_BODY, model.site_bodyid[site]));
  }
  return bodies;
}

SceneFeed::SceneFeed(const mjModel& model, const ScenarioConfig& config, std::uint64_t seed)
    : observer_(model, Bodies(model, &objects_, &boxes_), PerceptionConfig(config), seed,
                SceneRate(model, config)),
      filter_(static_cast<int>(observer_.bodies().size()),
              {.window = AverageWindow(config),
               .gate_m = perception::NoiseGate(config.position_noise)}),
      max_age_(config.max_age),
      max_wait_(config.max_wait) {
  // between two samples every observation ages by up to one period: a shorter max_age would
  // make every pose stale most of the time
  if (config.max_age * config.scene_rate < 1.0) {
    throw twin::ConfigError(
        "scene.max_age: expected at least one sample period (1 / scene.rate = " +
        Seconds(1.0 / config.scene_rate) + "), got " + Seconds(config.max_age));
  }
}

bool SceneFeed::Poll(const mjData& data) {
  if (!observer_.Poll(data)) return false;
  filter_.Update(observer_.observations());
  return true;
}

std::string SceneFeed::StaleAt(int index, double now) const {
  const perception::PoseObservation& seen =
      observer_.observations()[static_cast<std::size_t>(index)];
  const std::string& name = observer_.bodies()[static_cast<std::size_t>(index)];
  if (!seen.valid) return name + " never observed";
  const double age = now - seen.stamp_s;
  if (age > max_age_) {
    return name + " last observed " + Seconds(age) + " ago (scene.max_age " + Seconds(max_age_) +
           ")";
  }
  return "";
}

const SceneFeed::Box* SceneFeed::BoxFor(control::Target target) const {
  if (target == control::Target::kFaultyBox) return &boxes_[0];
  if (target == control::Target::kNonFaultyBox) return &boxes_[1];
  return nullptr;
}

std::string SceneFeed::Stale(const control::ActionRequest& request, double now) const {
  if (UsesObjectPose(request) && request.object >= 0 && request.object < objects_) {
    return StaleAt(request.object, now);
  }
  if (const Box* box = BoxFor(request.target)) return StaleAt(box->index, now);
  return "";
}

void SceneFeed::WriteObservations(control::KnowledgeBase* knowledge) const {
  const std::span<const perception::PoseObservation> seen = observer_.observations();
  for (int i = 0; i < objects_ && i < knowledge->object_count; ++i) {
    const perception::PoseObservation& o = seen[static_cast<std::size_t>(i)];
    if (!o.valid) continue;
    control::ObjectKnowledge& object = knowledge->objects[static_cast<std::size_t>(i)];
    const perception::Pose& pose = filter_.pose(i);
    object.position = pose.position;
    object.yaw = Yaw(pose.orientation);
  }
  for (const Box& box : boxes_) {
    const perception::PoseObservation& o = seen[static_cast<std::size_t>(box.index)];
    if (o.valid) knowledge->*box.slot = DropPoint(filter_.pose(box.index), box.drop);
  }
}

void SceneFeed::Ground(const control::ActionRequest& request, const mjData& truth,
                       control::KnowledgeBase* knowledge) {
  WriteObservations(knowledge);
  const std::span<const perception::PoseObservation> seen = observer_.observations();
  // the grounding error of the pose this action uses, against the truth now (for a box, of
  // its drop point)
  const std::span<const perception::Pose> exact = observer_.TruePoses(truth);
  double error = -1.0;
  if (UsesObjectPose(request) && request.object >= 0 && request.object < objects_) {
    const auto i = static_cast<std::size_t>(request.object);
    if (seen[i].valid) error = (filter_.pose(request.object).position - exact[i].position).norm();
  } else if (const Box* box = BoxFor(request.target)) {
    const auto i = static_cast<std::size_t>(box->index);
    if (seen[i].valid) {
      error =
          (DropPoint(filter_.pose(box->index), box->drop) - DropPoint(exact[i], box->drop)).norm();
    }
  }
  if (error < 0.0) return;
  ++groundings_;
  squared_error_ += error * error;
  max_error_ = std::max(max_error_, error);
}

nlohmann::json SceneFeed::Summary() const {
  const perception::ScenePerception& p = observer_.perception();
  return {{"samples", p.samples()},
          {"dropped", p.dropped()},
          {"grounded", groundings_},
          {"position_error_rms",
           Round6(groundings_ > 0 ? std::sqrt(squared_error_ / groundings_) : 0.0)},
          {"position_error_max", Round6(max_error_)},
          {"waited", waits_},
          {"wait_failed", wait_failures_}};
}

namespace {

// control::ExecutionManager behind the scenario's RobotAgents interface, its knowledge base
// grounded through the SceneFeed.
class ExecutionAgents : public RobotAgents {
 public:
  ExecutionAgents(ScenarioLoop& loop, const ScenarioConfig& config, std::mt19937_64& faults,
                  SceneFeed& scene)
      : loop_(loop), scene_(scene) {
    control::ExecutionConfig execution;
    execution.names = loop.cell().controller_names();
    execution.youbot_grasp_failure = config.youbot_grasp_failure;
    execution.youbot_drop = config.youbot_drop;
    execution.baxter_grasp_failure = config.baxter_grasp_failure;
    execution.inspection_views = config.views;
    execution.baxter_speed_scale = config.baxter_speed;
    execution.youbot_speed_scale = config.youbot_speed;
    execution.gripper_settle_time = config.gripper_settle;
    execution.inspection_settle_time = config.view_settle;
    execution.inspection_min_views = config.min_views;
    execution.youbot_gripper_dwell = config.youbot_gripper_dwell;
    execution.base_settle_time = config.base_settle;
    manager_ = std::make_unique<control::ExecutionManager>(
        execution, loop.mutable_model(), *loop.data(), &loop.controllers(), &faults);
    control::KnowledgeBase& knowledge = manager_->knowledge();
    // The cell's layout. Its object and box poses are the exact initial ones, but no action is
    // grounded in them: SceneFeed::Stale holds an action until the scene has observed them.
    knowledge = control::DefaultKnowledge(loop.model(), *loop.data(), loop.cell().places().robots);
    knowledge.object_tags = twin::TagTextureSpec{}.tags;  // as the cell printed them
    hand_site_ = mj_name2id(&loop.model(), mjOBJ_SITE, "operator_right_hand_site");
    // the scenario's answer ("no more views") ends the inspection at that view
    manager_->SetViewCallback([this](const control::InspectionView& view) {
      return callback_ ? callback_(view.index) : std::optional<bool>(false);
    });
    control::PredictorConfig prediction;
    prediction.control_period = config.control_period;
    prediction.gravity_compensated_dofs = loop.cell().gravity_compensated_dofs();
    prediction.execution = execution;
    // the tiers never render (their copies of the cell's model keep its 8x8 texture stand-ins).
    // On the loop's thread they run their inverse kinematics on the twin's arms' scratch,
    // between the twin's ticks; a worker's predictor has all of its own.
    if (loop.forecasts_in_background()) {
      worker_ =
          std::make_unique<control::ForecastWorker>(loop.cell().model(), *loop.data(), prediction);
    } else {
      predictor_ = std::make_unique<control::Predictor>(loop.cell().model(), *loop.data(),
                                                        prediction, manager_->kinematics_scratch());
    }
  }

  bool StartForecasts(const std::vector<std::vector<RobotTask>>& plans) override {
    if (ready_ || (worker_ && worker_->pending())) return false;
    std::vector<std::vector<control::PlannedAction>> planned(plans.size());
    for (std::size_t i = 0; i < plans.size(); ++i) {
      for (const RobotTask& task : plans[i]) planned[i].push_back({task.agent, task.request});
    }
    // grounded in what scene perception says now, as the tasks would be when started
    forecast_knowledge_ = manager_->knowledge();
    scene_.WriteObservations(&forecast_knowledge_);
    if (hand_site_ >= 0) {
      forecast_knowledge_.operator_hand = Eigen::Vector3d(loop_.data()->site_xpos + 3 * hand_site_);
    }
    if (worker_) {
      return worker_->Submit(loop_.model(), *loop_.data(), *manager_, forecast_knowledge_,
                             std::move(planned));
    }
    ready_.emplace();
    for (const std::vector<control::PlannedAction>& plan : planned) {
      const auto start = std::chrono::steady_clock::now();
      predicted_.resize(plan.size());
      const std::size_t count = predictor_->PredictSequence(loop_.model(), *loop_.data(), *manager_,
                                                            plan, predicted_, &forecast_knowledge_);
      PlanForecasts& forecasts = ready_->emplace_back(ToForecasts({predicted_.data(), count}));
      forecasts.seconds =
          std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
    }
    return true;
  }

  std::optional<std::vector<PlanForecasts>> TakeForecasts() override {
    if (!worker_) return std::exchange(ready_, std::nullopt);
    std::optional<std::vector<control::PlanForecast>> done = worker_->Take();
    if (!done) return std::nullopt;
    std::vector<PlanForecasts> forecasts;
    for (const control::PlanForecast& plan : *done) {
      forecasts.push_back(ToForecasts(plan.predictions));
      forecasts.back().seconds = plan.seconds;
    }
    return forecasts;
  }

  bool Start(const RobotTask& task, std::string* reason) override {
    const control::Agent agent = task.agent;
    const control::ActionRequest& request = task.request;
    const auto waiting = std::find_if(pending_.begin(), pending_.end(),
                                      [&](const Pending& p) { return p.agent == agent; });
    if (waiting != pending_.end()) {
      if (request.kind != control::ActionKind::kStop) {
        *reason = "busy (waiting for scene perception)";
        return false;
      }
      // a stop cancels the waiting action, as it would a running one
      acks_.push_back(
          {waiting->id, false, control::FailReason::kStopped, "", loop_.time() - waiting->since});
      pending_.erase(waiting);
    }
    const std::string stale = scene_.Stale(request, loop_.time());
    if (!stale.empty()) {
      if (scene_.max_wait() <= 0.0) {
        *reason = "scene perception: " + stale;
        return false;
      }
      // Accepted, started once the scene has a usable observation (PopAck).
      pending_.push_back({task.id, agent, request, loop_.time()});
      scene_.CountWait(false);
      return true;
    }
    return StartNow(task.id, agent, request, 0.0, reason);
  }

  std::optional<RobotAck> PopAck() override {
    StartOrFailWaiting();
    if (!acks_.empty()) {
      RobotAck ack = acks_.front();
      acks_.pop_front();
      return ack;
    }
    control::Acknowledgement ack;
    if (!manager_->PollAcknowledgement(&ack)) return std::nullopt;
    RobotAck result;
    const auto it = running_.find(static_cast<int>(ack.agent));
    result.id = it == running_.end() ? -1 : it->second.id;
    // the time the action waited for the scene is part of it
    result.duration = ack.duration + (it == running_.end() ? 0.0 : it->second.waited);
    if (it != running_.end()) running_.erase(it);
    result.done = ack.result == control::ActionResult::kDone;
    result.reason = ack.reason;
    return result;
  }

  void SetViewCallback(ViewCallback callback) override { callback_ = std::move(callback); }

 private:
  struct Pending {
    int id = 0;
    control::Agent agent = control::Agent::kBaxterLeft;
    control::ActionRequest request;
    double since = 0.0;  // when it was accepted, simulated s
  };
  struct Running {
    int id = 0;
    double waited = 0.0;  // s waited for the scene before the manager started it
  };

  static PlanForecasts ToForecasts(std::span<const control::Prediction> predictions) {
    PlanForecasts forecasts;
    for (const control::Prediction& p : predictions) {
      RobotForecast forecast;
      forecast.accepted = p.accepted;
      forecast.done = p.result == control::ActionResult::kDone;
      forecast.reason = p.reason;
      forecast.duration = p.duration;
      forecast.success_probability = p.success_probability;
      forecasts.forecasts.push_back(forecast);
    }
    return forecasts;
  }

  // Grounds `request` in the scene's latest observations and starts it.
  bool StartNow(int id, control::Agent agent, const control::ActionRequest& request, double waited,
                std::string* reason) {
    control::KnowledgeBase& knowledge = manager_->knowledge();
    scene_.Ground(request, *loop_.data(), &knowledge);
    // the operator's hand where the operator model has it (not a motion-capture pose)
    if (hand_site_ >= 0) {
      knowledge.operator_hand = Eigen::Vector3d(loop_.data()->site_xpos + 3 * hand_site_);
    }
    const control::StartResult started = manager_->Start(agent, request, loop_.time());
    if (!started) {
      *reason = std::string(control::ToString(started.reason));
      return false;
    }
    running_[static_cast<int>(agent)] = {id, waited};
    return true;
  }

  // The actions waiting for the scene: started once their poses are usable, failed after
  // scene.max_wait. Cheap (a few comparisons per waiting action) when nothing changes.
  void StartOrFailWaiting() {
    for (auto it = pending_.begin(); it != pending_.end();) {
      const double waited = loop_.time() - it->since;
      const std::string stale = scene_.Stale(it->request, loop_.time());
      if (stale.empty()) {
        std::string reason;
        if (!StartNow(it->id, it->agent, it->request, waited, &reason)) {
          acks_.push_back(
              {it->id, false, control::FailReason::kNone, "rejected: " + reason, waited});
        }
      } else if (waited >= scene_.max_wait()) {
        scene_.CountWait(true);
        acks_.push_back({it->id, false, control::FailReason::kNone,
                         "scene perception: " + stale + ", waited " + Seconds(waited), waited});
      } else {
        ++it;
        continue;
      }
      it = pending_.erase(it);
    }
  }

  ScenarioLoop& loop_;
  SceneFeed& scene_;
  std::unique_ptr<control::ExecutionManager> manager_;
  std::unique_ptr<control::Predictor> predictor_;    // forecasts on the loop's thread, or
  std::unique_ptr<control::ForecastWorker> worker_;  // on a worker's
  std::vector<control::Prediction> predicted_;       // the loop's predictor's scratch
  std::optional<std::vector<PlanForecasts>> ready_;  // its forecasts, until taken
  control::KnowledgeBase forecast_knowledge_;
  ViewCallback callback_;
  std::map<int, Running> running_;  // agent -> the manager's running action
  std::vector<Pending> pending_;    // accepted, waiting for the scene
  std::deque<RobotAck> acks_;       // acknowledgements of actions the manager never ran
  int hand_site_ = -1;
};

}  // namespace

std::unique_ptr<RobotAgents> MakeRobotAgents(ScenarioLoop& loop, const ScenarioConfig& config,
                                             std::mt19937_64& faults, SceneFeed& scene) {
  return std::make_unique<ExecutionAgents>(loop, config, faults, scene);
}

}  // namespace conchrc::app
