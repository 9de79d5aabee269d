"""The Planner's types: the exploration schedule, the decision kinds and the Decision, and the
checks of a saved state's integers (shared by the Python rule, _planner_py, and bc.Planner).

The classes keep ``becca_cpp._planner_py`` as their module name (where they were first defined,
and where that module still exports them), so that pickles name the module they always named.
"""

from __future__ import annotations

import math
import numbers
from typing import Callable, NamedTuple, Optional, Tuple

import numpy as np

from ._core import MAX_SEQUENCE_LENGTH, Goal


class ExplorationSchedule:
    """Probability of exploring although a good plan is available, as a function of the step.

    ``epsilon(step) = end + (start - end) * 0.5 ** (step / half_life)``: it starts at
    ``start`` and halves its distance to ``end`` every ``half_life`` steps. ``step`` counts
    the Planner's decisions (one per agent step) since the Planner was made.

    This is only the *extra* exploration: the Planner always explores when the state is
    unfamiliar or no plan is good enough, whatever the schedule says.

    Parameters
    ----------
    start : float in [0, 1], default 0.3
        Exploration probability at step 0. Early plans are few and short-sighted; nearly one
        decision in three off-plan keeps finding other routes to the goal. On the corridor
        test world (docs/lab/rounds/round00.md, "Tuning") 0.3 reached as many goals late in the run as 0.1
        and got stuck less often across seeds.
    end : float in [0, 1], default 0.05
        Long-run exploration probability: a little babbling never stops, so a plan that has
        become worse than an alternative can still be found out (same measurement).
    half_life : float > 0, steps, default 2000.0
        Steps for the distance to ``end`` to halve; 2000 steps is two of the paper's
        1000-iteration blocks, so exploration has mostly settled by the end of the paper's
        10,000-iteration epoch A1.
    """

    def __init__(self, start: float = 0.3, end: float = 0.05, half_life: float = 2000.0):
        for name, value in (("start", start), ("end", end)):
            if not isinstance(value, numbers.Real) or not 0.0 <= float(value) <= 1.0:
                raise ValueError(f"ExplorationSchedule.{name}: expected a probability in [0, 1], got {value!r}")
        if not isinstance(half_life, numbers.Real) or not float(half_life) > 0.0 or math.isinf(half_life):
            raise ValueError(f"ExplorationSchedule.half_life: expected a finite number of steps > 0, got {half_life!r}")
        self.start = float(start)
        self.end = float(end)
        self.half_life = float(half_life)

    @classmethod
    def constant(cls, epsilon: float) -> "ExplorationSchedule":
        """A schedule that is ``epsilon`` at every step."""
        return cls(start=epsilon, end=epsilon, half_life=1.0)

    def __call__(self, step: int) -> float:
        """The exploration probability at decision number ``step`` (0-based)."""
        if self.start == self.end:
            return self.start
        return self.end + (self.start - self.end) * 0.5 ** (step / self.half_life)

    def __repr__(self) -> str:
        return f"ExplorationSchedule(start={self.start}, end={self.end}, half_life={self.half_life})"


def _as_schedule(exploration) -> Callable[[int], float]:
    """Accept an ExplorationSchedule, a constant probability, or any callable step -> float."""
    if exploration is None:
        return ExplorationSchedule()
    if isinstance(exploration, ExplorationSchedule):
        return exploration
    if isinstance(exploration, numbers.Real) and not isinstance(exploration, bool):
        return ExplorationSchedule.constant(float(exploration))
    if callable(exploration):
        return exploration
    raise ValueError(f"exploration: expected an ExplorationSchedule, a probability or a callable "
                     f"step -> probability, got {exploration!r}")


# Bounds of a saved Planner's state (set_state): ids are the engine's int64s; a counter may
# be at most 2**62, which leaves 2**62 steps before it could leave the int64 range.
_MAX_STATE_INT = 2 ** 63 - 1
_MAX_COUNTER = 2 ** 62
_MISSING = object()


def _checked_int(value, name: str, low: int, high: int) -> int:
    """``value`` as an int if it is one (not a bool) from ``low`` to ``high``; else ValueError."""
    if isinstance(value, (bool, np.bool_)) or not isinstance(value, numbers.Integral) or not low <= value <= high:
        raise ValueError(f"planner state: {name!r} must be an int from {low} to {high}, got {value!r}")
    return int(value)


def _state_int(state: dict, key: str, default=_MISSING, high: int = _MAX_COUNTER) -> int:
    """The counter ``state[key]`` (an int from 0 to ``high``); ``default`` if it is absent and
    one is given, else ValueError."""
    value = state.get(key, default)
    if value is _MISSING:
        raise ValueError(f"planner state: {key!r} is missing")
    return _checked_int(value, key, 0, high)


# Decisions, as reported in Planner.last_decision (plain strings so logs stay readable).
FOLLOW = "follow"                          # started following a new plan
CONTINUE = "continue"                      # issued the next command of the plan being followed
EXPLORE_UNFAMILIAR = "explore_unfamiliar"  # no stored sequence starts with the current state
EXPLORE_NO_PLAN = "explore_no_plan"        # sequences match, but no plan scores above min_score
EXPLORE_EPSILON = "explore_epsilon"        # a good plan exists; the schedule chose to explore
FOLLOW_CHAIN = "follow_chain"              # started following one sequence of a chained plan
DECISIONS = (FOLLOW, CONTINUE, FOLLOW_CHAIN, EXPLORE_UNFAMILIAR, EXPLORE_NO_PLAN, EXPLORE_EPSILON)


class Decision(NamedTuple):
    """What :meth:`Planner.choose` decided at one step. The Agent carries it out
    (:meth:`becca_cpp.Agent.carry_out`): it is the only object that tells the Engine to follow
    or to cancel a plan; the Planner only reads the Engine.

    Attributes
    ----------
    command : read-only bool array (n_bits,)
        The command to issue now (only command bits set).
    kind : str
        One of :data:`DECISIONS`: "follow" (start following ``plan``), "continue" (the plan
        the Engine follows goes on), "follow_chain" (start following ``plan``, one sequence of
        a chained plan), "explore_unfamiliar", "explore_no_plan", "explore_epsilon".
    plan : int or None
        The sequence started ("follow", "follow_chain") or continued ("continue"); None when
        exploring.
    steps_to_goal : int or None
        For "follow" / "follow_chain": the horizon the Engine is to expect the (sub-)goal
        within (``engine.follow(plan, steps_to_goal)``); else None.
    subgoal : bc.Goal or None
        For a chain segment ("follow_chain", or "continue" along one): the junction the Engine
        judges the segment against instead of the goal (docs/agent.md, "Chained plans").
    chain : tuple of int
        Ids of the chain's sequences still to come after ``plan`` (empty off a chain).
    cancel : bool
        The plan the Engine follows is to be cancelled (neither reinforced nor weakened)
        before anything else: it was evicted from the library, or a shorter plan replaces it
        (``replan``).
    """

    command: np.ndarray
    kind: str
    plan: Optional[int] = None
    steps_to_goal: Optional[int] = None
    subgoal: Optional[Goal] = None
    chain: Tuple[int, ...] = ()
    cancel: bool = False

    @property
    def starts_plan(self) -> bool:
        """True when the Engine is to start following ``plan`` ("follow", "follow_chain")."""
        return self.kind == FOLLOW or self.kind == FOLLOW_CHAIN


_MAX_LENGTH_LIMIT = MAX_SEQUENCE_LENGTH  # the engine's largest max_length (docs/algorithm.md)
# Cached sequences below which the Planner's caches are never swept (see _prune_caches): a
# sweep costs one pass over the library's ids, not worth it for small caches.
_MIN_CACHE_LIMIT = 256


ExplorationSchedule.__module__ = Decision.__module__ = "becca_cpp._planner_py"
