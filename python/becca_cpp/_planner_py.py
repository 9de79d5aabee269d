"""The Planner: decides which command to issue at each step (the paper's "Planner", Fig. 1).

Paper, II-A: "The Planner queries the S-Learning Engine in order to predict the results of
possible courses of action. Exploratory actions are also considered, particularly if the
current state is unfamiliar and the S-Learning Engine cannot predict a path to a goal
state." This module writes that out as one documented rule (:class:`Planner`) with an
exploration schedule (:class:`ExplorationSchedule`). docs/agent.md explains both at length.

How a command is found in a plan: a World reports the command that produced a state in that
state's command bits, so element ``i + 1`` of a sequence holds the command that was issued
after element ``i``. The command that starts a plan is therefore ``element[1] & command
bits``, and while a plan is followed the command for step ``j`` (``engine.steps_followed``)
is ``element[j + 1] & command bits``.
"""

from __future__ import annotations

import math
import numbers
from typing import Callable, NamedTuple, Optional, Tuple, Union

import numpy as np

from ._core import MAX_SEQUENCE_LENGTH, ChainLimits, Goal

__all__ = ["Decision", "ExplorationSchedule", "PythonPlanner"]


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


class PythonPlanner:
    """The Planner's rule in Python: the reference the C++ Planner (``becca::agent::Planner``)
    reproduces bit for bit, and the path a :class:`becca_cpp.Planner` takes when a subclass
    overrides one of its hooks (:meth:`plan_values`, :meth:`explore`, ...) or the exploration
    is a callable. The rule and its parameters are documented on :class:`becca_cpp.Planner`.
    """

    def __init__(self, exploration: Union[ExplorationSchedule, float, Callable[[int], float], None] = None,
                 discount: float = 0.8, failure_weight: float = 1.0, min_score: float = 0.0,
                 chains: bool = False, max_hops: int = 3, node_budget: int = 2000, max_chains: int = 8,
                 replan: bool = False, chain_cache: bool = False, chain_backoff: int = 0,
                 chain_interval: int = 0, work_budget: int = 0, hazard_weight: float = 1.0,
                 hazard_explore_with_goal: bool = True, hazard_goal_explore_horizon: int = 0):
        if (not isinstance(hazard_goal_explore_horizon, numbers.Integral) or isinstance(hazard_goal_explore_horizon, bool)
                or not 0 <= hazard_goal_explore_horizon <= _MAX_LENGTH_LIMIT):
            raise ValueError(f"Planner.hazard_goal_explore_horizon: expected an int in [0, {_MAX_LENGTH_LIMIT}], "
                             f"got {hazard_goal_explore_horizon!r}")
        if (not isinstance(hazard_weight, numbers.Real) or isinstance(hazard_weight, bool)
                or not float(hazard_weight) >= 0.0 or math.isinf(hazard_weight)):
            raise ValueError(f"Planner.hazard_weight: expected a finite number >= 0, got {hazard_weight!r}")
        if not isinstance(discount, numbers.Real) or not 0.0 < float(discount) <= 1.0:
            raise ValueError(f"Planner.discount: expected a number in (0, 1], got {discount!r}")
        if (not isinstance(failure_weight, numbers.Real) or not float(failure_weight) >= 0.0
                or math.isinf(failure_weight)):
            raise ValueError(f"Planner.failure_weight: expected a finite number >= 0, got {failure_weight!r}")
        if not isinstance(min_score, numbers.Real) or math.isnan(min_score):
            raise ValueError(f"Planner.min_score: expected a number, got {min_score!r}")
        for name, value in (("max_hops", max_hops), ("node_budget", node_budget), ("max_chains", max_chains),
                            ("work_budget", work_budget)):
            if not isinstance(value, numbers.Integral) or isinstance(value, bool):
                raise ValueError(f"Planner.{name}: expected an int, got {value!r}")
        if work_budget < 0:
            raise ValueError(f"Planner.work_budget: expected an int >= 0, got {work_budget!r}")
        try:  # the engine's limits (ChainLimits.validate in C++) are the only range check
            ChainLimits(max_hops=int(max_hops), node_budget=int(node_budget), max_chains=int(max_chains),
                        work_budget=int(work_budget))
        except ValueError as error:
            raise ValueError(f"Planner.{error}") from None
        if not isinstance(chain_backoff, numbers.Integral) or isinstance(chain_backoff, bool) or chain_backoff < 0:
            raise ValueError(f"Planner.chain_backoff: expected an int >= 0, got {chain_backoff!r}")
        if not isinstance(chain_interval, numbers.Integral) or isinstance(chain_interval, bool) or chain_interval < 0:
            raise ValueError(f"Planner.chain_interval: expected an int >= 0, got {chain_interval!r}")
        for name, value in (("chains", chains), ("replan", replan), ("chain_cache", chain_cache),
                            ("hazard_explore_with_goal", hazard_explore_with_goal)):
            if not isinstance(value, (bool, np.bool_)):
                raise ValueError(f"Planner.{name}: expected True or False, got {value!r}")
        self.replan = bool(replan)
        self.chain_cache = bool(chain_cache)
        self._no_chain = {}               # state bytes -> library size when a search found nothing
        self.chain_backoff = int(chain_backoff)
        self._empty_searches = 0          # chain searches in a row that found nothing (chain_backoff)
        self.chain_interval = int(chain_interval)
        self._next_search = 0             # no chain search before this step (chain_interval)
        self._skip_searches = 0           # occasions to search still to skip (chain_backoff)
        self._follow_steps = 0            # steps_to_goal of the direct plan being followed
        self.replans = 0                  # followed plans replaced by a shorter one (replan)
        self.chains = bool(chains)
        self.max_hops = int(max_hops)
        self.node_budget = int(node_budget)
        self.max_chains = int(max_chains)
        self.work_budget = int(work_budget)
        self.exploration = _as_schedule(exploration)
        self.discount = float(discount)
        self.failure_weight = float(failure_weight)
        self.min_score = float(min_score)
        self.hazard_weight = float(hazard_weight)
        self.hazard_explore_with_goal = bool(hazard_explore_with_goal)
        self.hazard_goal_explore_horizon = int(hazard_goal_explore_horizon)
        self._has_goal = True             # whether the choose in progress has a goal
        self._hazard = None               # the hazard of the choose in progress (docs/algorithm.md, "Hazards")
        self._danger = None               # its danger per command index, once computed
        self._near_danger = None          # the same within hazard_goal_explore_horizon steps
        # discount ** (k - 1) for k = 0..16, looked up by steps_to_goal (k >= 1 for plans).
        self._discount_power = self.discount ** (np.arange(_MAX_LENGTH_LIMIT + 1, dtype=float) - 1.0)
        self.steps = 0                    # decisions made so far (the schedule's clock)
        self.last_decision = None         # one of the decision strings above
        self.last_plan_id = None          # id of the plan started or continued, else None
        self._engine = None
        self._library = None
        self._commands = None
        # The chain being followed: the sub-goal of the sequence now followed (a bc.Goal, or
        # None when no chain segment is followed) and the ids / final steps_to_goal of the
        # sequences still to come after it.
        self.subgoal = None
        self._chain_rest = ()
        self._chain_final_steps = 0
        self.chains_started = 0           # chains whose first sequence was followed
        self.junctions_reached = 0        # sub-goals reached (segments that ended at their junction)

    # ------------------------------------------------------------------------------------
    # Persistence hook (the agent file, pickle; docs/agent.md "Saving an agent")
    # ------------------------------------------------------------------------------------

    def get_config(self) -> dict:
        """The constructor arguments that rebuild this Planner (``type(self)(**config)``).

        A subclass with constructor parameters of its own extends the dict.
        """
        config = {"exploration": self.exploration, "discount": self.discount,
                "failure_weight": self.failure_weight, "min_score": self.min_score,
                "chains": self.chains, "max_hops": self.max_hops, "node_budget": self.node_budget,
                "max_chains": self.max_chains, "replan": self.replan, "chain_cache": self.chain_cache,
                "chain_backoff": self.chain_backoff, "chain_interval": self.chain_interval,
                "work_budget": self.work_budget}
        if self.hazard_weight != 1.0:  # (only when set: the config of every other Planner stays as it was)
            config["hazard_weight"] = self.hazard_weight
        if not self.hazard_explore_with_goal:
            config["hazard_explore_with_goal"] = False
        if self.hazard_goal_explore_horizon:
            config["hazard_goal_explore_horizon"] = self.hazard_goal_explore_horizon
        return config

    def get_state(self) -> dict:
        """What the Planner has changed since it was made: the schedule's clock, the last
        decision and the chain being followed. The caches are left out: they are rebuilt from
        the library on the next :meth:`choose`. A subclass with state of its own extends it."""
        return {"steps": self.steps, "last_decision": self.last_decision,
                "last_plan_id": self.last_plan_id,
                "subgoal": None if self.subgoal is None else np.asarray(self.subgoal.masks, dtype=bool),
                "chain_rest": [int(i) for i in self._chain_rest],
                "chain_final_steps": int(self._chain_final_steps),
                "chains_started": self.chains_started, "junctions_reached": self.junctions_reached,
                "follow_steps": int(self._follow_steps), "replans": int(self.replans),
                "empty_searches": int(self._empty_searches), "skip_searches": int(self._skip_searches),
                "next_search": int(self._next_search)}

    def set_state(self, state: dict) -> None:
        """Restore what :meth:`get_state` returned (on a Planner made with the same config).

        Every field is checked first (nothing is changed on an error): the counters are ints
        from 0 to 2**62, ``chain_final_steps`` at most the longest sequence, ids ints from 0
        to 2**63 - 1 (the engine's), ``chain_rest`` at most ``max_hops - 1`` ids,
        ``follow_steps``, ``skip_searches`` and ``next_search`` no more than the rule can set,
        ``last_decision`` None or one of :data:`DECISIONS`, ``subgoal`` None or a bool array
        (k >= 1, n_bits). ValueError naming the field. The width of ``subgoal`` and the chain
        against the library are checked by the Agent, which knows them
        (:meth:`becca_cpp.Agent.set_state`).
        """
        self._apply_state(self._checked_state(state))

    def _checked_state(self, state: dict) -> dict:
        """The fields of a saved state, checked (see :meth:`set_state`); ValueError naming one."""
        if not isinstance(state, dict):
            raise ValueError(f"planner state: expected a dict, got {type(state).__name__}")
        counters = {}
        for key in ("steps", "chains_started", "junctions_reached"):
            counters[key] = _state_int(state, key)
        # added with re-planning, the chain back-off and the chain interval: files written
        # before them hold none of these
        for key in ("follow_steps", "replans", "empty_searches", "skip_searches", "next_search"):
            counters[key] = _state_int(state, key, default=0)
        final_steps = _state_int(state, "chain_final_steps", high=MAX_SEQUENCE_LENGTH)
        # what the rule can have set: a direct plan's steps, the back-off's cap, the next search
        # at most chain_interval steps ahead of the clock
        if counters["follow_steps"] > MAX_SEQUENCE_LENGTH:
            raise ValueError(f"planner state: 'follow_steps' must be at most {MAX_SEQUENCE_LENGTH} (a plan's "
                             f"steps to the goal), got {counters['follow_steps']}")
        if counters["skip_searches"] > self.chain_backoff:
            raise ValueError(f"planner state: 'skip_searches' must be at most chain_backoff = {self.chain_backoff}, "
                             f"got {counters['skip_searches']}")
        if counters["next_search"] > counters["steps"] + self.chain_interval:
            raise ValueError(f"planner state: 'next_search' must be at most steps + chain_interval = "
                             f"{counters['steps'] + self.chain_interval}, got {counters['next_search']}")
        last_decision = state.get("last_decision", _MISSING)
        if last_decision is _MISSING:
            raise ValueError("planner state: 'last_decision' is missing")
        if last_decision is not None and (not isinstance(last_decision, str) or last_decision not in DECISIONS):
            raise ValueError(f"planner state: 'last_decision' must be None or one of {', '.join(DECISIONS)}, "
                             f"got {last_decision!r}")
        last_plan_id = state.get("last_plan_id", _MISSING)
        if last_plan_id is _MISSING:
            raise ValueError("planner state: 'last_plan_id' is missing")
        if last_plan_id is not None:
            last_plan_id = _state_int(state, "last_plan_id", high=_MAX_STATE_INT)
        rest = state.get("chain_rest")
        if not isinstance(rest, (list, tuple)) or len(rest) > max(self.max_hops - 1, 0):
            raise ValueError(f"planner state: 'chain_rest' must be a list of at most max_hops - 1 = "
                             f"{max(self.max_hops - 1, 0)} sequence ids")
        rest = tuple(_checked_int(i, "chain_rest", 0, _MAX_STATE_INT) for i in rest)
        subgoal = state.get("subgoal", _MISSING)
        if subgoal is _MISSING:
            raise ValueError("planner state: 'subgoal' is missing")
        if subgoal is not None:
            if (not isinstance(subgoal, np.ndarray) or subgoal.dtype != bool or subgoal.ndim != 2
                    or subgoal.shape[0] < 1 or subgoal.shape[1] < 1):
                raise ValueError("planner state: 'subgoal' must be None or a bool array of masks (k >= 1, n_bits)")
            subgoal = Goal(subgoal)
        return {"steps": counters["steps"], "last_decision": last_decision, "last_plan_id": last_plan_id,
                "subgoal": subgoal, "chain_rest": rest, "chain_final_steps": final_steps,
                "chains_started": counters["chains_started"], "junctions_reached": counters["junctions_reached"],
                "follow_steps": counters["follow_steps"], "replans": counters["replans"],
                "empty_searches": counters["empty_searches"], "skip_searches": counters["skip_searches"],
                "next_search": counters["next_search"]}

    def _apply_state(self, values: dict) -> None:
        self.steps = values["steps"]
        self.last_decision = values["last_decision"]
        self.last_plan_id = values["last_plan_id"]
        self.subgoal = values["subgoal"]
        self._chain_rest = values["chain_rest"]
        self._chain_final_steps = values["chain_final_steps"]
        self.chains_started = values["chains_started"]
        self.junctions_reached = values["junctions_reached"]
        self._follow_steps = values["follow_steps"]
        self.replans = values["replans"]
        self._empty_searches = values["empty_searches"]
        self._skip_searches = values["skip_searches"]
        self._next_search = values["next_search"]

    def __repr__(self) -> str:
        return (f"Planner(exploration={self.exploration!r}, discount={self.discount}, "
                f"failure_weight={self.failure_weight}, min_score={self.min_score}, chains={self.chains}, "
                f"max_hops={self.max_hops}, node_budget={self.node_budget}, max_chains={self.max_chains}"
                + (f", replan={self.replan}" if self.replan else "")
                + (f", chain_cache={self.chain_cache}" if self.chain_cache else "")
                + (f", chain_backoff={self.chain_backoff}" if self.chain_backoff else "")
                + (f", chain_interval={self.chain_interval}" if self.chain_interval else "")
                + (f", work_budget={self.work_budget}" if self.work_budget else "") + ")")

    # ------------------------------------------------------------------------------------
    # The rule
    # ------------------------------------------------------------------------------------

    def choose(self, engine, state, goal, commands, rng, hazard=None) -> Decision:
        """Decide what to do now; return a :class:`Decision` (its ``command`` is a read-only
        bool array of n_bits).

        ``engine`` has already observed ``state``; ``goal`` is the Agent's current bc.Goal;
        ``commands`` is the action set (``(n_commands, n_bits)`` bool; the union of its rows
        is taken as the command bits); ``rng`` is a ``numpy.random.Generator``. See the class
        docstring for the rule. The Engine is only read: starting or cancelling the plan the
        decision names is the caller's (the Agent's, :meth:`becca_cpp.Agent.carry_out`). The
        Planner's own state (the schedule's clock, the chain state, the caches) is updated.

        ``hazard`` (a bc.Goal, or None; beyond the paper, docs/algorithm.md "Hazards"): each
        command's score is lowered by ``hazard_weight`` times its known danger, and exploration
        draws among the commands of least danger; ``goal`` may then be None (explore only).
        """
        if hazard is None and goal is None:
            raise ValueError("Planner.choose: needs a goal, a hazard or both")
        self._hazard = hazard
        self._has_goal = goal is not None
        self._danger = self._near_danger = None
        try:
            return self._choose(engine, state, goal, commands, rng)
        finally:
            self._hazard = None
            self._danger = self._near_danger = None

    def _choose(self, engine, state, goal, commands, rng) -> Decision:
        if engine is not self._engine or commands is not self._commands:
            self._bind(engine, commands)
        step = self.steps
        self.steps = step + 1

        # 1. Keep following the plan the engine holds an expectation for.
        following = engine.following
        cancel = False
        if following is not None:
            plan_commands = self._plan_commands.get(following)
            if plan_commands is None:
                plan_commands = self._load_plan(following)
            if plan_commands is not None:
                if self.replan and self.subgoal is None and goal is not None:
                    decision = self._replan(engine, goal)
                    if decision is not None:
                        return decision
                # (Decision's fields given by position here and below: the hot paths, where the
                # keyword form costs about twice as much.)
                return self._decided(Decision(self._rows[plan_commands[engine.steps_followed + 1]], CONTINUE,
                                              following, None, self.subgoal, self._chain_rest))
            cancel = True  # its sequence is gone (evicted): nothing left to follow

        # A chain segment has ended (judged by the engine, or cancelled): at its junction the
        # rest of the chain stays available; anywhere else (a surprise) the chain is dropped.
        if self.subgoal is not None:
            if self.subgoal.satisfied(state):
                self.junctions_reached += 1
            else:
                self._chain_rest = ()
            self.subgoal = None

        if goal is None:  # hazards alone: nothing to weigh, explore away from them
            self.last_plan_id = None
            self._chain_rest = ()
            unfamiliar = len(engine.library.matching(state)) == 0
            return self._explore(EXPLORE_UNFAMILIAR if unfamiliar else EXPLORE_NO_PLAN, commands, rng, cancel)

        if self._fast and self._hazard is None:
            return self._choose_fast(engine, state, goal, commands, rng, step, cancel)

        # 2. Every stored sequence that starts with the current state.
        table = engine.plan_table(goal, include_failures=True)
        ids = table["id"]
        self.last_plan_id = None
        if ids.size == 0:
            self._chain_rest = ()
            return self._explore(EXPLORE_UNFAMILIAR, commands, rng, cancel)
        reaches = table["reaches_goal"]
        if not reaches.any():
            return self._chain_or_explore(engine, state, goal, commands, rng, step, cancel)

        # 3-4. Weigh, grouped by the command each sequence starts with; the best command if it
        # is good enough.
        first_command = self._first_commands(engine, ids)
        values = self.plan_values(table)
        best = self._best_plan(first_command, values, reaches)
        if best is None:
            return self._chain_or_explore(engine, state, goal, commands, rng, step, cancel)
        # Follow it unless the schedule calls for exploring.
        self._chain_rest = ()  # a direct plan to the real goal beats the rest of a chain
        epsilon = self.exploration(step)
        if epsilon > 0.0 and rng.random() < epsilon:
            return self._explore(EXPLORE_EPSILON, commands, rng, cancel)
        best_command, row = best
        steps = int(table["steps_to_goal"][row])
        self._follow_steps = steps
        return self._decided(Decision(self._rows[best_command], FOLLOW, int(ids[row]), steps, cancel=cancel))

    def _fast_query(self) -> bool:
        """Whether steps 2-4 may be the one Engine query: only when the methods whose arithmetic
        it reproduces (:meth:`plan_values`, and the helpers :meth:`_best_plan` and
        :meth:`_first_commands`) are this class's; a subclass overriding any of them is given
        the NumPy path, which calls them."""
        cls = type(self)
        return (cls.plan_values is PythonPlanner.plan_values and cls._best_plan is PythonPlanner._best_plan
                and cls._first_commands is PythonPlanner._first_commands)

    def _choose_fast(self, engine, state, goal, commands, rng, step, cancel):
        """Steps 2-4 of :meth:`choose` in one Engine query (``engine.plan_choice``), for a
        Planner whose :meth:`plan_values` is this class's: the Engine weighs the plans and
        groups them by command in C++, with the arithmetic of :meth:`plan_values` and
        :meth:`_best_plan` in the same order, so the decision is the same, bit for bit."""
        matches, reaching, chosen = engine.plan_choice(goal, self._command_mask, self._discount_power,
                                                       self.failure_weight)
        self.last_plan_id = None
        if matches == 0:
            self._chain_rest = ()
            return self._explore(EXPLORE_UNFAMILIAR, commands, rng, cancel)
        if chosen is None or not chosen[3] > self.min_score:
            return self._chain_or_explore(engine, state, goal, commands, rng, step, cancel)
        self._chain_rest = ()
        epsilon = self.exploration(step)
        if epsilon > 0.0 and rng.random() < epsilon:
            return self._explore(EXPLORE_EPSILON, commands, rng, cancel)
        command, plan, steps = chosen[0], chosen[1], chosen[2]
        self._follow_steps = steps
        return self._decided(Decision(self._command_row(command), FOLLOW, plan, steps, None, (), cancel))

    def _best_plan(self, first_command, values, eligible):
        """Steps 3-4 of the rule, shared by :meth:`choose` and re-planning.

        Each command's score is the sum of the values of the sequences starting with it
        (``first_command``, ``values``: one entry per plan_table row). Among the commands some
        ``eligible`` row starts with, the best is the highest-scoring (ties: the first met);
        if its score is above ``min_score``, returns ``(command index, row)`` with ``row`` its
        most valuable eligible sequence (ties: the first row, the lowest id), else None.
        """
        scores = np.bincount(first_command, weights=values, minlength=len(self._rows))
        if self._hazard is not None:
            danger = self._command_danger()
            scores = scores - self.hazard_weight * danger[:scores.size]
        candidates = first_command[eligible]
        best_command = candidates[np.argmax(scores[candidates])]
        if not scores[best_command] > self.min_score:
            return None
        among = np.flatnonzero(eligible & (first_command == best_command))
        return best_command, among[np.argmax(values[among])]

    def _replan(self, engine, goal):
        """Closed-loop step (``replan``): a shorter plan from here replaces the followed one."""
        remaining = self._follow_steps - engine.steps_followed
        if remaining <= 1:
            return None
        if self._fast and self._hazard is None:  # the same choice in one Engine query
            # counts=False: only the choice is used, so the engine may skip weighing when no
            # plan is short enough (most re-planning queries; the same choice either way).
            _, _, chosen = engine.plan_choice(goal, self._command_mask, self._discount_power,
                                              self.failure_weight, remaining, False)
            if chosen is None or not chosen[3] > self.min_score:
                return None
            command, plan, steps = chosen[0], chosen[1], chosen[2]
            self._follow_steps = steps
            self.replans += 1
            return self._decided(Decision(self._command_row(command), FOLLOW, plan, steps, None, (), True))
        table = engine.plan_table(goal, include_failures=True)
        ids = table["id"]
        if ids.size == 0:
            return None
        steps = table["steps_to_goal"]
        shorter = table["reaches_goal"] & (steps < remaining)
        if not shorter.any():
            return None
        best = self._best_plan(self._first_commands(engine, ids), self.plan_values(table), shorter)
        if best is None:
            return None
        best_command, row = best
        self._follow_steps = int(steps[row])
        self.replans += 1
        return self._decided(Decision(self._rows[best_command], FOLLOW, int(ids[row]), int(steps[row]),
                                      cancel=True))

    def plan_values(self, table) -> np.ndarray:
        """Value of each sequence in ``table`` (engine.plan_table output), as a float array.

        A plan (``reaches_goal``) reaching the goal in ``k`` steps: ``weight * discount **
        (k - 1)``. A failure prediction: ``-failure_weight * weight``. Override to weigh
        differently (e.g. by ``successes / uses``); keep it vectorized, it runs every step the
        agent is not already following a plan.
        """
        weight = table["weight"]
        success = weight * self._discount_power[table["steps_to_goal"]]
        return np.where(table["reaches_goal"], success, -self.failure_weight * weight)

    def explore(self, commands, rng) -> np.ndarray:
        """An exploratory command: a row of ``commands`` drawn uniformly with ``rng``.

        Override for another babbling scheme; return a bool array of n_bits.
        """
        return self._action_rows[int(rng.random() * len(self._action_rows))]

    def reset(self) -> None:
        """Forget the last decision and any chain (the Agent calls this between episodes).

        Caches and the schedule's clock are kept: the library they describe is kept too.
        """
        self.last_decision = None
        self.last_plan_id = None
        self.drop_chain()

    @property
    def chain_rest(self) -> Tuple[int, ...]:
        """Ids of the chain's sequences still to come after the segment being followed
        (empty off a chain)."""
        return self._chain_rest

    @property
    def chain_final_steps(self) -> int:
        """Steps to the real goal of the chain's last sequence (meaningful on a chain)."""
        return self._chain_final_steps

    def drop_chain(self) -> None:
        """Forget the chain being followed (the Agent calls this when its goal changes or is
        reached on the way to a junction). The engine's expectation is the caller's business."""
        self.subgoal = None
        self._chain_rest = ()
        self._no_chain.clear()  # the goal may have changed: cached empty searches were for the old one
        self._empty_searches = self._skip_searches = 0
        self._next_search = 0

    # ------------------------------------------------------------------------------------
    # Chained plans
    # ------------------------------------------------------------------------------------

    def _chain_or_explore(self, engine, state, goal, commands, rng, step, cancel):
        """No good direct plan: follow the next sequence of a chain if there is one, else explore."""
        if not self.chains:
            return self._explore(EXPLORE_NO_PLAN, commands, rng, cancel)
        rest, final_steps = self._chain_rest, self._chain_final_steps
        self._chain_rest = ()
        new_chain = False
        if not (rest and self._starts_in(rest[0], state)
                and all(sequence_id in self._library for sequence_id in rest[1:])):
            rest = ()  # none, or it no longer applies here, or a later sequence was evicted
            key = None
            if self.chain_cache:
                key = np.asarray(state, dtype=bool).tobytes()
                if self._no_chain.get(key) == len(self._library):
                    return self._explore(EXPLORE_NO_PLAN, commands, rng, cancel)
            if self._skip_searches > 0:
                self._skip_searches -= 1
                return self._explore(EXPLORE_NO_PLAN, commands, rng, cancel)
            if step < self._next_search:
                return self._explore(EXPLORE_NO_PLAN, commands, rng, cancel)
            found = engine.chains(goal, max_hops=self.max_hops, node_budget=self.node_budget,
                                  max_chains=self.max_chains, work_budget=self.work_budget)
            if self.chain_interval:
                self._next_search = step + self.chain_interval
            if self.chain_backoff:
                if any(c.hops >= 2 for c in found):
                    self._empty_searches = 0
                else:
                    self._empty_searches += 1
                    self._skip_searches = min(2 ** min(self._empty_searches - 1, 30), self.chain_backoff)
            if key is not None and not any(c.hops >= 2 for c in found):
                if len(self._no_chain) >= 65536:
                    self._no_chain.clear()
                self._no_chain[key] = len(self._library)
            # A 1-hop chain is a direct plan, already weighed (and found not good enough) above.
            chain = next((c for c in found if c.hops >= 2), None)
            if chain is not None:
                ids = tuple(int(i) for i in chain.ids)
                lengths = [self._load_plan(i) for i in ids[:-1]]
                if any(commands_ is None for commands_ in lengths):
                    chain = None
                else:
                    rest = ids
                    new_chain = True
                    final_steps = int(chain.steps_to_goal) - sum(len(c) - 1 for c in lengths)
        if not rest:
            return self._explore(EXPLORE_NO_PLAN, commands, rng, cancel)
        epsilon = self.exploration(step)
        if epsilon > 0.0 and rng.random() < epsilon:
            return self._explore(EXPLORE_EPSILON, commands, rng, cancel)
        self.chains_started += new_chain
        return self._follow_segment(engine, rest, final_steps, cancel)

    def _follow_segment(self, engine, rest, final_steps, cancel):
        """Follow ``rest[0]``: to its junction with ``rest[1]`` (sub-goal), or to the goal."""
        sequence_id = rest[0]
        plan_commands = self._plan_commands.get(sequence_id) or self._load_plan(sequence_id)
        if len(rest) == 1:  # the last sequence: judged against the real goal
            steps = final_steps
        else:
            # Sub-goal: the next sequence's first element, which must hold for it to match
            # (it is contained in the junction, this sequence's last element).
            mask = self._first_of(rest[1])
            if not mask.any():
                mask = np.asarray(self._library.sequence(sequence_id)[-1], dtype=bool)
            self.subgoal = Goal(mask[np.newaxis, :])
            steps = len(plan_commands) - 1
        self._chain_rest = tuple(rest[1:])
        self._chain_final_steps = final_steps
        return self._decided(Decision(self._rows[plan_commands[1]], FOLLOW_CHAIN, sequence_id, steps,
                                      subgoal=self.subgoal, chain=self._chain_rest, cancel=cancel))

    def _starts_in(self, sequence_id, state) -> bool:
        """The sequence is still stored and its first element is contained in ``state``."""
        if sequence_id not in self._library:
            return False
        return not (self._first_of(sequence_id) & ~np.asarray(state, dtype=bool)).any()

    def _first_of(self, sequence_id) -> np.ndarray:
        """A stored sequence's first element, a bool array of n_bits (cached with its commands
        by :meth:`_load_plan`; do not modify). KeyError if it is not stored."""
        first = self._first_rows.get(sequence_id)
        if first is None:
            if self._load_plan(sequence_id) is None:
                raise KeyError(sequence_id)
            first = self._first_rows[sequence_id]
        return first

    # ------------------------------------------------------------------------------------
    # Internals: command registry and per-sequence caches
    # ------------------------------------------------------------------------------------

    def _explore(self, kind, commands, rng, cancel=False):
        if self._hazard is not None and (self.hazard_explore_with_goal or not self._has_goal):
            # Hazards: uniformly among the action set's rows of least known danger (one draw;
            # with no danger known, the same draw as explore() makes). explore() is not called.
            near = self._has_goal and self.hazard_goal_explore_horizon > 0
            danger = self._command_danger(near)
            action = np.fromiter((self._register(row) for row in self._action_rows), dtype=np.intp,
                                 count=len(self._action_rows))
            row_danger = danger[action]
            safest = np.flatnonzero(row_danger == row_danger.min())
            draw = rng.random()
            command = self._action_rows[int(safest[int(draw * safest.size)])]
            return self._decided(Decision(command, kind, None, None, None, (), cancel))
        return self._decided(Decision(self.explore(commands, rng), kind, None, None, None, (), cancel))

    def _command_danger(self, near: bool = False) -> np.ndarray:
        """The known danger of each registered command from the current state (docs/algorithm.md,
        "Hazards"): the sum, in ascending id order, of ``weight * discount ** (k - 1)`` over the
        matching sequences that reach the hazard in ``k`` steps, by the command they start with.
        ``near``: only those with ``k <= hazard_goal_explore_horizon`` (the others add 0.0).
        A float array over the command indices (computed once per :meth:`choose` and kind)."""
        danger = self._near_danger if near else self._danger
        if danger is None:
            power = self._discount_power
            if near:
                power = power.copy()
                power[self.hazard_goal_explore_horizon + 1:] = 0.0
            table = self._engine.plan_table(self._hazard, include_failures=False)
            ids = table["id"]
            first = self._first_commands(self._engine, ids) if ids.size else np.zeros(0, dtype=np.intp)
            values = table["weight"] * power[table["steps_to_goal"]]
            danger = np.bincount(first, weights=values, minlength=len(self._rows))
        if danger.size < len(self._rows):  # commands registered since
            danger = np.concatenate([danger, np.zeros(len(self._rows) - danger.size)])
        if near:
            self._near_danger = danger
        else:
            self._danger = danger
        return danger

    def _decided(self, decision: Decision) -> Decision:
        """Record ``decision`` as the last one (:attr:`last_decision`, :attr:`last_plan_id`)."""
        self.last_decision = decision.kind
        self.last_plan_id = decision.plan
        return decision

    def _bind(self, engine, commands) -> None:
        """Start caches for a new engine or action set.

        The command bits are the union of the action set's rows. Commands met in plans are
        registered by their command bits; ``_rows[i]`` is command number ``i`` (read-only, so
        returning it without a copy is safe). Sequences never change once stored and ids are
        never reused, so "the command sequence ``id`` starts with" can be cached forever.
        """
        commands = np.asarray(commands, dtype=bool)
        if commands.ndim != 2 or commands.shape[0] < 1:
            raise ValueError(f"commands: expected a 2-D (n_commands >= 1, n_bits) array, got shape {commands.shape}")
        self._engine = engine
        self._fast = self._fast_query()
        self._library = engine.library  # a live view; each engine.library makes a new wrapper
        self._commands = commands
        self._n_bits = commands.shape[1]
        self._command_bits = np.flatnonzero(commands.any(axis=0))
        bits = self._command_bits  # (lo, hi) when they are the run lo..hi-1 (_load_plan)
        self._command_span = (int(bits[0]), int(bits[-1]) + 1) if bits.size and bits[-1] - bits[0] + 1 == bits.size else None
        self._command_mask = commands.any(axis=0)  # the command bits as a mask (engine.plan_choice)
        self._rows = []          # command index -> read-only bool (n_bits,)
        self._row_index = {}     # bytes of the command bits -> command index
        self._row_by_bytes = {}  # bytes of a whole row -> that row (_command_row)
        self._action_rows = [self._rows[self._register(row)] for row in commands]
        self._first_command = _IdTable()  # sequence id -> command index (element 1's command)
        self._plan_commands = {}  # sequence id -> tuple of command indices, one per element
        self._first_rows = {}     # sequence id -> its first element (_first_of)
        self._cache_limit = _MIN_CACHE_LIMIT  # see _prune_caches

    def _register(self, state_or_command) -> int:
        """Index of the command in the command bits of ``state_or_command`` (registering it)."""
        bits = np.asarray(state_or_command, dtype=bool)[self._command_bits]
        key = bits.tobytes()
        index = self._row_index.get(key)
        if index is None:
            row = np.zeros(self._n_bits, dtype=bool)
            row[self._command_bits] = bits
            row.setflags(write=False)
            index = len(self._rows)
            self._rows.append(row)
            self._row_index[key] = index
            self._row_by_bytes[row.tobytes()] = row
        return index

    def _command_row(self, command) -> np.ndarray:
        """The registered row of ``command``, a bool array of n_bits with only command bits set
        (``engine.plan_choice``'s choice): one look-up by its bytes, registering it if new."""
        row = self._row_by_bytes.get(command.tobytes())
        return row if row is not None else self._rows[self._register(command)]

    def _load_plan(self, sequence_id):
        """Cache and return the command indices of every element of a stored sequence.

        Returns None if the sequence is no longer in the library.
        """
        try:
            elements = self._library.sequence(sequence_id)
        except KeyError:
            return None
        # One look-up per element by the bytes of its command bits (the key _register uses),
        # cut from one copy of the sequence; only commands not met before are registered.
        length = len(elements)
        if self._command_span is not None:  # the command bits are one run: cut from the rows
            lo, hi = self._command_span
            raw, width = elements.tobytes(), self._n_bits
        else:
            raw, width = elements[:, self._command_bits].tobytes(), len(self._command_bits)
            lo, hi = 0, width
        known = self._row_index.get
        commands = []
        for i in range(length):
            index = known(raw[i * width + lo:i * width + hi])
            commands.append(index if index is not None else self._register(elements[i]))
        commands = tuple(commands)
        if len(self._plan_commands) >= self._cache_limit:
            self._prune_caches()
        self._plan_commands[sequence_id] = commands
        self._first_rows[sequence_id] = elements[0].copy()  # a copy: a view would keep every element
        if not self._fast:  # read only by _first_commands, which the fast query does not use
            self._first_command.set(sequence_id, commands[1])
        return commands

    def _prune_caches(self) -> None:
        """Forget the cached sequences the library no longer holds (dropped or evicted).

        Ids are never reused, so an entry of a dropped id is never needed again; without this
        the caches grow with every sequence ever stored, past the library's capacity. Called
        when a cache reaches ``_cache_limit``, which then becomes twice what is left (at least
        ``_MIN_CACHE_LIMIT``): the caches stay below about twice the library's size, and the
        O(library size) sweep is paid once per that many new entries (amortised O(1)).
        """
        ids = self._library.ids()
        stored = set(ids.tolist())
        for sequence_id in [i for i in self._plan_commands if i not in stored]:
            del self._plan_commands[sequence_id]
            self._first_rows.pop(sequence_id, None)
        self._first_command.keep(ids)
        self._cache_limit = max(_MIN_CACHE_LIMIT, 2 * len(self._plan_commands))

    @property
    def cached_sequences(self) -> int:
        """Number of sequences whose commands the Planner has cached (at most about twice the
        library's size, see ``_prune_caches``)."""
        return len(getattr(self, "_plan_commands", ()))

    def _first_commands(self, engine, ids) -> np.ndarray:
        """Command index each sequence in ``ids`` starts with (element 1), vectorized."""
        first = self._first_command.lookup(ids)
        unknown = np.flatnonzero(first < 0)
        if unknown.size:
            for position in unknown:  # plan_table's ids are in the library, so each loads
                first[position] = self._load_plan(int(ids[position]))[1]
        return first


class _IdTable:
    """A map from sequence ids to small ints with a vectorized lookup and no per-id array.

    Ids are kept in one sorted array (with their values beside it): new sequences get ever
    larger ids, so they are appended; the rare id below the largest (e.g. after loading a
    library) waits in a small dict until the next merge. :meth:`lookup` is one
    ``numpy.searchsorted``. Memory is proportional to the entries, which :meth:`keep` prunes,
    never to the largest id (an id of 2^33 costs one entry, not a 64 GiB array).
    """

    def __init__(self):
        self._ids = np.empty(256, dtype=np.int64)
        self._values = np.empty(256, dtype=np.intp)
        self._n = 0
        self._pending = {}  # id -> value for ids that arrived below the largest one

    def __len__(self) -> int:
        return self._n + len(self._pending)

    def set(self, sequence_id: int, value: int) -> None:
        n = self._n
        if n == 0 or sequence_id > self._ids[n - 1]:
            if n == self._ids.size:
                self._ids = np.concatenate([self._ids, np.empty(n, dtype=np.int64)])
                self._values = np.concatenate([self._values, np.empty(n, dtype=np.intp)])
            self._ids[n] = sequence_id
            self._values[n] = value
            self._n = n + 1
            return
        position = int(np.searchsorted(self._ids[:n], sequence_id))
        if self._ids[position] == sequence_id:
            self._values[position] = value
            return
        self._pending[sequence_id] = value
        if len(self._pending) > 64 + n // 8:
            self._merge()

    def lookup(self, ids: np.ndarray) -> np.ndarray:
        """The values of ``ids`` (an int array), -1 where an id is not in the table."""
        out = np.full(ids.shape, -1, dtype=np.intp)
        n = self._n
        if n:
            positions = np.minimum(np.searchsorted(self._ids[:n], ids), n - 1)
            hit = self._ids[positions] == ids
            out[hit] = self._values[positions[hit]]
        if self._pending:
            for position in np.flatnonzero(out < 0):
                out[position] = self._pending.get(int(ids[position]), -1)
        return out

    def keep(self, live_ids: np.ndarray) -> None:
        """Forget every id not in ``live_ids``."""
        self._merge()
        n = self._n
        alive = np.isin(self._ids[:n], live_ids)
        kept = int(alive.sum())
        self._ids[:kept] = self._ids[:n][alive]
        self._values[:kept] = self._values[:n][alive]
        self._n = kept
        size = max(256, 2 * kept)
        if self._ids.size > 2 * size:  # give memory back after a big prune
            self._ids = self._ids[:size].copy()
            self._values = self._values[:size].copy()

    def _merge(self) -> None:
        if not self._pending:
            return
        ids = np.concatenate([self._ids[:self._n], np.fromiter(self._pending, dtype=np.int64)])
        values = np.concatenate([self._values[:self._n], np.fromiter(self._pending.values(), dtype=np.intp)])
        order = np.argsort(ids, kind="stable")
        self._n = ids.size
        self._ids = np.concatenate([ids[order], np.empty(max(256, ids.size), dtype=np.int64)])
        self._values = np.concatenate([values[order], np.empty(max(256, ids.size), dtype=np.intp)])
        self._pending = {}
