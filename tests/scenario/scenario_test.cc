// The inspection scenario end to end in the twin: planners, robots, operator, perception.
#include <gtest/gtest.h>
#include <unistd.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <map>
#include <optional>
#include <random>
#include <string>
#include <vector>

#include "app/report/run_recorder.h"
#include "app/scenario/execution_adapter.h"
#include "app/scenario/scenario_config.h"
#include "app/scenario/scenario_run.h"
#include "app/scenario/twin_backend.h"
#include "control/knowledge.h"
#include "tests/scenario/fault_free_run.h"
#include "twin/cell.h"
#include "twin/physics_loop.h"
#include "twin/yaml_reader.h"

namespace conchrc::app {
namespace {

struct Outcome {
  RunOutcome run;
  std::vector<nlohmann::json> events;
  std::map<std::string, std::string> where;  // object name -> where it ended
};

Outcome RunInspection(const std::vector<std::string>& labels, std::uint64_t seed,
                      report::PlanningMode mode, const std::vector<std::string>& overrides = {},
                      const std::vector<std::string>& cell_overrides = {}) {
  RecordedRun run = RunFaultFree(labels, seed, mode, overrides, cell_overrides);
  Outcome outcome;
  outcome.run = run.outcome;
  outcome.events = std::move(run.events);
  for (const nlohmann::json& event : outcome.events) {
    if (event["type"] == "object_final") {
      outcome.where["object_" + std::to_string(event["object"].get<int>())] = event["where"];
    }
  }
  return outcome;
}

bool HasEvent(const Outcome& outcome, const std::string& type, const std::string& key,
              const std::string& value) {
  return std::any_of(outcome.events.begin(), outcome.events.end(), [&](const nlohmann::json& e) {
    return e["type"] == type && e.contains(key) && e[key] == value;
  });
}

// The simulator's forecasts (prediction events) against what the twin then measured: every
// robot action that ran to done was forecast before it started, within 10 % plus the fast
// tier's two-tick granularity (the inspection aside: forecast with every view, it ends at the
// first confident one). Returns how many were compared.
int ExpectForecastsMatchTheTwin(const Outcome& outcome) {
  std::map<std::string, double> forecast, at_start;
  auto key = [](const nlohmann::json& e) {
    return e["graph"].get<std::string>() + "/" + e["agent"].get<std::string>() + "/" +
           e["action"].get<std::string>();
  };
  int compared = 0;
  for (const nlohmann::json& e : outcome.events) {
    if (e["type"] == "prediction") {
      for (nlohmann::json a : e["actions"]) {
        a["graph"] = e["graph"];
        forecast[key(a)] = a["duration"].get<double>();
      }
    } else if (e["type"] == "action_started" && forecast.count(key(e))) {
      at_start[key(e)] = forecast[key(e)];
    } else if (e["type"] == "action_finished" && e["result"] == "done" &&
               e["agent"] != "operator" && e["action"] != "check object status") {
      // (check object status is forecast confident at view 0: the simulator renders nothing, so it
      // cannot know at which view the inspector will be confident; the twin stops there)
      const auto it = at_start.find(key(e));
      EXPECT_NE(it, at_start.end()) << key(e) << " ran without a forecast";
      if (it == at_start.end()) continue;
      const double measured = e["duration"].get<double>();
      EXPECT_NEAR(it->second, measured, 0.1 * measured + 0.08) << key(e);
      ++compared;
    }
  }
  return compared;
}

TEST(ScenarioTest, AFaultyAndANonFaultyObjectEndInTheirBoxes) {
  const Outcome outcome =
      RunInspection({"FAULTY", "NON_FAULTY"}, 1, report::PlanningMode::kConcurrent);
  ASSERT_TRUE(outcome.run.completed) << outcome.run.reason;
  EXPECT_EQ(outcome.where.at("object_0"), "faulty_box");
  EXPECT_EQ(outcome.where.at("object_1"), "non_faulty_box");
  // the youBot fetched, the operator handed over, Baxter inspected and sorted
  EXPECT_TRUE(HasEvent(outcome, "action_finished", "action", "grasp"));
  EXPECT_TRUE(HasEvent(outcome, "action_finished", "action", "check object status"));
  EXPECT_TRUE(HasEvent(outcome, "perception", "result", "faulty"));
  std::printf("  two objects: %.1f s simulated, %.1f s wall\n", outcome.run.total,
              outcome.run.wall);
  // the planner's costs were the simulator's: forecasts close to what then happened
  EXPECT_GT(ExpectForecastsMatchTheTwin(outcome), 15);
  // the youBot first fetched the object whose fetch was forecast quickest (same operator work)
  std::map<std::string, double> fetch;
  std::string first_fetch;
  for (const nlohmann::json& e : outcome.events) {
    if (e["type"] == "prediction" && e["t"].get<double>() < 0.05) {
      for (const nlohmann::json& a : e["actions"]) fetch[e["graph"]] += a["cost"].get<double>();
    }
    if (e["type"] == "action_started" && e["action"] == "move to object" && first_fetch.empty()) {
      first_fetch = e["graph"];
    }
  }
  for (const auto& [graph, cost] : fetch)
    std::printf("  fetch %s forecast %.2f\n", graph.c_str(), cost);
  ASSERT_EQ(fetch.size(), 2u);
  const auto quickest = std::min_element(fetch.begin(), fetch.end(),
                                         [](auto& a, auto& b) { return a.second < b.second; });
  EXPECT_EQ(first_fetch, quickest->first);
}

TEST(ScenarioTest, AnNaObjectEndsWithTheOperatorsCheck) {
  const Outcome outcome = RunInspection({"NA"}, 2, report::PlanningMode::kConcurrent);
  ASSERT_TRUE(outcome.run.completed) << outcome.run.reason;
  EXPECT_TRUE(HasEvent(outcome, "perception", "result", "na"));
  EXPECT_TRUE(HasEvent(outcome, "action_finished", "action", "inspect by hand"));
  EXPECT_TRUE(HasEvent(outcome, "action_finished", "action", "put into box"));
  const std::string& where = outcome.where.at("object_0");
  EXPECT_TRUE(where == "faulty_box" || where == "non_faulty_box") << where;
}

// Every reading wrong (faults.misclassification = 1): the faulty object read non_faulty goes
// through the hand-over into the non-faulty box; the operator's final check finds it there and
// puts it into the faulty box.
TEST(ScenarioTest, AWrongReadingIsCorrectedAtTheFinalCheck) {
  const Outcome outcome = RunInspection({"FAULTY"}, 1, report::PlanningMode::kConcurrent,
                                        {"faults.misclassification=1"});
  ASSERT_TRUE(outcome.run.completed) << outcome.run.reason;
  EXPECT_TRUE(HasEvent(outcome, "perception", "result", "non_faulty"));
  EXPECT_TRUE(HasEvent(outcome, "fault", "kind", "misclassified"));
  EXPECT_TRUE(HasEvent(outcome, "fault", "kind", "misplaced"));
  EXPECT_TRUE(HasEvent(outcome, "action_finished", "action", "left grasp"));
  EXPECT_EQ(outcome.where.at("object_0"), "faulty_box");
}

// Baxter's fingers miss every object on the table (faults.baxter_grasp_failure = 1): the
// operator steps in, takes each from the table, inspects it by hand and sorts it.
TEST(ScenarioTest, WhenBaxterCannotGraspTheOperatorTakesTheObjectFromTheTable) {
  const Outcome outcome =
      RunInspection({"FAULTY", "NON_FAULTY"}, 1, report::PlanningMode::kConcurrent,
                    {"faults.baxter_grasp_failure=1"});
  ASSERT_TRUE(outcome.run.completed) << outcome.run.reason;
  int misses = 0, taken = 0;
  for (const nlohmann::json& e : outcome.events) {
    if (e["type"] == "fault" && e["kind"] == "grasp_failed" && e["agent"] == "baxter_right") {
      ++misses;
    }
    if (e["type"] == "action_finished" && e["action"] == "take from table" &&
        e["result"] == "done") {
      ++taken;
    }
  }
  EXPECT_GE(misses, 2);
  EXPECT_EQ(taken, 2);
  EXPECT_FALSE(HasEvent(outcome, "action_finished", "action", "check object status"));
  EXPECT_EQ(outcome.where.at("object_0"), "faulty_box");
  EXPECT_EQ(outcome.where.at("object_1"), "non_faulty_box");
}

// Beyond the paper: the object carries rendered defects instead of a tag, and the inspection
// classifies its surface from the views (object masked by depth and colour, the fingers out).
// The classifier's accuracy is measured in docs/benchmarks.md; this run checks the wiring.
// inspection.save_views writes every view taken, with its mask, for a look at what was read.
TEST(ScenarioTest, AVisuallyFaultyObjectIsClassifiedFromItsSurface) {
  const std::filesystem::path views = std::filesystem::temp_directory_path() /
                                      ("conchrc_scenario_views_" + std::to_string(::getpid()));
  std::filesystem::remove_all(views);
  const Outcome outcome =
      RunInspection({"FAULTY"}, 1, report::PlanningMode::kConcurrent,
                    {"inspection.save_views=" + views.string()}, {"objects.surface=visual"});
  ASSERT_TRUE(outcome.run.completed) << outcome.run.reason;
  const auto inspection =
      std::find_if(outcome.events.begin(), outcome.events.end(),
                   [](const nlohmann::json& e) { return e["type"] == "perception"; });
  ASSERT_NE(inspection, outcome.events.end());
  EXPECT_EQ((*inspection)["result"], "faulty");
  EXPECT_FALSE((*inspection)["views"].empty());
  EXPECT_EQ(outcome.where.at("object_0"), "faulty_box");
  const int taken = (*inspection)["views_taken"].get<int>();
  for (int k = 0; k < taken; ++k) {
    const std::string name = "seed-1_object_0_view_" + std::to_string(k);
    EXPECT_TRUE(std::filesystem::is_regular_file(views / (name + ".png"))) << name;
    EXPECT_TRUE(std::filesystem::is_regular_file(views / (name + "_mask.png"))) << name;
  }
  EXPECT_FALSE(
      std::filesystem::exists(views / ("seed-1_object_0_view_" + std::to_string(taken) + ".png")));
  std::filesystem::remove_all(views);
}

TEST(ScenarioTest, SequentialModeTakesLongerThanConcurrentMode) {
  const Outcome concurrent =
      RunInspection({"FAULTY", "NON_FAULTY"}, 5, report::PlanningMode::kConcurrent);
  const Outcome sequential =
      RunInspection({"FAULTY", "NON_FAULTY"}, 5, report::PlanningMode::kSequential);
  ASSERT_TRUE(concurrent.run.completed) << concurrent.run.reason;
  ASSERT_TRUE(sequential.run.completed) << sequential.run.reason;
  EXPECT_GT(sequential.run.total, concurrent.run.total);
  std::printf("  concurrent %.1f s, sequential %.1f s simulated\n", concurrent.run.total,
              sequential.run.total);
}

// The run is deterministic and always ends with every object accounted for, whether the
// collaboration completes or stalls.
TEST(ScenarioTest, OneSeedGivesIdenticalEventLogs) {
  const Outcome first =
      RunInspection({"FAULTY", "NON_FAULTY"}, 7, report::PlanningMode::kConcurrent);
  const Outcome second =
      RunInspection({"FAULTY", "NON_FAULTY"}, 7, report::PlanningMode::kConcurrent);
  ASSERT_EQ(first.events.size(), second.events.size());
  for (std::size_t i = 0; i < first.events.size(); ++i) {
    EXPECT_EQ(first.events[i].dump(), second.events[i].dump()) << "event " << i;
  }
  EXPECT_GT(first.events.size(), 10u);
}

// High fault probabilities: every fault is recovered (a retry, or the operator steps in), so
// every run completes with every object in a box; the faults are logged.
TEST(ScenarioTest, EveryRunEndsWithEveryObjectAccountedFor) {
  for (const std::uint64_t seed : {11u, 12u}) {
    const Outcome outcome = RunInspection(
        {"FAULTY", "NON_FAULTY", "NA"}, seed, report::PlanningMode::kConcurrent,
        {"faults.youbot_grasp_failure=0.5", "faults.youbot_drop=0.3", "faults.sloppy_gesture=0.3",
         "faults.baxter_grasp_failure=0.3", "max_time=900", "stall_time=200"});
    EXPECT_TRUE(outcome.run.completed) << "seed " << seed << ": " << outcome.run.reason;
    EXPECT_LE(outcome.run.total, 900.0 + 1.0);
    ASSERT_EQ(outcome.where.size(), 3u) << "seed " << seed;
    for (const auto& [object, where] : outcome.where) {
      EXPECT_TRUE(where == "faulty_box" || where == "non_faulty_box") << object << ": " << where;
    }
    EXPECT_TRUE(std::any_of(outcome.events.begin(), outcome.events.end(),
                            [](const nlohmann::json& e) { return e["type"] == "fault"; }));
    ASSERT_FALSE(outcome.events.empty());
    EXPECT_EQ(outcome.events.front()["type"], "run_started");
    EXPECT_EQ(outcome.events.back()["type"], "run_finished");
  }
}

TEST(ScenarioTest, SequentialModeRunsOneActionAtATime) {
  const Outcome outcome = RunInspection({"FAULTY"}, 3, report::PlanningMode::kSequential);
  int in_flight = 0, most = 0;
  for (const nlohmann::json& event : outcome.events) {
    if (event["type"] == "action_started") most = std::max(most, ++in_flight);
    if (event["type"] == "action_finished") --in_flight;
  }
  EXPECT_EQ(most, 1);
}

// --- scene perception: the knowledge base grounded through the motion-capture stand-in ---

twin::Cell BuildCell(const std::vector<std::string>& labels, std::uint64_t seed) {
  twin::CellConfig cell_config = twin::LoadCellConfig(twin::DefaultCellPath());
  std::string list;
  for (const std::string& label : labels) list += (list.empty() ? "" : ",") + label;
  twin::ApplyOverride(&cell_config, "objects.labels=" + list);
  cell_config.objects.seed = seed;
  return twin::Cell::Build(cell_config);
}

ScenarioConfig SceneConfig(const std::vector<std::string>& overrides) {
  ScenarioConfig config = LoadScenarioConfig("");
  for (const std::string& assignment : overrides) ApplyScenarioOverride(&config, assignment);
  return config;
}

Eigen::Vector3d TruePosition(const mjData& data, int body) {
  return Eigen::Vector3d(data.xpos + 3 * body);
}

const control::ActionRequest kApproachObject0{control::ActionKind::kApproach,
                                              control::Target::kObject, 0};
const control::ActionRequest kApproachFaultyBox{control::ActionKind::kApproach,
                                                control::Target::kFaultyBox, -1};

TEST(SceneFeedTest, TheKnowledgeBaseDiffersFromTheTruthByTheConfiguredNoise) {
  const twin::Cell cell = BuildCell({"FAULTY"}, 1);
  twin::PhysicsLoop loop(cell);
  const ScenarioConfig config =
      SceneConfig({"scene.position_noise=0.003", "scene.orientation_noise=0", "scene.dropout=0",
                   "scene.average=0"});  // the samples as they are (averaging: scene_average_test)
  SceneFeed feed(loop.model(), config, 42);
  control::KnowledgeBase knowledge =
      control::DefaultKnowledge(loop.model(), *loop.data(), cell.places().robots);
  const int body = cell.objects()[0].body;
  constexpr int kSamples = 400;
  Eigen::Vector3d sum = Eigen::Vector3d::Zero(), squares = Eigen::Vector3d::Zero();
  int samples = 0;
  while (samples < kSamples) {
    ASSERT_TRUE(loop.Step()) << loop.warnings();
    if (!feed.Poll(*loop.data())) continue;
    ++samples;
    EXPECT_EQ(feed.Stale(kApproachObject0, loop.time()), "");
    feed.Ground(kApproachObject0, *loop.data(), &knowledge);
    // after a step xpos is that of the observed instant (the kinematics before integration)
    const Eigen::Vector3d error = knowledge.objects[0].position - TruePosition(*loop.data(), body);
    sum += error;
    squares += error.cwiseProduct(error);
    // no orientation noise: the heading is the true one
    const mjtNum* r = loop.data()->xmat + 9 * body;
    EXPECT_NEAR(knowledge.objects[0].yaw, std::atan2(r[3], r[0]), 1e-9);
  }
  for (int axis = 0; axis < 3; ++axis) {
    const double mean = sum[axis] / kSamples;
    const double sd = std::sqrt(squares[axis] / kSamples - mean * mean);
    // 1200 draws: the sd's own spread is about 2 %, the mean's 0.15 mm
    EXPECT_NEAR(sd, 0.003, 0.0003) << "axis " << axis;
    EXPECT_NEAR(mean, 0.0, 0.0006) << "axis " << axis;
  }
  // the box's drop point: the drop site's offset from the observed box position
  const int site = mj_name2id(&loop.model(), mjOBJ_SITE, "faulty_box_drop");
  ASSERT_GE(site, 0);
  feed.Ground(kApproachFaultyBox, *loop.data(), &knowledge);
  const double drop_error =
      (knowledge.faulty_box_drop - Eigen::Vector3d(loop.data()->site_xpos + 3 * site)).norm();
  EXPECT_GT(drop_error, 0.0);
  EXPECT_LT(drop_error, 0.02);  // under 4 sd of the 3-axis norm
  // orientation noise turns an object's heading, but not a box's drop point: the box stands on
  // the floor and its site is straight above it, so its observed tilt is ignored
  SceneFeed tilted(loop.model(),
                   SceneConfig({"scene.position_noise=0", "scene.orientation_noise=0.05"}), 3);
  do {
    ASSERT_TRUE(loop.Step());
  } while (!tilted.Poll(*loop.data()));
  tilted.Ground(kApproachFaultyBox, *loop.data(), &knowledge);
  EXPECT_NEAR(
      (knowledge.faulty_box_drop - Eigen::Vector3d(loop.data()->site_xpos + 3 * site)).norm(), 0.0,
      1e-9);
  const mjtNum* r = loop.data()->xmat + 9 * body;
  const double yaw_error =
      std::remainder(knowledge.objects[0].yaw - std::atan2(r[3], r[0]), 2 * 3.14159265358979323846);
  EXPECT_GT(std::abs(yaw_error), 1e-6);
  EXPECT_LT(std::abs(yaw_error), 0.25);  // 5 sd

  const nlohmann::json summary = feed.Summary();
  EXPECT_EQ(summary["grounded"], kSamples + 1);
  EXPECT_EQ(summary["dropped"], 0);
  EXPECT_NEAR(summary["position_error_rms"].get<double>(), 0.003 * std::sqrt(3.0), 0.0005);
}

TEST(SceneFeedTest, ADroppedSampleKeepsTheLastObservation) {
  const twin::Cell cell = BuildCell({"FAULTY"}, 1);
  twin::PhysicsLoop loop(cell);
  const ScenarioConfig config = SceneConfig({"scene.position_noise=0.003", "scene.dropout=0.5"});
  SceneFeed feed(loop.model(), config, 7);
  control::KnowledgeBase knowledge =
      control::DefaultKnowledge(loop.model(), *loop.data(), cell.places().robots);
  Eigen::Vector3d last = Eigen::Vector3d::Constant(std::nan(""));
  int samples = 0, dropped = 0;
  while (samples < 200) {
    ASSERT_TRUE(loop.Step()) << loop.warnings();
    if (!feed.Poll(*loop.data())) continue;
    ++samples;
    const perception::PoseObservation& seen = feed.observer().observations()[0];
    feed.Ground(kApproachObject0, *loop.data(), &knowledge);
    if (seen.fresh) {
      EXPECT_NE(knowledge.objects[0].position, last);  // a new noisy sample
      last = knowledge.objects[0].position;
    } else if (seen.valid) {
      ++dropped;
      EXPECT_EQ(knowledge.objects[0].position, last) << "sample " << samples;
      // at most max_age old in these runs of drops: still usable
      if (loop.time() - seen.stamp_s <= config.max_age) {
        EXPECT_EQ(feed.Stale(kApproachObject0, loop.time()), "");
      }
    }
  }
  EXPECT_GT(dropped, 60);
  EXPECT_LT(dropped, 140);
}

TEST(SceneFeedTest, AStaleOrNeverObservedPoseIsNamed) {
  const twin::Cell cell = BuildCell({"FAULTY"}, 1);
  twin::PhysicsLoop loop(cell);
  // every sample dropped: nothing is ever observed
  SceneFeed blind(loop.model(), SceneConfig({"scene.dropout=1"}), 1);
  for (int i = 0; i < 20; ++i) {
    ASSERT_TRUE(loop.Step());
    blind.Poll(*loop.data());
  }
  EXPECT_EQ(blind.Stale(kApproachObject0, loop.time()), "object_0 never observed");
  EXPECT_EQ(blind.Stale(kApproachFaultyBox, loop.time()), "faulty_box never observed");
  // an action on a fixed place of the layout needs no observation
  const control::ActionRequest camera{control::ActionKind::kApproach, control::Target::kInspection,
                                      -1};
  EXPECT_EQ(blind.Stale(camera, loop.time()), "");

  // observed once, then not for half a second
  SceneFeed feed(loop.model(), SceneConfig({}), 1);
  do {
    ASSERT_TRUE(loop.Step());
  } while (!feed.Poll(*loop.data()));
  EXPECT_EQ(feed.Stale(kApproachObject0, loop.time()), "");
  ASSERT_TRUE(loop.StepFor(0.5));
  const std::string stale = feed.Stale(kApproachObject0, loop.time());
  EXPECT_NE(stale.find("object_0 last observed 0.50"), std::string::npos) << stale;
  EXPECT_NE(stale.find("scene.max_age 0.250 s"), std::string::npos) << stale;
}

TEST(SceneFeedTest, OutOfRangeSceneKeysAreErrorsNamingTheKey) {
  for (const std::string assignment :
       {"scene.position_noise=-0.001", "scene.orientation_noise=-0.1", "scene.dropout=1.5",
        "scene.dropout=-0.1", "scene.rate=0", "scene.rate=-120", "scene.max_age=0",
        "scene.max_wait=-1", "scene.lag=1"}) {
    ScenarioConfig config = LoadScenarioConfig("");
    const std::string key = assignment.substr(0, assignment.find('='));
    try {
      ApplyScenarioOverride(&config, assignment);
      ADD_FAILURE() << "no error for " << assignment;
    } catch (const twin::ConfigError& error) {
      EXPECT_NE(std::string(error.what()).find(key), std::string::npos) << error.what();
    }
  }
  // what the keys mean together and for this cell: checked where the scene is set up
  const twin::Cell cell = BuildCell({"FAULTY"}, 1);
  twin::PhysicsLoop loop(cell);  // 2 ms physics step: 500 Hz
  for (const auto& [overrides, key] :
       {std::pair{std::vector<std::string>{"scene.rate=120", "scene.max_age=0.005"},
                  "scene.max_age"},
        std::pair{std::vector<std::string>{"scene.rate=1000"}, "scene.rate"}}) {
    try {
      SceneFeed feed(loop.model(), SceneConfig(overrides), 1);
      ADD_FAILURE() << "no error for " << key;
    } catch (const twin::ConfigError& error) {
      EXPECT_NE(std::string(error.what()).find(key), std::string::npos) << error.what();
    }
  }
  // the resolved configuration records every scene key
  const nlohmann::json scene = ToJson(LoadScenarioConfig(""))["scene"];
  for (const char* key :
       {"position_noise", "orientation_noise", "dropout", "rate", "max_age", "max_wait"}) {
    EXPECT_TRUE(scene.contains(key)) << key;
  }
}

TEST(SceneFeedTest, AnActionWaitsForTheSceneThenStartsOrFailsNamingThePose) {
  const twin::Cell cell = BuildCell({"FAULTY"}, 1);
  using control::ActionKind;
  using control::Target;
  const RobotTask fetch{1, control::Agent::kYoubotBase, {ActionKind::kMoveTo, Target::kObject, 0}};
  const RobotTask other{
      2, control::Agent::kYoubotBase, {ActionKind::kMoveTo, Target::kOperator, -1}};
  std::mt19937_64 faults(1);
  std::string reason;
  {
    // never observed, no waiting: refused at once
    twin::PhysicsLoop loop(cell);
    const ScenarioConfig config = SceneConfig({"scene.dropout=1", "scene.max_wait=0"});
    SceneFeed feed(loop.model(), config, 1);
    TwinLoop twin_loop(loop, config.control_period);
    const std::unique_ptr<RobotAgents> agents = MakeRobotAgents(twin_loop, config, faults, feed);
    EXPECT_FALSE(agents->Start(fetch, &reason));
    EXPECT_EQ(reason, "scene perception: object_0 never observed");
  }
  {
    // never observed: waits scene.max_wait, then fails naming the pose
    twin::PhysicsLoop loop(cell);
    const ScenarioConfig config = SceneConfig({"scene.dropout=1", "scene.max_wait=0.1"});
    SceneFeed feed(loop.model(), config, 1);
    TwinLoop twin_loop(loop, config.control_period);
    const std::unique_ptr<RobotAgents> agents = MakeRobotAgents(twin_loop, config, faults, feed);
    ASSERT_TRUE(agents->Start(fetch, &reason)) << reason;
    EXPECT_FALSE(agents->Start(other, &reason));
    EXPECT_EQ(reason, "busy (waiting for scene perception)");
    std::optional<RobotAck> ack;
    while (!ack && loop.time() < 1.0) {
      ASSERT_TRUE(loop.Step());
      feed.Poll(*loop.data());
      ack = agents->PopAck();
    }
    ASSERT_TRUE(ack.has_value());
    EXPECT_EQ(ack->id, 1);
    EXPECT_FALSE(ack->done);
    EXPECT_NE(ack->reason_text().find("scene perception: object_0 never observed, waited 0.10"),
              std::string::npos)
        << ack->reason_text();
    EXPECT_NEAR(ack->duration, 0.1, 0.003);
    EXPECT_EQ(feed.Summary()["waited"], 1);
    EXPECT_EQ(feed.Summary()["wait_failed"], 1);
  }
  {
    // asked before the first sample: starts at the first one
    twin::PhysicsLoop loop(cell);
    const ScenarioConfig config = SceneConfig({});
    SceneFeed feed(loop.model(), config, 1);
    TwinLoop twin_loop(loop, config.control_period);
    const std::unique_ptr<RobotAgents> agents = MakeRobotAgents(twin_loop, config, faults, feed);
    ASSERT_TRUE(agents->Start(fetch, &reason)) << reason;
    ASSERT_TRUE(loop.Step());
    ASSERT_TRUE(feed.Poll(*loop.data()));
    EXPECT_FALSE(agents->PopAck().has_value());
    // now the execution manager runs it
    EXPECT_FALSE(agents->Start(other, &reason));
    EXPECT_EQ(reason, "busy");
    EXPECT_EQ(feed.Summary()["grounded"], 1);
  }
}

// A user's expectation: mocap-like noise (the default, 0.5 mm and 0.01 rad) with a fifth of the
// samples dropped still sorts the objects. (At 1 mm this seed's right-arm grasp fails five times
// since commit 3081102: docs/scenario.md, Scene perception.)
TEST(ScenarioTest, NoisyScenePerceptionStillSortsTheObjects) {
  const Outcome outcome = RunInspection({"FAULTY", "NON_FAULTY"}, 1,
                                        report::PlanningMode::kConcurrent, {"scene.dropout=0.2"});
  ASSERT_TRUE(outcome.run.completed) << outcome.run.reason;
  EXPECT_EQ(outcome.where.at("object_0"), "faulty_box");
  EXPECT_EQ(outcome.where.at("object_1"), "non_faulty_box");
  const auto scene =
      std::find_if(outcome.events.begin(), outcome.events.end(),
                   [](const nlohmann::json& e) { return e["type"] == "scene_perception"; });
  ASSERT_NE(scene, outcome.events.end());
  // 20 % of the samples dropped; the poses the robots used were noisy, not exact
  const double dropped = (*scene)["dropped"].get<double>() / (*scene)["samples"].get<double>();
  EXPECT_NEAR(dropped, 0.2, 0.01);
  EXPECT_GT((*scene)["grounded"].get<int>(), 0);
  EXPECT_GT((*scene)["position_error_rms"].get<double>(), 0.0);
  EXPECT_LT((*scene)["position_error_max"].get<double>(), 0.005);
  std::printf("  noisy scene: %.1f s simulated, %.1f s wall, %s\n", outcome.run.total,
              outcome.run.wall, scene->dump().c_str());
}

}  // namespace
}  // namespace conchrc::app
