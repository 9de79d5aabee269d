"""DQN + HER for `becca goals` (experiments/her_dqn.py): the goal environment's reward and
spaces, and a short seeded run through the novel-goals protocol (the rl extra)."""

import numpy as np
import pytest

import becca_cpp as bc
from becca_cpp.experiments.deep_rl import missing_requirements

pytestmark = pytest.mark.skipif(missing_requirements() is not None, reason=str(missing_requirements()))

N = 246


def _env(**kwargs):
    from becca_cpp.experiments.her_dqn import ArmGoalEnv
    return ArmGoalEnv(**kwargs)


def _mask(*bits):
    m = np.zeros(N, dtype=bool)
    m[list(bits)] = True
    return m


def test_compute_reward_single_pair_on_hand_built_masks():
    env = _env(goal=[_mask(93, 111)])
    state = _mask(3, 36, 93, 111, 120)
    obs = env.goal_observation(state)
    assert obs["desired_goal"].shape == (3 * N,)
    assert float(env.compute_reward(obs["achieved_goal"], obs["desired_goal"], {})) == 0.0
    missing_one = env.goal_observation(_mask(3, 36, 93, 120))  # elbow bit 111 not set
    assert float(env.compute_reward(missing_one["achieved_goal"], obs["desired_goal"], {})) == -1.0
    assert env.satisfied(state) and not env.satisfied(_mask(3, 36, 93, 120))


def test_compute_reward_is_vectorised_and_any_slot_counts():
    env = _env(goal=[_mask(100, 107), _mask(100, 108)])  # a two-mask goal (hand_left's form)
    desired = env.goal_observation(np.zeros(N, bool))["desired_goal"]
    states = np.array([_mask(100, 108, 5), _mask(100, 107), _mask(100, 109), _mask(107, 108), np.zeros(N, bool)])
    achieved = np.tile(states.astype(np.int8), (1, 3))
    rewards = env.compute_reward(achieved, np.tile(desired, (len(states), 1)), [{}] * len(states))
    assert rewards.shape == (5,) and rewards.dtype == np.float32
    assert rewards.tolist() == [0.0, 0.0, -1.0, -1.0, -1.0]
    # A relabeled goal (a whole state in every slot) is reached by any superset of that state.
    relabeled = np.tile(_mask(1, 2, 3).astype(np.int8), 3)
    assert env.compute_reward(np.tile(_mask(1, 2, 3, 4).astype(np.int8), 3), relabeled, {}) == 0.0
    assert env.compute_reward(np.tile(_mask(1, 2).astype(np.int8), 3), relabeled, {}) == -1.0
    with pytest.raises(ValueError, match="desired_goal"):
        env.compute_reward(achieved, np.zeros((5, 10)), {})


def test_dict_spaces_and_goal_validation():
    from gymnasium import spaces
    env = _env()
    assert isinstance(env.observation_space, spaces.Dict)
    assert set(env.observation_space.spaces) == {"observation", "achieved_goal", "desired_goal"}
    assert env.observation_space["observation"].n == N
    assert env.observation_space["achieved_goal"].n == env.observation_space["desired_goal"].n == 3 * N
    assert env.action_space.n == 17
    # Default goal: the reaching bit ("hand within 4 cm"), in every slot.
    assert np.flatnonzero(env.masks).tolist() == np.flatnonzero(env.world.goal_mask()).tolist()
    obs, info = env.reset(seed=3)
    assert env.observation_space.contains(obs) and obs["achieved_goal"].tolist() == np.tile(obs["observation"], 3).tolist()
    with pytest.raises(ValueError, match="goal"):
        env.set_goal(np.zeros((4, N), bool))  # more masks than slots
    with pytest.raises(ValueError, match="goal"):
        env.set_goal(np.zeros((1, 10), bool))
    with pytest.raises(ValueError, match="action"):
        env.step(17)


def test_env_time_limit_does_not_reset_the_arm():
    env = _env(max_episode_steps=5)
    env.reset(seed=1)
    for k in range(5):
        obs, reward, terminated, truncated, info = env.step(1)  # flex the shoulder
    assert truncated and not terminated and reward == -1.0
    angles = env.world.info["joint_angles"].copy()
    obs2, _ = env.reset()
    assert np.array_equal(obs2["observation"], obs["observation"])
    assert np.allclose(env.world.info["joint_angles"], angles)


def _short_run(seed):
    from becca_cpp.experiments.goals import NOVEL_GOALS, GoalsProtocol
    from becca_cpp.experiments.her_dqn import run_her_dqn
    goals = [NOVEL_GOALS[0], NOVEL_GOALS[3], NOVEL_GOALS[6]]  # a joints, a hand and a target goal
    return run_her_dqn(seed, GoalsProtocol(150, 40), goals=goals, report=lambda key, n: None)


def test_short_seeded_run_records_and_determinism():
    first, again = _short_run(4), _short_run(4)
    assert [g["goal"] for g in first["goals"]] == ["joints_15_125", "hand_left", "target_left"]
    for g in first["goals"]:
        assert set(g) >= {"goal", "kind", "masks", "first_reach", "reaches", "goals_per_1000"}
        assert g["first_reach"] is None or 1 <= g["first_reach"] <= 40
        assert (g["first_reach"] is None) == (g["reaches"] == 0)
        assert g["goals_per_1000"] == round(g["reaches"] * 1000 / 40, 3)
    assert first["goals"][1]["masks"] == 2
    # One transition per movement, but for the command in flight when a phase starts (a new
    # goal ends the episode and drops it); a reach adds the goal state's terminal transition
    # and loses the command after it (the world is reset): 4 phases, 150 + 3 x 40 movements.
    assert first["transitions"] == 150 + 3 * 40 - 4
    assert first["episodes"] >= 4
    assert first["gradient_steps"] > 0  # it trained (learning_starts 50 here)

    def strip(r):
        return {k: v for k, v in r.items() if not k.endswith("seconds")}

    assert strip(first) == strip(again)
    # seeded by the registry's one rule, as every agent of becca goals
    from becca_cpp.experiments import agents
    assert first["agent_seed"] == agents.agent_seed("goals", "her_dqn", 4)


def test_agent_babbling_and_bad_parameters():
    from becca_cpp.experiments.her_dqn import HerDQNAgent
    world = bc.ArmWorld(seed=0)
    agent = HerDQNAgent(world, seed=1, learning_iterations=100, total_steps=200)
    assert agent.epsilon() == 1.0
    agent.babbling = True
    state = world.reset(seed=0)
    command = agent.step(state)
    assert command.shape == (N,) and command[~world.command_mask].sum() == 0 and command.sum() <= 1
    with pytest.raises(TypeError, match="unknown parameter"):
        HerDQNAgent(world, seed=1, no_such_parameter=3)
    with pytest.raises(ValueError, match="episode_steps"):
        HerDQNAgent(world, seed=1, episode_steps=0)


def test_subset_goals_on_hand_built_states():
    from becca_cpp.experiments.her_dqn import subset_goals
    env = _env()
    goal_bits = np.ones(N, bool)
    goal_bits[:16] = False  # the command bits are never kept
    states = np.array([_mask(2, 20, 93, 111, 120, 200), _mask(5, 40), _mask(7, 8, 9)])
    achieved = np.tile(states.astype(np.int8), (1, 3))
    rng = np.random.default_rng(0)
    counts = []
    for _ in range(200):
        goals = subset_goals(achieved, N, 3, (1, 3), goal_bits, rng)
        assert goals.shape == achieved.shape and goals.dtype == achieved.dtype
        slots = goals.reshape(3, 3, N) != 0
        assert (slots == slots[:, :1]).all()  # one mask, repeated in every slot
        mask = slots[:, 0]
        assert not (mask & ~states).any()  # contained in the future state
        assert not mask[:2, :16].any()  # rows with sensed bits keep no command bit
        n = mask.sum(axis=1)
        assert 1 <= n[0] <= 3 and n[1] == 1 and np.array_equal(mask[1], _mask(40))
        assert np.array_equal(mask[2], states[2])  # no sensed bit set: the whole state is kept
        counts.append(n[0])
        # The relabeled goal is reached by its own future state: reward 0.
        assert env.compute_reward(achieved, goals, [{}] * 3).tolist() == [0.0, 0.0, 0.0]
    assert set(counts) == {1, 2, 3}
    # Without the future state's bits the goal is not reached.
    assert env.compute_reward(np.zeros_like(achieved), goals, [{}] * 3).tolist() == [-1.0, -1.0, -1.0]
    with pytest.raises(ValueError, match="subset_bits"):
        subset_goals(achieved, N, 3, (0, 2))
    with pytest.raises(ValueError, match="achieved_goals"):
        subset_goals(achieved[:, :N], N, 3)


def test_subset_relabeling_in_the_replay_buffer():
    from becca_cpp.experiments.her_dqn import HerDQNAgent
    world = bc.ArmWorld(seed=0)
    agent = HerDQNAgent(world, seed=1, learning_iterations=100, total_steps=300, relabel="subset")
    assert type(agent.model.replay_buffer).__name__ == "SubsetHerReplayBuffer"
    assert agent.parameters()["relabel"] == "subset" and agent.parameters()["subset_bits"] == [1, 3]
    state = world.reset(seed=0)
    for _ in range(120):
        state = world.step(agent.step(state))
    samples = agent.model.replay_buffer.sample(256)
    desired = samples.observations["desired_goal"].numpy()[:, :N] != 0
    achieved = samples.next_observations["achieved_goal"].numpy()[:, :N] != 0
    sizes = desired.sum(axis=1)
    # The real goal here is the reaching bit (1 bit); relabeled goals have 1..3 sensed bits.
    assert sizes.min() >= 1 and sizes.max() <= 3 and (sizes > 1).any()
    assert not desired[:, world.command_mask].any()
    reached = ~(desired & ~achieved).any(axis=1)
    assert np.array_equal(samples.rewards.numpy().ravel(), np.where(reached, 0.0, -1.0))
    with pytest.raises(ValueError, match="relabel"):
        HerDQNAgent(world, seed=1, relabel="bits")
    with pytest.raises(ValueError, match="subset_bits"):
        HerDQNAgent(world, seed=1, relabel="subset", subset_bits=(3, 1))


def test_becca_goals_runs_her_dqn_by_name_through_the_registry(tmp_path):
    from becca_cpp.cli import main
    from becca_cpp.experiments import goals

    job = goals.GoalsJob("her_dqn", 0, goals.GoalsProtocol.scaled(0.02))
    record = goals.run_goals_job(job)
    assert record["agent"] == "her_dqn" and len(record["goals"]) == len(goals.NOVEL_GOALS)
    assert record["gradient_steps"] > 0  # it trained (learning starts at a fifth of the learning period)
    # the command line accepts it by name, and "all" does not include it (it needs the rl extra)
    assert main(["goals", "--agent", "her_dqn", "--seeds", "1", "--scale", "0.01", "--workers", "1",
                 "--quiet", "--no-figures", "--out", str(tmp_path / "g")]) == 0
    assert "her_dqn" in (tmp_path / "g" / "novel_goals.csv").read_text()
    from becca_cpp.cli import GOALS_AGENTS
    assert "her_dqn" not in GOALS_AGENTS


def test_a_seeded_reset_of_the_goal_env_is_reproducible():
    # Gymnasium's check: the same seed and actions give the same observations, also on a
    # second reset (the arm used to stay where the first episode left it).
    env = _env()
    first = [env.reset(seed=123)[0]["observation"]] + [env.step(5)[0]["observation"] for _ in range(3)]
    second = [env.reset(seed=123)[0]["observation"]] + [env.step(5)[0]["observation"] for _ in range(3)]
    for a, b in zip(first, second):
        np.testing.assert_array_equal(a, b)
