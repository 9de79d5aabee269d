"""Experiment kinds a sweep can run: a registry of ``(config, seed) -> rows`` functions.

An :class:`ExperimentKind` is everything the sweep needs to know about an experiment:

- ``run(config, seed) -> list of row dicts``: one job. ``config`` is ``{"agent": name,
  "parameters": {...}, "options": {...}}``; every row has an int ``block`` (1-based) and the
  kind's metric columns. It must be a top-level function (it is pickled to worker processes
  and to Ray workers) and deterministic: its numbers depend only on ``config`` and ``seed``.
- ``agents``: the agent names it knows; ``metrics``: the numeric row columns a selection
  criterion may use; ``options``: name -> (default, check) for the ``[options]`` table.
- ``check(config)`` (optional): refuse bad agent parameters before any job runs (cheap).

Built in: ``reach`` (the paper's reaching experiment, :mod:`becca_cpp.experiments.reach`),
``goals`` (novel goals, :mod:`becca_cpp.experiments.goals`) and ``corridor`` (a 1-D corridor
world, seconds per job; :mod:`.corridor`). More kinds come in with :func:`register_kind`, or
from a sweep file naming ``experiment = "package.module:attribute"`` (an ExperimentKind).
"""

from __future__ import annotations

import importlib
import math
from dataclasses import dataclass, field
from typing import Any, Callable, Dict, List, Mapping, Optional, Tuple

from .spec import SpecError

__all__ = ["ExperimentKind", "KINDS", "register_kind", "get_kind"]


def _check_options(given: Mapping, definitions: Mapping[str, Tuple[Any, Callable]]) -> dict:
    """``given`` completed with the defaults, each value passed through its check."""
    for name in given:
        if name not in definitions:
            raise SpecError(f"options.{name}: unknown option (expected one of: {', '.join(definitions)})")
    out = {}
    for name, (default, check) in definitions.items():
        if name in given:
            try:
                out[name] = check(given[name])
            except (TypeError, ValueError) as error:
                raise SpecError(f"options.{name}: {error}") from None
        elif default is not None:
            out[name] = default
    return out


def no_check(config: dict) -> None:
    """The default ``check``: accept every configuration (the jobs report bad ones)."""


@dataclass(frozen=True)
class ExperimentKind:
    """An experiment a sweep can run (see the module docstring for each field)."""

    name: str
    run: Callable[[dict, int], List[dict]]
    agents: Tuple[str, ...]
    metrics: Tuple[str, ...] = ("goals",)
    options: Dict[str, Tuple[Any, Callable]] = field(default_factory=dict)
    check: Callable[[dict], None] = no_check
    version: str = "1"   # part of every job's key: bump it when the rows of a job change
    description: str = ""

    def resolve_options(self, given: Mapping) -> dict:
        """The options with their defaults filled in; SpecError names a bad one."""
        return _check_options(given, self.options)


KINDS: Dict[str, ExperimentKind] = {}


def register_kind(kind: ExperimentKind, replace: bool = False) -> ExperimentKind:
    """Add ``kind`` to the registry under ``kind.name`` (ValueError if taken, unless ``replace``)."""
    if not isinstance(kind, ExperimentKind):
        raise TypeError(f"expected an ExperimentKind, got {kind!r}")
    if kind.name in KINDS and not replace:
        raise ValueError(f"an experiment kind named {kind.name!r} is already registered")
    KINDS[kind.name] = kind
    return kind


def get_kind(name: str) -> ExperimentKind:
    """The registered kind ``name``, or the ExperimentKind at ``"module:attribute"``."""
    if ":" in name:
        module, _, attribute = name.partition(":")
        if not module or not attribute:
            raise ImportError(f"the experiment {name!r} names no module or no attribute; expected \"module:attribute\"")
        try:
            kind = getattr(importlib.import_module(module), attribute)
        except ImportError as error:
            raise ImportError(f"cannot import {module!r} for the experiment {name!r}: {error}") from None
        except AttributeError:
            raise AttributeError(f"module {module!r} has no attribute {attribute!r}") from None
        if not isinstance(kind, ExperimentKind):
            raise TypeError(f"{name!r} is not an ExperimentKind")
        return kind
    if name not in KINDS:
        raise KeyError(f"unknown experiment {name!r}; registered: {', '.join(sorted(KINDS))}, "
                       "or \"module:attribute\" naming an ExperimentKind")
    return KINDS[name]


# --------------------------------------------------------------------------------------------
# Option checks


def positive_number(value) -> float:
    if isinstance(value, bool) or not isinstance(value, (int, float)) or not (value > 0 and math.isfinite(value)):
        raise ValueError(f"expected a positive number, got {value!r}")
    return float(value)


def positive_int(value) -> int:
    if isinstance(value, bool) or not isinstance(value, int) or value < 1:
        raise ValueError(f"expected a positive integer, got {value!r}")
    return int(value)


def corridor_cells(value) -> int:
    """A corridor's cells: its state is cells + 2 bits, within the engine's MAX_BITS."""
    from .._core import MAX_BITS

    cells = positive_int(value)
    if not 2 <= cells <= MAX_BITS - 2:
        raise ValueError(f"expected 2 to {MAX_BITS - 2} cells (the state holds cells + 2 bits), got {value!r}")
    return cells


def one_of(*choices):
    def check(value):
        if value not in choices:
            raise ValueError(f"expected one of {', '.join(map(repr, choices))}, got {value!r}")
        return value
    return check


def _overrides(config: Mapping) -> tuple:
    return tuple(sorted(dict(config["parameters"]).items()))


# --------------------------------------------------------------------------------------------
# reach: the paper's reaching experiment (experiments/reach.py), one row per block


def run_reach(config: dict, seed: int) -> List[dict]:
    """One (agent, seed) job of ``becca reach``: goals, memory and exploration per block."""
    from ..experiments import reach

    options = config["options"]
    protocol = reach.Protocol.named(options.get("protocol") or "paper", scale=options["scale"],
                                    block=options.get("block"))
    job = reach.Job(config["agent"], int(seed), protocol, engine_dir=None, record_paths=False,
                    agent_options=_overrides(config))
    return reach_rows(reach.run_job(job), protocol)


def reach_rows(record: dict, protocol) -> List[dict]:
    """The rows of one ``becca reach`` job record (:func:`.reach.run_job`), one per block."""
    epochs = protocol.block_epochs()
    explored = record.get("explore_fraction_per_block") or [None] * protocol.n_blocks
    return [{"block": i + 1, "epoch": epochs[i], "first_iteration": i * protocol.block,
             "goals": int(goals), "memory": record["memory_per_block"][i], "explore_fraction": explored[i]}
            for i, goals in enumerate(record["goals_per_block"])]


def reach_options(protocol) -> Optional[dict]:
    """The ``reach`` options that give ``protocol``, or None if no options do.

    ``{"scale": s}`` when ``Protocol.paper(scale=s) == protocol``, else ``{"scale": s, "block": b}``
    when ``Protocol.paper(scale=s, block=b)`` is it; ``s`` is read off the first epoch or the block.
    A protocol other than the paper's (``Protocol.named``) adds ``"protocol": its name`` (the
    paper's is the option's absence, so the paper's job keys stay as they were)."""
    from ..experiments import reach

    name = getattr(protocol, "name", "paper")
    extra = {} if name == "paper" else {"protocol": name}
    first = protocol.epochs[0].iterations
    scales = (first / 10_000, protocol.block / 1000)
    for scale, block in [(s, None) for s in scales] + [(s, protocol.block) for s in scales]:
        try:
            if reach.Protocol.named(name, scale=scale, block=block) == protocol:
                return {"scale": scale, **extra} if block is None else {"scale": scale, "block": block, **extra}
        except ValueError:
            pass
    return None


def _check_reach(config: dict) -> None:
    import becca_cpp as bc
    from ..experiments import reach

    world = bc.ArmWorld(seed=0)
    reach.make_agent(config["agent"], world, 0, **dict(config["parameters"]))


def _reach_block(value) -> int:
    return positive_int(value)


# --------------------------------------------------------------------------------------------
# goals: novel goals after a learning period (experiments/goals.py), one row per novel goal


def run_goals(config: dict, seed: int) -> List[dict]:
    """One (agent, seed) job of ``becca goals``; block k is the k-th novel goal's phase."""
    from ..experiments import goals

    options = config["options"]
    protocol = goals.GoalsProtocol.scaled(options["scale"], options["learning"])
    record = goals.run_goals_job(goals.GoalsJob(config["agent"], int(seed), protocol,
                                                agent_options=_overrides(config)))
    return goals_rows(record, protocol)


def goals_rows(record: dict, protocol) -> List[dict]:
    """The rows of one ``becca goals`` job record (:func:`.goals.run_goals_job`), one per novel goal."""
    return [{"block": i + 1, "goal": g["goal"], "goal_kind": g["kind"], "goals": int(g["reaches"]),
             "goals_per_1000": g["goals_per_1000"],
             # never reached: censored at the phase length (a lower bound), flagged by reached_once
             "first_reach": g["first_reach"] if g["first_reach"] is not None else protocol.goal_iterations,
             "reached_once": g["first_reach"] is not None,
             "learning_reaches": record["learning_reaches"], "library_size": record["library_size"]}
            for i, g in enumerate(record["goals"])]


def goals_options(protocol) -> Optional[dict]:
    """The ``goals`` options that give ``protocol`` (``GoalsProtocol.scaled``), or None."""
    from ..experiments import goals

    for scale in (protocol.goal_iterations / 2000, protocol.learning_iterations / 5000):
        try:
            if goals.GoalsProtocol.scaled(scale, protocol.learning) == protocol:
                return {"scale": scale, "learning": protocol.learning}
        except ValueError:
            pass
    return None


def _check_goals(config: dict) -> None:
    import becca_cpp as bc
    from ..experiments import goals

    world = bc.ArmWorld(seed=0)
    goals.make_agent(config["agent"], world, 0, **dict(config["parameters"]))


# --------------------------------------------------------------------------------------------
# corridor: a 1-D corridor (sweep/corridor.py); seconds per job, for quick sweeps and tests

def _corridor_agents():
    from ..experiments.agents import agent_names
    return agent_names("corridor")


CORRIDOR_AGENTS = _corridor_agents()  # the registry's "corridor" entries (experiments/agents.py)


def _corridor_agent(name: str, world, seed: int, parameters: Mapping):
    from ..experiments.agents import make_agent
    return make_agent("corridor", name, world, seed, **parameters)[0]


def run_corridor(config: dict, seed: int) -> List[dict]:
    """One (agent, seed) job on the corridor: goals per block of ``block`` iterations."""
    from becca_cpp.loop import run
    from .corridor import Corridor

    options = config["options"]
    world = Corridor(options["cells"])
    # The experiments' one rule: the agent's own seed from (seed, its stream; experiments/agents.py).
    from ..experiments.agents import agent_seed as registry_seed
    agent_seed = registry_seed("corridor", config["agent"], seed)
    agent = _corridor_agent(config["agent"], world, agent_seed, config["parameters"])
    state = world.reset(seed=int(seed))
    rows = []
    for i in range(options["iterations"] // options["block"]):
        record = run(world, agent, options["block"], reset=False, state=state)
        state = record.final_state
        rows.append({"block": i + 1, "first_iteration": i * options["block"], "goals": int(record.reached.sum())})
    return rows


def _check_corridor(config: dict) -> None:
    from .corridor import Corridor

    options = config["options"]
    if options["iterations"] % options["block"]:
        raise ValueError("options.iterations must be a multiple of options.block")
    _corridor_agent(config["agent"], Corridor(options["cells"]), 0, config["parameters"])


def _builtin_kinds() -> None:
    from ..experiments import goals, reach

    register_kind(ExperimentKind(
        "reach", run_reach, tuple(a for a in reach.AGENTS if a not in reach.RL_AGENTS) + ("sl",),  # "sl": paper
        metrics=("goals", "memory", "explore_fraction"),
        # scale 1.0 and block 1000 * scale: the paper's protocol (Sec. II.D), as `becca reach`
        # protocol: absent = "paper"; "changes" (experiments/protocols.py), as `becca reach --protocol`
        options={"scale": (1.0, positive_number), "block": (None, _reach_block),
                 "protocol": (None, one_of(*reach.protocol_registry.protocol_names()))},
        check=_check_reach,
        description="the paper's reaching experiment (A1 / B / A2), one row per block"), replace=True)
    register_kind(ExperimentKind(
        "goals", run_goals, tuple(goals.AGENTS),
        metrics=("goals", "goals_per_1000", "first_reach"),
        # scale 1.0: 5,000 learning iterations and 2,000 per goal, as `becca goals`
        options={"scale": (1.0, positive_number), "learning": ("reach", one_of(*goals.LEARNING))},
        check=_check_goals,
        description="novel goals after a learning period, one row per novel goal"), replace=True)
    register_kind(ExperimentKind(
        "corridor", run_corridor, CORRIDOR_AGENTS, metrics=("goals",),
        # 5 cells: the tests' corridor; 2,000 iterations in blocks of 200: 10 blocks, 0.1-0.2 s
        # per job (measured: sl 0.22 s, qlearning 0.13 s, random 0.07 s on a loaded core)
        options={"cells": (5, corridor_cells), "iterations": (2000, positive_int), "block": (200, positive_int)},
        check=_check_corridor,
        description="a 1-D corridor (goal at the far end), one row per block"), replace=True)


_builtin_kinds()
