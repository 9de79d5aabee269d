"""The two physics of the arm World from Python: eigen (default) reproduces ODE (the reference)."""

import numpy as np
import pytest

import becca_cpp as bc


def test_the_default_physics_is_eigen_and_ode_stays_available():
    assert bc.ArmWorld().physics == "eigen" and bc.ArmParams().physics == "eigen"
    assert bc.ArmWorld(physics="ode").physics == "ode"
    assert bc.ArmWorld(params=bc.ArmParams(physics="ode")).physics == "ode"


def test_eigen_gives_odes_states_and_hand_positions_on_random_movements():
    ode, eigen = bc.ArmWorld(seed=5, physics="ode"), bc.ArmWorld(seed=5, physics="eigen")
    rng = np.random.default_rng(5)
    identical = 0
    for _ in range(300):
        command = rng.integers(0, 2, size=16).astype(bool)
        identical += np.array_equal(ode.step(command), eigen.step(command))
        np.testing.assert_allclose(eigen.info["joint_angles"], ode.info["joint_angles"], rtol=0, atol=1e-9)
        np.testing.assert_allclose(eigen.info["hand"], ode.info["hand"], rtol=0, atol=1e-9)
    assert identical >= 0.995 * 300


@pytest.mark.parametrize("physics", ["ode", "eigen"])
def test_free_motion_keeps_the_bodies_kinetic_energy(physics):
    world = bc.ArmWorld(physics=physics, stiffness=np.zeros((2, 2)), damping=np.zeros((2, 2)),
                        joint_limits_enabled=False)
    world.set_joint_state((0.5, 1.2), (2.0, -3.0))
    start = world.kinetic_energy()
    energies = []
    for _ in range(100):
        world.simulate_steps(20)
        energies.append(world.kinetic_energy())
    assert max(abs(np.array(energies) / start - 1.0)) < 1e-4  # measured 8.3e-5 for both
