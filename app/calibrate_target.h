// What `conchrc calibrate` fits the twin to: Table I rows measured on a cell.
//
// A target is either
// - a YAML file of rows (models/calibration/paper_table1.yaml is the paper's Table I):
//     source: ConcHRC paper, Table I     # free text, optional
//     runs: 5                            # how many runs the means are over, optional
//     rows:
//       baxter_actions: {mean: 203.0, sd: 5.0}
//       youbot_actions: {mean: 268.0, sd: 14.0}
//       human_actions:  {mean: 39.0, sd: 6.0}
//       collaboration:  {mean: 310.19, sd: 20.424}
//   (every row optional, at least one; seconds, mean > 0, sd >= 0, both finite), or
// - a run folder in the format `conchrc run` writes (summary.json, manifest.json): a simulated
//   one, or one written on the real cell through the bridge. Its concurrent-mode runs give each
//   row's mean and sample sd; the folder's cell must be the one calibrated (checked by the
//   caller against the manifest's model hash, see RunFolderTarget::model_hashes).
//
// The rows, like for like with the paper's Table I (Section V): Baxter actions and youBot
// actions are the time either robot acted (the union of its logical agents' action intervals),
// human actions the time the operator acted (the same figure in both sub-tables, as the
// paper's), collaboration the youBot sub-table's Total (the paper: "a total collaboration time
// equal to 310.19 s"), which is the sum of its rows. The twin's module rows (Task
// Representation, Task Planner, Simulator) are measured wall-clock CPU seconds, different on
// every run; the calibration leaves them out of the twin's collaboration figure so that a fit is
// deterministic for its seeds (they are about 1 % of the paper's Total: 3.19 of 310.19 s).
#ifndef CONCHRC_APP_CALIBRATE_TARGET_H_
#define CONCHRC_APP_CALIBRATE_TARGET_H_

#include <array>
#include <cstdint>
#include <filesystem>
#include <optional>
#include <stdexcept>
#include <string>
#include <string_view>
#include <vector>

#include "app/report/run_summary.h"

namespace conchrc::app {

// A target that cannot be used; the message names the file (and line) or the row, and what was
// expected. Exit code 2.
class CalibrationTargetError : public std::invalid_argument {
 public:
  using std::invalid_argument::invalid_argument;
};

enum class TargetRow { kBaxterActions = 0, kYoubotActions, kHumanActions, kCollaboration };
inline constexpr int kTargetRows = 4;
inline constexpr std::array<TargetRow, kTargetRows> kAllTargetRows = {
    TargetRow::kBaxterActions, TargetRow::kYoubotActions, TargetRow::kHumanActions,
    TargetRow::kCollaboration};

std::string_view TargetRowKey(TargetRow row);    // "baxter_actions", ...
std::string_view TargetRowLabel(TargetRow row);  // "Baxter actions", ...
std::optional<TargetRow> TargetRowFromKey(std::string_view key);

struct RowTarget {
  double mean = 0.0;  // seconds
  double sd = 0.0;    // seconds, over the target's runs
  // The band the goal asks for: one sd or 10 % of the mean, whichever is larger.
  double Tolerance() const;
};

struct CalibrationTarget {
  std::string source;  // the file or folder it was read from
  std::string description;
  int runs = 0;  // 0: not stated
  std::array<std::optional<RowTarget>, kTargetRows> rows{};
  // Run folders only: seed -> the model hash its run used (manifest.json / summary.json).
  std::vector<std::pair<std::uint64_t, std::string>> model_hashes;

  const std::optional<RowTarget>& row(TargetRow r) const { return rows[static_cast<int>(r)]; }
};

// The twin's value of each row for one run record (see the file comment).
std::array<double, kTargetRows> TwinRows(const report::RunRecord& run);

// Reads a target file or run folder (see the file comment). Throws CalibrationTargetError.
CalibrationTarget LoadCalibrationTarget(const std::filesystem::path& path);
CalibrationTarget ParseTargetYaml(const std::string& text, const std::string& source);
// The target of a run folder's records (concurrent mode); `source` names the folder.
CalibrationTarget TargetFromRecords(const std::vector<report::RunRecord>& records,
                                    const std::string& source);

}  // namespace conchrc::app

#endif  // CONCHRC_APP_CALIBRATE_TARGET_H_
