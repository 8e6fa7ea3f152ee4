// The run loop of the inspection scenario and the planners' glue: each physics step, the
// operator's and the robots' acknowledgements go into the graphs, and at the control rate the
// task planner's suggestions go to the agents. The parts it composes have their own files:
// the typed actions (action_table.h), what the planner allocates by (planning_costs.h), the
// robots (robot_agents.h, execution_adapter.h), the simulated operator (simulated_operator.h,
// behind operator_agent.h), the inspection station (inspection_station.h) and the end-of-run
// audit (run_audit.h).
#include "app/scenario/scenario_run.h"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <map>
#include <memory>
#include <optional>
#include <random>
#include <stdexcept>
#include <string>
#include <vector>

#include "app/scenario/action_table.h"
#include "app/scenario/execution_adapter.h"
#include "app/scenario/inspection_station.h"
#include "app/scenario/operator_agent.h"
#include "app/scenario/planning_costs.h"
#include "app/scenario/robot_agents.h"
#include "app/scenario/run_audit.h"
#include "app/scenario/twin_backend.h"
#include "app/signals.h"
#include "planning/engine.h"
#include "planning/task_planner.h"
#include "planning/yaml_format.h"

namespace conchrc::app {
namespace {

using Clock = std::chrono::steady_clock;
using nlohmann::json;
using report::Round6;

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
  ScenarioRun(ScenarioBackend& backend, const ScenarioConfig& config, std::uint64_t seed,
              report::PlanningMode mode, report::RunRecorder& recorder, const ProgressFn& progress,
              RunObserver* observer)
      : cell_(backend.loop.cell()),
        config_(config),
        seed_(seed),
        mode_(mode),
        recorder_(recorder),
        progress_(progress),
        observer_(observer),
        loop_(backend.loop),
        operator_rng_(SubSeed(seed, 1)),
        fault_rng_(SubSeed(seed, 2)),
        judgement_rng_(SubSeed(seed, 3)),
        event_fn_(
            [this](const std::string& type, json fields) { Event(type, std::move(fields)); }) {
    loop_.AttachEvents(event_fn_);
    const int objects = static_cast<int>(cell_.objects().size());
    const auto start = Clock::now();
    model_ = std::make_shared<const planning::Model>(
        planning::LoadModel(config.GraphFor(mode), objects));
    // every action resolved once: a graph naming one nothing performs is refused here
    table_ = std::make_unique<const ActionTable>(ActionTable::Build(*model_));
    engine_ = std::make_unique<planning::Engine>(model_);
    const planning::TaskPlannerOptions planning_options{
        .sequential = mode == report::PlanningMode::kSequential};
    // the planning costs (planning_costs.h), once the robots exist (until then: the file's costs)
    planner_ = std::make_unique<planning::TaskPlanner>(
        engine_.get(), planning_options,
        [this](const planning::Model&, planning::ActionId action,
               planning::AgentId agent) -> std::optional<double> {
          return costs_ ? costs_->Cost(action, agent) : std::nullopt;
        });
    planner_->SetBeforeAllocation(
        [this] { return costs_->BeforeAllocation(operator_->hands_full(), *engine_, *planner_); });
    // over real robots: what waits for a forecast running in the background
    planner_->SetDeferred(
        [this](planning::GraphId instance) { return costs_->deferred(instance); });
    AddModuleTime(report::Side::kBaxter, report::Module::kTaskRepresentation, Since(start) / 2);
    AddModuleTime(report::Side::kYoubot, report::Module::kTaskRepresentation, Since(start) / 2);

    // The operator (the simulated one's body is the first controller after the loop's own),
    // with the smartwatch on stream 4.
    operator_ = backend.make_operator(
        loop_,
        OperatorContext{config, operator_rng_, judgement_rng_, SubSeed(seed, 4), event_fn_,
                        [this](int id, bool done, const std::string& reason, double duration) {
                          OperatorFinished(id, done, reason, duration);
                        }});
    // Scene perception (the motion-capture stand-in) on its own stream: stream 5.
    scene_ = std::make_unique<SceneFeed>(loop_.model(), config, SubSeed(seed, 5));
    robots_ = MakeRobotAgents(loop_, config, fault_rng_, *scene_);
    station_ =
        std::make_unique<InspectionStation>(cell_, backend.camera, config, fault_rng_, event_fn_);
    robots_->SetViewCallback([this](int view) { return station_->TakeView(view); });
    costs_ = std::make_unique<PlanningCosts>(
        *model_, *table_, robots_.get(), planning_options.failure_penalty, recorder_, event_fn_);
  }

  RunOutcome Run() {
    const auto wall_start = Clock::now();
    json objects = json::array();
    for (const twin::CellObject& object : cell_.objects()) {
      objects.push_back({{"name", object.name}, {"label", perception::Payload(object.label)}});
    }
    Event("run_started",
          {{"mode", report::ToString(mode_)}, {"seed", seed_}, {"objects", objects}});
    double last_progress = 0.0;
    double last_report = -1e9;
    RunOutcome outcome;
    // observers (video, viewer) render the cell's model with the full images of its textures
    // (Cell::textures(), given to them apart: twin/render_model.h)
    bool watching = !observer_ || observer_->OnStep(cell_.model(), *loop_.data());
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
      const LoopStatus status = loop_.Step();
      if (status == LoopStatus::kFailed) {
        outcome.reason = loop_.status_text();
        break;
      }
      if (observer_) watching = observer_->OnStep(cell_.model(), *loop_.data());
      if (status == LoopStatus::kPaused) {
        if (!paused_) Event("paused", {{"reason", loop_.status_text()}});
        paused_ = true;
        last_progress = loop_.time();  // held by the watchdog: not a stall
        continue;
      }
      if (paused_) Event("resumed", json::object());
      paused_ = false;
      operator_->Sense();
      scene_->Poll(*loop_.data());
      progress_made_ = false;
      operator_->PollActions();
      HandleRobotAcks();
      operator_->PollGestures();
      if (loop_.plan_due()) Plan();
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
      if (planner_->in_flight() == 0 && operator_->idle() &&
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
    if (json loop = loop_.Summary(); !loop.is_null()) Event("loop", std::move(loop));
    Event("scene_perception", scene_->Summary());
    const std::vector<std::string> wrong =
        AuditObjects(cell_, loop_.model(), *loop_.data(), event_fn_);
    // A solved graph is not a completion while the cell says otherwise: an object that fell
    // beside its box after the operator's last look is lost, and the run must not read as done.
    const bool unsorted = outcome.completed && !wrong.empty();
    if (unsorted) {
      outcome.completed = false;
      outcome.reason = "the graph is solved but not every object is in its box:";
      for (const std::string& w : wrong) outcome.reason += " " + w + ";";
      outcome.reason.pop_back();
    }
    outcome.status = outcome.completed ? "completed"
                     : unsorted        ? "unsorted"
                     : interrupted     ? "interrupted"
                                       : "stalled";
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
  std::string_view ActionName(const planning::Assignment& a) const {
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
      text += " [" + AgentName(a.agent) + ": " + std::string(ActionName(a)) + " of " +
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
        if (object < 0) continue;
        const std::optional<perception::InspectionLabel> reading = station_->reading(object);
        if (!reading) continue;
        // the reading solves the choice arc it names ("classified non faulty")
        if (table_->classified_as(arc) == *reading && planner_->Resolve(arc).ok()) {
          progress_made_ = true;
          costs_->StateChanged();
          Event("graph",
                {{"graph", graph.name}, {"kind", "arc_solved"}, {"name", model_->arc(arc).name}});
        }
      }
      AddModuleTime(report::Side::kBaxter, report::Module::kTaskRepresentation, Since(start));
    }
    const auto start = Clock::now();
    const double simulator_before = costs_->inline_seconds();
    std::vector<planning::Assignment> assignments = planner_->Assign();
    // the simulator's forecasts ran inside Assign (unless in the background): they count in
    // their own row
    const double seconds = Since(start) - (costs_->inline_seconds() - simulator_before);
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

  void Finish(const planning::Assignment& a, bool done, const std::string& reason,
              double duration) {
    costs_->StateChanged();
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

  // --- the operator -----------------------------------------------------------------------

  void StartOperatorJob(const planning::Assignment& a) {
    OperatorTask task;
    task.id = ++next_operator_id_;
    task.action = table_->performance(a.action, a.agent).behaviour;
    task.object = a.object - 1;
    task.name = ActionName(a);
    operator_->Start(task);
    Event("action_started", AssignmentFields(a));
    operator_jobs_.emplace(task.id, a);
    operator_->Advance();
  }

  void OperatorFinished(int id, bool done, const std::string& reason, double duration) {
    const auto job = operator_jobs_.find(id);
    if (job == operator_jobs_.end()) return;
    const planning::Assignment a = job->second;
    operator_jobs_.erase(job);
    Finish(a, done, reason, duration);
  }

  // --- robots -----------------------------------------------------------------------------

  void StartRobotJob(const planning::Assignment& a) {
    const Performance& way = table_->performance(a.action, a.agent);
    RobotTask task;
    task.id = ++next_task_id_;
    task.agent = way.robot;
    task.request = way.request;
    task.request.object = a.object - 1;
    if (table_->entry(a.action).inspection && task.request.object >= 0) {
      station_->Begin(task.request.object);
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
      if (!ack->done) {
        const bool missed = ack->reason == control::FailReason::kGraspFailed;
        const bool dropped = ack->reason == control::FailReason::kObjectDropped;
        if (missed || dropped) {
          Event("fault", {{"kind", missed ? "grasp_failed" : "dropped"},
                          {"agent", AgentName(a.agent)},
                          {"object", a.object - 1}});
        }
        if (dropped) BlockCarry(a);
      }
      if (ack->done && table_->entry(a.action).inspection) station_->Finish(a.object - 1);
      Finish(a, ack->done, ack->reason_text(), ack->duration);
    }
  }

  // The youBot dropped the object: it cannot bring it any more; the operator picks it up.
  void BlockCarry(const planning::Assignment& a) {
    const planning::Graph& graph = model_->graph(a.graph);
    for (planning::ArcId arc = graph.first_arc; arc < graph.end_arc; ++arc) {
      const planning::Arc& spec = model_->arc(arc);
      for (int i = 0; i < spec.action_count; ++i) {
        const planning::ActionId action = spec.first_action + i;
        if (table_->entry(action).blocked_after_drop) planner_->Block(action);
      }
    }
  }

  const twin::Cell& cell_;
  const ScenarioConfig& config_;
  std::uint64_t seed_;
  report::PlanningMode mode_;
  report::RunRecorder& recorder_;
  ProgressFn progress_;
  RunObserver* observer_ = nullptr;
  ScenarioLoop& loop_;
  std::mt19937_64 operator_rng_, fault_rng_, judgement_rng_;
  EventFn event_fn_;
  std::shared_ptr<const planning::Model> model_;
  std::unique_ptr<const ActionTable> table_;
  std::unique_ptr<planning::Engine> engine_;
  std::unique_ptr<planning::TaskPlanner> planner_;
  std::unique_ptr<PlanningCosts> costs_;  // once the robots exist (until then: the file's costs)
  std::unique_ptr<OperatorAgent> operator_;
  std::unique_ptr<SceneFeed> scene_;
  std::unique_ptr<RobotAgents> robots_;
  std::unique_ptr<InspectionStation> station_;
  std::map<int, planning::Assignment> operator_jobs_;  // by OperatorTask::id
  std::vector<RobotJob> robot_jobs_;
  int next_task_id_ = 0;
  int next_operator_id_ = 0;
  bool progress_made_ = false;
  bool paused_ = false;  // the loop held the robots at the last step
};

}  // namespace

RunOutcome RunScenario(const twin::Cell& cell, const ScenarioConfig& config, std::uint64_t seed,
                       report::PlanningMode mode, report::RunRecorder& recorder,
                       const ProgressFn& progress, RunObserver* observer) {
  TwinBackend twin(cell, config.control_period);
  ScenarioBackend backend = twin.backend();
  return RunScenario(backend, config, seed, mode, recorder, progress, observer);
}

RunOutcome RunScenario(ScenarioBackend& backend, const ScenarioConfig& config, std::uint64_t seed,
                       report::PlanningMode mode, report::RunRecorder& recorder,
                       const ProgressFn& progress, RunObserver* observer) {
  recorder.SetModelHash(backend.loop.cell().ModelHash());
  ScenarioRun run(backend, config, seed, mode, recorder, progress, observer);
  return run.Run();
}

}  // namespace conchrc::app
