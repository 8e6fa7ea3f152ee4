// Motion profiles of the operator's body: the minimum-jerk profile its joint motions follow
// (Flash & Hogan 1985) and the trapezoidal speed profile of a straight walk. Pure functions;
// u is normalised time in [0, 1], lengths in metres, speeds in m/s, accelerations in m/s^2.
#ifndef CONCHRC_TWIN_OPERATOR_MOTION_H_
#define CONCHRC_TWIN_OPERATOR_MOTION_H_

namespace conchrc::twin {

inline constexpr double kPi = 3.14159265358979323846;

// Minimum-jerk position s(u) (0 at u = 0, 1 at u = 1, zero velocity and acceleration at both
// ends) and its rate ds/du.
double MinJerk(double u);
double MinJerkRate(double u);

// `angle` moved by whole turns to within pi of `reference` [rad].
double WrapToNear(double angle, double reference);

// Trapezoidal (or, when too short to reach `speed`, triangular) profile of a straight walk of
// `length`: its duration, and the distance `s` and speed `v` at time `t` (clamped to it).
// Preconditions: length >= 0, speed > 0, acceleration > 0.
double TrapezoidDuration(double length, double speed, double acceleration);
void TrapezoidAt(double t, double length, double speed, double acceleration, double* s, double* v);

}  // namespace conchrc::twin

#endif  // CONCHRC_TWIN_OPERATOR_MOTION_H_
