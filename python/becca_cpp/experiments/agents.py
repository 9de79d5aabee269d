"""The agents of the experiments, in one registry, and the rule that seeds them.

Every experiment (``becca reach``, ``becca goals``, the worlds suite, the sweep's corridor)
runs agents by name. Each name is an :class:`AgentSpec`: its label (tables, figures), a
one-line description (the CLI's help), its factory, its seed stream, its family and whether
it belongs to the experiment's default set. The CLI's choices and help, the experiments'
agent tables, the sweep kinds' agent lists and the scheduling estimates are all read from
here, so a new agent is one entry of :data:`EXPERIMENTS`. The worlds suite's tuning variants
(:data:`VARIANTS`) are entries of it too, one each, made from their keyword arguments.

Names renamed before the first release (:data:`RENAMED`, e.g. ``becca reach``'s ``sl``, now
``paper``) are refused with a ValueError that names the new one.

Seeds (one rule, :func:`derive_seed`): every seed an experiment derives from a world seed
``k`` is the first 32-bit word of ``numpy.random.SeedSequence([k, *key])``. An agent's key is
its *stream*, a fixed integer per (experiment, agent): the agents of ``reach``, ``goals`` and
``corridor`` keep the streams they were first run with (``reach``: 1 + their position in the
original agent list, ``goals``: 101 + theirs, ``corridor``: 1 + theirs), so their published
numbers stay reproducible; every other agent's stream is :func:`name_stream` (the CRC-32 of
its name), as in the worlds suite. The episode resets of ``becca goals`` use the key
``(goal index + 1, episode)`` (:func:`episode_seed`). Every agent meets the same worlds for the
same ``k``; their own random streams differ.
"""

from __future__ import annotations

import zlib
from dataclasses import dataclass
from typing import Callable, Dict, List, Optional, Tuple

import numpy as np

import becca_cpp as bc

from .. import baselines
from ..agent import LEARNED_CONTEXT
from ..planner import ExplorationSchedule

__all__ = ["AgentSpec", "EXPERIMENTS", "VARIANTS", "RENAMED", "agents", "agent_names", "get", "make_agent", "agent_seed",
           "derive_seed", "episode_seed", "name_stream", "describe",
           "SLC_CONTEXT", "SLC_MAX_LENGTH", "COARSE_GROUPS", "COARSE_VIEW"]


# --------------------------------------------------------------------------------------------
# Seeds


def derive_seed(world_seed: int, *key: int) -> int:
    """The seed derived from ``world_seed`` and ``key``: the first 32-bit word of
    ``SeedSequence([world_seed, *key])`` (the one derivation rule of the experiments)."""
    return int(np.random.SeedSequence([int(world_seed), *(int(k) for k in key)]).generate_state(1)[0])


def name_stream(name: str) -> int:
    """The seed stream of an agent without a pinned one: the CRC-32 of its name."""
    return zlib.crc32(name.encode())


def episode_seed(world_seed: int, goal_index: int, episode: int) -> int:
    """The world's reset seed for episode ``episode`` of novel goal ``goal_index`` (31 bits)."""
    return derive_seed(world_seed, goal_index + 1, episode) % (2 ** 31)


# --------------------------------------------------------------------------------------------
# The registry


@dataclass(frozen=True)
class AgentSpec:
    """One agent of one experiment.

    ``make(world, seed, **overrides) -> (controller, parameters)``: the controller (anything
    with ``step(state) -> command``) and a JSON-ready dict of its settings; ``overrides`` are
    keyword arguments of its constructor (``becca sweep`` tunes through them). None for the
    deep-RL agents, whose jobs run their own loop (:mod:`.deep_rl`). ``stream``: the seed
    stream (module docstring); None means :func:`name_stream`. ``family``: ``"sl"`` (an
    S-Learning Agent: its engine is saved, its memory is a library), ``"baseline"`` or ``"rl"``
    (stable-baselines3, the ``rl`` extra). ``default``: part of the experiment's default set and
    of ``all`` on the command line. ``cost_ms``: estimated agent-side milliseconds per
    iteration, to start the longest jobs first (docs/benchmarks.md, "Scheduling")."""

    name: str
    label: str
    description: str
    make: Optional[Callable]
    stream: Optional[int] = None
    family: str = "baseline"
    default: bool = True
    cost_ms: float = 0.0

    @property
    def seed_stream(self) -> int:
        """The key of the agent's own seed (:func:`derive_seed`): ``stream``, or the name's CRC-32."""
        return name_stream(self.name) if self.stream is None else int(self.stream)


# The "slc" agent of becca reach: Agent.for_world(world, preset="paper", context=SLC_CONTEXT,
# max_length=SLC_MAX_LENGTH). Chosen among five variants measured on the full protocol, seeds
# 0-2, by the criterion fixed before the runs: the highest mean goals per block over all 20
# blocks ("relative_fine", N 16: 24.6; "vision" N 16: 19.6; "relative" N 16: 17.8, N 8: 17.9;
# "vision" N 8: 10.6; docs/agent.md, "Context projection"). max_length 16 is the engine's upper
# limit (docs/algorithm.md) and departs from the paper's N = 5.
SLC_CONTEXT = "relative_fine"
SLC_MAX_LENGTH = 16

# The coarse state of the "qcoarse" baseline: the groups of Table I a person would pick as
# enough to reach (where the target is, where the arm is, at 10 deg resolution). On the full
# state every visit is to a new state (fine angles, velocities, fine angular error), so plain
# tabular Q-learning cannot learn in 20,000 iterations; this variant shows what it does when
# handed a compact state -- an advantage S-Learning is not given.
COARSE_GROUPS = ("target_x", "target_y", "shoulder_coarse", "elbow_coarse")

# The "coarse view" of becca goals' *_coarse agents (Agent observation_mask, plus the command
# bits): Table I without the fine joint angles, the velocities and the fine angular error, so
# that states recur (5,000 random movements: 461 distinct such states, docs/lab/rounds/round00.md, "Tuning").
COARSE_VIEW = ("target_x", "target_y", "target_radial_error", "target_angular_error",
               "shoulder_coarse", "elbow_coarse")


def _engine_parameters(agent) -> dict:
    return {k: (v if isinstance(v, (int, float, bool, str)) else str(v))
            for k, v in dict(agent.engine.library.params).items()}


def _group_mask(world, groups) -> np.ndarray:
    mask = np.zeros(world.n_bits, dtype=bool)
    for group in groups:
        mask[world.group(group)] = True
    return mask


def _context_groups(world, mask) -> List[str]:
    """Names of the world's layout groups that lie inside the context mask."""
    return [g["name"] for g in world.layout() if mask[g["start"]:g["stop"]].all()]


def _reach_sl_parameters(agent) -> dict:
    """What an S-Learning agent of becca reach reports (engine and planner parameters)."""
    out: Dict[str, object] = {}
    library = getattr(getattr(agent, "engine", None), "library", None)
    if library is not None and hasattr(library, "params"):
        out["engine"] = _engine_parameters(agent)
    planner = getattr(agent, "planner", None)
    if planner is not None:
        out["planner"] = repr(planner)
    return out


# --- becca reach ------------------------------------------------------------------------------


def _reach_paper(world, seed, **overrides):
    agent = bc.Agent.for_world(world, seed=seed, preset="paper", **overrides)
    return agent, _reach_sl_parameters(agent)


def _reach_default(world, seed, **overrides):
    agent = bc.Agent.for_world(world, seed=seed, **overrides)
    return agent, {"preset": "default (Agent.for_world(world))", **_reach_sl_parameters(agent)}


# The "default_rel" agent of becca reach: the default agent whose learned contexts may hold only
# the bits that say where the target is relative to the hand (CONTEXTS[DEFAULT_REL_CONTEXT]), a
# prior named by hand. It is not the default (which names nothing): it measures what the default
# would gain from contexts in relative terms, which it does not find in the bits by itself
# (docs/lab/rounds/round16.md). It shares the default's seed stream, so the two differ only
# by the prior.
DEFAULT_REL_CONTEXT = "relative_fine"


def _reach_default_rel(world, seed, **overrides):
    overrides.setdefault("learned_context", {**LEARNED_CONTEXT, "within": DEFAULT_REL_CONTEXT})
    agent = bc.Agent.for_world(world, seed=seed, **overrides)
    parameters = {"preset": f"default (Agent.for_world(world)), contexts within {DEFAULT_REL_CONTEXT}",
                  **_reach_sl_parameters(agent)}
    within = (agent.learned_context or {}).get("within")
    if within is not None:
        parameters["within"] = {"name": DEFAULT_REL_CONTEXT, "bits": int(within.sum()),
                                "groups": _context_groups(world, within)}
    return agent, parameters


def _reach_slc(world, seed, **overrides):
    agent = bc.Agent.for_world(world, seed=seed, preset="paper",
                               **{"context": SLC_CONTEXT, "max_length": SLC_MAX_LENGTH, **overrides})
    parameters = _reach_sl_parameters(agent)
    context = SLC_CONTEXT if isinstance(SLC_CONTEXT, str) else list(SLC_CONTEXT)
    parameters["context"] = {"name": context, "bits": int(agent.context_mask.sum()),
                             "groups": _context_groups(world, agent.context_mask)}
    return agent, parameters


def _random(world, seed, **overrides):
    agent = baselines.RandomAgent(world.command_mask, seed=seed, **overrides)
    return agent, {"commands": int(len(agent.commands))}


def _reach_qlearning(world, seed, **overrides):
    agent = baselines.QLearningAgent(world.n_bits, world.command_mask, world.goal_mask(), seed=seed, **overrides)
    return agent, {"alpha": agent.alpha, "gamma": agent.gamma, "epsilon": repr(agent.exploration),
                   "include_command_bits": agent.include_command_bits, "commands": int(len(agent.commands))}


def _reach_qcoarse(world, seed, **overrides):
    agent = baselines.QLearningAgent(world.n_bits, world.command_mask, world.goal_mask(), seed=seed,
                                     **{"key_bits": _group_mask(world, COARSE_GROUPS), **overrides})
    return agent, {"alpha": agent.alpha, "gamma": agent.gamma, "epsilon": repr(agent.exploration),
                   "state_groups": list(COARSE_GROUPS), "commands": int(len(agent.commands))}


def _ceiling(world, seed, **overrides):
    from becca_cpp.baselines.ceiling import CeilingAgent
    agent = CeilingAgent(world, **overrides)
    return agent, {"max_depth": agent.max_depth, "margin_m": agent.margin,
                   "residual_bound_m": agent.residual_bound, "memo_resolution": agent.memo_resolution,
                   "commands": int(len(agent.commands))}


def _oracle(world, seed, **overrides):
    agent = baselines.OracleAgent(world, **overrides)
    return agent, {"max_steps_per_joint": agent.max_steps, "margin_m": agent.margin,
                   "commands": int(len(agent.commands))}


# In the order of the outputs (summary, CSV, figures). Streams: 1 + the position in the
# original list (sl, random, qlearning, qcoarse, oracle, slc, dqn, ppo).
_REACH = (
    AgentSpec("dqn", "DQN (stable-baselines3)",
              "deep RL: stable-baselines3 DQN, MlpPolicy on the same 246 bits and 17 commands "
              "(not in the default set; needs pip install \".[rl]\")",
              None, stream=7, family="rl", default=False, cost_ms=1.6),
    AgentSpec("ppo", "PPO (stable-baselines3)",
              "deep RL: stable-baselines3 PPO, MlpPolicy (not in the default set; needs the rl extra)",
              None, stream=8, family="rl", default=False, cost_ms=2.2),
    AgentSpec("default", "S-Learning, the default agent",
              "S-Learning as a user gets it: bc.Agent.for_world(ArmWorld(seed)), the learned default "
              "preset (beyond the paper; docs/agent.md, \"The default agent\")",
              _reach_default, family="sl", cost_ms=0.1),
    AgentSpec("default_rel", "S-Learning, the default with a relative context",
              "the default agent with its learned contexts restricted to the bits of where the target is "
              "relative to the hand (learned_context within relative_fine; a prior named by hand, so not "
              "the default; docs/lab/rounds/round16.md)",
              _reach_default_rel, stream=name_stream("default"), family="sl", cost_ms=0.1),
    AgentSpec("slc", "S-Learning with context projection",
              "S-Learning with context projection (an interpretation beyond the paper: goal-reaching "
              "sequences are also stored with their first state reduced to the target-vision bits, "
              "engine max_length 16; docs/agent.md)",
              _reach_slc, stream=6, family="sl", cost_ms=0.058),
    AgentSpec("paper", "S-Learning as in the paper",
              "S-Learning, the BECCA Agent exactly as in the paper (preset=\"paper\"; named sl before)",
              _reach_paper, stream=1, family="sl", cost_ms=0.024),
    AgentSpec("ceiling", "ceiling (search on the simulation)",
              "the ceiling: the fewest movements to each target, found by searching command sequences "
              "on a copy of the arm from the state it is in (docs/results.md, \"The ceiling\")",
              _ceiling, cost_ms=0.25),
    AgentSpec("oracle", "oracle (equilibrium planner)",
              "equilibrium planner: the fewest commands whose equilibrium puts the hand at the target, "
              "from the world's internals (not a ceiling: it ignores the movement's transient)",
              _oracle, stream=5, cost_ms=0.006),
    AgentSpec("qlearning", "Q-learning", "tabular Q-learning on the same bit state and commands",
              _reach_qlearning, stream=3, cost_ms=0.036),
    AgentSpec("qcoarse", "Q-learning, coarse state",
              "the same Q-learning on a hand-picked coarse state (target position, 10-degree joint angles)",
              _reach_qcoarse, stream=4, cost_ms=0.039),
    AgentSpec("random", "random exploration", "random exploration only", _random, stream=2, cost_ms=0.0055),
)


# --- becca goals ------------------------------------------------------------------------------


def _goals_view(chains: bool):
    def make(world, seed, **overrides):
        agent = bc.Agent.for_world(world, seed=seed, preset="named_views", **{"chains": chains, **overrides})
        return agent, {"preset": "named_views", "chains": chains, "record": True,
                       "record_view": bc.agent.PRESETS["named_views"]["record_view"],
                       "context": bc.agent.PRESETS["named_views"]["context"], "planner": repr(agent.planner),
                       "observation": "whole state", "recording": dict(agent.engine.recording),
                       "engine": _engine_parameters(agent)}
    return make


def _goals_sl(chains: bool, coarse: bool):
    def make(world, seed, **overrides):
        record = chains or coarse
        view = _group_mask(world, COARSE_VIEW) if coarse else None
        agent = bc.Agent.for_world(world, seed=seed, preset="paper",
                                   **{"chains": chains, "record": record, "observation_mask": view, **overrides})
        return agent, {"chains": chains, "record": record, "planner": repr(agent.planner),
                       "observation": list(COARSE_VIEW) if coarse else "whole state",
                       "engine": _engine_parameters(agent)}
    return make


def _goals_qlearning(world, seed, **overrides):
    agent = baselines.QLearningAgent(world.n_bits, world.command_mask, world.goal_mask(), seed=seed, **overrides)
    return agent, {"alpha": agent.alpha, "gamma": agent.gamma, "epsilon": repr(agent.exploration)}


def _goals_default(world, seed, **overrides):
    agent = bc.Agent.for_world(world, seed=seed, **overrides)
    return agent, {"preset": "default (Agent.for_world(world))", "planner": repr(agent.planner),
                   "engine": _engine_parameters(agent)}


# In the order of the outputs; streams: 101 + the position in the original list (the agents
# before "default"), name_stream for the later ones.
_GOALS = (
    AgentSpec("default", "S-Learning, the default agent",
              "S-Learning as a user gets it: bc.Agent.for_world(ArmWorld(seed)), the learned default preset, "
              "the same agent as becca reach's default", _goals_default, family="sl", cost_ms=0.15),
    AgentSpec("slchain", "S-Learning with chains and recording",
              "S-Learning with chained plans and continual recording", _goals_sl(True, False),
              stream=101, family="sl", cost_ms=0.117),
    AgentSpec("sl", "S-Learning without chains", "S-Learning without them (paper-literal)",
              _goals_sl(False, False), stream=102, family="sl", cost_ms=0.093),
    AgentSpec("random", "random exploration", "random exploration", _random, stream=103, cost_ms=0.032),
    AgentSpec("qlearning", "Q-learning (table kept)",
              "tabular Q-learning keeping its table from the learning period", _goals_qlearning,
              stream=104, cost_ms=0.076),
    AgentSpec("slchain_coarse", "S-Learning, coarse view, chains and recording",
              "S-Learning seeing only a coarse view of the state (no fine angles, velocities, fine "
              "angular error), with recording and chains (beyond the paper)",
              _goals_sl(True, True), stream=105, family="sl", cost_ms=0.092),
    AgentSpec("sl_coarse", "S-Learning, coarse view, recording, no chains",
              "the same coarse view, with recording, without chains", _goals_sl(False, True),
              stream=106, family="sl", cost_ms=0.065),
    AgentSpec("slchain_view", "S-Learning, joints recording view, chains",
              "S-Learning preset \"named_views\": recording windows over the coarse joint angles (record_view "
              "joints) with the reach experiment's context projection, with chained plans (beyond the "
              "paper; the best measured)", _goals_view(True), stream=107, family="sl", cost_ms=0.78),
    AgentSpec("sl_view", "S-Learning, joints recording view, no chains",
              "the same without chained plans", _goals_view(False), stream=108, family="sl", cost_ms=0.116),
    AgentSpec("her_dqn", "DQN + HER (stable-baselines3)",
              "goal-conditioned deep RL: stable-baselines3 DQN with HerReplayBuffer, goals as masks over the "
              "state bits, trained in the learning period and online during the goal phases (not in the "
              "default set; needs the rl extra)", None, stream=201, family="rl", default=False, cost_ms=4.5),
)


# --- the worlds suite (experiments/worlds.py) and the sweep's corridor --------------------------


def _world_commands(world):
    return world.commands() if callable(getattr(world, "commands", None)) else None


def _worlds_default(world, seed, **overrides):
    return bc.Agent.for_world(world, seed=seed, **overrides), {"preset": "default"}


def _worlds_paper(world, seed, **overrides):
    return bc.Agent.for_world(world, seed=seed, preset="paper", **overrides), {"preset": "paper"}


def _worlds_qlearning(world, seed, **overrides):
    agent = baselines.QLearningAgent(world.n_bits, world.command_mask, world.goal_mask(), seed=seed,
                                     commands=_world_commands(world), **overrides)
    return agent, {}


def _worlds_qlearning_schedule(end: float):
    def make(world, seed, **overrides):
        return _worlds_qlearning(world, seed, epsilon=ExplorationSchedule(0.3, end, 2000.0), **overrides)
    return make


def _worlds_random(world, seed, **overrides):
    return baselines.RandomAgent(world.command_mask, seed=seed, commands=_world_commands(world), **overrides), {}


# The worlds suite's tuning variants (docs/agent.md, "The default agent"): each is the keyword
# arguments of ``bc.Agent.for_world(world, preset="paper", **params)`` ("preset" in them overrides
# the preset), and one entry ``name`` of the registry's "worlds" experiment.
# The third round's learned projection (LEARNED_CONTEXT before the fourth round added max_frequency).
_ROUND3_CONTEXT = {"min_frequency": 0.0, "min_recurrence": 0.001, "min_lift": 0.0, "by_lift": True,
                   "tails_on_success": True, "erase_loops": True}

# A variant with "preset": "learned" is relative to today's preset; the ones of the third and fourth
# rounds pin what the preset has changed since, so they still run the agents measured then.
VARIANTS: Dict[str, dict] = {
    "recchain": {"record": True, "chains": True, "chain_cache": True},
    "loops_rec001": {"learned_context": {"min_recurrence": 0.001, "erase_loops": True}, "max_length": 16},
    "loops_all": {"learned_context": {"erase_loops": True}, "max_length": 16},
    "loops_all_replan": {"learned_context": {"erase_loops": True}, "max_length": 16, "replan": True},
    "all_replan": {"learned_context": {}, "max_length": 16, "replan": True},
    # tails also after a followed plan's success (the history then holds the way to the plan)
    "all_s": {"learned_context": {"tails_on_success": True}, "max_length": 16},
    "loops_all_s": {"learned_context": {"tails_on_success": True, "erase_loops": True}, "max_length": 16},
    "loops_all_replan_s": {"learned_context": {"tails_on_success": True, "erase_loops": True}, "max_length": 16,
                           "replan": True},
    "all_replan_s": {"learned_context": {"tails_on_success": True}, "max_length": 16, "replan": True},
    "lift1_rec001_s": {"learned_context": {"min_recurrence": 0.001, "min_lift": 1.0, "tails_on_success": True},
                       "max_length": 16},
    "lead_s": {"learned_context": {"min_frequency": 0.1, "tails_on_success": True}, "max_length": 16},
    "rec001_s_lr": {"learned_context": {"min_recurrence": 0.001, "tails_on_success": True, "erase_loops": True},
                    "max_length": 16, "replan": True},
    "lift1_rec001_s_lr": {"learned_context": {"min_recurrence": 0.001, "min_lift": 1.0, "tails_on_success": True,
                                              "erase_loops": True}, "max_length": 16, "replan": True},
    "rec01_s_lr": {"learned_context": {"min_recurrence": 0.01, "tails_on_success": True, "erase_loops": True},
                   "max_length": 16, "replan": True},
    "liftorder_rec001_s_lr": {"learned_context": {"min_recurrence": 0.001, "by_lift": True, "tails_on_success": True,
                                                  "erase_loops": True}, "max_length": 16, "replan": True},
    "liftorder_rec0001_s_lr": {"learned_context": {"min_recurrence": 0.0001, "by_lift": True,
                                                   "tails_on_success": True, "erase_loops": True},
                               "max_length": 16, "replan": True},
    # after the final tables: the default plus continual recording (windows up to 5) and chains
    "learned_chains": {"preset": "learned", "record": True, "max_window": 5, "chains": True, "chain_cache": True},
    # the same with the chain search's exponential back-off (Planner chain_backoff)
    "learned_chains_bo16": {"preset": "learned", "record": True, "max_window": 5, "chains": True, "chain_cache": True,
                            "chain_backoff": 16},
    # third round (issue 14's screen, docs/agent.md): the default with a lower long-run exploration
    **{f"learned_end{name}": {"preset": "learned", "learned_context": _ROUND3_CONTEXT, "weaken_factor": 0.5,
                              "coarse_record_view": None,
                              "exploration": {"start": 0.3, "end": end, "half_life": 2000.0}}
       for name, end in (("0", 0.0), ("002", 0.02), ("001", 0.01))},
    # fourth round (issue 14's transfer screen, docs/agent.md): the learned projection also leaves out the bits
    # seen in more than a fraction of the states (learned_context's max_frequency)
    **{f"learned_maxf{str(f).replace('.', '')}": {"preset": "learned", "weaken_factor": 0.5, "coarse_record_view": None,
                                                  "learned_context": {**_ROUND3_CONTEXT, "max_frequency": f}}
       for f in (0.5, 0.6, 0.7, 0.8, 0.85, 0.9)},
    # ... and a failed plan's weight multiplied by 0.1 instead of 0.5: the default since the fourth round
    "learned_maxf08_w01": {"preset": "learned", "weaken_factor": 0.1, "coarse_record_view": None,
                           "learned_context": {**_ROUND3_CONTEXT, "max_frequency": 0.8}},
    # fifth round (issue 13's arm novel goals, docs/agent.md): continual recording over the coarse view learned
    # from co-activation counts (coarse_record_view), min_support 30 / 10
    **{f"learned_coarse{m}": {"preset": "learned", "weaken_factor": 0.1,
                              "learned_context": {**_ROUND3_CONTEXT, "max_frequency": 0.8},
                              "coarse_record_view": {"min_support": m, "max_frequency": 0.8, "first_update": 1000,
                                                     "require_cover": True, "only_if_refined": False}}
       for m in (10, 30)},
    # round 5c (speed, docs/agent.md): at most one chain search per k steps (Planner chain_interval)
    **{f"learned_ci{k}": {"preset": "learned", "chain_interval": k, "coarse_record_view": None} for k in (10, 30, 100)},
    # round 5e: the view set only when it leaves out a bit; with / without the cover condition (i: the default since)
    **{f"learned_coarse30{tag}": {"preset": "learned", "weaken_factor": 0.1,
                                  "learned_context": {**_ROUND3_CONTEXT, "max_frequency": 0.8},
                                  "coarse_record_view": {"min_support": 30, "max_frequency": 0.8, "first_update": 1000,
                                                         "require_cover": cover, "only_if_refined": True}}
       for tag, cover in (("r", True), ("i", False))},
    # ninth round (speed, docs/agent.md): the chain search's work budget (Planner work_budget; 40k is the
    # default's since; rounds 9a/9b measured these names with the unit before it counted query reads)
    **{f"learned_wb{k}k": {"preset": "learned", "work_budget": k * 1000} for k in (20, 40, 80)},
    "learned_chains_bo64": {"preset": "learned", "record": True, "max_window": 5, "chains": True, "chain_cache": True,
                            "chain_backoff": 64},
    "lift1_rec01_s_lr": {"learned_context": {"min_recurrence": 0.01, "min_lift": 1.0, "tails_on_success": True,
                                             "erase_loops": True}, "max_length": 16, "replan": True},
    "lead": {"learned_context": {"min_frequency": 0.1}, "max_length": 16},
    "rec01": {"learned_context": {"min_recurrence": 0.01}, "max_length": 16},
    "rec001": {"learned_context": {"min_recurrence": 0.001}, "max_length": 16},
    "lift1_rec01": {"learned_context": {"min_recurrence": 0.01, "min_lift": 1.0}, "max_length": 16},
    "lift1_rec001": {"learned_context": {"min_recurrence": 0.001, "min_lift": 1.0}, "max_length": 16},
    "lift15_rec001": {"learned_context": {"min_recurrence": 0.001, "min_lift": 1.5}, "max_length": 16},
    "all16": {"learned_context": {}, "max_length": 16},
}


def _worlds_variant(params: dict):
    def make(world, seed, **overrides):
        p = {**params, **overrides}
        if isinstance(p.get("exploration"), dict):  # a schedule's parameters
            p["exploration"] = bc.ExplorationSchedule(**p["exploration"])
        return bc.Agent.for_world(world, seed=seed, preset=p.pop("preset", "paper"), **p), dict(params)
    return make


def _worlds_specs() -> Tuple[AgentSpec, ...]:
    base = (
        AgentSpec("default", "S-Learning, the default agent", "bc.Agent.for_world(world), nothing else",
                  _worlds_default, family="sl"),
        AgentSpec("paper", "S-Learning as in the paper", "bc.Agent.for_world(world, preset=\"paper\")",
                  _worlds_paper, family="sl"),
        AgentSpec("qlearning", "Q-learning", "tabular Q-learning on the same bits, goal and action set",
                  _worlds_qlearning),
        AgentSpec("random", "random exploration", "random exploration", _worlds_random),
        AgentSpec("qlearning_end0", "Q-learning, exploration to 0",
                  "tabular Q-learning with the schedule 0.3 -> 0 (half-life 2000)",
                  _worlds_qlearning_schedule(0.0), default=False),
        AgentSpec("qlearning_end001", "Q-learning, exploration to 0.01",
                  "tabular Q-learning with the schedule 0.3 -> 0.01 (half-life 2000)",
                  _worlds_qlearning_schedule(0.01), default=False),
        AgentSpec("qlearning_end002", "Q-learning, exploration to 0.02",
                  "tabular Q-learning with the schedule 0.3 -> 0.02 (half-life 2000)",
                  _worlds_qlearning_schedule(0.02), default=False),
    )
    variants = tuple(AgentSpec(name, name, f"tuning variant: for_world(world, **{params!r})",
                               _worlds_variant(params), family="sl", default=False)
                     for name, params in VARIANTS.items())
    return base + variants


def _corridor_sl(world, seed, **parameters):
    return bc.Agent.for_world(world, seed=seed, preset="paper", **parameters), {}


def _corridor_qlearning(world, seed, **parameters):
    return baselines.QLearningAgent(world.n_bits, world.command_mask, world.goal_mask(), seed=seed,
                                    **parameters), {}


# Streams: 1 + the position in this (original) list, as becca reach's rule was.
_CORRIDOR = (
    AgentSpec("sl", "S-Learning", "S-Learning as in the paper", _corridor_sl, stream=1, family="sl"),
    AgentSpec("random", "random exploration", "random exploration", _random, stream=2),
    AgentSpec("qlearning", "Q-learning", "tabular Q-learning", _corridor_qlearning, stream=3),
)


EXPERIMENTS: Dict[str, Tuple[AgentSpec, ...]] = {"reach": _REACH, "goals": _GOALS, "corridor": _CORRIDOR,
                                                 "worlds": _worlds_specs()}

# experiment -> {old agent name: its name now}: names changed before the first release, which
# fail naming the new one (ValueError) instead of running under the old name.
RENAMED: Dict[str, Dict[str, str]] = {"reach": {"sl": "paper"}}


def agents(experiment: str) -> Tuple[AgentSpec, ...]:
    """The AgentSpecs of ``experiment``, in the order of its outputs (KeyError naming the experiments)."""
    try:
        return EXPERIMENTS[experiment]
    except KeyError:
        raise KeyError(f"unknown experiment {experiment!r}; the registry holds {', '.join(sorted(EXPERIMENTS))}") \
            from None


def agent_names(experiment: str, *, default_only: bool = False, family: Optional[str] = None) -> Tuple[str, ...]:
    """The agent names of ``experiment`` (output order), optionally only its default set or one family."""
    return tuple(s.name for s in agents(experiment)
                 if (s.default or not default_only) and (family is None or s.family == family))


def get(experiment: str, name: str) -> AgentSpec:
    """The AgentSpec ``name`` of ``experiment``; ValueError naming the choices (or, for a name
    of :data:`RENAMED`, the agent's name now)."""
    for spec in agents(experiment):
        if name == spec.name:
            return spec
    renamed = RENAMED.get(experiment, {}).get(name)
    if renamed is not None:
        raise ValueError(f"agent {name!r} of {experiment} is now named {renamed!r}")
    raise ValueError(f"unknown agent {name!r}; choose from {', '.join(agent_names(experiment))}")


def make_agent(experiment: str, name: str, world, seed: int, **overrides):
    """``(controller, parameters)`` of agent ``name`` of ``experiment`` on ``world``."""
    spec = get(experiment, name)
    if spec.make is None:
        raise ValueError(f"agent {name!r} runs its own loop (the {spec.family} family); it has no controller here")
    return spec.make(world, seed, **overrides)


def agent_seed(experiment: str, name: str, world_seed: int) -> int:
    """The own seed of agent ``name`` in ``experiment`` for world seed ``world_seed``
    (:func:`derive_seed` with the agent's stream)."""
    return derive_seed(world_seed, get(experiment, name).seed_stream)


def describe(experiment: str) -> str:
    """"name = description; ..." for every agent of ``experiment`` (the CLI's help)."""
    return "; ".join(f"{s.name} = {s.description}" for s in agents(experiment))
