// timeline.svg: a Gantt chart of the agents over simulated time.
//
// One panel per run (e.g. concurrent above sequential), all panels on one time scale so their
// lengths compare. In a panel, one row (a <g class="row" data-agent="...">) per agent, the five
// of kAgents first and any other agent after them; each row has a grey lane (idle time is the
// lane showing through) and one <rect class="action"> per action, coloured by action name (the
// same colour for one name in every panel), outlined red and dashed when it failed, outlined black
// and dotted when it never finished. A legend lists the colours; a time axis in seconds is under
// each panel. Every <rect class="action"> has a <title> (agent, action, object, times, result).
#ifndef CONCHRC_APP_REPORT_TIMELINE_SVG_H_
#define CONCHRC_APP_REPORT_TIMELINE_SVG_H_

#include <nlohmann/json.hpp>
#include <string>
#include <vector>

namespace conchrc::report {

struct TimelinePanel {
  std::string title;                   // e.g. "concurrent, seed 1"
  std::vector<nlohmann::json> events;  // the run's events (valid, in time order)
};

// The fill ("#rrggbb") of `action`'s bars, the same for one name in every chart and in the
// videos' overlay (app/video/overlay.h): the actions of the shipped graphs each have their own
// colour, any other name one chosen by a hash of it.
std::string ActionColour(const std::string& action);

// The SVG document (UTF-8, standalone). An empty `panels` gives a chart saying "no runs".
std::string RenderTimelineSvg(const std::vector<TimelinePanel>& panels);

}  // namespace conchrc::report

#endif  // CONCHRC_APP_REPORT_TIMELINE_SVG_H_
