// Event lines: the text form of events, for `conchrc graph play`, event logs and tests.
//
// One event per line; tokens are bare words or "double-quoted" (for names with spaces); blank
// lines and lines starting with '#' are ignored:
//   met NODE                   a feasible node is met
//   solved ARC                 a feasible hyper-arc is solved (an override if off the path)
//   done ARC ACTION [AGENT]    an action of a feasible hyper-arc is done (by AGENT)
// Names may be qualified as graph/name (required when a name is used by several graphs).
#ifndef CONCHRC_PLANNING_EVENTS_H_
#define CONCHRC_PLANNING_EVENTS_H_

#include <optional>
#include <string>
#include <string_view>
#include <vector>

#include "planning/engine.h"

namespace conchrc::planning {

enum class EventKind { kMeetNode, kSolveArc, kDoAction };

struct Event {
  EventKind kind = EventKind::kMeetNode;
  std::string name;    // node or arc
  std::string action;  // kDoAction only
  std::string agent;   // kDoAction only, may be empty
};

// Parses one line. Returns nullopt for blank and comment lines; sets *error (status kMalformed)
// and returns nullopt for a line that is not an event.
std::optional<Event> ParseEvent(std::string_view line, EventResult* error);

// Applies an event to the engine (rejections leave the engine untouched).
EventResult Apply(Engine& engine, const Event& event);

// Parses and applies a line; blank and comment lines are accepted and change nothing.
EventResult ApplyLine(Engine& engine, std::string_view line);

// The line form of an event (names quoted when they contain spaces).
std::string FormatEvent(const Event& event);

}  // namespace conchrc::planning

#endif  // CONCHRC_PLANNING_EVENTS_H_
