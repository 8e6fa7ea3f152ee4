#include "app/report/timeline_svg.h"

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <cstdio>
#include <map>
#include <set>
#include <string_view>

#include "app/report/action_intervals.h"
#include "app/report/string_format.h"

namespace conchrc::report {
namespace {

// Layout in SVG user units (pixels).
constexpr double kWidth = 1200.0;
constexpr double kLeft = 130.0;  // agent labels
constexpr double kRight = 30.0;
constexpr double kPlotWidth = kWidth - kLeft - kRight;
constexpr double kTitleHeight = 30.0;
constexpr double kRowHeight = 26.0;
constexpr double kBarHeight = 18.0;
constexpr double kAxisHeight = 36.0;
constexpr double kPanelGap = 14.0;
constexpr double kLegendRow = 20.0;
constexpr int kLegendColumns = 4;

// Distinguishable fills (ColorBrewer Paired + Dark2 + Set2, two of BrBG), one per known action.
constexpr const char* kPalette[] = {
    "#1f78b4", "#33a02c", "#e31a1c", "#ff7f00", "#6a3d9a", "#b15928", "#a6cee3",
    "#b2df8a", "#fb9a99", "#fdbf6f", "#cab2d6", "#ffff99", "#1b9e77", "#d95f02",
    "#7570b3", "#e7298a", "#66a61e", "#e6ab02", "#a6761d", "#66c2a5", "#fc8d62",
    "#8da0cb", "#e78ac3", "#a6d854", "#8c510a", "#01665e"};
constexpr std::size_t kPaletteSize = sizeof kPalette / sizeof kPalette[0];

// The actions of the shipped graphs (models/graphs/*.yaml), sorted: each has its own colour, the
// same in every chart and video whatever actions a run used.
constexpr std::string_view kKnownActions[] = {"approach",
                                              "approach camera",
                                              "approach faulty box",
                                              "approach non-faulty box",
                                              "approach object",
                                              "approach operator",
                                              "check object status",
                                              "fetch dropped object",
                                              "fetch object",
                                              "final check",
                                              "grasp",
                                              "hold on",
                                              "inspect by hand",
                                              "left grasp",
                                              "left to hand-over pose",
                                              "move to object",
                                              "move to operator",
                                              "open gripper",
                                              "pick up gesture",
                                              "put down",
                                              "put into box",
                                              "right to hand-over pose",
                                              "right ungrasp",
                                              "take from table",
                                              "take object",
                                              "ungrasp"};
static_assert(sizeof kKnownActions / sizeof kKnownActions[0] <= kPaletteSize);

std::string Escape(const std::string& text) {
  std::string out;
  for (char c : text) {
    switch (c) {
      case '&':
        out += "&amp;";
        break;
      case '<':
        out += "&lt;";
        break;
      case '>':
        out += "&gt;";
        break;
      case '"':
        out += "&quot;";
        break;
      case '\'':
        out += "&apos;";
        break;
      default:
        // XML 1.0 forbids most control characters even escaped.
        if (static_cast<unsigned char>(c) >= 0x20 || c == '\t' || c == '\n') out += c;
    }
  }
  return out;
}

// A "nice" tick step (1, 2 or 5 times a power of ten) giving at most about ten ticks.
double TickStep(double span) {
  const double raw = span / 10.0;
  const double magnitude = std::pow(10.0, std::floor(std::log10(raw)));
  for (double factor : {1.0, 2.0, 5.0, 10.0}) {
    if (factor * magnitude >= raw) return factor * magnitude;
  }
  return 10.0 * magnitude;
}

struct PanelData {
  std::string title;
  std::vector<ActionBar> bars;
  double end = 0.0;
};

}  // namespace

std::string ActionColour(const std::string& action) {
  for (std::size_t i = 0; i < sizeof kKnownActions / sizeof kKnownActions[0]; ++i) {
    if (kKnownActions[i] == action) return kPalette[i];
  }
  // another graph's action: FNV-1a of the name, stable across runs and machines
  std::uint64_t hash = 0xcbf29ce484222325ULL;
  for (const char c : action) hash = (hash ^ static_cast<unsigned char>(c)) * 0x100000001b3ULL;
  return kPalette[hash % kPaletteSize];
}

std::string RenderTimelineSvg(const std::vector<TimelinePanel>& panels) {
  std::vector<PanelData> data;
  double t_max = 0.0;
  std::set<std::string> actions;
  std::vector<std::string> agents(kAgents.begin(), kAgents.end());
  for (const TimelinePanel& panel : panels) {
    PanelData d{panel.title, ExtractActionBars(panel.events), RunEndTime(panel.events)};
    for (const ActionBar& bar : d.bars) {
      d.end = std::max(d.end, bar.end);
      actions.insert(bar.action);
      if (std::find(agents.begin(), agents.end(), bar.agent) == agents.end()) {
        agents.push_back(bar.agent);
      }
    }
    t_max = std::max(t_max, d.end);
    data.push_back(std::move(d));
  }
  std::sort(agents.begin() + static_cast<std::ptrdiff_t>(kAgents.size()), agents.end());
  if (t_max <= 0.0) t_max = 1.0;
  const double step = TickStep(t_max);
  const double axis_end = std::ceil(t_max / step - 1e-9) * step;
  const auto x_of = [&](double t) { return kLeft + kPlotWidth * t / axis_end; };

  const double panel_height =
      kTitleHeight + kRowHeight * static_cast<double>(agents.size()) + kAxisHeight;
  const int legend_entries = static_cast<int>(actions.size()) + 3;  // + idle, failed, unfinished
  const int legend_rows = (legend_entries + kLegendColumns - 1) / kLegendColumns;
  const double legend_top = 10.0 + static_cast<double>(std::max<std::size_t>(data.size(), 1)) *
                                       (panel_height + kPanelGap);
  const double height = legend_top + 24.0 + kLegendRow * legend_rows + 10.0;

  std::string out;
  Appendf(&out, "<?xml version=\"1.0\" encoding=\"UTF-8\"?>\n");
  Appendf(&out,
          "<svg xmlns=\"http://www.w3.org/2000/svg\" width=\"%.0f\" height=\"%.0f\" "
          "viewBox=\"0 0 %.0f %.0f\" font-family=\"sans-serif\" font-size=\"12\">\n",
          kWidth, height, kWidth, height);
  Appendf(&out,
          "<rect class=\"background\" x=\"0\" y=\"0\" width=\"%.0f\" height=\"%.0f\" "
          "fill=\"white\"/>\n",
          kWidth, height);
  if (data.empty()) {
    Appendf(&out, "<text x=\"%.1f\" y=\"40\">no runs</text>\n", kLeft);
  }

  double top = 10.0;
  for (const PanelData& panel : data) {
    Appendf(&out, "<g class=\"panel\">\n");
    Appendf(&out,
            "<text class=\"title\" x=\"%.1f\" y=\"%.1f\" font-size=\"15\" font-weight=\"bold\">%s"
            " (run end %.2f s)</text>\n",
            kLeft, top + 20.0, Escape(panel.title).c_str(), panel.end);
    const double rows_top = top + kTitleHeight;
    for (std::size_t row = 0; row < agents.size(); ++row) {
      const std::string& agent = agents[row];
      const double y = rows_top + kRowHeight * static_cast<double>(row);
      const double bar_y = y + (kRowHeight - kBarHeight) / 2.0;
      Appendf(&out, "<g class=\"row\" data-agent=\"%s\">\n", Escape(agent).c_str());
      Appendf(&out, "<text x=\"%.1f\" y=\"%.1f\" text-anchor=\"end\">%s</text>\n", kLeft - 8.0,
              y + kRowHeight / 2.0 + 4.0, Escape(agent).c_str());
      // The lane spans the run: what shows through between actions is idle time.
      Appendf(&out,
              "<rect class=\"lane\" x=\"%.2f\" y=\"%.2f\" width=\"%.2f\" height=\"%.2f\" "
              "fill=\"#eeeeee\"/>\n",
              kLeft, bar_y, x_of(panel.end) - kLeft, kBarHeight);
      for (const ActionBar& bar : panel.bars) {
        if (bar.agent != agent) continue;
        const double x = x_of(bar.start);
        const double width = std::max(x_of(bar.end) - x, 0.5);  // instant actions stay visible
        std::string stroke = "stroke=\"#333333\" stroke-width=\"0.5\"";
        if (bar.result == "failed") {
          stroke = "stroke=\"#d00000\" stroke-width=\"2\" stroke-dasharray=\"4 2\"";
        } else if (bar.result == "unfinished") {
          stroke = "stroke=\"#000000\" stroke-width=\"1.5\" stroke-dasharray=\"1 2\"";
        }
        Appendf(&out,
                "<rect class=\"action\" x=\"%.2f\" y=\"%.2f\" width=\"%.2f\" height=\"%.2f\" "
                "fill=\"%s\" %s>",
                x, bar_y, width, kBarHeight, ActionColour(bar.action).c_str(), stroke.c_str());
        Appendf(&out, "<title>%s: %s (object %lld, %.3f-%.3f s, %s)</title></rect>\n",
                Escape(agent).c_str(), Escape(bar.action).c_str(),
                static_cast<long long>(bar.object), bar.start, bar.end, Escape(bar.result).c_str());
      }
      Appendf(&out, "</g>\n");
    }
    // Time axis.
    const double axis_y = rows_top + kRowHeight * static_cast<double>(agents.size()) + 4.0;
    Appendf(&out, "<g class=\"axis\">\n");
    Appendf(&out, "<line x1=\"%.2f\" y1=\"%.2f\" x2=\"%.2f\" y2=\"%.2f\" stroke=\"black\"/>\n",
            kLeft, axis_y, kLeft + kPlotWidth, axis_y);
    const int ticks = static_cast<int>(std::lround(axis_end / step));
    for (int i = 0; i <= ticks; ++i) {
      const double t = step * i;
      const double x = x_of(t);
      Appendf(&out, "<line x1=\"%.2f\" y1=\"%.2f\" x2=\"%.2f\" y2=\"%.2f\" stroke=\"black\"/>\n", x,
              axis_y, x, axis_y + 5.0);
      Appendf(&out, "<text x=\"%.2f\" y=\"%.2f\" text-anchor=\"middle\">%g</text>\n", x,
              axis_y + 18.0, t);
    }
    Appendf(&out, "<text x=\"%.2f\" y=\"%.2f\" text-anchor=\"end\">simulated time [s]</text>\n",
            kLeft + kPlotWidth, axis_y + 32.0);
    Appendf(&out, "</g>\n</g>\n");
    top += panel_height + kPanelGap;
  }

  // Legend.
  Appendf(&out, "<g class=\"legend\">\n");
  Appendf(&out, "<text x=\"%.1f\" y=\"%.1f\" font-weight=\"bold\">Actions</text>\n", kLeft,
          legend_top + 14.0);
  const double column_width = kPlotWidth / kLegendColumns;
  int entry = 0;
  const auto swatch = [&](const std::string& attributes, const std::string& label) {
    const double x = kLeft + column_width * (entry % kLegendColumns);
    const double y = legend_top + 24.0 + kLegendRow * (entry / kLegendColumns);
    Appendf(&out, "<rect class=\"swatch\" x=\"%.2f\" y=\"%.2f\" width=\"14\" height=\"12\" %s/>\n",
            x, y, attributes.c_str());
    Appendf(&out, "<text x=\"%.2f\" y=\"%.2f\">%s</text>\n", x + 20.0, y + 10.0,
            Escape(label).c_str());
    ++entry;
  };
  for (const std::string& action : actions) {
    swatch("fill=\"" + ActionColour(action) + "\"", action);
  }
  swatch("fill=\"#eeeeee\"", "idle");
  swatch("fill=\"white\" stroke=\"#d00000\" stroke-width=\"2\" stroke-dasharray=\"4 2\"",
         "failed (outline)");
  swatch("fill=\"white\" stroke=\"#000000\" stroke-width=\"1.5\" stroke-dasharray=\"1 2\"",
         "unfinished (outline)");
  Appendf(&out, "</g>\n</svg>\n");
  return out;
}

}  // namespace conchrc::report
