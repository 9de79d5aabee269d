"""The corridor experiment: agents on a short 1-D corridor, seconds per job (the sweep's
``experiment = "corridor"``, docs/sweeps.md), for quick sweeps and tests.

The world is :class:`becca_cpp.worlds.BareCorridor` (the goal the far cell's bit); the agents
are the registry's ``"corridor"`` entries (:mod:`.agents`). One job runs one agent on one seed
for ``iterations`` steps from one reset and counts the goals reached per block of ``block``
iterations.
"""

from __future__ import annotations

from typing import List, Mapping

from .._core import MAX_BITS
from ..loop import run
from ..results.kinds import ExperimentKind, positive_int
from ..worlds import BareCorridor
from .agents import agent_names, agent_seed, make_agent

__all__ = ["AGENTS", "KIND", "sweep_job", "check_config", "cells"]

AGENTS = agent_names("corridor")  # the registry's "corridor" entries (experiments/agents.py)


def cells(value) -> int:
    """A corridor's cells: its state is cells + 2 bits, within the engine's MAX_BITS."""
    n = positive_int(value)
    if not 2 <= n <= MAX_BITS - 2:
        raise ValueError(f"expected 2 to {MAX_BITS - 2} cells (the state holds cells + 2 bits), got {value!r}")
    return n


def _agent(name: str, world, seed: int, parameters: Mapping):
    return make_agent("corridor", name, world, seed, **parameters)[0]


def sweep_job(config: dict, seed: int) -> List[dict]:
    """One (agent, seed) job on the corridor: goals per block of ``block`` iterations."""
    options = config["options"]
    world = BareCorridor(options["cells"])
    # The experiments' one rule: the agent's own seed from (seed, its stream; experiments/agents.py).
    agent = _agent(config["agent"], world, agent_seed("corridor", config["agent"], seed), config["parameters"])
    state = world.reset(seed=int(seed))
    rows = []
    for i in range(options["iterations"] // options["block"]):
        record = run(world, agent, options["block"], reset=False, state=state)
        state = record.final_state
        rows.append({"block": i + 1, "first_iteration": i * options["block"], "goals": int(record.reached.sum())})
    return rows


def check_config(config: dict) -> None:
    """Refuse a bad configuration before a sweep runs (builds the agent once)."""
    options = config["options"]
    if options["iterations"] % options["block"]:
        raise ValueError("options.iterations must be a multiple of options.block")
    _agent(config["agent"], BareCorridor(options["cells"]), 0, config["parameters"])


def sweep_blocks(options) -> int:
    """The blocks one sweep job writes (one row each)."""
    return options["iterations"] // options["block"]


KIND = ExperimentKind(
    "corridor", sweep_job, AGENTS, metrics=("goals",),
    # 5 cells: the tests' corridor; 2,000 iterations in blocks of 200: 10 blocks, 0.1-0.2 s
    # per job (measured: sl 0.22 s, qlearning 0.13 s, random 0.07 s on a loaded core)
    options={"cells": (5, cells), "iterations": (2000, positive_int), "block": (200, positive_int)},
    check=check_config, blocks=sweep_blocks,
    description="a 1-D corridor (goal at the far end), one row per block")
