"""The paper's reaching experiment (Sec. II.D, III, IV; Figs. 2-4), with baselines.

Protocol (paper II.D; the default of ``--protocol``, the others are in :mod:`.protocols`):
10,000 iterations of subtask A, then 5,000 of subtask B, then 5,000 of subtask A again; one
movement per iteration; goals reached counted per 1000-iteration block.
One agent instance per seed lives through all three epochs: only the world's task changes at
the epoch boundaries, the agent is neither reset nor told (paper IV: "a single, unmodified
instance"). Each (agent, seed) pair is one job; jobs run in parallel worker processes.

Agents (the registry :mod:`.agents`, experiment ``"reach"``): ``default`` (what a user gets,
``bc.Agent.for_world(ArmWorld(seed))``: the learned default preset), ``default_rel`` (the same
agent with its contexts restricted to the target-relative bits, a prior named by hand: what the
default would gain from contexts it does not learn; DEFAULT_REL_CONTEXT), ``paper`` (the S-Learning
Agent exactly as in the paper; named ``sl`` before, which now fails naming it), ``slc`` (S-Learning with
context projection, an interpretation beyond the paper: see SLC_CONTEXT and docs/agent.md),
and the baselines of :mod:`becca_cpp.baselines`:
``random`` (exploration only), ``qlearning`` (tabular Q-learning), ``ceiling`` (the fewest
movements to each target, by search on a copy of the arm: the ceiling, :mod:`.vs_ceiling`
compares every agent with it) and ``oracle`` (the equilibrium planner: the fewest commands on a
settled-arm model, from the world's internals; not a ceiling). ``dqn`` and ``ppo`` are deep RL
agents of stable-baselines3 on the same bits and commands (:mod:`.deep_rl`; the ``rl`` extra),
run on the same protocol and world seeds but not part of the default set.

The claim checks (:func:`claim_checks`) turn the paper's four statements about Fig. 4 into
numbers computed from the per-block counts; the JSON summary holds them so docs/results.md
quotes what the program measured. They are fixed in advance, never adjusted to a result.
"""

from __future__ import annotations

import csv
import io
import json
import math
import platform
import time
import warnings
from dataclasses import asdict, dataclass
from pathlib import Path
from typing import Any, Dict, List, Optional, Sequence

import numpy as np

import becca_cpp as bc

from .. import figures as figs
from .._files import atomic_write_text
from .._optional import lab_import, require_lab
from ..loop import run
from ..results.folders import staged_output_folder
from ..results.kinds import ExperimentKind, agent_options, one_of, positive_int, positive_number
from ..results.pool import report_progress, run_jobs
from ..results.table import run_table, write_table
from . import agents as registry
from . import protocols as protocol_registry
from . import vs_ceiling
from .agents import COARSE_GROUPS, DEFAULT_REL_CONTEXT, SLC_CONTEXT, SLC_MAX_LENGTH, agent_names  # noqa: F401 (public names)
from .deep_rl import missing_requirements, run_rl_job
from .statistics import ALPHA, MIN_SEEDS, one_sided_paired_test

__all__ = ["AGENTS", "AGENT_LABELS", "Epoch", "Protocol", "Job", "run_job", "run_experiment",
           "claim_checks", "hand_paths"]

# Paper II.D: epochs (name, subtask, iterations) and the 1000-iteration block of Fig. 4. The
# other protocols (``becca reach --protocol``) are entries of .protocols.
PAPER_EPOCHS = protocol_registry.PROTOCOLS["paper"]
PAPER_BLOCK = 1000

# The agents (their labels, factories and seed streams) are entries of the registry
# (.agents, experiment "reach"); the names below are views of it.
AGENTS = agent_names("reach")                        # in the order of the outputs
RL_AGENTS = agent_names("reach", family="rl")        # run by stable-baselines3 (.deep_rl)
SL_AGENTS = agent_names("reach", family="sl")        # S-Learning Agents (engine saved, memory a library)
DEFAULT_AGENTS = agent_names("reach", default_only=True)
AGENT_LABELS = {s.name: s.label for s in registry.agents("reach")}
# The jobs start in order of estimated cost (_longest_first), longest first. Agent-side
# milliseconds per iteration (AgentSpec.cost_ms; docs/benchmarks.md, "Scheduling": bc.run's
# agent timer on the protocol; dqn and ppo: SB3's share of a seed, docs/results.md). The
# world's cost (one ArmWorld movement from Python with the default eigen physics: 1.5 s per
# 20,000-iteration seed in a full `becca reach` run, world_seconds_per_seed) is the same for
# every agent.
_WORLD_MS = 0.075
_AGENT_MS = {s.name: s.cost_ms for s in registry.agents("reach")}

# Hand paths for Fig. 3: reaches ending in these blocks of epoch A1 (fractions of its length).
PATH_STAGES = (("early", 0.0), ("mid", 0.5), ("late", 1.0))
PATHS_PER_STAGE = 3  # typical paths kept per stage (those of median length)


# --------------------------------------------------------------------------------------------
# Protocol


@dataclass(frozen=True)
class Epoch:
    name: str        # "A1", "B", "A2" (paper); the changes protocol adds "L10", "R20", "N5"
    task: str        # a task of .protocols.TASKS: "A" or "B" (paper II.D subtasks), "L10", ...
    iterations: int


@dataclass(frozen=True)
class Protocol:
    """Epochs and the block length; every epoch is a whole number of blocks."""

    epochs: tuple
    block: int = PAPER_BLOCK
    name: str = "paper"   # the .protocols entry it was made from (a label; "paper" by default)

    def __post_init__(self):
        if self.block < 1:
            raise ValueError(f"block must be >= 1 iteration, got {self.block}")
        if not self.epochs:
            raise ValueError("a protocol needs at least one epoch")
        for epoch in self.epochs:
            if epoch.task not in protocol_registry.TASKS:
                raise ValueError(f"epoch {epoch.name}: task must be one of "
                                 f"{', '.join(protocol_registry.TASKS)}, got {epoch.task!r}")
            if epoch.iterations < self.block or epoch.iterations % self.block:
                raise ValueError(f"epoch {epoch.name} has {epoch.iterations} iterations, which is not a "
                                 f"positive multiple of the block length {self.block}")

    @classmethod
    def paper(cls, scale: float = 1.0, block: Optional[int] = None) -> "Protocol":
        """The paper's protocol with every epoch ``scale`` times as long.

        Without ``block`` the block shrinks with the scale (1000 * scale iterations, rounded),
        so a scaled-down run still has the paper's 10 + 5 + 5 blocks. With ``block`` the epoch
        lengths are 10,000 * scale etc. (rounded) and must be multiples of it.
        """
        return cls.named("paper", scale, block)

    @classmethod
    def named(cls, name: str = "paper", scale: float = 1.0, block: Optional[int] = None) -> "Protocol":
        """Protocol ``name`` of :data:`.protocols.PROTOCOLS` (``paper``, ``changes``), scaled as
        :meth:`paper` is."""
        table = protocol_registry.protocol_epochs(name)
        if not (scale > 0 and math.isfinite(scale)):
            raise ValueError(f"scale must be a positive number, got {scale}")
        if block is None:
            block = max(1, round(PAPER_BLOCK * scale))
            epochs = tuple(Epoch(e, task, block * (n // PAPER_BLOCK)) for e, task, n in table)
        else:
            epochs = tuple(Epoch(e, task, max(1, round(n * scale))) for e, task, n in table)
        return cls(epochs, int(block), name)

    @property
    def iterations(self) -> int:
        """Total iterations over all epochs."""
        return sum(e.iterations for e in self.epochs)

    @property
    def n_blocks(self) -> int:
        """Number of blocks over all epochs."""
        return self.iterations // self.block

    def block_epochs(self) -> List[str]:
        """The epoch name of every block."""
        return [e.name for e in self.epochs for _ in range(e.iterations // self.block)]

    def epoch_blocks(self, name: str) -> slice:
        """The blocks of epoch ``name``, as a slice of the per-block array."""
        start = 0
        for e in self.epochs:
            n = e.iterations // self.block
            if e.name == name:
                return slice(start, start + n)
            start += n
        raise KeyError(name)

    def to_dict(self) -> dict:
        """The protocol as a JSON-ready dict (name, block, iterations, n_blocks, epochs)."""
        return {"name": self.name, "block": self.block, "iterations": self.iterations,
                "n_blocks": self.n_blocks, "epochs": [asdict(e) for e in self.epochs]}


def task_targets(task: str):
    """The targets (m, body frame) of a task: subtask A or B (the world's bc.SUBTASK_A/B), or
    another task of :data:`.protocols.TASKS`."""
    if task in ("A", "B"):
        return {"A": bc.SUBTASK_A, "B": bc.SUBTASK_B}[task]
    return protocol_registry.task_targets(task)


# --------------------------------------------------------------------------------------------
# One job: one agent, one seed, the whole protocol


@dataclass(frozen=True)
class Job:
    agent: str
    seed: int
    protocol: Protocol
    engine_dir: Optional[str] = None   # where the S-Learning engine is saved (None: not saved)
    record_paths: bool = True
    agent_options: tuple = ()          # (name, value) pairs for make_agent's overrides (becca sweep)


def agent_seed(seed: int, agent: str) -> int:
    """The agent's random seed, independent of the world's (which is ``seed`` itself).

    Every agent meets the same worlds (same initial postures) for the same seed, so the agents
    are compared on paired runs; their own random streams differ (:func:`.agents.agent_seed`)."""
    return registry.agent_seed("reach", agent, seed)


def make_agent(name: str, world, seed: int, **overrides):
    """The controller for agent ``name`` on ``world``, and a dict of its parameters.

    ``overrides`` are keyword arguments of the agent's constructor that replace its defaults
    here (``becca sweep`` tunes agents through them); none gives the agents described above."""
    spec = registry.get("reach", name)
    if spec.make is None:
        raise ValueError(f"unknown agent {name!r}; choose from "
                         f"{', '.join(n for n in AGENTS if n not in RL_AGENTS)}")
    return spec.make(world, seed, **overrides)


def _report(key, n: int) -> None:
    """Progress of a job (``n`` more iterations done) to the run's progress bar."""
    report_progress(key, n)


def run_job(job: Job) -> dict:
    """Runs one agent through the whole protocol on a fresh ArmWorld(seed); returns its record.

    Top-level and given only picklable data, so it runs in a spawned worker process. The
    BECCA loop is :func:`becca_cpp.run`, called once per block and continued from the last
    state (``reset=False``), so the world and the agent run uninterrupted through all epochs.
    """
    family = registry.get("reach", job.agent).family
    if family == "rl":  # SB3 runs its own loop; same protocol, world and record
        return run_rl_job(job, agent_seed(job.seed, job.agent), hand_paths, _report)

    started = time.perf_counter()
    protocol = job.protocol
    world = bc.ArmWorld(seed=job.seed)
    world.set_task(task_targets(protocol.epochs[0].task))
    state: Optional[np.ndarray] = world.reset(seed=job.seed)
    agent, parameters = make_agent(job.agent, world, agent_seed(job.seed, job.agent), **dict(job.agent_options))
    initial = {"hand": np.asarray(world.info["hand"], dtype=float),
               "joint_angles": np.asarray(world.info["joint_angles"], dtype=float)}

    blocks = []   # RunRecord of every block
    memory = []   # library size (sl) or Q-table size (qlearning) after each block
    explored = []  # fraction of exploratory decisions per block (sl only)
    for epoch in protocol.epochs:
        # Only the world changes at an epoch boundary; the agent keeps everything (paper IV).
        world.set_task(task_targets(epoch.task))
        for _ in range(epoch.iterations // protocol.block):
            record = run(world, agent, protocol.block, reset=False, state=state)
            state = record.final_state
            blocks.append(record)
            memory.append(_memory_size(agent))
            if record.decisions is not None:
                explored.append(round(float(np.char.startswith(record.decisions, "explore").mean()), 4))
            _report((job.agent, job.seed), protocol.block)

    reached = np.concatenate([b.reached for b in blocks])
    goals = reached.reshape(protocol.n_blocks, protocol.block).sum(axis=1)
    engine_file = None
    if family == "sl" and job.engine_dir is not None:
        Path(job.engine_dir).mkdir(parents=True, exist_ok=True)
        engine_file = str(Path(job.engine_dir) / f"{job.agent}-seed{job.seed}.becca")
        agent.save(engine_file)  # bc.Engine.save writes atomically (temp file + rename)

    result = {
        "agent": job.agent,
        "seed": job.seed,
        "agent_seed": agent_seed(job.seed, job.agent),
        "parameters": parameters,
        "goals_per_block": goals.astype(int).tolist(),
        "memory_per_block": memory,
        "explore_fraction_per_block": explored or None,
        "engine_file": engine_file,
        "seconds": time.perf_counter() - started,
        "agent_seconds": sum(b.agent_seconds for b in blocks),
        "world_seconds": sum(b.world_seconds for b in blocks),
    }
    if job.record_paths:
        info = {name: np.concatenate([b.info[name] for b in blocks]) for name in ("hand", "target", "joint_angles")}
        result.update(hand_paths(reached, info, initial, protocol))
    return result


def _memory_size(agent) -> Optional[int]:
    """Sequences in the S-Learning library, or states in the Q table; None for the others."""
    engine = getattr(agent, "engine", None)
    if engine is not None:
        return int(len(engine.library))
    table = getattr(agent, "table", None)
    return None if table is None else int(len(table))


def hand_paths(reached: np.ndarray, info: Dict[str, np.ndarray], initial: Dict[str, np.ndarray],
               protocol: Protocol) -> dict:
    """Typical hand paths to the goal early, midway and late in epoch A1 (Fig. 3), and stats.

    ``info`` holds per-iteration ``hand`` (T, 2), ``target`` (T, 2) and ``joint_angles``
    (T, 2) at the end of each movement; ``initial`` the hand and joint angles after reset.
    A path is the hand's end-of-movement positions from the one before a reach's first movement
    (the previous reach's end, or the start) up to and including the reach. For each stage,
    the reaches ending in one block of A1 (the first, the middle and the last block) are ranked
    by how close their number of movements is to that block's median; the PATHS_PER_STAGE
    closest are kept. Also per stage: the number of reaches, the median movements per reach and
    the median path length (m), which quantify Fig. 3's "shorter paths".
    """
    hand, target, angles = info["hand"], info["target"], info["joint_angles"]
    n_blocks = protocol.epochs[0].iterations // protocol.block
    ends = np.flatnonzero(reached)
    starts = np.concatenate([[0], ends[:-1] + 1]).astype(int) if ends.size else np.array([], int)

    def before(s):  # hand and joint angles just before iteration s's movement
        return (initial["hand"], initial["joint_angles"]) if s == 0 else (hand[s - 1], angles[s - 1])

    paths: Dict[str, Any] = {}
    stats: Dict[str, Any] = {}
    for stage, fraction in PATH_STAGES:
        block = min(n_blocks - 1, int(fraction * n_blocks))
        lo, hi = block * protocol.block, (block + 1) * protocol.block
        chosen = [(int(s), int(e)) for s, e in zip(starts, ends) if lo <= e < hi]
        moves = np.array([e - s + 1 for s, e in chosen])
        points = [np.vstack([before(s)[0], hand[s:e + 1]]) for s, e in chosen]
        lengths = [float(np.linalg.norm(np.diff(p, axis=0), axis=1).sum()) for p in points]
        stats[stage] = {"block": block + 1, "reaches": len(chosen),
                        "median_movements": float(np.median(moves)) if chosen else None,
                        "median_path_length_m": float(np.median(lengths)) if chosen else None}
        paths[stage] = []
        if chosen:
            order = np.argsort(np.abs(moves - np.median(moves)), kind="stable")[:PATHS_PER_STAGE]
            for k in sorted(order):
                s, e = chosen[k]
                paths[stage].append({"start_iteration": s, "end_iteration": e, "movements": e - s + 1,
                                     "target": target[e].tolist(),
                                     "start_joint_angles": before(s)[1].tolist(),
                                     "end_joint_angles": angles[e].tolist(),
                                     "hand": points[k].round(5).tolist()})
    return {"paths": paths, "path_stats": stats}


# --------------------------------------------------------------------------------------------
# Claim checks (paper Fig. 4 caption and Sec. IV)


def _paired(x: np.ndarray) -> dict:
    """The claim "x > 0" for per-seed differences x: a one-sided paired t-test at ALPHA,
    no verdict below MIN_SEEDS seeds (:func:`.statistics.one_sided_paired_test`). ``seeds``
    repeats ``n`` under the name earlier summaries used."""
    entry = one_sided_paired_test(x)
    entry["seeds"] = entry["n"]
    return entry


# The paper's four claims about Fig. 4 (Sec. IV) in words: key -> (the statement, how it is
# measured); claim_checks computes them, the report and summary.json's claims_definition quote them.
CLAIMS = {
    "1_quick_rise_in_A1": (
        "A1: performance rises quickly over the first 6 blocks, slowing after",
        "block 6 of A1 above block 1, and the rise per block over blocks 1-6 above that over blocks 6-10"),
    "2_B_drops_then_learns_faster_and_higher": (
        "B: initial drop, then faster learning and a higher level than A1",
        "the first block of B below the last of A1; the rise per block over B's first 3 blocks above that "
        "over A1's first 3; the last block of B above the last of A1"),
    "3_A2_starts_above_end_of_A1": (
        "A2 starts above where A1 ended",
        "the first block of A2 above the last block of A1"),
    "4_single_instance_learns_both": (
        "one unmodified instance learns both tasks",
        "one agent instance runs all three epochs (by construction), and in each of A1, B and A2 its mean "
        "goals per block are above the baseline's (random on the same seeds; without one, its own first "
        "block of A1)"),
}


def claim_checks(goals: np.ndarray, protocol: Protocol, baseline: Optional[np.ndarray] = None) -> dict:
    """The paper's four claims about Fig. 4, evaluated on per-block goal counts.

    ``goals`` is (seeds, blocks). ``baseline`` (same shape, e.g. the random agent on the same
    seeds) is used by claim 4. Definitions (fixed before any run; a block is a 1000-iteration
    block at scale 1):

    1. "performance increased quickly during the first 6 blocks [of A1], slowing after that":
       rise = block 6 - block 1 of A1 (> 0), and the rise per block over blocks 1-6 exceeds
       the rise per block over blocks 6-10.
    2. "Epoch B saw an initial drop in performance ..., but performance increased more rapidly
       and to a higher level than in A1": drop = last block of A1 - first block of B (> 0);
       faster = rise per block over B's first 3 blocks exceeds that over A1's first 3 blocks;
       higher = last block of B - last block of A1 (> 0).
    3. "[A2] started out at a higher level of performance than it showed when A1 terminated":
       first block of A2 - last block of A1 (> 0).
    4. "only a single, unmodified instance was needed to learn both tasks": one instance per
       seed runs all epochs (true by construction of the experiment), and it learns both: in
       each of A1, B and A2 its mean goals per block exceed the baseline's (or, without a
       baseline, its own first block of A1).
    Each entry has the mean, SD and standard error of the per-seed difference, ``n`` (seeds),
    how many seeds show it, and a one-sided paired t-test of "mean > 0": ``t``, ``p`` and
    ``holds`` (p < ALPHA = 0.05; None = no verdict, fewer than MIN_SEEDS = 5 seeds). A claim
    with several parts holds when every part does (an intersection-union test: each part at
    the 5% level is a 5% test of the whole, no correction needed); its ``p`` is the largest
    of its parts' and ``holds`` is None when any part has no verdict.
    """
    goals = np.asarray(goals, dtype=float)
    if goals.ndim != 2 or goals.shape[1] != protocol.n_blocks:
        raise ValueError(f"goals: expected shape (seeds, {protocol.n_blocks}), got {goals.shape}")
    names = [e.name for e in protocol.epochs]
    if names != ["A1", "B", "A2"]:
        return {"evaluated": False, "reason": "the claims are defined for the epochs A1, B, A2"}
    a1, b, a2 = (goals[:, protocol.epoch_blocks(n)] for n in names)
    if a1.shape[1] < 3 or b.shape[1] < 2:
        return {"evaluated": False, "reason": "need >= 3 blocks in A1 and >= 2 in B"}
    k = min(6, a1.shape[1] - 1)  # block 6 of 10 at the paper's block length (1-based)
    n_a1 = a1.shape[1]
    early_rate = (a1[:, k - 1] - a1[:, 0]) / (k - 1)
    late_rate = (a1[:, -1] - a1[:, k - 1]) / (n_a1 - k)
    # "More rapidly": the rise per block over the first 3 blocks of each epoch (fewer if B is
    # shorter), where both curves are steep; later blocks saturate near the ceiling.
    m = min(3, b.shape[1])
    b_rate = (b[:, m - 1] - b[:, 0]) / (m - 1)
    a1_rate = (a1[:, m - 1] - a1[:, 0]) / (m - 1)
    claims: Dict[str, Any] = {
        "1_quick_rise_in_A1": {
            "statement": CLAIMS["1_quick_rise_in_A1"][0],
            "rise_blocks_1_to_6": _paired(a1[:, k - 1] - a1[:, 0]),
            "slowing_rate_1_6_minus_rate_6_10": _paired(early_rate - late_rate),
        },
        "2_B_drops_then_learns_faster_and_higher": {
            "statement": CLAIMS["2_B_drops_then_learns_faster_and_higher"][0],
            "drop_last_A1_minus_first_B": _paired(a1[:, -1] - b[:, 0]),
            "faster_rise_first_3_blocks_B_minus_A1": _paired(b_rate - a1_rate),
            "higher_last_B_minus_last_A1": _paired(b[:, -1] - a1[:, -1]),
        },
        "3_A2_starts_above_end_of_A1": {
            "statement": CLAIMS["3_A2_starts_above_end_of_A1"][0],
            "first_A2_minus_last_A1": _paired(a2[:, 0] - a1[:, -1]),
        },
    }
    reference = "baseline" if baseline is not None else "first block of A1"
    if baseline is not None:
        baseline = np.asarray(baseline, dtype=float)
        ref = {n: baseline[:, protocol.epoch_blocks(n)].mean(axis=1) for n in names}
    else:
        ref = {n: a1[:, 0] for n in names}
    claims["4_single_instance_learns_both"] = {
        "statement": CLAIMS["4_single_instance_learns_both"][0],
        "single_instance": True,  # run_job never resets or replaces the agent between epochs
        "reference": reference,
        **{f"{n}_mean_minus_reference": _paired(goals[:, protocol.epoch_blocks(n)].mean(axis=1) - ref[n])
           for n in names},
    }
    for claim in claims.values():
        parts = [v for v in claim.values() if isinstance(v, dict)]
        verdicts = [v["holds"] for v in parts]
        claim["n"] = parts[0]["n"]
        claim["p"] = None if any(v["p"] is None for v in parts) else max(v["p"] for v in parts)
        if any(v is None for v in verdicts):
            claim["holds"] = None
            claim["verdict"] = parts[0]["verdict"]
        else:
            claim["holds"] = bool(all(verdicts)) and claim.get("single_instance", True)
            claim["verdict"] = "holds" if claim["holds"] else "does not hold"
    claims["evaluated"] = True
    claims["test"] = (f"each part: one-sided paired t-test over seeds, alpha {ALPHA}; a claim holds when "
                      f"all its parts do; no verdict with fewer than {MIN_SEEDS} seeds")
    return claims


# --------------------------------------------------------------------------------------------
# Files


def _goals_csv(records: Sequence[dict], protocol: Protocol) -> str:
    out = io.StringIO()
    writer = csv.writer(out, lineterminator="\n")
    writer.writerow(["agent", "seed", "block", "epoch", "first_iteration", "goals"])
    epochs = protocol.block_epochs()
    for r in records:
        for i, g in enumerate(r["goals_per_block"]):
            writer.writerow([r["agent"], r["seed"], i + 1, epochs[i], i * protocol.block, g])
    return out.getvalue()


def _versions(agents: Sequence[str] = ()) -> dict:
    matplotlib = lab_import("matplotlib", "becca reach")
    versions = {"becca_cpp": getattr(bc, "__version__", "unknown"), "numpy": np.__version__,
                "matplotlib": matplotlib.__version__, "python": platform.python_version(),
                "platform": platform.platform()}
    if any(a in RL_AGENTS for a in agents):
        import gymnasium
        import stable_baselines3
        import torch
        versions.update({"stable_baselines3": stable_baselines3.__version__,
                         "gymnasium": gymnasium.__version__, "torch": torch.__version__})
    return versions


def _vs_ceiling(goals: np.ndarray, protocol: Protocol, baseline: Optional[np.ndarray],
                ceiling: Optional[np.ndarray]) -> dict:
    """The claims (and, with more than one epoch, the kept fractions) on the ratios to the
    ceiling's blocks on the same seeds (:mod:`.vs_ceiling`)."""
    if ceiling is None:
        reason = {"evaluated": False, "reason": "the ceiling agent was not in the run"}
        return {"claims_vs_ceiling": reason, "kept_vs_ceiling": reason}
    try:
        ratio = vs_ceiling.ratios(goals, ceiling)
        base = None if baseline is None else vs_ceiling.ratios(baseline, ceiling)
    except ValueError as error:
        reason = {"evaluated": False, "reason": str(error)}
        return {"claims_vs_ceiling": reason, "kept_vs_ceiling": reason}
    out = {"claims_vs_ceiling": claim_checks(ratio, protocol, base),
           "goals_per_block_vs_ceiling_mean": ratio.mean(axis=0).round(4).tolist()}
    if len(protocol.epochs) > 1:
        out["kept_vs_ceiling"] = vs_ceiling.kept_fractions(
            ratio, [(e.name, protocol.epoch_blocks(e.name)) for e in protocol.epochs])
    return out


def _agent_summary(records: List[dict], protocol: Protocol, baseline: Optional[np.ndarray],
                   ceiling: Optional[np.ndarray] = None) -> dict:
    goals = np.array([r["goals_per_block"] for r in records], dtype=float)
    n = goals.shape[0]
    per_epoch = {e.name: goals[:, protocol.epoch_blocks(e.name)].mean(axis=1) for e in protocol.epochs}
    summary = {
        "label": AGENT_LABELS[records[0]["agent"]],
        "seeds": [r["seed"] for r in records],
        "parameters": records[0]["parameters"],
        "goals_per_block_mean": goals.mean(axis=0).round(3).tolist(),
        "goals_per_block_sd": (goals.std(axis=0, ddof=1) if n > 1 else np.zeros(goals.shape[1])).round(3).tolist(),
        "epoch_mean_goals_per_block": {k: round(float(v.mean()), 3) for k, v in per_epoch.items()},
        "total_goals_mean": round(float(goals.sum(axis=1).mean()), 3),
        "seconds_per_seed": [round(r["seconds"], 3) for r in records],
        "claims": claim_checks(goals, protocol, baseline),
        **_vs_ceiling(goals, protocol, baseline, ceiling),
    }
    memory = [r["memory_per_block"] for r in records]
    if memory[0] and memory[0][0] is not None:
        summary["memory_per_block_mean"] = np.mean(memory, axis=0).round(1).tolist()
        summary["memory_per_block"] = memory
        summary["memory_kind"] = "library sequences" if records[0]["agent"] in SL_AGENTS else "Q-table states"
    if "path_stats" in records[0]:
        stats = {}
        for stage, _ in PATH_STAGES:
            moves = [r["path_stats"][stage]["median_movements"] for r in records]
            lengths = [r["path_stats"][stage]["median_path_length_m"] for r in records]
            moves = [m for m in moves if m is not None]
            lengths = [x for x in lengths if x is not None]
            stats[stage] = {"block": records[0]["path_stats"][stage]["block"],
                            "seeds_with_reaches": len(moves),
                            "median_movements_per_reach": round(float(np.median(moves)), 2) if moves else None,
                            "median_path_length_m": round(float(np.median(lengths)), 4) if lengths else None}
        summary["hand_paths"] = stats
    if records[0].get("explore_fraction_per_block"):
        summary["explore_fraction_per_block_mean"] = np.mean(
            [r["explore_fraction_per_block"] for r in records], axis=0).round(4).tolist()
    summary["agent_seconds_per_seed"] = [round(r["agent_seconds"], 3) for r in records]
    summary["world_seconds_per_seed"] = [round(r["world_seconds"], 3) for r in records]
    engines = [f"engines/{Path(r['engine_file']).name}" for r in records if r.get("engine_file")]
    if engines:
        summary["engine_files"] = engines
    return summary


# --------------------------------------------------------------------------------------------
# The experiment


def run_experiment(agents: Sequence[str], seeds: Sequence[int], out, protocol: Protocol,
                   workers: int = 1, progress: bool = True, figures: bool = True,
                   command_line: Optional[List[str]] = None, log=print, force: bool = False) -> dict:
    """Runs every (agent, seed) job, writes the output folder, returns the summary dict.

    Files in ``out``: results.csv (the long table of ``becca sweep``: one row per agent, seed
    and block, :func:`becca_cpp.results.table.run_table`), goals_per_block.csv (a view of it:
    agent, seed, block, epoch, first_iteration, goals), summary.json, hand_paths.json, engines/sl-seed<k>.becca and
    engines/slc-seed<k>.becca (the S-Learning engines after the run) and, unless ``figures``
    is False, fig2_arm.png, fig3_hand_paths.png and fig4_goals_per_block.png.

    ``out`` must be missing or empty (with ``force``: an earlier becca output folder, which is
    replaced). The run writes into a hidden folder beside it, renamed to ``out`` only once
    every file is written; a failed or interrupted run leaves ``out`` as it was
    (:mod:`becca_cpp.results.folders`).
    """
    agents = list(dict.fromkeys(registry.get("reach", a).name for a in agents))  # ValueError for unknown names
    if workers < 1:
        raise ValueError(f"workers must be >= 1, got {workers}")
    # the claim tests (scipy), the versions and figures (matplotlib), the bar (tqdm): the lab extra
    require_lab("becca reach", ("matplotlib", "scipy") + (("tqdm",) if progress else ()))
    if any(a in RL_AGENTS for a in agents):
        missing = missing_requirements()
        if missing:
            raise ImportError(missing)
    final = Path(out)
    with staged_output_folder(final, force=force) as staging:
        return _run_experiment(agents, seeds, staging, final, protocol, workers, progress, figures,
                               command_line)


def _run_experiment(agents, seeds, out: Path, final: Path, protocol: Protocol, workers: int,
                    progress: bool, figures: bool, command_line) -> dict:
    engine_dir = str(out / "engines")
    agents = [a for a in AGENTS if a in agents]
    jobs = [Job(a, int(s), protocol, engine_dir if a in SL_AGENTS else None) for a in agents for s in seeds]
    started = time.perf_counter()
    records = run_jobs(run_job, _longest_first(jobs), workers, sum(j.protocol.iterations for j in jobs), "becca reach", progress)
    wall = time.perf_counter() - started

    by_agent: Dict[str, List[dict]] = {a: sorted((r for r in records if r["agent"] == a), key=lambda r: r["seed"])
                                      for a in agents}
    baseline = None
    if "random" in by_agent:
        baseline = np.array([r["goals_per_block"] for r in by_agent["random"]], dtype=float)
    # The ceiling's blocks per seed (the ceiling agent, when it is in the run), and every block
    # of another agent above them: a ceiling that is one is never exceeded.
    ceiling_goals = ({r["seed"]: r["goals_per_block"] for r in by_agent["ceiling"]}
                     if "ceiling" in by_agent else None)
    excesses = [] if ceiling_goals is None else vs_ceiling.ceiling_excesses(
        {a: {r["seed"]: r["goals_per_block"] for r in rs} for a, rs in by_agent.items() if a != "ceiling"},
        ceiling_goals, protocol.block_epochs())

    def ceiling_of(records):
        if ceiling_goals is None or any(r["seed"] not in ceiling_goals for r in records):
            return None
        return np.array([ceiling_goals[r["seed"]] for r in records], dtype=float)
    summary = {
        "experiment": "reach",
        "paper": "Rohrer, S-Learning, Sec. II.D and Fig. 4",
        "command": command_line,
        "protocol": protocol.to_dict(),
        "targets_m": {t: [list(x) for x in task_targets(t)]
                      for t in dict.fromkeys(["A", "B"] + [e.task for e in protocol.epochs])},
        "seeds": [int(s) for s in seeds],
        "seed_note": "the world of seed k is ArmWorld(seed=k); each agent's own seed is derived "
                     "from (k, agent) with numpy SeedSequence (see agent_seed in each result)",
        "agents": agents,
        "workers": workers,
        "versions": _versions(agents),
        "wall_seconds": round(wall, 2),
        "results": {a: _agent_summary(rs, protocol, baseline if a != "random" else None, ceiling_of(rs))
                    for a, rs in by_agent.items()},
        "ceiling_in_run": ceiling_goals is not None,
        "ceiling_exceeded": excesses,
        "claims_definition": {
            "source": "the paper's four statements about Fig. 4 (Sec. IV); computed by "
                      "becca_cpp.experiments.reach.claim_checks (docs/results.md)",
            **{key: {"statement": statement, "measured": measured} for key, (statement, measured) in CLAIMS.items()}},
        "claims_vs_ceiling_definition": "each agent's claims_vs_ceiling: the same checks on each block divided by "
                                        "the ceiling's on the same seed (becca_cpp.experiments.vs_ceiling)",
        "claims_test": {"test": "one-sided paired t-test per claim part (scipy.stats.ttest_1samp, "
                                "alternative 'greater'); a claim holds when all its parts do",
                        "alpha": ALPHA, "min_seeds": MIN_SEEDS},
        "out": str(final),
        "files": {"table": "results.csv", "goals_per_block": "goals_per_block.csv",
                  "hand_paths": "hand_paths.json", "summary": "summary.json"},
    }
    for a, rs in by_agent.items():
        summary["results"][a]["agent_seeds"] = [r["agent_seed"] for r in rs]

    ordered = [r for a in agents for r in by_agent[a]]
    table = run_table("reach", KIND.version, ordered, lambda r: job_rows(r, protocol), protocol_options(protocol))
    write_table(table, out, format="csv")  # the long table, as becca sweep's
    atomic_write_text(out / "goals_per_block.csv", _goals_csv(ordered, protocol))
    paths = {a: {str(r["seed"]): r.get("paths", {}) for r in rs} for a, rs in by_agent.items()}
    atomic_write_text(out / "hand_paths.json", json.dumps(paths))
    if figures:
        fig_files = figs.reach_figures(summary, paths, protocol, out,
                                       goals={a: np.array([r["goals_per_block"] for r in rs]) for a, rs in by_agent.items()})
        summary["files"].update(fig_files)
    atomic_write_text(out / "summary.json", json.dumps(summary, indent=1) + "\n")
    warning = vs_ceiling.excess_text(excesses)
    if warning is not None:
        warnings.warn(warning, CeilingExceeded, stacklevel=2)
    return summary


class CeilingExceeded(UserWarning):
    """An agent's block exceeded the ceiling's on the same seed (``becca reach`` with the
    ``ceiling`` agent in the run; summary.json's ``ceiling_exceeded`` lists them)."""


def _longest_first(jobs: List[Job]) -> List[Job]:
    """The jobs in the order to start them: longest first (iterations x estimated cost per
    iteration), so the last jobs to start are short and no worker idles long at the end.
    Only the order of execution changes: a job's result depends on its agent and seed alone.
    Ties keep the given order."""
    return sorted(jobs, key=lambda j: j.protocol.iterations * (_WORLD_MS + _AGENT_MS.get(j.agent, 0.0)),
                  reverse=True)



def _claim_text(key: str, claim: dict) -> str:
    """One claim of one agent: its number, its statement in words, the verdict."""
    number = key.split("_")[0]
    statement = claim.get("statement") or CLAIMS.get(key, ("",))[0]
    if claim["holds"] is None:
        return f"    {number}. {statement}: not tested (n {claim['n']})"
    return f"    {number}. {statement}: {claim['verdict']} (p {claim['p']:.3g}, n {claim['n']})"


# Iterations of the paper's protocol (Sec. II.D: 10,000 + 5,000 + 5,000).
PAPER_ITERATIONS = sum(iterations for _, _, iterations in PAPER_EPOCHS)


def report(summary: dict) -> str:
    """A short plain-text account of a summary: goals per block, claims, timing."""
    protocol = summary["protocol"]
    epochs = ", ".join("{} {}".format(e["name"], e["iterations"]) for e in protocol["epochs"])
    lines = [f"becca reach: {len(summary['seeds'])} seed(s), {protocol['iterations']} iterations "
             f"({epochs}), block {protocol['block']}; {summary['wall_seconds']:.1f} s wall"]
    for agent, r in summary["results"].items():
        mean = r["goals_per_block_mean"]
        lines.append(f"\n{r['label']} ({agent}): {np.mean(r['seconds_per_seed']):.1f} s per seed")
        lines.append("  goals per block (mean): " + " ".join(f"{m:.3g}" for m in mean))
        lines.append("  epoch means: " + ", ".join(f"{k} {v:.1f}" for k, v in r["epoch_mean_goals_per_block"].items()))
        for name, field in (("claims", "claims"), ("claims vs ceiling", "claims_vs_ceiling")):
            claims = r.get(field)
            if claims is None:
                continue
            parts = {k: v for k, v in claims.items() if isinstance(v, dict)}
            if claims.get("evaluated") and all(v["holds"] is None for v in parts.values()):
                n = next(iter(parts.values()))["n"]
                lines.append(f"  {name}: none tested ({n} seed(s))")
            elif claims.get("evaluated"):
                what = ("the paper's statements about Fig. 4" if field == "claims" else
                        "the same, on each block divided by the ceiling's")
                lines.append(f"  {name} ({what}):")
                lines += [_claim_text(k, v) for k, v in parts.items()]
            else:
                lines.append(f"  {name}: not evaluated ({claims.get('reason')})")
        kept = r.get("kept_vs_ceiling")
        if kept and kept.get("changes"):
            lines.append("  kept at each change (vs ceiling, mean): " + ", ".join(
                f"{c['from']}->{c['to']} " + ("-" if c["kept_mean"] is None else f"{c['kept_mean']:.2f}")
                for c in kept["changes"]))
    untested = [a for a, r in summary["results"].items()
                if any(isinstance(v, dict) and v.get("holds") is None for v in r["claims"].values())]
    if protocol["iterations"] < PAPER_ITERATIONS:
        lines.append(f"\nToo short to show learning: this run has {protocol['iterations']:,} iterations, the "
                     f"paper's protocol {PAPER_ITERATIONS:,} (the default, --scale 1). Its numbers check that "
                     "the program runs; they are not the paper's experiment.")
    if untested:
        lines.append(f"\nNo claim verdicts for {', '.join(untested)}: a claim needs at least {MIN_SEEDS} seeds "
                     f"(a one-sided test over seeds; --seeds {MIN_SEEDS} or more, the default is 10). The claims, "
                     "the paper's statements about Fig. 4:")
        lines += [f"  {key.split('_')[0]}. {statement}" for key, (statement, _) in CLAIMS.items()]
    else:
        lines.append(f"\nClaim verdicts: one-sided paired t-tests over seeds at the {ALPHA:.0%} level "
                     "(p is the largest over a claim's parts; docs/results.md).")
    warning = vs_ceiling.excess_text(summary.get("ceiling_exceeded") or [])
    if warning is not None:
        lines.append("\n" + warning)
    lines.append(f"\nFiles in {summary.get('out', '.')}: " + ", ".join(summary["files"].values()))
    return "\n".join(lines)


# --------------------------------------------------------------------------------------------
# The sweep's kind "reach" (becca_cpp.results.kinds): one (agent, seed) job, one row per block


def sweep_job(config: dict, seed: int) -> List[dict]:
    """One (agent, seed) job of ``becca reach``: goals, memory and exploration per block."""
    options = config["options"]
    protocol = Protocol.named(options.get("protocol") or "paper", scale=options["scale"],
                              block=options.get("block"))
    job = Job(config["agent"], int(seed), protocol, engine_dir=None, record_paths=False,
              agent_options=agent_options(config))
    return job_rows(run_job(job), protocol)


def job_rows(record: dict, protocol: Protocol) -> List[dict]:
    """The rows of one job record (:func:`run_job`), one per block."""
    epochs = protocol.block_epochs()
    explored = record.get("explore_fraction_per_block") or [None] * protocol.n_blocks
    return [{"block": i + 1, "epoch": epochs[i], "first_iteration": i * protocol.block,
             "goals": int(goals), "memory": record["memory_per_block"][i], "explore_fraction": explored[i]}
            for i, goals in enumerate(record["goals_per_block"])]


def protocol_options(protocol: Protocol) -> Optional[dict]:
    """The kind's options that give ``protocol``, or None if no options do.

    ``{"scale": s}`` when ``Protocol.paper(scale=s) == protocol``, else ``{"scale": s, "block": b}``
    when ``Protocol.paper(scale=s, block=b)`` is it; ``s`` is read off the first epoch or the block.
    A protocol other than the paper's (``Protocol.named``) adds ``"protocol": its name`` (the
    paper's is the option's absence, so the paper's job keys stay as they were)."""
    name = protocol.name
    extra = {} if name == "paper" else {"protocol": name}
    first = protocol.epochs[0].iterations
    scales = (first / 10_000, protocol.block / 1000)
    for scale, block in [(s, None) for s in scales] + [(s, protocol.block) for s in scales]:
        try:
            if Protocol.named(name, scale=scale, block=block) == protocol:
                return {"scale": scale, **extra} if block is None else {"scale": scale, "block": block, **extra}
        except ValueError:
            pass
    return None


def check_config(config: dict) -> None:
    """Refuse bad agent parameters before a sweep runs (builds the agent once)."""
    make_agent(config["agent"], bc.ArmWorld(seed=0), 0, **dict(config["parameters"]))


def sweep_blocks(options) -> int:
    """The blocks one sweep job writes (one row each): the protocol's."""
    return Protocol.named(options.get("protocol") or "paper", scale=options["scale"],
                          block=options.get("block")).n_blocks


KIND = ExperimentKind(
    "reach", sweep_job, tuple(a for a in AGENTS if a not in RL_AGENTS),
    metrics=("goals", "memory", "explore_fraction"),
    # scale 1.0 and block 1000 * scale: the paper's protocol (Sec. II.D), as `becca reach`
    # protocol: absent = "paper"; "changes" (.protocols), as `becca reach --protocol`
    options={"scale": (1.0, positive_number), "block": (None, positive_int),
             "protocol": (None, one_of(*protocol_registry.protocol_names()))},
    check=check_config, blocks=sweep_blocks,
    description="the paper's reaching experiment (A1 / B / A2), one row per block")
