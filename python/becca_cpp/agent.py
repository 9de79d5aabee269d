"""The Agent: sets goals and runs the S-Learning Engine and the Planner (paper, Fig. 1).

Paper, II-A: "The Agent sets goals for the system. The goals are expressed in terms [of] the
sensory state information available from the World. [...] Goals can change over time, and
the Agent can use new state information to decide when and how to change them." Here the
Agent owns one :class:`becca_cpp.Engine` (the learner) and one :class:`becca_cpp.Planner`
(the decider); :meth:`Agent.step` is one pass of the BECCA loop on the agent's side.
"""

from __future__ import annotations

import binascii
import os
import stat
import threading
from typing import Callable, Optional

import numpy as np

from . import _agent_file, _agent_native
from ._core import (
    MAX_BITS,
    CoarseRecordingView,
    ContextProjection,
    Engine,
    Goal,
    GoalReplay,
    LearnedProjection,
    _write_file,
)
from .commands import as_command_mask, as_commands, single_bit_commands
from .planner import FOLLOW, FOLLOW_CHAIN, Decision, ExplorationSchedule, Planner
from .world import check_world

__all__ = ["Agent", "CONTEXTS", "PRESETS", "LEARNED_CONTEXT", "COARSE_RECORD_VIEW", "ENGINE_PARAMS", "TRANSFORM_KEYWORDS",
           "ObservationMask", "RecordingView", "ContextProjection", "LearnedProjection"]

# How the Agent's parameters are grouped (docs/agent.md, "Parameters"). The engine's and the
# Planner's parameters are two groups: ``Agent(..., engine={...}, planner=Planner or {...})``.
# Flat keywords (``Agent(..., max_length=16, chains=True)``, the presets, agent files) stay
# accepted and are routed by _route: the names below go to bc.Engine (defaults and their
# sources: docs/algorithm.md), every other name to the Planner, whose constructor checks it.
ENGINE_PARAMS = ("max_length", "initial_weight", "reinforce_amount", "weaken_factor",
                 "drop_threshold", "capacity",
                 # continual recording (docs/algorithm.md; off unless record=True)
                 "record", "recurrence_threshold", "candidate_capacity", "forget_after", "max_window")

# The Agent's own keywords for its state transforms (the pipeline below), in pipeline order.
TRANSFORM_KEYWORDS = ("observation_mask", "learned_context", "context_mask", "record_view", "coarse_record_view",
                      "goal_replay")


# Named context masks for Agent.for_world (groups of the paper's Table I, by the names of
# world.layout()). Context projection is an interpretation beyond the paper: see
# docs/agent.md, "Context projection".
#   "vision":   where the target is (x, y) and where it is relative to the hand (radial and
#               coarse angular error); Table I's fine angular error is left out, so the
#               projected contexts recur more often.
#   "relative": only where the target is relative to the hand; the absolute target position is
#               left out, so contexts learnt for one target set may also occur for another.
#   "relative_fine": "relative" plus the fine angular error (10-degree bins): the best of the
#               measured variants on the full protocol (docs/agent.md), used by `becca reach`.
CONTEXTS = {
    "vision": ("target_x", "target_y", "target_radial_error", "target_angular_error"),
    "relative": ("target_radial_error", "target_angular_error"),
    "relative_fine": ("target_radial_error", "target_angular_error", "target_angular_error_fine"),
    # "joints": the coarse joint angles (10-degree bins). As a record_view (below) it makes
    # continual recording learn the arm's routine moves, which chained plans join into routes
    # to novel goals (docs/agent.md, "Recording view").
    "joints": ("shoulder_coarse", "elbow_coarse"),
}


# Configurations for Agent.for_world(preset=...) (docs/agent.md, "Presets"). Each choice of the
# "learned" preset has a page of its own under docs/lab/decisions/ (what, why, the numbers).
#   "paper":   the paper's agent: whole states, goal-triggered storage only, direct plans only;
#              no capacity (the paper names none).
#   "named_views": the arm's named-view agent: contexts and recording over Table I groups chosen by
#              name (relative_fine, joints), chained plans; needs ArmWorld's layout(). Capacity
#              10,000 sequences, about twice what the paper's protocol stores on the arm
#              (docs/lab/decisions/capacity.md).
#   "learned": the default: nothing but n_bits, the command mask, the goal and the stream
#              (docs/agent.md, "The default agent"). Its parts and their pages:
#              learned_context (learned-projection.md, tails-on-success.md, loop-erasure.md),
#              max_length 16 (max-length-16.md), replan (replanning.md), record + chains
#              (recording-and-chains.md), exploration 0.3 -> 0 (exploration-to-zero.md),
#              weaken_factor 0.1 (weaken-factor.md), coarse_record_view (coarse-record-view.md),
#              goal_replay (goal-replay.md), work_budget 20,000 (work-budget.md), capacity 50,000
#              (capacity.md).
PRESETS = {
    "paper": {},
    "named_views": {"context": "relative_fine", "max_length": 16, "max_window": 5, "record_view": "joints", "chains": True,
             "capacity": 10_000},
    "learned": {"learned_context": "default", "max_length": 16, "replan": True, "capacity": 50_000,
                "record": True, "max_window": 5, "chains": True, "chain_cache": True, "chain_backoff": 16,
                "work_budget": 20_000,
                "exploration": ExplorationSchedule(start=0.3, end=0.0, half_life=2000.0), "weaken_factor": 0.1,
                "coarse_record_view": "default", "goal_replay": "default"},
}

# Former preset names: for_world names the new one; agent files that hold an old one load.
RENAMED_PRESETS = {"best": "named_views"}

# The rules of the "learned" preset's parts. Each key and default is defined once, in C++
# (becca::agent::LearnedContextConfig::learned(), CoarseRecordViewConfig, GoalReplayConfig), and
# read here; what each key does: docs/algorithm.md, "The learned default".
#   learned projection: max_frequency 0.8 (docs/lab/decisions/max-frequency.md), per_goal
#     (per-goal-counts.md), narrow_after 3 with narrow_slow (narrowing.md);
#   coarse recording view: a bit only ever on with a coarser one is left out of the recorded
#     windows (coarse-record-view.md);
#   goal replay: on a goal change, the last `history` states recorded again over the goal bits'
#     one-hot groups (goal-replay.md).
LEARNED_CONTEXT = LearnedProjection.default_rule()
COARSE_RECORD_VIEW = CoarseRecordingView.default_rule()
GOAL_REPLAY = GoalReplay.default_rule()
GOAL_REPLAY_MAX_HISTORY = GoalReplay.MAX_HISTORY  # the largest "history" (states kept for the replay)


def _names_groups(value) -> bool:
    """Whether ``value`` names groups for :meth:`Agent.context_mask_for` (a CONTEXTS name or a
    list of group names) rather than giving a mask."""
    return isinstance(value, str) or (isinstance(value, (list, tuple)) and bool(value) and isinstance(value[0], str))


def _route(name: str) -> str:
    """Which group a keyword of :class:`Agent` / :meth:`Agent.for_world` belongs to: "agent"
    (the state transforms and ``context``), "engine" (:data:`ENGINE_PARAMS`) or "planner"
    (every other name; the Planner's constructor checks it). The one routing rule."""
    if name in TRANSFORM_KEYWORDS or name == "context":
        return "agent"
    return "engine" if name in ENGINE_PARAMS else "planner"


# ----------------------------------------------------------------------------------------
# The state transforms: the named steps of the Agent's pipeline (docs/agent.md, "One
# iteration"). Each is off (None) unless its constructor keyword is given; all are beyond the
# paper. ContextProjection, CoarseRecordingView, LearnedProjection and GoalReplay are C++
# (becca::agent, cpp/include/becca/agent/; bound in cpp/bindings/bind_<name>.cpp), the other two
# Python. Agent.step applies them in this fixed order:
#   1. ObservationMask.view(state)             the state the engine and the Planner see
#   2. LearnedProjection.before_observe(state)  count the bits of every state
#      CoarseRecordingView.before_observe(...)  count bit pairs; now and then set the view
#      GoalReplay.before_observe(state)         keep the state (GoalReplay.on_goal runs when
#                                               the goal changes: Agent.goal's setter)
#   3. (engine.observe; RecordingView has configured the engine's continual recording)
#   4. ContextProjection.after_observe(...)     projected tails of a stored history
#   5. LearnedProjection.after_observe(...)     learned-projection tails of a judged history
# ----------------------------------------------------------------------------------------

# Bounds of a saved agent's state (set_state): ids are the engine's int64s; a counter may be
# at most 2**62, which leaves 2**62 steps before it could leave the int64 range. And the
# events Engine.observe returns.
_MAX_STATE_INT = 2 ** 63 - 1
_MAX_COUNTER = 2 ** 62
ENGINE_EVENTS = ("none", "stored", "following", "success", "failure", "hazard")


class ObservationMask:
    """The engine and the Planner see ``state & mask`` instead of the state (keyword
    ``observation_mask``; docs/agent.md, "Observation mask"). ``mask`` includes the command
    bits (plans carry their commands in them)."""

    def __init__(self, mask: np.ndarray):
        self.mask = mask

    def view(self, state) -> np.ndarray:
        """The state as the engine and the Planner see it (a new bool array)."""
        return np.asarray(state, dtype=bool) & self.mask


class RecordingView:
    """Continual recording over a view of the states (keyword ``record_view``; docs/agent.md,
    "Recording view"): a recorded window keeps ``view`` in its first element and ``view |
    command_mask`` in the others. Applied by the engine; this step only configures it."""

    def __init__(self, view: np.ndarray, command_mask: np.ndarray):
        self.view = view
        self.command_mask = command_mask

    def engine_params(self) -> dict:
        """The bc.Engine keywords that turn this view on (``record_view``, ``record_first_view``)."""
        return {"record_view": self.view | self.command_mask, "record_first_view": self.view}


class Agent:
    """An S-Learning agent: observe a state, learn, plan, return the command to issue.

    Parameters
    ----------
    n_bits : int
        Length of the world's states (1..MAX_BITS, 1024).
    command_mask : bool array (n_bits,)
        True on the command bits (the world's ``command_mask``).
    goal : bc.Goal, or a bool mask (n_bits,), or a 2-D array / list of masks, or None
        What counts as success: satisfied when any mask's bits are all set in a state. None
        (only with a ``hazard``): no goal, the task is to avoid the hazard.
    hazard : bc.Goal, a mask or masks (as ``goal``), or None, default None (keyword)
        States to avoid, beyond the paper (docs/algorithm.md, "Hazards"): a state satisfying
        it (and not the goal) is a failure. None (the default) is the agent without hazards,
        bit for bit. Settable (:attr:`hazard`); saved in agent files.
    seed : int or None, default None
        Seed of the agent's random generator (exploration). None draws fresh entropy.
    planner : Planner class, Planner instance, or dict, default Planner
        The decision rule and its parameters (the Planner's group). A class is instantiated
        with the planner parameters (``planner=bc.Planner, chains=True``); a dict is the
        parameters of :class:`Planner` (``planner={"chains": True}``); an instance comes
        configured, without planner keywords. A :class:`Planner` returns a
        :class:`~becca_cpp.planner.Decision` that the Agent carries out (:meth:`carry_out`).
        Any other object with ``choose(engine, state, goal, commands, rng) -> command`` is a
        bare controller: its command is issued and nothing is followed on its behalf (its
        ``reset()``, if it has one, is called by :meth:`reset`).
    commands : (n_commands, n_bits) bool array, default single_bit_commands(command_mask)
        The action set for exploration (the no-op plus each command bit by default).
    observation_mask : bool array (n_bits,) or None, default None
        None (the default) is the paper's agent. A mask makes the engine and the Planner see
        ``state & (mask | command_mask)`` instead of the state: a coarser view whose states
        recur, so continual recording finds recurring windows (an interpretation beyond the
        paper, docs/agent.md "Chained plans"). Goals should use bits inside the mask.
    record_view : bool array (n_bits,) or None, default None
        None (the default) records whole observed states (when ``record`` is on). A mask
        turns continual recording on (``record`` defaults to True with it) over a *view* of
        the states, an interpretation beyond the paper (docs/agent.md, "Recording view"): a
        recorded window keeps ``mask`` in its first element and ``mask | command_mask`` in
        the others. The first element's command bits are dropped (they say how that state
        was reached, not what follows), so a window can start after any command. The
        recorded windows match whole states by subset, so they give direct and chained plans
        from any state whose view they start with. At least one bit outside the command bits.
    goal_callback : callable (agent, state) -> goal or None, default None
        Called by the default :meth:`set_goal_for` each step before the engine observes the
        state; a non-None return value becomes the goal.
    context_mask : bool array (n_bits,) or None, default None
        None (the default) is the paper's agent. A mask turns on *context projection*, an
        interpretation beyond the paper (docs/agent.md): whenever the engine stores a
        goal-reaching history (event "stored"), every tail of it of length >= 2 (all end at
        the goal state) is also added to the library with its first element ANDed with the
        mask; the later elements (commands, goal bits) are kept whole. A projected tail whose
        first element has no bit left is skipped. ``library.add`` reinforces an exact
        duplicate, so a context that recurs gains weight. At least one bit must be set.
    learned_context : None, "default" or dict, default None
        None (the default) is the paper's agent. Otherwise the *learned projection*, beyond the
        paper (docs/agent.md, "The default agent"): the agent counts how often each bit is set
        (``bc.BitStatistics``, C++) over every state and over goal-reaching histories; when the
        engine stores a goal-reaching history (and, with ``tails_on_success``, when a followed
        plan succeeds) every tail of it goes to the library with its first element reduced to
        the bits ``bc.BitStatistics.project`` keeps (the command bits never). Keys (all
        optional): ``min_frequency``, ``min_recurrence``, ``min_lift`` (numbers, 0 = off),
        ``max_frequency`` (bits set in more of the states than this are never kept; 1 = off),
        ``by_lift`` (order of the recurrence rule; default: ``min_lift > 0``),
        ``tails_on_success`` (False), ``erase_loops`` (False: cut detours back to a state with
        the same projection before the tails are taken), ``per_goal`` (False: goal-reaching
        histories are counted together whatever the goal; True: each goal's apart, so lift is
        measured against the current goal's histories, see :class:`LearnedProjection`),
        ``narrow_after`` (0: off; k >= 1: a followed plan that succeeded k times and then fails
        from a state lacking bits common to its successes gets a narrowed copy requiring them,
        see :class:`LearnedProjection`), ``narrow_slow`` (False; True: the narrowing requires
        only missing *slow* bits, ``bc.BitStatistics.slow_bits``), ``within`` (None: any bit;
        a bool mask (n_bits,): the contexts keep only bits of the mask, a prior the caller gives,
        e.g. the sensors that say where the goal is relative to the agent; with
        :meth:`for_world`, also CONTEXTS names or group names). "default" is
        :data:`LEARNED_CONTEXT` (no ``within``: it needs no names).
    coarse_record_view : None, "default" or dict, default None
        None (the bare constructor's default) records whole states (or ``record_view``).
        Otherwise continual recording over the *coarse view*, learned from the data, beyond the
        paper (docs/algorithm.md, "Coarse recording view"): the agent counts how often each pair
        of bits is on together (``bc.CoActivation``, C++) and at steps ``first_update`` x 1, 2,
        4, ... sets the recording view to every non-command bit except those that refine a
        coarser bit (a bit seen ``min_support`` times that is only ever on with a coarser bit set
        in at most ``max_frequency`` of the states). Turns ``record`` on. Keys (all optional;
        missing ones come from :data:`COARSE_RECORD_VIEW`, the default agent's rule):
        ``min_support`` (int, 30), ``max_frequency`` (0.8), ``first_update`` (int, 1000),
        ``require_cover`` (False; True: the finer bits must also partition the coarser one,
        never on together and adding up to it), ``only_if_refined`` (True: the view is set only
        when it leaves out a bit, else whole states are recorded). "default" is
        :data:`COARSE_RECORD_VIEW`. Not with ``record_view``.
    goal_replay : None, "default" or dict, default None
        None (the bare constructor's default) does nothing at a goal change. Otherwise the
        goal-group replay, beyond the paper (:class:`GoalReplay`; docs/algorithm.md, "Goal-group
        replay"): the agent keeps its last ``history`` states; when its goal changes it records
        them again over the goal bits' one-hot groups, found from bit-pair counts, so that chained
        plans over those groups can reach the new goal. Needs continual recording (``record``).
        Keys (all optional; missing ones come from :data:`GOAL_REPLAY`): ``history`` (int, 8192),
        ``node_budget`` (int, 100000: the group search's bound per goal bit), ``set_view`` (True:
        the engine records over the groups from then on), ``hold_view`` (True: the coarse recording
        view's later updates no longer replace that view), ``scoped`` (True: the next goal change
        drops the windows lying within that view and gives the recording back to the coarse view,
        and a goal reached before replays nothing). "default" is :data:`GOAL_REPLAY`.
    engine : dict or None, default None
        The engine's parameters (the engine's group, passed to bc.Engine), e.g.
        ``engine={"max_length": 16, "capacity": 10_000}``: the names of :data:`ENGINE_PARAMS`.
    **params
        The same parameters as flat keywords, routed by name (:data:`ENGINE_PARAMS` to the
        engine, every other name to the Planner class): engine parameters (``max_length`` 5, ``initial_weight`` 1.0, ``reinforce_amount``
        1.0, ``weaken_factor`` 0.5, ``drop_threshold`` 0.2, ``capacity`` 0; continual
        recording ``record`` False, ``recurrence_threshold`` 2, ``candidate_capacity`` 4096,
        ``forget_after`` 0, ``max_window`` 0 (= max_length); see docs/algorithm.md) and the planner's parameters (for
        :class:`Planner`: ``exploration``, ``discount``, ``failure_weight``, ``min_score``,
        ``chains`` False, ``max_hops``, ``node_budget``, ``max_chains``, ``replan``,
        ``chain_cache``). Unknown names raise ValueError, and so does a name given both flat
        and in its group. Chains and recording are off in this constructor (the paper's agent); with
        whole states they did not help on the arm, with a ``record_view`` they do, and
        :meth:`for_world`'s "named_views" preset turns them on for the arm (docs/agent.md,
        "Defaults and presets"); on small worlds whose states recur they help as they are.
        :meth:`for_world`'s default ("learned") turns both on over whole states, beside
        ``learned_context`` and the Planner's ``replan``, with the Planner's ``chain_cache`` and
        ``chain_backoff`` bounding the cost of chain searches (docs/agent.md, "The default agent").
        While the Planner follows one sequence of a chain, the engine observes each state
        against the Planner's ``subgoal`` instead of ``goal`` (see ``_observed_goal``).

    The pipeline of :meth:`step`, in its fixed order (docs/agent.md, "One iteration"): the goal
    (:meth:`set_goal_for`; a new goal runs :class:`GoalReplay`, ``goal_replay``);
    :class:`ObservationMask` (``observation_mask``); the counts of :class:`LearnedProjection`
    (``learned_context``) and :class:`CoarseRecordingView`, the state kept by
    :class:`GoalReplay`; ``engine.observe`` (whose continual
    recording :class:`RecordingView`, ``record_view``, has configured); the tails of
    :class:`ContextProjection` (``context_mask``), then of :class:`LearnedProjection`; the
    Planner's decision; :meth:`carry_out`. A transform whose keyword is None is not in it.

    Attributes
    ----------
    engine : bc.Engine
        The S-Learning Engine (its ``library`` is the learned sequence library).
    planner : Planner (or the bare controller given)
    goal : bc.Goal
        Settable at any step (see the property).
    commands : read-only (n_commands, n_bits) bool array
    rng : numpy.random.Generator
    last_event : str or None
        The engine's event for the last observed state ("none", "stored", "following",
        "success", "failure").
    context_mask : read-only bool array (n_bits,) or None
    record_view : read-only bool array (n_bits,) or None
        The recording view as given (without the command bits), or None.
    observation_mask : read-only bool array (n_bits,) or None
        The bits of each state the engine and the Planner see (the given mask plus the command
        bits), or None (the default: the whole state, as in the paper).
    projections_added : int
        Number of projected tails passed to ``library.add`` (new ones and reinforced duplicates).
    learned_context : dict or None
        The learned projection's rule (see the parameter), or None.
    bit_statistics : bc.BitStatistics or None
        The bit counts of the learned projection (``get_state()`` / ``set_state()`` carry them).
    learned_projection : LearnedProjection or None
        The learned projection itself (with ``per_goal``, it holds the goal-history counts of
        the goals set before the current one).
    steps : int
        Number of :meth:`step` calls.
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

        # The state transforms (module comment above "class ObservationMask"), each None when off.
        self._observation = None
        if observation_mask is not None:
            mask = self._as_context_mask(observation_mask, "observation_mask") | self.command_mask
            mask.setflags(write=False)
            self._observation = ObservationMask(mask)
        rule = self._as_learned_context(learned_context)
        if rule is not None and rule.get("within") is not None:
            within = self._as_context_mask(rule["within"], "learned_context['within']")
            if not (within & ~self.command_mask).any():
                raise ValueError("learned_context['within']: no bit set outside the command bits "
                                 "(every context would be empty)")
            within.setflags(write=False)
            rule["within"] = within
        self._learned = None if rule is None else LearnedProjection(rule, self.n_bits, self.command_mask)
        self._narrowing = self._learned if rule is not None and rule["narrow_after"] else None
        # An agent file holds the rules in effect, not "default": a later version's may differ.
        self._init_arguments["learned_context"] = None if rule is None else dict(rule)
        rule = self._as_coarse_record_view(coarse_record_view)
        if rule is not None and record_view is not None:
            raise ValueError("pass either record_view= or coarse_record_view=, not both")
        self._coarse = None if rule is None else CoarseRecordingView(rule, self.n_bits, self.command_mask)
        self._init_arguments["coarse_record_view"] = None if rule is None else dict(rule)
        rule = self._as_goal_replay(goal_replay)
        self._goal_replay = None if rule is None else GoalReplay(rule, self.n_bits, self.command_mask, self._coarse)
        self._init_arguments["goal_replay"] = None if rule is None else dict(rule)
        mask = self._as_context_mask(context_mask)
        self._context = None if mask is None else ContextProjection(self.n_bits, mask)
        self._recording = None
        if record_view is not None:
            view = self._as_context_mask(record_view, "record_view") & ~self.command_mask
            if not view.any():
                raise ValueError("record_view: no bit set outside the command bits (a recorded window's "
                                 "first element would be empty)")
            view.setflags(write=False)
            self._recording = RecordingView(view, self.command_mask)
        if self._goal_replay is not None:
            self._goal_replay.base_view = self._recording
        self._set_pipeline()

        engine_params, planner_params = self._parameter_groups(engine, planner, params)
        if self._recording is not None:
            engine_params.setdefault("record", True)
            engine_params.update(self._recording.engine_params())
        if self._coarse is not None:
            if not engine_params.setdefault("record", True):
                raise ValueError("coarse_record_view: needs continual recording (record=True)")
        if self._goal_replay is not None:
            if not engine_params.setdefault("record", True):
                raise ValueError("goal_replay: needs continual recording (record=True)")
        self.planner = self._make_planner(planner, planner_params)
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
        if self._native_path and _agent_native.runs_native(self.planner, Planner):
            self._native = _agent_native.make_native(self, engine_params, ENGINE_PARAMS)
            self._engine = self._native.engine
            self._views = {name: _agent_native.PartView(self, name, part) for name, part in (
                ("bit_statistics", None if self._learned is None else self._learned.statistics),
                ("learned_projection", self._learned), ("co_activation", self._counts()),
                ("goal_replay", self._goal_replay)) if part is not None}

    # Whether an Agent whose Planner is the built-in one runs in C++ (module _agent_native);
    # ReferenceAgent sets it False: the Python reference path, whatever the Planner.
    _native_path = True

    def _set_pipeline(self) -> None:
        """The steps step() applies around engine.observe, in the documented order."""
        self._before_observe = tuple(t for t in (self._learned,) if t is not None)
        self._after_observe = tuple(t for t in (self._context, self._learned) if t is not None)

    @staticmethod
    def _parameter_groups(engine, planner, params):
        """The engine's and the Planner's parameters: the ``engine`` dict and (when ``planner``
        is a dict) the ``planner`` dict, plus the flat keywords routed by :func:`_route`."""
        if engine is not None and not isinstance(engine, dict):
            raise ValueError(f"engine: expected a dict of engine parameters ({', '.join(ENGINE_PARAMS)}), "
                             f"got {engine!r}")
        engine_params = dict(engine or {})
        unknown = sorted(set(engine_params) - set(ENGINE_PARAMS))
        if unknown:
            raise ValueError(f"engine: unknown parameter(s) {', '.join(unknown)}; engine parameters are "
                             f"{', '.join(ENGINE_PARAMS)}")
        planner_params = dict(planner) if isinstance(planner, dict) else {}
        for name, value in params.items():
            group = engine_params if _route(name) == "engine" else planner_params
            if name in group:
                raise ValueError(f"{name}: given both as a keyword and in the "
                                 f"{'engine' if group is engine_params else 'planner'} group")
            group[name] = value
        return engine_params, planner_params

    @staticmethod
    def _make_planner(planner, planner_params):
        """The Planner: ``planner`` (None or a dict: bc.Planner; a class; an instance)."""
        if planner is None or isinstance(planner, dict):
            planner = Planner
        if isinstance(planner, type):
            try:
                return planner(**planner_params)
            except TypeError as error:
                if "unexpected keyword argument" not in str(error):
                    raise
                raise ValueError(f"unknown parameter ({error}): engine parameters are {', '.join(ENGINE_PARAMS)}; "
                                 f"the other keywords go to {planner.__name__}") from None
        if planner_params:
            raise ValueError(f"parameter(s) {', '.join(sorted(planner_params))} given with a Planner instance: "
                             "pass them to the Planner, or pass its class instead")
        if not callable(getattr(planner, "choose", None)):
            raise ValueError(f"planner: expected a Planner (with choose(engine, state, goal, commands, rng)), "
                             f"got {planner!r}")
        return planner

    @property
    def _decides(self) -> bool:
        """The planner is a bc.Planner: it returns Decisions and has the chain state and hooks
        (``subgoal``, ``drop_chain``, ``reset``, ``last_decision``); else a bare controller."""
        return isinstance(self.planner, Planner)

    # ------------------------------------------------------------------------------------
    # The native path (module _agent_native): the C++ agent holds the engine, the Planner's
    # state, the parts, the random stream and the counters; these read it.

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
        native = self._native
        if native is None:
            return self._rng
        if self._rng_out is None:
            rng = np.random.Generator(np.random.PCG64())
            rng.bit_generator.state = native.rng_state
            self._rng_out = rng
        return self._rng_out

    @rng.setter
    def rng(self, rng) -> None:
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

    def _pull_parts(self) -> None:
        """Bring the Python part objects up to date with the C++ agent's parts (native path)."""
        native = self._native
        if native is None:
            return
        if self._learned is not None:
            self._learned.statistics._restore(native._saved("bit_statistics"))
            self._learned._restore(native._saved("learned_projection"))
        counts = self._counts()
        if counts is not None:
            counts._restore(native._saved("co_activation"))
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
        """Move to the Python path (the Planner leaves the C++ rule: a callable exploration). The
        engine stays the view of the C++ agent's; the parts, the stream and the counters become
        the Python objects'."""
        with self._lock:
            native = self._native
            if native is None:
                return
            self._pull_parts()
            self._rng = self.rng
            self._steps, self._last_event = native.steps, native.last_event
            self._projections_added = native.projections_added
            self._native = self._rng_out = None

    # The state transforms' settings, read-only (None when the transform is off).

    @property
    def observation_mask(self):
        """The bits of each state the engine and the Planner see (the given mask plus the
        command bits), or None (the whole state, as in the paper)."""
        return None if self._observation is None else self._observation.mask

    @property
    def context_mask(self):
        """The context projection's mask, or None."""
        return None if self._context is None else self._context.mask

    @property
    def record_view(self):
        """The recording view as given (without the command bits), or None."""
        return None if self._recording is None else self._recording.view

    @property
    def learned_context(self):
        """The learned projection's rule (a dict), or None."""
        return None if self._learned is None else self._learned.rule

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
        check_world(world)
        preset = cls._resolve_preset(world, preset)
        for key, value in PRESETS[preset].items():
            if key == "context":
                if context is None and "context_mask" not in params:
                    context = value
                continue
            if key == "coarse_record_view":
                engine_group = params.get("engine") if isinstance(params.get("engine"), dict) else {}
                if params.get("record_view") is not None:
                    continue  # a recording view given by the caller replaces the learned one
                if not params.get("record", engine_group.get("record", True)):
                    continue  # recording turned off by the caller: no recording view either
            if key == "goal_replay":
                engine_group = params.get("engine") if isinstance(params.get("engine"), dict) else {}
                if not params.get("record", engine_group.get("record", True)):
                    continue  # recording turned off by the caller: nothing to replay into
            group = _route(key)
            given = params.get(group) if group != "agent" else None
            if isinstance(given, dict):  # the group was passed as a dict: the entry joins it
                if key not in given and key not in params:
                    params[group] = {**given, key: value}
            elif group == "planner" and given is not None and not isinstance(given, type):
                continue  # a Planner instance comes configured; the preset's planner entries do not apply
            elif not (group == "engine" and isinstance(params.get("engine"), dict)):
                params.setdefault(key, value)
        if context is not None:
            if "context_mask" in params:
                raise ValueError("pass either context= or context_mask=, not both")
            params["context_mask"] = cls.context_mask_for(world, context)
        view = params.get("record_view")
        if _names_groups(view):
            params["record_view"] = cls.context_mask_for(world, view)
        learned = params.get("learned_context")
        within = learned.get("within") if isinstance(learned, dict) else None
        if _names_groups(within):
            params["learned_context"] = {**learned, "within": cls.context_mask_for(world, within)}
        if "hazard" not in params and callable(getattr(world, "hazard_mask", None)):
            hazard = world.hazard_mask()  # None: the world names no hazard
            if hazard is not None:
                params["hazard"] = hazard
        if goal is None:
            if callable(getattr(world, "goal_mask", None)):
                goal = world.goal_mask()  # None: the world names no goal (GymWorld(goal=None))
            elif params.get("hazard") is None:
                raise ValueError(f"goal: {type(world).__name__} has no goal_mask(); pass goal=")
            if goal is None and params.get("hazard") is None:
                raise ValueError(f"goal: {type(world).__name__} gives no goal and no hazard; pass goal= or hazard=")
        if "commands" not in params and callable(getattr(world, "commands", None)):
            params["commands"] = world.commands()
        agent = cls(int(world.n_bits), world.command_mask, goal, seed=seed, **params)
        agent.preset = preset
        return agent

    @staticmethod
    def _resolve_preset(world, preset) -> str:
        """The preset name for_world applies: "auto" becomes "learned" (the data-driven default)."""
        if preset in RENAMED_PRESETS:
            raise ValueError(f"preset: {preset!r} is now called {RENAMED_PRESETS[preset]!r}")
        if preset not in PRESETS and preset != "auto":
            raise ValueError(f"preset: unknown name {preset!r}; choose from auto, {', '.join(PRESETS)}")
        if preset == "named_views":
            layout = getattr(world, "layout", None)
            if not callable(layout) or not callable(getattr(world, "group", None)):
                raise ValueError(f"preset 'named_views': {type(world).__name__} has no layout()/group() with the arm's "
                                 "groups; use preset='auto' (the learned default) on other worlds")
        # "auto" is the data-driven agent on every world: it reads no layout and no group name.
        return "learned" if preset == "auto" else preset

    @staticmethod
    def context_mask_for(world, context) -> np.ndarray:
        """The bool mask (n_bits,) for ``context``: a CONTEXTS name, group names, or a mask."""
        if isinstance(context, str):
            if context not in CONTEXTS:
                raise ValueError(f"context: unknown name {context!r}; choose from "
                                 f"{', '.join(CONTEXTS)}, or pass group names or a mask")
            names = CONTEXTS[context]
        elif isinstance(context, (list, tuple)) and context and all(isinstance(n, str) for n in context):
            names = tuple(context)
        else:
            return np.asarray(context)  # a mask; the constructor validates it
        layout = getattr(world, "layout", None)
        if not callable(layout) or not callable(getattr(world, "group", None)):
            raise ValueError(f"context {context!r}: {type(world).__name__} has no layout()/group(); "
                             "pass a bool mask of n_bits instead")
        available = {g["name"] for g in layout()}
        missing = [n for n in names if n not in available]
        if missing:
            raise ValueError(f"context {context!r}: {type(world).__name__} has no group(s) "
                             f"{', '.join(missing)} (it has {', '.join(sorted(available))})")
        mask = np.zeros(int(world.n_bits), dtype=bool)
        for name in names:
            mask[world.group(name)] = True
        return mask

    # Attributes holding the agent's stateful parts. Each part's state is saved through its
    # get_state() -> dict and restored with set_state(dict) (JSON-able values, or arrays /
    # goals; docs/agent.md "Saving an agent"). A new component joins by adding its attribute
    # name here and implementing the two methods; the file format does not change.
    STATE_PARTS = ("planner", "bit_statistics", "learned_projection", "co_activation", "goal_replay")

    @classmethod
    def load(cls, path, command_mask=None, goal=None, seed: Optional[int] = None, hazard=None, **params) -> "Agent":
        """The Agent saved at ``path`` by :meth:`save`, continuing exactly where it stopped.

        An agent file (docs/file-formats.md) needs nothing else: the configuration, the
        engine, the Planner's state, the step counters and the random generator's state all
        come from it. Arguments given anyway must agree with the file (``command_mask``,
        ``seed``), replace the goal (``goal``) or the hazard (``hazard``), or replace a constructor argument that a file
        cannot hold (``goal_callback``, a ``planner`` class or instance, a custom
        ``exploration`` callable; loading raises ValueError naming it when it is missing).
        Engine parameters come from the file and may not be given.

        ``path`` may also be an engine file (bc.Engine.save, or :meth:`save` before agent
        files existed): then only the engine is read, and ``command_mask`` and ``goal`` are
        needed (the rest as for the constructor).
        """
        given = sorted(set(params) & (set(ENGINE_PARAMS) | {"engine", "record_view", "coarse_record_view", "goal_replay",
                                                            "context_mask", "observation_mask"}))
        if given:
            raise ValueError(f"parameter(s) {', '.join(given)} come from the saved file; do not pass them")
        mode = os.stat(path).st_mode
        if not stat.S_ISREG(mode):  # a pipe would block open(), a device never end
            raise OSError(f"cannot load '{os.fspath(path)}': it is not a regular file")
        with open(path, "rb") as f:
            head = f.read(8)
        if _agent_file.is_agent_file(head):
            agent = cls.from_bytes(_agent_file.read(path), **params)
            if command_mask is not None and not np.array_equal(
                    as_command_mask(command_mask, agent.n_bits), agent.command_mask):
                raise ValueError("command_mask: differs from the saved agent's")
            if seed is not None and seed != agent.seed:
                raise ValueError(f"seed: the saved agent was made with seed {agent.seed!r}; its random "
                                 "generator's state comes from the file")
            if goal is not None:
                agent.goal = goal
            if hazard is not None:
                agent.hazard = hazard
            return agent
        if command_mask is None or goal is None:
            raise ValueError(f"'{path}' is not an agent file (an engine file?): pass command_mask and goal")
        engine = Engine.load(path)
        if hazard is not None:
            params["hazard"] = hazard
        agent = cls(int(engine.library.n_bits), command_mask, goal, seed=seed, **params)
        agent.engine = engine
        view = engine.recording_view
        if view is not None:
            first = np.asarray(view["first"], dtype=bool) & ~agent.command_mask
            first.setflags(write=False)
            agent._recording = RecordingView(first, agent.command_mask)
        return agent

    def save(self, path) -> None:
        """Write the whole agent to ``path`` as an agent file (docs/file-formats.md): engine,
        configuration, Planner state, counters and the random generator's state.

        Written as the engine's files are (a temporary file, flushed and renamed; a target
        that is not a regular file is refused with OSError). :meth:`load` reads it back.
        Callables among the constructor arguments (``goal_callback``) are recorded by name
        only; pass them again to :meth:`load`.
        """
        _write_file(path, self.to_bytes())

    def to_bytes(self, callables: Optional[dict] = None) -> bytes:
        """The agent file's bytes (see :meth:`save`). Values a file cannot hold (callables)
        are recorded by name and, if ``callables`` is a dict, put into it under that name."""
        with self._lock:
            collector = _agent_file.Callables()
            description = {
                "agent_class": f"{type(self).__module__}:{type(self).__qualname__}",
                "config": _agent_file.encode(self._init_arguments, "config", collector),
                "state": _agent_file.encode(self.get_state(), "state", collector),
            }
            if callables is not None:
                callables.update(collector)
            return _agent_file.pack(description, self.engine.to_bytes())

    @classmethod
    def from_bytes(cls, data: bytes, callables: Optional[dict] = None, **overrides) -> "Agent":
        """The Agent whose agent-file bytes are ``data`` (see :meth:`load`); ``overrides``
        replace constructor arguments, ``callables`` supplies values recorded by name."""
        description, engine_bytes = _agent_file.unpack(data)
        callables = dict(callables or {})
        for name, value in overrides.items():
            callables[f"config.{name}"] = value
        missing = []
        try:
            config = _agent_file.decode(description["config"], callables, missing)
            config.update(overrides)
            missing = [m for m in missing if m.split(".")[1] not in overrides]
            state = _agent_file.decode(description["state"], callables, missing)
            if missing:
                raise ValueError(f"the saved agent had {', '.join(missing)} (a callable, not storable in a "
                                 "file): pass it again, e.g. Agent.load(path, goal_callback=...)")
            agent = cls(**config)
            engine = Engine.from_bytes(engine_bytes)
            if engine.n_bits != agent.n_bits:
                raise ValueError(f"agent file: its engine has {engine.n_bits} bits per state, its agent "
                                 f"{agent.n_bits}")
            agent.engine = engine
            agent.set_state(state)
        except (KeyError, TypeError, AttributeError, IndexError, OverflowError, RecursionError,
                binascii.Error) as error:
            # Only a crafted file gets here (a damaged one fails its checksum): a description
            # whose fields are missing or of the wrong kind.
            raise ValueError(f"agent file: malformed description ({type(error).__name__}: {error})") from None
        return agent

    def get_state(self) -> dict:
        """What the agent has changed since it was made (the engine aside): the goal, the
        counters, the random generator's state and each part's get_state() (STATE_PARTS)."""
        with self._lock:
            parts = {}
            for name in self.STATE_PARTS:
                part = getattr(self, name, None)
                if part is None:
                    continue
                get_state = getattr(part, "get_state", None)
                if not callable(get_state) or not callable(getattr(part, "set_state", None)):
                    raise ValueError(f"{name}: {type(part).__name__} has no get_state()/set_state(); "
                                     "the agent cannot be saved without its state")
                parts[name] = get_state()
            saved = {"goal": None if self._goal is None else np.asarray(self._goal.masks, dtype=bool),
                     "steps": self.steps,
                     "projections_added": self.projections_added, "last_event": self.last_event,
                     "preset": self.preset, "rng": self._rng_state(), "parts": parts}
            if self._hazard is not None or "hazard" in self._init_arguments:  # (else the state is as before hazards)
                saved["hazard"] = None if self._hazard is None else np.asarray(self._hazard.masks, dtype=bool)
            return saved

    def set_state(self, state: dict) -> None:
        """Restore what :meth:`get_state` returned (on an agent made with the same config).

        Every field is checked against this agent (docs/file-formats.md, "What loading
        checks"): the goal's width, the counters (ints from 0 to 2**62), ``last_event``
        (None or an engine event), ``preset``, the random generator's state, and each part's
        state by the part's own set_state; the Planner's sub-goal and chain also against this
        agent's width and engine (:meth:`_check_planner_state`). ValueError naming the field."""
        with self._lock:
            if not isinstance(state, dict):
                raise ValueError(f"agent state: expected a dict, got {type(state).__name__}")
            hazard = self._hazard
            if "hazard" in state:
                hazard = None if state["hazard"] is None else self._as_goal(state["hazard"], "hazard")
            if state["goal"] is None and hazard is None:
                raise ValueError("agent state: 'goal' is None and the agent has no hazard (an agent needs a goal, "
                                 "a hazard or both)")
            goal = None if state["goal"] is None else self._as_goal(state["goal"])
            counters = {}
            for key in ("steps", "projections_added"):
                value = state[key]
                if isinstance(value, (bool, np.bool_)) or not isinstance(value, (int, np.integer)) \
                        or not 0 <= value <= _MAX_COUNTER:
                    raise ValueError(f"agent state: {key!r} must be an int from 0 to {_MAX_COUNTER}, got {value!r}")
                counters[key] = int(value)
            last_event = state["last_event"]
            if last_event is not None and (not isinstance(last_event, str) or last_event not in ENGINE_EVENTS):
                raise ValueError(f"agent state: 'last_event' must be None or one of {', '.join(ENGINE_EVENTS)}, "
                                 f"got {last_event!r}")
            preset = state["preset"]
            preset = RENAMED_PRESETS.get(preset, preset) if isinstance(preset, str) else preset  # older files
            if preset is not None and (not isinstance(preset, str) or preset not in PRESETS):
                raise ValueError(f"agent state: 'preset' must be None or one of {', '.join(PRESETS)}, got {preset!r}")
            parts = state["parts"]
            if not isinstance(parts, dict):
                raise ValueError("agent state: 'parts' must be a dict")
            for name in parts:
                part = getattr(self, name, None) if name in self.STATE_PARTS else None
                if part is None or not callable(getattr(part, "set_state", None)):
                    raise ValueError(f"the saved agent has state for a part {name!r} this agent lacks")
            if isinstance(self.planner, Planner) and "planner" in parts:
                self._check_planner_state(parts["planner"])
            for name in ("bit_statistics", "co_activation"):  # C++ counts: bounded here, with headroom
                counts = parts.get(name)
                if isinstance(counts, dict):
                    for key, value in counts.items():
                        if isinstance(value, (int, np.integer)) and not isinstance(value, bool) and value > _MAX_COUNTER:
                            raise ValueError(f"{name}: {key!r} must be at most {_MAX_COUNTER}, got {value!r}")
            rng_state = state["rng"]
            if not isinstance(rng_state, dict) or not isinstance(rng_state.get("bit_generator"), str):
                raise ValueError("agent state: 'rng' must be a bit generator's state (a dict naming its bit_generator)")
            rng = self.rng
            if self._native is not None and rng_state["bit_generator"] != "PCG64":
                raise ValueError(f"rng: the saved stream is {rng_state['bit_generator']}; this agent's built-in "
                                 "Planner draws from PCG64 in C++")
            if rng_state["bit_generator"] != type(rng.bit_generator).__name__:
                generator = getattr(np.random, rng_state["bit_generator"], None)
                if not isinstance(generator, type) or not issubclass(generator, np.random.BitGenerator):
                    raise ValueError(f"rng: unknown bit generator {rng_state['bit_generator']!r}")
                rng = np.random.Generator(generator())
            try:
                rng.bit_generator.state = rng_state
            except (TypeError, ValueError, OverflowError) as error:
                raise ValueError(f"agent state: 'rng' is not a valid {rng_state['bit_generator']} state ({error})") from None
            self._goal = goal
            self._hazard = hazard
            if self._native is not None:
                self._native.restore(goal, hazard, counters["steps"], counters["projections_added"], last_event)
            self._steps = counters["steps"]
            self._projections_added = counters["projections_added"]
            self._last_event = last_event
            self.preset = preset
            self.rng = rng
            for name, part_state in parts.items():
                try:
                    getattr(self, name).set_state(part_state)
                except (KeyError, TypeError, AttributeError, IndexError) as error:
                    raise ValueError(f"{name}: malformed saved state ({type(error).__name__}: {error})") from None

    def _check_planner_state(self, state) -> None:
        """What a Planner's saved state cannot check itself (it knows neither the width nor
        the engine): its sub-goal has this agent's n_bits, and a chain's last sequence, if it
        is still stored, reaches the goal in ``chain_final_steps`` (1 to its length - 1; the
        engine follows it with that many steps). ValueError naming the field."""
        if not isinstance(state, dict):
            return  # Planner.set_state says what is wrong
        subgoal = state.get("subgoal")
        if isinstance(subgoal, np.ndarray) and (subgoal.ndim != 2 or subgoal.shape[1] != self.n_bits):
            raise ValueError(f"planner state: 'subgoal' has masks of shape {subgoal.shape[1:]}, the agent has "
                             f"{self.n_bits} bits")
        rest, final = state.get("chain_rest"), state.get("chain_final_steps")
        if isinstance(rest, (list, tuple)) and 0 < len(rest) < self.planner.max_hops and isinstance(final, int):
            last = rest[-1]
            library = self.engine.library
            if isinstance(last, int) and not isinstance(last, bool) and 0 <= last <= _MAX_STATE_INT and last in library:
                length = library.info(last).length
                if not 1 <= final <= length - 1:
                    raise ValueError(f"planner state: 'chain_final_steps' is {final}; the chain's last sequence "
                                     f"({last}, {length} states) reaches the goal in 1 to {length - 1} steps")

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
            if goal is None or self._goal is None:
                changed = True
            else:
                changed = not np.array_equal(np.asarray(goal.masks), np.asarray(self._goal.masks))
            old, self._goal = self._goal, goal
            if changed:
                if self.engine.following is not None:
                    self.engine.cancel()
                if self._decides:
                    self.planner.drop_chain()
                # (no goal, or none before: the per-goal counts and the replay wait for a goal)
                if self._learned is not None and old is not None and goal is not None:
                    self._learned.on_goal(np.asarray(old.masks), np.asarray(goal.masks))
                if self._goal_replay is not None and goal is not None:
                    self._goal_replay.on_goal(goal, self.engine)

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
            if self._observation is not None:
                state = self._observation.view(state)
            for transform in self._before_observe:
                transform.before_observe(state)
            engine, planner = self._engine, self.planner
            if self._coarse is not None:
                self._coarse.before_observe(state, engine, self.steps)
            replay = self._goal_replay
            if replay is not None:
                replay.before_observe(state)
            goal = self._goal
            hazard = self._hazard
            narrowing = self._narrowing
            # The goal the engine judges this state against: the sub-goal on a chain segment.
            observed = goal if getattr(planner, "subgoal", None) is None else self._observed_goal(state)
            if hazard is None:
                event = engine.observe(state, observed)
            else:
                event = engine.observe_with_hazard(state, observed, hazard, self._hazard_view)
            self._last_event = event
            if replay is not None and goal is not None:
                replay.after_observe(state, goal)  # nothing unless the rule is scoped
            for transform in self._after_observe:
                if event in transform.events:
                    self._projections_added += transform.after_observe(engine, event)
            commands = self._commands
            if hazard is None or not self._decides:
                decision = planner.choose(engine, state, goal, commands, self._rng)
            else:
                decision = planner.choose(engine, state, goal, commands, self._rng, hazard=hazard)
            if type(decision) is Decision and type(planner) is Planner and commands is self._valid_commands:
                # bc.Planner's own commands: rows of the validated action set, or plan commands
                # masked to its command bits; nothing to check.
                command = decision.command
                self.carry_out(engine, decision)
            else:
                is_decision = isinstance(decision, Decision)
                command = decision.command if is_decision else decision
                if command.shape != (self.n_bits,) or not self._is_command(command):
                    raise ValueError(f"{type(planner).__name__}.choose returned a command with shape "
                                     f"{np.shape(command)} or with bits outside the command mask")
                if is_decision:
                    self.carry_out(engine, decision)
            if narrowing is not None:
                # Only a judgement of the followed plan or the start of a plan concerns it (most
                # steps continue a plan or explore: no call).
                kind = decision.kind if type(decision) is Decision else None
                if kind == FOLLOW or kind == FOLLOW_CHAIN or event == "success" or event == "failure":
                    narrowing.after_decision(engine, decision, kind)
            self._steps += 1
            return command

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
            self.engine.reset_history()
            if self._goal_replay is not None:
                self._goal_replay.reset()
            if self._decides:
                self.planner.reset()
            else:
                reset = getattr(self.planner, "reset", None)  # a bare controller may have one
                if callable(reset):
                    reset()
            self._last_event = None

    # ------------------------------------------------------------------------------------

    def _is_command(self, command) -> bool:
        """No bit of ``command`` (shape (n_bits,)) is set outside the command mask.

        A Planner returns the same few commands over and over, so a bool array's bytes are
        remembered once checked: a repeat costs a set look-up, not a masked scan (about 1 us
        per step). The set is bounded (cleared at 4,096 entries).
        """
        if type(command) is not np.ndarray or command.dtype.kind != "b":
            return not command[self._non_command_bits].any()
        key = command.tobytes()
        if key in self._checked_commands:
            return True
        if command[self._non_command_bits].any():
            return False
        if len(self._checked_commands) >= 4096:
            self._checked_commands.clear()
        self._checked_commands.add(key)
        return True

    def _observed_goal(self, state):
        """The goal the engine judges this state against: the Planner's sub-goal while it
        follows one sequence of a chained plan (docs/agent.md, "Chained plans"), else the goal.

        If the real goal is reached on the way to a junction, the segment is abandoned
        (``engine.cancel``: neither reinforced nor weakened) and the chain dropped, so the
        engine sees the goal reached without a plan and stores the history as usual.
        """
        subgoal = self.planner.subgoal if self._decides else None
        if subgoal is None:
            return self._goal
        if self._goal.satisfied(state):
            self.engine.cancel()
            self.planner.drop_chain()
            return self._goal
        return subgoal

    @staticmethod
    def _as_coarse_record_view(value):
        """The coarse recording view's rule as a dict, or None (off)."""
        if value is None or value is False:
            return None
        if value is True or value == "default":
            value = COARSE_RECORD_VIEW
        if not isinstance(value, dict):
            raise ValueError("coarse_record_view: expected None, 'default' or a dict of min_support, "
                             f"max_frequency, first_update, got {value!r}")
        return CoarseRecordingView.checked_rule(value)  # checked in C++ (ValueError naming the key)

    @staticmethod
    def _as_goal_replay(value):
        """The goal-group replay's rule as a dict, or None (off)."""
        if value is None:
            return None
        if isinstance(value, str) and value == "default":
            return dict(GOAL_REPLAY)
        if not isinstance(value, dict):
            raise ValueError(f"goal_replay: expected None, 'default' or a dict of {', '.join(GOAL_REPLAY)}, "
                             f"got {value!r}")
        return GoalReplay.checked_rule(value)  # checked in C++ (ValueError naming the key)

    @staticmethod
    def _as_learned_context(value):
        """The learned projection's rule as a dict, or None (off)."""
        if value is None or value is False:
            return None
        if value is True or value == "default":
            value = LEARNED_CONTEXT
        if not isinstance(value, dict):
            raise ValueError(f"learned_context: expected None, 'default' or a dict of min_frequency, "
                             f"min_recurrence, min_lift (, max_frequency, by_lift, tails_on_success, erase_loops, "
                             f"per_goal, narrow_after, narrow_slow, within), "
                             f"got {value!r}")
        return LearnedProjection.checked_rule(value)  # checked in C++ (ValueError naming the key)

    def _as_context_mask(self, mask, what="context_mask"):
        """Validated read-only bool mask of n_bits with a bit set, or None."""
        if mask is None:
            return None
        array = np.asarray(mask)
        if array.shape != (self.n_bits,):
            raise ValueError(f"{what}: expected a bool array of {self.n_bits} bits, "
                             f"got shape {array.shape}")
        if array.dtype != bool:
            if not np.issubdtype(array.dtype, np.integer) or not np.isin(array, (0, 1)).all():
                raise ValueError(f"{what}: expected bool (or 0/1) values, got dtype {array.dtype}")
            array = array.astype(bool)
        if not array.any():
            raise ValueError(f"{what}: no bit set (every projected state would be empty)")
        array = array.copy()
        array.setflags(write=False)
        return array

    def _as_goal(self, goal, what: str = "goal"):
        """A bc.Goal of n_bits from a Goal, a mask, or a list / 2-D array of masks (the goal's
        and the hazard's check; ``what`` names the parameter in errors)."""
        if goal is None:
            raise ValueError(f"{what}: expected a bc.Goal or a bool mask of n_bits, got None "
                             "(an agent needs a goal, a hazard or both)")
        if not isinstance(goal, Goal):
            masks = np.asarray(goal)
            if masks.ndim == 1:
                masks = masks[np.newaxis, :]
            if masks.ndim != 2 or masks.shape[1] != self.n_bits:
                raise ValueError(f"{what}: expected a mask of {self.n_bits} bits or a list of such masks, "
                                 f"got shape {masks.shape}")
            try:
                goal = Goal(masks)
            except ValueError as error:
                if what == "goal":
                    raise
                raise ValueError(f"{what}: {error}") from None
        if goal.n_bits != self.n_bits:
            raise ValueError(f"{what}: has {goal.n_bits} bits, the agent has {self.n_bits}")
        return goal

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
