// The run's event log (`events.jsonl`, schema in docs/scenario.md) and the canonical JSON text
// every report file uses.
//
// Determinism: the same event sequence gives a byte-identical file. Objects are printed with
// their keys sorted (byte order), no spaces, integers as integers and every floating-point
// number with a fixed number of decimals (6 in the event log: "%.6f", as the schema says), so
// the text does not depend on the shortest-round-trip formatting of a library version.
//
// Crash safety: lines go to `<name>.partial`, flushed one by one (a crashed run leaves a
// readable prefix there), and only Close() renames the file to its final name. A writer
// destroyed without Close() (the run threw) leaves the `.partial` file, never a half-written
// file under the final name.
#ifndef CONCHRC_APP_REPORT_EVENT_LOG_H_
#define CONCHRC_APP_REPORT_EVENT_LOG_H_

#include <cmath>
#include <cstdio>
#include <filesystem>
#include <nlohmann/json.hpp>
#include <stdexcept>
#include <string>
#include <vector>

namespace conchrc::report {

// Bad input in a report file read back (an event log, a summary, a manifest): the message names
// the file, the line where there is one, and what was expected.
class ReportFileError : public std::invalid_argument {
 public:
  using std::invalid_argument::invalid_argument;
};

// Canonical JSON text: sorted keys, no whitespace when `indent` < 0 (else that many spaces per
// level, one member per line), floats with `decimals` decimals ("-0.000" is printed as
// "0.000"), non-finite floats as null (JSON has no NaN), strings escaped as JSON requires with
// invalid UTF-8 replaced by U+FFFD.
std::string FormatJson(const nlohmann::json& value, int indent = -1, int decimals = 6);

// Checks an event against docs/scenario.md: an object with a number `t` and a string `type`
// and, for the types the schema lists, every key that type requires. Types the schema does not
// list only need `t` and `type` (the schema can grow). Returns an empty string when the event
// is valid, else what is wrong.
std::string ValidateEvent(const nlohmann::json& event);

// Writes `final_path` through `final_path` + ".partial" (see the file comment).
// Not copyable; one writer per file.
class EventLogWriter {
 public:
  // Creates (truncates) the `.partial` file. Throws std::runtime_error naming the file when it
  // cannot be created.
  explicit EventLogWriter(std::filesystem::path final_path);
  ~EventLogWriter();
  EventLogWriter(const EventLogWriter&) = delete;
  EventLogWriter& operator=(const EventLogWriter&) = delete;

  // Appends one line and flushes it. Precondition (aborts otherwise, an internal invariant of
  // the scenario): ValidateEvent(event) is empty, `t` is not less than the previous event's,
  // and Close() was not called.
  void Write(const nlohmann::json& event);

  // Flushes, closes and renames the file to its final name. Throws std::runtime_error when the
  // file system refuses. Calling it twice is a no-op.
  void Close();

  const std::filesystem::path& final_path() const { return final_path_; }
  std::filesystem::path partial_path() const;
  std::size_t lines() const { return lines_; }

 private:
  std::filesystem::path final_path_;
  std::FILE* file_ = nullptr;
  bool closed_ = false;
  std::size_t lines_ = 0;
  double last_t_ = 0.0;
};

// Reads an event log back: one JSON object per non-empty line, each valid by ValidateEvent.
// Throws ReportFileError naming the file and line otherwise, or when the file cannot be read.
std::vector<nlohmann::json> ReadEventLog(const std::filesystem::path& path);

// `value` rounded to the event log's 6 decimals, so that what an observer of the events sees
// (app/scenario/scenario_run.h's RunObserver) is what the file holds.
inline double Round6(double value) { return std::round(value * 1e6) / 1e6; }

}  // namespace conchrc::report

#endif  // CONCHRC_APP_REPORT_EVENT_LOG_H_
