"""bc.Agent's parameters: their groups, the presets, the named contexts, and the checks of the
keywords (each raises ValueError naming the parameter). The Agent (agent.py) reads them; the
parts' rules and their defaults are C++'s (becca::agent, read through the bindings).
"""

from __future__ import annotations

import numpy as np

from ._core import CoarseRecordingView, ContextProjection, Goal, GoalReplay, LearnedProjection, NativeAgent
from .planner import ExplorationSchedule, Planner
from .world import check_world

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
    "learned": None,  # below: read from C++
}


def _learned_preset() -> dict:
    """PRESETS["learned"]: the keywords it sets (in the order an agent file records them), with the
    values of becca::agent::AgentConfig::learned(), where each is defined (agent.cpp); the parts'
    rules are "default", C++'s default rules too (LEARNED_CONTEXT, ... below)."""
    config = NativeAgent.preset_config("learned")
    engine, recording, planner = config["engine"], config["recording"], config["planner"]
    start, end, half_life = planner["exploration"]
    return {"learned_context": "default", "max_length": engine["max_length"], "replan": planner["replan"],
            "capacity": engine["capacity"], "record": recording["record"], "max_window": recording["max_window"],
            "chains": planner["chains"], "chain_cache": planner["chain_cache"], "chain_backoff": planner["chain_backoff"],
            "work_budget": planner["work_budget"],
            "exploration": ExplorationSchedule(start=start, end=end, half_life=half_life),
            "weaken_factor": engine["weaken_factor"], "coarse_record_view": "default", "goal_replay": "default"}


PRESETS["learned"] = _learned_preset()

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


def as_coarse_record_view(value):
    """The coarse recording view's rule as a dict, or None (off)."""
    if value is None or value is False:
        return None
    if value is True or value == "default":
        value = COARSE_RECORD_VIEW
    if not isinstance(value, dict):
        raise ValueError("coarse_record_view: expected None, 'default' or a dict of min_support, "
                         f"max_frequency, first_update, got {value!r}")
    return CoarseRecordingView.checked_rule(value)  # checked in C++ (ValueError naming the key)


def as_goal_replay(value):
    """The goal-group replay's rule as a dict, or None (off)."""
    if value is None:
        return None
    if isinstance(value, str) and value == "default":
        return dict(GOAL_REPLAY)
    if not isinstance(value, dict):
        raise ValueError(f"goal_replay: expected None, 'default' or a dict of {', '.join(GOAL_REPLAY)}, "
                         f"got {value!r}")
    return GoalReplay.checked_rule(value)  # checked in C++ (ValueError naming the key)


def as_learned_context(value):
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


def parameter_groups(engine, planner, params):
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


def make_planner(planner, planner_params):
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


def resolve_preset(world, preset) -> str:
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



def for_world_arguments(world, goal, context, preset: str, params: dict):
    """Agent.for_world's arguments: the preset's entries joined to ``params`` (changed in place,
    each into its group), the names resolved to masks, the world's hazard, action set and goal.
    Returns the goal and the preset's name."""
    check_world(world)
    preset = resolve_preset(world, preset)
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
        params["context_mask"] = context_mask_for(world, context)
    view = params.get("record_view")
    if _names_groups(view):
        params["record_view"] = context_mask_for(world, view)
    learned = params.get("learned_context")
    within = learned.get("within") if isinstance(learned, dict) else None
    if _names_groups(within):
        params["learned_context"] = {**learned, "within": context_mask_for(world, within)}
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
    return goal, preset

def make_parts(agent, observation_mask, learned_context, coarse_record_view, goal_replay, context_mask, record_view,
               engine, planner, params):
    """The Agent's state transforms (the Python part objects; on the native path the mirrors of
    the C++ agent's), set on ``agent`` (each None when off), and the engine's and the Planner's
    parameters (the recording switched on where a transform needs it)."""
    # The state transforms (module comment above "class ObservationMask"), each None when off.
    agent._observation = None
    if observation_mask is not None:
        mask = as_mask(observation_mask, agent.n_bits, "observation_mask") | agent.command_mask
        mask.setflags(write=False)
        agent._observation = ObservationMask(mask)
    rule = as_learned_context(learned_context)
    if rule is not None and rule.get("within") is not None:
        within = as_mask(rule["within"], agent.n_bits, "learned_context['within']")
        if not (within & ~agent.command_mask).any():
            raise ValueError("learned_context['within']: no bit set outside the command bits "
                             "(every context would be empty)")
        within.setflags(write=False)
        rule["within"] = within
    agent._learned = None if rule is None else LearnedProjection(rule, agent.n_bits, agent.command_mask)
    agent._narrowing = agent._learned if rule is not None and rule["narrow_after"] else None
    # An agent file holds the rules in effect, not "default": a later version's may differ.
    agent._init_arguments["learned_context"] = None if rule is None else dict(rule)
    rule = as_coarse_record_view(coarse_record_view)
    if rule is not None and record_view is not None:
        raise ValueError("pass either record_view= or coarse_record_view=, not both")
    agent._coarse = None if rule is None else CoarseRecordingView(rule, agent.n_bits, agent.command_mask)
    agent._init_arguments["coarse_record_view"] = None if rule is None else dict(rule)
    rule = as_goal_replay(goal_replay)
    agent._goal_replay = None if rule is None else GoalReplay(rule, agent.n_bits, agent.command_mask, agent._coarse)
    agent._init_arguments["goal_replay"] = None if rule is None else dict(rule)
    mask = as_mask(context_mask, agent.n_bits)
    agent._context = None if mask is None else ContextProjection(agent.n_bits, mask)
    agent._recording = None
    if record_view is not None:
        view = as_mask(record_view, agent.n_bits, "record_view") & ~agent.command_mask
        if not view.any():
            raise ValueError("record_view: no bit set outside the command bits (a recorded window's "
                             "first element would be empty)")
        view.setflags(write=False)
        agent._recording = RecordingView(view, agent.command_mask)
    if agent._goal_replay is not None:
        agent._goal_replay.base_view = agent._recording
    agent._set_pipeline()

    engine_params, planner_params = parameter_groups(engine, planner, params)
    if agent._recording is not None:
        engine_params.setdefault("record", True)
        engine_params.update(agent._recording.engine_params())
    if agent._coarse is not None:
        if not engine_params.setdefault("record", True):
            raise ValueError("coarse_record_view: needs continual recording (record=True)")
    if agent._goal_replay is not None:
        if not engine_params.setdefault("record", True):
            raise ValueError("goal_replay: needs continual recording (record=True)")
    return engine_params, planner_params


def as_mask(mask, n_bits: int, what="context_mask"):
    """Validated read-only bool mask of n_bits with a bit set, or None."""
    if mask is None:
        return None
    array = np.asarray(mask)
    if array.shape != (n_bits,):
        raise ValueError(f"{what}: expected a bool array of {n_bits} bits, "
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

def as_goal(goal, n_bits: int, what: str = "goal"):
    """A bc.Goal of n_bits from a Goal, a mask, or a list / 2-D array of masks (the goal's
    and the hazard's check; ``what`` names the parameter in errors)."""
    if goal is None:
        raise ValueError(f"{what}: expected a bc.Goal or a bool mask of n_bits, got None "
                         "(an agent needs a goal, a hazard or both)")
    if not isinstance(goal, Goal):
        masks = np.asarray(goal)
        if masks.ndim == 1:
            masks = masks[np.newaxis, :]
        if masks.ndim != 2 or masks.shape[1] != n_bits:
            raise ValueError(f"{what}: expected a mask of {n_bits} bits or a list of such masks, "
                             f"got shape {masks.shape}")
        try:
            goal = Goal(masks)
        except ValueError as error:
            if what == "goal":
                raise
            raise ValueError(f"{what}: {error}") from None
    if goal.n_bits != n_bits:
        raise ValueError(f"{what}: has {goal.n_bits} bits, the agent has {n_bits}")
    return goal


class TransformSettings:
    """bc.Agent's pipeline and its transforms' settings, read-only (None when a transform is
    off; mixed into :class:`becca_cpp.Agent`)."""

    def _set_pipeline(self) -> None:
        """The steps step() applies around engine.observe, in the documented order."""
        self._before_observe = tuple(t for t in (self._learned,) if t is not None)
        self._after_observe = tuple(t for t in (self._context, self._learned) if t is not None)

    @property
    def _decides(self) -> bool:
        """The planner is a bc.Planner: it returns Decisions and has the chain state and hooks
        (``subgoal``, ``drop_chain``, ``reset``, ``last_decision``); else a bare controller."""
        return isinstance(self.planner, Planner)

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
