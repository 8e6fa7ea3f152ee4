// Routing the operator's walks around the table: a floor path from one base position to another
// that does not enter an axis-aligned rectangle (the table's footprint grown by the body's
// radius). Plane coordinates in metres, any frame (the caller's: the model's base joints).
#ifndef CONCHRC_TWIN_OPERATOR_ROUTE_H_
#define CONCHRC_TWIN_OPERATOR_ROUTE_H_

#include <Eigen/Core>
#include <vector>

namespace conchrc::twin {

// Whether the segment a-b enters the axis-aligned rectangle [lo, hi] (Liang-Barsky; a segment
// along an edge counts as entering).
bool SegmentHitsBox(const Eigen::Vector2d& a, const Eigen::Vector2d& b, const Eigen::Vector2d& lo,
                    const Eigen::Vector2d& hi);

// The waypoints after `a` of a floor path to `b` around the rectangle [lo, hi]: {b} when the
// straight line is clear (or the rectangle empty), else via one corner or two adjacent corners
// of the rectangle grown by 5 cm, the shortest that is clear; {b} when none is (start or goal
// inside the rectangle). The last waypoint is always b.
std::vector<Eigen::Vector2d> RoutePath(const Eigen::Vector2d& a, const Eigen::Vector2d& b,
                                       const Eigen::Vector2d& lo, const Eigen::Vector2d& hi);

}  // namespace conchrc::twin

#endif  // CONCHRC_TWIN_OPERATOR_ROUTE_H_
