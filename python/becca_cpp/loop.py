"""The BECCA loop: the World senses, the agent decides, the World moves (paper, II-D).

"As currently implemented in MATLAB, BECCA is structured as an iterative loop" with
typically one movement per iteration; :func:`run` is that loop. It works with any World (see
:mod:`becca_cpp.world`) and any controller with ``step(state) -> command`` (the Agent, the
baselines), and returns what happened at every iteration as numpy arrays.
"""

from __future__ import annotations

import logging
import numbers
import sys
import time
from dataclasses import dataclass, field
from typing import Callable, Dict, Optional

import numpy as np

from ._optional import lab_import
from .world import check_world

__all__ = ["RunRecord", "run", "goals_per_block"]

# Diagnostics go to this logger (a child of "becca_cpp"), never to print, so an application
# can silence or route them: logging.getLogger("becca_cpp").setLevel(logging.ERROR).
_log = logging.getLogger(__name__)


def goals_per_block(reached, block: int = 1000) -> np.ndarray:
    """Number of goals reached in each complete block of ``block`` iterations (paper, Fig. 4).

    ``reached`` is a 1-D bool array (or 0/1 values; anything else is a ValueError), one entry
    per iteration. An incomplete last block is left out, so every count covers the same
    number of iterations. Returns an int array.
    """
    reached = np.asarray(reached)
    if reached.ndim != 1:
        raise ValueError(f"reached: expected a 1-D array, got shape {reached.shape}")
    if not isinstance(block, numbers.Integral) or isinstance(block, bool) or block < 1:
        raise ValueError(f"block: expected a positive int (iterations), got {block!r}")
    if reached.dtype != bool and not np.isin(reached, (0, 1)).all():
        # NaN or counts would otherwise turn into nonsense sums (NaN cast to int64 is INT64_MIN)
        raise ValueError("reached: expected bools or 0/1 values (one per iteration)")
    n_blocks = reached.size // block
    return reached[: n_blocks * block].reshape(n_blocks, block).sum(axis=1, dtype=np.int64)


@dataclass
class RunRecord:
    """What happened in a run, one entry per iteration ``t``.

    Attributes
    ----------
    reached : bool (T,)
        The goal was reached by the state that iteration ``t``'s command led to:
        ``world.info["reached"]`` when the world reports it, else the goal (``run``'s ``goal``
        or ``agent.goal``) is satisfied by that state.
    commands : bool (T, n_bits)
        The command issued at iteration ``t``.
    events : str (T,) or None
        ``agent.last_event`` after the agent's step: the engine's event for the state the
        agent observed at the start of iteration ``t``. None if the agent has no such member.
    decisions : str (T,) or None
        ``agent.last_decision`` (the Planner's decision: "follow", "continue",
        "explore_unfamiliar", "explore_no_plan", "explore_epsilon"), or None.
    info : dict of name -> array (T, ...)
        Every numeric field of ``world.info`` (as found after the first step) stacked over
        iterations, e.g. for ArmWorld ``hand`` (T, 2), ``target`` (T, 2), ``joint_angles``
        (T, 2), ``distance`` (T,). Empty if the world has no ``info``. A value missing at some
        iteration is NaN (float fields) or 0 (others).
    final_state : bool (n_bits,)
        The last state, to continue with ``run(..., reset=False, state=record.final_state)``.
    seconds, world_seconds, agent_seconds : float
        Wall-clock time of the whole run, of ``world.step`` calls, of ``agent.step`` calls.
    """

    reached: np.ndarray
    commands: np.ndarray
    events: Optional[np.ndarray]
    decisions: Optional[np.ndarray]
    info: Dict[str, np.ndarray] = field(default_factory=dict)
    final_state: Optional[np.ndarray] = None
    seconds: float = 0.0
    world_seconds: float = 0.0
    agent_seconds: float = 0.0

    def __len__(self) -> int:
        return int(self.reached.size)

    def goals_per_block(self, block: int = 1000) -> np.ndarray:
        """Goals reached per complete block of ``block`` iterations (see :func:`goals_per_block`)."""
        return goals_per_block(self.reached, block)


def _info_arrays(info, iterations):
    """Preallocate one array per numeric field of the first ``info`` dict."""
    arrays = {}
    for name, value in info.items():
        try:
            value = np.asarray(value)
        except Exception:  # an odd object in info: not something to log
            continue
        if value.dtype.kind not in "biuf" or value.dtype == object:
            continue
        if value.dtype.kind == "f":
            arrays[name] = np.full((iterations,) + value.shape, np.nan, dtype=value.dtype)
        else:
            arrays[name] = np.zeros((iterations,) + value.shape, dtype=value.dtype)
    return arrays


def _progress_bar(iterations: int):
    """The tqdm bar of ``run(..., progress=...)`` (stderr, like ``becca reach``'s)."""
    tqdm = lab_import("tqdm", "run(..., progress=True)").tqdm
    return tqdm(total=iterations, unit="it", unit_scale=True, desc="becca run", file=sys.stderr,
                smoothing=0.1, mininterval=0.5)


def run(world, agent, iterations: int, *, seed: Optional[int] = None, reset: bool = True,
        progress=False, on_step: Optional[Callable] = None, goal=None, state=None) -> RunRecord:
    """Run the BECCA loop for ``iterations`` iterations and record every one.

    Each iteration: ``command = agent.step(state)``, then ``state = world.step(command)``.

    Parameters
    ----------
    world : World
        Anything with ``n_bits``, ``command_mask``, ``reset(seed=None)`` and ``step(command)``.
    agent : any object with ``step(state) -> command``
        The Agent, a baseline, or your own controller. If it has ``reset()``, it is called
        when the world is reset.
    iterations : int >= 0
    seed : int or None, keyword, default None
        Passed to ``world.reset(seed=seed)``; only with ``reset=True``.
    reset : bool, keyword, default True
        Reset the world (and the agent's episode memory) first. With False the run
        continues from ``state`` (or ``world.state`` if the world has it): use this to chain
        runs on one world, e.g. the paper's A1 / B / A2 epochs.
    progress : bool or int, keyword, default False
        Show a progress bar (tqdm, on stderr) with the goals reached in the last 1000
        iterations; an int updates it every ``progress`` iterations instead of every 1000.
    on_step : callable (t, state, command) -> bool or None, keyword, default None
        Called after each world step with the new state; returning True stops the run early
        (the record then has the iterations done so far).
    goal : bc.Goal or None, keyword, default None
        Used for ``reached`` when the world has no ``info["reached"]``; defaults to the
        agent's current ``agent.goal`` at each iteration.
    state : bool array (n_bits,) or None, keyword, default None
        The state to continue from when ``reset=False``.

    Returns
    -------
    RunRecord
    """
    check_world(world)
    if not isinstance(iterations, numbers.Integral) or isinstance(iterations, bool) or iterations < 0:
        raise ValueError(f"iterations: expected an int >= 0, got {iterations!r}")
    if not callable(getattr(agent, "step", None)):
        raise ValueError(f"agent: expected an object with step(state) -> command, got {agent!r}")
    if isinstance(progress, bool):
        progress_every = 1000 if progress else 0
    elif isinstance(progress, numbers.Integral) and progress > 0:
        progress_every = int(progress)
    else:
        raise ValueError(f"progress: expected a bool or a positive int, got {progress!r}")
    if on_step is not None and not callable(on_step):
        raise ValueError(f"on_step: expected a callable (t, state, command), got {on_step!r}")
    # reached falls back to a goal: the fixed goal= if given, else the agent's current goal
    # (read every iteration, since the agent may change it).
    # (an agent with a hazard and no goal counts as having one: it reaches nothing until it has a goal)
    agent_has_goal = goal is None and (getattr(agent, "goal", None) is not None
                                       or getattr(agent, "hazard", None) is not None)
    if goal is not None and not callable(getattr(goal, "satisfied", None)):
        raise ValueError(f"goal: expected a bc.Goal (with satisfied(state)), got {goal!r}")
    if goal is None and not agent_has_goal and not hasattr(world, "info"):
        raise ValueError("run: cannot tell when the goal is reached: the world has no info['reached'] "
                         "and neither goal= nor agent.goal is given")

    n_bits = int(world.n_bits)
    iterations = int(iterations)
    if reset:
        state = world.reset() if seed is None else world.reset(seed=seed)
        agent_reset = getattr(agent, "reset", None)
        if callable(agent_reset):
            agent_reset()
    else:
        if seed is not None:
            raise ValueError("seed: only used when the world is reset (reset=True)")
        if state is None:
            state = getattr(world, "state", None)
            state = state() if callable(state) else state
        if state is None:
            raise ValueError("state: with reset=False pass the state to continue from "
                             "(e.g. state=previous_record.final_state)")
    state = np.asarray(state)
    if state.shape != (n_bits,):
        raise ValueError(f"state: expected shape ({n_bits},), got {state.shape}")

    reached = np.zeros(iterations, dtype=bool)
    commands = np.zeros((iterations, n_bits), dtype=bool)
    has_event = hasattr(agent, "last_event")
    has_decision = hasattr(agent, "last_decision")
    # Events and decisions are gathered in lists (an append is cheaper than a numpy string
    # store) and become arrays at the end; strings are immutable, so nothing is aliased.
    events, decisions = [], []
    info_fields = None  # [(name, array)] of the numeric info fields, set at the first iteration
    info_arrays = None
    info_problems = set()
    reached_from_info = False
    bar = _progress_bar(iterations) if progress_every else None

    agent_step, world_step = agent.step, world.step
    clock = time.perf_counter
    start = clock()
    world_seconds = agent_seconds = 0.0
    done = iterations
    try:
        for t in range(iterations):
            t0 = clock()
            command = agent_step(state)
            t1 = clock()
            state = world_step(command)
            t2 = clock()
            agent_seconds += t1 - t0
            world_seconds += t2 - t1
            commands[t] = command
            if has_event:
                events.append(agent.last_event or "")
            if has_decision:
                decisions.append(agent.last_decision or "")

            info = getattr(world, "info", None)
            if info_arrays is None:  # first iteration: decide where "reached" comes from
                info_arrays = _info_arrays(info, iterations) if isinstance(info, dict) else {}
                info_fields = list(info_arrays.items())
                reached_from_info = isinstance(info, dict) and "reached" in info
                if not reached_from_info and goal is None and not agent_has_goal:
                    raise ValueError("run: cannot tell when the goal is reached: world.info has no 'reached' "
                                     "and neither goal= nor agent.goal is given")
                if isinstance(info, dict) and len(info_arrays) < len(info):
                    _log.debug("run: world.info fields not recorded (not numeric): %s",
                               ", ".join(str(name) for name in info if name not in info_arrays))
            if info_fields and isinstance(info, dict):
                for name, array in info_fields:
                    try:
                        array[t] = info[name]
                    except (KeyError, ValueError, TypeError):
                        # missing or changed shape: leave NaN / 0 (and say so once per field)
                        if name not in info_problems:
                            info_problems.add(name)
                            _log.debug("run: world.info[%r] is missing or not of its first shape at "
                                       "iteration %d; recorded as NaN (float) / 0 there", name, t)
            if reached_from_info:
                reached[t] = bool(info["reached"])
            else:
                target = agent.goal if agent_has_goal else goal
                reached[t] = target is not None and target.satisfied(state)

            if bar is not None and (t + 1) % progress_every == 0:
                recent = int(reached[t + 1 - progress_every: t + 1].sum())
                bar.set_postfix_str(f"{recent} goals in the last {progress_every}", refresh=False)
                bar.update(progress_every)
            if on_step is not None and on_step(t, state, command):
                done = t + 1
                break
        if bar is not None:
            bar.update(done - bar.n)  # the iterations after the last full update
    finally:
        if bar is not None:
            bar.close()

    seconds = clock() - start
    record = RunRecord(
        reached=reached[:done], commands=commands[:done],
        events=np.array(events, dtype="<U16") if has_event else None,
        decisions=np.array(decisions, dtype="<U20") if has_decision else None,
        info={name: array[:done] for name, array in (info_arrays or {}).items()},
        final_state=np.array(state, dtype=bool),
        seconds=seconds, world_seconds=world_seconds, agent_seconds=agent_seconds)
    _log.debug("run: %d iterations in %.3f s (world %.3f s, agent %.3f s), %d goals reached",
               done, seconds, world_seconds, agent_seconds, int(record.reached.sum()))
    return record
