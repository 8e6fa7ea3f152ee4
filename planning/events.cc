#include "planning/events.h"

namespace conchrc::planning {

namespace {

// Splits a line into bare or double-quoted tokens. Returns false on an unterminated quote.
bool Split(std::string_view line, std::vector<std::string>* tokens) {
  std::size_t i = 0;
  while (i < line.size()) {
    while (i < line.size() && (line[i] == ' ' || line[i] == '\t' || line[i] == '\r')) ++i;
    if (i >= line.size()) break;
    std::string token;
    if (line[i] == '"') {
      const std::size_t end = line.find('"', i + 1);
      if (end == std::string_view::npos) return false;
      token = std::string(line.substr(i + 1, end - i - 1));
      i = end + 1;
    } else {
      while (i < line.size() && line[i] != ' ' && line[i] != '\t' && line[i] != '\r')
        token += line[i++];
    }
    tokens->push_back(std::move(token));
  }
  return true;
}

std::string Quote(const std::string& name) {
  return name.find_first_of(" \t") == std::string::npos && !name.empty() ? name : '"' + name + '"';
}

}  // namespace

std::optional<Event> ParseEvent(std::string_view line, EventResult* error) {
  *error = {};
  std::vector<std::string> tokens;
  if (!Split(line, &tokens)) {
    *error = {EventStatus::kMalformed, "unterminated quote in '" + std::string(line) + "'"};
    return std::nullopt;
  }
  if (tokens.empty() || tokens.front().starts_with("#")) return std::nullopt;
  const std::string& verb = tokens.front();
  Event event;
  if ((verb == "met" || verb == "node") && tokens.size() == 2) {
    event.kind = EventKind::kMeetNode;
    event.name = tokens[1];
    return event;
  }
  if ((verb == "solved" || verb == "arc") && tokens.size() == 2) {
    event.kind = EventKind::kSolveArc;
    event.name = tokens[1];
    return event;
  }
  if ((verb == "done" || verb == "action") && (tokens.size() == 3 || tokens.size() == 4)) {
    event.kind = EventKind::kDoAction;
    event.name = tokens[1];
    event.action = tokens[2];
    if (tokens.size() == 4) event.agent = tokens[3];
    return event;
  }
  *error = {EventStatus::kMalformed,
            "expected 'met NODE', 'solved ARC' or 'done ARC ACTION [AGENT]', got '" +
                std::string(line) + "'"};
  return std::nullopt;
}

EventResult Apply(Engine& engine, const Event& event) {
  switch (event.kind) {
    case EventKind::kMeetNode:
      return engine.MeetNode(event.name);
    case EventKind::kSolveArc:
      return engine.SolveArc(event.name);
    case EventKind::kDoAction:
      return engine.DoAction(event.name, event.action, event.agent);
  }
  return {EventStatus::kMalformed, "unknown event kind"};
}

EventResult ApplyLine(Engine& engine, std::string_view line) {
  EventResult error;
  const std::optional<Event> event = ParseEvent(line, &error);
  if (!event) return error;
  return Apply(engine, *event);
}

std::string FormatEvent(const Event& event) {
  switch (event.kind) {
    case EventKind::kMeetNode:
      return "met " + Quote(event.name);
    case EventKind::kSolveArc:
      return "solved " + Quote(event.name);
    case EventKind::kDoAction:
      return "done " + Quote(event.name) + ' ' + Quote(event.action) +
             (event.agent.empty() ? "" : ' ' + Quote(event.agent));
  }
  return {};
}

}  // namespace conchrc::planning
