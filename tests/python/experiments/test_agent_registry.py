"""The experiments' agent registry (becca_cpp.experiments.agents) and the public baseline hooks."""

import argparse

import numpy as np
import pytest

import becca_cpp as bc
from becca_cpp import cli
from becca_cpp.baselines import QLearningAgent
from becca_cpp.experiments import agents, goals, reach, worlds


def test_every_seed_follows_the_one_rule():
    for experiment in ("reach", "goals", "corridor", "worlds"):
        for spec in agents.agents(experiment):
            expected = int(np.random.SeedSequence([7, spec.seed_stream]).generate_state(1)[0])
            assert agents.agent_seed(experiment, spec.name, 7) == expected
    # the streams the published numbers were made with
    assert agents.get("reach", "paper").seed_stream == 1 and agents.get("reach", "ppo").seed_stream == 8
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


def test_every_name_resolves_to_its_own_entry_once():
    for experiment in ("reach", "goals", "corridor", "worlds"):
        names = agents.agent_names(experiment)
        assert len(names) == len(set(names)), experiment  # one entry per name
        for name in names:
            spec = agents.get(experiment, name)
            assert spec.name == name and spec.label and spec.description
            assert spec.family in ("sl", "baseline", "rl")
            assert (spec.make is None) == (spec.family == "rl")
    # the worlds suite's entries: its four base agents, three Q-learning schedules, one per variant
    worlds_names = agents.agent_names("worlds")
    assert worlds_names[:4] == ("default", "paper", "qlearning", "random")
    assert set(agents.VARIANTS) <= set(worlds_names)
    assert len(worlds_names) == 7 + len(agents.VARIANTS)
    assert worlds.AGENTS == ("default", "paper", "qlearning", "random") + tuple(agents.VARIANTS)
    assert worlds.VARIANTS is agents.VARIANTS


def test_a_variant_is_the_paper_agent_with_its_parameters():
    world = bc.ArmWorld(seed=0)
    agent, parameters = agents.make_agent("worlds", "all16", world, 0)
    assert parameters == {"learned_context": {}, "max_length": 16}
    assert dict(agent.engine.library.params)["max_length"] == 16


def test_unknown_agent_names_the_choices():
    for experiment in ("reach", "goals", "corridor", "worlds"):
        with pytest.raises(ValueError, match="unknown agent 'nope'; choose from ") as error:
            agents.get(experiment, "nope")
        for name in agents.agent_names(experiment):
            assert name in str(error.value)
    with pytest.raises(KeyError, match="unknown experiment 'nope'; the registry holds corridor, goals, reach, worlds"):
        agents.agents("nope")


def test_a_renamed_agent_names_its_new_name():
    with pytest.raises(ValueError, match="agent 'sl' of reach is now named 'paper'"):
        agents.get("reach", "sl")
    with pytest.raises(ValueError, match="now named 'paper'"):
        reach.make_agent("sl", bc.ArmWorld(seed=0), 0)
    parse = cli._agent_names(cli.REACH_AGENTS, cli.REACH_RL_AGENTS)
    with pytest.raises(argparse.ArgumentTypeError, match="agent 'sl' is now named 'paper'"):
        parse("sl,random")
    assert agents.get("goals", "sl").name == "sl"  # becca goals' own sl is another agent, not renamed
    assert agents.get("corridor", "sl").name == "sl"


def test_worlds_cli_refuses_an_unknown_agent(capsys):
    with pytest.raises(SystemExit):
        worlds.main(["--agents", "default,nope", "--worlds", "grid", "--seeds", "0"])
    assert "--agents: unknown agent 'nope'; choose from default, paper" in capsys.readouterr().err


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
    # "paper" is the former "sl": the same factory and the same seed stream
    assert reach.agent_seed(3, "paper") == int(np.random.SeedSequence([3, 1]).generate_state(1)[0])
    assert {"default", "paper", "slc"} <= set(cli.REACH_AGENTS)
    parse = cli._agent_names(cli.REACH_AGENTS, cli.REACH_RL_AGENTS)
    assert parse("paper,random,paper") == ["paper", "random"]
