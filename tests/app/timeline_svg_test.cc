#include "app/report/timeline_svg.h"

#include <expat.h>
#include <gtest/gtest.h>

#include <map>
#include <string>
#include <vector>

#include "app/report/action_intervals.h"
#include "synthetic_run.h"

namespace conchrc::report {
namespace {

// What the tests look at in the SVG, collected by expat (a real XML parser: a document that is
// not well-formed fails to parse).
struct Svg {
  int panels = 0;
  std::vector<std::vector<std::string>> rows;       // per panel, the agents of its rows
  std::vector<std::map<std::string, int>> actions;  // per panel, agent -> action rects
  int legend_swatches = 0;
  int axes = 0;
  std::string row_agent;  // inside a row
  bool in_legend = false;
  std::string text;
};

void Start(void* data, const XML_Char* name, const XML_Char** attributes) {
  auto& svg = *static_cast<Svg*>(data);
  std::map<std::string, std::string> a;
  for (int i = 0; attributes[i] != nullptr; i += 2) a[attributes[i]] = attributes[i + 1];
  const std::string element = name;
  const std::string css = a.count("class") ? a["class"] : "";
  if (element == "g" && css == "panel") {
    ++svg.panels;
    svg.rows.emplace_back();
    svg.actions.emplace_back();
  } else if (element == "g" && css == "row") {
    svg.row_agent = a["data-agent"];
    svg.rows.back().push_back(svg.row_agent);
  } else if (element == "g" && css == "legend") {
    svg.in_legend = true;
  } else if (element == "g" && css == "axis") {
    ++svg.axes;
  } else if (element == "rect" && css == "action") {
    ++svg.actions.back()[svg.row_agent];
  } else if (element == "rect" && css == "swatch" && svg.in_legend) {
    ++svg.legend_swatches;
  }
}

void End(void*, const XML_Char*) {}

void Text(void* data, const XML_Char* text, int length) {
  static_cast<Svg*>(data)->text.append(text, static_cast<std::size_t>(length));
}

Svg Parse(const std::string& document) {
  Svg svg;
  XML_Parser parser = XML_ParserCreate("UTF-8");
  XML_SetUserData(parser, &svg);
  XML_SetElementHandler(parser, Start, End);
  XML_SetCharacterDataHandler(parser, Text);
  const auto status = XML_Parse(parser, document.data(), static_cast<int>(document.size()), 1);
  EXPECT_EQ(status, XML_STATUS_OK) << XML_ErrorString(XML_GetErrorCode(parser)) << " at line "
                                   << XML_GetCurrentLineNumber(parser);
  XML_ParserFree(parser);
  return svg;
}

std::map<std::string, int> BarsPerAgent(const std::vector<nlohmann::json>& events) {
  std::map<std::string, int> count;
  for (const ActionBar& bar : ExtractActionBars(events)) ++count[bar.agent];
  return count;
}

TEST(TimelineSvg, OneRowPerAgentAndOneRectPerAction) {
  const auto events = testing::SyntheticEvents(4, "concurrent");
  const Svg svg = Parse(RenderTimelineSvg({{"concurrent, seed 4", events}}));
  ASSERT_EQ(svg.panels, 1);
  EXPECT_EQ(svg.rows[0], std::vector<std::string>(kAgents.begin(), kAgents.end()));
  EXPECT_EQ(svg.actions[0], BarsPerAgent(events));
  EXPECT_EQ(svg.axes, 1);
  EXPECT_GT(svg.legend_swatches, 3);  // actions + idle, failed, unfinished
  EXPECT_NE(svg.text.find("idle"), std::string::npos);
  EXPECT_NE(svg.text.find("simulated time [s]"), std::string::npos);
}

TEST(TimelineSvg, StacksConcurrentAboveSequential) {
  const auto concurrent = testing::SyntheticEvents(4, "concurrent");
  const auto sequential = testing::SyntheticEvents(4, "sequential");
  const Svg svg =
      Parse(RenderTimelineSvg({{"concurrent", concurrent}, {"sequential", sequential}}));
  ASSERT_EQ(svg.panels, 2);
  EXPECT_EQ(svg.rows[1].size(), kAgents.size());
  EXPECT_EQ(svg.actions[0], BarsPerAgent(concurrent));
  EXPECT_EQ(svg.actions[1], BarsPerAgent(sequential));
  EXPECT_EQ(svg.axes, 2);
}

TEST(TimelineSvg, EscapesNamesAndAddsRowsForOtherAgents) {
  using nlohmann::json;
  const std::vector<json> events = {{{"t", 0.0},
                                     {"type", "action_started"},
                                     {"agent", "helper<2>"},
                                     {"action", "a & b"},
                                     {"graph", "g"},
                                     {"arc", "x"},
                                     {"object", -1}},
                                    {{"t", 1.0},
                                     {"type", "action_finished"},
                                     {"agent", "helper<2>"},
                                     {"action", "a & b"},
                                     {"graph", "g"},
                                     {"arc", "x"},
                                     {"object", -1},
                                     {"result", "failed"},
                                     {"reason", "r"},
                                     {"duration", 1.0}}};
  const Svg svg = Parse(RenderTimelineSvg({{"odd \"names\"", events}}));
  ASSERT_EQ(svg.rows[0].size(), kAgents.size() + 1);
  EXPECT_EQ(svg.rows[0].back(), "helper<2>");
  EXPECT_EQ(svg.actions[0].at("helper<2>"), 1);
  EXPECT_NE(svg.text.find("a & b"), std::string::npos);
}

TEST(TimelineSvg, WithoutRunsIsStillADocument) {
  const Svg svg = Parse(RenderTimelineSvg({}));
  EXPECT_EQ(svg.panels, 0);
  EXPECT_NE(svg.text.find("no runs"), std::string::npos);
}

}  // namespace
}  // namespace conchrc::report
