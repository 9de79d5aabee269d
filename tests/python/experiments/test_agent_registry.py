"""The experiments' agent registry (becca_cpp.experiments.agents) and the public baseline hooks."""

import numpy as np
import pytest

import becca_cpp as bc
from becca_cpp import cli
from becca_cpp.baselines import QLearningAgent
from becca_cpp.experiments import agents, goals, reach


def test_every_seed_follows_the_one_rule():
    for experiment in ("reach", "goals", "corridor", "worlds"):
        for spec in agents.agents(experiment):
            expected = int(np.random.SeedSequence([7, spec.seed_stream]).generate_state(1)[0])
            assert agents.agent_seed(experiment, spec.name, 7) == expected
    # the streams the published numbers were made with
    assert agents.get("reach", "sl").seed_stream == 1 and agents.get("reach", "ppo").seed_stream == 8
    assert agents.get("goals", "slchain").seed_stream == 101 and agents.get("goals", "sl_view").seed_stream == 108
    assert agents.get("worlds", "default").seed_stream == agents.name_stream("default")
    assert agents.episode_seed(3, 0, 2) == agents.derive_seed(3, 1, 2) % 2 ** 31


def test_the_cli_and_the_experiments_read_the_registry():
    assert cli.REACH_AGENTS == agents.agent_names("reach", default_only=True)
    assert set(cli.REACH_RL_AGENTS) == set(reach.RL_AGENTS) == {"dqn", "ppo"}
    assert cli.GOALS_AGENTS == agents.agent_names("goals", default_only=True)
    assert cli.GOALS_AGENTS + cli.GOALS_RL_AGENTS == goals.AGENTS == agents.agent_names("goals")
    assert cli.GOALS_RL_AGENTS == ("her_dqn",)
    assert set(reach.AGENT_LABELS) == set(reach.AGENTS)
    help_text = cli.build_parser()._subparsers._group_actions[0].choices["reach"].format_help()
    for name in reach.AGENTS:
        assert name in help_text


def test_unknown_agent_names_the_choices():
    with pytest.raises(ValueError, match="choose from"):
        agents.get("goals", "nope")
    with pytest.raises(KeyError, match="unknown experiment"):
        agents.agents("nope")


def test_qlearning_goal_setter_switches_the_reward():
    world = bc.ArmWorld(seed=0)
    agent = QLearningAgent(world.n_bits, world.command_mask, world.goal_mask(), seed=0, epsilon=0.0)
    state = world.reset(seed=0)
    agent.step(state)
    everything = np.ones(world.n_bits, dtype=bool) & ~world.command_mask
    agent.goal = bc.Goal(state[np.newaxis, :] & everything)  # the state itself is now the goal
    agent.step(state)  # the reward test is the new goal's: a reward of 1 is backed up
    assert max(float(row.max()) for row in agent.table.values()) == pytest.approx(agent.alpha)
    agent.exploration = 1.0
    assert agent.exploration(10) == 1.0 and agent.epsilon is agent.exploration


def test_default_rel_is_the_default_with_contexts_within_the_relative_bits():
    world = bc.ArmWorld(seed=0)
    rel, parameters = reach.make_agent("default_rel", world, 0)
    default, _ = reach.make_agent("default", world, 0)
    mask = bc.Agent.context_mask_for(world, reach.DEFAULT_REL_CONTEXT)
    assert np.array_equal(rel.learned_context["within"], mask)
    assert parameters["within"]["bits"] == int(mask.sum())
    assert {k: v for k, v in rel.learned_context.items() if k != "within"} == default.learned_context
    assert repr(rel.planner) == repr(default.planner)
    assert dict(rel.engine.library.params) == dict(default.engine.library.params)
    assert "default_rel" in cli.REACH_AGENTS


def test_default_and_paper_are_the_agents_a_user_gets():
    world = bc.ArmWorld(seed=0)
    default, _ = reach.make_agent("default", world, 0)
    user = bc.Agent.for_world(bc.ArmWorld(seed=0), seed=0)
    assert repr(default.planner) == repr(user.planner)
    assert dict(default.engine.library.params) == dict(user.engine.library.params)
    goals_default, _ = goals.make_agent("default", world, 0)
    assert repr(goals_default.planner) == repr(user.planner)
    # "paper" is the former "sl": the same factory and the same seed stream, and "sl" still names it
    assert agents.get("reach", "sl").name == "paper"
    assert reach.agent_seed(3, "paper") == int(np.random.SeedSequence([3, 1]).generate_state(1)[0])
    assert {"default", "paper", "slc"} <= set(cli.REACH_AGENTS)
    parse = cli._agent_names(cli.REACH_AGENTS, cli.REACH_RL_AGENTS)
    assert parse("sl,random") == ["paper", "random"]
