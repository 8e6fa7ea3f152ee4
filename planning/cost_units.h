// Costs as exact integers: the engine keeps every remaining cost (engine.h) as a whole number of
// micro-units (1e-6 of a cost unit) in 64 bits, so sums are associative and the lazy shift forest
// (cost_forest.h), which adds the same terms in another order than the from-scratch DP, gives
// exactly the same values. Doubles would not: (a + b) + c != a + (b + c) in general.
//
// Which costs are allowed: a cost in a file (node, hyper-arc, action, per-agent action cost) must
// be, as read, the double nearest to a whole number of micro-units (any decimal with at most 6
// fractional digits) of magnitude at most kMaxCost; anything else is refused at load with the
// file, line and value (spec_validation.cc). A cost hook's answer (EngineOptions, predictions of
// a simulator) is rounded to the nearest micro-unit when it enters the engine (UnitsOf): a
// prediction is a measurement, not a number a user wrote. +infinity (a blocked action) stays
// +infinity.
//
// Range: the engine checks, whenever it recomputes all costs, a bound on every node's remaining
// cost over every state (the costliest alternative everywhere, magnitudes); a model whose bound
// exceeds kMaxRemainingCost is refused with CostRangeError (naming the node), so no sum can
// overflow in any later event.
#ifndef CONCHRC_PLANNING_COST_UNITS_H_
#define CONCHRC_PLANNING_COST_UNITS_H_

#include <cstdint>
#include <limits>
#include <optional>
#include <stdexcept>
#include <string>

namespace conchrc::planning {

using CostUnits = std::int64_t;
inline constexpr double kUnitsPerCost = 1e6;
// +infinity: no way remains.
inline constexpr CostUnits kInfiniteUnits = std::numeric_limits<CostUnits>::max();
// The largest magnitude of one cost a file may give (1e15 units: exact in a double too).
inline constexpr double kMaxCost = 1e9;
// The bound every remaining cost must stay under (2^62 units, about 4.6e12).
inline constexpr double kMaxRemainingCost = 4.6e12;

// The units of a file's cost when it is exactly representable (see above), else nullopt.
std::optional<CostUnits> ExactUnits(double cost);
// A hook's cost rounded to the nearest unit; +infinity -> kInfiniteUnits. Magnitudes beyond
// kMaxCost are clamped to just past it (the range check then refuses them).
CostUnits UnitsOf(double cost);
// The double nearest to `units` micro-units (+infinity for kInfiniteUnits).
double CostOf(CostUnits units);
// a + b with +infinity absorbing (finite sums cannot overflow: the range check bounds them).
inline CostUnits AddUnits(CostUnits a, CostUnits b) {
  return a == kInfiniteUnits || b == kInfiniteUnits ? kInfiniteUnits : a + b;
}

// A model's costs that cannot be kept exactly in range (engine.h); bad input, so exit 2.
class CostRangeError : public std::invalid_argument {
 public:
  explicit CostRangeError(const std::string& message) : std::invalid_argument(message) {}
};

}  // namespace conchrc::planning

#endif  // CONCHRC_PLANNING_COST_UNITS_H_
