"""Specification of copies of bc.ArmWorld and bc.ArmParams (pickle, copy.copy, copy.deepcopy):
a copy replays the calls since the last reset and then continues bit-for-bit like the
original, for both physics."""

import copy
import multiprocessing
import pickle

import numpy as np
import pytest

import becca_cpp as bc

PHYSICS = ["eigen", "ode"]


def single_bit_commands(n, seed):
    rng = np.random.default_rng(seed)
    commands = np.zeros((n, 16), dtype=bool)
    commands[np.arange(n), rng.integers(0, 16, size=n)] = True
    return commands


def assert_same_info(a, b):
    assert a.keys() == b.keys()
    for key in a:
        np.testing.assert_array_equal(a[key], b[key], err_msg=key)


def driven_world(physics, n=300):
    """A world after n random single-bit steps, with a task change half-way."""
    world = bc.ArmWorld(seed=5, physics=physics)
    for i, command in enumerate(single_bit_commands(n, seed=1)):
        if i == n // 2:
            world.set_task(bc.SUBTASK_B)
        world.step(command)
    return world


def assert_continue_alike(original, copied, n=200):
    np.testing.assert_array_equal(copied.state, original.state)
    assert_same_info(copied.info, original.info)
    for command in single_bit_commands(n, seed=2):
        np.testing.assert_array_equal(copied.step(command), original.step(command))
        assert_same_info(copied.info, original.info)


@pytest.mark.parametrize("physics", PHYSICS)
def test_an_unpickled_world_continues_bit_for_bit_like_the_original(physics):
    world = driven_world(physics)
    assert_continue_alike(world, pickle.loads(pickle.dumps(world)))


@pytest.mark.parametrize("physics", PHYSICS)
def test_a_deep_copy_continues_bit_for_bit_like_the_original(physics):
    world = driven_world(physics)
    assert_continue_alike(world, copy.deepcopy(world))


def test_a_shallow_copy_continues_bit_for_bit_like_the_original():
    world = driven_world("eigen", n=50)
    assert_continue_alike(world, copy.copy(world), n=50)


@pytest.mark.parametrize("physics", PHYSICS)
def test_a_copy_replays_set_joint_state_and_simulate_steps(physics):
    world = bc.ArmWorld(seed=2, physics=physics)
    world.step(single_bit_commands(1, seed=3)[0])
    world.set_joint_state([0.5, 1.3], [0.2, -0.1], [0.6, 1.2])
    world.simulate_steps(37)
    world.step(single_bit_commands(1, seed=4)[0])
    assert_continue_alike(world, pickle.loads(pickle.dumps(world)), n=20)


def test_a_fresh_world_pickles_to_an_equal_fresh_world():
    world = bc.ArmWorld(seed=9, physics="ode", movement_time=0.3)
    copied = pickle.loads(pickle.dumps(world))
    assert copied.physics == "ode"
    assert copied.params.movement_time == 0.3
    assert_continue_alike(world, copied, n=10)


def test_a_copy_after_reset_with_a_new_seed_keeps_that_seed():
    world = driven_world("eigen", n=20)
    world.reset(seed=77)
    copied = copy.deepcopy(world)
    np.testing.assert_array_equal(copied.reset(), bc.ArmWorld(seed=77).state)


def test_copies_are_independent():
    world = driven_world("eigen", n=30)
    copied = copy.deepcopy(world)
    before = world.info
    for command in single_bit_commands(20, seed=8):
        copied.step(command)
    assert_same_info(world.info, before)
    assert copied.info["iteration"] == world.info["iteration"] + 20


def test_a_world_whose_simulation_failed_does_not_pickle():
    world = bc.ArmWorld(seed=0, max_joint_speed=1e-6)
    with pytest.raises(bc.SimulationError):
        world.step(np.eye(16, dtype=bool)[3])
    with pytest.raises(bc.SimulationError, match="reset"):
        pickle.dumps(world)
    with pytest.raises(bc.SimulationError):
        copy.deepcopy(world)
    world.reset()
    assert pickle.loads(pickle.dumps(world)).info["iteration"] == 0


def test_arm_params_round_trip_through_pickle_and_deepcopy():
    params = bc.ArmParams(physics="ode", movement_time=0.3, shoulder_range=(-0.2, 1.4), use_quick_step=True)
    for copied in (pickle.loads(pickle.dumps(params)), copy.deepcopy(params), copy.copy(params)):
        assert isinstance(copied, bc.ArmParams)
        assert copied.__getstate__() == params.__getstate__()
        assert repr(copied) == repr(params)


def state_with(index, value):
    state = list(bc.ArmWorld(seed=1).__getstate__())
    state[index] = value
    return tuple(state)


@pytest.mark.parametrize(
    "state, error",
    [
        ("not a tuple", TypeError),
        ((1, {}, 0), ValueError),
        (state_with(0, 99), ValueError),
        (state_with(1, "params"), TypeError),
        (state_with(1, {"no_such_field": 1.0}), ValueError),
        (state_with(1, {"time_step": -1.0}), ValueError),
        (state_with(1, {"movement_time": "long"}), ValueError),
        (state_with(2, -1), ValueError),
        (state_with(2, "seed"), TypeError),
        (state_with(3, [1, 2]), TypeError),
        (state_with(3, b"\x01"), ValueError),
        (state_with(4, "events"), TypeError),
        (state_with(4, [("teleport", 0, None)]), ValueError),
        (state_with(4, [("set_task", 0)]), TypeError),
        (state_with(4, [("set_task", 5, bc.SUBTASK_B)]), ValueError),
        (state_with(4, [("set_task", 0, [])]), ValueError),
        (state_with(4, [("set_task", 0, [(float("nan"), 0.0)])]), ValueError),
        (state_with(4, [("set_joint_state", 0, (0.1, 0.2))]), ValueError),
        (state_with(4, [("set_joint_state", 0, (9.0, 9.0, 0.0, 0.0, 9.0, 9.0))]), ValueError),
        (state_with(4, [("simulate_steps", 0, -3)]), ValueError),
        (state_with(4, [("simulate_steps", -1, 3)]), ValueError),
        # a replay that would run for hours, uninterruptibly (the limit: 10**7 physics steps a call)
        (state_with(4, [("simulate_steps", 0, 2 ** 62)]), ValueError),
    ],
)
def test_a_hostile_world_state_raises_instead_of_crashing(state, error):
    world = bc.ArmWorld.__new__(bc.ArmWorld)
    with pytest.raises(error):
        world.__setstate__(state)


def test_a_world_state_that_blows_up_on_replay_raises_value_error():
    state = state_with(4, [("set_joint_state", 0, (0.5, 1.3, 1e6, 0.0, 0.5, 1.3)), ("simulate_steps", 0, 1)])
    with pytest.raises(ValueError, match="does not replay"):
        bc.ArmWorld.__new__(bc.ArmWorld).__setstate__(state)


def test_a_hostile_arm_params_state_raises():
    with pytest.raises(TypeError):
        bc.ArmParams.__new__(bc.ArmParams).__setstate__([1, 2])
    with pytest.raises(ValueError):
        bc.ArmParams.__new__(bc.ArmParams).__setstate__({"stiffness": "stiff"})


def steps_in_worker(world, commands):
    return [world.step(command) for command in commands], world.info


def test_a_world_crosses_a_spawned_process_and_continues_alike():
    world = driven_world("eigen", n=50)
    commands = single_bit_commands(20, seed=6)
    with multiprocessing.get_context("spawn").Pool(1) as pool:
        states, info = pool.apply(steps_in_worker, (world, commands))
    for command, state in zip(commands, states):
        np.testing.assert_array_equal(state, world.step(command))
    assert_same_info(info, world.info)


def test_copies_taken_while_another_thread_steps_are_consistent_snapshots():
    import threading

    commands = single_bit_commands(300, seed=11)
    world = bc.ArmWorld(seed=4)
    stepper = threading.Thread(target=lambda: [world.step(c) for c in commands])
    stepper.start()
    copies = []
    while stepper.is_alive() or not copies:
        copies.append(copy.deepcopy(world))
    stepper.join()
    for copied in copies[:: max(1, len(copies) // 10)]:
        reference = bc.ArmWorld(seed=4)
        for command in commands[: copied.info["iteration"]]:
            reference.step(command)
        np.testing.assert_array_equal(copied.state, reference.state)
        assert_same_info(copied.info, reference.info)
