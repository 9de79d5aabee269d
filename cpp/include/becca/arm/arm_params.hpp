// Parameters of the simulated arm World (docs/world.md lists every one with unit, default and
// source). Plain data: change any field, then ArmWorld validates the whole set before anything
// reaches ODE (ODE aborts the process on, e.g., a non-positive mass).
#pragma once

#include <Eigen/Core>

#include <array>
#include <stdexcept>
#include <string>

namespace becca::arm {

// A parameter set that cannot be simulated; the message names the parameter. Python sees it as
// ValueError.
class InvalidParameter : public std::invalid_argument {
 public:
  using std::invalid_argument::invalid_argument;
};

// Joint range [lower, upper] in rad.
struct JointRange {
  double lower;
  double upper;
};

constexpr double kDegree = 3.14159265358979323846 / 180.0;

// How the arm's dynamics are integrated (docs/world.md, "Physics").
//  - ode:   ODE 0.16's dWorldStep on two rigid bodies joined by hinges (the reference).
//  - eigen: RigidArm (becca/arm/arm_dynamics.hpp): the same two bodies, hinge rows, stop rows and
//           ERP/CFM as ODE's dWorldStep, solved in closed form with Eigen; no ODE call at all.
enum class Physics { ode, eigen };

// "ode" / "eigen"; parse_physics throws InvalidParameter for any other name.
const char* physics_name(Physics physics);
Physics parse_physics(const std::string& name);

struct ArmParams {
  // --- Integration ---------------------------------------------------------------------------
  // ode is the reference; eigen (the default) reproduces its trajectories to rounding, about 20
  // times faster (docs/world.md, "Physics", has the validation; docs/benchmarks.md the speed).
  Physics physics = Physics::eigen;

  // --- Body frame and segments -------------------------------------------------------------
  // Origin at the sternum, x to the subject's right, y straight ahead; metres. The right
  // shoulder joint centre: 17 cm lateral (about half the biacromial breadth of an adult, less
  // the acromion-to-joint-centre offset) and 5 cm behind the sternum (the glenohumeral joint
  // lies posterior to the sternal notch). Chosen, not taken from one source; the 5 cm also keeps
  // the near targets (15 cm ahead of the sternum) inside the elbow's range (docs/world.md).
  Eigen::Vector2d shoulder_position{0.17, -0.05};

  // Shadmehr & Mussa-Ivaldi 1994 (J. Neurosci. 14(5):3208), Table/appendix: l1, l2, m1, m2,
  // s1, s2 (centre of mass from the proximal joint) and I1, I2 (about the centre of mass).
  double upper_arm_length = 0.33;    // m
  double forearm_length = 0.34;      // m, forearm + hand, to the hand centre
  double upper_arm_mass = 1.93;      // kg
  double forearm_mass = 1.52;        // kg
  double upper_arm_com = 0.165;      // m from the shoulder
  double forearm_com = 0.19;         // m from the elbow
  double upper_arm_inertia = 0.0141; // kg m^2 about the COM, vertical axis
  double forearm_inertia = 0.0188;   // kg m^2 about the COM, vertical axis

  // --- Joint ranges (hinge stops) ------------------------------------------------------------
  // Shoulder angle: upper arm from the +x axis (0 = arm straight out to the right, 90 deg =
  // straight ahead), counter-clockwise seen from above = horizontal flexion. Elbow angle:
  // forearm relative to the upper arm, 0 = straight, + = flexion. Widths 110 deg and 130 deg
  // make the paper's bin counts (11/55 shoulder, 13/65 elbow) exactly 10 deg coarse and 2 deg
  // fine bins. The elbow's 150 deg is the usual clinical flexion limit (AAOS, about 150 deg);
  // the shoulder window covers every posture the four targets need.
  JointRange shoulder_range{-20.0 * kDegree, 90.0 * kDegree};
  JointRange elbow_range{20.0 * kDegree, 150.0 * kDegree};
  bool joint_limits_enabled = true;  // false only for tests (e.g. the free-motion energy test)

  // --- Equilibrium-point control (Shadmehr & Mussa-Ivaldi 1994) ------------------------------
  // torque = stiffness * (equilibrium - angles) - damping * velocities
  Eigen::Matrix2d stiffness = (Eigen::Matrix2d() << 15.0, 6.0, 6.0, 16.0).finished();  // N m/rad
  Eigen::Matrix2d damping = (Eigen::Matrix2d() << 2.3, 0.9, 0.9, 2.4).finished();      // N m s/rad

  // --- Commands and timing -------------------------------------------------------------------
  // Equilibrium step of each command bit, same for both joints and both directions, rad:
  // 2.5, 5, 10, 20 deg. Binary weights: one movement can move an equilibrium by any multiple of
  // 2.5 deg up to 37.5 deg. Chosen (the paper does not give them); 2.5 deg is near the 2 deg
  // fine position bin.
  std::array<double, 4> step_sizes{2.5 * kDegree, 5.0 * kDegree, 10.0 * kDegree, 20.0 * kDegree};
  // One BECCA iteration is one movement of this simulated duration, s. The equilibrium moves by
  // a minimum-jerk profile (Flash & Hogan 1985) over the first transition_time of it and then
  // holds. Chosen (docs/world.md, "Movement time", has the measurements): after a 20 deg step
  // of both joints the arm is within about 4 deg of the equilibrium when sensed, and a
  // movement costs 400 ODE steps (the 1,500 movements/s target).
  double movement_time = 0.4;     // s
  double transition_time = 0.15;  // s, <= movement_time
  double time_step = 0.001;      // s, the ODE step (dWorldStep)

  // --- Initial posture (the only randomness) -------------------------------------------------
  // reset() draws each joint angle uniformly within +-posture_noise of the rest posture, with
  // zero velocity and the equilibrium at the posture. Rest: shoulder 45 deg, elbow 90 deg, hand
  // about 42 cm ahead of the sternum, between the targets. Chosen.
  Eigen::Vector2d rest_posture{45.0 * kDegree, 90.0 * kDegree};  // rad
  double posture_noise = 5.0 * kDegree;                          // rad, half-width

  // --- Task and vision -----------------------------------------------------------------------
  double reach_tolerance = 0.04;  // m, paper II.D: "within 4 cm"
  // Bin edges, n+1 values each for n bins, increasing. Bin i is [edges[i], edges[i+1]); values
  // outside [edges[0], edges[n]) fall into the first or last bin. Chosen so no target of
  // subtasks A and B lies on an edge.
  std::array<double, 11> target_x_edges{-0.225, -0.175, -0.125, -0.075, -0.025, 0.025,
                                        0.075,  0.125,  0.175,  0.225,  0.275};  // m
  std::array<double, 11> target_y_edges{0.0,  0.06, 0.12, 0.18, 0.24, 0.30,
                                        0.36, 0.42, 0.48, 0.54, 0.60};  // m
  // Hand-to-target distance. radial_error_edges[1] must equal reach_tolerance: bin 0 is the goal.
  std::array<double, 11> radial_error_edges{0.0,  0.04, 0.08, 0.12, 0.16, 0.20,
                                            0.25, 0.30, 0.40, 0.50, 0.60};  // m
  // Joint velocities at the end of the movement (6 bins), rad/s.
  std::array<double, 7> velocity_edges{-2.0, -1.0, -0.25, 0.0, 0.25, 1.0, 2.0};

  // --- Numerical safety ----------------------------------------------------------------------
  // A joint faster than this (or a NaN anywhere) means the simulation blew up: SimulationError.
  // A human elbow peaks near 10-20 rad/s in fast throws; 100 rad/s is not physiological.
  double max_joint_speed = 100.0;  // rad/s
  // ODE world constraint parameters (ODE manual: ERP in [0,1], CFM >= 0). ODE's defaults for
  // double precision; the energy test in tests/cpp/test_arm_world.cpp documents their effect.
  double constraint_erp = 0.2;
  double constraint_cfm = 1e-10;
  bool use_quick_step = false;  // dWorldQuickStep instead of dWorldStep (benchmark option)
  int quick_step_iterations = 20;

  // Throws InvalidParameter naming the first offending parameter.
  void validate() const;
};

}  // namespace becca::arm
