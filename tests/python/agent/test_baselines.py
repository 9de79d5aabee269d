"""Baselines of the reaching experiment: random exploration, tabular Q-learning, the oracle."""

import numpy as np
import pytest

import becca_cpp as bc
from becca_cpp.arm import arm_kinematics
from becca_cpp.baselines import OracleAgent, QLearningAgent, RandomAgent
from corridor import LEFT, RIGHT, Corridor

# ---------------------------------------------------------------------------------------------
# RandomAgent


def test_random_agent_issues_only_commands_of_the_shared_action_set():
    world = bc.ArmWorld(seed=0)
    agent = RandomAgent(world.command_mask, seed=1)
    allowed = {c.tobytes() for c in bc.single_bit_commands(world.command_mask)}
    state = world.reset()
    seen = set()
    for _ in range(400):
        command = agent.step(state)
        assert command.shape == (world.n_bits,)
        assert not command[~world.command_mask].any()
        assert command.tobytes() in allowed
        seen.add(command.tobytes())
        state = world.step(command)
    assert seen == allowed  # 400 draws among 17 commands: every one appears


def test_random_agent_is_reproducible_from_its_seed():
    mask = Corridor().command_mask
    a, b = RandomAgent(mask, seed=5), RandomAgent(mask, seed=5)
    state = np.zeros(mask.size, bool)
    assert all(np.array_equal(a.step(state), b.step(state)) for _ in range(50))


def test_random_agent_rejects_commands_outside_the_mask():
    world = Corridor()
    bad = np.zeros((1, world.n_bits), bool)
    bad[0, 0] = True  # a position bit, not a command bit
    with pytest.raises(ValueError, match="command bits"):
        RandomAgent(world.command_mask, commands=bad)


# ---------------------------------------------------------------------------------------------
# QLearningAgent


def _q_agent(world, **kw):
    kw.setdefault("epsilon", 0.0)
    return QLearningAgent(world.n_bits, world.command_mask, world.goal_mask(), seed=0, **kw)


def test_q_update_is_the_watkins_backup():
    world = Corridor(n_cells=4)
    agent = _q_agent(world, alpha=0.5, gamma=0.9)
    s, s_next = agent.key(world.state_at(1)), agent.key(world.state_at(2))
    agent.table[s_next] = np.array([0.2, 0.4, 0.1])
    agent.table[s] = np.array([0.0, 0.3, 0.0])
    agent.update(s, 1, 0.0, s_next)
    assert agent.table[s][1] == pytest.approx(0.3 + 0.5 * (0.0 + 0.9 * 0.4 - 0.3))
    assert agent.table[s][0] == 0.0 and agent.table[s][2] == 0.0


def test_reaching_the_goal_ends_the_episode_for_bootstrapping():
    world = Corridor(n_cells=4)
    agent = _q_agent(world, alpha=0.5, gamma=0.9)
    s, s_goal = agent.key(world.state_at(2)), agent.key(world.state_at(3))
    agent.table[s_goal] = np.array([5.0, 5.0, 5.0])  # must not leak into the backup
    agent.update(s, 2, 1.0, None)
    assert agent.table[s][2] == pytest.approx(0.5)


def test_step_backs_up_the_reward_of_the_state_the_last_command_led_to():
    world = Corridor(n_cells=3)
    agent = _q_agent(world, alpha=1.0, gamma=0.9)
    state = world.reset()
    command = agent.step(state)  # no backup yet: nothing came before
    assert agent.table == {}
    action = int(np.flatnonzero((agent.commands == command).all(axis=1))[0])
    next_state = world.state_at(2, RIGHT)  # pretend the command reached the goal cell
    agent.step(next_state)
    assert agent.table[agent.key(state)][action] == pytest.approx(1.0)


def test_q_learning_finds_the_shortest_path_in_the_corridor():
    world = Corridor(n_cells=5)
    agent = QLearningAgent(world.n_bits, world.command_mask, world.goal_mask(), seed=3,
                           alpha=0.5, gamma=0.9, epsilon=0.2)
    record = bc.run(world, agent, 3000, seed=0)
    # Greedy from here on: the corridor is 5 cells, so a goal every 5 steps (4 moves right and
    # the step back to cell 0) is optimal.
    agent.epsilon = lambda step: 0.0
    greedy = bc.run(world, agent, 500, seed=0)
    assert greedy.reached.sum() == 100
    assert record.reached.sum() > 0


def test_q_table_ignores_command_bits_unless_asked():
    world = Corridor(n_cells=4)
    plain = _q_agent(world)
    assert plain.key(world.state_at(1, LEFT)) == plain.key(world.state_at(1, RIGHT))
    with_commands = _q_agent(world, include_command_bits=True)
    assert with_commands.key(world.state_at(1, LEFT)) != with_commands.key(world.state_at(1, RIGHT))


def test_q_learning_rejects_bad_parameters():
    world = Corridor()
    with pytest.raises(ValueError, match="alpha"):
        _q_agent(world, alpha=0.0)
    with pytest.raises(ValueError, match="gamma"):
        _q_agent(world, gamma=1.0)
    with pytest.raises(ValueError, match="key_bits"):
        _q_agent(world, key_bits=np.zeros(world.n_bits, bool))


# ---------------------------------------------------------------------------------------------
# OracleAgent


def test_oracle_kinematics_agree_with_the_world():
    world = bc.ArmWorld(seed=2)
    kin = arm_kinematics(world)
    world.reset()
    rng = np.random.default_rng(0)
    commands = bc.single_bit_commands(world.command_mask)
    for _ in range(30):
        world.step(commands[rng.integers(len(commands))])
        info = world.info
        np.testing.assert_allclose(kin.hand(*info["joint_angles"]), info["hand"], atol=1e-9)
    # inverse kinematics lands on the target it was asked for
    for target in bc.SUBTASK_A + bc.SUBTASK_B:
        solutions = kin.inverse(target)
        assert solutions
        np.testing.assert_allclose(kin.hand(*solutions[0]), target, atol=1e-9)


@pytest.mark.parametrize("task", ["A", "B"])
def test_oracle_reaches_every_target_within_a_few_movements(task):
    world = bc.ArmWorld(seed=1)
    world.set_task(bc.SUBTASK_A if task == "A" else bc.SUBTASK_B)
    state = world.reset()
    oracle = OracleAgent(world)
    reach_times = []
    last = -1
    for t in range(60):
        state = world.step(oracle.step(state))
        if world.info["reached"]:
            reach_times.append(t - last)
            last = t
    # The targets are 30 cm apart and each command moves one joint by at most 20 deg.
    assert len(reach_times) >= 10
    assert max(reach_times) <= 6


def test_oracle_rests_when_the_equilibrium_already_puts_the_hand_on_the_target():
    world = bc.ArmWorld(seed=0)
    oracle = OracleAgent(world)
    kin = oracle.kinematics
    angles = np.array(kin.inverse(bc.SUBTASK_A[1])[0])
    n, index = oracle.plan(angles, np.array(bc.SUBTASK_A[1]))
    assert n == 0 and not oracle.commands[index].any()
    n, _ = oracle.plan(angles, np.array([5.0, 5.0]))  # out of the arm's reach
    assert n is None


def _unmemoised_command(oracle, world):
    """The reference: the oracle's command from a fresh search (plan), no memo involved."""
    equilibrium = np.asarray(world.info["equilibrium"], dtype=float)
    _, index = oracle.plan(equilibrium, oracle.current_target())
    return oracle.commands[index]


def test_oracle_memo_issues_the_same_commands_as_a_fresh_search_every_step():
    world = bc.ArmWorld(seed=3)
    world.set_task(bc.SUBTASK_A)
    state = world.reset(seed=3)
    oracle = OracleAgent(world)
    reference = OracleAgent(world)
    rng = np.random.default_rng(0)
    random_commands = bc.single_bit_commands(world.command_mask)
    for t in range(400):
        if t == 200:
            world.set_task(bc.SUBTASK_B)  # new targets: memo keys with new target bytes
        expected = _unmemoised_command(reference, world)
        command = oracle.step(state)
        np.testing.assert_array_equal(command, expected)
        # Every fifth movement is random, so the oracle also replans from unplanned postures.
        state = world.step(random_commands[rng.integers(len(random_commands))] if t % 5 == 4 else command)
    assert 0 < len(oracle._plans) < 400  # plans were memoised and reused


def test_oracle_memo_starts_afresh_when_full():
    world = bc.ArmWorld(seed=0)
    state = world.reset(seed=0)
    oracle = OracleAgent(world)
    oracle.memo_size = 2
    rng = np.random.default_rng(1)
    random_commands = bc.single_bit_commands(world.command_mask)
    for _ in range(30):
        np.testing.assert_array_equal(oracle.step(state), _unmemoised_command(oracle, world))
        state = world.step(random_commands[rng.integers(len(random_commands))])
        assert len(oracle._plans) <= 2
    oracle.clear_plans()
    assert not oracle._plans
