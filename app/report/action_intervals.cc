#include "app/report/action_intervals.h"

#include <algorithm>
#include <map>
#include <utility>

namespace conchrc::report {
namespace {

using nlohmann::json;

std::string StringOr(const json& event, const char* key, const std::string& fallback) {
  const auto it = event.find(key);
  return it != event.end() && it->is_string() ? it->get<std::string>() : fallback;
}

std::int64_t ObjectOf(const json& event) {
  const auto it = event.find("object");
  return it != event.end() && it->is_number_integer() ? it->get<std::int64_t>() : -1;
}

ActionBar BarFromStart(const json& event) {
  ActionBar bar;
  bar.agent = StringOr(event, "agent", "");
  bar.action = StringOr(event, "action", "");
  bar.graph = StringOr(event, "graph", "");
  bar.arc = StringOr(event, "arc", "");
  bar.object = ObjectOf(event);
  bar.start = event.at("t").get<double>();
  return bar;
}

}  // namespace

std::vector<ActionBar> ExtractActionBars(const std::vector<json>& events) {
  std::vector<ActionBar> bars;
  std::map<std::string, ActionBar> open;  // agent -> its running action
  for (const json& event : events) {
    const std::string type = event.at("type").get<std::string>();
    const double t = event.at("t").get<double>();
    if (type == "action_started") {
      ActionBar bar = BarFromStart(event);
      const auto previous = open.find(bar.agent);
      if (previous != open.end()) {
        previous->second.end = t;
        previous->second.result = "unfinished";
        bars.push_back(std::move(previous->second));
        open.erase(previous);
      }
      open.emplace(bar.agent, std::move(bar));
    } else if (type == "action_finished") {
      const std::string agent = StringOr(event, "agent", "");
      ActionBar bar;
      const auto started = open.find(agent);
      if (started != open.end()) {
        bar = std::move(started->second);
        open.erase(started);
      } else {
        bar = BarFromStart(event);
        const auto duration = event.find("duration");
        if (duration != event.end() && duration->is_number()) {
          bar.start = std::max(0.0, t - duration->get<double>());
        }
      }
      bar.end = t;
      bar.result = StringOr(event, "result", "done");
      bars.push_back(std::move(bar));
    }
  }
  const double end = RunEndTime(events);
  for (auto& [agent, bar] : open) {
    bar.end = std::max(bar.start, end);
    bar.result = "unfinished";
    bars.push_back(std::move(bar));
  }
  return bars;
}

double RunEndTime(const std::vector<json>& events) {
  for (auto it = events.rbegin(); it != events.rend(); ++it) {
    if (it->at("type") == "run_finished") return it->at("t").get<double>();
  }
  return events.empty() ? 0.0 : events.back().at("t").get<double>();
}

double BusyTime(const std::vector<ActionBar>& bars,
                const std::function<bool(const std::string& agent)>& agent_filter) {
  std::vector<std::pair<double, double>> spans;
  for (const ActionBar& bar : bars) {
    if (agent_filter(bar.agent) && bar.end > bar.start) spans.emplace_back(bar.start, bar.end);
  }
  std::sort(spans.begin(), spans.end());
  double total = 0.0;
  double covered_to = -1.0e300;
  for (const auto& [start, end] : spans) {
    if (end <= covered_to) continue;
    total += end - std::max(start, covered_to);
    covered_to = end;
  }
  return total;
}

}  // namespace conchrc::report
