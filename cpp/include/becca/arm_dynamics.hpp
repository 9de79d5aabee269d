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
// The integrator reproduces what ODE's dWorldStep computes for the same arm built from two
// rigid bodies and two hinges (arm_world.cpp), so that the two physics give the same
// trajectories (docs/world.md, "Physics", has the validation):
//  - first-order semi-implicit (symplectic) Euler: the torques and C are taken at the start of
//    the step, the velocities are updated first, the angles then move with the new velocities;
//  - each body's rotation advances as ODE's quaternion update does (q += h/2 w q, normalised),
//    that is by 2 atan(h w / 2) instead of h w;
//  - a joint stop is ODE's hinge limit: when a joint is at or beyond a stop at the start of a
//    step, a one-sided velocity constraint asks for the joint rate erp (stop - angle) / h (back
//    towards the range, bounce 0) with constraint force mixing cfm, solved as ODE's LCP is, but
//    in joint space (for two stops at once, the 2x2 LCP by enumeration).
#pragma once

#include "becca/arm_params.hpp"

#include <Eigen/Core>

namespace becca::arm {

class TwoLinkDynamics {
 public:
  // Uses the inertial parameters, the joint ranges (if joint_limits_enabled), the time step
  // and the constraint ERP/CFM of `params` (which it does not validate).
  explicit TwoLinkDynamics(const ArmParams& params);

  // M(q) for elbow angle q2 (rad), kg m^2.
  Eigen::Matrix2d mass_matrix(double elbow_angle) const;
  // C(q, q'), N m.
  Eigen::Vector2d velocity_torques(double elbow_angle, const Eigen::Vector2d& velocities) const;
  // 1/2 q'^T M q', J.
  double kinetic_energy(const Eigen::Vector2d& angles, const Eigen::Vector2d& velocities) const;

  // Advances angles (rad) and velocities (rad/s) by one time step with the joint torques
  // `torque` (N m) held over it. momentum = M(angles) velocities (kg m^2/s) is carried from
  // step to step (set it with momentum_of when the state is set); step() updates all three.
  void step(Eigen::Vector2d& angles, Eigen::Vector2d& velocities, Eigen::Vector2d& momentum,
            const Eigen::Vector2d& torque) const;
  Eigen::Vector2d momentum_of(const Eigen::Vector2d& angles, const Eigen::Vector2d& velocities) const {
    return mass_matrix(angles.y()) * velocities;
  }

 private:
  double a_, b_, d_;  // the inertia constants of the header comment, kg m^2
  double dt_;
  bool limits_;
  double lower_[2], upper_[2];
  double stop_rate_;  // erp / dt, 1/s
  double cfm_;        // cfm / dt, as ODE scales it
};

}  // namespace becca::arm
