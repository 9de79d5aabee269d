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

from ._core import NativeAgent

# The parts the C++ agent holds, by the agent file's names, in the order the mirrors are set.
PART_NAMES = ("bit_statistics", "learned_projection", "co_activation", "goal_replay")
_SEED_LIMIT = 2 ** 64


def runs_native(planner, planner_class) -> bool:
    """Whether an Agent with ``planner`` runs in C++: a bc.Planner whose rule is the built-in
    one (``Planner._runs_native``: no rule method overridden; an ExplorationSchedule, not a
    callable) and whose ``choose``, ``reset`` and ``drop_chain`` are bc.Planner's."""
    if not isinstance(planner, planner_class) or planner.__dict__.get("_native") is None:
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
        self._agent._pull_parts()
        return getattr(self._mirror, attribute)

    def __setattr__(self, attribute, value) -> None:
        if attribute == "MAX_GOALS" and self._name == "learned_projection":
            setattr(self._mirror, attribute, value)  # checked there first
            self._agent._native._set_max_goals(value)
            return
        raise AttributeError(f"agent.{self._name} is a view of the C++ agent's part: {attribute} cannot be set")

    def get_state(self) -> dict:
        self._agent._pull_parts()
        return self._mirror.get_state()

    def set_state(self, state) -> None:
        self._agent._pull_parts()
        self._mirror.set_state(state)
        self._agent._push_part(self._name)

    def __repr__(self) -> str:
        self._agent._pull_parts()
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


def make_native(agent, engine_params: dict, engine_names) -> NativeAgent:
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
