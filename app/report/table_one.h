// The printed report: the paper's Table I layout (one sub-table per robot) with the paper's
// figures beside the twin's, per mode, and the concurrent against sequential comparison.
#ifndef CONCHRC_APP_REPORT_TABLE_ONE_H_
#define CONCHRC_APP_REPORT_TABLE_ONE_H_

#include <array>
#include <string>

#include "app/report/run_summary.h"

namespace conchrc::report {

// One row of the paper's Table I, as printed there (text, so "0.008" stays "0.008").
struct PaperRow {
  const char* label;
  const char* seconds;
  const char* percent;
  const char* sd;
};

// ConcHRC paper, Table I(a) Baxter-related and I(b) youBot-related activities (five runs of the
// real cell), rows in the order of Row plus Total.
extern const std::array<PaperRow, kRows + 1> kPaperBaxter;
extern const std::array<PaperRow, kRows + 1> kPaperYoubot;
// The paper's concurrent (youBot Total) and sequential FlexHRC-equivalent times, seconds.
inline constexpr double kPaperConcurrentSeconds = 310.19;
inline constexpr double kPaperSequentialSeconds = 866.94;

// The tables of every mode in `summary`, then the comparison (both modes' mean makespans and
// their ratio, or a line saying which mode was not run). Ends with a newline.
std::string FormatTableOne(const Summary& summary);

}  // namespace conchrc::report

#endif  // CONCHRC_APP_REPORT_TABLE_ONE_H_
