#include "planning/task_planner.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <map>
#include <memory>
#include <optional>
#include <string>
#include <vector>

#include "planning/yaml_format.h"

namespace conchrc::planning {
namespace {

std::shared_ptr<const Model> Inspection(int objects, const char* file = "inspection.yaml") {
  return std::make_shared<const Model>(
      LoadModel(std::string(CONCHRC_MODELS_DIR) + "/graphs/" + file, objects));
}

// A forecast of 300 s for every youBot action, far above the operator's fetch's static 40 + 5,
// and none for the other agents (their static costs stand).
ActionCostFn SlowYoubot() {
  return [](const Model& model, ActionId, AgentId agent) -> std::optional<double> {
    if (model.agent(agent).name.starts_with("youbot")) return 300.0;
    return std::nullopt;
  };
}

// Plays the model to the end: every assignment completes at once, classification choices are
// resolved from `labels` (per object, 1-based index - 1). Returns the largest number of actions
// in flight at once.
int PlayToTheEnd(Engine* engine, TaskPlanner* planner, const std::vector<std::string>& labels,
                 int* steps_taken) {
  int most_in_flight = 0;
  int idle = 0;
  for (int tick = 0; tick < 10000 && !engine->solved(); ++tick) {
    std::vector<Assignment> assignments = planner->Assign();
    most_in_flight = std::max(most_in_flight, planner->in_flight());
    for (const ArcId choice : planner->PendingChoices()) {
      const Model& model = engine->model();
      const int object = model.graph(model.arc(choice).graph).object;
      const std::string& label = labels[static_cast<std::size_t>(object - 1)];
      const std::string_view name = model.arc(choice).name;
      if ((label == "faulty" && name == "classified faulty") ||
          (label == "non_faulty" && name == "classified non faulty") ||
          (label == "na" && name == "classified na")) {
        EXPECT_TRUE(planner->Resolve(choice).ok()) << name;
      }
    }
    for (const Assignment& assignment : assignments) {
      EXPECT_TRUE(planner->Done(assignment).ok()) << engine->model().action(assignment.action).name;
      ++*steps_taken;
    }
    // Two quiet ticks in a row (the first may only have resolved a choice): nothing left to do.
    idle = assignments.empty() && planner->in_flight() == 0 ? idle + 1 : 0;
    if (idle >= 2) break;
  }
  return most_in_flight;
}

TEST(TaskPlannerTest, ConcurrentRunSolvesEveryObjectWithSeveralAgentsAtOnce) {
  Engine engine(Inspection(3));
  TaskPlanner planner(&engine, {});
  int steps = 0;
  const int most = PlayToTheEnd(&engine, &planner, {"faulty", "non_faulty", "na"}, &steps);
  EXPECT_TRUE(engine.solved());
  EXPECT_GT(most, 1);
  EXPECT_GT(steps, 20);
}

TEST(TaskPlannerTest, SequentialModeKeepsOneActionInFlight) {
  Engine engine(Inspection(2, "inspection_sequential.yaml"));
  TaskPlanner planner(&engine, {.sequential = true});
  int steps = 0;
  const int most = PlayToTheEnd(&engine, &planner, {"faulty", "non_faulty"}, &steps);
  EXPECT_TRUE(engine.solved());
  EXPECT_EQ(most, 1);
}

TEST(TaskPlannerTest, AnAgentGetsOneActionAtATime) {
  Engine engine(Inspection(4));
  TaskPlanner planner(&engine, {});
  const std::vector<Assignment> first = planner.Assign();
  ASSERT_FALSE(first.empty());
  for (std::size_t i = 0; i < first.size(); ++i) {
    for (std::size_t j = i + 1; j < first.size(); ++j) EXPECT_NE(first[i].agent, first[j].agent);
  }
  // The youBot starts with one object only.
  int youbot_moves = 0;
  for (const Assignment& a : first)
    youbot_moves += engine.model().action(a.action).name == "move to object";
  EXPECT_EQ(youbot_moves, 1);
}

TEST(TaskPlannerTest, RepeatedGraspFailuresHandTheObjectToTheOperator) {
  Engine engine(Inspection(1));
  TaskPlanner planner(&engine, {.failure_penalty = 100.0});
  const Model& model = engine.model();
  bool operator_fetched = false;
  for (int tick = 0; tick < 200 && !operator_fetched; ++tick) {
    for (const Assignment& a : planner.Assign()) {
      const std::string_view name = model.action(a.action).name;
      if (name == "grasp" && model.agent(a.agent).name == "youbot_arm") {
        planner.Failed(a);  // the youBot never manages to grasp
      } else if (name == "fetch object") {
        operator_fetched = true;
        EXPECT_EQ(model.agent(a.agent).name, "operator");
      } else {
        ASSERT_TRUE(planner.Done(a).ok()) << name;
      }
    }
  }
  EXPECT_TRUE(operator_fetched);
}

// The operator's fetch is a recovery (models/graphs/inspection.yaml): however slow the youBot is
// forecast, far above the fetch's static 40 + 5, the youBot picks while it has not failed; one
// failed grasp opens the recovery, which is then the cheaper path and the operator fetches.
TEST(TaskPlannerTest, TheOperatorFetchesOnlyAfterTheYoubotFailedHoweverSlowItIsForecast) {
  Engine engine(Inspection(1));
  const Model& model = engine.model();
  TaskPlanner planner(&engine, {}, SlowYoubot());
  const ArcId fetches = model.FindArc("youbot#1/operator fetches");
  ASSERT_NE(fetches, kNone);
  std::vector<std::string> done;
  bool grasp_failed = false, operator_fetched = false;
  for (int tick = 0; tick < 50 && !operator_fetched; ++tick) {
    for (const Assignment& a : planner.Assign()) {
      const std::string name(model.action(a.action).name);
      if (name == "fetch object") {
        operator_fetched = true;
        EXPECT_TRUE(grasp_failed);
        EXPECT_EQ(model.agent(a.agent).name, "operator");
      } else if (name == "grasp" && model.agent(a.agent).name == "youbot_arm" && !grasp_failed) {
        EXPECT_TRUE(planner.RecoveryClosed(fetches));
        planner.Failed(a);  // the youBot's first grasp fails
        grasp_failed = true;
        EXPECT_FALSE(planner.RecoveryClosed(fetches));
      } else {
        ASSERT_TRUE(planner.Done(a).ok()) << name;
        done.push_back(name);
      }
    }
  }
  EXPECT_TRUE(operator_fetched);
  // before the failure the youBot drove to the object and approached it, slow as it was
  EXPECT_NE(std::find(done.begin(), done.end(), "move to object"), done.end());
  EXPECT_NE(std::find(done.begin(), done.end(), "approach"), done.end());
}

// The Simulator forecasting the youBot's approach to fail from the present state opens the
// operator's fetch as a failure would (the twin's forecast of an unreachable object).
TEST(TaskPlannerTest, AForecastFailureOpensTheRecoveryAsAFailureWould) {
  Engine engine(Inspection(1));
  const Model& model = engine.model();
  TaskPlanner planner(&engine, {}, SlowYoubot());
  const ArcId pick = model.FindArc("youbot#1/pick object");
  const ArcId fetches = model.FindArc("youbot#1/operator fetches");
  ASSERT_NE(pick, kNone);
  for (const Assignment& a : planner.Assign()) {
    ASSERT_EQ(model.action(a.action).name, "move to object");
    ASSERT_TRUE(planner.Done(a).ok());
  }
  EXPECT_TRUE(planner.RecoveryClosed(fetches));
  EXPECT_TRUE(planner.ForecastFailure(model.arc(pick).first_action));   // `approach`
  EXPECT_FALSE(planner.ForecastFailure(model.arc(pick).first_action));  // told already
  EXPECT_FALSE(planner.RecoveryClosed(fetches));
  engine.RefreshCosts();
  const std::vector<Assignment> next = planner.Assign();
  ASSERT_EQ(next.size(), 1u);
  EXPECT_EQ(model.action(next[0].action).name, "fetch object");
}

// Without a failure the slow youBot does the whole fetch and the operator only takes the object
// from it; a dropped object (its `move to operator` blocked) opens the pick-up from the floor.
TEST(TaskPlannerTest, ASlowHealthyYoubotKeepsItsFetchesAndADropOpensThePickUp) {
  for (const bool drop : {false, true}) {
    Engine engine(Inspection(1));
    const Model& model = engine.model();
    TaskPlanner planner(&engine, {}, SlowYoubot());
    std::vector<std::string> operator_actions;
    for (int tick = 0; tick < 50; ++tick) {
      const std::vector<Assignment> assigned = planner.Assign();
      if (assigned.empty()) break;
      for (const Assignment& a : assigned) {
        const std::string name(model.action(a.action).name);
        if (model.agent(a.agent).human) operator_actions.push_back(name);
        if (drop && name == "move to operator") {
          planner.Block(a.action);  // the youBot dropped the object on the way
          planner.Failed(a);
        } else {
          ASSERT_TRUE(planner.Done(a).ok()) << name;
        }
      }
      if (engine.met(model.FindNode("youbot#1/obj on table"))) break;
    }
    EXPECT_TRUE(engine.met(model.FindNode("youbot#1/obj on table"))) << drop;
    EXPECT_EQ(std::count(operator_actions.begin(), operator_actions.end(), "fetch object"), 0);
    const std::vector<std::string> expected =
        drop ? std::vector<std::string>{"fetch dropped object", "put down"}
             : std::vector<std::string>{"pick up gesture", "take object", "put down"};
    EXPECT_EQ(operator_actions, expected) << drop;
  }
}

TEST(TaskPlannerTest, BlockedActionsAreNeverAssigned) {
  Engine engine(Inspection(1));
  TaskPlanner planner(&engine, {});
  const Model& model = engine.model();
  for (ActionId action = 0; action < static_cast<ActionId>(model.actions().size()); ++action) {
    if (model.action(action).name == "move to object") planner.Block(action);
  }
  for (const Assignment& a : planner.Assign()) {
    EXPECT_NE(model.action(a.action).name, "move to object");
  }
}

// The simulator's predictions arrive through the cost hook once the state is settled (the
// reached nodes met, so the fetches are feasible) and decide which object the youBot takes next.
TEST(TaskPlannerTest, CostsUpdatedBeforeAllocationChooseTheNextObject) {
  Engine engine(Inspection(3));
  const Model& model = engine.model();
  std::map<ActionId, double> predicted;
  TaskPlanner planner(&engine, {},
                      [&](const Model&, ActionId action, AgentId) -> std::optional<double> {
                        const auto it = predicted.find(action);
                        if (it == predicted.end()) return std::nullopt;
                        return it->second;
                      });
  int updates = 0;
  bool fetches_feasible = true;
  planner.SetBeforeAllocation([&] {
    ++updates;
    if (!predicted.empty()) return false;
    for (ActionId action = 0; action < static_cast<ActionId>(model.actions().size()); ++action) {
      if (model.action(action).name != "move to object") continue;
      const ArcId arc = model.action(action).arc;
      fetches_feasible = fetches_feasible && engine.arc_feasible(arc);
      // object 3 is the quickest to fetch
      predicted[action] = model.graph(model.arc(arc).graph).object == 3 ? 5.0 : 50.0;
    }
    return true;
  });
  const std::vector<Assignment> first = planner.Assign();
  EXPECT_EQ(updates, 1);
  EXPECT_TRUE(fetches_feasible);
  const auto fetch = std::find_if(first.begin(), first.end(), [&](const Assignment& a) {
    return model.action(a.action).name == "move to object";
  });
  ASSERT_NE(fetch, first.end());
  EXPECT_EQ(fetch->object, 3);
  EXPECT_EQ(fetch->cost, 5.0);
  EXPECT_TRUE(planner.Started(model.arc(fetch->arc).graph));
  // while object 3's fetch needs the youBot, no other youBot instance may start
  for (const GraphId g : model.concurrent()) {
    if (planner.group(g) == "youbot" && model.graph(g).object != 3) {
      EXPECT_FALSE(planner.MayStart(g));
    }
  }
}

// Assignments that wait for a forecast still running (the bridge's background forecasts): a
// deferred unstarted instance holds its whole group's start, a deferred started one gets
// nothing; once no longer deferred they are assigned as they would have been.
TEST(TaskPlannerTest, DeferredInstancesWaitAndHoldTheirGroupsStart) {
  Engine engine(Inspection(3));
  const Model& model = engine.model();
  std::map<ActionId, double> predicted;
  for (ActionId action = 0; action < static_cast<ActionId>(model.actions().size()); ++action) {
    if (model.action(action).name != "move to object") continue;
    const int object = model.graph(model.arc(model.action(action).arc).graph).object;
    predicted[action] = object == 3 ? 5.0 : 50.0;
  }
  TaskPlanner planner(&engine, {},
                      [&](const Model&, ActionId action, AgentId) -> std::optional<double> {
                        const auto it = predicted.find(action);
                        if (it == predicted.end()) return std::nullopt;
                        return it->second;
                      });
  GraphId youbot3 = kNone;
  for (const GraphId g : model.concurrent()) {
    if (planner.group(g) == "youbot" && model.graph(g).object == 3) youbot3 = g;
  }
  ASSERT_NE(youbot3, kNone);
  bool defer = true;
  planner.SetDeferred([&](GraphId instance) { return defer && instance == youbot3; });
  const auto youbot_assigned = [&](const std::vector<Assignment>& assigned) {
    return std::count_if(assigned.begin(), assigned.end(), [&](const Assignment& a) {
      return planner.group(planner.TopInstance(a.graph)) == "youbot";
    });
  };
  // object 3's instance is deferred: no youBot instance starts, not even another object's
  EXPECT_EQ(youbot_assigned(planner.Assign()), 0);
  EXPECT_FALSE(planner.Started(youbot3));
  defer = false;
  const std::vector<Assignment> first = planner.Assign();
  ASSERT_EQ(youbot_assigned(first), 1);
  const auto fetch = std::find_if(first.begin(), first.end(), [&](const Assignment& a) {
    return model.action(a.action).name == "move to object";
  });
  ASSERT_NE(fetch, first.end());
  EXPECT_EQ(fetch->object, 3);
  // started and deferred: its next action waits
  ASSERT_TRUE(planner.Done(*fetch).ok());
  defer = true;
  EXPECT_EQ(youbot_assigned(planner.Assign()), 0);
  defer = false;
  const std::vector<Assignment> next = planner.Assign();
  ASSERT_EQ(youbot_assigned(next), 1);
  for (const Assignment& a : next) {
    if (planner.group(planner.TopInstance(a.graph)) == "youbot") {
      EXPECT_EQ(a.object, 3);
    }
  }
}

}  // namespace
}  // namespace conchrc::planning
