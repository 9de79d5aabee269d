// Minimum-jerk transition (Flash & Hogan 1985, J. Neurosci. 5(7):1688): the point-to-point
// profile that minimises the integrated squared jerk, s(tau) = 10 tau^3 - 15 tau^4 + 6 tau^5 for
// normalised time tau = t / duration in [0, 1]. Zero velocity and acceleration at both ends.
#pragma once

namespace becca::arm {

// Fraction of the way from start to end at time t of a transition lasting `duration` (> 0).
// Clamped: 0 before the start, 1 after the end.
inline double minimum_jerk_fraction(double t, double duration) {
  if (t <= 0.0) return 0.0;
  if (t >= duration) return 1.0;
  const double tau = t / duration;
  const double tau3 = tau * tau * tau;
  return tau3 * (10.0 + tau * (-15.0 + 6.0 * tau));
}

// d fraction / dt.
inline double minimum_jerk_rate(double t, double duration) {
  if (t <= 0.0 || t >= duration) return 0.0;
  const double tau = t / duration;
  const double tau2 = tau * tau;
  return tau2 * (30.0 + tau * (-60.0 + 30.0 * tau)) / duration;
}

}  // namespace becca::arm
