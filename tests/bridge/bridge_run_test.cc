// `conchrc bridge` end to end over a real rosmaster, `conchrc serve-ros` as the robots (with
// --operator, the motion-capture system, the watch and the person too): the bridge drives a
// one-object inspection through ROS alone and a test subscriber checks every command message;
// SIGTERM and a lost master stop the robots first, then the run folder is written.
#include <gtest/gtest.h>
#include <signal.h>
#include <sys/wait.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <memory>
#include <nlohmann/json.hpp>
#include <sstream>
#include <string>
#include <thread>
#include <utility>
#include <vector>

#include "bag_reader.h"
#include "bridge/ros_messages.h"
#include "bridge/ros_node.h"
#include "control/velocity_limits.h"
#include "ros_test_env.h"
#include "shared_ros.h"
#include "temp_folder.h"

namespace conchrc::bridge {
namespace {

using conchrc::testing::ChildProcess;
using nlohmann::json;

// Every command message the bridge publishes, and the largest values in them.
struct CommandWatch {
  long long messages = 0;
  long long non_finite = 0;
  double arm = 0.0, planar = 0.0, yaw = 0.0;
  std::vector<Subscription> subscriptions;

  void Watch(RosNode& node) {
    for (const char* topic :
         {"/robot/limb/left/joint_command", "/robot/limb/right/joint_command"}) {
      subscriptions.push_back(
          node.Subscribe<JointCommandMsg>(topic, 1000, [this](const JointCommandMsg& m) {
            ++messages;
            EXPECT_EQ(m.mode, JointCommandMsg::kVelocityMode);
            for (const double v : m.command) Arm(v);
          }));
    }
    subscriptions.push_back(node.Subscribe<JointVelocitiesMsg>(
        "arm_1/arm_controller/velocity_command", 1000, [this](const JointVelocitiesMsg& m) {
          ++messages;
          for (const JointValueMsg& v : m.velocities) Arm(v.value);
        }));
    subscriptions.push_back(node.Subscribe<TwistMsg>("cmd_vel", 1000, [this](const TwistMsg& m) {
      ++messages;
      if (!std::isfinite(m.linear[0] + m.linear[1] + m.angular[2])) ++non_finite;
      planar = std::max(planar, std::hypot(m.linear[0], m.linear[1]));
      yaw = std::max(yaw, std::abs(m.angular[2]));
    }));
  }
  void Arm(double v) {
    if (!std::isfinite(v)) ++non_finite;
    arm = std::max(arm, std::abs(v));
  }
};

std::vector<json> ReadEvents(const std::filesystem::path& file) {
  std::vector<json> events;
  std::ifstream in(file);
  for (std::string line; std::getline(in, line);) {
    if (!line.empty()) events.push_back(json::parse(line));
  }
  return events;
}

// serve-ros (no operator, no camera) and a bridge driving it, watched until the youBot's base is
// commanded to move (the run's first action).
class BridgeStopTest : public ::testing::Test {
 protected:
  void StartUntilTheBaseMoves(const std::vector<std::string>& bridge_options = {}) {
    StartRobotsAndBridge(bridge_options);
    if (HasFatalFailure()) return;
    for (int i = 0; i < 60000 && moving_ < 20 && bridge_.running(); ++i) node_->SpinFor(0.01);
    ASSERT_GE(moving_, 20) << "the base never moved; see " << folder_.path() / "bridge.log";
  }
  // serve-ros, then the bridge with `bridge_options` (cmd_vel watched from before it starts).
  void StartRobotsAndBridge(const std::vector<std::string>& bridge_options) {
    if (node_ == nullptr) SetUpRos();
    // the bridge starts once serve-ros is up (its /use_sim_time is read when a node starts)
    StartRobots(robots_, "serve-ros.log");
    if (HasFatalFailure()) return;
    twists_ = node_->Subscribe<TwistMsg>("cmd_vel", 1000, [this](const TwistMsg& m) {
      last_ = m;
      ++count_;
      if (std::abs(m.linear[0]) + std::abs(m.linear[1]) + std::abs(m.angular[2]) > 0.01) {
        ++moving_;
      }
    });
    std::vector<std::string> bridge = {CONCHRC_EXECUTABLE,
                                       "bridge",
                                       "--bridge",
                                       bridge_file_,
                                       "--set",
                                       "objects.count=1",
                                       "--out",
                                       (folder_.path() / "run").string()};
    bridge.insert(bridge.end(), bridge_options.begin(), bridge_options.end());
    bridge_.Start(bridge, (folder_.path() / "bridge.log").string());
  }
  // The test's node and the bridge file (one object).
  void SetUpRos() {
#ifdef CONCHRC_BRIDGE_OWN_MASTER
    // this binary's own master (the test stops it) and its one node
    master_ = std::make_unique<conchrc::testing::RosMaster>(folder_.path() / "ros");
    own_node_ = std::make_unique<RosNode>("conchrc_bridge_master_test", master_->uri(), 30.0);
    node_ = own_node_.get();
#else
    node_ = &conchrc::testing::Ros().node;
#endif
    bridge_file_ = (folder_.path() / "bridge.yaml").string();
    // one object: the motion-capture bodies the cell has
    std::ofstream(bridge_file_) << "real_time_factor: 1.0\nmotion_capture:\n  bodies:\n"
                                   "    object_0: object_0\n    faulty_box: faulty_box\n"
                                   "    non_faulty_box: non_faulty_box\n";
  }
  // Starts serve-ros (no operator, no camera, one object) in `robots` and waits for its joint
  // states.
  void StartRobots(ChildProcess& robots, const std::string& log) {
    robots.Start({CONCHRC_EXECUTABLE, "serve-ros", "--bridge", bridge_file_, "--no-camera", "--set",
                  "objects.count=1"},
                 (folder_.path() / log).string());
    int states = 0;
    Subscription joint_states = node_->Subscribe<JointStateMsg>(
        "/robot/joint_states", 10, [&](const JointStateMsg&) { ++states; });
    for (int i = 0; i < 6000 && states == 0 && robots.running(); ++i) node_->SpinFor(0.01);
    ASSERT_GT(states, 0) << "no joint states from serve-ros; see " << folder_.path() / log;
  }
  // The bridge's end: exit status, and the last cmd_vel it sent.
  void ExpectStoppedAndWritten(int status, int code, const std::string& run_status) {
    node_->SpinFor(0.3);
    ASSERT_TRUE(WIFEXITED(status)) << "see " << folder_.path() / "bridge.log";
    EXPECT_EQ(WEXITSTATUS(status), code) << "see " << folder_.path() / "bridge.log";
    EXPECT_EQ(last_.linear[0], 0.0);
    EXPECT_EQ(last_.linear[1], 0.0);
    EXPECT_EQ(last_.angular[2], 0.0);
    const std::vector<json> events = ReadEvents(folder_.path() / "run" / "events.jsonl");
    ASSERT_FALSE(events.empty());
    EXPECT_EQ(events.back()["type"], "run_finished");
    EXPECT_EQ(events.back()["status"], run_status);
    EXPECT_TRUE(std::filesystem::exists(folder_.path() / "run" / "summary.json"));
  }

  conchrc::testing::TempFolder folder_;
  std::unique_ptr<conchrc::testing::RosMaster> master_;
  std::string bridge_file_;
  ChildProcess robots_, bridge_;
  std::unique_ptr<RosNode> own_node_;
  RosNode* node_ = nullptr;
  Subscription twists_;
  TwistMsg last_;
  long long count_ = 0, moving_ = 0;
};

#ifndef CONCHRC_BRIDGE_OWN_MASTER
// serve-ros's simulated seconds per wall second (the bridge follows on /clock). At 3 the
// watchdog's 0.1 s of simulated time is 33 ms of wall time, and a loaded 2-core machine held the
// bridge longer than that at an inspection view (a stop, waiting for a confirmation).
constexpr double kRealTimeFactor = 1.0;

TEST(BridgeRunTest, TheBridgeDrivesServeRosThroughAOneObjectInspection) {
  conchrc::testing::TempFolder folder;
  RosNode& node = conchrc::testing::Ros().node;  // one node per process (roscpp)
  const std::string bridge_file = (folder.path() / "bridge.yaml").string();
  // the inspection camera as the twin's scenario uses it, the views' size
  std::ofstream(bridge_file) << "real_time_factor: " << kRealTimeFactor
                             << "\nbaxter:\n  camera: inspection_camera\n  camera_width: 640\n"
                                "  camera_height: 480\n  camera_rate: 10\n"
                                "motion_capture:\n  bodies:\n    object_0: object_0\n"
                                "    faulty_box: faulty_box\n    non_faulty_box: non_faulty_box\n";
  const std::vector<std::string> cell = {"--set", "objects.labels=FAULTY", "--set",
                                         "objects.seed=1"};
  std::vector<std::string> serve = {CONCHRC_EXECUTABLE,
                                    "serve-ros",
                                    "--bridge",
                                    bridge_file,
                                    "--operator",
                                    "--set",
                                    "operator.deviation=0",
                                    "--set",
                                    "faults.sloppy_gesture=0"};
  serve.insert(serve.end(), cell.begin(), cell.end());
  ChildProcess robots(serve, (folder.path() / "serve-ros.log").string());

  CommandWatch commands;
  commands.Watch(node);
  // The simulator's forecasts run on a worker while the loop goes on: cmd_vel (sent every
  // control period) counted over each window in which a forecast was pending, on the simulated
  // clock (/clock), between the bridge's forecast_started and forecast_finished events.
  struct Window {
    double start = 0.0, end = -1.0;
    long long first = 0, last = 0;  // cmd_vel messages received by then
  };
  std::vector<Window> windows;
  double clock = 0.0;
  long long twists = 0;
  Subscription clock_topic =
      node.Subscribe<ClockMsg>("/clock", 100, [&](const ClockMsg& m) { clock = m.clock; });
  Subscription twist_topic =
      node.Subscribe<TwistMsg>("cmd_vel", 1000, [&](const TwistMsg&) { ++twists; });
  Subscription event_topic =
      node.Subscribe<StringMsg>("/conchrc/events", 1000, [&](const StringMsg& m) {
        const json e = json::parse(m.data, nullptr, false);
        if (e.is_discarded()) return;
        if (e.value("type", "") == "forecast_started") windows.push_back({clock, -1.0, twists, 0});
        if (e.value("type", "") == "forecast_finished" && !windows.empty() &&
            windows.back().end < 0.0) {
          windows.back().end = clock;
          windows.back().last = twists;
        }
      });
  // serve-ros is up when its joint states arrive
  int states = 0;
  Subscription joint_states = node.Subscribe<JointStateMsg>(
      "/robot/joint_states", 10, [&](const JointStateMsg&) { ++states; });
  for (int i = 0; i < 6000 && states == 0 && robots.running(); ++i) node.SpinFor(0.01);
  ASSERT_GT(states, 0) << "no joint states from serve-ros; see " << folder.path() / "serve-ros.log";
  int instructions = 0;
  Subscription instruction = node.Subscribe<StringMsg>("/conchrc/operator/instruction", 10,
                                                       [&](const StringMsg&) { ++instructions; });
  // Baxter disabled first, as a real one boots (serve-ros starts enabled): the bridge must
  // enable it before its first command and disable it after its last. Enable messages and
  // serve-ros's /robot/state changes, each with the commands received by then.
  std::vector<std::pair<bool, long long>> enables, enabled_states;
  bool bridge_started = false;
  Subscription enable_topic =
      node.Subscribe<BoolMsg>("/robot/set_super_enable", 100, [&](const BoolMsg& m) {
        if (bridge_started) enables.emplace_back(m.data, commands.messages);
      });
  Subscription state_topic =
      node.Subscribe<AssemblyStateMsg>("/robot/state", 1000, [&](const AssemblyStateMsg& m) {
        if (enabled_states.empty() || enabled_states.back().first != (m.enabled != 0)) {
          enabled_states.emplace_back(m.enabled != 0, commands.messages);
        }
      });
  {
    Publisher<BoolMsg> disable = node.Advertise<BoolMsg>("/robot/set_super_enable", 1, true);
    disable.Publish({false});
    for (int i = 0; i < 3000 && !(!enabled_states.empty() && !enabled_states.back().first); ++i) {
      node.SpinFor(0.01);
    }
  }
  ASSERT_FALSE(enabled_states.empty()) << "no /robot/state from serve-ros";
  ASSERT_FALSE(enabled_states.back().first) << "serve-ros did not disable Baxter";
  enabled_states.erase(enabled_states.begin(), enabled_states.end() - 1);
  bridge_started = true;

  const std::filesystem::path out = folder.path() / "run";
  std::vector<std::string> run = {CONCHRC_EXECUTABLE, "bridge", "--bridge",
                                  bridge_file,        "--out",  out.string()};
  run.insert(run.end(), cell.begin(), cell.end());
  ChildProcess bridge(run, (folder.path() / "bridge.log").string());
  // a guard against a hang, not a timing requirement
  for (int i = 0; i < 180000 && bridge.running(); ++i) node.SpinFor(0.01);
  const int status = bridge.Stop();
  node.SpinFor(0.2);
  ASSERT_TRUE(WIFEXITED(status)) << "see " << folder.path() / "bridge.log";
  EXPECT_EQ(WEXITSTATUS(status), 0) << "see " << folder.path() / "bridge.log";

  const std::vector<json> events = ReadEvents(out / "events.jsonl");
  ASSERT_FALSE(events.empty());
  std::string where, result;
  bool by_hand = false;
  json loop;
  for (const json& e : events) {
    if (e["type"] == "object_final") where = e["where"];
    if (e["type"] == "perception") result = e["result"];
    if (e["type"] == "loop") loop = e;
    if (e.contains("action") && e["action"] == "inspect by hand") by_hand = true;
  }
  // The planners decide from forecasts of the measured state, which follows the wall clock: on
  // a loaded machine they may give the check to the operator (seen once in a CI run). Either way
  // the object is decided and ends in the right box; a camera reading must be the right one.
  EXPECT_TRUE(result == "faulty" || (result.empty() && by_hand))
      << "camera read '" << result << "'; see " << out / "events.jsonl";
  EXPECT_EQ(where, "faulty_box");
  EXPECT_EQ(events.back()["type"], "run_finished");
  EXPECT_EQ(events.back()["status"], "completed");
  std::ifstream summary_file(out / "summary.json");
  const json summary = json::parse(summary_file);
  EXPECT_EQ(summary.dump().find("stalled"), std::string::npos);
  ASSERT_TRUE(loop.is_object());
  EXPECT_EQ(loop["watchdog_trips"], 0);
  EXPECT_GT(instructions, 0);  // the operator's part went through the display topic

  // The bridge enabled Baxter before its first command (serve-ros read enabled by then) and
  // disabled it after its last (serve-ros read disabled at the end): true first, then false.
  ASSERT_GT(commands.messages, 0);
  ASSERT_GE(enables.size(), 2u);
  EXPECT_TRUE(enables.front().first);
  EXPECT_EQ(enables.front().second, 0);
  EXPECT_FALSE(enables.back().first);
  EXPECT_EQ(enables.back().second, commands.messages);
  EXPECT_EQ(std::count_if(enables.begin(), enables.end(), [](const auto& e) { return !e.first; }),
            1);
  ASSERT_EQ(enabled_states.size(), 3u);  // disabled, enabled by the bridge, disabled by it
  EXPECT_TRUE(enabled_states[1].first);
  EXPECT_EQ(enabled_states[1].second, 0);
  EXPECT_FALSE(enabled_states[2].first);
  EXPECT_EQ(enabled_states[2].second, commands.messages);

  // A view waits for an image stamped after it while the loop goes on commanding (the kView
  // step asks again each period, BridgeCamera::Ready), not inside the tick, where it held the
  // cycle 0.1-0.24 s and, on a loaded machine, past the watchdog age (docs/bridge.md, "Session
  // 18"). The bridge's last lines count the cycles its views waited for their images.
  if (!result.empty()) {
    std::ostringstream log_text;
    log_text << std::ifstream(folder.path() / "bridge.log").rdbuf();
    const std::string log = log_text.str();
    long long views = 0, waited = 0, depth = 0;
    const std::size_t at = log.find("bridge: camera: ");
    ASSERT_NE(at, std::string::npos) << log;
    ASSERT_EQ(std::sscanf(log.c_str() + at,
                          "bridge: camera: %lld views, %lld cycles waiting for their images "
                          "while the loop went on (%lld of them",
                          &views, &waited, &depth),
              3)
        << log.substr(at);
    std::printf("%lld views, %lld cycles waiting for their images, %lld for the depth\n", views,
                waited, depth);
    EXPECT_GE(views, 1);
    EXPECT_GE(waited, 1);  // the image (10 Hz, rendered on demand) comes a cycle or more later
    // The mirror's depth of the view renders on a thread of its own, the loop commanding on:
    // the first ask after the image came in finds it under way (it has only just been started,
    // a render takes milliseconds even on a GPU), and an inline render never would.
    EXPECT_GE(depth, 1);
  }

  // the loop kept commanding while forecasts were pending: cmd_vel at half its rate over the
  // whole run at least (the loop itself falls behind 100 Hz on a loaded machine), less one for
  // the windows' edges (the event and the command topics are two connections). The forecasts
  // take milliseconds here (1-4 periods each), so the windows are short: a loop held up by them
  // would have sent nothing in them.
  ASSERT_FALSE(windows.empty()) << "no forecast ran in the background; see " << out;
  double pending = 0.0;
  long long sent = 0;
  for (const Window& w : windows) {
    if (w.end < 0.0) continue;
    pending += w.end - w.start;
    sent += w.last - w.first;
  }
  const double rate = static_cast<double>(twists) / std::max(clock - windows.front().start, 1.0);
  std::printf(
      "forecasts pending %.2f s of simulated time in %zu windows: %lld cmd_vel (%.1f Hz "
      "over the run)\n",
      pending, windows.size(), sent, rate);
  EXPECT_GT(pending, 0.0);
  EXPECT_GE(static_cast<double>(sent), 0.5 * rate * pending - 1.0);

  // The twin's run of the same scenario (what the bridge changes: its faults, the scene's
  // noise and rate; serve-ros's operator without deviations or sloppy gestures) starts as the
  // bridge did: the same first forecast from the same state (the mirror of serve-ros's cell
  // before anything moved) and the same first suggestion. After the first action they may part
  // (docs/bridge.md, "The bridge's plan and the twin's").
  const std::filesystem::path twin_out = folder.path() / "twin";
  std::vector<std::string> twin = {CONCHRC_EXECUTABLE, "run", "--out", twin_out.string()};
  for (const char* key :
       {"faults.youbot_grasp_failure=0", "faults.youbot_drop=0", "faults.baxter_grasp_failure=0",
        "faults.misclassification=0", "faults.sloppy_gesture=0", "operator.deviation=0",
        "scene.position_noise=0", "scene.orientation_noise=0", "scene.dropout=0",
        "scene.rate=100"}) {
    twin.insert(twin.end(), {"--set", key});
  }
  twin.insert(twin.end(), cell.begin(), cell.end());
  ChildProcess twin_run(twin, (folder.path() / "twin.log").string());
  for (int i = 0; i < 60000 && twin_run.running(); ++i) node.SpinFor(0.01);
  const int twin_status = twin_run.Stop();
  ASSERT_TRUE(WIFEXITED(twin_status) && WEXITSTATUS(twin_status) == 0)
      << "see " << folder.path() / "twin.log";
  const std::vector<json> twin_events = ReadEvents(twin_out / "events.jsonl");
  const auto first = [](const std::vector<json>& log, const std::string& type) {
    const auto it =
        std::find_if(log.begin(), log.end(), [&](const json& e) { return e["type"] == type; });
    return it == log.end() ? json() : *it;
  };
  const json bridge_forecast = first(events, "prediction"),
             twin_forecast = first(twin_events, "prediction");
  ASSERT_TRUE(bridge_forecast.is_object() && twin_forecast.is_object());
  EXPECT_EQ(bridge_forecast["graph"], twin_forecast["graph"]);
  ASSERT_EQ(bridge_forecast["actions"].size(), twin_forecast["actions"].size());
  for (std::size_t i = 0; i < twin_forecast["actions"].size(); ++i) {
    const json& b = bridge_forecast["actions"][i];
    const json& t = twin_forecast["actions"][i];
    EXPECT_EQ(b["agent"], t["agent"]) << i;
    EXPECT_EQ(b["action"], t["action"]) << i;
    EXPECT_EQ(b["result"], t["result"]) << i;
    // the fast tier's durations come in 0.04 s ticks; serve-ros's cell settled a little
    EXPECT_NEAR(b["duration"].get<double>(), t["duration"].get<double>(), 0.1) << i;
  }
  const json bridge_suggestion = first(events, "suggestion"),
             twin_suggestion = first(twin_events, "suggestion");
  for (const char* key : {"agent", "action", "graph", "object"}) {
    EXPECT_EQ(bridge_suggestion[key], twin_suggestion[key]) << key;
  }
  // The youBot's motions (from the same start: the first forecast agreed) take the twin's time
  // on simulated time, within 15 % and 10 cycles: they took 1.4-2 times it when the governor
  // braked on stale measurements and a third of the cycles were two periods long
  // (docs/bridge.md, "Motion durations over ROS"). Each action that both runs finished done, at
  // its first time (the runs may part after the first move: then only that one).
  int compared = 0;
  for (const char* action : {"move to object", "approach", "grasp", "move to operator"}) {
    const auto done = [&](const std::vector<json>& log) {
      for (const json& e : log) {
        if (e["type"] == "action_finished" && e["action"] == action &&
            e["agent"].get<std::string>().rfind("youbot", 0) == 0) {
          return e["result"] == "done" ? e["duration"].get<double>() : -1.0;
        }
      }
      return -1.0;
    };
    const double over_ros = done(events), in_twin = done(twin_events);
    if (over_ros < 0.0 || in_twin < 0.0) continue;
    ++compared;
    std::printf("youBot %s: %.2f s over ROS, %.2f s in the twin\n", action, over_ros, in_twin);
    EXPECT_LE(over_ros, 1.15 * in_twin + 0.1) << action;
    EXPECT_GE(over_ros, 0.85 * in_twin - 0.1) << action;
  }
  EXPECT_GE(compared, 1);

  // every command within the paper's limits, none NaN
  EXPECT_GT(commands.messages, 1000);
  EXPECT_EQ(commands.non_finite, 0);
  EXPECT_GT(commands.arm, 0.05);  // the arms moved
  EXPECT_LE(commands.arm, control::kArmJointSpeedLimit);
  EXPECT_LE(commands.planar, control::kBaseLinearSpeedLimit);
  EXPECT_LE(commands.yaw, control::kBaseAngularSpeedLimit);
}

TEST_F(BridgeStopTest, SigtermStopsTheRobotsThenWritesTheRunFolderAndTheBag) {
  const std::filesystem::path bag = folder_.path() / "run.bag";
  StartUntilTheBaseMoves({"--record-bag", bag.string()});
  const int status = bridge_.Stop(std::chrono::milliseconds(20000));  // SIGTERM
  ExpectStoppedAndWritten(status, 128 + SIGTERM, "interrupted");
  // the bag, read by ROS's own reader: what the bridge read and what it sent, the stop included
  const json read = conchrc::testing::ReadWithRosbag(bag);
  ASSERT_FALSE(read.is_discarded());
  const json& topics = read["topics"];
  for (const auto& [topic, type] : std::vector<std::pair<std::string, std::string>>{
           {"/cmd_vel", "geometry_msgs/Twist"},
           {"/robot/joint_states", "sensor_msgs/JointState"},
           {"/robot/limb/right/joint_command", "baxter_core_msgs/JointCommand"},
           {"/clock", "rosgraph_msgs/Clock"}}) {
    ASSERT_TRUE(topics.contains(topic)) << topic << " not in " << topics.dump();
    EXPECT_EQ(topics[topic]["type"], type);
    EXPECT_GT(topics[topic]["count"].get<int>(), 10) << topic;
  }
  // at least as many base commands as the test saw (its subscription started later)
  EXPECT_GE(topics["/cmd_vel"]["count"].get<long long>(), count_);
  EXPECT_TRUE(read["ordered"].get<bool>());
}

// The robots' side dies mid-motion and comes back: the bridge stops the robots (stop frames) and
// pauses the run, follows the restarted /clock from 0, and moves on only after the operator
// confirms; the run folder counts the trip, the clock restart and the confirmation.
TEST_F(BridgeStopTest, TheWatchdogStopsALostRobotAndResumesOnlyAfterAConfirmation) {
  StartUntilTheBaseMoves();
  long long zeros = 0;
  std::chrono::steady_clock::time_point first_zero;
  Subscription stops = node_->Subscribe<TwistMsg>("cmd_vel", 1000, [&](const TwistMsg& m) {
    if (m.linear[0] == 0.0 && m.linear[1] == 0.0 && m.angular[2] == 0.0) {
      if (zeros++ == 0) first_zero = std::chrono::steady_clock::now();
    }
  });
  robots_.Stop();  // SIGTERM: serve-ros's /clock and joint states end
  const auto gone = std::chrono::steady_clock::now();
  for (int i = 0; i < 3000 && zeros < 20 && bridge_.running(); ++i) node_->SpinFor(0.01);
  ASSERT_GE(zeros, 20) << "no stop frames after the robots went; see " << folder_.path();
  // (on /clock, which stood still with serve-ros: the bridge's run clock goes on in wall time
  // after BridgeLoopOptions::clock_timeout, then the states are watchdog_age old)
  std::printf("the first stop frame %.2f s of wall time after serve-ros was stopped\n",
              std::chrono::duration<double>(first_zero - gone).count());
  EXPECT_EQ(last_.linear[0], 0.0);
  EXPECT_EQ(last_.linear[1], 0.0);
  EXPECT_EQ(last_.angular[2], 0.0);

  ChildProcess restarted;
  StartRobots(restarted, "serve-ros-restarted.log");
  // fresh states again, but no motion before the confirmation
  const long long moving_before = moving_;
  node_->SpinFor(3.0);
  EXPECT_EQ(moving_, moving_before) << "the bridge moved the robots without a confirmation";
  Publisher<BoolMsg> confirm = node_->Advertise<BoolMsg>("/conchrc/confirm", 10);
  BoolMsg yes;
  yes.data = true;
  for (int i = 0; i < 6000 && moving_ < moving_before + 20 && bridge_.running(); ++i) {
    if (i % 50 == 0) confirm.Publish(yes);
    node_->SpinFor(0.01);
  }
  EXPECT_GE(moving_, moving_before + 20) << "the base did not move on; see " << folder_.path();

  const int status = bridge_.Stop(std::chrono::milliseconds(20000));  // SIGTERM
  ExpectStoppedAndWritten(status, 128 + SIGTERM, "interrupted");
  const std::vector<json> events = ReadEvents(folder_.path() / "run" / "events.jsonl");
  std::size_t paused = events.size(), resumed = events.size();
  json loop;
  for (std::size_t i = 0; i < events.size(); ++i) {
    if (events[i]["type"] == "paused" && paused == events.size()) paused = i;
    if (events[i]["type"] == "resumed" && i > paused) resumed = std::min(resumed, i);
    if (events[i]["type"] == "loop") loop = events[i];
  }
  EXPECT_LT(paused, events.size()) << "no paused event";
  EXPECT_LT(resumed, events.size()) << "no resumed event after the pause";
  ASSERT_TRUE(loop.is_object());
  EXPECT_GE(loop["watchdog_trips"].get<int>(), 1);
  EXPECT_GE(loop["clock_restarts"].get<int>(), 1);
  EXPECT_GE(loop["confirmations"].get<int>(), 1);
  // the person at the terminal is told what happened and what resumes the robots
  std::ostringstream log_text;
  log_text << std::ifstream(folder_.path() / "bridge.log").rdbuf();
  const std::string log = log_text.str();
  EXPECT_NE(log.find("bridge: warning: watchdog tripped"), std::string::npos) << log;
  EXPECT_NE(log.find("std_msgs/Bool true on /conchrc/confirm"), std::string::npos) << log;
  EXPECT_NE(log.find("bridge: confirmed"), std::string::npos) << log;
}

// --dry-run: the bridge subscribes, mirrors and plans (its state on /conchrc/state holds a
// suggestion made from serve-ros's mirrored cell) and publishes nothing to the robots: no
// command topic is even advertised, no message arrives on any, serve-ros's base stays where it
// started, and the run folder's loop event says so.
TEST_F(BridgeStopTest, ADryRunMirrorsAndPlansButSendsTheRobotsNothing) {
  SetUpRos();
  CommandWatch commands;
  commands.Watch(*node_);
  long long grippers = 0;
  for (const char* topic :
       {"/robot/end_effector/left_gripper/command", "/robot/end_effector/right_gripper/command"}) {
    commands.subscriptions.push_back(node_->Subscribe<EndEffectorCommandMsg>(
        topic, 100, [&](const EndEffectorCommandMsg&) { ++grippers; }));
  }
  commands.subscriptions.push_back(
      node_->Subscribe<JointPositionsMsg>("arm_1/gripper_controller/position_command", 100,
                                          [&](const JointPositionsMsg&) { ++grippers; }));
  json state;
  Subscription state_topic = node_->Subscribe<StringMsg>(
      "/conchrc/state", 10,
      [&](const StringMsg& m) { state = json::parse(m.data, nullptr, false); });
  OdometryMsg odom;
  long long odometry = 0;
  Subscription odom_topic = node_->Subscribe<OdometryMsg>("odom", 10, [&](const OdometryMsg& m) {
    odom = m;
    ++odometry;
  });
  StartRobotsAndBridge({"--dry-run"});
  ASSERT_FALSE(HasFatalFailure());
  const auto suggested = [&] {
    return state.is_object() && state.contains("suggestion") && state["suggestion"].is_object();
  };
  for (int i = 0; i < 60000 && !suggested() && bridge_.running(); ++i) node_->SpinFor(0.01);
  ASSERT_TRUE(suggested()) << "no suggestion on /conchrc/state; see "
                           << folder_.path() / "bridge.log";
  EXPECT_FALSE(state["suggestion"].value("agent", "").empty());
  EXPECT_FALSE(state["suggestion"].value("action", "").empty());
  node_->SpinFor(3.0);  // the suggested action has started by now: still nothing goes out
  for (const Subscription& s : commands.subscriptions) EXPECT_EQ(s.publishers(), 0);
  EXPECT_EQ(commands.messages, 0);
  EXPECT_EQ(grippers, 0);
  EXPECT_EQ(count_, 0);  // cmd_vel
  ASSERT_GT(odometry, 0);
  EXPECT_LT(std::hypot(odom.pose.position[0], odom.pose.position[1]), 1e-3);

  const int status = bridge_.Stop(std::chrono::milliseconds(20000));  // SIGTERM
  ASSERT_TRUE(WIFEXITED(status)) << "see " << folder_.path() / "bridge.log";
  EXPECT_EQ(WEXITSTATUS(status), 128 + SIGTERM) << "see " << folder_.path() / "bridge.log";
  json loop;
  for (const json& e : ReadEvents(folder_.path() / "run" / "events.jsonl")) {
    if (e["type"] == "loop") loop = e;
  }
  ASSERT_TRUE(loop.is_object()) << "see " << folder_.path() / "run";
  EXPECT_EQ(loop["dry_run"], true);
  EXPECT_GT(loop["frames"].get<long long>(), 100);  // the controllers ran on the mirror
  EXPECT_EQ(loop["published"], 0);
  EXPECT_GT(loop["joint_states"].get<long long>(), 100);  // mirrored
  EXPECT_GT(loop["poses"].get<long long>(), 0);
}

// A Baxter that stays e-stopped (the test's states on a topic of its own): the bridge sends
// enable, does not read enabled within enable_timeout, disables again, commands nothing, writes
// no run folder and exits 4 naming the state it read.
TEST_F(BridgeStopTest, ABaxterThatDoesNotEnableIsNeverCommanded) {
  SetUpRos();
  std::ofstream(bridge_file_, std::ios::app)
      << "baxter:\n  state: /conchrc_test/robot/state\n"
         "  enable: /conchrc_test/robot/set_super_enable\n  enable_timeout: 1\n";
  CommandWatch commands;
  commands.Watch(*node_);
  std::vector<bool> enables;
  Subscription enable_topic =
      node_->Subscribe<BoolMsg>("/conchrc_test/robot/set_super_enable", 100,
                                [&](const BoolMsg& m) { enables.push_back(m.data); });
  Publisher<AssemblyStateMsg> state =
      node_->Advertise<AssemblyStateMsg>("/conchrc_test/robot/state", 10);
  AssemblyStateMsg stopped;
  stopped.stopped = 1;
  stopped.estop_button = 1;  // pressed
  stopped.estop_source = 1;  // the user
  bridge_.Start({CONCHRC_EXECUTABLE, "bridge", "--bridge", bridge_file_, "--set", "objects.count=1",
                 "--out", (folder_.path() / "run").string()},
                (folder_.path() / "bridge.log").string());
  // a guard against a hang, not a timing requirement
  for (int i = 0; i < 12000 && bridge_.running(); ++i) {
    state.Publish(stopped);
    node_->SpinFor(0.01);
  }
  const int status = bridge_.Stop(std::chrono::milliseconds(20000));
  node_->SpinFor(0.3);
  ASSERT_TRUE(WIFEXITED(status)) << "see " << folder_.path() / "bridge.log";
  EXPECT_EQ(WEXITSTATUS(status), 4) << "see " << folder_.path() / "bridge.log";
  std::ostringstream log_text;
  log_text << std::ifstream(folder_.path() / "bridge.log").rdbuf();
  const std::string log = log_text.str();
  EXPECT_NE(log.find("Baxter did not enable within baxter.enable_timeout"), std::string::npos)
      << log;
  EXPECT_NE(log.find("stopped 1, error 0, estop_button 1, estop_source 1"), std::string::npos)
      << log;
  ASSERT_GE(enables.size(), 2u);
  EXPECT_TRUE(enables.front());
  EXPECT_FALSE(enables.back());
  EXPECT_EQ(std::count(enables.begin(), enables.end(), false), 1);
  EXPECT_EQ(commands.messages, 0);
  EXPECT_FALSE(std::filesystem::exists(folder_.path() / "run"));
}

#else
TEST_F(BridgeStopTest, ALostMasterStopsTheRobotsThenEndsTheRunAsStalled) {
  StartUntilTheBaseMoves();
  master_->process().Stop();
  for (int i = 0; i < 3000 && bridge_.running(); ++i) node_->SpinFor(0.01);
  const int status = bridge_.Stop(std::chrono::milliseconds(20000));
  ExpectStoppedAndWritten(status, 3, "stalled");
  const std::vector<json> events = ReadEvents(folder_.path() / "run" / "events.jsonl");
  EXPECT_NE(events.back()["reason"].get<std::string>().find("lost the ROS master"),
            std::string::npos);
}

#endif  // CONCHRC_BRIDGE_OWN_MASTER

}  // namespace
}  // namespace conchrc::bridge
