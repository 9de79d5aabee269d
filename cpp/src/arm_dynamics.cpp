#include "becca/arm_dynamics.hpp"

#include <cmath>

namespace becca::arm {

namespace {

// The rotation ODE gives a body turning at w over a step h: its quaternion update
// q <- normalise(q + h/2 [0, w] q) turns it by exactly 2 atan(h w / 2). Taylor series for the
// usual small arguments (|x| <= 0.05 is 100 rad/s at 1 ms: error below 1e-11 rad).
inline double ode_rotation(double x) {  // x = h w / 2
  if (std::abs(x) > 0.05) return 2.0 * std::atan(x);
  const double x2 = x * x;
  return 2.0 * x * (1.0 + x2 * (-1.0 / 3.0 + x2 * (1.0 / 5.0 - x2 * (1.0 / 7.0))));
}

}  // namespace

TwoLinkDynamics::TwoLinkDynamics(const ArmParams& p)
    : a_(p.upper_arm_inertia + p.upper_arm_mass * p.upper_arm_com * p.upper_arm_com +
         p.forearm_mass * p.upper_arm_length * p.upper_arm_length),
      b_(p.forearm_mass * p.upper_arm_length * p.forearm_com),
      d_(p.forearm_inertia + p.forearm_mass * p.forearm_com * p.forearm_com),
      dt_(p.time_step),
      limits_(p.joint_limits_enabled),
      lower_{p.shoulder_range.lower, p.elbow_range.lower},
      upper_{p.shoulder_range.upper, p.elbow_range.upper},
      stop_rate_(p.constraint_erp / p.time_step),
      cfm_(p.constraint_cfm / p.time_step) {}

Eigen::Matrix2d TwoLinkDynamics::mass_matrix(double q2) const {
  const double c = std::cos(q2);
  Eigen::Matrix2d m;
  m << a_ + d_ + 2.0 * b_ * c, d_ + b_ * c, d_ + b_ * c, d_;
  return m;
}

Eigen::Vector2d TwoLinkDynamics::velocity_torques(double q2, const Eigen::Vector2d& u) const {
  const double s = b_ * std::sin(q2);
  return {-s * (2.0 * u.x() * u.y() + u.y() * u.y()), s * u.x() * u.x()};
}

double TwoLinkDynamics::kinetic_energy(const Eigen::Vector2d& q, const Eigen::Vector2d& u) const {
  return 0.5 * u.dot(mass_matrix(q.y()) * u);
}

void TwoLinkDynamics::step(Eigen::Vector2d& q, Eigen::Vector2d& u, Eigen::Vector2d& p,
                           const Eigen::Vector2d& torque) const {
  // Generalised momentum p = M(q) u, advanced by the torques and by dL/dq (L = 1/2 u^T M u,
  // whose only angle is the elbow's: dL/dq2 = -b sin q2 (u1^2 + u1 u2)), both taken at the
  // start of the step as ODE takes its forces.
  const double c = std::cos(q.y()), s = std::sin(q.y());
  const double u1 = u.x(), u2 = u.y();
  p.x() += dt_ * torque.x();
  p.y() += dt_ * (torque.y() - b_ * s * (u1 * u1 + u1 * u2));
  // The new rates u = W p with W = M^-1 taken where the step ends (one predictor step: W at
  // the start gives the predicted elbow angle; cos of it by Taylor from cos, sin at the start).
  const auto inverse_mass = [&](double cos_q2, double& w11, double& w12, double& w22) {
    const double m11 = a_ + d_ + 2.0 * b_ * cos_q2, m12 = d_ + b_ * cos_q2, m22 = d_;
    const double inv_det = 1.0 / (m11 * m22 - m12 * m12);  // det = a d - b^2 cos^2 q2 > 0
    w11 = m22 * inv_det;
    w12 = -m12 * inv_det;
    w22 = m11 * inv_det;
  };
  double w11, w12, w22;
  inverse_mass(c, w11, w12, w22);
  const double delta = dt_ * (w12 * p.x() + w22 * p.y());  // predicted change of q2
  inverse_mass(c * (1.0 - 0.5 * delta * delta) - s * delta, w11, w12, w22);
  double v1 = w11 * p.x() + w12 * p.y();
  double v2 = w12 * p.x() + w22 * p.y();

  if (limits_) {
    // ODE's hinge limit (testRotationalLimit, then one LCP row): active when the angle is at or
    // beyond a stop; then the new rate must be >= (lower stop) or <= (upper stop) the rate that
    // removes erp of the penetration in one step, and the stop may only push.
    int side[2] = {0, 0};  // +1 lower stop (impulse >= 0), -1 upper stop (impulse <= 0)
    double target[2] = {0.0, 0.0};
    for (int j = 0; j < 2; ++j) {
      if (q[j] <= lower_[j]) {
        side[j] = 1;
        target[j] = stop_rate_ * (lower_[j] - q[j]);
      } else if (q[j] >= upper_[j]) {
        side[j] = -1;
        target[j] = stop_rate_ * (upper_[j] - q[j]);
      }
    }
    if (side[0] || side[1]) {
      // Impulses p (in joint space) change the rates by W p; row j wants
      // v_j + (W p)_j = target_j - cfm p_j when active. Try both rows, then each alone.
      const double g11 = w11 + cfm_, g22 = w22 + cfm_;
      const double r1 = target[0] - v1, r2 = target[1] - v2;
      // A row is violated (needs a push) if its rate is on the wrong side of its target.
      const auto ok_impulse = [&](int j, double p) { return side[j] * p >= 0.0; };
      const auto satisfied = [&](int j, double rate) { return side[j] == 0 || side[j] * (rate - target[j]) >= 0.0; };
      double p1 = 0.0, p2 = 0.0;
      bool solved = false;
      if (side[0] && side[1]) {
        const double det = g11 * g22 - w12 * w12;
        const double q1 = (g22 * r1 - w12 * r2) / det, q2 = (g11 * r2 - w12 * r1) / det;
        if (ok_impulse(0, q1) && ok_impulse(1, q2)) {
          p1 = q1;
          p2 = q2;
          solved = true;
        }
      }
      if (!solved && side[0]) {
        const double q1 = r1 / g11;
        if (ok_impulse(0, q1) && satisfied(1, v2 + w12 * q1)) {
          p1 = q1;
          solved = true;
        }
      }
      if (!solved && side[1]) {
        const double q2 = r2 / g22;
        if (ok_impulse(1, q2) && satisfied(0, v1 + w12 * q2)) {
          p2 = q2;
          solved = true;
        }
      }
      // Otherwise no stop needs to push (both rates already leave their stops fast enough).
      v1 += w11 * p1 + w12 * p2;
      v2 += w12 * p1 + w22 * p2;
      p.x() += p1;
      p.y() += p2;
    }
  }

  u.x() = v1;
  u.y() = v2;
  // Body angles: the upper arm's is q1, the forearm's q1 + q2; each turns as ODE turns it.
  const double turn1 = ode_rotation(0.5 * dt_ * v1);
  const double turn2 = ode_rotation(0.5 * dt_ * (v1 + v2));
  q.x() += turn1;
  q.y() += turn2 - turn1;
}

}  // namespace becca::arm
