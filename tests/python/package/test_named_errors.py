"""Bad arguments are ValueErrors that name them, and Gymnasium spaces with an offset start
work (issue 38): seeds, observations of the wrong shape, Discrete(n, start=k) actions, and a
Ctrl-C that keeps coming while a sweep stops.
"""

import os
import signal
import subprocess
import sys
import time
from pathlib import Path

import gymnasium as gym
import numpy as np
import pytest
from gymnasium import spaces

import becca_cpp as bc
from becca_cpp.gym import GymWorld
from becca_cpp.worlds import Corridor, GridWorld

HERE = Path(__file__).resolve().parents[1] / "helpers"  # sweep_kinds, for worker processes


class Env(gym.Env):
    """An environment with the given spaces; ``observation``, if given, is what it returns."""

    def __init__(self, observation_space, action_space, observation=None):
        self.observation_space, self.action_space, self.observation = observation_space, action_space, observation
        self.actions = []

    def reset(self, seed=None, options=None):
        super().reset(seed=seed)
        return self._observation(), {}

    def step(self, action):
        self.actions.append(action)
        return self._observation(), 0.0, False, False, {}

    def _observation(self):
        return self.observation_space.sample() if self.observation is None else self.observation


@pytest.mark.parametrize("make", [
    lambda: bc.Agent.for_world(Corridor(seed=0), seed=-1),
    lambda: bc.Agent(12, np.arange(12) >= 8, np.arange(12) == 3, seed=-5),
    lambda: GridWorld(seed=-1),
    lambda: GridWorld().reset(seed=-1),
    lambda: GymWorld(Env(spaces.Discrete(3), spaces.Discrete(2)), seed=-1),
    lambda: GymWorld(Env(spaces.Discrete(3), spaces.Discrete(2))).reset(seed=-1),
])
def test_a_negative_seed_is_a_value_error_naming_the_seed(make):
    with pytest.raises(ValueError, match="seed"):
        make()


@pytest.mark.parametrize("n_cells", [-3, 1, 2.5, True])
def test_a_corridor_of_fewer_than_two_cells_names_n_cells(n_cells):
    with pytest.raises(ValueError, match="n_cells"):
        Corridor(n_cells)


def test_the_default_action_of_a_discrete_space_with_a_start_is_its_start():
    env = Env(spaces.Discrete(3), spaces.Discrete(2, start=3))
    world = GymWorld(env)  # was: ValueError, its built-in default action 0 is outside the space
    assert world.default_action == 3
    world.reset(seed=0)
    world.step(np.zeros(world.n_bits, dtype=bool))  # no command bit: the default action
    assert env.actions == [3]
    agent = bc.Agent.for_world(world, seed=0)
    state = world.state
    for _ in range(20):
        state = world.step(agent.step(state))
    assert set(env.actions) <= {3, 4}


def test_an_explicit_default_action_outside_the_space_is_still_refused():
    with pytest.raises(ValueError, match="default_action"):
        GymWorld(Env(spaces.Discrete(3), spaces.Discrete(2, start=3)), default_action=0)


@pytest.mark.parametrize("space,observation", [
    (spaces.Box(0.0, 1.0, (3,)), np.zeros(4)),
    (spaces.Box(0.0, 1.0, (2, 2)), np.zeros(3)),
    (spaces.MultiBinary(4), np.zeros(5, dtype=np.int8)),
])
def test_an_observation_of_the_wrong_shape_names_the_space_and_the_shape(space, observation):
    world = GymWorld(Env(space, spaces.Discrete(2), observation=observation))
    with pytest.raises(ValueError) as error:
        world.reset()
    assert str(space) in str(error.value) and str(observation.shape) in str(error.value)


@pytest.mark.parametrize("space,observation", [
    (spaces.Dict({"a": spaces.Discrete(2), "b": spaces.Discrete(3)}), {"a": 1}),
    (spaces.Tuple((spaces.Discrete(2), spaces.Discrete(3))), (1,)),
])
def test_an_observation_without_a_part_of_its_space_names_the_part(space, observation):
    world = GymWorld(Env(space, spaces.Discrete(2), observation=observation))
    with pytest.raises(ValueError, match="without the part"):
        world.reset()


def test_a_flat_observation_of_a_box_of_as_many_entries_is_read_in_c_order():
    world = GymWorld(Env(spaces.Box(0.0, 1.0, (2, 2)), spaces.Discrete(2), observation=np.array([0.0, 0.99, 0.0, 0.0])))
    flat = world.reset()
    world2 = GymWorld(Env(spaces.Box(0.0, 1.0, (2, 2)), spaces.Discrete(2),
                          observation=np.array([[0.0, 0.99], [0.0, 0.0]])))
    assert np.array_equal(flat, world2.reset())


def _sweep_file(tmp_path):
    path = tmp_path / "sweep.toml"
    path.write_text(f"""
experiment = "sweep_kinds:COUNTING"
tune_seeds = [0, 1, 2]
test_seeds = [10, 11, 12]
baselines = ["b"]
[options]
log_dir = "{tmp_path}"
sleep = 0.3
[select]
metric = "goals"
[[tune]]
agent = "a"
[tune.parameters]
x = [0, 1, 2, 3]
""")
    return path


def test_ctrl_c_pressed_again_and_again_while_a_sweep_stops_still_exits_130(tmp_path):
    # Was: a SIGINT in the clean-up or in the interpreter's exit (joining the pool's threads)
    # ended the process by the signal (status -2), with a traceback.
    env = {**os.environ, "PYTHONPATH": os.pathsep.join(filter(None, [str(HERE), os.environ.get("PYTHONPATH")]))}
    for trial in range(2):
        out = tmp_path / f"out{trial}"
        process = subprocess.Popen([sys.executable, "-m", "becca_cpp", "sweep", str(_sweep_file(tmp_path)), "--out",
                                    str(out), "--workers", "2", "--quiet", "--no-figures"], env=env,
                                   stderr=subprocess.PIPE,
                                   preexec_fn=lambda: signal.signal(signal.SIGINT, signal.SIG_DFL))
        deadline = time.monotonic() + 120
        while len(list((out / "jobs").glob("*.json"))) < 2 and time.monotonic() < deadline and process.poll() is None:
            time.sleep(0.02)
        while process.poll() is None and time.monotonic() < deadline:
            process.send_signal(signal.SIGINT)
            time.sleep(0.01)
        _, err = process.communicate(timeout=60)
        assert process.returncode == 130, err.decode()[-2000:]
        assert b"interrupted" in err and b"Traceback" not in err
