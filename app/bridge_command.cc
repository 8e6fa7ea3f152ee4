#include "app/bridge_command.h"

#include <algorithm>
#include <chrono>
#include <cstdio>
#include <iostream>
#include <map>
#include <memory>
#include <nlohmann/json.hpp>
#include <optional>
#include <stdexcept>
#include <string>
#include <utility>

#include "app/batch.h"
#include "app/bridge_backend.h"
#include "app/bridge_operator.h"
#include "app/cli_checks.h"
#include "app/scenario/scenario_config.h"
#include "app/scenario/scenario_run.h"
#include "app/scenario_command.h"
#include "app/signals.h"
#include "bridge/bridge_config.h"
#include "bridge/ros_messages.h"
#include "bridge/ros_node.h"
#include "twin/cell.h"

namespace conchrc::app {
namespace {

using nlohmann::json;

// `conchrc bridge`'s exit code when Baxter does not read back as enabled in time.
constexpr int kExitNotEnabled = 4;

// Baxter's enable, as baxter_tools' `enable_robot.py -e` does it: after the robot's first state
// (baxter.state, AssemblyState) true on baxter.enable (std_msgs/Bool), sent again every 0.1 s
// (a message sent before the robot's subscription is connected is lost) until the state reads
// enabled; false on the same topic at the end, after the robots' stop frame (a disabled Baxter's
// joints hold and its commands are refused).
class BaxterEnable {
 public:
  BaxterEnable(bridge::RosNode& node, const bridge::BaxterBridgeConfig& config)
      : node_(node),
        config_(config),
        enable_(node.Advertise<bridge::BoolMsg>(config.enable, 10)),
        state_(node.Subscribe<bridge::AssemblyStateMsg>(
            config.state, 10, [this](const bridge::AssemblyStateMsg& m) { last_ = m; })) {}
  BaxterEnable(const BaxterEnable&) = delete;
  BaxterEnable& operator=(const BaxterEnable&) = delete;
  // an exception or an early return: Baxter is still disabled at the end
  ~BaxterEnable() {
    try {
      Disable();
    } catch (const std::exception& error) {
      std::cerr << "bridge: Baxter's disable not sent: " << error.what() << '\n';
    }
  }

  // Returns once Baxter reads enabled. Throws ExitStatus: kExitNotEnabled when it does not
  // within enable_timeout (wall), 128 + N on a stop request; Baxter is disabled again first.
  void Enable() {
    using Clock = std::chrono::steady_clock;
    const Clock::time_point deadline =
        Clock::now() + std::chrono::duration_cast<Clock::duration>(
                           std::chrono::duration<double>(config_.enable_timeout));
    Clock::time_point next_send = Clock::now();
    while (Clock::now() < deadline && !StopRequested() && node_.ok()) {
      // sent even to a Baxter that reads enabled already: it is disabled at the end either way
      if (last_ && Clock::now() >= next_send) {
        enable_.Publish({true});
        sent_ = true;
        next_send = Clock::now() + std::chrono::milliseconds(100);
      }
      if (sent_ && last_->enabled) {
        std::cerr << "bridge: Baxter enabled (" << config_.state << ")\n";
        return;
      }
      node_.SpinFor(0.01);
    }
    Disable();
    if (StopRequested()) {
      throw ExitStatus(kExitSignalBase + StopSignal(), "interrupted before Baxter was enabled");
    }
    std::string state = "no message";
    if (last_) {
      const bridge::AssemblyStateMsg& m = *last_;
      state = "enabled " + std::to_string(m.enabled) + ", stopped " + std::to_string(m.stopped) +
              ", error " + std::to_string(m.error) + ", estop_button " +
              std::to_string(m.estop_button) + ", estop_source " + std::to_string(m.estop_source);
    }
    char timeout[32];
    std::snprintf(timeout, sizeof timeout, "%g", config_.enable_timeout);
    throw ExitStatus(kExitNotEnabled, "Baxter did not enable within baxter.enable_timeout (" +
                                          std::string(timeout) + " s) after true on " +
                                          config_.enable + " (" + config_.state + ": " + state +
                                          "); nothing was commanded");
  }

  // False on the enable topic (once, and only after an enable was sent), then 0.2 s of message
  // handling so that it goes out before the node shuts down.
  void Disable() {
    if (!sent_) return;
    sent_ = false;
    enable_.Publish({false});
    node_.SpinFor(0.2);
    std::cerr << "bridge: Baxter disabled (" << config_.enable << " false)\n";
  }

 private:
  bridge::RosNode& node_;
  bridge::BaxterBridgeConfig config_;
  bridge::Publisher<bridge::BoolMsg> enable_;
  bridge::Subscription state_;
  std::optional<bridge::AssemblyStateMsg> last_;
  bool sent_ = false;
};

struct BridgeOptions {
  ScenarioCommandOptions scenario;
  std::string bridge_file;  // empty: models/bridge/paper_cell.yaml
  bool dry_run = false;
  std::string node_name = "conchrc_bridge";
  double wait_for_master = 10.0;  // s wall
  std::string topic_prefix = "/conchrc";
  std::string record_bag;  // empty: no bag
  bool forecasts_inline = false;
};

// The planners' state for people watching with ROS tools (std_msgs/String JSON): every event
// of the run on <prefix>/events as it is logged, and on <prefix>/state (latched) the present
// suggestion, each agent's action, the graph arcs solved so far and whether the robots are held.
// Opens the camera's subscription when an inspection is suggested, closes it when it ends.
class PlannerStatePublisher final : public RunObserver {
 public:
  PlannerStatePublisher(bridge::RosNode& node, const std::string& prefix, BridgeCamera& camera)
      : events_(node.Advertise<bridge::StringMsg>(prefix + "/events", 100)),
        state_(node.Advertise<bridge::StringMsg>(prefix + "/state", 1, /*latch=*/true)),
        camera_(camera) {
    state_json_ = {{"t", 0.0},
                   {"suggestion", nullptr},
                   {"agents", json::object()},
                   {"solved", json::array()},
                   {"paused", false}};
  }
  bool OnStep(const mjModel& /*model*/, const mjData& /*data*/) override { return true; }
  void OnEvent(const json& event) override {
    events_.Publish({event.dump()});
    const std::string type = event.value("type", "");
    bool changed = true;
    if (type == "suggestion") {
      state_json_["suggestion"] = event;
      // an inspection: the images are coming by its first settled view
      if (event.value("action", "") == "check object status") camera_.Open();
    } else if (type == "action_started") {
      state_json_["agents"][event.value("agent", "")] = {{"action", event.value("action", "")},
                                                         {"graph", event.value("graph", "")},
                                                         {"object", event.value("object", -1)},
                                                         {"since", event.value("t", 0.0)}};
    } else if (type == "action_finished") {
      state_json_["agents"][event.value("agent", "")] = nullptr;
    } else if (type == "graph" && event.value("kind", "") == "arc_solved") {
      state_json_["solved"].push_back(event.value("graph", "") + ": " + event.value("name", ""));
    } else if (type == "paused" || type == "resumed") {
      state_json_["paused"] = type == "paused";
    } else if (type == "perception") {
      camera_.Close();
    } else {
      changed = type == "run_finished";
    }
    if (type == "run_finished") state_json_["finished"] = event;
    if (changed) {
      state_json_["t"] = event.value("t", 0.0);
      state_.Publish({state_json_.dump()});
    }
  }

 private:
  bridge::Publisher<bridge::StringMsg> events_, state_;
  BridgeCamera& camera_;
  json state_json_;
};

void RunBridge(const BridgeOptions& options) {
  const BatchOptions& batch = options.scenario.batch;
  if (batch.runs != 1 || batch.jobs != 1 || !batch.shard.empty()) {
    throw BatchOptionError("--runs, --jobs, --shard: the bridge runs one seed on one cell");
  }
  LoadedScenario loaded = LoadScenario(options.scenario);
  ScenarioConfig& scenario = loaded.scenario;
  const twin::CellConfig& base_cell = loaded.base_cell;
  const std::string path = options.bridge_file.empty()
                               ? bridge::DefaultBridgeConfigPath(twin::DefaultModelsDir())
                               : options.bridge_file;
  const bridge::BridgeConfig config = bridge::LoadBridgeConfig(path);
  // The inspection looks through the robots' camera, at its size (the bridge file's).
  scenario.inspection_camera = config.baxter.camera;
  scenario.view_width = config.baxter.camera_width;
  scenario.view_height = config.baxter.camera_height;
  // The scenario's faults are the twin's injections (a grasp nudged aside, a dropped object, a
  // wrong answer, a sloppy gesture): never injected into real robots or a real operator.
  scenario.youbot_grasp_failure = 0.0;
  scenario.youbot_drop = 0.0;
  scenario.baxter_grasp_failure = 0.0;
  scenario.misclassification = 0.0;
  scenario.sloppy_gesture = 0.0;
  scenario.deviation = 0.0;
  // The control period is the bridge's; the scene is the tracker's (no stand-in noise added).
  scenario.control_period = 1.0 / config.control_rate;
  scenario.position_noise = 0.0;
  scenario.orientation_noise = 0.0;
  scenario.dropout = 0.0;
  scenario.scene_rate = std::min(scenario.scene_rate, config.control_rate);
  InstallStopHandlers();
  std::cerr << "bridge: " << path << (options.dry_run ? " (dry run: nothing to the robots)" : "")
            << ", waiting for the ROS master\n";
  bridge::RosNode node(options.node_name, "", options.wait_for_master);
  // opened before the run (a bad path is refused before the robots move); every topic the
  // bridge reads and writes from then on
  if (!options.record_bag.empty()) node.RecordBag(options.record_bag);
  // Baxter enabled before the run folder is made and anything is commanded (dry-run: left as
  // it is), disabled after the run's stop frame
  std::optional<BaxterEnable> baxter_enable;
  if (!options.dry_run) {
    baxter_enable.emplace(node, config.baxter);
    baxter_enable->Enable();
  }
  BatchSetup setup = ScenarioBatchSetup(options.scenario, loaded);
  setup.config["bridge"] = path;
  setup.config["dry_run"] = options.dry_run;
  setup.config["record_bag"] = options.record_bag;
  setup.config["sim_time"] = node.SimTime();
  const BatchResult result = RunBatch(
      batch, setup,
      [&](std::uint64_t seed, report::PlanningMode mode, report::RunRecorder& recorder) {
        const twin::CellConfig cell_config = CellForSeed(base_cell, options.scenario.cell, seed);
        const twin::Cell cell = twin::Cell::Build(cell_config);
        RequireCamera(cell, scenario.inspection_camera, config.source + ": baxter.camera");
        BridgeLoop loop(cell, config, node,
                        {.dry_run = options.dry_run,
                         .confirm_topic = options.topic_prefix + "/confirm",
                         .forecasts_in_background = !options.forecasts_inline});
        BridgeCamera camera(loop, scenario.view_width, scenario.view_height);
        BridgeOperatorOptions operator_options;
        operator_options.instruction_topic = options.topic_prefix + "/operator/instruction";
        operator_options.done_topic = options.topic_prefix + "/operator/done";
        ScenarioBackend backend{
            loop, camera,
            [&](ScenarioLoop& l, const OperatorContext& c) -> std::unique_ptr<OperatorAgent> {
              return std::make_unique<BridgeOperator>(
                  l, node, config, c.config, [&loop] { return loop.origin(); }, c.event, c.finish,
                  operator_options);
            }};
        PlannerStatePublisher state(node, options.topic_prefix, camera);
        const ProgressFn progress = [&](int done, int total, double t, double rtf) {
          std::printf("bridge seed %llu: %d/%d objects, %.0f s, %.2fx real time\n",
                      static_cast<unsigned long long>(seed), done, total, t, rtf);
          std::fflush(stdout);
        };
        const RunOutcome outcome =
            RunScenario(backend, scenario, seed, mode, recorder, progress, &state);
        // the robots stand still before anything else (the run folder is written after this)
        loop.StopRobots();
        node.SpinFor(0.05);
        std::printf("bridge seed %llu: %s after %.2f s (%.1f s wall)%s%s\n",
                    static_cast<unsigned long long>(seed), outcome.status.c_str(), outcome.total,
                    outcome.wall, outcome.reason.empty() ? "" : ": ", outcome.reason.c_str());
        std::printf(
            "bridge: camera: %lld views, %lld cycles waiting for their images while the "
            "loop went on (%lld of them for the mirror's depth), %lld missed, %lld rejected; "
            "%lld images received\n",
            camera.views(), camera.waited_cycles(), camera.depth_cycles(), camera.missed(),
            camera.rejected(), camera.images());
      });
  if (baxter_enable) baxter_enable->Disable();
  if (!options.record_bag.empty()) {
    const std::uint64_t messages = node.FinishBag();
    std::printf("bridge: %s (%llu messages)\n", options.record_bag.c_str(),
                static_cast<unsigned long long>(messages));
  }
  ThrowUnlessEveryRunCompleted(result.summary);
}

}  // namespace

void RegisterBridgeCommand(CLI::App& app, std::vector<std::string> arguments) {
  auto options = std::make_shared<BridgeOptions>();
  options->scenario.arguments = std::move(arguments);
  CLI::App* command = app.add_subcommand(
      "bridge",
      "drive the real cell over ROS 1 (or `conchrc serve-ros`): the planners, the execution "
      "manager and perception as in `run`, the run folder as `run` writes it");
  AddScenarioCommandOptions(command, &options->scenario, /*allow_both=*/false);
  command->add_option("--bridge", options->bridge_file,
                      "bridge file (topics, joint names, rates, limits, watchdog; default "
                      "models/bridge/paper_cell.yaml)");
  command->add_flag("--dry-run", options->dry_run,
                    "subscribe, mirror and plan, but publish nothing to the robots");
  command->add_option("--node-name", options->node_name, "ROS node name");
  command
      ->add_option("--wait-for-master", options->wait_for_master,
                   "seconds to wait for the ROS master (default 10)")
      ->check(FiniteNumberIn(0, 3600));
  command->add_option("--topic-prefix", options->topic_prefix,
                      "namespace of the bridge's own topics: <prefix>/events, /state, /confirm, "
                      "/operator/instruction, /operator/done (default /conchrc)");
  command->add_option("--record-bag", options->record_bag,
                      "also write every message the bridge reads and writes to this ROS bag "
                      "(format 2.0, stamped with wall time; FILE.partial until the run ends)");
  command->add_flag("--forecasts-inline", options->forecasts_inline,
                    "run the simulator's forecasts on the control loop's thread, holding its "
                    "cycles up (as before they ran on a worker; for comparison)");
  command->footer(
      "Exit codes: 0 the run completed; 1 internal error or no ROS master; 2 bad input (a file, "
      "a key, a flag); 3 the run stalled or lost the master (summary.json says why); 4 Baxter "
      "did not read enabled on baxter.state within baxter.enable_timeout after the bridge's "
      "enable (nothing commanded, no run folder); 130 / 143 SIGINT / SIGTERM: the robots are "
      "commanded to stand still, then the run folder is written with status interrupted. "
      "Unless --dry-run, Baxter is enabled at the start (baxter.enable) and disabled at the "
      "end, after the robots' stop frame.");
  command->callback([options] { RunBridge(*options); });
}

}  // namespace conchrc::app
