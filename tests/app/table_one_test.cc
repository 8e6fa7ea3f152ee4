#include "app/report/table_one.h"

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include "synthetic_run.h"

namespace conchrc::report {
namespace {

using ::testing::HasSubstr;
using ::testing::Not;

RunRecord Synthetic(std::uint64_t seed, PlanningMode mode) {
  RunRecord run = MakeRunRecord(seed, mode, testing::SyntheticEvents(seed, ToString(mode)), {});
  run.module_seconds[0] = {0.5, 0.02, 3.5};
  run.module_seconds[1] = {0.4, 0.02, 2.7};
  return run;
}

TEST(TableOne, PrintsThePaperLayoutWithThePaperFiguresBeside) {
  const std::string table = FormatTableOne(ComputeSummary(
      {Synthetic(1, PlanningMode::kConcurrent), Synthetic(2, PlanningMode::kConcurrent),
       Synthetic(3, PlanningMode::kConcurrent), Synthetic(5, PlanningMode::kConcurrent)}));
  for (const char* text :
       {"(a) Baxter-related activities", "(b) youBot-related activities", "Task Representation",
        "Task Planner", "Simulator", "Baxter actions", "youBot actions", "Human actions", "Total",
        "Avg. time [s]", "Avg. time [%]", "Std. dev. [s]", "seeds 1-3, 5",
        // The paper's figures, as printed there.
        "246.75", "11.253", "0.008", "203.00", "310.19", "20.424", "268.00", "12.50"}) {
    EXPECT_THAT(table, HasSubstr(text));
  }
  EXPECT_THAT(table, HasSubstr("sequential mode not run"));
  EXPECT_THAT(table, HasSubstr("sequential FlexHRC 866.94 s"));
}

TEST(TableOne, PrintsBothModesAndTheirRatio) {
  const Summary summary = ComputeSummary(
      {Synthetic(1, PlanningMode::kConcurrent), Synthetic(1, PlanningMode::kSequential)});
  const std::string table = FormatTableOne(summary);
  EXPECT_THAT(table, HasSubstr("Table I, concurrent mode"));
  EXPECT_THAT(table, HasSubstr("Table I, sequential mode"));
  EXPECT_THAT(table, Not(HasSubstr("not run")));
  const double ratio = summary.Find(PlanningMode::kSequential)->makespan.mean /
                       summary.Find(PlanningMode::kConcurrent)->makespan.mean;
  EXPECT_GT(ratio, 1.0);  // the synthetic sequential run acts one agent at a time
  char expected[64];
  std::snprintf(expected, sizeof expected, "ratio %.3f", ratio);
  EXPECT_THAT(table, HasSubstr(expected));
}

TEST(TableOne, PaperRowsAddUpAsThePaperSays) {
  // The paper's youBot Total is the sum of its rows; its Total std. dev. the sum of row sds.
  double seconds = 0.0;
  double sd = 0.0;
  for (int r = 0; r < kRows; ++r) {
    seconds += std::stod(kPaperYoubot[r].seconds);
    sd += std::stod(kPaperYoubot[r].sd);
  }
  EXPECT_NEAR(seconds, std::stod(kPaperYoubot[kRows].seconds), 1e-9);
  EXPECT_NEAR(sd, std::stod(kPaperYoubot[kRows].sd), 1e-9);
}

}  // namespace
}  // namespace conchrc::report
