// The closed-form dynamics of the planar two-link arm (ArmParams' upper arm and forearm + hand,
// hinged at the shoulder and the elbow, no gravity in the horizontal plane), in joint
// coordinates q = (shoulder, elbow) with the conventions of arm_params.hpp. Eigen only, no ODE.
//
// Equations of motion (any robotics text, e.g. Spong, Hutchinson & Vidyasagar, "Robot Modeling
// and Control", 7.4.2; Shadmehr & Mussa-Ivaldi 1994 use the same arm):
//     M(q) q'' + C(q, q') = tau,   with a = I1 + m1 s1^2 + m2 l1^2, d = I2 + m2 s2^2, b = m2 l1 s2,
//     M = [[a + d + 2 b cos q2, d + b cos q2], [d + b cos q2, d]],
//     C = (-b sin q2 (2 q1' q2' + q2'^2), b sin q2 q1'^2).
//
// TwoLinkDynamics gives M, C and the kinetic energy in joint coordinates (for checks and
// analysis). The integrator of the eigen physics is RigidArm below: it steps the same arm as
// ODE models it, two rigid bodies held by hinge constraints, with ODE's own scheme.
#pragma once

#include "becca/arm/arm_params.hpp"

#include <Eigen/Core>

namespace becca::arm {

class TwoLinkDynamics {
 public:
  // Uses the inertial parameters of `params` (which it does not validate).
  explicit TwoLinkDynamics(const ArmParams& params);

  // M(q) for elbow angle q2 (rad), kg m^2.
  Eigen::Matrix2d mass_matrix(double elbow_angle) const;
  // C(q, q'), N m.
  Eigen::Vector2d velocity_torques(double elbow_angle, const Eigen::Vector2d& velocities) const;
  // 1/2 q'^T M q', J.
  double kinetic_energy(const Eigen::Vector2d& angles, const Eigen::Vector2d& velocities) const;

 private:
  double a_, b_, d_;  // the inertia constants of the header comment, kg m^2
};

// The arm as ODE sees it: two rigid bodies in the plane (upper arm, forearm), each with a
// position, a rotation and linear and angular velocities, held together by the shoulder and
// elbow hinges as velocity constraints with ODE's constraint stabilisation (ERP, CFM), the
// joint stops as ODE's hinge limits. step() is what ODE's dWorldStep computes for this
// system, written out for it: the same rows, right-hand sides and LCP, solved in closed form
// (the 4x4 hinge system by 2x2 blocks, the stop rows by their 1x1 or 2x2 Schur complement)
// instead of ODE's general machinery.
// The bodies' centres of mass may drift a few micrometres off the links as they do in ODE;
// that drift and its correction are part of ODE's trajectories, which this reproduces
// (docs/world.md, "Physics").
class RigidArm {
 public:
  explicit RigidArm(const ArmParams& params);

  // Bodies placed exactly on the links at joint angles q (rad), moving with joint rates u.
  void set(const Eigen::Vector2d& angles, const Eigen::Vector2d& velocities);
  // One time step with joint torques `torque` (N m).
  void step(const Eigen::Vector2d& torque);

  // Hinge angles (shoulder: upper arm from +x; elbow: forearm relative to it), rad, and rates.
  Eigen::Vector2d angles() const { return {angle_[0], angle_[1] - angle_[0]}; }
  Eigen::Vector2d velocities() const { return {w_[0], w_[1] - w_[0]}; }
  // Centres of mass of the bodies (upper arm 0, forearm 1), m.
  Eigen::Vector2d body_position(int body) const { return x_[body]; }
  // Of both bodies: 1/2 m v^2 + 1/2 I w^2, J.
  double kinetic_energy() const;

 private:
  double mass_[2], inertia_[2];
  double upper_com_, forearm_com_, upper_length_;
  Eigen::Vector2d shoulder_;
  double dt_, erp_rate_, cfm_;  // erp / dt (1/s); cfm / dt
  bool limits_;
  double lower_[2], upper_[2];
  double inv_mass_[2], inv_inertia_[2], inv_dt_;
  double shoulder_inv_a_, shoulder_inv_b_;  // the shoulder rows' inverse (step_between_stops)

  Eigen::Vector2d x_[2], v_[2];
  double w_[2];
  double angle_[2];     // absolute angles of the bodies, rad
  double cos_[2], sin_[2];

  void step_constrained(const Eigen::Vector2d& torque);
};

}  // namespace becca::arm
