#include "app/video/overlay.h"

#include <algorithm>
#include <cstdio>
#include <opencv2/imgproc.hpp>

#include "app/report/action_intervals.h"
#include "app/report/timeline_svg.h"

namespace conchrc::app::video {
namespace {

using nlohmann::json;

// Sizes at a 360-pixel-high frame; larger frames scale them up.
constexpr double kReferenceHeight = 360.0;
constexpr double kFontScale = 0.42;
constexpr int kLineHeight = 15;
constexpr int kMargin = 6;
constexpr int kPanelWidth = 330;
constexpr std::size_t kMaxChars = 48;  // longer lines are cut with "..."

std::string Text(const json& event, const char* key) {
  const auto it = event.find(key);
  if (it == event.end()) return "";
  if (it->is_string()) return it->get<std::string>();
  return it->dump();
}

std::string Cut(std::string text) {
  if (text.size() > kMaxChars) text = text.substr(0, kMaxChars - 3) + "...";
  return text;
}

// G1 are the youBot's graphs (one per object: "youbot", "youbot#2", ...), G2 the others.
bool InG1(const std::string& graph) { return graph.rfind("youbot", 0) == 0; }

}  // namespace

OverlayState::OverlayState() {
  for (const std::string_view agent : report::kAgents) actions[std::string(agent)] = "";
}

void OverlayState::SetGraphs(const planning::Model& model) {
  arc_parent_.clear();
  for (const planning::Arc& arc : model.arcs()) {
    const planning::Graph& graph = model.graph(arc.graph);
    Reached reached{std::string(model.node(arc.parent).name), false};
    reached.object_root = arc.parent == graph.root && graph.object >= 1 &&
                          graph.role == planning::GraphRole::kConcurrent && !InG1(graph.name);
    arc_parent_[graph.name + "\n" + std::string(arc.name)] = reached;
  }
}

void OverlayState::Apply(const json& event) {
  const std::string type = Text(event, "type");
  char buffer[160];
  if (type == "run_started") {
    const auto it = event.find("objects");
    if (it != event.end() && it->is_array()) objects = static_cast<int>(it->size());
  } else if (type == "action_started") {
    actions[Text(event, "agent")] = Text(event, "action");
  } else if (type == "action_finished") {
    std::string& current = actions[Text(event, "agent")];
    if (current == Text(event, "action")) current.clear();
  } else if (type == "graph") {
    const std::string graph = Text(event, "graph");
    const std::string kind = Text(event, "kind");
    if (kind == "arc_solved") {
      const auto it = arc_parent_.find(graph + "\n" + Text(event, "name"));
      const std::string reached = it != arc_parent_.end() ? it->second.node : Text(event, "name");
      (InG1(graph) ? g1_nodes : g2_nodes).push_back(graph + ": " + reached);
      if (it != arc_parent_.end() && it->second.object_root) ++objects_done;
    }
  } else if (type == "perception") {
    const auto confidence = event.find("confidence");
    std::snprintf(
        buffer, sizeof buffer, "object %s: %s (%.2f)", Text(event, "object").c_str(),
        Text(event, "result").c_str(),
        confidence != event.end() && confidence->is_number() ? confidence->get<double>() : 0.0);
    inspection = buffer;
  } else if (type == "gesture") {
    const std::string expected = Text(event, "gesture");
    const std::string seen = Text(event, "recognised");
    gesture = expected + (seen == expected ? ": recognised" : ": missed (read " + seen + ")");
  } else if (type == "fault") {
    std::snprintf(buffer, sizeof buffer, "%s (%s, object %s) at %.1f s",
                  Text(event, "kind").c_str(), Text(event, "agent").c_str(),
                  Text(event, "object").c_str(), event.value("t", 0.0));
    fault = buffer;
  }
}

cv::Scalar ActionBgr(const std::string& action) {
  const std::string hex = report::ActionColour(action);  // "#rrggbb"
  const unsigned long rgb = std::stoul(hex.substr(1), nullptr, 16);
  return cv::Scalar(static_cast<double>(rgb & 0xff), static_cast<double>((rgb >> 8) & 0xff),
                    static_cast<double>((rgb >> 16) & 0xff));
}

void DrawOverlay(cv::Mat& frame, const OverlayState& state, double time) {
  const double scale = std::max(1.0, frame.rows / kReferenceHeight);
  const int line = static_cast<int>(kLineHeight * scale);
  const int margin = static_cast<int>(kMargin * scale);
  const double font = kFontScale * scale;
  const int thickness = scale >= 2.0 ? 2 : 1;
  const int lines = 4 + static_cast<int>(state.actions.size()) + 2;

  // a dark, half-transparent panel keeps the text readable over the bright cell
  const cv::Rect panel(0, 0, std::min(frame.cols, static_cast<int>(kPanelWidth * scale)),
                       std::min(frame.rows, lines * line + 2 * margin));
  cv::Mat region = frame(panel);
  cv::Mat dark(region.size(), region.type(), cv::Scalar(20, 20, 20));
  cv::addWeighted(region, 0.35, dark, 0.65, 0.0, region);

  int y = margin + line - line / 4;
  const auto put = [&](const std::string& text, const cv::Scalar& colour, int x = 0) {
    cv::putText(frame, Cut(text), cv::Point(margin + x, y), cv::FONT_HERSHEY_SIMPLEX, font, colour,
                thickness, cv::LINE_AA);
    y += line;
  };
  const cv::Scalar white(255, 255, 255), grey(170, 170, 170);
  char buffer[96];
  std::snprintf(buffer, sizeof buffer, "t = %.2f s   objects inspected %d/%d", time,
                state.objects_done, state.objects);
  put(buffer, white);
  // each agent: a swatch in its action's timeline colour, then the action
  for (const auto& [agent, action] : state.actions) {
    const int box = line - 4 * static_cast<int>(scale);
    const cv::Rect swatch(margin, y - box + 1, box, box);
    if (action.empty()) {
      cv::rectangle(frame, swatch, grey, 1);
    } else {
      cv::rectangle(frame, swatch, ActionBgr(action), cv::FILLED);
    }
    put(agent + ": " + (action.empty() ? "idle" : action), action.empty() ? grey : white,
        box + margin);
  }
  const auto last = [](const std::vector<std::string>& nodes) {
    if (nodes.empty()) return std::string("-");
    std::string text = "(";
    text += std::to_string(nodes.size());
    text += ") ";
    text += nodes.back();
    return text;
  };
  put("G1 " + last(state.g1_nodes), white);
  put("G2 " + last(state.g2_nodes), white);
  put("inspection: " + (state.inspection.empty() ? "-" : state.inspection), white);
  put("gesture: " + (state.gesture.empty() ? "-" : state.gesture), white);
  put("fault: " + (state.fault.empty() ? "-" : state.fault),
      state.fault.empty() ? white : cv::Scalar(90, 90, 255));
}

}  // namespace conchrc::app::video
