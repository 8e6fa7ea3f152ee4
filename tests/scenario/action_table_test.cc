// The typed action table: the shipped graphs resolve completely, the graph's names become the
// right requests and behaviours, and a graph naming an action nothing performs is refused at
// load with the file, the line and the action.
#include "app/scenario/action_table.h"

#include <gtest/gtest.h>
#include <unistd.h>

#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>

#include "planning/yaml_format.h"

namespace conchrc::app {
namespace {

const std::string kGraphs = std::string(CONCHRC_MODELS_DIR) + "/graphs/";

planning::ActionId Find(const planning::Model& model, const std::string& graph,
                        const std::string& arc, const std::string& action) {
  return model.FindAction(model.FindArc(graph + "/" + arc), action);
}

TEST(ActionTableTest, EveryActionOfTheShippedGraphsIsPerformedBySomeone) {
  for (const char* file : {"inspection.yaml", "inspection_sequential.yaml"}) {
    const planning::Model model = planning::LoadModel(kGraphs + file, 2);
    const ActionTable table = ActionTable::Build(model);
    for (std::size_t id = 0; id < model.actions().size(); ++id) {
      const planning::Action& action = model.actions()[id];
      const ActionEntry& entry = table.entry(static_cast<planning::ActionId>(id));
      ASSERT_EQ(entry.performances.size(), action.agents.size()) << file << ": " << action.name;
      for (const planning::AgentId agent : action.agents) {
        EXPECT_EQ(table.performance(static_cast<planning::ActionId>(id), agent).agent, agent);
      }
    }
  }
}

TEST(ActionTableTest, TheGraphsNamesBecomeTypedRequestsAndBehaviours) {
  const planning::Model model = planning::LoadModel(kGraphs + "inspection.yaml", 1);
  const ActionTable table = ActionTable::Build(model);
  const planning::AgentId right = model.FindAgent("baxter_right");
  const planning::AgentId human = model.FindAgent("operator");

  const planning::ActionId camera = Find(model, "baxter#1", "check", "approach camera");
  ASSERT_NE(camera, planning::kNone);
  const Performance& present = table.performance(camera, right);
  EXPECT_FALSE(present.human);
  EXPECT_EQ(present.robot, control::Agent::kBaxterRight);
  EXPECT_EQ(present.request.kind, control::ActionKind::kApproach);
  EXPECT_EQ(present.request.target, control::Target::kInspection);

  const planning::ActionId check = Find(model, "baxter#1", "check", "check object status");
  EXPECT_TRUE(table.entry(check).inspection);
  EXPECT_EQ(table.performance(check, right).request.kind, control::ActionKind::kCheckStatus);

  // one name, two behaviours: the arc tells the operator where to take the object from
  const planning::ActionId from_youbot = Find(model, "youbot#1", "hand over", "take object");
  const planning::ActionId from_baxter = Find(model, "baxter#1", "back to operator", "take object");
  EXPECT_EQ(table.performance(from_youbot, human).behaviour, OperatorAction::kTakeFromYoubot);
  EXPECT_EQ(table.performance(from_baxter, human).behaviour, OperatorAction::kTakeAtStation);
  EXPECT_TRUE(table.entry(from_youbot).needs_free_hand);
  EXPECT_FALSE(table.entry(Find(model, "youbot#1", "put on table", "put down")).needs_free_hand);

  // after a drop the youBot's carry is blocked, its approach is not
  EXPECT_TRUE(table.entry(Find(model, "youbot#1", "bring to operator", "move to operator"))
                  .blocked_after_drop);
  EXPECT_TRUE(table.entry(Find(model, "youbot#1", "hand over", "open gripper")).blocked_after_drop);
  EXPECT_FALSE(table.entry(Find(model, "youbot#1", "pick object", "approach")).blocked_after_drop);

  // the choice arcs name the inspector's labels
  EXPECT_EQ(table.classified_as(model.FindArc("baxter#1/classified non faulty")),
            perception::InspectionLabel::kNonFaulty);
  EXPECT_EQ(table.classified_as(model.FindArc("baxter#1/classified na")),
            perception::InspectionLabel::kNa);
  EXPECT_FALSE(table.classified_as(model.FindArc("baxter#1/grasp")).has_value());
}

TEST(ActionTableTest, NamesAnAgentCannotDoHaveNoRequest) {
  const auto box = RobotRequestFor(control::Agent::kBaxterRight, "approach faulty box");
  ASSERT_TRUE(box.has_value());
  EXPECT_EQ(box->target, control::Target::kFaultyBox);
  EXPECT_FALSE(RobotRequestFor(control::Agent::kYoubotBase, "grasp").has_value());
  EXPECT_FALSE(RobotRequestFor(control::Agent::kYoubotArm, "approach camera").has_value());
  EXPECT_EQ(RobotRequestFor(control::Agent::kYoubotArm, "open gripper")->kind,
            control::ActionKind::kUngrasp);
  EXPECT_FALSE(OperatorActionFor("dance", "hand over").has_value());
}

// Writes the shipped graph with one line's text replaced; returns the file and the 1-based line.
std::pair<std::filesystem::path, int> GraphWith(const std::string& from, const std::string& to) {
  std::ifstream in(kGraphs + "inspection.yaml");
  std::stringstream text;
  text << in.rdbuf();
  std::string yaml = text.str();
  const std::size_t at = yaml.find(from);
  EXPECT_NE(at, std::string::npos) << from;
  const int line = 1 + static_cast<int>(std::count(yaml.begin(), yaml.begin() + at, '\n'));
  yaml.replace(at, from.size(), to);
  const std::filesystem::path path =
      std::filesystem::temp_directory_path() /
      ("conchrc_action_table_" + std::to_string(::getpid()) + ".yaml");
  std::ofstream(path) << yaml;
  return {path, line};
}

TEST(ActionTableTest, AGraphNamingAnActionNothingPerformsIsRefusedAtLoadNamingFileLineAndAction) {
  // (the model keeps no line per action: the error names the line of the arc listing it, "check"
  // four lines above its first action)
  const auto [path, line] = GraphWith("{name: approach camera, agents: [baxter_right]",
                                      "{name: approach the moon, agents: [baxter_right]");
  const planning::Model model = planning::LoadModel(path.string(), 1);  // the graph itself is fine
  try {
    ActionTable::Build(model);
    ADD_FAILURE() << "expected the action table to refuse 'approach the moon'";
  } catch (const std::invalid_argument& e) {
    const std::string what = e.what();
    EXPECT_NE(what.find(path.string() + ":"), std::string::npos) << what;
    EXPECT_NE(what.find("'approach the moon'"), std::string::npos) << what;
    EXPECT_NE(what.find("baxter_right"), std::string::npos) << what;
    const planning::GraphError* error = dynamic_cast<const planning::GraphError*>(&e);
    ASSERT_NE(error, nullptr);
    EXPECT_GT(error->line(), 0);
    EXPECT_LE(error->line(), line);  // the arc's line, just above the action's
    EXPECT_GE(error->line(), line - 5);
  }
  std::filesystem::remove(path);

  // an operator action without a behaviour
  const auto [operator_path, operator_line] =
      GraphWith("{name: inspect by hand, agents: [operator]", "{name: juggle, agents: [operator]");
  const planning::Model juggling = planning::LoadModel(operator_path.string(), 1);
  EXPECT_THROW(ActionTable::Build(juggling), planning::GraphError);
  std::filesystem::remove(operator_path);
  (void)operator_line;
}

}  // namespace
}  // namespace conchrc::app
