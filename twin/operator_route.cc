#include "twin/operator_route.h"

#include <algorithm>
#include <array>
#include <cmath>

namespace conchrc::twin {

bool SegmentHitsBox(const Eigen::Vector2d& a, const Eigen::Vector2d& b, const Eigen::Vector2d& lo,
                    const Eigen::Vector2d& hi) {
  double t0 = 0.0, t1 = 1.0;
  const Eigen::Vector2d d = b - a;
  for (int k = 0; k < 2; ++k) {
    const double p[2] = {-d[k], d[k]};
    const double q[2] = {a[k] - lo[k], hi[k] - a[k]};
    for (int i = 0; i < 2; ++i) {
      if (std::abs(p[i]) < 1e-12) {
        if (q[i] < 0) return false;
        continue;
      }
      const double r = q[i] / p[i];
      if (p[i] < 0) {
        t0 = std::max(t0, r);
      } else {
        t1 = std::min(t1, r);
      }
      if (t0 > t1) return false;
    }
  }
  return t1 - t0 > 1e-9;
}

// A floor path from a to b around the rectangle: direct, via one corner or via two adjacent
// corners of the rectangle grown by a small clearance, the shortest that is clear.
std::vector<Eigen::Vector2d> RoutePath(const Eigen::Vector2d& a, const Eigen::Vector2d& b,
                                       const Eigen::Vector2d& lo, const Eigen::Vector2d& hi) {
  if ((hi - lo).minCoeff() <= 0.0 || !SegmentHitsBox(a, b, lo, hi)) return {b};
  const double c = 0.05;
  const std::array<Eigen::Vector2d, 4> corners = {
      Eigen::Vector2d(lo.x() - c, lo.y() - c), Eigen::Vector2d(hi.x() + c, lo.y() - c),
      Eigen::Vector2d(hi.x() + c, hi.y() + c), Eigen::Vector2d(lo.x() - c, hi.y() + c)};
  std::vector<Eigen::Vector2d> best;
  double best_length = 1e300;
  for (int i = 0; i < 4; ++i) {
    const auto& p = corners[static_cast<std::size_t>(i)];
    if (!SegmentHitsBox(a, p, lo, hi) && !SegmentHitsBox(p, b, lo, hi)) {
      const double length = (p - a).norm() + (b - p).norm();
      if (length < best_length) best_length = length, best = {p, b};
    }
    for (const int j : {(i + 1) % 4, (i + 3) % 4}) {
      const auto& q = corners[static_cast<std::size_t>(j)];
      if (!SegmentHitsBox(a, p, lo, hi) && !SegmentHitsBox(p, q, lo, hi) &&
          !SegmentHitsBox(q, b, lo, hi)) {
        const double length = (p - a).norm() + (q - p).norm() + (b - q).norm();
        if (length < best_length) best_length = length, best = {p, q, b};
      }
    }
  }
  if (best.empty()) best = {b};  // start or goal inside the rectangle: walk straight
  return best;
}

}  // namespace conchrc::twin
