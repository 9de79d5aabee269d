"""The Planner: decides which command to issue at each step (the paper's "Planner", Fig. 1).

Paper, II-A: "The Planner queries the S-Learning Engine in order to predict the results of
possible courses of action. Exploratory actions are also considered, particularly if the
current state is unfamiliar and the S-Learning Engine cannot predict a path to a goal
state." This module writes that out as one documented rule (:class:`Planner`) with an
exploration schedule (:class:`ExplorationSchedule`). docs/agent.md explains both at length.

The rule runs in C++ (``becca::agent::Planner``, cpp/include/becca/agent/planner.hpp); this
class is its Python face. ``_planner_py.PythonPlanner`` holds the same rule in Python: the
reference, and the path of a subclass that overrides the rule's hooks.

How a command is found in a plan: a World reports the command that produced a state in that
state's command bits, so element ``i + 1`` of a sequence holds the command that was issued
after element ``i``. The command that starts a plan is therefore ``element[1] & command
bits``, and while a plan is followed the command for step ``j`` (``engine.steps_followed``)
is ``element[j + 1] & command bits``.
"""

from __future__ import annotations

from typing import Callable, Tuple, Union

import numpy as np

from . import _core
from ._core import Engine as _Engine
from ._planner_py import PythonPlanner
from ._planner_types import (
    CONTINUE,
    DECISIONS,
    EXPLORE_EPSILON,
    EXPLORE_NO_PLAN,
    EXPLORE_UNFAMILIAR,
    FOLLOW,
    FOLLOW_CHAIN,
    Decision,
    ExplorationSchedule,
    _as_schedule,
)

__all__ = ["Decision", "ExplorationSchedule", "Planner"]
# The decision kinds (FOLLOW, CONTINUE, ..., DECISIONS) are this module's constants too.
_KINDS = (CONTINUE, DECISIONS, EXPLORE_EPSILON, EXPLORE_NO_PLAN, EXPLORE_UNFAMILIAR, FOLLOW, FOLLOW_CHAIN)

# The rule's methods: a class overriding one of them runs the Python rule (PythonPlanner).
_RULE_METHODS = ("plan_values", "explore", "_best_plan", "_first_commands", "_replan", "_choose_fast",
                 "_chain_or_explore", "_follow_segment", "_explore", "_decided", "_starts_in", "_first_of",
                 "_load_plan", "_bind", "_register", "_command_row", "_prune_caches", "_fast_query", "_choose",
                 "_command_danger")

# The Planner's state attributes (PythonPlanner's names) and their get_state keys.
# The rule's parameters, fixed once the C++ rule is made (Planner.__setattr__).
_CONFIG_ATTRS = frozenset(("discount", "failure_weight", "min_score", "chains", "max_hops", "node_budget", "max_chains",
                           "replan", "chain_cache", "chain_backoff", "chain_interval", "work_budget",
                           "hazard_weight", "hazard_explore_with_goal",
                           "hazard_goal_explore_horizon"))
_STATE_ATTRS = {"steps": "steps", "last_decision": "last_decision", "last_plan_id": "last_plan_id",
                "subgoal": "subgoal", "_chain_rest": "chain_rest", "_chain_final_steps": "chain_final_steps",
                "chains_started": "chains_started", "junctions_reached": "junctions_reached",
                "_follow_steps": "follow_steps", "replans": "replans", "_empty_searches": "empty_searches",
                "_skip_searches": "skip_searches", "_next_search": "next_search"}


_STATE_DOCS = {
    "steps": "Decisions made so far (the exploration schedule's clock).",
    "last_decision": "The last decision's kind (one of DECISIONS), or None.",
    "last_plan_id": "Id of the plan the last decision started or continued, else None.",
    "subgoal": "The sub-goal of the chain segment being followed (a bc.Goal), or None.",
    "chains_started": "Chains whose first sequence was followed.",
    "junctions_reached": "Sub-goals reached (chain segments that ended at their junction).",
    "replans": "Followed plans replaced by a shorter one (replan).",
}


def _state_property(name: str, key: str) -> property:
    """An attribute held by the C++ Planner when there is one, else in the instance dict."""
    def get(self):
        native = self.__dict__.get("_native")
        if native is None:
            return self.__dict__[name]
        if key == "chain_rest":
            return native.chain_rest
        if key == "subgoal":
            return native.subgoal
        return native.get_state()[key]

    def set_(self, value) -> None:
        native = self.__dict__.get("_native")
        if native is None:
            self.__dict__[name] = value
            return
        values = self._native_values()
        values[key] = value
        native.set_state(**values)

    get.__doc__ = _STATE_DOCS.get(name, f"The Planner's state field {key!r} (get_state).")
    return property(get, set_)


class Planner(PythonPlanner):
    """Choose the command to issue: follow the best plan, or explore.

    The rule, applied by :meth:`choose` once per step after the engine has observed the state.
    :meth:`choose` returns a :class:`Decision` (the command, and the plan or chain segment to
    follow with its sub-goal); it only reads the Engine. The Agent carries the decision out
    (:meth:`becca_cpp.Agent.carry_out`): it alone calls ``engine.follow`` and ``engine.cancel``.

    1. **Keep following.** If the engine is following a plan (``engine.following``), issue
       the plan's next command (element ``steps_followed + 1``). A plan is followed until the
       engine judges it (success when the goal comes within ``steps_to_goal`` steps, failure
       otherwise); judging it is how the engine learns, so plans are not abandoned midway.
    2. **Ask the engine.** Otherwise get every stored sequence that starts with the current
       state (``engine.plan_table(goal, include_failures=True)``). If there is none, the state
       is unfamiliar: explore.
    3. **Weigh.** Each sequence gets a value (:meth:`plan_values`): a plan that reaches the
       goal in ``k`` steps is worth ``weight * discount ** (k - 1)``; a sequence that predicts
       no goal over its horizon is worth ``-failure_weight * weight``. Sequences are grouped
       by the command they start with (element 1's command bits) and each command's score is
       the sum of its sequences' values: the evidence that it leads to the goal soon, minus
       the evidence that it does not.
    4. **Choose.** The best command is the highest-scoring command that at least one plan
       starts with (ties: the one whose first plan has the lowest id). If its score is not
       above ``min_score``, no plan is good enough: explore. Else, with probability
       ``exploration(step)``, explore anyway; otherwise follow that command's most valuable
       plan (ties: lowest id): decision "follow", with the plan and its ``steps_to_goal``,
       which the Agent passes to ``engine.follow``; from then on the engine expects the goal
       within that many steps.
    5. **Explore** (:meth:`explore`, the paper's motor babbling): a command drawn uniformly
       from the action set (``commands``: by default the no-op and each single command bit).

    **Chained plans** (``chains=True``; an extension beyond the paper, docs/agent.md "Chained
    plans"). When step 3-4 finds no direct plan good enough, the Planner looks for a chain
    (``engine.chains(goal, ...)``: sequences s1..sh, each starting inside the last element of
    the one before, the last reaching the goal) before exploring. It takes the best chain of
    at least two sequences, applies the same ``exploration`` draw, and follows s1 alone
    (decision "follow_chain": ``engine.follow(s1, len(s1) - 1)``) with the *sub-goal* = s2's
    first element (what must hold for s2 to match, contained in the junction state). The
    decision and :attr:`subgoal` carry it; the Agent passes it to ``engine.observe`` instead
    of its goal while s1 is followed, so the
    Engine reinforces / intersects s1 when the junction comes and weakens it if it does not
    (a surprise). At the junction the Planner re-plans: a good direct plan to the real goal
    first; else the rest of the chain (s2 next, with s3's first element as the sub-goal, or
    the real goal for the last sequence); else a new chain. On a failure the chain is
    dropped and the Planner re-plans from the current state.

    **Chain state** (public, saved by :meth:`get_state`): :attr:`subgoal` (the sub-goal of the
    chain segment being followed, or None), :attr:`chain_rest` (the ids still to come after
    it), :attr:`chain_final_steps` (the last sequence's steps to the goal),
    :attr:`chains_started`, :attr:`junctions_reached`. The Agent reads :attr:`subgoal` before
    the engine observes a state, and calls :meth:`drop_chain` when it abandons the chain (its
    goal changed, or was reached on the way to a junction).

    Parameters
    ----------
    exploration : ExplorationSchedule, float or callable, default ExplorationSchedule()
        Probability of exploring although a good plan exists, per decision (a float means a
        constant probability; a callable gets the decision count and returns a probability).
    discount : float in (0, 1], default 0.8
        Value kept per extra step to the goal: a plan reaching the goal in 4 steps is worth
        0.8**3 = 0.51 of one reaching it next step, so shorter plans win unless the longer one
        is clearly better established (its weight is higher). 0.8 makes a 4-step plan with
        weight 2 (reinforced once) beat a 1-step plan seen once. A reasoned value: on the
        corridor and the arm 0.5 and 0.95 gave the same results (docs/lab/rounds/round00.md, "Tuning").
    failure_weight : float >= 0, default 1.0
        How much a failure prediction counts against a command, relative to a success plan of
        the same weight reaching the goal next step. 1.0 (equal footing) means one recorded
        failure (new sequence, weight 1) outweighs the plan it disproved (weight 1 -> 0.5
        after weakening), so the engine's failure record (paper, II-B) changes the choice.
        A reasoned value (0 and 3 measured the same on the corridor; docs/agent.md).
    min_score : float, default 0.0
        A command's net score must exceed this for its plan to be followed; 0 means "more
        evidence for than against".
    chains : bool, default False
        Look for chained plans when no direct plan is good enough (see above). Off by default,
        which keeps the paper's Planner; ``Agent.for_world``'s "named_views" preset (the arm's
        default) turns it on, with continual recording over a view of the state that recurs
        (docs/agent.md, "Presets"; measurements: docs/lab/rounds/round00.md, "Defaults and presets"): without such a view it changed nothing on the arm.
    max_hops : int >= 1, default 3
        Longest chain, in sequences (the Engine's ``chains`` default; its limits,
        ``bc.ChainLimits``, are the ones checked). 1 finds only direct plans, so chains
        change nothing.
    node_budget : int >= 1, default 2000
        Search nodes the Engine may expand per chain query (its default): bounds the cost of
        a step with no direct plan.
    max_chains : int >= 1, default 8
        Chains the Engine returns per query (its default); the best one of >= 2 hops is used.
    work_budget : int >= 0, default 0
        Work units the Engine may spend per chain query (``bc.ChainLimits.work_budget``: a
        match valued or looked at, a partial chain ordered, 16 per expansion, 1 per 16 words a
        junction's matching query reads; 0 = no bound, the Engine's default). Bounds a search's
        time where ``node_budget`` does not: a unit costs about 11 ns (docs/benchmarks.md).
    replan : bool, default False
        Closed-loop planning (beyond the paper; docs/agent.md, "The default agent"): while a
        direct plan is followed, each step also asks the Engine for plans from the current
        state; if one reaches the goal in fewer steps than the followed plan still needs (and
        its command's score is above ``min_score``), the followed plan is cancelled (neither
        reinforced nor weakened) and that one is followed instead. Off: the paper's
        commitment to a plan until the Engine judges it.
    chain_cache : bool, default False
        Skip the chain search in a state where it found nothing, until the library's size
        changes (a speed measure for chains; results differ only when sequences were both
        added and removed in between).
    chain_backoff : int >= 0, default 0
        Exponential back-off of empty chain searches (a speed measure for chains; 0 = off):
        after the n-th search in a row that found no chain, the next ``min(2 ** (n - 1),
        chain_backoff)`` occasions to search are skipped (explored instead). A search that
        finds a chain, or a new goal (:meth:`drop_chain`), ends the run of empty searches. Where
        the library grows almost every step (continual recording on a world whose states
        rarely recur) the state cache above rarely applies; the back-off bounds the share of
        steps that pay for a search to about ``1 / chain_backoff`` while no chain exists, and
        delays finding one that appears by at most ``chain_backoff`` occasions.
    chain_interval : int >= 0, default 0
        At most one chain search per ``chain_interval`` steps (a speed measure for chains; 0 =
        off): after a search at step t (found or not), the occasions to search before step
        t + ``chain_interval`` explore instead. A new goal or an episode reset
        (:meth:`drop_chain`) clears the wait. Where chains are found but fail (a slippery
        world) the back-off never applies; this bounds the share of steps that pay for a search
        to about ``1 / chain_interval`` in every case.

    hazard_weight : float >= 0, default 1.0
        Used only with a hazard (``choose(..., hazard=...)``, which the Agent passes when it has
        one; beyond the paper, docs/algorithm.md "Hazards"): a command's score is lowered by
        ``hazard_weight`` times its known danger, the discounted weights of the matching
        sequences that reach the hazard (``weight * discount ** (k - 1)`` for one reaching it in
        ``k`` steps). 1.0: a way to the hazard counts against a command as much as a way to the
        goal of the same weight and length counts for it.
    hazard_explore_with_goal : bool, default True
        Used only with a hazard: whether an exploration *with a goal* draws among the commands
        of least known danger (True) or uniformly, as without a hazard (False). With no goal
        the exploration always avoids the danger (it is then the whole policy).
    hazard_goal_explore_horizon : int in [0, 16], default 0
        Used only with a hazard and a goal, when explorations avoid the danger: 0 counts every
        matching sequence that reaches the hazard (the rule as first fixed); ``h > 0`` counts,
        for the exploration's draw, only those that reach it within ``h`` steps (1: the commands
        whose known continuation reaches the hazard at the next step). The plans' scores still
        pay the full danger; with no goal it is unused.

    Subclassing
    -----------
    The rule runs in C++ (``becca::agent::Planner``, bound as ``_core.Planner``), bit for bit
    the Python rule it replaced (kept as ``becca_cpp._planner_py.PythonPlanner``, the
    reference). Override :meth:`plan_values` to weigh plans differently, :meth:`explore` to
    babble differently, or :meth:`choose` to replace the rule; give ``exploration`` as a
    callable for another schedule. A Planner whose class overrides one of the rule's methods
    (:meth:`plan_values`, :meth:`explore` or one of the private steps), or whose exploration
    is a callable, runs the Python rule instead, at Python's speed, with the same attributes
    and state. With the base :meth:`plan_values`, steps 2-4 of that path are one Engine query
    (``engine.plan_choice``); overriding it switches them to the NumPy path (``plan_table``,
    :meth:`plan_values`, ``numpy.bincount``). The parameters are read when the Planner is made
    (and :attr:`exploration` when it is set): change them by making a new Planner. A Planner
    keeps per-engine caches and the plan it follows; one Planner serves one Agent.
    """

    def __init__(self, exploration: Union[ExplorationSchedule, float, Callable[[int], float], None] = None,
                 discount: float = 0.8, failure_weight: float = 1.0, min_score: float = 0.0,
                 chains: bool = False, max_hops: int = 3, node_budget: int = 2000, max_chains: int = 8,
                 replan: bool = False, chain_cache: bool = False, chain_backoff: int = 0,
                 chain_interval: int = 0, work_budget: int = 0, hazard_weight: float = 1.0,
                 hazard_explore_with_goal: bool = True, hazard_goal_explore_horizon: int = 0):
        # validates the parameters and sets the Python state
        super().__init__(exploration, discount, failure_weight, min_score, chains, max_hops, node_budget,
                         max_chains, replan, chain_cache, chain_backoff, chain_interval, work_budget, hazard_weight,
                         hazard_explore_with_goal, hazard_goal_explore_horizon)
        self._native = None
        self._make_native()

    def __setattr__(self, name: str, value) -> None:
        # The C++ rule takes its parameters when it is made; an assignment afterwards would
        # change the attribute (and a saved file) but not the rule, so it is refused.
        if name in _CONFIG_ATTRS and self.__dict__.get("_native") is not None:
            raise AttributeError(f"Planner.{name} is read when the Planner is made; make a new one, "
                                 f"e.g. bc.Planner({name}={value!r}, ...) (docs/agent.md, \"Another Planner\")")
        super().__setattr__(name, value)

    @classmethod
    def _runs_native(cls) -> bool:
        """No method of the rule is overridden (a subclass that overrides one runs Python's)."""
        return all(getattr(cls, name) is getattr(Planner, name) for name in _RULE_METHODS)

    def _make_native(self, values=None) -> None:
        """Move the state (``values``, else the Python rule's) into a C++ Planner if this one can run in C++."""
        if not (self._runs_native() and isinstance(self.exploration, ExplorationSchedule)):
            return
        schedule = self.exploration
        native = _core.Planner(Decision, discount=self.discount, failure_weight=self.failure_weight,
                               min_score=self.min_score, chains=self.chains, max_hops=self.max_hops,
                               node_budget=self.node_budget, max_chains=self.max_chains,
                               work_budget=self.work_budget, replan=self.replan, chain_cache=self.chain_cache,
                               chain_backoff=self.chain_backoff, chain_interval=self.chain_interval,
                               exploration_start=schedule.start, exploration_end=schedule.end,
                               exploration_half_life=schedule.half_life,
                               discount_power=self._discount_power.tolist(),  # NumPy's table (planner.hpp)
                               hazard_weight=self.hazard_weight,
                               hazard_explore_with_goal=self.hazard_explore_with_goal,
                               hazard_goal_explore_horizon=self.hazard_goal_explore_horizon)
        if values is None:
            values = {key: self.__dict__.pop(name) for name, key in _STATE_ATTRS.items()}
        native.set_state(**values)
        self._native = native

    def _to_python(self) -> None:
        """Move the state back to the Python rule (an exploration given as a callable)."""
        native = self.__dict__.pop("_native", None)
        self._native = None
        if native is not None:
            if callable(getattr(native, "detach", None)):
                native.detach()  # an Agent's Planner (inside the C++ Agent): the Agent moves to Python too
            values = native.get_state()
            values["subgoal"] = native.subgoal
            values["chain_rest"] = tuple(values["chain_rest"])
            self._apply_state(values)
            self._engine = self._commands = None  # the caches start again

    def _native_values(self) -> dict:
        values = self._native.get_state()
        values["subgoal"] = self._native.subgoal
        return values

    for _name, _key in _STATE_ATTRS.items():
        locals()[_name] = _state_property(_name, _key)
    del _name, _key

    @property
    def exploration(self):
        """The exploration schedule (an ExplorationSchedule or a callable step -> probability).
        Setting it to a schedule or a probability keeps the C++ rule; a callable moves the
        Planner to the Python rule, where it then stays."""
        return self.__dict__["exploration"]

    @exploration.setter
    def exploration(self, value) -> None:
        schedule = _as_schedule(value)
        self.__dict__["exploration"] = schedule
        native = self.__dict__.get("_native")
        if native is not None:
            if isinstance(schedule, ExplorationSchedule):
                native.set_exploration(schedule.start, schedule.end, schedule.half_life)
            else:
                self._to_python()

    def choose(self, engine, state, goal, commands, rng, hazard=None) -> Decision:
        """Decide what to do now; return a :class:`Decision` (its ``command`` is a read-only
        bool array of n_bits).

        ``engine`` has already observed ``state``; ``goal`` is the Agent's current bc.Goal;
        ``commands`` is the action set (``(n_commands, n_bits)`` bool; the union of its rows
        is taken as the command bits); ``rng`` is a ``numpy.random.Generator`` (the C++ rule
        draws from it through its bit generator, the same numbers as ``rng.random()``). See
        the class docstring for the rule. The Engine is only read: starting or cancelling the
        plan the decision names is the caller's (the Agent's,
        :meth:`becca_cpp.Agent.carry_out`). The Planner's own state (the schedule's clock, the
        chain state, the caches) is updated.
        """
        native = self._native
        if native is not None and type(engine) is _Engine:
            if hazard is None:
                return native.choose(engine, state, goal, commands, rng)
            return native.choose_with_hazard(engine, state, goal, commands, rng, hazard)
        # An engine-like object (a wrapper, a spy): the Python rule, on the same state.
        return super().choose(engine, state, goal, commands, rng, hazard)

    def get_state(self) -> dict:
        if self._native is not None:
            return self._native.get_state()
        return super().get_state()

    get_state.__doc__ = PythonPlanner.get_state.__doc__

    def set_state(self, state: dict) -> None:
        values = self._checked_state(state)
        if self._native is not None:
            self._native.set_state(**values)
        else:
            self._apply_state(values)

    set_state.__doc__ = PythonPlanner.set_state.__doc__

    def reset(self) -> None:
        if self._native is not None:
            self._native.reset()
        else:
            super().reset()

    reset.__doc__ = PythonPlanner.reset.__doc__

    def drop_chain(self) -> None:
        if self._native is not None:
            self._native.drop_chain()
        else:
            super().drop_chain()

    drop_chain.__doc__ = PythonPlanner.drop_chain.__doc__

    @property
    def chain_rest(self) -> Tuple[int, ...]:
        """Ids of the chain's sequences still to come after the segment being followed
        (empty off a chain)."""
        return self._chain_rest

    @property
    def cached_sequences(self) -> int:
        """Number of sequences whose commands the Planner has cached (at most about twice the
        library's size)."""
        if self._native is not None:
            return self._native.cached_sequences
        return super().cached_sequences

    def __getstate__(self) -> dict:
        """Pickle and deepcopy: the config and the state (the C++ Planner is made again)."""
        return {"config": self.get_config(), "state": self.get_state()}

    def __setstate__(self, saved: dict) -> None:
        type(self).__init__(self, **saved["config"])
        state = dict(saved["state"])
        if state.get("subgoal") is not None:
            state["subgoal"] = np.asarray(state["subgoal"], dtype=bool)
        self.set_state(state)
