#include "control/velocity_limits.h"

#include <algorithm>
#include <cmath>

namespace conchrc::control {

double WholeVectorScale(const Eigen::Ref<const Eigen::VectorXd>& v,
                        const Eigen::Ref<const Eigen::VectorXd>& limit) {
  double scale = 1.0;
  for (Eigen::Index i = 0; i < v.size(); ++i) {
    const double magnitude = std::abs(v[i]);
    if (!std::isfinite(magnitude)) return 0.0;
    if (magnitude * scale > limit[i]) scale = limit[i] / magnitude;
  }
  return scale;
}

double WholeVectorScale(const Eigen::Ref<const Eigen::VectorXd>& v, double limit) {
  double scale = 1.0;
  for (Eigen::Index i = 0; i < v.size(); ++i) {
    const double magnitude = std::abs(v[i]);
    if (!std::isfinite(magnitude)) return 0.0;
    if (magnitude * scale > limit) scale = limit / magnitude;
  }
  return scale;
}

double PlanarScale(double vx, double vy, double w, double v_max, double w_max) {
  const double linear = std::hypot(vx, vy);
  const double angular = std::abs(w);
  if (!std::isfinite(linear) || !std::isfinite(angular)) return 0.0;
  double scale = 1.0;
  if (linear > v_max) scale = v_max / linear;
  if (angular * scale > w_max) scale = w_max / angular;
  return scale;
}

double ProfileSpeed(double distance, double v_max, double a_max, double gain) {
  const double d = std::max(distance, 0.0);
  return std::min({v_max, std::sqrt(2.0 * a_max * d), gain * d});
}

}  // namespace conchrc::control
