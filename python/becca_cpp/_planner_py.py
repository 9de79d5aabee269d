"""The Planner's rule in Python (:class:`PythonPlanner`): the reference of the C++ Planner, and
the rule of a bc.Planner subclass that overrides its hooks. The rule, its parameters and how a
command is read from a plan: planner.py's bc.Planner and docs/agent.md, "How the Planner chooses".
"""

from __future__ import annotations

import math
import numbers
from typing import Callable, Union

import numpy as np

from ._core import MAX_SEQUENCE_LENGTH, ChainLimits, Goal
from ._planner_chains import ChainRule, _IdTable  # noqa: F401  (_IdTable: a name of this module)
from ._planner_types import (  # noqa: F401
    _MAX_LENGTH_LIMIT,
    _MAX_STATE_INT,
    _MISSING,
    CONTINUE,
    DECISIONS,
    EXPLORE_EPSILON,
    EXPLORE_NO_PLAN,
    EXPLORE_UNFAMILIAR,
    FOLLOW,
    Decision,
    ExplorationSchedule,
    _as_schedule,
    _checked_int,
    _state_int,
)

__all__ = ["Decision", "ExplorationSchedule", "PythonPlanner"]


class PythonPlanner(ChainRule):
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
        for name, value, high in (("chain_backoff", chain_backoff, math.inf), ("chain_interval", chain_interval, math.inf),
                                  ("hazard_goal_explore_horizon", hazard_goal_explore_horizon, _MAX_LENGTH_LIMIT)):
            if not isinstance(value, numbers.Integral) or isinstance(value, bool) or not 0 <= value <= high:
                raise ValueError(f"Planner.{name}: expected an int >= 0{'' if high == math.inf else f' and <= {high}'}, "
                                 f"got {value!r}")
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
        # The chain followed: the sub-goal of the sequence now followed (a bc.Goal; None off a chain
        # segment) and the ids / final steps_to_goal of the sequences still to come.
        self.subgoal = None
        self._chain_rest = ()
        self._chain_final_steps = 0
        self.chains_started = 0           # chains whose first sequence was followed
        self.junctions_reached = 0        # sub-goals reached (segments that ended at their junction)

    # --- Persistence hook (the agent file, pickle; docs/agent.md "Saving an agent") ---

    def get_config(self) -> dict:
        """The constructor arguments that rebuild this Planner (``type(self)(**config)``); a
        subclass with constructor parameters of its own extends the dict."""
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
        """Forget the last decision and any chain (between episodes); keep the caches and the clock."""
        self.last_decision = None
        self.last_plan_id = None
        self.drop_chain()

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
