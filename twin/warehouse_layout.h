// Where the cell's objects stand at the start: the warehouse, a marked area on the floor where
// the youBot finds them (the cell file's `warehouse:` and objects.seed / min_separation).
//
// Two layouts. At random, as the paper's cell is laid out: each object is drawn uniformly from the
// area less 0.1 m at each edge, at least objects.min_separation from those drawn before (2000
// tries an object). Random draws jam long before the area is full (the shipped 1.4 x 1.0 m area
// at 0.25 m and seed 1 takes 12 objects and refused 16, issue 20), so when they cannot fit the
// objects, the objects stand in rows instead: a grid centred on the area, spread over its inner
// part (the column count that keeps the rows and columns furthest apart: up to 20 at 0.25 m in
// the shipped area), or, when no grid keeps objects.min_separation inside it, a grid of the
// area's shape at min_separation with the marked area grown to hold it (32 at 0.25 m: 7 x 5
// slots, 1.5 x 1.0 m). Every count the random draws fit is placed as it was before the rows
// existed (the default run's events depend on it).
//
// Rows keep clear of the rest of the cell: each object at least kFurnitureClearance from the
// table's and the boxes' footprints and from each robot's and the operator's standing place,
// or the count is refused as bad input (CellConfigError naming objects.count).
//
// The youBot's base drives straight at an object and stops execution.youbot_reach_ahead short of
// it, facing it. Fetched nearest first from where the base stands, no object left can lie in the
// base's path or under it where it stops: such an object would be nearer
// (tests/twin/warehouse_layout_test.cc checks this for the 32-object cell). The planner takes the
// quickest forecast instead, not necessarily the nearest; the seed-1 run of 32 completed all the
// same, every object sorted (docs/benchmarks.md, session 19, engineer b).
#ifndef CONCHRC_TWIN_WAREHOUSE_LAYOUT_H_
#define CONCHRC_TWIN_WAREHOUSE_LAYOUT_H_

#include <Eigen/Core>
#include <random>
#include <vector>

#include "twin/cell_config.h"

namespace conchrc::twin {

// How close rows may come to furniture, robots and the operator [m]: the youBot base's
// half-diagonal (0.34 m) and an object's radius, with a margin, so the base fits between.
inline constexpr double kFurnitureClearance = 0.5;

struct WarehouseLayout {
  std::vector<Eigen::Vector2d> places;  // object centres, world x, y [m], in object order
  Eigen::Vector2d area_center = Eigen::Vector2d::Zero();  // the marked area on the floor [m]
  Eigen::Vector2d area_size = Eigen::Vector2d::Zero();
  bool rows = false;  // the random draws could not fit the objects
};

// The layout of `config`'s objects; `random` is the cell's generator (seeded with objects.seed,
// after the labels' draws). Throws CellConfigError naming the file and key on an area under
// 0.2 m a side or rows that would not keep clear of the cell.
WarehouseLayout LayOutWarehouse(const CellConfig& config, std::mt19937_64& random);

}  // namespace conchrc::twin

#endif  // CONCHRC_TWIN_WAREHOUSE_LAYOUT_H_
