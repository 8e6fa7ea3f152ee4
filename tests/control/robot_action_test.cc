// The robot-action vocabulary's names are what graph files and event logs use: they must read
// back, stay distinct, and name nothing for the operator (who is not a robot agent).
#include "control/robot_action.h"

#include <gtest/gtest.h>

#include <set>
#include <string>

namespace conchrc::control {
namespace {

TEST(RobotAction, EveryAgentsGraphNameReadsBackAsThatAgent) {
  std::set<std::string> names;
  for (int i = 0; i < kAgentCount; ++i) {
    const Agent agent = static_cast<Agent>(i);
    names.insert(std::string(ToString(agent)));
    EXPECT_EQ(AgentFromName(ToString(agent)), agent);
  }
  EXPECT_EQ(names.size(), static_cast<std::size_t>(kAgentCount));
  EXPECT_EQ(AgentFromName("baxter_right"), Agent::kBaxterRight);
  EXPECT_FALSE(AgentFromName("human").has_value());
  EXPECT_FALSE(AgentFromName("").has_value());
}

TEST(RobotAction, FailureReasonsHaveDistinctNamesAndNoneHasNone) {
  EXPECT_EQ(ToString(FailReason::kNone), "");
  std::set<std::string> names;
  for (FailReason reason :
       {FailReason::kUnreachable, FailReason::kGraspFailed, FailReason::kObjectDropped,
        FailReason::kTimedOut, FailReason::kStopped})
    names.insert(std::string(ToString(reason)));
  EXPECT_EQ(names.size(), 5u);
  EXPECT_EQ(ToString(FailReason::kObjectDropped), "object_dropped");
  EXPECT_EQ(ToString(Rejection::kNone), "");
  EXPECT_EQ(ToString(ActionResult::kFailed), "failed");
}

}  // namespace
}  // namespace conchrc::control
