"""becca_cpp.arm: the arm's Python side, its geometry taken from the C++ world."""

import numpy as np
import pytest

import becca_cpp as bc
from becca_cpp import arm
from becca_cpp._core import arm_command_increments, arm_forward_kinematics, arm_hand_positions


def test_command_increments_are_the_worlds_own_equilibrium_moves():
    world = bc.ArmWorld(seed=0)
    kin = arm.arm_kinematics(world)
    mid = [(r.lower + r.upper) / 2 for r in (world.params.shoulder_range, world.params.elbow_range)]
    for bit in np.flatnonzero(world.command_mask):
        world.set_joint_state(mid, [0.0, 0.0], mid)
        command = np.zeros(world.n_bits, dtype=bool)
        command[bit] = True
        world.step(command)
        moved = np.asarray(world.info["equilibrium"]) - mid
        np.testing.assert_allclose(kin.command_delta(command), moved, atol=1e-12)
    assert np.count_nonzero(kin.bit_increment) == 16  # one joint per command bit


def test_hand_positions_match_the_bound_forward_kinematics_and_broadcast():
    world = bc.ArmWorld(seed=0)
    kin = arm.ArmKinematics(world)
    shoulder, elbow = np.linspace(-0.5, 1.5, 7)[:, None], np.linspace(0.1, 2.0, 5)[None, :]
    hand = kin.hand(shoulder, elbow)
    assert hand.shape == (2, 7, 5)
    k = arm_forward_kinematics(world.params, [shoulder[3, 0], elbow[0, 2]])
    np.testing.assert_array_equal(hand[:, 3, 2], k["hand"])
    for solution in kin.inverse((0.0, 0.45)):
        np.testing.assert_allclose(kin.hand(*solution), (0.0, 0.45), atol=1e-12)


def test_bad_input_is_a_clear_error():
    params = bc.ArmParams()
    with pytest.raises(ValueError, match="shoulder, elbow"):
        arm_hand_positions(params, np.zeros(3), np.zeros(4))
    with pytest.raises(TypeError):
        arm_hand_positions("not params", np.zeros(3), np.zeros(3))
    with pytest.raises(TypeError):
        arm_command_increments(None)


def test_moved_names_fail_naming_their_new_place():
    with pytest.raises(ImportError, match=r"becca_cpp\.drawing moved to becca_cpp\.arm\.drawing"):
        from becca_cpp import drawing  # noqa: F401
    with pytest.raises(ImportError, match=r"moved to becca_cpp\.arm\.drawing"):
        bc.drawing  # noqa: B018
    for name in ("ArmKinematics", "arm_kinematics"):
        with pytest.raises(ImportError, match=rf"becca_cpp\.baselines\.{name} moved to becca_cpp\.arm\.{name}"):
            getattr(bc.baselines, name)
    with pytest.raises(AttributeError, match="no attribute 'nonesuch'"):
        bc.nonesuch  # noqa: B018
    assert "drawing" not in dir(bc)
