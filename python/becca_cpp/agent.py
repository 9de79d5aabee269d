"""The Agent: sets goals and runs the S-Learning Engine and the Planner (paper, Fig. 1).

Paper, II-A: "The Agent sets goals for the system. The goals are expressed in terms [of] the
sensory state information available from the World. [...] Goals can change over time, and
the Agent can use new state information to decide when and how to change them." Here the
Agent owns one :class:`becca_cpp.Engine` (the learner) and one :class:`becca_cpp.Planner`
(the decider); :meth:`Agent.step` is one pass of the BECCA loop on the agent's side.
"""

from __future__ import annotations

import threading
from typing import Callable, Optional

import numpy as np

from . import _agent_native
from ._agent_config import (  # noqa: F401  (the names of becca_cpp.agent, re-exported)
    _MAX_COUNTER,
    _MAX_STATE_INT,
    COARSE_RECORD_VIEW,
    CONTEXTS,
    ENGINE_EVENTS,
    ENGINE_PARAMS,
    GOAL_REPLAY,
    GOAL_REPLAY_MAX_HISTORY,
    LEARNED_CONTEXT,
    PRESETS,
    RENAMED_PRESETS,
    TRANSFORM_KEYWORDS,
    ObservationMask,
    RecordingView,
    TransformSettings,
    _names_groups,
    _route,
    as_coarse_record_view,
    as_goal,
    as_goal_replay,
    as_learned_context,
    as_mask,
    context_mask_for,
    for_world_arguments,
    make_parts,
    make_planner,
    parameter_groups,
    resolve_preset,
)
from ._agent_native import NativePath
from ._agent_py import PythonPath
from ._agent_state import AgentFiles
from ._core import (  # noqa: F401  (CoarseRecordingView, GoalReplay: names of becca_cpp.agent the docs use)
    MAX_BITS,
    CoarseRecordingView,
    ContextProjection,
    Engine,
    Goal,
    GoalReplay,
    LearnedProjection,
)
from .commands import as_command_mask, as_commands, single_bit_commands
from .planner import FOLLOW, FOLLOW_CHAIN, Decision, ExplorationSchedule, Planner  # noqa: F401

__all__ = ["Agent", "CONTEXTS", "PRESETS", "LEARNED_CONTEXT", "COARSE_RECORD_VIEW", "ENGINE_PARAMS", "TRANSFORM_KEYWORDS",
           "ObservationMask", "RecordingView", "ContextProjection", "LearnedProjection"]

class Agent(AgentFiles, NativePath, PythonPath, TransformSettings):
    """An S-Learning agent: observe a state, learn, plan, return the command to issue.

    Parameters (docs/agent.md, "Parameters", and a section for each transform)
    ----------
    n_bits : int
        Length of the world's states (1..MAX_BITS, 1024).
    command_mask : bool array (n_bits,)
        True on the command bits (the world's ``command_mask``).
    goal : bc.Goal, a bool mask (n_bits,), a list / 2-D array of masks, or None
        Satisfied when any mask's bits are all set in a state. None only with a ``hazard``.
    hazard : as ``goal``, or None (keyword; default None, the agent without hazards)
        States to avoid, beyond the paper (docs/algorithm.md, "Hazards"). Settable.
    seed : int >= 0 or None
        Seed of the random stream (numpy's ``default_rng(seed)``); None: fresh entropy.
    planner : None, a dict, a Planner class or instance, or any object with ``choose``
        The decision rule (the Planner's group: a dict of :class:`Planner`'s parameters, or a
        class instantiated with the planner keywords). An object that is no :class:`Planner`
        is a bare controller: its command is issued, nothing is followed on its behalf.
    commands : (n_commands, n_bits) bool array, default single_bit_commands(command_mask)
        The action set for exploration.
    goal_callback : callable (agent, state) -> goal or None
        Called by :meth:`set_goal_for` each step; a non-None result becomes the goal.
    observation_mask, context_mask, record_view : bool masks (n_bits,) or None
        The observation mask, context projection and recording view (docs/agent.md); None
        (the default) is the paper's agent.
    learned_context, coarse_record_view, goal_replay : None, "default" or a dict
        The default agent's learned parts (docs/agent.md, "The default agent"; their keys and
        defaults: :data:`LEARNED_CONTEXT`, :data:`COARSE_RECORD_VIEW`, ``GOAL_REPLAY``).
    engine : dict or None
        The engine's parameters (:data:`ENGINE_PARAMS`, passed to bc.Engine).
    **params
        The same parameters as flat keywords, routed by name (``_route``: ENGINE_PARAMS to the
        engine, every other name to the Planner class). Unknown names, and a name given both
        flat and in its group, raise ValueError.

    :meth:`step` runs the pipeline of docs/agent.md, "One iteration". With the built-in
    Planner (None, a dict, bc.Planner, or a bc.Planner that overrides none of the rule's
    methods) the whole step runs in the C++ Agent (``_core.NativeAgent``, the native path,
    module ``_agent_native``); with any other Planner it runs in Python (the reference path,
    ``_agent_py``; docs/agent.md, "Another Planner"). Both decide the same and save the same.

    Attributes: ``engine`` (a bc.Engine; on the native path a live view of the C++ agent's),
    ``planner``, ``goal`` and ``hazard`` (settable), ``commands``, ``rng``, ``last_event``,
    ``last_decision``, ``steps``, ``projections_added``, ``context_mask``, ``record_view``,
    ``observation_mask``, ``learned_context``, ``bit_statistics``, ``learned_projection``,
    ``coarse_record_view``, ``co_activation``, ``goal_replay``, ``preset``, ``seed``.
    """

    def __init__(self, n_bits: int, command_mask, goal, seed: Optional[int] = None, planner=None,
                 commands=None, goal_callback: Optional[Callable] = None, context_mask=None,
                 observation_mask=None, record_view=None, learned_context=None, coarse_record_view=None,
                 goal_replay=None, engine=None, hazard=None, **params):
        # The constructor's arguments, every one of them (a parameter added to the signature is
        # included without further ado): the agent file stores them to rebuild the agent.
        self._init_arguments = {k: v for k, v in locals().items() if k not in ("self", "params", "__class__")}
        self._init_arguments.update(params)
        self._native = None  # the C++ agent, on the native path (module _agent_native)
        self._rng_out = None  # the Generator agent.rng handed out on the native path (see rng)
        # One lock serializes the methods that change or read the whole agent (step, the goal,
        # reset, get_state / set_state, to_bytes and so save and pickle), so an agent used from
        # several threads is never saved half-way through a step. Re-entrant: step sets the goal.
        self._lock = threading.RLock()
        if engine is None:  # not stored when not given: the file of an agent made without it stays the same
            del self._init_arguments["engine"]
        if hazard is None:  # (the same)
            del self._init_arguments["hazard"]
        if not isinstance(n_bits, (int, np.integer)) or isinstance(n_bits, bool) or not 1 <= n_bits <= MAX_BITS:
            raise ValueError(f"n_bits: expected an int in 1..{MAX_BITS}, got {n_bits!r}")
        self.n_bits = int(n_bits)
        self.command_mask = as_command_mask(command_mask, self.n_bits)
        self.command_mask.setflags(write=False)
        self._non_command_bits = np.flatnonzero(~self.command_mask)
        self._checked_commands = set()  # bytes of bool commands step() has checked (see _is_command)
        if commands is None:
            commands = single_bit_commands(self.command_mask)
        self._commands = as_commands(commands, self.command_mask)
        self._valid_commands = self._commands  # validated: a bc.Planner's commands come from these rows
        if goal_callback is not None and not callable(goal_callback):
            raise ValueError("goal_callback: expected a callable (agent, state) -> goal or None, "
                             f"got {goal_callback!r}")
        self.goal_callback = goal_callback
        self._projections_added = 0
        self.preset = None  # the for_world preset this agent was made with, if any

        engine_params, planner_params = make_parts(self, observation_mask, learned_context, coarse_record_view,
                                                   goal_replay, context_mask, record_view, engine, planner, params)
        self.planner = make_planner(planner, planner_params)
        self._engine = Engine(self.n_bits, **engine_params)

        if seed is not None and (not isinstance(seed, (int, np.integer)) or isinstance(seed, bool) or seed < 0):
            raise ValueError(f"seed: expected an int >= 0 or None, got {seed!r}")
        self.seed = seed
        self._rng = np.random.default_rng(seed)
        self._hazard = None if hazard is None else self._as_goal(hazard, "hazard")
        # The bits a hazard tail's first element keeps: all but the command bits.
        self._hazard_view = ~self.command_mask
        self._hazard_view.setflags(write=False)
        if goal is None and self._hazard is None:
            self._as_goal(goal)  # ValueError: an agent needs a goal, a hazard or both
        self._goal = None if goal is None else self._as_goal(goal)
        self._last_event = None
        self._steps = 0
        if (self._native_path and _agent_native.runs_native(self.planner, Planner)
                and all(getattr(type(self), name) is getattr(Agent, name) for name in self._PYTHON_STEP_HOOKS)):
            _agent_native.start(self, engine_params)

    # Whether an Agent whose Planner is the built-in one runs in C++ (module _agent_native);
    # ReferenceAgent sets it False: the Python reference path, whatever the Planner. A subclass
    # that overrides one of the step's Python hooks below takes the reference path too (the C++
    # step would not call it).
    _native_path = True
    _PYTHON_STEP_HOOKS = ("carry_out", "_observed_goal", "_python_step", "_is_command")

    # ------------------------------------------------------------------------------------

    @classmethod
    def for_world(cls, world, goal=None, seed: Optional[int] = None, context=None,
                  preset: str = "auto", **params) -> "Agent":
        """An Agent for ``world``: n_bits and command_mask from it, goal from ``goal_mask()``.

        ``goal`` defaults to ``world.goal_mask()`` (ArmWorld: the "hand within 4 cm of the
        target" bit); a world without one needs an explicit goal (else ValueError). The
        action set defaults to ``world.commands()`` when the world has that method.

        ``context`` sets the context mask (see the class docstring): None (default: no context
        mask beyond what the preset sets; the presets "paper" and "learned" set none), a name of :data:`CONTEXTS` ("vision", "relative", "relative_fine", "joints"), a list/tuple of
        group names of ``world.layout()``, or a bool mask of n_bits. Names need a world with
        ``layout()`` and ``group(name)`` that has those groups (else ValueError).
        ``record_view`` (see the class docstring) takes the same forms, e.g. "joints".

        ``preset`` picks the starting configuration (:data:`PRESETS`); explicit arguments
        override its entries. "auto" (the default) is "learned" on every world: the agent that
        learns from the bits alone (n_bits, command_mask, the goal and the state stream; no
        ``layout()``, no group names; docs/agent.md, "The default agent"). "paper" is the
        paper's agent; "named_views" (the arm's named masks, the former arm default) needs a world
        with ArmWorld's groups (else ValueError). The chosen name is kept as ``agent.preset``.

        ``params`` are the constructor's keywords, flat or grouped (``engine={...}``,
        ``planner={...}``); a preset's entry joins its group when the group is given as a
        dict, and its planner entries are left out when ``planner`` is an instance.
        """
        goal, preset = for_world_arguments(world, goal, context, preset, params)
        agent = cls(int(world.n_bits), world.command_mask, goal, seed=seed, **params)
        agent.preset = preset
        return agent

    context_mask_for = staticmethod(context_mask_for)

    def __reduce__(self):
        # pickle and copy.deepcopy go through the agent file's bytes; callables travel beside
        # them (pickled by pickle itself).
        callables = {}
        data = self.to_bytes(callables)
        return (_agent_from_bytes, (type(self), data, callables))

    # ------------------------------------------------------------------------------------

    @property
    def goal(self):
        """The current goal (bc.Goal).

        Set it at any step to a bc.Goal or a mask (or masks). If the new goal differs from the
        old one, the plan being followed is cancelled: it was chosen for the old goal, and
        judging it against the new one would reinforce or weaken it for the wrong reason. With
        the learned projection's ``per_goal`` (the default agent's), the goal-history counts
        switch to the new goal's (:meth:`LearnedProjection.on_goal`); with the goal replay, a
        goal not reached before has the kept states replayed over its groups
        (docs/lab/decisions/goal-replay.md).
        """
        return self._goal

    @goal.setter
    def goal(self, goal) -> None:
        with self._lock:
            if goal is None and self._hazard is None:
                self._as_goal(goal)  # ValueError: an agent needs a goal, a hazard or both
            goal = None if goal is None else self._as_goal(goal)
            if goal is self._goal:
                return
            if self._native is not None:  # the C++ agent's setter does what the lines below do
                self._native.goal = goal
                self._goal = goal
                return
            self._python_set_goal(goal)

    @property
    def hazard(self):
        """The states to avoid (a bc.Goal), or None (beyond the paper; docs/algorithm.md, "Hazards").

        Set it to a bc.Goal, a mask or masks (validated as the goal is), or None; an agent needs
        a goal, a hazard or both. A state that satisfies the hazard (and not the goal) fails the
        followed plan at once and stores the history's tails as knowledge of failure; the Planner
        lowers each command's score by its known danger and explores among the least dangerous
        commands. Changing it cancels nothing: the library's sequences do not depend on it.
        """
        return self._hazard

    @hazard.setter
    def hazard(self, hazard) -> None:
        with self._lock:
            if hazard is None and self._goal is None:
                raise ValueError("hazard: the agent has no goal; an agent needs a goal, a hazard or both")
            hazard = None if hazard is None else self._as_goal(hazard, "hazard")
            if self._native is not None:
                self._native.hazard = hazard
            self._hazard = hazard

    @property
    def last_decision(self) -> Optional[str]:
        """The Planner's last decision (:data:`becca_cpp.planner.DECISIONS`: "follow",
        "continue", "follow_chain", "explore_unfamiliar", "explore_no_plan",
        "explore_epsilon"), or None (before the first step, after :meth:`reset`, or with a
        bare controller that does not report one)."""
        if self._native is not None:
            return self._native.last_decision
        if self._decides:
            return self.planner.last_decision
        return getattr(self.planner, "last_decision", None)

    def set_goal_for(self, state):
        """Hook: return a new goal for this state, or None to keep the current one.

        Called at the start of every :meth:`step`, before the engine observes ``state``.
        The default calls ``goal_callback(agent, state)`` if one was given, else keeps the
        goal. Subclasses override it to set goals from the state (paper, II-A: "the Agent can
        use new state information to decide when and how to change them").
        """
        if self.goal_callback is not None:
            return self.goal_callback(self, state)
        return None

    def step(self, state) -> np.ndarray:
        """One BECCA step: observe ``state``, learn, plan; return the command to issue.

        ``state`` is the world's latest state (bool array of n_bits, its command bits holding
        the command that produced it). Returns a bool array of n_bits with only command bits
        set; it may be a read-only view, copy it before changing it.

        The pipeline, in this order (docs/agent.md, "One iteration"): the goal
        (:meth:`set_goal_for`); the observation mask; the learned projection's counts; the
        engine observes (against the Planner's sub-goal on a chain segment); the context
        projection and the learned projection add their tails; the Planner decides; the Agent
        carries the decision out (:meth:`carry_out`).
        """
        with self._lock:
            # (Written out for speed: the step runs every iteration, and each Python call it saves
            # costs about a microsecond in the loop. The calls it skips would do nothing.)
            new_goal = self.set_goal_for(state)
            if new_goal is not None:
                self.goal = new_goal
            native = self._native
            if native is not None:  # the native path: steps 2-8 in C++ (agent.hpp)
                if self._rng_out is not None:  # the user drew from agent.rng since the last step
                    native.rng_state = self._rng_out.bit_generator.state
                    self._rng_out = None
                return native.step(state)
            return self._python_step(state)

    @staticmethod
    def carry_out(engine, decision: Decision) -> np.ndarray:
        """Carry out a Planner's :class:`~becca_cpp.planner.Decision` on ``engine``; return its command.

        The one place where a decision reaches the Engine (besides it, only the Agent's own
        goal handling cancels a plan: a goal change, or the goal reached on the way to a
        junction): cancel the followed plan if the decision says so, then start following the
        decision's plan ("follow", "follow_chain") with its ``steps_to_goal``. "continue" and
        the explorations leave the Engine as it is.
        """
        if decision.cancel:
            engine.cancel()
        kind = decision.kind
        if kind == FOLLOW or kind == FOLLOW_CHAIN:  # decision.starts_plan
            engine.follow(decision.plan, decision.steps_to_goal)
        return decision.command

    def reset(self) -> None:
        """Start a new episode: forget the engine's history and expectation, keep the library."""
        with self._lock:
            if self._native is not None:
                self._native.reset()
                return
            self._python_reset()

    # ------------------------------------------------------------------------------------

    def _as_context_mask(self, mask, what="context_mask"):
        """Validated read-only bool mask of n_bits with a bit set, or None."""
        return as_mask(mask, self.n_bits, what)

    def _as_goal(self, goal, what: str = "goal"):
        """A bc.Goal of n_bits (the goal's and the hazard's check; ``what`` names the parameter)."""
        return as_goal(goal, self.n_bits, what)

    def __repr__(self) -> str:
        return (f"Agent(n_bits={self.n_bits}, commands={len(self.commands)}, "
                f"library={len(self.engine.library)} sequences, steps={self.steps})")


class ReferenceAgent(Agent):
    """bc.Agent on its Python reference path whatever the Planner: the orchestration written in
    Python (the step, the goal, the parts' hooks), the Planner's rule in C++ drawing from a numpy
    Generator. The same decisions as bc.Agent's native path (tests/python/agent/test_native_agent.py
    compares the two step by step); for tests and for reading, at Python's speed."""

    _native_path = False


def _agent_from_bytes(cls, data, callables):
    """Unpickling helper (see Agent.__reduce__)."""
    return cls.from_bytes(data, callables=callables)
