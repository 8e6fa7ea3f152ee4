// Event lines and DOT export.
#include "planning/events.h"

#include <gtest/gtest.h>

#include <memory>

#include "planning/dot.h"
#include "planning/yaml_format.h"

namespace conchrc::planning {
namespace {

TEST(Events, ParseQuotedNamesCommentsAndErrors) {
  EventResult error;
  std::optional<Event> event = ParseEvent("done \"youbot#1/pick object\" grasp youbot_arm", &error);
  ASSERT_TRUE(event);
  EXPECT_EQ(event->kind, EventKind::kDoAction);
  EXPECT_EQ(event->name, "youbot#1/pick object");
  EXPECT_EQ(event->action, "grasp");
  EXPECT_EQ(event->agent, "youbot_arm");
  EXPECT_EQ(FormatEvent(*event), "done \"youbot#1/pick object\" grasp youbot_arm");
  EXPECT_FALSE(ParseEvent("   # a comment", &error));
  EXPECT_TRUE(error.ok());
  EXPECT_FALSE(ParseEvent("", &error));
  EXPECT_TRUE(error.ok());
  EXPECT_FALSE(ParseEvent("jump around", &error));
  EXPECT_EQ(error.status, EventStatus::kMalformed);
  EXPECT_FALSE(ParseEvent("met \"unterminated", &error));
  EXPECT_EQ(error.status, EventStatus::kMalformed);
}

TEST(Events, ApplyLinesAndDrawTheState) {
  auto model = std::make_shared<const Model>(
      LoadModel(std::string(CONCHRC_TEST_DATA_DIR) + "/planning/inspect.txt"));
  Engine e(model);
  EXPECT_TRUE(ApplyLine(e, "met Part_onTable").ok());
  EXPECT_TRUE(ApplyLine(e, "solved hPick").ok());
  EXPECT_EQ(ApplyLine(e, "solved hPick").status, EventStatus::kAlreadyDone);
  EXPECT_EQ(ApplyLine(e, "met Nowhere").status, EventStatus::kUnknownName);
  const std::string dot = ToDot(e);
  EXPECT_NE(dot.find("digraph"), std::string::npos);
  EXPECT_NE(dot.find("cluster_1"), std::string::npos);              // the lower graph
  EXPECT_NE(dot.find("fillcolor=\"#9be59b\""), std::string::npos);  // a met node
  EXPECT_NE(dot.find("label=\"refines\""), std::string::npos);
}

}  // namespace
}  // namespace conchrc::planning
