"""Any Gymnasium environment as a World: becca_cpp.gym.GymWorld."""

import numpy as np
import pytest

gymnasium = pytest.importorskip("gymnasium", reason='needs the optional extra: pip install ".[gym]"')

from gymnasium import spaces  # noqa: E402

import becca_cpp as bc  # noqa: E402
from becca_cpp.baselines import RandomAgent  # noqa: E402
from becca_cpp.gym import GymWorld  # noqa: E402
from becca_cpp.world import check_world  # noqa: E402

# CartPole's velocity dimensions are unbounded: bounds from its termination limits
# (position 2.4 m, angle 0.21 rad) and a generous +-3 for the velocities.
CARTPOLE_LOW = [-2.4, -3.0, -0.21, -3.0]
CARTPOLE_HIGH = [2.4, 3.0, 0.21, 3.0]


class ToggleEnv(gymnasium.Env):
    """MultiBinary(3) observation and action: the observation is the last action XOR the
    previous observation; reward 1 when all three bits are on; ends after 4 steps."""

    observation_space = spaces.MultiBinary(3)
    action_space = spaces.MultiBinary(3)

    def reset(self, *, seed=None, options=None):
        super().reset(seed=seed)
        self.obs = self.np_random.integers(0, 2, 3).astype(np.int8)
        self.t = 0
        return self.obs.copy(), {}

    def step(self, action):
        self.obs = (self.obs ^ np.asarray(action, dtype=np.int8)).astype(np.int8)
        self.t += 1
        return self.obs.copy(), float(self.obs.all()), bool(self.obs.all()), self.t >= 4, {}


def frozen_lake():
    return gymnasium.make("FrozenLake-v1", is_slippery=False)


def command(world, action):
    """The command row of a Discrete action."""
    return world.commands()[action]


def test_discrete_observation_is_one_hot_and_the_world_passes_check_world():
    world = GymWorld(frozen_lake(), seed=0)
    check_world(world)
    assert world.n_bits == 16 + 1 + 2 + 4
    state = world.reset()
    assert state.dtype == bool and state.shape == (world.n_bits,)
    assert state[world.group("observation")].sum() == 1 and state[0]  # cell 0
    assert not state[16:].any()  # no reward, no episode end, no command yet


def test_discrete_actions_are_one_bit_commands_and_the_state_reports_the_action():
    world = GymWorld(frozen_lake(), seed=0)
    commands = world.commands()
    assert commands.shape == (4, world.n_bits)
    assert (commands.sum(axis=1) == 1).all() and not (commands & ~world.command_mask).any()
    world.reset()
    state = world.step(command(world, 2))  # FrozenLake action 2 = right: cell 0 -> cell 1
    assert world.info["action"] == 2
    assert state[1] and state[world.group("command")].tolist() == [False, False, True, False]


def test_several_command_bits_take_the_lowest_and_none_takes_the_default_action():
    world = GymWorld(frozen_lake(), seed=0, default_action=1)
    both = command(world, 2) | command(world, 3)
    assert world.action_for(both) == 2
    assert world.action_for(np.zeros(world.n_bits, dtype=bool)) == 1
    world.reset()
    state = world.step(np.zeros(world.n_bits, dtype=bool))
    assert world.info["action"] == 1
    assert state[world.group("command")].tolist() == [False, True, False, False]


def test_goal_is_the_reward_bit_and_episodes_restart_transparently():
    world = GymWorld(frozen_lake(), seed=0)
    goal = bc.Goal(world.goal_mask())
    world.reset()
    # Shortest path on the 4x4 map: down, down, right, right, down, right (FrozenLake: 1 = down, 2 = right).
    states = [world.step(command(world, a)) for a in (1, 1, 2, 2, 1, 2)]
    final = states[-1]
    assert goal.satisfied(final) and not any(goal.satisfied(s) for s in states[:-1])
    assert final[world.goal_mask("terminated")].all() and world.info["reward"] == 1.0
    assert world.info["episode"] == 0
    # The next step resets instead of acting: first cell, no reward / end / command bits.
    restarted = world.step(command(world, 2))
    assert world.info["reset"] and world.info["episode"] == 1 and world.info["action"] is None
    np.testing.assert_array_equal(restarted, world.encode_observation(0).tolist() + [False] * 7)
    assert world.step(command(world, 2))[1]  # and the one after acts again


def test_box_observation_needs_bounds_for_unbounded_dimensions():
    with pytest.raises(ValueError, match=r"unbounded.*low=/high="):
        GymWorld(gymnasium.make("CartPole-v1"))


def test_cartpole_box_observation_is_quantized_per_dimension():
    world = GymWorld(gymnasium.make("CartPole-v1"), bins=6, low=CARTPOLE_LOW, high=CARTPOLE_HIGH, seed=1)
    assert world.n_bits == 4 * 6 + 1 + 2 + 2
    state = world.reset()
    observation = world.info["observation"]
    for d in range(4):
        group = world.group(f"observation[{d}]")
        assert state[group].sum() == 1
        edges = np.array(world.layout()[d]["edges"])
        bin_index = int(np.flatnonzero(state[group])[0])
        assert edges[bin_index] <= observation[d] < edges[bin_index + 1]
    # Values beyond the bounds go to the end bins.
    bits = world.encode_observation(np.array([100.0, -100.0, 0.0, 0.0]))
    assert bits[5] and bits[6]


def test_nan_bounds_keep_the_space_bounds_and_fine_bins_add_a_second_one_hot():
    world = GymWorld(gymnasium.make("MountainCar-v0"), bins=10, fine_bins=50, low=[np.nan, -0.05], seed=0)
    layout = {g["name"]: g for g in world.layout()}
    assert layout["observation[0]_coarse"]["edges"][0] == pytest.approx(-1.2)   # the space's bound
    assert layout["observation[1]_coarse"]["edges"][0] == pytest.approx(-0.05)  # the given one
    assert world.n_bits == 2 * (10 + 50) + 1 + 2 + 3
    bits = world.encode_observation(np.array([-0.5, 0.0]))
    assert bits.sum() == 4  # one coarse and one fine bin per dimension
    coarse = int(np.flatnonzero(bits[world.group("observation[0]_coarse")])[0])
    fine = int(np.flatnonzero(bits[world.group("observation[0]_fine")])[0])
    assert fine // 5 == coarse  # the fine bin lies inside the coarse one


def test_bounded_box_environment_runs_with_a_baseline_and_restarts():
    world = GymWorld(gymnasium.make("Acrobot-v1", max_episode_steps=20), bins=4, seed=3)
    agent = RandomAgent(world.command_mask, seed=0, commands=world.commands())
    record = bc.run(world, agent, 45, goal=bc.Goal(world.goal_mask("truncated")))
    # 20 steps per episode, then one reset step: truncations at iterations 19 and 40.
    assert np.flatnonzero(record.reached).tolist() == [19, 40]
    assert record.info["reset"].nonzero()[0].tolist() == [20, 41]
    assert record.info["episode"][-1] == 2


def test_multibinary_observation_and_action():
    world = GymWorld(ToggleEnv(), reward_bits=("positive", "zero"), seed=0)
    assert world.n_bits == 3 + 2 + 2 + 3
    commands = world.commands()
    assert commands.shape == (4, world.n_bits) and not commands[0].any()  # no-op + one per bit
    first = world.reset()
    obs = first[:3].copy()
    state = world.step(commands[2])  # flip bit 1
    expected = obs ^ np.array([False, True, False])
    np.testing.assert_array_equal(state[:3], expected)
    np.testing.assert_array_equal(state[world.group("command")], [False, True, False])
    assert state[world.goal_mask("zero")].all() != expected.all()
    assert state[world.goal_mask()].all() == expected.all()


def test_same_seed_same_run():
    def states(seed):
        world = GymWorld(gymnasium.make("CartPole-v1"), low=CARTPOLE_LOW, high=CARTPOLE_HIGH, seed=seed)
        agent = RandomAgent(world.command_mask, seed=0, commands=world.commands())
        return bc.run(world, agent, 60, goal=bc.Goal(world.goal_mask("terminated"))).info["observation"]

    np.testing.assert_array_equal(states(5), states(5))
    assert not np.array_equal(states(5), states(6))


def test_agent_for_world_uses_the_worlds_commands_and_goal():
    world = GymWorld(frozen_lake(), seed=0)
    agent = bc.Agent.for_world(world, seed=0)
    np.testing.assert_array_equal(agent.commands, world.commands())
    np.testing.assert_array_equal(agent.goal.masks[0], world.goal_mask())


def test_s_learning_agent_learns_frozen_lake():
    # Non-slippery 4x4 FrozenLake, 3000 steps. A uniform random policy reaches the goal about
    # 0-2 times per 500 steps (measured, seeds 0-3); the agent reached it 11-25 times in the
    # last 500 steps on seeds 0, 2, 3 (7 on seed 1).
    world = GymWorld(frozen_lake(), seed=0)
    agent = bc.Agent.for_world(world, seed=0)
    record = bc.run(world, agent, 3000)
    per_block = record.goals_per_block(500)
    assert per_block.sum() > 0 and per_block[-1] >= 5
    random_world = GymWorld(frozen_lake(), seed=0)
    random_agent = RandomAgent(random_world.command_mask, seed=0, commands=random_world.commands())
    baseline = bc.run(random_world, random_agent, 3000, goal=bc.Goal(random_world.goal_mask()))
    assert per_block[-1] > baseline.goals_per_block(500)[-1]


def test_box_action_space_is_rejected_naming_the_supported_ones():
    with pytest.raises(ValueError, match=r"action space Box.*Discrete, MultiBinary.*DiscretizeAction"):
        GymWorld(gymnasium.make("Pendulum-v1"))


def test_unsupported_observation_space_is_rejected_naming_the_supported_ones():
    class TextEnv(gymnasium.Env):
        observation_space = spaces.Text(5)
        action_space = spaces.Discrete(2)

    with pytest.raises(ValueError, match=r"observation space Text.*Discrete, MultiBinary, MultiDiscrete, Box"):
        GymWorld(TextEnv())


def test_too_many_bits_and_bad_options_are_errors():
    with pytest.raises(ValueError, match="1024"):
        GymWorld(gymnasium.make("CartPole-v1"), bins=300, low=CARTPOLE_LOW, high=CARTPOLE_HIGH)
    with pytest.raises(ValueError, match="reward_bits"):
        GymWorld(frozen_lake(), reward_bits=("large",))
    with pytest.raises(ValueError, match="goal_mask"):
        GymWorld(frozen_lake()).goal_mask("negative")
    with pytest.raises(ValueError, match="bins"):
        GymWorld(gymnasium.make("MountainCar-v0"), bins=0)
    world = GymWorld(frozen_lake())
    with pytest.raises(RuntimeError, match="reset"):
        world.step(command(world, 0))
    world.reset()
    with pytest.raises(ValueError, match="command mask"):
        world.step(np.ones(world.n_bits, dtype=bool))


def test_tuple_observation_blackjack():
    world = GymWorld(gymnasium.make("Blackjack-v1"), seed=0)
    names = [g["name"] for g in world.layout()]
    assert names[:3] == ["observation[0]", "observation[1]", "observation[2]"]
    state = world.reset()
    assert state[:32 + 11 + 2].sum() == 3  # one-hot per part


def test_huge_bins_raise_value_error_before_anything_is_built():
    # Issue 15: bins=10**8 once raised MemoryError before the 1024-bit check.
    start = __import__("time").perf_counter()
    with pytest.raises(ValueError, match="1024"):
        GymWorld(gymnasium.make("MountainCar-v0"), bins=10**8)
    assert __import__("time").perf_counter() - start < 1.0


def test_a_huge_discrete_observation_raises_value_error():
    class HugeEnv(gymnasium.Env):
        observation_space = spaces.Discrete(10**9)
        action_space = spaces.Discrete(2)

    with pytest.raises(ValueError, match="1024"):
        GymWorld(HugeEnv())


@pytest.mark.parametrize("bad", [2, -1, 0.5])
def test_step_refuses_command_values_other_than_0_and_1_as_the_engine_does(bad):
    world = GymWorld(frozen_lake(), seed=0)
    world.reset()
    command_ = command(world, 1).astype(float)
    command_[np.flatnonzero(command_)[0]] = bad
    with pytest.raises(ValueError, match="0 and 1"):
        world.step(command_)
    world.step(command(world, 1).astype(np.int8))  # 0/1 integers are fine


class ReadingEnv(gymnasium.Env):
    """Hands out the observations of a list in turn (any space); the action is ignored."""

    action_space = spaces.Discrete(2)

    def __init__(self, observation_space, observations):
        self.observation_space = observation_space
        self.observations = list(observations)

    def reset(self, *, seed=None, options=None):
        super().reset(seed=seed)
        self.t = 0
        return self.observations[0], {}

    def step(self, action):
        self.t += 1
        return self.observations[self.t % len(self.observations)], 0.0, False, False, {}


def test_a_nan_reading_sets_no_bit_of_its_dimension():
    # It used to fall into the lowest bin, indistinguishable from a real low value.
    space = spaces.Box(-1.0, 1.0, shape=(2,))
    world = GymWorld(ReadingEnv(space, [np.array([np.nan, 0.95])]), bins=4, fine_bins=8)
    bits = world.encode_observation(np.array([np.nan, 0.95]))
    # per dimension its 4 coarse bits, then its 8 fine ones: dimension 1's coarse bin 3, fine bin 7
    assert np.flatnonzero(bits).tolist() == [15, 23]
    assert np.flatnonzero(world.encode_observation(np.array([-0.99, 0.95]))).tolist() == [0, 4, 15, 23]


@pytest.mark.parametrize("space,bad", [(spaces.Discrete(4), -1), (spaces.Discrete(4, start=2), 6),
                                       (spaces.MultiDiscrete([3, 3]), np.array([0, -1])),
                                       (spaces.MultiDiscrete([3, 3]), np.array([0, 3]))])
def test_a_discrete_observation_outside_its_space_is_a_value_error(space, bad):
    # A negative index used to set another value's bit (or another entry's group).
    world = GymWorld(ReadingEnv(space, [space.sample()]))
    with pytest.raises(ValueError, match="outside its space"):
        world.encode_observation(bad)


@pytest.mark.parametrize("bins", [2 ** 70, float("inf"), [2 ** 63, 2], 1025])
def test_bins_beyond_the_engines_bits_are_refused_before_any_cast(bins):
    space = spaces.Box(-1.0, 1.0, shape=(2,))
    with pytest.raises(ValueError, match="at most 1024"):
        GymWorld(ReadingEnv(space, [np.zeros(2)]), bins=bins)


def test_box_bounds_whose_span_overflows_are_refused():
    space = spaces.Box(-1e308, 1e308, shape=(1,), dtype=np.float64)
    with pytest.raises(ValueError, match="overflows"):
        GymWorld(ReadingEnv(space, [np.zeros(1)]))
