#include "becca/arm/arm_dynamics.hpp"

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
      d_(p.forearm_inertia + p.forearm_mass * p.forearm_com * p.forearm_com) {}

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

}  // namespace becca::arm

namespace becca::arm {

RigidArm::RigidArm(const ArmParams& p)
    : mass_{p.upper_arm_mass, p.forearm_mass},
      inertia_{p.upper_arm_inertia, p.forearm_inertia},
      upper_com_(p.upper_arm_com),
      forearm_com_(p.forearm_com),
      upper_length_(p.upper_arm_length),
      shoulder_(p.shoulder_position),
      dt_(p.time_step),
      erp_rate_(p.constraint_erp / p.time_step),
      cfm_(p.constraint_cfm / p.time_step),
      limits_(p.joint_limits_enabled),
      lower_{p.shoulder_range.lower, p.elbow_range.lower},
      upper_{p.shoulder_range.upper, p.elbow_range.upper},
      inv_mass_{1.0 / p.upper_arm_mass, 1.0 / p.forearm_mass},
      inv_inertia_{1.0 / p.upper_arm_inertia, 1.0 / p.forearm_inertia},
      inv_dt_(1.0 / p.time_step) {
  const double alpha = inv_mass_[0] + cfm_;
  const double beta = inv_inertia_[0] * upper_com_ * upper_com_;
  shoulder_inv_a_ = 1.0 / alpha;
  shoulder_inv_b_ = beta / (alpha * (alpha + beta));
  set({0.0, 0.0}, {0.0, 0.0});
}

void RigidArm::set(const Eigen::Vector2d& q, const Eigen::Vector2d& u) {
  angle_[0] = q.x();
  angle_[1] = q.x() + q.y();
  w_[0] = u.x();
  w_[1] = u.x() + u.y();
  for (int b = 0; b < 2; ++b) {
    cos_[b] = std::cos(angle_[b]);
    sin_[b] = std::sin(angle_[b]);
  }
  const Eigen::Vector2d e0(cos_[0], sin_[0]), e1(cos_[1], sin_[1]);
  const Eigen::Vector2d n0(-sin_[0], cos_[0]), n1(-sin_[1], cos_[1]);
  x_[0] = shoulder_ + upper_com_ * e0;
  x_[1] = shoulder_ + upper_length_ * e0 + forearm_com_ * e1;
  v_[0] = w_[0] * upper_com_ * n0;
  v_[1] = w_[0] * upper_length_ * n0 + w_[1] * forearm_com_ * n1;
}

double RigidArm::kinetic_energy() const {
  double e = 0.0;
  for (int b = 0; b < 2; ++b) e += 0.5 * mass_[b] * v_[b].squaredNorm() + 0.5 * inertia_[b] * w_[b] * w_[b];
  return e;
}

namespace {

// perp(a) = z x a: the velocity of offset a on a body turning at unit rate.
inline Eigen::Vector2d perp(const Eigen::Vector2d& a) { return {-a.y(), a.x()}; }

// Symmetric 2x2 [[a, b], [b, d]] and its inverse.
struct Sym2 {
  double a, b, d;
  Sym2 inverse() const {
    const double inv = 1.0 / (a * d - b * b);
    return {d * inv, -b * inv, a * inv};
  }
  Eigen::Vector2d operator*(const Eigen::Vector2d& x) const { return {a * x.x() + b * x.y(), b * x.x() + d * x.y()}; }
};

// (1/m) I + (1/I) p q^T, not symmetric in general.
struct Mat2 {
  double m00, m01, m10, m11;
  Eigen::Vector2d operator*(const Eigen::Vector2d& x) const {
    return {m00 * x.x() + m01 * x.y(), m10 * x.x() + m11 * x.y()};
  }
  Eigen::Vector2d transposed_times(const Eigen::Vector2d& x) const {
    return {m00 * x.x() + m10 * x.y(), m01 * x.x() + m11 * x.y()};
  }
};

Mat2 point_coupling(double inv_mass, double inv_inertia, const Eigen::Vector2d& p, const Eigen::Vector2d& q) {
  return {inv_mass + inv_inertia * p.x() * q.x(), inv_inertia * p.x() * q.y(), inv_inertia * p.y() * q.x(),
          inv_mass + inv_inertia * p.y() * q.y()};
}

}  // namespace

void RigidArm::step(const Eigen::Vector2d& torque) {
  step_constrained(torque);
  // ODE's dxStepBody: positions move with the new velocities; each rotation (a unit
  // quaternion q <- normalise(q + h/2 [0, w] q)) turns by exactly 2 atan(h w / 2).
  const double half_turn[2] = {0.5 * dt_ * w_[0], 0.5 * dt_ * w_[1]};
  const double norm[2] = {1.0 + half_turn[0] * half_turn[0], 1.0 + half_turn[1] * half_turn[1]};
  const double inv_both = 1.0 / (norm[0] * norm[1]);  // one division for both bodies
  const double inv_norm[2] = {norm[1] * inv_both, norm[0] * inv_both};
  for (int b = 0; b < 2; ++b) {
    x_[b] += dt_ * v_[b];
    const double half = half_turn[b];
    angle_[b] += ode_rotation(half);
    // cos, sin of the new angle: rotation by 2 atan(t) is ((1 - t^2), 2 t) / (1 + t^2).
    const double inv = inv_norm[b];
    const double cr = (1.0 - half * half) * inv, sr = 2.0 * half * inv;
    const double c0 = cos_[b], s0 = sin_[b];
    cos_[b] = c0 * cr - s0 * sr;
    sin_[b] = s0 * cr + c0 * sr;
  }
}

// ODE's dWorldStep for the two bodies. The four hinge rows (the two anchor points in the
// plane) are solved by block elimination of their 2x2 blocks; the stop rows, when a joint is at
// or beyond a stop, by their Schur complement on top of that (1x1 or 2x2) and the LCP's active
// set by enumeration (a positive definite LCP has one solution).
void RigidArm::step_constrained(const Eigen::Vector2d& torque) {
  using Vec2 = Eigen::Vector2d;
  const double im0 = inv_mass_[0], ii0 = inv_inertia_[0];
  const double im1 = inv_mass_[1], ii1 = inv_inertia_[1];
  const Vec2 e0(cos_[0], sin_[0]), e1(cos_[1], sin_[1]);
  const Vec2 a_s = -upper_com_ * e0;
  const Vec2 a_eu = (upper_length_ - upper_com_) * e0;
  const Vec2 a_ef = -forearm_com_ * e1;
  const Vec2 p_s = perp(a_s), p_eu = perp(a_eu), p_ef = perp(a_ef);
  // f = V/h + W fe (external: torque.x - torque.y on the upper arm, torque.y on the forearm).
  const double inv_dt = inv_dt_;
  const Vec2 fv0 = v_[0] * inv_dt, fv1 = v_[1] * inv_dt;
  const double fw0 = w_[0] * inv_dt + ii0 * (torque.x() - torque.y());
  const double fw1 = w_[1] * inv_dt + ii1 * torque.y();
  // Right-hand sides c/h - J f of the hinge rows.
  const Vec2 r_s = erp_rate_ * inv_dt * (shoulder_ - (x_[0] + a_s)) - (fv0 + p_s * fw0);
  const Vec2 r_e = erp_rate_ * inv_dt * ((x_[0] + a_eu) - (x_[1] + a_ef)) - ((fv1 + p_ef * fw1) - (fv0 + p_eu * fw0));
  // A_hh = [[A_ss, A_se], [A_se^T, A_ee]] + cfm/h.
  const Sym2 A_ee{im0 + im1 + ii0 * p_eu.x() * p_eu.x() + ii1 * p_ef.x() * p_ef.x() + cfm_,
                  ii0 * p_eu.x() * p_eu.y() + ii1 * p_ef.x() * p_ef.y(),
                  im0 + im1 + ii0 * p_eu.y() * p_eu.y() + ii1 * p_ef.y() * p_ef.y() + cfm_};
  const Mat2 minus_A_se = point_coupling(im0, ii0, p_s, p_eu);  // A_se = -(...)
  // A_ss = alpha I + beta n n^T (n the upper arm's unit normal), whose inverse is
  // (I - beta / (alpha + beta) n n^T) / alpha: constants, no division.
  const Sym2 inv_ss{shoulder_inv_a_ - shoulder_inv_b_ * sin_[0] * sin_[0], shoulder_inv_b_ * sin_[0] * cos_[0],
                    shoulder_inv_a_ - shoulder_inv_b_ * cos_[0] * cos_[0]};
  // Schur complement on the elbow rows: S = A_ee - A_se^T A_ss^-1 A_se.
  const Vec2 col0 = inv_ss * Vec2(minus_A_se.m00, minus_A_se.m10);
  const Vec2 col1 = inv_ss * Vec2(minus_A_se.m01, minus_A_se.m11);
  const Sym2 inv_S = Sym2{A_ee.a - (minus_A_se.m00 * col0.x() + minus_A_se.m10 * col0.y()),
                          A_ee.b - (minus_A_se.m00 * col1.x() + minus_A_se.m10 * col1.y()),
                          A_ee.d - (minus_A_se.m01 * col1.x() + minus_A_se.m11 * col1.y())}
                         .inverse();
  // A_hh^-1 [b_s; b_e].
  const auto solve_hinges = [&](const Vec2& b_s, const Vec2& b_e, Vec2& l_s, Vec2& l_e) {
    l_e = inv_S * (b_e + minus_A_se.transposed_times(inv_ss * b_s));
    l_s = inv_ss * (b_s + minus_A_se * l_e);
  };
  Vec2 lambda_s, lambda_e;
  solve_hinges(r_s, r_e, lambda_s, lambda_e);

  // Stop rows (ODE's hinge limit: testRotationalLimit, then one row per joint at a stop):
  // J = (upper arm, forearm) angular coefficients (1, 0) for the shoulder, (-1, 1) for the
  // elbow; c = erp/h (stop - angle); lambda >= 0 at a lower stop, <= 0 at an upper one.
  double stop_torque0 = 0.0, stop_torque1 = 0.0;
  if (limits_) {
    int n = 0;
    int side[2];
    double coef0[2], coef1[2], r_l[2];
    const double q[2] = {angle_[0], angle_[1] - angle_[0]};
    for (int j = 0; j < 2; ++j) {
      double stop;
      if (q[j] <= lower_[j]) {
        side[n] = 1;
        stop = lower_[j];
      } else if (q[j] >= upper_[j]) {
        side[n] = -1;
        stop = upper_[j];
      } else {
        continue;
      }
      coef0[n] = j == 0 ? 1.0 : -1.0;
      coef1[n] = j == 0 ? 0.0 : 1.0;
      r_l[n] = erp_rate_ * inv_dt * (stop - q[j]) - (coef0[n] * fw0 + coef1[n] * fw1);
      ++n;
    }
    if (n > 0) {
      // Column k of A_hl (= row k of A_lh) and A_hh^-1 times it.
      Vec2 cs[2], ce[2], gs[2], ge[2];
      for (int k = 0; k < n; ++k) {
        cs[k] = p_s * (ii0 * coef0[k]);
        ce[k] = p_ef * (ii1 * coef1[k]) - p_eu * (ii0 * coef0[k]);
        solve_hinges(cs[k], ce[k], gs[k], ge[k]);
      }
      // G mu = t on the active stop rows, w = G mu - t on the others.
      double G[2][2], t[2];
      for (int k = 0; k < n; ++k) {
        t[k] = r_l[k] - (cs[k].dot(lambda_s) + ce[k].dot(lambda_e));
        for (int m = 0; m < n; ++m)
          G[k][m] = ii0 * coef0[k] * coef0[m] + ii1 * coef1[k] * coef1[m] + (k == m ? cfm_ : 0.0) -
                    (cs[k].dot(gs[m]) + ce[k].dot(ge[m]));
      }
      double mu[2] = {0.0, 0.0};
      for (int mask = (1 << n) - 1; mask >= 0; --mask) {  // all rows active first, as before
        double cand[2] = {0.0, 0.0};
        if (mask == 3) {
          const double det = G[0][0] * G[1][1] - G[0][1] * G[1][0];
          cand[0] = (G[1][1] * t[0] - G[0][1] * t[1]) / det;
          cand[1] = (G[0][0] * t[1] - G[1][0] * t[0]) / det;
        } else if (mask != 0) {
          const int k = mask == 1 ? 0 : 1;
          cand[k] = t[k] / G[k][k];
        }
        bool ok = true;
        for (int k = 0; k < n && ok; ++k) {
          if (mask & (1 << k)) {
            ok = side[k] * cand[k] >= 0.0;
          } else {
            double w = -t[k];
            for (int m = 0; m < n; ++m) w += G[k][m] * cand[m];
            ok = side[k] * w >= 0.0;
          }
        }
        if (ok) {
          mu[0] = cand[0];
          mu[1] = cand[1];
          break;
        }
      }
      for (int k = 0; k < n; ++k) {
        lambda_s -= mu[k] * gs[k];
        lambda_e -= mu[k] * ge[k];
        stop_torque0 += mu[k] * coef0[k];
        stop_torque1 += mu[k] * coef1[k];
      }
    }
  }

  // V += h W (fe + J^T lambda).
  const Vec2 force0 = lambda_s - lambda_e;
  const double torque0 = torque.x() - torque.y() + p_s.dot(lambda_s) - p_eu.dot(lambda_e) + stop_torque0;
  const double torque1 = torque.y() + p_ef.dot(lambda_e) + stop_torque1;
  v_[0] += dt_ * im0 * force0;
  w_[0] += dt_ * ii0 * torque0;
  v_[1] += dt_ * im1 * lambda_e;
  w_[1] += dt_ * ii1 * torque1;
}

}  // namespace becca::arm
