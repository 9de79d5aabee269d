"""bc.ArmBatch: n arms in one call, each exactly its own ArmWorld."""

import numpy as np
import pytest

import becca_cpp as bc


def test_a_batch_step_is_each_arms_own_world_step():
    seeds = [2, 7, 7]
    batch = bc.ArmBatch(seeds)
    worlds = [bc.ArmWorld(seed=s) for s in seeds]
    rng = np.random.default_rng(1)
    for _ in range(40):
        commands = rng.integers(0, 2, size=(3, 16)).astype(bool)
        states = batch.step(commands)
        for i, world in enumerate(worlds):
            np.testing.assert_array_equal(states[i], world.step(commands[i]))
            np.testing.assert_array_equal(batch.info["hand"][i], world.info["hand"])
            assert batch.arm_info(i)["iteration"] == world.info["iteration"]
    np.testing.assert_array_equal(batch.reached, [w.info["reached"] for w in worlds])


def test_a_number_of_arms_seeds_them_0_to_n_minus_1():
    states = bc.ArmBatch(3).reset()
    for i in range(3):
        np.testing.assert_array_equal(states[i], bc.ArmWorld(seed=i).state)


def test_commands_of_the_wrong_shape_or_bits_raise_valueerror():
    batch = bc.ArmBatch(2)
    for bad in (np.zeros((3, 16), bool), np.zeros(16, bool), np.full((2, 16), 2), np.zeros((2, 16)) + 0.5):
        with pytest.raises(ValueError, match="commands"):
            batch.step(bad)
    outside = np.zeros((2, 246), bool)
    outside[1, 100] = True
    with pytest.raises(ValueError, match="only the 16 command bits"):
        batch.step(outside)
    with pytest.raises(IndexError):
        batch.reset_arm(2)


def test_bad_seeds_raise_naming_them():
    with pytest.raises(ValueError, match="seeds"):
        bc.ArmBatch(0)
    with pytest.raises(ValueError, match="seeds"):
        bc.ArmBatch([1, -1])
    with pytest.raises(TypeError, match="seeds"):
        bc.ArmBatch("abc")
    with pytest.raises(ValueError, match="seeds"):
        bc.ArmBatch(2).reset(seeds=[1, 2, 3])


def test_the_physics_and_fields_pass_through_to_every_arm():
    batch = bc.ArmBatch(2, physics="ode", movement_time=0.3)
    assert batch.physics == "ode" and batch.params.movement_time == 0.3
    np.testing.assert_array_equal(batch.step(np.zeros((2, 16), bool))[1],
                                  bc.ArmWorld(seed=1, physics="ode", movement_time=0.3).step())
