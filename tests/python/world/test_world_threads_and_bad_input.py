"""The arm World from several threads, and bad input to it (issue 15, items 1-3 and 9)."""

import threading

import numpy as np
import pytest

import becca_cpp as bc


def babble(world, seed, steps=1500):
    """States of `steps` random single-bit commands (the issue's repro)."""
    rng = np.random.default_rng(seed)
    states = []
    for _ in range(steps):
        command = np.zeros(16, dtype=bool)
        k = rng.integers(0, 17)
        if k:
            command[k - 1] = True
        states.append(world.step(command))
    return np.array(states)


@pytest.mark.parametrize("physics", ["ode", "eigen"])
def test_separate_worlds_in_threads_match_a_serial_run(physics):
    serial = [babble(bc.ArmWorld(seed=s, physics=physics), s) for s in range(3)]
    threaded = [None] * 3

    def work(s):
        threaded[s] = babble(bc.ArmWorld(seed=s, physics=physics), s)

    threads = [threading.Thread(target=work, args=(s,)) for s in range(3)]
    for t in threads:
        t.start()
    for t in threads:
        t.join()
    for s in range(3):
        np.testing.assert_array_equal(threaded[s], serial[s])


@pytest.mark.parametrize("physics", ["ode", "eigen"])
def test_one_world_used_from_several_threads_does_not_crash(physics):
    world = bc.ArmWorld(seed=0, physics=physics)
    errors = []

    def stepper():
        try:
            babble(world, 1, steps=600)
        except Exception as error:  # noqa: BLE001 - any error fails the test below
            errors.append(error)

    def meddler():
        try:
            for i in range(300):
                world.reset(seed=i)
                world.set_task(bc.SUBTASK_B if i % 2 else bc.SUBTASK_A)
                _ = world.info, world.state, world.joint_angles, world.kinetic_energy()
        except Exception as error:  # noqa: BLE001
            errors.append(error)

    threads = [threading.Thread(target=stepper), threading.Thread(target=stepper), threading.Thread(target=meddler)]
    for t in threads:
        t.start()
    for t in threads:
        t.join()
    assert errors == []
    assert world.state.shape == (246,)


def test_one_batch_used_from_several_threads_does_not_crash():
    batch = bc.ArmBatch(4)
    errors = []

    def work(i):
        try:
            for _ in range(200):
                batch.step(np.eye(16, dtype=bool)[[i, i, i, i]])
                batch.reset_arm(i, seed=i)
                _ = batch.info
        except Exception as error:  # noqa: BLE001
            errors.append(error)

    threads = [threading.Thread(target=work, args=(i,)) for i in range(3)]
    for t in threads:
        t.start()
    for t in threads:
        t.join()
    assert errors == []


@pytest.mark.parametrize("cls", [bc.ArmWorld, bc.ArmBatch])
def test_an_instance_made_with_new_raises_typeerror_instead_of_crashing(cls):
    bare = cls.__new__(cls)
    with pytest.raises(TypeError, match="never initialised"):
        bare.step(np.zeros(16, bool) if cls is bc.ArmWorld else np.zeros((1, 16), bool))
    with pytest.raises(TypeError, match="never initialised"):
        bare.reset()
    with pytest.raises(TypeError, match="never initialised"):
        repr(bare)


def test_a_jointrange_made_with_new_raises_typeerror_instead_of_reading_garbage():
    bare = bc.JointRange.__new__(bc.JointRange)
    with pytest.raises(TypeError, match="never initialised"):
        _ = bare.lower
    with pytest.raises(TypeError, match="never initialised"):
        list(bare)


def test_armparams_made_with_new_raises_typeerror_instead_of_reading_garbage():
    bare = bc.ArmParams.__new__(bc.ArmParams)
    with pytest.raises(TypeError, match="never initialised"):
        _ = bare.upper_arm_mass
    with pytest.raises(TypeError, match="never initialised"):
        bare.to_dict()
    with pytest.raises(TypeError, match="never initialised"):
        bc.ArmWorld(params=bare)


@pytest.mark.parametrize("seed", [-1, 2**64])
def test_a_seed_out_of_range_raises_valueerror_naming_it(seed):
    world = bc.ArmWorld(seed=0)
    with pytest.raises(ValueError, match=r"seed: expected an int in \[0, 2\*\*64\)"):
        world.reset(seed=seed)
    with pytest.raises(ValueError, match="seed"):
        bc.ArmWorld(seed=seed)


def test_a_seed_that_is_not_an_int_raises_typeerror_naming_it():
    with pytest.raises(TypeError, match="seed: expected an int"):
        bc.ArmWorld(seed=0).reset(seed=1.5)


def test_params_of_the_wrong_type_raise_typeerror_naming_them():
    with pytest.raises(TypeError, match="params: expected an ArmParams or None, got str"):
        bc.ArmWorld(params="x")
    with pytest.raises(TypeError, match="params"):
        bc.ArmBatch(2, params=3)


def test_numpy_integer_seeds_are_accepted():
    world = bc.ArmWorld(seed=np.uint64(5))
    np.testing.assert_array_equal(world.reset(seed=np.int64(5)), bc.ArmWorld(seed=5).state)


def test_an_unknown_physics_raises_valueerror():
    with pytest.raises(ValueError, match="physics"):
        bc.ArmWorld(physics="bullet")


@pytest.mark.parametrize("physics", ["eigen", "ode"])
def test_simulate_steps_beyond_its_limit_is_refused_before_it_starts(physics):
    # The loop cannot be interrupted (it runs without the GIL, and with ODE holds ODE's lock),
    # so a call is bounded: at most 10**7 physics steps, as a movement is.
    world = bc.ArmWorld(seed=0, physics=physics)
    before = world.joint_angles
    with pytest.raises(ValueError, match="limit"):
        world.simulate_steps(10_000_001)
    np.testing.assert_array_equal(world.joint_angles, before)
    world.simulate_steps(10)  # still usable
