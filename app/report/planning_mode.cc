#include "app/report/planning_mode.h"

namespace conchrc::report {

std::string ToString(PlanningMode mode) {
  return mode == PlanningMode::kSequential ? "sequential" : "concurrent";
}

std::optional<PlanningMode> ParsePlanningMode(std::string_view name) {
  for (const PlanningMode mode : {PlanningMode::kConcurrent, PlanningMode::kSequential}) {
    if (name == ToString(mode)) return mode;
  }
  return std::nullopt;
}

}  // namespace conchrc::report
