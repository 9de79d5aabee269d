"""bc.Agent's native path: the whole step in the C++ Agent (``_core.NativeAgent``).

:class:`becca_cpp.Agent` runs on a ``_core.NativeAgent`` (becca::agent::Agent,
cpp/include/becca/agent/agent.hpp) when its Planner is the built-in one (:func:`runs_native`).
The Agent then keeps only what Python must hold: the goal objects it was given, the
constructor arguments (the agent file's description) and the pieces below, which give the
C++ agent's state the Python objects and dicts of the reference path (``_agent_py``):

- :class:`AgentPlanner` is the ``_native`` of the agent's bc.Planner: the Planner's state
  (``steps``, ``subgoal``, ``get_state``, ...) is the C++ agent's Planner's.
- :class:`PartView` is ``agent.bit_statistics`` / ``learned_projection`` / ``co_activation`` /
  ``goal_replay``: a Python part object (the reference path's own class) that mirrors the C++
  part; reading it brings the mirror up to date, its ``set_state`` goes on to the C++ part. The
  mirrors are what give the agent file the same dicts, byte for byte.
"""

from __future__ import annotations

import numpy as np

from ._agent_config import ENGINE_PARAMS
from ._core import NativeAgent
from .commands import as_commands

# The parts the C++ agent holds, by the agent file's names, in the order the mirrors are set.
PART_NAMES = ("bit_statistics", "learned_projection", "co_activation", "goal_replay")
_SEED_LIMIT = 2 ** 64


def runs_native(planner, planner_class) -> bool:
    """Whether an Agent with ``planner`` runs in C++: a bc.Planner whose rule is the built-in
    one (``Planner._runs_native``: no rule method overridden; an ExplorationSchedule, not a
    callable; ``hazard_goal_explore_horizon`` 0) and whose ``choose``, ``reset`` and
    ``drop_chain`` are bc.Planner's."""
    if not isinstance(planner, planner_class) or planner.__dict__.get("_native") is None:
        return False
    if planner.hazard_goal_explore_horizon:
        # a lab variant (docs/lab/runs/hazard-rule-2) that agent file version 2 does not hold:
        # such an agent takes the reference path, whose files (version 1) keep it
        return False
    cls = type(planner)
    return cls._runs_native() and all(getattr(cls, name) is getattr(planner_class, name)
                                      for name in ("choose", "reset", "drop_chain", "get_state", "set_state"))


class AgentPlanner:
    """The C++ agent's Planner, as the ``_native`` of its bc.Planner (planner.py reads and
    writes its state through ``get_state`` / ``set_state`` / ``subgoal`` / ``chain_rest``)."""

    def __init__(self, native: NativeAgent, detach=None):
        self._agent = native
        self._detach = detach

    def detach(self) -> None:
        """The Planner leaves the C++ rule (planner.py, _to_python): the Agent leaves the native path."""
        if self._detach is not None:
            self._detach()

    def get_state(self) -> dict:
        return self._agent.planner_state()

    def set_state(self, **values) -> None:
        self._agent.set_planner_state(**values)

    @property
    def subgoal(self):
        return self._agent.subgoal

    @property
    def chain_rest(self):
        return self._agent.chain_rest

    @property
    def cached_sequences(self) -> int:
        return self._agent.cached_sequences

    @property
    def discount_power(self):
        return self._agent.discount_power

    def reset(self) -> None:
        self._agent.reset_planner()

    def drop_chain(self) -> None:
        self._agent.drop_chain()

    def set_exploration(self, start: float, end: float, half_life: float) -> None:
        self._agent.set_exploration(start, end, half_life)

    def choose(self, *args, **kwargs):
        raise ValueError("this Planner is an Agent's and runs inside the C++ Agent: call agent.step(state); "
                         "to decide outside an Agent, make a Planner of its own (bc.Planner(**planner.get_config()))")


class PartView:
    """A part of the C++ agent as its Python object: attribute reads go to a mirror brought up
    to date first (a snapshot of the C++ part at that moment); ``get_state`` / ``set_state``
    read and write the C++ part (set_state checks the dict as the Python part does)."""

    __slots__ = ("_agent", "_name", "_mirror")

    def __init__(self, agent, name: str, mirror):
        object.__setattr__(self, "_agent", agent)
        object.__setattr__(self, "_name", name)
        object.__setattr__(self, "_mirror", mirror)

    def __getattr__(self, attribute):
        self._agent._pull_parts(self._name)
        return getattr(self._mirror, attribute)

    def __setattr__(self, attribute, value) -> None:
        if attribute == "MAX_GOALS" and self._name == "learned_projection":
            setattr(self._mirror, attribute, value)  # checked there first
            self._agent._native._set_max_goals(value)
            return
        raise AttributeError(f"agent.{self._name} is a view of the C++ agent's part: {attribute} cannot be set")

    def get_state(self) -> dict:
        self._agent._pull_parts(self._name)
        return self._mirror.get_state()

    def set_state(self, state) -> None:
        self._agent._pull_parts(self._name)
        self._mirror.set_state(state)
        self._agent._push_part(self._name)

    def __repr__(self) -> str:
        self._agent._pull_parts(self._name)
        return repr(self._mirror)


def planner_config(planner) -> dict:
    """The NativeAgent's planner group from a bc.Planner's parameters."""
    schedule = planner.exploration
    return {"exploration": (schedule.start, schedule.end, schedule.half_life), "discount": planner.discount,
            "failure_weight": planner.failure_weight, "min_score": planner.min_score, "chains": planner.chains,
            "max_hops": planner.max_hops, "node_budget": planner.node_budget, "max_chains": planner.max_chains,
            "replan": planner.replan, "chain_cache": planner.chain_cache, "chain_backoff": planner.chain_backoff,
            "chain_interval": planner.chain_interval, "work_budget": planner.work_budget,
            "hazard_weight": planner.hazard_weight, "hazard_explore_with_goal": planner.hazard_explore_with_goal}


def make_native(agent, engine_params: dict, engine_names=ENGINE_PARAMS) -> NativeAgent:
    """The C++ agent for a bc.Agent whose constructor has validated everything (the parts'
    rules, the masks, the goal, the Planner): the same configuration, and the Planner's state
    moved into it (its ``_native`` becomes the C++ agent's Planner)."""
    planner = agent.planner
    if isinstance(planner.__dict__.get("_native"), AgentPlanner):
        raise ValueError("planner: this Planner is already another Agent's (one Planner serves one Agent); "
                         "pass bc.Planner(**planner.get_config()) for a new one")
    learned = agent.learned_context
    seed = agent.seed
    native = NativeAgent(
        agent.n_bits, agent.command_mask, agent._goal, seed=None if seed is None or seed >= _SEED_LIMIT else int(seed),
        preset="paper", commands=agent.commands, discount_power=planner._discount_power.tolist(),
        engine={k: v for k, v in engine_params.items() if k in engine_names}, planner=planner_config(planner),
        context_mask=agent.context_mask, record_view=agent.record_view, observation_mask=agent.observation_mask,
        hazard=agent._hazard,
        learned_context=False if learned is None else {k: v for k, v in learned.items() if k != "within"},
        learned_within=None if learned is None else learned.get("within"),
        coarse_record_view=False if agent.coarse_record_view is None else dict(agent.coarse_record_view),
        goal_replay=False if agent._goal_replay is None else dict(agent._goal_replay.rule))
    if seed is not None and seed >= _SEED_LIMIT:  # numpy's stream for a seed beyond C++'s uint64
        native.rng_state = np.random.default_rng(seed).bit_generator.state
    state = planner.get_state()
    adapter = AgentPlanner(native, agent._leave_native)
    if state.get("subgoal") is not None:
        state["subgoal"] = np.asarray(state["subgoal"], dtype=bool)
    adapter.set_state(**state)
    planner.__dict__["_native"] = adapter
    return native


def start(agent, engine_params: dict) -> None:
    """Put ``agent`` (made and validated by bc.Agent's constructor) on the native path."""
    agent._native = make_native(agent, engine_params, ENGINE_PARAMS)
    agent._engine = agent._native.engine
    agent._views = {name: PartView(agent, name, part) for name, part in (
        ("bit_statistics", None if agent._learned is None else agent._learned.statistics),
        ("learned_projection", agent._learned), ("co_activation", agent._counts()),
        ("goal_replay", agent._goal_replay)) if part is not None}


class NativePath:
    """bc.Agent's attributes that the C++ agent holds on the native path (mixed into
    :class:`becca_cpp.Agent`; on the Python path they are the Agent's own)."""

    @property
    def engine(self):
        """The S-Learning Engine (a bc.Engine; on the native path a live view of the C++ agent's
        engine). Setting it to a bc.Engine of n_bits makes that the agent's engine (on the native
        path its content is copied into the C++ agent and the object becomes a view of it)."""
        return self._engine

    @engine.setter
    def engine(self, engine) -> None:
        with self._lock:
            if self._native is not None:
                self._native.engine = engine
            self._engine = engine

    @property
    def rng(self) -> np.random.Generator:
        """The agent's random generator (numpy's, PCG64 unless set otherwise). On the native path
        the stream is the C++ agent's (the same PCG64 stream): ``agent.rng`` is a Generator on it
        that stays the agent's until the next :meth:`step`, which takes its draws into account;
        take ``agent.rng`` again after a step. Settable (native path: a PCG64 Generator)."""
        with self._lock:  # (a step from another thread resets _rng_out)
            native = self._native
            if native is None:
                return self._rng
            rng = self._rng_out
            if rng is None:
                rng = np.random.Generator(np.random.PCG64())
                rng.bit_generator.state = native.rng_state
                self._rng_out = rng
            return rng

    @rng.setter
    def rng(self, rng) -> None:
        with self._lock:
            native = self._native
            if native is None:
                self._rng = rng
                return
            if not isinstance(rng, np.random.Generator) or type(rng.bit_generator) is not np.random.PCG64:
                raise ValueError(f"rng: the agent's built-in Planner draws from a PCG64 stream in C++; expected a "
                                 f"numpy Generator on PCG64, got {rng!r}")
            native.rng_state = rng.bit_generator.state
            self._rng_out = rng

    @property
    def commands(self) -> np.ndarray:
        """The action set for exploration (read-only (n_commands, n_bits) bool array). Settable; on
        the native path the new rows are checked at once (ValueError naming ``commands``), on the
        Python path the commands the Planner draws from them are checked at each step."""
        return self._commands

    @commands.setter
    def commands(self, commands) -> None:
        with self._lock:
            if self._native is not None:
                commands = as_commands(commands, self.command_mask)
                self._native.set_commands(commands)
                self._valid_commands = commands
            self._commands = commands
            try:  # the agent file keeps the action set in effect (when it is a valid one)
                self._init_arguments["commands"] = as_commands(commands, self.command_mask)
            except ValueError:
                pass

    def _rng_state(self) -> dict:
        if self._native is None or self._rng_out is not None:
            return self.rng.bit_generator.state
        return self._native.rng_state

    @property
    def steps(self) -> int:
        """Number of :meth:`step` calls."""
        return self._steps if self._native is None else self._native.steps

    @property
    def last_event(self):
        """The engine's event for the last observed state ("none", "stored", "following",
        "success", "failure", "hazard"), or None (before the first step, after :meth:`reset`)."""
        return self._last_event if self._native is None else self._native.last_event

    @property
    def projections_added(self) -> int:
        """Number of projected tails passed to ``library.add`` (new ones and reinforced duplicates)."""
        return self._projections_added if self._native is None else self._native.projections_added

    def _counts(self):
        """The bit-pair counts (the coarse view's, else the goal replay's own), or None."""
        if self._coarse is not None:
            return self._coarse.counts
        return None if self._goal_replay is None else self._goal_replay.counts

    def _pull_parts(self, name=None) -> None:
        """Bring the Python part objects up to date with the C++ agent's parts (native path): the
        part ``name`` and those it reads (the learned projection its bit counts, the goal replay
        its bit-pair counts), or all of them."""
        native = self._native
        if native is None:
            return
        if self._learned is not None and name in (None, "bit_statistics", "learned_projection"):
            self._learned.statistics._restore(native._saved("bit_statistics"))
            if name != "bit_statistics":
                self._learned._restore(native._saved("learned_projection"))
        counts = self._counts()
        if counts is not None and name in (None, "co_activation", "goal_replay"):
            counts._restore(native._saved("co_activation"))
        if name in (None, "goal_replay", "co_activation"):
            if self._goal_replay is not None:
                self._goal_replay._restore(native._saved("goal_replay"))  # (and the coarse view's held flag)
            elif self._coarse is not None:
                self._coarse.held = native._saved("coarse_record_view")

    def _push_part(self, name: str) -> None:
        """Give the C++ agent the Python part object's state (after its set_state checked it)."""
        native = self._native
        if name == "bit_statistics":
            native._restore(name, self._learned.statistics._saved())
        elif name == "learned_projection":
            native._restore(name, self._learned._saved())
        elif name == "co_activation":
            native._restore(name, self._counts()._saved())
        else:
            if self._goal_replay.own_counts:
                native._restore("co_activation", self._goal_replay.counts._saved())
            native._restore(name, self._goal_replay._saved())

    def _leave_native(self) -> None:
        """Move to the Python path for good (the Planner leaves the C++ rule for a callable
        exploration, or a saved stream is not PCG64). The engine stays the view of the C++
        agent's; the parts, the stream, the counters and the Planner's state become the Python
        objects' (the Planner's a C++ rule of its own, unless it is leaving for the Python rule)."""
        with self._lock:
            native = self._native
            if native is None:
                return
            adapter = self.planner.__dict__.get("_native")
            if isinstance(adapter, AgentPlanner):
                values = adapter.get_state()
                values["subgoal"] = adapter.subgoal
                self.planner.__dict__["_native"] = None
                self.planner._make_native(values)
            self._pull_parts()
            self._rng = self.rng
            self._steps, self._last_event = native.steps, native.last_event
            self._projections_added = native.projections_added
            self._native = self._rng_out = None

    @property
    def bit_statistics(self):
        """The learned projection's bit counts (bc.BitStatistics), or None."""
        if self._learned is None:
            return None
        return self._learned.statistics if self._native is None else self._views["bit_statistics"]

    @property
    def learned_projection(self):
        """The learned projection (:class:`LearnedProjection`: its rule, its ``statistics`` and,
        with ``per_goal``, the goal-history counts of other goals), or None."""
        return self._learned if self._native is None or self._learned is None else self._views["learned_projection"]

    @property
    def coarse_record_view(self):
        """The coarse recording view's rule (a dict), or None."""
        return None if self._coarse is None else self._coarse.rule

    @property
    def co_activation(self):
        """The coarse recording view's bit-pair counts (bc.CoActivation), or None."""
        if self._coarse is None:
            return None
        return self._coarse.counts if self._native is None else self._views["co_activation"]

    @property
    def goal_replay(self):
        """The goal-group replay (:class:`GoalReplay`: its ``rule``, the last replayed groups
        ``view``, the kept states ``recent()``), or None."""
        if self._native is None or self._goal_replay is None:
            return self._goal_replay
        return self._views["goal_replay"]
