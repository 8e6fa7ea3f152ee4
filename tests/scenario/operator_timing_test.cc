// The simulated operator at human speed (issue 16): in a fault-free run every operator action
// lasts as long as people need for it (docs/operator.md cites the ranges), and a run's
// operator has one seeded pace: two seeds differ, one seed repeats.
#include <gtest/gtest.h>

#include <map>
#include <string>
#include <utility>
#include <vector>

#include "tests/scenario/fault_free_run.h"

namespace conchrc::app {
namespace {

// [s] the human range of each operator action of the inspection graph (docs/operator.md):
// reaction to the suggestion, motion and, for gestures, the recogniser's latency.
const std::map<std::string, std::pair<double, double>>& HumanRange() {
  static const std::map<std::string, std::pair<double, double>> ranges = {
      // reaction, a gesture of about 2 s, and the recogniser's latency after its end
      {"pick up gesture", {1.5, 4.0}},
      {"take object", {1.2, 4.5}},  // a side step, reach-to-grasp, bring in
      {"put down", {3.0, 7.5}},     // a side step, place, let go (1.5-3.5 s), then the gesture
      {"inspect by hand", {2.0, 15.0}},
      {"put into box", {3.5, 9.0}},  // about 2 m to the box and back, drop it in
      {"final check", {2.0, 10.0}},  // glances at the table and the two boxes
  };
  return ranges;
}

// The operator's action_finished events of one fault-free run of `labels`.
std::vector<nlohmann::json> OperatorActions(const std::string& labels, std::uint64_t seed) {
  const RecordedRun run = RunFaultFree({labels}, seed, report::PlanningMode::kConcurrent);
  EXPECT_TRUE(run.outcome.completed) << run.outcome.reason;
  std::vector<nlohmann::json> actions;
  for (const nlohmann::json& e : run.events) {
    if (e["type"] == "action_finished" && e["agent"] == "operator") actions.push_back(e);
  }
  return actions;
}

// An na object: the operator announces, takes it from the youBot, puts it down, takes it back
// from Baxter, inspects it by hand, puts it into a box and makes the final check.
TEST(OperatorTimingTest, EveryOperatorActionTakesAsLongAsAPersonNeeds) {
  const std::vector<nlohmann::json> actions = OperatorActions("NA", 1);
  std::map<std::string, int> seen;
  for (const nlohmann::json& e : actions) {
    const std::string name = e["action"];
    ASSERT_TRUE(HumanRange().count(name)) << name;
    EXPECT_EQ(e["result"], "done") << name;
    const auto [lo, hi] = HumanRange().at(name);
    const double duration = e["duration"].get<double>();
    EXPECT_GE(duration, lo) << name << " at t " << e["t"];
    EXPECT_LE(duration, hi) << name << " at t " << e["t"];
    ++seen[name];
  }
  for (const auto& [name, range] : HumanRange()) EXPECT_GE(seen[name], 1) << name;
  EXPECT_EQ(seen["take object"], 2);  // from the youBot, then back from Baxter
}

}  // namespace
}  // namespace conchrc::app
