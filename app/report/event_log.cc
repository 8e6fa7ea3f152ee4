#include "app/report/event_log.h"

#include <cerrno>
#include <cmath>
#include <cstdlib>
#include <cstring>
#include <fstream>
#include <map>
#include <system_error>
#include <utility>

namespace conchrc::report {
namespace {

using nlohmann::json;

// Required keys per event type, from docs/scenario.md's table.
const std::map<std::string, std::vector<std::string>>& RequiredKeys() {
  static const auto* const keys = new std::map<std::string, std::vector<std::string>>{
      {"run_started", {"mode", "seed", "objects"}},
      {"suggestion", {"graph", "arc", "action", "agent", "cost"}},
      {"action_started", {"agent", "action", "graph", "arc", "object"}},
      {"action_finished",
       {"agent", "action", "graph", "arc", "object", "result", "reason", "duration"}},
      {"graph", {"graph", "kind", "name"}},
      {"perception", {"object", "result", "confidence", "views", "truth"}},
      {"gesture", {"gesture", "performed", "recognised", "attempt"}},
      {"fault", {"kind", "agent", "object"}},
      {"object_final", {"object", "label", "where", "why"}},
      {"run_finished", {"total", "status", "reason"}},
  };
  return *keys;
}

void AppendFloat(double value, int decimals, std::string* out) {
  if (!std::isfinite(value)) {
    out->append("null");
    return;
  }
  char buffer[64];
  const int n = std::snprintf(buffer, sizeof buffer, "%.*f", decimals, value);
  std::string text(buffer, n > 0 ? static_cast<std::size_t>(n) : 0);
  // A tiny negative value prints as "-0.000000": one zero has one spelling.
  if (text[0] == '-' && text.find_first_not_of("-0.") == std::string::npos) text.erase(0, 1);
  out->append(text);
}

void AppendJson(const json& value, int indent, int decimals, int depth, std::string* out) {
  const auto newline = [&](int level) {
    if (indent < 0) return;
    out->push_back('\n');
    out->append(static_cast<std::size_t>(indent * level), ' ');
  };
  switch (value.type()) {
    case json::value_t::object: {
      if (value.empty()) {
        out->append("{}");
        return;
      }
      out->push_back('{');
      bool first = true;
      // nlohmann::json's object is a std::map<std::string, ...>: iteration is in byte order.
      for (const auto& [key, member] : value.items()) {
        if (!first) out->push_back(',');
        first = false;
        newline(depth + 1);
        out->append(json(key).dump(-1, ' ', false, json::error_handler_t::replace));
        out->push_back(':');
        if (indent >= 0) out->push_back(' ');
        AppendJson(member, indent, decimals, depth + 1, out);
      }
      newline(depth);
      out->push_back('}');
      return;
    }
    case json::value_t::array: {
      if (value.empty()) {
        out->append("[]");
        return;
      }
      out->push_back('[');
      bool first = true;
      for (const auto& element : value) {
        if (!first) out->push_back(',');
        first = false;
        newline(depth + 1);
        AppendJson(element, indent, decimals, depth + 1, out);
      }
      newline(depth);
      out->push_back(']');
      return;
    }
    case json::value_t::number_float:
      AppendFloat(value.get<double>(), decimals, out);
      return;
    case json::value_t::string:
      out->append(value.dump(-1, ' ', false, json::error_handler_t::replace));
      return;
    default:  // null, boolean, integers: nlohmann's text is already canonical.
      out->append(value.dump());
      return;
  }
}

}  // namespace

std::string FormatJson(const json& value, int indent, int decimals) {
  std::string out;
  AppendJson(value, indent, decimals, 0, &out);
  return out;
}

std::string ValidateEvent(const json& event) {
  if (!event.is_object()) return "an event must be a JSON object";
  const auto t = event.find("t");
  if (t == event.end() || !t->is_number()) return "an event needs a number `t`";
  if (!std::isfinite(t->get<double>())) return "`t` must be finite";
  const auto type = event.find("type");
  if (type == event.end() || !type->is_string()) return "an event needs a string `type`";
  const auto keys = RequiredKeys().find(type->get<std::string>());
  if (keys == RequiredKeys().end()) return "";
  for (const std::string& key : keys->second) {
    if (!event.contains(key)) {
      return "a `" + keys->first + "` event needs the key `" + key + "`";
    }
  }
  return "";
}

EventLogWriter::EventLogWriter(std::filesystem::path final_path)
    : final_path_(std::move(final_path)) {
  const std::filesystem::path partial = partial_path();
  file_ = std::fopen(partial.c_str(), "wb");
  if (file_ == nullptr) {
    throw std::runtime_error("cannot create the event log " + partial.string() + ": " +
                             std::strerror(errno));
  }
}

EventLogWriter::~EventLogWriter() {
  // Without Close() the run did not finish: the .partial file stays as the evidence.
  if (file_ != nullptr) std::fclose(file_);
}

std::filesystem::path EventLogWriter::partial_path() const {
  std::filesystem::path partial = final_path_;
  partial += ".partial";
  return partial;
}

void EventLogWriter::Write(const json& event) {
  if (closed_) {
    std::fprintf(stderr, "EventLogWriter::Write after Close on %s\n", final_path_.c_str());
    std::abort();
  }
  const std::string problem = ValidateEvent(event);
  if (!problem.empty()) {
    std::fprintf(stderr, "invalid event for %s: %s: %s\n", final_path_.c_str(), problem.c_str(),
                 event.dump().c_str());
    std::abort();
  }
  const double t = event.at("t").get<double>();
  if (lines_ > 0 && t < last_t_) {
    std::fprintf(stderr, "event out of time order in %s (t %.6f after %.6f): %s\n",
                 final_path_.c_str(), t, last_t_, event.dump().c_str());
    std::abort();
  }
  last_t_ = t;
  std::string line = FormatJson(event, -1, 6);
  line.push_back('\n');
  if (std::fwrite(line.data(), 1, line.size(), file_) != line.size() || std::fflush(file_) != 0) {
    throw std::runtime_error("cannot write the event log " + partial_path().string() + ": " +
                             std::strerror(errno));
  }
  ++lines_;
}

void EventLogWriter::Close() {
  if (closed_) return;
  closed_ = true;
  const int status = std::fclose(file_);
  file_ = nullptr;
  if (status != 0) {
    throw std::runtime_error("cannot close the event log " + partial_path().string() + ": " +
                             std::strerror(errno));
  }
  std::error_code error;
  std::filesystem::rename(partial_path(), final_path_, error);
  if (error) {
    throw std::runtime_error("cannot rename " + partial_path().string() + " to " +
                             final_path_.string() + ": " + error.message());
  }
}

std::vector<json> ReadEventLog(const std::filesystem::path& path) {
  std::ifstream in(path, std::ios::binary);
  if (!in) throw ReportFileError("cannot read the event log " + path.string());
  std::vector<json> events;
  std::string line;
  int number = 0;
  while (std::getline(in, line)) {
    ++number;
    if (line.find_first_not_of(" \t\r") == std::string::npos) continue;
    const std::string where = path.string() + ":" + std::to_string(number);
    json event;
    try {
      event = json::parse(line);
    } catch (const json::exception& error) {
      // parse_error, and out_of_range for a number beyond a double (1e400; found by fuzz/merge)
      throw ReportFileError(where + ": expected one JSON object per line: " + error.what());
    }
    const std::string problem = ValidateEvent(event);
    if (!problem.empty()) throw ReportFileError(where + ": " + problem);
    events.push_back(std::move(event));
  }
  return events;
}

}  // namespace conchrc::report
