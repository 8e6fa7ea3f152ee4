#include "app/report/table_one.h"

#include <algorithm>
#include <cstdio>
#include <string>

#include "app/report/string_format.h"

namespace conchrc::report {

const std::array<PaperRow, kRows + 1> kPaperBaxter = {{
    {"Task Representation", "0.52", "0.21", "0.01"},
    {"Task Planner", "0.02", "0.008", "0.003"},
    {"Simulator", "3.69", "1.49", "0.24"},
    {"Baxter actions", "203.00", "82.00", "5.00"},
    {"Human actions", "39.00", "15.80", "6.00"},
    {"Total", "246.75", "100.00", "11.253"},
}};

const std::array<PaperRow, kRows + 1> kPaperYoubot = {{
    {"Task Representation", "0.43", "0.13", "0.02"},
    {"Task Planner", "0.02", "0.00", "0.004"},
    {"Simulator", "2.74", "0.79", "0.40"},
    {"youBot actions", "268.00", "86.00", "14.00"},
    {"Human actions", "39.00", "12.50", "6.00"},
    {"Total", "310.19", "100.00", "20.424"},
}};

namespace {

void AppendSide(const char* caption, Side side, const SideTable& table,
                const std::array<PaperRow, kRows + 1>& paper, std::string* out) {
  Appendf(out, "  %s\n", caption);
  Appendf(out, "  %-20s %13s %13s %13s | %13s %13s %13s\n", "Module", "Avg. time [s]",
          "Avg. time [%]", "Std. dev. [s]", "paper [s]", "paper [%]", "paper sd [s]");
  Appendf(out, "  %s\n", std::string(20 + 3 * 14 + 2 + 3 * 14, '-').c_str());
  for (int r = 0; r < kRows; ++r) {
    const RowStats& row = table.rows[r];
    Appendf(out, "  %-20s %13.3f %13.3f %13.3f | %13s %13s %13s\n",
            RowLabel(side, static_cast<Row>(r)).c_str(), row.mean, row.share, row.sd,
            paper[r].seconds, paper[r].percent, paper[r].sd);
  }
  Appendf(out, "  %-20s %13.3f %13.3f %13.3f | %13s %13s %13s\n", "Total", table.total.mean,
          table.total.share, table.total.sd, paper[kRows].seconds, paper[kRows].percent,
          paper[kRows].sd);
  Appendf(out,
          "  (Total std. dev. is that of the per-run totals; the paper's is the sum of its row "
          "std. devs; ours summed: %.3f)\n",
          table.sum_of_row_sd);
}

}  // namespace

std::string FormatTableOne(const Summary& summary) {
  std::string out;
  for (const ModeStats& stats : summary.modes) {
    Appendf(&out, "Table I, %s mode: %zu run(s), seeds", ToString(stats.mode).c_str(),
            stats.seeds.size());
    // Seeds as ranges: "1-4, 9".
    for (std::size_t i = 0; i < stats.seeds.size();) {
      std::size_t j = i;
      while (j + 1 < stats.seeds.size() && stats.seeds[j + 1] == stats.seeds[j] + 1) ++j;
      Appendf(&out, "%s %llu", i == 0 ? "" : ",", static_cast<unsigned long long>(stats.seeds[i]));
      if (j > i) Appendf(&out, "-%llu", static_cast<unsigned long long>(stats.seeds[j]));
      i = j + 1;
    }
    Appendf(&out, "; %d completed; makespan %.3f s (sd %.3f), simulated\n", stats.completed,
            stats.makespan.mean, stats.makespan.sd);
    Appendf(&out, "  module rows: measured wall-clock CPU s; action rows: simulated s\n");
    AppendSide("(a) Baxter-related activities", Side::kBaxter, stats.baxter, kPaperBaxter, &out);
    AppendSide("(b) youBot-related activities", Side::kYoubot, stats.youbot, kPaperYoubot, &out);
    out += "\n";
  }
  const ModeStats* concurrent = summary.Find(PlanningMode::kConcurrent);
  const ModeStats* sequential = summary.Find(PlanningMode::kSequential);
  out += "Concurrent against sequential (mean simulated makespan):\n";
  if (concurrent != nullptr && sequential != nullptr && concurrent->makespan.mean > 0.0) {
    Appendf(&out,
            "  twin:  concurrent %.3f s (%zu runs), sequential %.3f s (%zu runs), ratio %.3f\n",
            concurrent->makespan.mean, concurrent->seeds.size(), sequential->makespan.mean,
            sequential->seeds.size(), sequential->makespan.mean / concurrent->makespan.mean);
  } else {
    Appendf(&out, "  twin:  %s\n",
            concurrent == nullptr && sequential == nullptr ? "no runs"
            : concurrent == nullptr                        ? "concurrent mode not run"
                                                           : "sequential mode not run");
  }
  Appendf(&out,
          "  paper: concurrent %.2f s (youBot Total), sequential FlexHRC %.2f s, ratio %.3f\n",
          kPaperConcurrentSeconds, kPaperSequentialSeconds,
          kPaperSequentialSeconds / kPaperConcurrentSeconds);
  return out;
}

}  // namespace conchrc::report
