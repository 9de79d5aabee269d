#include "becca/arm/arm_world.hpp"

#include "becca/arm/arm_dynamics.hpp"
#include "becca/arm/minimum_jerk.hpp"

#include <ode/ode.h>
#include <ode/threading_impl.h>

#include <algorithm>
#include <cmath>
#include <cstdarg>
#include <cstdio>
#include <limits>
#include <mutex>
#include <optional>
#include <random>
#include <string>
#include <utility>

namespace becca::arm {

namespace {

constexpr double kPi = 3.14159265358979323846;

// --- ODE initialisation and error handling -------------------------------------------------
// ODE's default error and debug handlers print and abort() the process, which would take a
// Python interpreter with it. Ours throw instead; ODE is C++ built with unwind tables, so the
// exception travels out through its frames to our caller. Messages (warnings) are recorded.
std::string format_ode_message(const char* kind, int errnum, const char* msg, va_list ap) {
  char buffer[512];
  std::vsnprintf(buffer, sizeof buffer, msg, ap);
  return std::string("ODE ") + kind + " " + std::to_string(errnum) + ": " + buffer;
}

[[noreturn]] void ode_error_handler(int errnum, const char* msg, va_list ap) {
  throw SimulationError(format_ode_message("error", errnum, msg, ap));
}

[[noreturn]] void ode_debug_handler(int errnum, const char* msg, va_list ap) {
  throw SimulationError(format_ode_message("internal check failed", errnum, msg, ap));
}

thread_local std::string last_ode_message;
void ode_message_handler(int errnum, const char* msg, va_list ap) {
  last_ode_message = format_ode_message("message", errnum, msg, ap);
}

void ensure_ode_initialised() {
  static std::once_flag once;
  std::call_once(once, [] {
    dSetErrorHandler(ode_error_handler);
    dSetDebugHandler(ode_debug_handler);
    dSetMessageHandler(ode_message_handler);
    if (!dInitODE2(0)) throw SimulationError("ODE: dInitODE2 failed");
  });
}

// --- ODE and threads -------------------------------------------------------------------------
// ODE keeps process-wide state that its step uses: without a threading implementation of its
// own, every world steps through one shared default job list (concurrent dWorldStep calls in
// two threads then corrupt it, with assertions and segfaults), and some data is
// per thread (dAllocateODEDataForThread). So each ODE world gets its own self-threaded
// implementation, every thread that touches ODE allocates its data once, and all ODE calls of
// all worlds are serialised by one process-wide mutex (ODE is the slow reference physics; the
// eigen physics calls no ODE and runs in parallel).
std::mutex& ode_mutex() {
  static std::mutex mutex;
  return mutex;
}

// Holds the process-wide ODE lock and makes sure this thread's ODE data exists.
class OdeLock {
 public:
  OdeLock() : lock_(ode_mutex()) {
    thread_local bool allocated = false;
    if (!allocated) {
      if (!dAllocateODEDataForThread(dAllocateMaskAll)) throw SimulationError("ODE: dAllocateODEDataForThread failed");
      allocated = true;
    }
  }

 private:
  std::lock_guard<std::mutex> lock_;
};

// --- Parameter validation ------------------------------------------------------------------
void require(bool ok, const std::string& name, const std::string& rule) {
  if (!ok) throw InvalidParameter(name + ": " + rule);
}

bool positive_finite(double v) { return std::isfinite(v) && v > 0.0; }

template <std::size_t N>
void require_increasing(const std::array<double, N>& edges, const std::string& name) {
  for (double e : edges) require(std::isfinite(e), name, "edges must be finite");
  for (std::size_t i = 1; i < N; ++i) require(edges[i] > edges[i - 1], name, "edges must be strictly increasing");
}

// Seeded uniform draws that are the same on every platform (std::uniform_real_distribution is
// implementation-defined): 53 random bits of a 64-bit Mersenne Twister into [0, 1).
double uniform01(std::mt19937_64& rng) { return static_cast<double>(rng() >> 11) * 0x1.0p-53; }

}  // namespace

const char* physics_name(Physics physics) {
  switch (physics) {
    case Physics::ode:
      return "ode";
    case Physics::eigen:
      return "eigen";
  }
  return "?";
}

Physics parse_physics(const std::string& name) {
  if (name == "ode") return Physics::ode;
  if (name == "eigen") return Physics::eigen;
  throw InvalidParameter("physics: expected 'ode' or 'eigen', got '" + name + "'");
}

void ArmParams::validate() const {
  require(physics == Physics::ode || physics == Physics::eigen, "physics", "must be ode or eigen");
  require(shoulder_position.allFinite(), "shoulder_position", "must be finite (m)");
  require(positive_finite(upper_arm_length), "upper_arm_length", "must be positive and finite (m)");
  require(positive_finite(forearm_length), "forearm_length", "must be positive and finite (m)");
  require(positive_finite(upper_arm_mass), "upper_arm_mass", "must be positive and finite (kg)");
  require(positive_finite(forearm_mass), "forearm_mass", "must be positive and finite (kg)");
  require(std::isfinite(upper_arm_com) && upper_arm_com >= 0.0 && upper_arm_com <= upper_arm_length,
          "upper_arm_com", "must lie on the segment, 0 <= upper_arm_com <= upper_arm_length (m)");
  require(std::isfinite(forearm_com) && forearm_com >= 0.0 && forearm_com <= forearm_length, "forearm_com",
          "must lie on the segment, 0 <= forearm_com <= forearm_length (m)");
  require(positive_finite(upper_arm_inertia), "upper_arm_inertia", "must be positive and finite (kg m^2)");
  require(positive_finite(forearm_inertia), "forearm_inertia", "must be positive and finite (kg m^2)");

  for (const auto& [range, name] : {std::pair{shoulder_range, "shoulder_range"}, std::pair{elbow_range, "elbow_range"}}) {
    require(std::isfinite(range.lower) && std::isfinite(range.upper), name, "must be finite (rad)");
    require(range.lower < range.upper, name, "lower must be less than upper (rad)");
    // ODE hinge stops only work within [-pi, pi].
    require(range.lower >= -kPi && range.upper <= kPi, name, "must lie within [-pi, pi] (rad)");
  }

  require(stiffness.allFinite(), "stiffness", "must be finite (N m/rad)");
  require(damping.allFinite(), "damping", "must be finite (N m s/rad)");

  for (std::size_t i = 0; i < step_sizes.size(); ++i)
    require(positive_finite(step_sizes[i]), "step_sizes", "each step size must be positive and finite (rad)");
  require(positive_finite(time_step) && time_step <= 0.1, "time_step", "must be in (0, 0.1] (s)");
  require(positive_finite(movement_time), "movement_time", "must be positive and finite (s)");
  require(movement_time / time_step <= 1e7, "movement_time", "needs more than 1e7 ODE steps; too long for time_step");
  require(movement_time / time_step >= 1.0 - 1e-9, "movement_time", "must be at least one time_step");
  require(std::isfinite(transition_time) && transition_time >= 0.0 && transition_time <= movement_time,
          "transition_time", "must be in [0, movement_time] (s)");

  require(rest_posture.allFinite(), "rest_posture", "must be finite (rad)");
  require(rest_posture.x() >= shoulder_range.lower && rest_posture.x() <= shoulder_range.upper, "rest_posture",
          "shoulder angle must lie within shoulder_range");
  require(rest_posture.y() >= elbow_range.lower && rest_posture.y() <= elbow_range.upper, "rest_posture",
          "elbow angle must lie within elbow_range");
  require(std::isfinite(posture_noise) && posture_noise >= 0.0, "posture_noise", "must be >= 0 and finite (rad)");

  require(positive_finite(reach_tolerance), "reach_tolerance", "must be positive and finite (m)");
  require_increasing(target_x_edges, "target_x_edges");
  require_increasing(target_y_edges, "target_y_edges");
  require_increasing(radial_error_edges, "radial_error_edges");
  require(radial_error_edges[0] == 0.0, "radial_error_edges", "first edge must be 0 (a distance)");
  require(radial_error_edges[1] == reach_tolerance, "radial_error_edges",
          "second edge must equal reach_tolerance, so that bin 0 is the reaching goal");
  require_increasing(velocity_edges, "velocity_edges");

  require(positive_finite(max_joint_speed), "max_joint_speed", "must be positive and finite (rad/s)");
  require(std::isfinite(constraint_erp) && constraint_erp >= 0.0 && constraint_erp <= 1.0, "constraint_erp",
          "must be in [0, 1]");
  require(std::isfinite(constraint_cfm) && constraint_cfm >= 0.0, "constraint_cfm", "must be >= 0 and finite");
  require(quick_step_iterations >= 1 && quick_step_iterations <= 10000, "quick_step_iterations", "must be in [1, 10000]");
}

ArmKinematics forward_kinematics(const ArmParams& p, const Eigen::Vector2d& q) {
  const Eigen::Vector2d u1(std::cos(q.x()), std::sin(q.x()));
  const Eigen::Vector2d u2(std::cos(q.x() + q.y()), std::sin(q.x() + q.y()));
  ArmKinematics k;
  k.elbow = p.shoulder_position + p.upper_arm_length * u1;
  k.hand = k.elbow + p.forearm_length * u2;
  k.upper_arm_com = p.shoulder_position + p.upper_arm_com * u1;
  k.forearm_com = k.elbow + p.forearm_com * u2;
  return k;
}

// --- The simulation ------------------------------------------------------------------------
struct ArmWorld::Impl {
  ArmParams params;
  SensorLayout layout;
  ReachingTask task;
  std::uint64_t seed;
  StepInfo info;
  ArmState last_state;

  // eigen physics: the two bodies as ODE steps them, without ODE.
  RigidArm rigid;

  // ode physics.
  bool use_ode;
  dThreadingImplementationID threading = nullptr;
  bool threading_dirty = false;  // an ODE error left a step unfinished
  dWorldID world = nullptr;
  dBodyID upper_arm = nullptr;
  dBodyID forearm = nullptr;
  dJointID shoulder = nullptr;
  dJointID elbow = nullptr;

  Eigen::Vector2d equilibrium{0.0, 0.0};
  // Last joint angles, to unwrap ODE's hinge angles (which it reports within [-pi, pi]).
  Eigen::Vector2d unwrapped{0.0, 0.0};
  std::size_t steps_per_movement = 0;
  bool broken = false;  // set after a SimulationError until reset()
  // The calls since the last reset (for copies); history_failed: one of them threw part-way.
  ArmHistory history;
  bool history_failed = false;

  Impl(std::uint64_t seed_, const ArmParams& p)
      : params((p.validate(), p)),
        layout(params),
        task(subtask_a(), params.reach_tolerance),
        seed(seed_),
        rigid(params),
        use_ode(params.physics == Physics::ode) {
    if (use_ode) ensure_ode_initialised();
    steps_per_movement = static_cast<std::size_t>(std::llround(params.movement_time / params.time_step));
  }
  ~Impl() {
    if (!world) return;
    try {
      OdeLock lock;
      destroy();
    } catch (...) {  // destructors must not throw; ODE's memory is then leaked, not corrupted
    }
  }

  // Caller holds the OdeLock.
  void destroy() {
    if (world) {
      dWorldSetStepThreadingImplementation(world, nullptr, nullptr);
      dWorldDestroy(world);  // destroys its bodies and joints too
    }
    // After an ODE error inside a step its job list is left mid-step; freeing it would trip an
    // ODE check inside an ODE destructor (std::terminate). That implementation is leaked.
    if (threading && !threading_dirty) dThreadingFreeImplementation(threading);
    threading_dirty = false;
    world = nullptr;
    threading = nullptr;
    upper_arm = forearm = nullptr;
    shoulder = elbow = nullptr;
  }

  // A fresh ODE world (so no solver state - e.g. dWorldQuickStep's warm start - carries over a
  // reset). Bodies are built at zero joint angles, where ODE takes the hinge angles' zero.
  // Caller holds the OdeLock.
  void build() {
    destroy();
    world = dWorldCreate();
    threading = dThreadingAllocateSelfThreadedImplementation();
    if (!threading) throw SimulationError("ODE: dThreadingAllocateSelfThreadedImplementation failed");
    dWorldSetStepThreadingImplementation(world, dThreadingImplementationGetFunctions(threading), threading);
    // Horizontal plane, arm supported (as on a manipulandum): no gravity in the plane.
    dWorldSetGravity(world, 0, 0, 0);
    dWorldSetERP(world, params.constraint_erp);
    dWorldSetCFM(world, params.constraint_cfm);
    dWorldSetAutoDisableFlag(world, 0);
    dWorldSetQuickStepNumIterations(world, params.quick_step_iterations);

    const auto make_body = [&](double mass, double inertia, double x) {
      dBodyID b = dBodyCreate(world);
      dMass m;
      // Izz is the given inertia (vertical axis). The hinges remove the other rotations, so Ixx
      // (along the segment) and Iyy only need to be a valid inertia: a slender rod's values.
      dMassSetParameters(&m, mass, 0, 0, 0, 0.01 * inertia, inertia, inertia, 0, 0, 0);
      dBodySetMass(b, &m);
      dBodySetPosition(b, x, 0, 0);
      dBodySetLinearDamping(b, 0);
      dBodySetAngularDamping(b, 0);
      dBodySetMaxAngularSpeed(b, dInfinity);
      return b;
    };
    const double sx = params.shoulder_position.x();
    const double sy = params.shoulder_position.y();
    const double ex = sx + params.upper_arm_length;
    upper_arm = make_body(params.upper_arm_mass, params.upper_arm_inertia, sx + params.upper_arm_com);
    forearm = make_body(params.forearm_mass, params.forearm_inertia, ex + params.forearm_com);
    dBodySetPosition(upper_arm, sx + params.upper_arm_com, sy, 0);
    dBodySetPosition(forearm, ex + params.forearm_com, sy, 0);

    shoulder = dJointCreateHinge(world, nullptr);
    dJointAttach(shoulder, upper_arm, nullptr);  // to the static torso
    dJointSetHingeAnchor(shoulder, sx, sy, 0);
    dJointSetHingeAxis(shoulder, 0, 0, 1);  // + = counter-clockwise from above = flexion
    elbow = dJointCreateHinge(world, nullptr);
    dJointAttach(elbow, forearm, upper_arm);  // angle of the forearm relative to the upper arm
    dJointSetHingeAnchor(elbow, ex, sy, 0);
    dJointSetHingeAxis(elbow, 0, 0, 1);
    if (params.joint_limits_enabled) {
      // Inelastic stops (bounce 0), ODE's default stop ERP/CFM (= the world's).
      dJointSetHingeParam(shoulder, dParamLoStop, params.shoulder_range.lower);
      dJointSetHingeParam(shoulder, dParamHiStop, params.shoulder_range.upper);
      dJointSetHingeParam(elbow, dParamLoStop, params.elbow_range.lower);
      dJointSetHingeParam(elbow, dParamHiStop, params.elbow_range.upper);
    }
  }

  void set_joint_state(const Eigen::Vector2d& q, const Eigen::Vector2d& dq, const Eigen::Vector2d& eq) {
    if (!use_ode) {
      rigid.set(q, dq);
      unwrapped = q;
      equilibrium = eq;
      return;
    }
    OdeLock lock;
    const ArmKinematics k = forward_kinematics(params, q);
    dMatrix3 r;
    dRFromAxisAndAngle(r, 0, 0, 1, q.x());
    dBodySetRotation(upper_arm, r);
    dRFromAxisAndAngle(r, 0, 0, 1, q.x() + q.y());
    dBodySetRotation(forearm, r);
    dBodySetPosition(upper_arm, k.upper_arm_com.x(), k.upper_arm_com.y(), 0);
    dBodySetPosition(forearm, k.forearm_com.x(), k.forearm_com.y(), 0);
    // Velocities of the rigid links: v = omega x r, omega along +z.
    const auto cross_z = [](double w, const Eigen::Vector2d& r) { return Eigen::Vector2d(-w * r.y(), w * r.x()); };
    const double w1 = dq.x();
    const double w2 = dq.x() + dq.y();
    const Eigen::Vector2d v1 = cross_z(w1, k.upper_arm_com - params.shoulder_position);
    const Eigen::Vector2d v_elbow = cross_z(w1, k.elbow - params.shoulder_position);
    const Eigen::Vector2d v2 = v_elbow + cross_z(w2, k.forearm_com - k.elbow);
    dBodySetLinearVel(upper_arm, v1.x(), v1.y(), 0);
    dBodySetLinearVel(forearm, v2.x(), v2.y(), 0);
    dBodySetAngularVel(upper_arm, 0, 0, w1);
    dBodySetAngularVel(forearm, 0, 0, w2);
    unwrapped = q;
    equilibrium = eq;
  }

  Eigen::Vector2d read_angles() {
    if (!use_ode) return rigid.angles();
    const Eigen::Vector2d raw(dJointGetHingeAngle(shoulder), dJointGetHingeAngle(elbow));
    for (int j = 0; j < 2; ++j) {
      // Continue from the last angle by the shortest way round.
      const double d = std::remainder(raw[j] - unwrapped[j], 2.0 * kPi);
      unwrapped[j] += d;
    }
    return unwrapped;
  }

  Eigen::Vector2d read_velocities() const {
    if (!use_ode) return rigid.velocities();
    return Eigen::Vector2d(dJointGetHingeAngleRate(shoulder), dJointGetHingeAngleRate(elbow));
  }

  void check(const Eigen::Vector2d& q, const Eigen::Vector2d& dq) {
    if (!q.allFinite() || !dq.allFinite()) {
      broken = true;
      throw SimulationError("arm simulation blew up: a joint angle or velocity is not finite; reset() the world "
                            "(parameters: check stiffness, damping and time_step)");
    }
    if (dq.cwiseAbs().maxCoeff() > params.max_joint_speed) {
      broken = true;
      throw SimulationError("arm simulation blew up: joint speed " + std::to_string(dq.cwiseAbs().maxCoeff()) +
                            " rad/s exceeds max_joint_speed " + std::to_string(params.max_joint_speed) +
                            " rad/s; reset() the world (check stiffness, damping and time_step)");
    }
  }

  // One physics step with the equilibrium-point torques for equilibrium `eq`. With ODE the
  // caller holds the OdeLock.
  void physics_step(const Eigen::Vector2d& eq) {
    const Eigen::Vector2d q = read_angles();
    const Eigen::Vector2d dq = read_velocities();
    check(q, dq);
    const Eigen::Vector2d torque = params.stiffness * (eq - q) - params.damping * dq;
    if (!use_ode) {
      rigid.step(torque);
      return;
    }
    dJointAddHingeTorque(shoulder, torque.x());
    dJointAddHingeTorque(elbow, torque.y());
    try {
      if (params.use_quick_step)
        dWorldQuickStep(world, params.time_step);
      else
        dWorldStep(world, params.time_step);
    } catch (...) {
      broken = true;
      threading_dirty = true;
      throw;
    }
  }

  void require_usable() const {
    if (broken) throw SimulationError("the arm simulation failed earlier; call reset() before stepping again");
  }

  ArmState sense(const CommandBits& command) {
    const Eigen::Vector2d q = read_angles();
    const Eigen::Vector2d dq = read_velocities();
    check(q, dq);
    const ArmKinematics k = forward_kinematics(params, q);
    const Eigen::Vector2d error = task.target() - k.hand;
    SensorReading r;
    r.command = command;
    r.target = task.target();
    r.radial_error = error.norm();
    double angle = std::atan2(error.y(), error.x());
    if (angle < 0.0) angle += 2.0 * kPi;
    if (angle >= 2.0 * kPi) angle = 0.0;  // -0 and rounding
    r.angular_error = angle;
    r.joint_angles = q;
    r.joint_velocities = dq;

    info.hand = k.hand;
    info.elbow = k.elbow;
    info.joint_angles = q;
    info.joint_velocities = dq;
    info.equilibrium = equilibrium;
    info.target = task.target();
    info.target_index = task.target_index();
    info.distance = r.radial_error;
    info.reached = task.within(k.hand);
    return layout.encode(r);
  }

  ArmState reset(std::uint64_t s) {
    history = ArmHistory{};
    history.seed = s;
    history_failed = false;
    try {
      return reset_impl(s);
    } catch (...) {
      history_failed = true;
      throw;
    }
  }

  ArmState reset_impl(std::uint64_t s) {
    std::mt19937_64 rng(s);
    Eigen::Vector2d q = params.rest_posture;
    for (int j = 0; j < 2; ++j) q[j] += params.posture_noise * (2.0 * uniform01(rng) - 1.0);
    q.x() = std::clamp(q.x(), params.shoulder_range.lower, params.shoulder_range.upper);
    q.y() = std::clamp(q.y(), params.elbow_range.lower, params.elbow_range.upper);
    if (use_ode) {
      OdeLock lock;
      build();
    }
    set_joint_state(q, Eigen::Vector2d::Zero(), q);
    task.restart();
    broken = false;
    info = StepInfo{};
    last_state = sense(CommandBits{});
    return last_state;
  }

  Eigen::Vector2d command_increment(const CommandBits& c) const {
    Eigen::Vector2d d(0.0, 0.0);
    for (std::size_t i = 0; i < 4; ++i) {
      const double size = params.step_sizes[i];
      if (c[i]) d.x() += size;       // shoulder flexion
      if (c[4 + i]) d.x() -= size;   // shoulder extension
      if (c[8 + i]) d.y() += size;   // elbow flexion
      if (c[12 + i]) d.y() -= size;  // elbow extension
    }
    return d;
  }

  ArmState step(const CommandBits& command) {
    require_usable();
    ArmState state;
    try {
      state = step_impl(command);
    } catch (...) {
      history_failed = true;
      throw;
    }
    std::uint16_t packed = 0;
    for (std::size_t i = 0; i < kCommandBits; ++i)
      if (command[i]) packed = static_cast<std::uint16_t>(packed | (1u << i));
    history.commands.push_back(packed);
    return state;
  }

  ArmState step_impl(const CommandBits& command) {
    const Eigen::Vector2d start = equilibrium;
    Eigen::Vector2d end = start + command_increment(command);
    if (params.joint_limits_enabled) {
      // An equilibrium beyond a stop would press the arm into it; further commands in that
      // direction would then change nothing the arm can sense.
      end.x() = std::clamp(end.x(), params.shoulder_range.lower, params.shoulder_range.upper);
      end.y() = std::clamp(end.y(), params.elbow_range.lower, params.elbow_range.upper);
    }
    const Eigen::Vector2d delta = end - start;
    std::optional<OdeLock> lock;
    if (use_ode) lock.emplace();
    for (std::size_t i = 0; i < steps_per_movement; ++i) {
      const double t = static_cast<double>(i) * params.time_step;
      const double fraction = params.transition_time > 0.0 ? minimum_jerk_fraction(t, params.transition_time) : 1.0;
      physics_step(start + fraction * delta);
    }
    lock.reset();
    equilibrium = end;
    const ArmState state = sense(command);
    ++info.iteration;
    if (info.reached) task.advance();
    last_state = state;
    return state;
  }
};

ArmWorld::ArmWorld(std::uint64_t seed, const ArmParams& params) : impl_(std::make_unique<Impl>(seed, params)) {
  impl_->reset(seed);
}
ArmWorld::~ArmWorld() = default;
ArmWorld::ArmWorld(ArmWorld&&) noexcept = default;
ArmWorld& ArmWorld::operator=(ArmWorld&&) noexcept = default;

const ArmParams& ArmWorld::params() const { return impl_->params; }
const SensorLayout& ArmWorld::layout() const { return impl_->layout; }
const StepInfo& ArmWorld::info() const { return impl_->info; }
const ArmState& ArmWorld::state() const { return impl_->last_state; }
const ReachingTask& ArmWorld::task() const { return impl_->task; }

ArmState ArmWorld::reset() { return impl_->reset(impl_->seed); }
ArmState ArmWorld::reset(std::uint64_t seed) {
  impl_->seed = seed;
  return impl_->reset(seed);
}

ArmState ArmWorld::step(const CommandBits& command) { return impl_->step(command); }

ArmState ArmWorld::step(const ArmState& command) {
  const ArmState outside = command & ~command_mask();
  if (outside.any()) {
    std::size_t first = 0;
    while (!outside[first]) ++first;
    throw std::invalid_argument("command: only the 16 command bits (0-15) may be set; bit " + std::to_string(first) +
                                " is set");
  }
  CommandBits bits;
  for (std::size_t i = 0; i < kCommandBits; ++i) bits[i] = command[i];
  return impl_->step(bits);
}

void ArmWorld::set_task(const Targets& targets) {
  impl_->task = ReachingTask(targets, impl_->params.reach_tolerance);
  ArmEvent e;
  e.kind = ArmEvent::Kind::set_task;
  e.at = impl_->history.commands.size();
  e.targets = targets;
  impl_->history.events.push_back(std::move(e));
}

ArmState ArmWorld::sense(const CommandBits& command) const {
  // sense() refreshes info; keep the caller's view of the last step intact.
  const StepInfo saved = impl_->info;
  const ArmState s = impl_->sense(command);
  impl_->info = saved;
  return s;
}

void ArmWorld::set_joint_state(const Eigen::Vector2d& angles, const Eigen::Vector2d& velocities,
                               const Eigen::Vector2d& equilibrium) {
  if (!angles.allFinite() || !velocities.allFinite() || !equilibrium.allFinite())
    throw std::invalid_argument("set_joint_state: angles, velocities and equilibrium must be finite");
  const ArmParams& p = impl_->params;
  if (p.joint_limits_enabled) {
    const bool inside = angles.x() >= p.shoulder_range.lower && angles.x() <= p.shoulder_range.upper &&
                        angles.y() >= p.elbow_range.lower && angles.y() <= p.elbow_range.upper;
    if (!inside) throw std::invalid_argument("set_joint_state: angles must lie within the joint ranges");
  }
  try {
    impl_->set_joint_state(angles, velocities, equilibrium);
  } catch (...) {
    impl_->history_failed = true;
    throw;
  }
  impl_->broken = false;
  ArmEvent e;
  e.kind = ArmEvent::Kind::set_joint_state;
  e.at = impl_->history.commands.size();
  e.angles = angles;
  e.velocities = velocities;
  e.equilibrium = equilibrium;
  impl_->history.events.push_back(std::move(e));
}

void ArmWorld::simulate_steps(std::size_t n) {
  impl_->require_usable();
  if (n > kMaxSimulateSteps)
    throw std::invalid_argument("simulate_steps: n = " + std::to_string(n) + " is above the limit of " +
                                std::to_string(kMaxSimulateSteps) + " physics steps per call");
  std::optional<OdeLock> lock;
  if (impl_->use_ode) lock.emplace();
  try {
    for (std::size_t i = 0; i < n; ++i) impl_->physics_step(impl_->equilibrium);
  } catch (...) {
    impl_->history_failed = true;
    throw;
  }
  ArmEvent e;
  e.kind = ArmEvent::Kind::simulate_steps;
  e.at = impl_->history.commands.size();
  e.steps = n;
  impl_->history.events.push_back(std::move(e));
}

Eigen::Vector2d ArmWorld::joint_angles() const { return impl_->read_angles(); }
Eigen::Vector2d ArmWorld::joint_velocities() const { return impl_->read_velocities(); }
Eigen::Vector2d ArmWorld::equilibrium() const { return impl_->equilibrium; }

double ArmWorld::kinetic_energy() const {
  if (!impl_->use_ode) return impl_->rigid.kinetic_energy();
  double energy = 0.0;
  for (dBodyID b : {impl_->upper_arm, impl_->forearm}) {
    const dReal* v = dBodyGetLinearVel(b);
    const dReal* w = dBodyGetAngularVel(b);
    dMass m;
    dBodyGetMass(b, &m);
    // Inertia in the world frame: R I R^T; the bodies only turn about z, so only Izz acts, but
    // the full form keeps this honest if ODE lets any other rotation creep in.
    const dReal* r = dBodyGetRotation(b);
    Eigen::Matrix3d rot, inertia;
    for (int i = 0; i < 3; ++i)
      for (int j = 0; j < 3; ++j) {
        rot(i, j) = r[4 * i + j];
        inertia(i, j) = m.I[4 * i + j];
      }
    const Eigen::Vector3d omega(w[0], w[1], w[2]);
    const Eigen::Vector3d vel(v[0], v[1], v[2]);
    energy += 0.5 * m.mass * vel.squaredNorm() + 0.5 * omega.dot(rot * inertia * rot.transpose() * omega);
  }
  return energy;
}

Eigen::Vector2d ArmWorld::upper_arm_body_position() const {
  if (!impl_->use_ode) return impl_->rigid.body_position(0);
  const dReal* p = dBodyGetPosition(impl_->upper_arm);
  return {p[0], p[1]};
}

Eigen::Vector2d ArmWorld::forearm_body_position() const {
  if (!impl_->use_ode) return impl_->rigid.body_position(1);
  const dReal* p = dBodyGetPosition(impl_->forearm);
  return {p[0], p[1]};
}

Eigen::Vector2d ArmWorld::command_increment(const CommandBits& command) const {
  return impl_->command_increment(command);
}

ArmHistory ArmWorld::history() const {
  if (impl_->history_failed)
    throw SimulationError("this world's simulation failed since its last reset(); it cannot be copied or pickled "
                          "(a failed movement stops part-way) - reset() it first");
  return impl_->history;
}

ArmWorld ArmWorld::replay(const ArmParams& params, const ArmHistory& history) {
  std::size_t previous = 0;
  for (const ArmEvent& e : history.events) {
    if (e.at < previous || e.at > history.commands.size())
      throw std::invalid_argument("history: event positions must be non-decreasing and at most the number of steps");
    previous = e.at;
    if (e.kind != ArmEvent::Kind::set_task && e.kind != ArmEvent::Kind::set_joint_state &&
        e.kind != ArmEvent::Kind::simulate_steps)
      throw std::invalid_argument("history: unknown event kind");
  }
  ArmWorld world(history.seed, params);
  std::size_t next = 0;
  const auto apply_events_at = [&](std::size_t i) {
    for (; next < history.events.size() && history.events[next].at == i; ++next) {
      const ArmEvent& e = history.events[next];
      switch (e.kind) {
        case ArmEvent::Kind::set_task:
          world.set_task(e.targets);
          break;
        case ArmEvent::Kind::set_joint_state:
          world.set_joint_state(e.angles, e.velocities, e.equilibrium);
          break;
        case ArmEvent::Kind::simulate_steps:
          world.simulate_steps(e.steps);
          break;
      }
    }
  };
  for (std::size_t i = 0; i < history.commands.size(); ++i) {
    apply_events_at(i);
    CommandBits bits;
    for (std::size_t b = 0; b < kCommandBits; ++b) bits[b] = ((history.commands[i] >> b) & 1u) != 0;
    world.step(bits);
  }
  apply_events_at(history.commands.size());
  return world;
}

}  // namespace becca::arm
