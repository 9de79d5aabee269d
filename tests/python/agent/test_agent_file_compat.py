"""Agent files written by earlier code still load and continue exactly.

tests/python/data/agent_*.bca were written by the code at main fd435a9 (before the Planner
returned decisions and the Agent took grouped parameters), with
tests/python/data/make_agent_files.py; beside each file are the world state it was saved at
and, in agent_files_continuation.json, the 200 commands, decisions and events the saved agent
produced next. Loading a file with today's code must give the same 200 steps.
"""

import json
from pathlib import Path

import numpy as np
import pytest

import becca_cpp as bc
from corridor import Corridor
from grid import Grid

DATA = Path(__file__).resolve().parents[1] / "data"
EXPECTED = json.loads((DATA / "agent_files_continuation.json").read_text())
WORLDS = {"paper": lambda: Corridor(5), "learned": lambda: Corridor(5), "chains": lambda: Grid(size=4),
          "planner_object": lambda: Corridor(5)}


def _set_world(world, state):
    """Put a test world into the state an agent file was saved at."""
    if isinstance(world, Corridor):
        world.position = int(np.flatnonzero(state[:world.n_cells])[0])
    else:
        cell = int(np.flatnonzero(state[:world.n_cells])[0])
        world.position = divmod(cell, world.size)


@pytest.mark.parametrize("name", sorted(EXPECTED))
def test_an_agent_file_of_the_earlier_layout_loads_and_continues_exactly(name):
    agent = bc.Agent.load(DATA / f"agent_{name}.bca")
    state = np.load(DATA / f"agent_{name}_state.npy")
    world = WORLDS[name]()
    world.reset(seed=0)
    _set_world(world, state)
    expected = EXPECTED[name]
    commands, decisions, events = [], [], []
    for _ in range(len(expected["commands"])):
        command = agent.step(state)
        commands.append(np.flatnonzero(command).tolist())
        decisions.append(agent.last_decision)
        events.append(agent.last_event)
        state = world.step(command)
    assert commands == expected["commands"]
    assert decisions == expected["decisions"]
    assert events == expected["events"]
    assert len(agent.engine.library) == expected["library"]
    # written before the chain search's work budget: no bound, as the agent searched then
    if isinstance(agent.planner, bc.Planner):
        assert agent.planner.work_budget == 0


def test_a_planner_object_keeps_replan_and_chain_cache_through_a_file():
    # get_config names every constructor parameter of bc.Planner, so an agent made with a
    # configured Planner object is rebuilt with the same configuration.
    world = Corridor(5)
    agent = bc.Agent(world.n_bits, world.command_mask, world.goal_mask(), seed=0,
                     planner=bc.Planner(replan=True, chains=True, chain_cache=True, discount=0.7, work_budget=500))
    loaded = bc.Agent.from_bytes(agent.to_bytes())
    assert (loaded.planner.replan, loaded.planner.chain_cache, loaded.planner.discount) == (True, True, 0.7)
    assert loaded.planner.work_budget == 500
    assert repr(loaded.planner) == repr(agent.planner)
