#include "app/scenario/scenario_run.h"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <deque>
#include <map>
#include <memory>
#include <opencv2/imgproc.hpp>
#include <optional>
#include <random>
#include <stdexcept>
#include <string>
#include <vector>

#include "app/scenario/execution_adapter.h"
#include "app/scenario/predicted_costs.h"
#include "app/scenario/robot_agents.h"
#include "app/signals.h"
#include "perception/defect_inspector.h"
#include "perception/gesture_classifier.h"
#include "perception/gesture_model.h"
#include "planning/engine.h"
#include "planning/task_planner.h"
#include "planning/yaml_format.h"
#include "twin/egl_context.h"
#include "twin/imu_sampler.h"
#include "twin/offscreen_renderer.h"
#include "twin/operator_model.h"
#include "twin/physics_loop.h"

namespace conchrc::app {
namespace {

using Clock = std::chrono::steady_clock;
using nlohmann::json;

double Since(Clock::time_point start) {
  return std::chrono::duration<double>(Clock::now() - start).count();
}

// Independent streams from one seed (splitmix64), so adding draws to one part of the run does
// not shift the others.
std::uint64_t SubSeed(std::uint64_t seed, std::uint64_t stream) {
  std::uint64_t z = seed + 0x9E3779B97F4A7C15ULL * (stream + 1);
  z = (z ^ (z >> 30)) * 0xBF58476D1CE4E5B9ULL;
  z = (z ^ (z >> 27)) * 0x94D049BB133111EBULL;
  return z ^ (z >> 31);
}

double Round6(double value) { return std::round(value * 1e6) / 1e6; }

// Where the right arm presents an object to the inspection camera (control/knowledge.cc: 0.3 m
// along its line of sight) and the depth band taken as the object's, m.
constexpr double kPresentingDepth = 0.3;
constexpr double kDepthBand = 0.12;
// A dropped object is at rest below this speed, m/s; the operator waits at most this long, s.
constexpr double kRestSpeed = 0.01;
constexpr double kSettleTimeout = 8.0;
// [cost units] added to an operator action needing a free hand while both hold objects
constexpr double kHandsFullCost = 1000.0;
// [m] an object this close to a table spot occupies it (two diameters)
constexpr double kSpotClearance = 0.1;

enum class Gesture { kNone, kPickUp, kPutDown };
const char* GestureName(Gesture gesture) {
  return gesture == Gesture::kPickUp ? "pick_up" : gesture == Gesture::kPutDown ? "put_down" : "";
}

// One planner action of the operator, performed as a sequence of behaviours of the body.
struct OperatorStep {
  twin::OperatorRequest request;
  Gesture gesture = Gesture::kNone;  // a gesture the HAR module must recognise
};

struct OperatorJob {
  planning::Assignment assignment;
  std::vector<OperatorStep> steps;
  std::size_t next = 0;
  int running_id = -1;
  int attempt = 1;
  double started = 0.0;
  // a gesture waiting for its recognition
  bool checking = false;
  double gesture_start = 0.0, deadline = 0.0;
};

struct RobotJob {
  planning::Assignment assignment;
  int id = 0;
  double started = 0.0;
};

report::Side SideOf(const std::string& group) {
  return group == "youbot" ? report::Side::kYoubot : report::Side::kBaxter;
}

class ScenarioRun {
 public:
  ScenarioRun(const twin::Cell& cell, const ScenarioConfig& config, std::uint64_t seed,
              const std::string& mode, report::RunRecorder& recorder, const ProgressFn& progress,
              RunObserver* observer)
      : cell_(cell),
        config_(config),
        seed_(seed),
        mode_(mode),
        recorder_(recorder),
        progress_(progress),
        observer_(observer),
        loop_(cell, config.control_period),
        places_(MakeCellPlaces(cell)),
        operator_rng_(SubSeed(seed, 1)),
        fault_rng_(SubSeed(seed, 2)),
        judgement_rng_(SubSeed(seed, 3)) {
    if (mode != "concurrent" && mode != "sequential") {
      throw std::invalid_argument("mode: expected concurrent or sequential, got '" + mode + "'");
    }
    const int objects = static_cast<int>(cell.objects().size());
    const auto start = Clock::now();
    model_ = std::make_shared<const planning::Model>(planning::LoadModel(
        mode == "sequential" ? config.sequential_graph : config.graph, objects));
    engine_ = std::make_unique<planning::Engine>(model_);
    const planning::TaskPlannerOptions planning_options{.sequential = mode == "sequential"};
    // the simulator's predictions, once the robots exist (until then: the file's costs)
    planner_ = std::make_unique<planning::TaskPlanner>(
        engine_.get(), planning_options,
        [this](const planning::Model& model, planning::ActionId action,
               planning::AgentId agent) -> std::optional<double> {
          if (model.agent(agent).human) return OperatorCost(model, action, agent);
          return predicted_ ? predicted_->cost(action, agent) : std::nullopt;
        });
    planner_->SetBeforeAllocation([this] { return UpdatePredictions(); });
    AddModuleTime(report::Side::kBaxter, report::Module::kTaskRepresentation, Since(start) / 2);
    AddModuleTime(report::Side::kYoubot, report::Module::kTaskRepresentation, Since(start) / 2);

    // The simulated operator.
    twin::OperatorModelConfig human;
    human.reaction_median_s = config.reaction_median;
    human.walk_speed_mean = config.walk_speed;
    human.sloppy_gesture_probability = config.sloppy_gesture;
    human.deviation_probability = config.deviation;
    // the operator walks around the cell's table
    human.obstacle_center = cell.config().table_position.head<2>();
    human.obstacle_half_size = cell.config().table_size.head<2>() / 2;
    operator_ = &loop_.controllers().Add(
        std::make_unique<twin::OperatorModel>(human, operator_rng_,
                                              twin::MakeOperatorWelds(cell, loop_.mutable_model())),
        loop_.model(), *loop_.data());
    // Scene perception (the motion-capture stand-in) on its own stream: stream 5.
    scene_ = std::make_unique<SceneFeed>(loop_.model(), config, SubSeed(seed, 5));
    robots_ = MakeRobotAgents(loop_, config, fault_rng_, *scene_);
    robots_->SetViewCallback([this](int view) { return TakeView(view); });
    predicted_ = std::make_unique<PredictedCosts>(robots_.get(), planning_options.failure_penalty);

    // The smartwatch and the gesture recogniser.
    twin::ImuSamplerConfig watch;
    watch.seed = SubSeed(seed, 4);
    imu_ = std::make_unique<twin::ImuSampler>(loop_.model(), watch, loop_.time());
    classifier_ = std::make_unique<perception::StreamingGestureClassifier>(
        perception::LoadGestureModels(config.har_models));

    perception::DefectInspectorConfig inspection;
    // tagged objects are read by their QR tags, visual ones classified from their surface
    inspection.mode = cell.config().objects.surface == "visual"
                          ? perception::InspectionMode::kVisual
                          : perception::InspectionMode::kTag;
    inspection.max_views = config.views;
    inspection.min_confidence = config.min_confidence;
    // the cylinder's proportions tell how far its axis is turned from the image plane (unwrap)
    inspection.visual.object_aspect =
        cell.config().objects.height / (2.0 * cell.config().objects.radius);
    inspector_ = std::make_unique<perception::DefectInspector>(inspection);
    results_.assign(cell.objects().size(), std::nullopt);
  }

  RunOutcome Run() {
    const auto wall_start = Clock::now();
    json objects = json::array();
    for (const twin::CellObject& object : cell_.objects()) {
      objects.push_back({{"name", object.name}, {"label", object.label}});
    }
    Event("run_started", {{"mode", mode_}, {"seed", seed_}, {"objects", objects}});
    const mjModel& m = loop_.model();
    const int decimation =
        std::max(1, static_cast<int>(std::lround(config_.control_period / m.opt.timestep)));
    double last_progress = 0.0;
    double last_report = -1e9;
    RunOutcome outcome;
    bool watching = !observer_ || observer_->OnStep(m, *loop_.data());
    bool interrupted = false;
    while (true) {
      // a stop request (SIGINT, SIGTERM: app/signals.h) ends the run before the next step
      if (StopRequested()) {
        interrupted = true;
        outcome.reason = "stopped by signal " + std::to_string(StopSignal());
        break;
      }
      if (!watching) {
        outcome.reason = "stopped by the observer";
        break;
      }
      if (!loop_.Step()) {
        outcome.reason = "MuJoCo warning: " + loop_.warnings();
        break;
      }
      if (observer_) watching = observer_->OnStep(m, *loop_.data());
      PollImu();
      scene_->Poll(*loop_.data());
      progress_made_ = false;
      HandleOperatorAcks();
      HandleRobotAcks();
      CheckGestures();
      if (loop_.steps() % decimation == 0) Plan();
      if (progress_made_) last_progress = loop_.time();
      if (engine_->solved()) {
        outcome.completed = true;
        break;
      }
      if (loop_.time() - last_progress > config_.stall_time) {
        outcome.reason = "no progress for " + std::to_string(config_.stall_time) +
                         " s of simulated time; " + DescribeState();
        break;
      }
      if (loop_.time() > config_.max_time) {
        outcome.reason = "simulated time limit " + std::to_string(config_.max_time) +
                         " s reached; " + DescribeState();
        break;
      }
      if (planner_->in_flight() == 0 && operator_jobs_.empty() &&
          (engine_->failed() || !(engine_->remaining_cost() < planning::kInfinity))) {
        outcome.reason =
            engine_->failed()
                ? "no feasible node or hyper-arc is left; " + DescribeState()
                : "no cooperation path is left (every alternative failed too often); " +
                      DescribeState();
        break;
      }
      if (progress_ && loop_.time() - last_report >= 10.0) {
        last_report = loop_.time();
        const double wall = Since(wall_start);
        progress_(InspectedCount(), static_cast<int>(cell_.objects().size()), loop_.time(),
                  wall > 0 ? loop_.time() / wall : 0.0);
      }
    }
    Event("scene_perception", scene_->Summary());
    AccountObjects();
    outcome.status = outcome.completed ? "completed" : interrupted ? "interrupted" : "stalled";
    outcome.total = loop_.time();
    outcome.steps = loop_.steps();
    outcome.wall = Since(wall_start);
    Event(
        "run_finished",
        {{"total", Round6(outcome.total)}, {"status", outcome.status}, {"reason", outcome.reason}});
    return outcome;
  }

 private:
  void Event(const std::string& type, json fields) {
    fields["t"] = Round6(loop_.time());
    fields["type"] = type;
    recorder_.Event(fields);
    if (observer_) observer_->OnEvent(fields);
  }

  void AddModuleTime(report::Side side, report::Module module, double seconds) {
    recorder_.AddModuleTime(side, module, seconds);
  }

  const std::string& AgentName(planning::AgentId agent) const { return model_->agent(agent).name; }
  const std::string& ActionName(const planning::Assignment& a) const {
    return model_->action(a.action).name;
  }

  json AssignmentFields(const planning::Assignment& a) const {
    return {{"agent", AgentName(a.agent)},
            {"action", ActionName(a)},
            {"graph", model_->graph(a.graph).name},
            {"arc", model_->arc(a.arc).name},
            {"object", a.object - 1}};
  }

  int InspectedCount() const {
    int count = 0;
    for (const planning::GraphId graph : model_->concurrent()) {
      if (planner_->group(graph) != "youbot" && engine_->met(model_->graph(graph).root)) ++count;
    }
    return count;
  }

  std::string DescribeState() const {
    std::string text = "in flight:";
    for (const planning::Assignment& a : planner_->assignments_in_flight()) {
      text += " [" + AgentName(a.agent) + ": " + ActionName(a) + " of " +
              model_->graph(a.graph).name + "]";
    }
    if (planner_->assignments_in_flight().empty()) text += " nothing";
    text += "; feasible elements " + std::to_string(engine_->feasible_count());
    return text;
  }

  // --- planning ---------------------------------------------------------------------------

  void Plan() {
    // Choices the world has decided (classification outcomes).
    {
      const auto start = Clock::now();
      for (const planning::ArcId arc : planner_->PendingChoices()) {
        const planning::Graph& graph = model_->graph(model_->arc(arc).graph);
        const int object = graph.object - 1;
        if (object < 0 || !results_[static_cast<std::size_t>(object)]) continue;
        // the perception label ("non_faulty") names the graph's choice arc ("classified non
        // faulty")
        std::string label = *results_[static_cast<std::size_t>(object)];
        std::replace(label.begin(), label.end(), '_', ' ');
        const std::string wanted = "classified " + label;
        if (model_->arc(arc).name == wanted && planner_->Resolve(arc).ok()) {
          progress_made_ = true;
          forecast_due_ = true;
          Event("graph", {{"graph", graph.name}, {"kind", "arc_solved"}, {"name", wanted}});
        }
      }
      AddModuleTime(report::Side::kBaxter, report::Module::kTaskRepresentation, Since(start));
    }
    const auto start = Clock::now();
    const double simulator_before = simulator_seconds_;
    std::vector<planning::Assignment> assignments = planner_->Assign();
    // the simulator's forecasts ran inside Assign: they count in their own row
    const double seconds = Since(start) - (simulator_seconds_ - simulator_before);
    AddModuleTime(report::Side::kBaxter, report::Module::kTaskPlanner, seconds / 2);
    AddModuleTime(report::Side::kYoubot, report::Module::kTaskPlanner, seconds / 2);
    for (const planning::Assignment& a : assignments) {
      json fields = AssignmentFields(a);
      fields["cost"] = Round6(a.cost);
      Event("suggestion", fields);
      if (model_->agent(a.agent).human) {
        StartOperatorJob(a);
      } else {
        StartRobotJob(a);
      }
    }
  }

  // The planner's before-allocation hook: new forecasts when the state changed since the last.
  // The operator is not forecast (the file's costs stand), but a person with both hands full
  // takes nothing more: an action that needs a free hand then costs kHandsFullCost more, so the
  // planner suggests putting something down first (suggested anyway, it is tried and fails).
  std::optional<double> OperatorCost(const planning::Model& model, planning::ActionId action,
                                     planning::AgentId agent) const {
    if (!hands_full_ || !NeedsFreeHand(model.action(action).name)) return std::nullopt;
    const planning::Action& a = model.action(action);
    for (std::size_t i = 0; i < a.agents.size(); ++i) {
      if (a.agents[i] == agent) return a.agent_costs[i] + kHandsFullCost;
    }
    return std::nullopt;
  }

  static bool NeedsFreeHand(const std::string& action) {
    return action == "take object" || action == "take from table" || action == "fetch object" ||
           action == "fetch dropped object";
  }

  bool UpdatePredictions() {
    const bool hands_full =
        operator_->held(twin::Side::kLeft) >= 0 && operator_->held(twin::Side::kRight) >= 0;
    const bool hands_changed = hands_full != hands_full_;
    hands_full_ = hands_full;
    if (!forecast_due_) return hands_changed;
    forecast_due_ = false;
    std::vector<InstanceForecast> forecasts;
    const bool changed = predicted_->Update(*engine_, *planner_, &forecasts) || hands_changed;
    for (const InstanceForecast& f : forecasts) {
      simulator_seconds_ += f.seconds;
      // each forecast action's share counts for its robot's side (a sequential instance has
      // both robots' actions)
      for (const InstanceForecast::Entry& e : f.entries) {
        AddModuleTime(SideOf(AgentName(e.agent).starts_with("youbot") ? "youbot" : "baxter"),
                      report::Module::kSimulator,
                      f.seconds / static_cast<double>(f.entries.size()));
      }
      json entries = json::array();
      for (const InstanceForecast::Entry& e : f.entries) {
        entries.push_back({{"agent", AgentName(e.agent)},
                           {"action", model_->action(e.action).name},
                           {"arc", model_->arc(model_->action(e.action).arc).name},
                           {"duration", Round6(e.forecast.duration)},
                           {"result", e.forecast.done ? "done" : e.forecast.reason},
                           {"success_probability", Round6(e.forecast.success_probability)},
                           {"cost", Round6(e.cost)}});
      }
      Event("prediction", {{"graph", model_->graph(f.instance).name}, {"actions", entries}});
    }
    return changed;
  }

  void Finish(const planning::Assignment& a, bool done, const std::string& reason,
              double duration) {
    forecast_due_ = true;
    json fields = AssignmentFields(a);
    fields["result"] = done ? "done" : "failed";
    fields["reason"] = reason;
    fields["duration"] = Round6(duration);
    Event("action_finished", fields);
    const auto start = Clock::now();
    if (done) {
      const planning::EventResult result = planner_->Done(a);
      if (!result.ok()) {
        Event("graph", {{"graph", model_->graph(a.graph).name},
                        {"kind", "event_rejected"},
                        {"name", result.message}});
      }
      if (engine_->solved(a.arc)) {
        Event("graph", {{"graph", model_->graph(a.graph).name},
                        {"kind", "arc_solved"},
                        {"name", model_->arc(a.arc).name}});
      }
    } else {
      planner_->Failed(a);
    }
    AddModuleTime(SideOf(planner_->group(a.graph)), report::Module::kTaskRepresentation,
                  Since(start));
    // Only a step forward is progress: a collaboration that keeps failing must stall out.
    if (done) progress_made_ = true;
  }

  // --- robots -----------------------------------------------------------------------------

  void StartRobotJob(const planning::Assignment& a) {
    RobotTask task;
    task.id = ++next_task_id_;
    task.agent = AgentName(a.agent);
    task.action = ActionName(a);
    task.arc = model_->arc(a.arc).name;
    task.object = a.object - 1;
    if (task.action == "check object status" && task.object >= 0) {
      inspector_->Reset();
      inspecting_ = task.object;
    }
    std::string reason;
    Event("action_started", AssignmentFields(a));
    if (!robots_->Start(task, &reason)) {
      Finish(a, false, "rejected: " + reason, 0.0);
      return;
    }
    robot_jobs_.push_back({a, task.id, loop_.time()});
  }

  void HandleRobotAcks() {
    while (std::optional<RobotAck> ack = robots_->PopAck()) {
      const auto job = std::find_if(robot_jobs_.begin(), robot_jobs_.end(),
                                    [&](const RobotJob& j) { return j.id == ack->id; });
      if (job == robot_jobs_.end()) continue;
      const planning::Assignment a = job->assignment;
      robot_jobs_.erase(job);
      const std::string& action = ActionName(a);
      if (!ack->done) {
        const std::string agent = AgentName(a.agent);
        if (ack->reason == "grasp_failed" || ack->reason == "object_dropped") {
          Event("fault", {{"kind", ack->reason == "grasp_failed" ? "grasp_failed" : "dropped"},
                          {"agent", agent},
                          {"object", a.object - 1}});
        }
        if (ack->reason == "object_dropped") BlockCarry(a);
      }
      if (ack->done && action == "check object status") FinishInspection(a);
      Finish(a, ack->done, ack->reason, ack->duration);
    }
  }

  // The youBot dropped the object: it cannot bring it any more; the operator picks it up.
  void BlockCarry(const planning::Assignment& a) {
    const planning::Graph& graph = model_->graph(a.graph);
    for (planning::ArcId arc = graph.first_arc; arc < graph.end_arc; ++arc) {
      const planning::Arc& spec = model_->arc(arc);
      for (int i = 0; i < spec.action_count; ++i) {
        const planning::ActionId action = spec.first_action + i;
        const std::string& name = model_->action(action).name;
        if (name == "move to operator" || name == "pick up gesture" || name == "open gripper") {
          planner_->Block(action);
        }
      }
    }
  }

  // --- perception -------------------------------------------------------------------------

  // Runs inside the physics step (the execution manager's tick, after mj_step1): the kinematics
  // the renderer draws are current, no mj_forward needed.
  bool TakeView(int view) {
    if (inspecting_ < 0) return true;
    if (!renderer_) {
      context_ = std::make_unique<twin::EglContext>();
      renderer_ = std::make_unique<twin::OffscreenRenderer>(*context_, loop_.model());
    } else if (!context_->IsCurrent()) {
      context_->MakeCurrent();  // an observer's renderer may have its own context current
    }
    const bool visual = cell_.config().objects.surface == "visual";
    const twin::Frame frame = renderer_->Render(loop_.data(), config_.inspection_camera,
                                                config_.view_width, config_.view_height,
                                                /*with_depth=*/true);
    // The object alone: pixels near the presenting distance (not the wooden table behind, which
    // is further than 0.5 m from the camera) that are not the gripper's grey fingers. Wood has
    // colour (saturation above about 15 %); a tag's modules are black or white, the fingers
    // mid-grey.
    cv::Mat near, hsv, coloured, tag_ink, tag_paper;
    cv::inRange(frame.depth, kPresentingDepth - kDepthBand, kPresentingDepth + kDepthBand, near);
    cv::cvtColor(frame.bgr, hsv, cv::COLOR_BGR2HSV);
    cv::inRange(hsv, cv::Scalar(0, 40, 0), cv::Scalar(180, 255, 255), coloured);
    cv::Mat mask = near & coloured;
    if (!visual) {
      cv::inRange(hsv, cv::Scalar(0, 0, 0), cv::Scalar(180, 255, 50), tag_ink);
      cv::inRange(hsv, cv::Scalar(0, 0, 190), cv::Scalar(180, 255, 255), tag_paper);
      mask |= near & (tag_ink | tag_paper);
    }
    inspector_->AddView(frame.bgr, view, mask);
    return inspector_->Done();
  }

  void FinishInspection(const planning::Assignment& a) {
    const int object = a.object - 1;
    if (object < 0) return;
    perception::InspectionResult result = inspector_->Result();
    std::string label = perception::ToString(result.label);
    const std::string truth = cell_.objects()[static_cast<std::size_t>(object)].label;
    std::uniform_real_distribution<double> uniform(0.0, 1.0);
    if (uniform(fault_rng_) < config_.misclassification) {
      // An injected wrong answer: the next label in faulty -> non_faulty -> na -> faulty.
      label = label == "faulty" ? "non_faulty" : label == "non_faulty" ? "na" : "faulty";
      Event("fault", {{"kind", "misclassified"}, {"agent", "perception"}, {"object", object}});
    }
    json views = json::array();
    for (const int v : result.views_used) views.push_back(v);
    Event("perception", {{"object", object},
                         {"result", label},
                         {"confidence", Round6(result.confidence)},
                         {"views", views},
                         {"truth", truth}});
    results_[static_cast<std::size_t>(object)] = label;
    inspecting_ = -1;
  }

  void PollImu() {
    if (const std::optional<perception::ImuSample> sample = imu_->Poll(*loop_.data())) {
      if (const std::optional<perception::GestureEvent> event = classifier_->Push(*sample)) {
        recognised_.push_back(*event);
        if (recognised_.size() > 32) recognised_.pop_front();
      }
    }
  }

  // --- the operator -----------------------------------------------------------------------

  std::vector<OperatorStep> OperatorPlan(const planning::Assignment& a) {
    const std::string& action = ActionName(a);
    const std::string& arc = model_->arc(a.arc).name;
    const int object = a.object - 1;
    using B = twin::Behaviour;
    // The hand that holds this object, else a free one (right first: the watch's hand), so the
    // operator can carry one object while taking another.
    twin::Side side = twin::Side::kRight;
    if (operator_->held(twin::Side::kLeft) == object && object >= 0) {
      side = twin::Side::kLeft;
    } else if (operator_->held(twin::Side::kRight) != object &&
               operator_->held(twin::Side::kRight) >= 0) {
      side = twin::Side::kLeft;
    }
    auto step = [&](B behaviour) {
      OperatorStep s;
      s.request.behaviour = behaviour;
      s.request.object = object;
      s.request.side = side;
      return s;
    };
    auto walk = [&](const Eigen::Vector3d& base) {
      OperatorStep s = step(B::kWalk);
      s.request.base = base;
      return s;
    };
    std::vector<OperatorStep> steps;
    if (action == "pick up gesture") {
      OperatorStep s = step(B::kPickUpGesture);
      s.request.side = twin::Side::kRight;  // the smartwatch's arm
      s.gesture = Gesture::kPickUp;
      steps.push_back(s);
    } else if (action == "take object" && arc == "hand over") {
      steps.push_back(walk(places_.operator_at_youbot));
      steps.push_back(step(B::kTake));
    } else if (action == "put down") {
      // A retry after the gesture went unrecognised finds the object already on the table:
      // only the gesture is repeated.
      const bool holding = object >= 0 && (operator_->held(twin::Side::kLeft) == object ||
                                           operator_->held(twin::Side::kRight) == object);
      if (holding) {
        steps.push_back(walk(places_.operator_base));
        OperatorStep put = step(B::kPutDown);
        put.request.point = FreeTableSpot(object);
        steps.push_back(put);
      }
      OperatorStep s = step(B::kPutDownGesture);
      s.request.side = twin::Side::kRight;
      s.gesture = Gesture::kPutDown;
      steps.push_back(s);
    } else if (action == "fetch object" || action == "fetch dropped object") {
      OperatorStep s = step(B::kFetch);
      s.request.base = places_.operator_base;
      steps.push_back(s);
    } else if (action == "take object" || action == "take from table") {
      // from Baxter's right gripper (na), which holds it out over the table, or from the table
      // where Baxter could not grasp it: from the station
      steps.push_back(walk(places_.operator_base));
      steps.push_back(step(B::kTake));
    } else if (action == "inspect by hand") {
      steps.push_back(step(B::kInspect));
    } else if (action == "put into box") {
      // The operator's own assessment: a tag's label when there is one, a judgement otherwise.
      const std::string& truth = cell_.objects()[static_cast<std::size_t>(object)].label;
      const bool faulty =
          truth == "FAULTY" || (truth == "NA" && std::bernoulli_distribution(0.5)(judgement_rng_));
      OperatorStep s = step(B::kPutIntoBox);
      s.request.point = faulty ? places_.faulty_box_top : places_.non_faulty_box_top;
      steps.push_back(s);
      steps.push_back(walk(places_.operator_base));
    } else if (action == "final check") {
      // The final check looks into the boxes. An object in the wrong one (a wrong reading: the
      // operator reads the tag, or judges the surface, by eye) is taken out and put into the
      // right one.
      bool moved = false;
      for (int i = 0; i < static_cast<int>(cell_.objects().size()); ++i) {
        const std::string& truth = cell_.objects()[static_cast<std::size_t>(i)].label;
        const std::string in = BoxHolding(i);
        const std::string right = truth == "FAULTY"       ? "faulty_box"
                                  : truth == "NON_FAULTY" ? "non_faulty_box"
                                                          : in;  // na: the operator's own call
        if (in.empty() || in == right) continue;
        Event("fault", {{"kind", "misplaced"}, {"agent", "operator"}, {"object", i}, {"in", in}});
        OperatorStep fetch = step(B::kFetch);
        fetch.request.object = i;
        fetch.request.base = places_.operator_base;
        steps.push_back(fetch);
        OperatorStep put = step(B::kPutIntoBox);
        put.request.object = i;
        put.request.point =
            right == "faulty_box" ? places_.faulty_box_top : places_.non_faulty_box_top;
        steps.push_back(put);
        moved = true;
      }
      if (moved) steps.push_back(walk(places_.operator_base));
      steps.push_back(step(B::kFinalCheck));
    } else {
      throw std::invalid_argument(config_.graph + ": operator action '" + action +
                                  "' has no behaviour in the twin");
    }
    if (operator_->DrawDeviation()) {
      // The operator does not follow the suggestion at once: a look around first.
      OperatorStep idle = step(B::kIdle);
      idle.request.duration =
          2.0 + 3.0 * std::uniform_real_distribution<double>(0, 1)(operator_rng_);
      steps.insert(steps.begin(), idle);
      Event("deviation", {{"agent", "operator"}, {"action", action}});
    }
    return steps;
  }

  void StartOperatorJob(const planning::Assignment& a) {
    OperatorJob job;
    job.assignment = a;
    job.steps = OperatorPlan(a);
    job.started = loop_.time();
    Event("action_started", AssignmentFields(a));
    operator_jobs_.push_back(std::move(job));
    AdvanceOperator();
  }

  // Where the operator puts `object` down for Baxter: its own spot (the two spots alternate by
  // object, so the next object does not land on one Baxter has not picked yet), else the first
  // spot clear of every other object (a recovery reorders the objects: two met on one spot and
  // Baxter's fingers closed on both).
  Eigen::Vector3d FreeTableSpot(int object) const {
    const mjData& d = loop_.data();
    const auto clear = [&](const Eigen::Vector3d& spot) {
      for (std::size_t i = 0; i < cell_.objects().size(); ++i) {
        if (static_cast<int>(i) == object) continue;
        const int body = cell_.objects()[i].body;
        const Eigen::Vector3d p(d.xpos[3 * body], d.xpos[3 * body + 1], d.xpos[3 * body + 2]);
        if ((p - spot).norm() < kSpotClearance) return false;
      }
      return true;
    };
    for (const Eigen::Vector3d& spot :
         {places_.table_spot(object), places_.table_spot(object + 1), places_.spare_table_spot()}) {
      if (clear(spot)) return spot;
    }
    return places_.table_spot(object);
  }

  // Linear speed of object `index`'s free body, m/s.
  double ObjectSpeed(int index) const {
    const mjModel& m = loop_.model();
    const int joint = m.body_jntadr[cell_.objects()[static_cast<std::size_t>(index)].body];
    if (joint < 0) return 0.0;
    const mjtNum* v = loop_.data().qvel + m.jnt_dofadr[joint];
    return std::sqrt(v[0] * v[0] + v[1] * v[1] + v[2] * v[2]);
  }

  // Starts the next step of the front job when the body is free.
  void AdvanceOperator() {
    while (!operator_jobs_.empty() && !operator_->busy()) {
      OperatorJob& job = operator_jobs_.front();
      if (job.running_id >= 0 || job.checking) return;
      if (job.next >= job.steps.size()) {
        const planning::Assignment a = job.assignment;
        const double duration = loop_.time() - job.started;
        operator_jobs_.pop_front();
        Finish(a, true, "", duration);
        continue;
      }
      // A dropped object first comes to rest (it falls, bounces and rolls): the operator
      // watches it settle, up to kSettleTimeout, before going for it.
      const twin::OperatorRequest& next = job.steps[job.next].request;
      if (next.behaviour == twin::Behaviour::kFetch && next.object >= 0 &&
          ObjectSpeed(next.object) > kRestSpeed && loop_.time() - job.started < kSettleTimeout) {
        return;
      }
      const twin::StartResult started =
          operator_->Start(job.steps[job.next].request, *loop_.data());
      if (!started.accepted) {
        const planning::Assignment a = job.assignment;
        const double duration = loop_.time() - job.started;
        operator_jobs_.pop_front();
        Finish(a, false, "operator: " + started.reason, duration);
        continue;
      }
      job.running_id = started.id;
      return;
    }
  }

  void HandleOperatorAcks() {
    while (std::optional<twin::OperatorAck> ack = operator_->PopAck()) {
      if (operator_jobs_.empty() || operator_jobs_.front().running_id != ack->id) continue;
      OperatorJob& job = operator_jobs_.front();
      job.running_id = -1;
      if (ack->result != twin::AckResult::kDone) {
        const planning::Assignment a = job.assignment;
        const double duration = loop_.time() - job.started;
        operator_jobs_.pop_front();
        Finish(a, false, "operator: " + std::string(ack->reason), duration);
        continue;
      }
      if (job.steps[job.next].gesture != Gesture::kNone) {
        job.checking = true;
        job.gesture_start = ack->gesture_start;
        job.deadline = ack->gesture_end + config_.recognition_window;
      } else {
        ++job.next;
      }
    }
    AdvanceOperator();
  }

  void CheckGestures() {
    if (operator_jobs_.empty() || !operator_jobs_.front().checking) return;
    OperatorJob& job = operator_jobs_.front();
    const Gesture expected = job.steps[job.next].gesture;
    std::string seen = "none";
    for (const perception::GestureEvent& event : recognised_) {
      if (event.window_end_s < job.gesture_start - 0.25) continue;
      seen = event.gesture;
      if (event.gesture == GestureName(expected)) break;
    }
    const bool recognised = seen == GestureName(expected);
    if (!recognised && loop_.time() < job.deadline) return;
    Event("gesture", {{"gesture", GestureName(expected)},
                      {"performed", true},
                      {"recognised", seen},
                      {"attempt", job.attempt}});
    job.checking = false;
    recognised_.clear();
    if (recognised) {
      ++job.next;
      job.attempt = 1;
    } else {
      Event("fault", {{"kind", "gesture_missed"},
                      {"agent", "operator"},
                      {"object", job.assignment.object - 1}});
      if (job.attempt >= config_.gesture_attempts) {
        const planning::Assignment a = job.assignment;
        const double duration = loop_.time() - job.started;
        operator_jobs_.pop_front();
        Finish(a, false, "gesture not recognised", duration);
      } else {
        ++job.attempt;  // the operator repeats the gesture
      }
    }
    AdvanceOperator();
  }

  // --- the end ----------------------------------------------------------------------------

  // The name of the box object `index` lies in, or "" when it is in none.
  std::string BoxHolding(int index) const {
    const mjData& d = loop_.data();
    const int body = cell_.objects()[static_cast<std::size_t>(index)].body;
    const Eigen::Vector3d p(d.xpos[3 * body], d.xpos[3 * body + 1], d.xpos[3 * body + 2]);
    for (const twin::BoxConfig& box : cell_.config().boxes) {
      if (std::abs(p.x() - box.position.x()) < box.size.x() / 2 &&
          std::abs(p.y() - box.position.y()) < box.size.y() / 2 && p.z() < box.size.z()) {
        return box.name;
      }
    }
    return "";
  }

  void AccountObjects() {
    const mjData& d = *loop_.data();
    for (std::size_t i = 0; i < cell_.objects().size(); ++i) {
      const twin::CellObject& object = cell_.objects()[i];
      const Eigen::Vector3d p(d.xpos[3 * object.body], d.xpos[3 * object.body + 1],
                              d.xpos[3 * object.body + 2]);
      std::string where = BoxHolding(static_cast<int>(i)), why;
      if (where.empty()) where = "operator";
      if (where == "operator") {
        // the axis's tilt from the vertical (either way up) tells a fallen object from a standing
        // one
        const double tilt =
            std::acos(std::min(std::abs(d.xmat[9 * object.body + 8]), 1.0)) * 180.0 / M_PI;
        char at[96];
        std::snprintf(at, sizeof(at), "(at %.3f, %.3f, %.3f, tilted %.0f deg)", p.x(), p.y(), p.z(),
                      tilt);
        why = std::string("left with the operator: not in a box at the end of the run ") + at;
      } else if ((where == "faulty_box") != (object.label == "FAULTY") && object.label != "NA") {
        why = "in the wrong box";
      }
      Event("object_final", {{"object", static_cast<int>(i)},
                             {"label", object.label},
                             {"where", where},
                             {"why", why}});
    }
  }

  const twin::Cell& cell_;
  const ScenarioConfig& config_;
  std::uint64_t seed_;
  std::string mode_;
  report::RunRecorder& recorder_;
  ProgressFn progress_;
  RunObserver* observer_ = nullptr;
  twin::PhysicsLoop loop_;
  CellPlaces places_;
  std::mt19937_64 operator_rng_, fault_rng_, judgement_rng_;
  std::shared_ptr<const planning::Model> model_;
  std::unique_ptr<planning::Engine> engine_;
  std::unique_ptr<planning::TaskPlanner> planner_;
  std::unique_ptr<PredictedCosts> predicted_;
  bool forecast_due_ = true;        // the state changed since the last forecasts
  bool hands_full_ = false;         // the operator holds an object in each hand
  double simulator_seconds_ = 0.0;  // wall-clock time of the forecasts so far
  twin::OperatorModel* operator_ = nullptr;
  std::unique_ptr<SceneFeed> scene_;
  std::unique_ptr<RobotAgents> robots_;
  std::unique_ptr<twin::ImuSampler> imu_;
  std::unique_ptr<perception::StreamingGestureClassifier> classifier_;
  std::unique_ptr<perception::DefectInspector> inspector_;
  std::unique_ptr<twin::EglContext> context_;
  std::unique_ptr<twin::OffscreenRenderer> renderer_;
  std::deque<OperatorJob> operator_jobs_;
  std::vector<RobotJob> robot_jobs_;
  std::deque<perception::GestureEvent> recognised_;
  std::vector<std::optional<std::string>> results_;
  int inspecting_ = -1;
  int next_task_id_ = 0;
  bool progress_made_ = false;
};

}  // namespace

RunOutcome RunScenario(const twin::Cell& cell, const ScenarioConfig& config, std::uint64_t seed,
                       const std::string& mode, report::RunRecorder& recorder,
                       const ProgressFn& progress, RunObserver* observer) {
  recorder.SetModelHash(cell.ModelHash());
  ScenarioRun run(cell, config, seed, mode, recorder, progress, observer);
  return run.Run();
}

}  // namespace conchrc::app
