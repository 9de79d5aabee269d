#include "becca/arm_dynamics.hpp"

#include <Eigen/Dense>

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
  const bool at_stop = limits_ && (angle_[0] <= lower_[0] || angle_[0] >= upper_[0] ||
                                   angle_[1] - angle_[0] <= lower_[1] || angle_[1] - angle_[0] >= upper_[1]);
  if (at_stop)
    step_with_stops(torque);
  else
    step_between_stops(torque);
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

// The usual case, no stop touched: only the four hinge rows (the two anchor points in the
// plane), solved by block elimination of the 2x2 blocks, as ODE's factorisation would.
void RigidArm::step_between_stops(const Eigen::Vector2d& torque) {
  const double im0 = inv_mass_[0], ii0 = inv_inertia_[0];
  const double im1 = inv_mass_[1], ii1 = inv_inertia_[1];
  const Eigen::Vector2d e0(cos_[0], sin_[0]), e1(cos_[1], sin_[1]);
  const Eigen::Vector2d a_s = -upper_com_ * e0;
  const Eigen::Vector2d a_eu = (upper_length_ - upper_com_) * e0;
  const Eigen::Vector2d a_ef = -forearm_com_ * e1;
  const Eigen::Vector2d p_s = perp(a_s), p_eu = perp(a_eu), p_ef = perp(a_ef);
  // f = V/h + W fe (external: torque.x - torque.y on the upper arm, torque.y on the forearm).
  const double inv_dt = inv_dt_;
  const Eigen::Vector2d fv0 = v_[0] * inv_dt, fv1 = v_[1] * inv_dt;
  const double fw0 = w_[0] * inv_dt + ii0 * (torque.x() - torque.y());
  const double fw1 = w_[1] * inv_dt + ii1 * torque.y();
  // Right-hand sides c/h - J f.
  const Eigen::Vector2d r_s = erp_rate_ * inv_dt * (shoulder_ - (x_[0] + a_s)) - (fv0 + p_s * fw0);
  const Eigen::Vector2d r_e = erp_rate_ * inv_dt * ((x_[0] + a_eu) - (x_[1] + a_ef)) -
                              ((fv1 + p_ef * fw1) - (fv0 + p_eu * fw0));
  // A = [[A_ss, A_se], [A_se^T, A_ee]] + cfm/h.
  const Sym2 A_ee{im0 + im1 + ii0 * p_eu.x() * p_eu.x() + ii1 * p_ef.x() * p_ef.x() + cfm_,
                  ii0 * p_eu.x() * p_eu.y() + ii1 * p_ef.x() * p_ef.y(),
                  im0 + im1 + ii0 * p_eu.y() * p_eu.y() + ii1 * p_ef.y() * p_ef.y() + cfm_};
  const Mat2 minus_A_se = point_coupling(im0, ii0, p_s, p_eu);  // A_se = -(...)
  // Schur complement on the elbow rows. A_ss = alpha I + beta n n^T (n the upper arm's unit
  // normal), whose inverse is (I - beta / (alpha + beta) n n^T) / alpha: constants, no division.
  const Sym2 inv_ss{shoulder_inv_a_ - shoulder_inv_b_ * sin_[0] * sin_[0], shoulder_inv_b_ * sin_[0] * cos_[0],
                    shoulder_inv_a_ - shoulder_inv_b_ * cos_[0] * cos_[0]};
  // X = A_ss^-1 A_se = -inv_ss * minus_A_se (column by column).
  const Eigen::Vector2d col0 = inv_ss * Eigen::Vector2d(minus_A_se.m00, minus_A_se.m10);
  const Eigen::Vector2d col1 = inv_ss * Eigen::Vector2d(minus_A_se.m01, minus_A_se.m11);
  // S = A_ee - A_se^T A_ss^-1 A_se = A_ee - minus_A_se^T (inv_ss minus_A_se).
  const Sym2 S{A_ee.a - (minus_A_se.m00 * col0.x() + minus_A_se.m10 * col0.y()),
               A_ee.b - (minus_A_se.m00 * col1.x() + minus_A_se.m10 * col1.y()),
               A_ee.d - (minus_A_se.m01 * col1.x() + minus_A_se.m11 * col1.y())};
  const Eigen::Vector2d y_s = inv_ss * r_s;
  // r_e - A_se^T A_ss^-1 r_s = r_e + minus_A_se^T y_s.
  const Eigen::Vector2d lambda_e = S.inverse() * (r_e + minus_A_se.transposed_times(y_s));
  // lambda_s = A_ss^-1 (r_s - A_se lambda_e) = A_ss^-1 (r_s + minus_A_se lambda_e).
  const Eigen::Vector2d lambda_s = inv_ss * (r_s + minus_A_se * lambda_e);
  // V += h W (fe + J^T lambda).
  const Eigen::Vector2d force0 = lambda_s - lambda_e;
  const double torque0 = torque.x() - torque.y() + p_s.dot(lambda_s) - p_eu.dot(lambda_e);
  const double torque1 = torque.y() + p_ef.dot(lambda_e);
  v_[0] += dt_ * im0 * force0;
  w_[0] += dt_ * ii0 * torque0;
  v_[1] += dt_ * im1 * lambda_e;
  w_[1] += dt_ * ii1 * torque1;
}

// A stop is touched: the hinge rows and one or two limit rows, the LCP by enumeration.
void RigidArm::step_with_stops(const Eigen::Vector2d& torque) {
  // Generalised velocity V = (v0x, v0y, w0, v1x, v1y, w1); mobility W = M^-1 (diagonal).
  using Vec6 = Eigen::Matrix<double, 6, 1>;
  Vec6 V;
  V << v_[0].x(), v_[0].y(), w_[0], v_[1].x(), v_[1].y(), w_[1];
  Vec6 W;
  W << 1.0 / mass_[0], 1.0 / mass_[0], 1.0 / inertia_[0], 1.0 / mass_[1], 1.0 / mass_[1], 1.0 / inertia_[1];
  // External forces: the shoulder torque on the upper arm, the elbow torque on the forearm and
  // its reaction on the upper arm (dJointAddHingeTorque).
  Vec6 fe;
  fe << 0.0, 0.0, torque.x() - torque.y(), 0.0, 0.0, torque.y();

  // Anchor offsets from the centres of mass, world frame (R * local offset).
  const Eigen::Vector2d e0(cos_[0], sin_[0]), e1(cos_[1], sin_[1]);
  const Eigen::Vector2d a_shoulder = -upper_com_ * e0;                 // on the upper arm
  const Eigen::Vector2d a_elbow_upper = (upper_length_ - upper_com_) * e0;
  const Eigen::Vector2d a_elbow_fore = -forearm_com_ * e1;             // on the forearm
  // Rows: point velocity v + w x a, with w x a = w (-a_y, a_x).
  Eigen::Matrix<double, 6, 6> J = Eigen::Matrix<double, 6, 6>::Zero();
  Vec6 c = Vec6::Zero();
  // Shoulder (ODE: the upper arm's anchor point must stay on the fixed anchor).
  J(0, 0) = 1.0;
  J(0, 2) = -a_shoulder.y();
  J(1, 1) = 1.0;
  J(1, 2) = a_shoulder.x();
  const Eigen::Vector2d shoulder_error = shoulder_ - (x_[0] + a_shoulder);
  c(0) = erp_rate_ * shoulder_error.x();
  c(1) = erp_rate_ * shoulder_error.y();
  // Elbow: forearm (ODE's body 1) point minus upper-arm (body 2) point.
  J(2, 3) = 1.0;
  J(2, 5) = -a_elbow_fore.y();
  J(2, 0) = -1.0;
  J(2, 2) = a_elbow_upper.y();
  J(3, 4) = 1.0;
  J(3, 5) = a_elbow_fore.x();
  J(3, 1) = -1.0;
  J(3, 2) = -a_elbow_upper.x();
  const Eigen::Vector2d elbow_error = (x_[0] + a_elbow_upper) - (x_[1] + a_elbow_fore);
  c(2) = erp_rate_ * elbow_error.x();
  c(3) = erp_rate_ * elbow_error.y();
  // Joint stops (ODE's hinge limit rows): active at or beyond a stop.
  int m = 4;
  int side[2] = {0, 0};  // +1: lower stop (lambda >= 0), -1: upper stop (lambda <= 0)
  int row_of[2] = {-1, -1};
  if (limits_) {
    const double q[2] = {angle_[0], angle_[1] - angle_[0]};
    for (int j = 0; j < 2; ++j) {
      double stop = 0.0;
      if (q[j] <= lower_[j]) {
        side[j] = 1;
        stop = lower_[j];
      } else if (q[j] >= upper_[j]) {
        side[j] = -1;
        stop = upper_[j];
      } else {
        continue;
      }
      row_of[j] = m;
      if (j == 0) {
        J(m, 2) = 1.0;
      } else {
        J(m, 5) = 1.0;
        J(m, 2) = -1.0;
      }
      c(m) = erp_rate_ * (stop - q[j]);
      ++m;
    }
  }

  // ODE: A = J W J^T + cfm/h, rhs = c/h - J (V/h + W fe); lambda solves the (mixed) LCP;
  // V <- V + h W (fe + J^T lambda).
  const double inv_dt = 1.0 / dt_;
  const Vec6 free_velocity = V * inv_dt + W.cwiseProduct(fe);
  Eigen::Matrix<double, 6, 6> A = J * W.asDiagonal() * J.transpose();
  A.diagonal().array() += cfm_;
  const Vec6 rhs = c * inv_dt - J * free_velocity;

  Vec6 lambda = Vec6::Zero();
  {
    // The limit rows by enumeration of their active set (the LCP of a positive definite A has
    // one solution): all limit rows active first, then each subset, the equality rows always.
    const int n_limits = m - 4;
    bool solved = false;
    for (int mask = (1 << n_limits) - 1; mask >= 0 && !solved; --mask) {
      int rows[6] = {0, 1, 2, 3, 0, 0};
      int n = 4;
      for (int k = 0; k < n_limits; ++k)
        if (mask & (1 << k)) rows[n++] = 4 + k;
      Eigen::Matrix<double, Eigen::Dynamic, Eigen::Dynamic, 0, 6, 6> As(n, n);
      Eigen::Matrix<double, Eigen::Dynamic, 1, 0, 6, 1> bs(n);
      for (int i = 0; i < n; ++i) {
        bs(i) = rhs(rows[i]);
        for (int k = 0; k < n; ++k) As(i, k) = A(rows[i], rows[k]);
      }
      const Eigen::Matrix<double, Eigen::Dynamic, 1, 0, 6, 1> ls = As.llt().solve(bs);
      Vec6 candidate = Vec6::Zero();
      for (int i = 0; i < n; ++i) candidate(rows[i]) = ls(i);
      // Check the limit rows: active ones push the right way, inactive ones are not violated.
      const Vec6 w = A * candidate - rhs;
      bool ok = true;
      for (int j = 0; j < 2 && ok; ++j) {
        if (row_of[j] < 0) continue;
        const int r = row_of[j];
        const bool active = mask & (1 << (r - 4));
        if (active)
          ok = side[j] * candidate(r) >= 0.0;
        else
          ok = side[j] * w(r) >= 0.0;
      }
      if (ok) {
        lambda = candidate;
        solved = true;
      }
    }
  }

  V += dt_ * W.cwiseProduct(fe + J.transpose() * lambda);
  v_[0] = {V(0), V(1)};
  w_[0] = V(2);
  v_[1] = {V(3), V(4)};
  w_[1] = V(5);
}

}  // namespace becca::arm
