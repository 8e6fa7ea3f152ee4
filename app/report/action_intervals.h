// Agent activity as intervals of simulated time, from a run's action_started / action_finished
// events (docs/scenario.md). Shared by the Table I accounting and the timeline chart.
#ifndef CONCHRC_APP_REPORT_ACTION_INTERVALS_H_
#define CONCHRC_APP_REPORT_ACTION_INTERVALS_H_

#include <array>
#include <cstdint>
#include <functional>
#include <nlohmann/json.hpp>
#include <string>
#include <string_view>
#include <vector>

namespace conchrc::report {

// The five logical agents, in the order the timeline draws them (the graph files' names).
inline constexpr std::array<std::string_view, 5> kAgents = {
    "operator", "baxter_left", "baxter_right", "youbot_base", "youbot_arm"};

// One action of one agent: [start, end] in simulated seconds.
struct ActionBar {
  std::string agent;
  std::string action;
  std::string graph;
  std::string arc;
  std::int64_t object = -1;
  double start = 0.0;
  double end = 0.0;
  // "done" or "failed" (action_finished's result), or "unfinished": started and never
  // acknowledged before the run ended (the bar then ends at the run's end).
  std::string result;
};

// Pairs each agent's action_started with its next action_finished. An action_finished without a
// start begins `duration` before it; a start followed by another start of the same agent, or
// by the end of the events, is closed there as "unfinished". Bars come in the order they end.
// Precondition: the events are valid (ValidateEvent) and in time order.
std::vector<ActionBar> ExtractActionBars(const std::vector<nlohmann::json>& events);

// The run's end in simulated time: run_finished's `t`, else the last event's (0 for none).
double RunEndTime(const std::vector<nlohmann::json>& events);

// Length of the union of the bars of the agents `agent_filter` accepts: time during which at
// least one of them acted (two arms moving at once count once).
double BusyTime(const std::vector<ActionBar>& bars,
                const std::function<bool(const std::string& agent)>& agent_filter);

}  // namespace conchrc::report

#endif  // CONCHRC_APP_REPORT_ACTION_INTERVALS_H_
