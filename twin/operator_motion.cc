#include "twin/operator_motion.h"

#include <algorithm>
#include <cmath>

namespace conchrc::twin {

double MinJerk(double u) { return u * u * u * (10.0 + u * (-15.0 + 6.0 * u)); }
double MinJerkRate(double u) { return 30.0 * u * u * (1.0 - u) * (1.0 - u); }

double WrapToNear(double angle, double reference) {
  while (angle - reference > kPi) angle -= 2.0 * kPi;
  while (angle - reference < -kPi) angle += 2.0 * kPi;
  return angle;
}

double TrapezoidDuration(double length, double speed, double acceleration) {
  if (length * acceleration < speed * speed) return 2.0 * std::sqrt(length / acceleration);
  return length / speed + speed / acceleration;
}
void TrapezoidAt(double t, double length, double speed, double acceleration, double* s, double* v) {
  const double total = TrapezoidDuration(length, speed, acceleration);
  const double peak = std::min(speed, std::sqrt(length * acceleration));
  const double ta = peak / acceleration;
  t = std::clamp(t, 0.0, total);
  if (t < ta) {
    *s = 0.5 * acceleration * t * t;
    *v = acceleration * t;
  } else if (t < total - ta) {
    *s = 0.5 * acceleration * ta * ta + peak * (t - ta);
    *v = peak;
  } else {
    const double r = total - t;
    *s = length - 0.5 * acceleration * r * r;
    *v = acceleration * r;
  }
}

}  // namespace conchrc::twin
