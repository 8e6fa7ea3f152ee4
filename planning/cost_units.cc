#include "planning/cost_units.h"

#include <cmath>

namespace conchrc::planning {

std::optional<CostUnits> ExactUnits(double cost) {
  if (!std::isfinite(cost) || std::fabs(cost) > kMaxCost) return std::nullopt;
  const CostUnits units = std::llround(cost * kUnitsPerCost);
  // (double)units is exact below 2^53 units; the quotient is then the double nearest to the
  // decimal units/1e9, which is what reading that decimal gives
  if (CostOf(units) != cost) return std::nullopt;
  return units;
}

CostUnits UnitsOf(double cost) {
  if (std::isnan(cost)) return kInfiniteUnits;
  if (cost == std::numeric_limits<double>::infinity()) return kInfiniteUnits;
  const double limit = 2.0 * kMaxCost;
  if (cost > limit) cost = limit;
  if (cost < -limit) cost = -limit;
  return std::llround(cost * kUnitsPerCost);
}

double CostOf(CostUnits units) {
  if (units == kInfiniteUnits) return std::numeric_limits<double>::infinity();
  return static_cast<double>(units) / kUnitsPerCost;
}

}  // namespace conchrc::planning
