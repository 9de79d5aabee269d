"""GymWorld's goal= and hazards= options, hazard_mask() and Agent.for_world on them."""

import numpy as np
import pytest

gymnasium = pytest.importorskip("gymnasium", reason='needs the optional extra: pip install ".[gym]"')

import becca_cpp as bc  # noqa: E402
from becca_cpp.gym import GymWorld  # noqa: E402

CARTPOLE = dict(bins=10, low=[-2.4, -3.0, -0.21, -3.0], high=[2.4, 3.0, 0.21, 3.0])
LEFT, DOWN, RIGHT, UP = 0, 1, 2, 3


def lake(**options):
    return GymWorld(gymnasium.make("FrozenLake-v1", is_slippery=False), seed=0, **options)


def act(world, action):
    command = np.zeros(world.n_bits, dtype=bool)
    command[world.group("command")][action] = True
    return world.step(command)


def test_without_hazards_the_layout_is_as_before():
    world = lake()
    assert world.hazard_mask() is None
    assert "hazard" not in [g["name"] for g in world.layout()]
    assert world.n_bits == 16 + 1 + 2 + 4
    assert np.array_equal(world.goal_mask(), world.goal_mask("positive"))


def test_terminated_is_a_hazard_unless_it_reaches_the_goal():
    world = lake(hazards=("terminated",))
    hazard = world.hazard_mask()
    assert hazard.sum() == 1 and world.layout()[-2]["name"] == "hazard"
    world.reset()
    state = act(world, RIGHT)
    assert not (state & hazard).any()
    state = act(world, DOWN)  # (1, 1) is a hole
    assert world.info["terminated"] and world.info["reward"] == 0.0
    assert (state & hazard).any()
    world.reset()
    for action in (DOWN, DOWN, RIGHT, RIGHT, DOWN, RIGHT):  # to the goal
        state = act(world, action)
    assert world.info["terminated"] and world.info["reward"] == 1.0
    assert not (state & hazard).any()
    assert (state & world.goal_mask()).any()


def test_negative_and_threshold_hazards_on_cliff_walking():
    for hazards in (("negative",), (("below", -50),), (-50,), ("below", -50.0)):
        world = GymWorld("CliffWalking-v1", seed=0, goal=("terminated",), hazards=hazards)
        hazard = world.hazard_mask()
        world.reset()
        state = act(world, 0)  # up: reward -1 (CliffWalking's actions: 0 up, 1 right, 2 down, 3 left)
        assert bool((state & hazard).any()) == (hazards == ("negative",))
        world.reset()
        state = act(world, 1)  # right, into the cliff: -100
        assert world.info["reward"] == -100
        assert (state & hazard).any()


def test_a_truncation_is_no_termination_hazard():
    env = gymnasium.wrappers.TimeLimit(gymnasium.make("CartPole-v1").unwrapped, max_episode_steps=3)
    world = GymWorld(env, **CARTPOLE, goal=None, hazards=("terminated",), seed=0)
    world.reset()
    for _ in range(3):
        state = act(world, 0 if world.episode_step % 2 else 1)
    assert world.info["truncated"] and not world.info["terminated"]
    assert not (state & world.hazard_mask()).any()


def test_goal_options():
    assert lake(goal=None).goal_mask() is None
    ends = lake(goal="terminated").goal_mask()
    assert ends.ndim == 1 and ends[lake().group("episode_end")][0]
    both = lake(goal=("positive", "terminated")).goal_mask()
    assert both.shape == (2, lake().n_bits)
    # the default goal without a "positive" reward bit: goal_mask() raises as before
    with pytest.raises(ValueError, match="positive"):
        lake(reward_bits=("negative",)).goal_mask()
    assert lake(reward_bits=("negative",), goal=("negative",)).goal_mask().sum() == 1


@pytest.mark.parametrize("options, name", [
    ({"goal": ("nope",)}, "goal"), ({"goal": ("negative",)}, "goal"), ({"goal": ()}, "goal"),
    ({"goal": ("positive", "positive")}, "goal"), ({"goal": 3}, "goal"),
    ({"hazards": ("bogus",)}, "hazards"), ({"hazards": (("below", "x"),)}, "hazards"),
    ({"hazards": (("below", float("nan")),)}, "hazards"), ({"hazards": ("negative", "negative")}, "hazards"),
    ({"hazards": (("above", 1),)}, "hazards"), ({"hazards": (True,)}, "hazards"), ({"hazards": 3j}, "hazards"),
])
def test_bad_options_are_value_errors_naming_them(options, name):
    with pytest.raises(ValueError, match=name):
        lake(**options)


def test_for_world_takes_goal_and_hazard_from_the_world():
    world = GymWorld("CartPole-v1", **CARTPOLE, goal=None, hazards=("terminated",), seed=0)
    agent = bc.Agent.for_world(world, seed=0)
    assert agent.goal is None
    assert np.array_equal(agent.hazard.masks[0], world.hazard_mask())
    record = bc.run(world, agent, 500)
    assert not record.reached.any()
    with pytest.raises(ValueError, match="no goal and no hazard"):
        bc.Agent.for_world(GymWorld("CartPole-v1", **CARTPOLE, goal=None, seed=0))
    both = bc.Agent.for_world(lake(hazards=("terminated",)), seed=0)
    assert both.goal is not None and both.hazard is not None
