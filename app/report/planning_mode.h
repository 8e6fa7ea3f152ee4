// How a run plans: the paper's concurrent c-layer graph (youBot and Baxter graphs entangled), or
// the sequential single graph (the FlexHRC-equivalent baseline Table I compares against). The
// mode a run record, a batch and the scenario pass between them; its name is the text of event
// logs, summaries and file names.
#ifndef CONCHRC_APP_REPORT_PLANNING_MODE_H_
#define CONCHRC_APP_REPORT_PLANNING_MODE_H_

#include <optional>
#include <string>
#include <string_view>

namespace conchrc::report {

// Declared in the order summaries list them.
enum class PlanningMode { kConcurrent, kSequential };

// "concurrent", "sequential".
std::string ToString(PlanningMode mode);

// The mode a name stands for; nullopt for any other text.
std::optional<PlanningMode> ParsePlanningMode(std::string_view name);

}  // namespace conchrc::report

#endif  // CONCHRC_APP_REPORT_PLANNING_MODE_H_
