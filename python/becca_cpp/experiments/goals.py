"""Novel goals on the arm (``becca goals``): goals the agent was never rewarded for.

Protocol (one job = one agent, one seed; jobs run in parallel worker processes):

1. **Learning period**: ``learning_iterations`` movements on ArmWorld(seed), either the paper's
   reaching task (subtask A, the agent's goal the "hand within 4 cm" bit; ``learning="reach"``)
   or free motor babbling (``learning="babble"``: the same agent and goal, but its exploration
   forced to 1, so every command is a random one while it keeps learning).
2. **Novel goals**, one after the other, on the same agent instance (what it learned before
   and during the earlier goals is kept). For each goal: the world is reset (posture within
   5 deg of rest, docs/world.md), the agent's history is forgotten (``reset``) and its goal set;
   then up to ``goal_iterations`` movements. Whenever a state satisfies the goal the agent
   observes it once more (so it learns from reaching; that command is not issued), and the
   world and the agent's history are reset: an episode. Measured per goal: iterations to the
   first reach (None if never) and goals per 1000 iterations. A goal not reached within its phase is *censored* at
   ``goal_iterations``: novel_goals.csv says so in its ``censored`` column, and medians are
   Kaplan-Meier medians (:mod:`.statistics`), "more than goal_iterations" when half or more of
   the runs never reached the goal.

The novel goals (:data:`NOVEL_GOALS`) are masks over what the agent senses (Table I):

- ``joints``: a joint configuration, one ``shoulder_coarse`` bit and one ``elbow_coarse`` bit
  (10-degree bins). Never a goal before.
- ``hand``: the hand in a disc of the workspace. The hand position is not sensed, so the goal
  is the union (one mask each) of the coarse (shoulder, elbow) bin pairs whose bin centre puts
  the hand in the disc (forward kinematics of the arm's geometry). Never a goal before.
- ``target``: a target position never used (``world.set_task([target])``), the goal the usual
  "hand within 4 cm" bit. The *bit* was rewarded during learning (for subtask A's targets);
  the target position and the states around it are new.

Agents: ``default`` (``bc.Agent.for_world(ArmWorld(seed))``, the learned default preset, the
same agent as ``becca reach``'s ``default``), ``slchain`` (S-Learning with chained plans and continual recording), ``sl``
(S-Learning, paper-literal: no chains, no recording), ``random`` (exploration only),
``qlearning`` (tabular Q-learning, the table learned in the learning period kept, its reward
switched to the new goal), and ``slchain_coarse`` / ``sl_coarse``: S-Learning that sees only a
coarse view of the state (:data:`COARSE_VIEW`, Agent ``observation_mask``; beyond the paper),
with recording, with and without chains; ``slchain_view`` / ``sl_view``: ``preset="best"``,
recording windows over the coarse joint angles (``record_view="joints"``) with ``becca reach``'s
context projection, with and without chains (beyond the paper; the best measured). The agents
are entries of the registry :mod:`.agents` (experiment ``"goals"``).
"""

from __future__ import annotations

import csv
import io
import json
import math
import platform
import time
from dataclasses import dataclass
from pathlib import Path
from typing import List, Optional, Sequence

import numpy as np

from .._files import atomic_write_text
from ._jobs import report_progress, run_jobs
from . import agents as registry
from ._output import staged_output_folder
from .agents import COARSE_VIEW, agent_names, episode_seed  # noqa: F401 (public names)
from .statistics import ALPHA, MIN_SEEDS, kaplan_meier_median, sign_test

__all__ = ["AGENTS", "AGENT_LABELS", "NOVEL_GOALS", "GoalsProtocol", "GoalsJob", "goal_masks",
           "run_goals_job", "run_goals_experiment", "report"]

# The agents (labels, factories, seed streams) are entries of the registry (.agents,
# experiment "goals"); the names below are views of it. The *_view agents (beyond the paper)
# are Agent.for_world(preset="best"): they see the whole state, record windows of up to 5
# states over the coarse joint angles (record_view "joints") and use the context projection
# of `becca reach`'s slc agent; sl_view has chains turned off.
AGENTS = agent_names("goals")
AGENT_LABELS = {s.name: s.label for s in registry.agents("goals")}
LEARNING = ("reach", "babble")

# (name, kind, parameters). Joint angles in degrees (the centres of 10-degree coarse bins,
# away from rest (45, 90) deg by 30-60 deg of shoulder and/or elbow); hand discs (centre x, y,
# radius) and targets (x, y) in metres, body frame (docs/world.md), all inside the arm's reach
# and away from subtask A's targets (0, 0.15) and (0, 0.45).
NOVEL_GOALS = (
    ("joints_15_125", "joints", (15.0, 125.0)),
    ("joints_75_55", "joints", (75.0, 55.0)),
    ("joints_5_85", "joints", (5.0, 85.0)),
    ("hand_left", "hand", (-0.15, 0.30, 0.05)),
    ("hand_right", "hand", (0.25, 0.30, 0.05)),
    ("hand_far", "hand", (0.05, 0.55, 0.05)),
    ("target_left", "target", (-0.10, 0.30)),
    ("target_right", "target", (0.20, 0.25)),
)

# Seeds: the world of seed k is ArmWorld(seed=k); the agent's own seed and the episode resets
# of the goal phases are derived from k by the experiments' one rule (.agents.derive_seed), so
# every agent meets the same start postures.

# Iterations between two progress reports of a job (a report is a queue message to the parent).
PROGRESS_EVERY = 500


@dataclass(frozen=True)
class GoalsProtocol:
    """Lengths of the learning period and of each novel-goal phase (iterations), and the
    kind of learning period ("reach": subtask A; "babble": exploration forced to 1)."""

    learning_iterations: int = 5000   # the suggestion: long enough for slc to learn A
    goal_iterations: int = 2000       # per novel goal
    learning: str = "reach"

    def __post_init__(self):
        if self.learning_iterations < 0 or self.goal_iterations < 1:
            raise ValueError("learning_iterations must be >= 0 and goal_iterations >= 1")
        if self.learning not in LEARNING:
            raise ValueError(f"learning must be one of {', '.join(LEARNING)}, got {self.learning!r}")

    @classmethod
    def scaled(cls, scale: float = 1.0, learning: str = "reach") -> "GoalsProtocol":
        """The default protocol (5,000 learning iterations, 2,000 per goal) times ``scale``."""
        if not (scale > 0 and math.isfinite(scale)):
            raise ValueError(f"scale must be a positive number, got {scale}")
        return cls(max(0, round(5000 * scale)), max(1, round(2000 * scale)), learning)

    def to_dict(self) -> dict:
        """The protocol and the novel goals as a JSON-ready dict."""
        return {"learning_iterations": self.learning_iterations, "goal_iterations": self.goal_iterations,
                "learning": self.learning, "novel_goals": [list(g[:2]) + [list(g[2])] for g in NOVEL_GOALS]}


@dataclass(frozen=True)
class GoalsJob:
    """One agent and one seed through the whole protocol (picklable, for worker processes)."""

    agent: str
    seed: int
    protocol: GoalsProtocol
    agent_options: tuple = ()  # (name, value) pairs for make_agent's overrides (becca sweep)


def goal_masks(world, kind: str, parameters) -> np.ndarray:
    """The goal masks (n_masks, n_bits) of a novel goal on ``world`` (see the module docstring)."""
    from becca_cpp.arm import arm_kinematics

    shoulder, elbow = world.group("shoulder_coarse"), world.group("elbow_coarse")
    edges = {g["name"]: np.asarray(g["edges"], dtype=float) for g in world.layout()}
    s_edges, e_edges = edges["shoulder_coarse"], edges["elbow_coarse"]
    s_centres, e_centres = (s_edges[:-1] + s_edges[1:]) / 2, (e_edges[:-1] + e_edges[1:]) / 2

    def pair(i, j):
        mask = np.zeros(world.n_bits, dtype=bool)
        mask[shoulder.start + i] = True
        mask[elbow.start + j] = True
        return mask

    if kind == "joints":
        # The layout's edges are in rad (docs/world.md); np.digitize picks the bin holding the angle.
        i = int(np.clip(np.digitize(math.radians(parameters[0]), s_edges) - 1, 0, len(s_centres) - 1))
        j = int(np.clip(np.digitize(math.radians(parameters[1]), e_edges) - 1, 0, len(e_centres) - 1))
        return pair(i, j)[np.newaxis, :]
    if kind == "hand":
        x, y, radius = parameters
        kin = arm_kinematics(world)
        s_grid, e_grid = np.meshgrid(s_centres, e_centres, indexing="ij")
        hand = kin.hand(s_grid, e_grid)
        inside = np.argwhere(np.hypot(hand[0] - x, hand[1] - y) <= radius)
        if not len(inside):
            raise ValueError(f"hand region ({x}, {y}, r {radius}) holds no coarse joint bin centre")
        return np.array([pair(int(i), int(j)) for i, j in inside])
    if kind == "target":
        return np.asarray(world.goal_mask(), dtype=bool)[np.newaxis, :]
    raise ValueError(f"unknown goal kind {kind!r}")


def make_agent(name: str, world, seed: int, **overrides):
    """The controller for agent ``name`` and a dict of its parameters; ``overrides`` are keyword
    arguments of its constructor replacing the defaults (``becca sweep`` tunes through them)."""
    return registry.make_agent("goals", name, world, seed, **overrides)


def _set_goal(agent, goal) -> None:
    """Give a controller a new goal (bc.Goal); the random agent has none."""
    if hasattr(agent, "goal"):
        agent.goal = goal


def _exploration_owner(agent):
    """The object whose ``exploration`` schedule drives the agent's random commands, or None:
    the S-Learning Agent's Planner, a baseline itself (QLearningAgent.exploration)."""
    owner = getattr(agent, "planner", agent)
    return owner if hasattr(owner, "exploration") else None


def _set_babbling(agent, on: bool, saved=None):
    """Force exploration to 1 (babbling) or restore it; returns what to restore."""
    import becca_cpp as bc
    owner = _exploration_owner(agent)
    if owner is None:
        return None
    if on:
        saved = owner.exploration
        owner.exploration = bc.ExplorationSchedule.constant(1.0)
        return saved
    owner.exploration = saved
    return None


def _run(world, agent, iterations: int, state, key, on_step=None):
    """``bc.run`` for ``iterations`` from ``state`` (never resetting), in pieces of at most
    PROGRESS_EVERY iterations so the job reports its progress; stops early where ``on_step``
    returns True. Returns (records, the last state)."""
    from becca_cpp.loop import run

    records, done = [], 0
    while done < iterations:
        n = min(PROGRESS_EVERY - done % PROGRESS_EVERY, iterations - done)
        record = run(world, agent, n, reset=False, state=state, on_step=on_step)
        records.append(record)
        state = record.final_state
        done += len(record)
        report_progress(key, len(record))
        if len(record) < n:
            break
    return records, state


def _goal_phase(world, agent, goal, state, iterations: int, reset_seed, key):
    """One novel goal's phase: up to ``iterations`` movements with ``bc.run``. Whenever a state
    satisfies ``goal`` the agent observes it once more (it learns from reaching; that command is
    not issued) and the world (``reset_seed(episode)``, episodes counted from 1) and the agent's
    history are reset. Returns (iteration of the first reach or None, number of reaches)."""
    first, reaches, done = None, 0, 0
    stop = lambda t, state, command: goal.satisfied(state)  # noqa: E731
    while done < iterations:
        records, state = _run(world, agent, iterations - done, state, key, on_step=stop)
        done += sum(len(r) for r in records)
        if not goal.satisfied(state):
            break  # the phase ended without another reach
        reaches += 1
        first = done if first is None else first
        agent.step(state)  # observe the goal state (learning); the command is not issued
        state = world.reset(seed=reset_seed(reaches))
        agent.reset()
    return first, reaches


def run_goals_job(job: GoalsJob) -> dict:
    """One agent, one seed: the learning period, then every novel goal; returns the record."""
    import becca_cpp as bc

    if registry.get("goals", job.agent).family == "rl":  # stable-baselines3 runs its own loop
        from .her_dqn import run_her_dqn_job
        return run_her_dqn_job(job)

    started = time.perf_counter()
    protocol = job.protocol
    world = bc.ArmWorld(seed=job.seed)
    world.set_task(bc.SUBTASK_A)
    state = world.reset(seed=job.seed)
    agent_seed = registry.agent_seed("goals", job.agent, job.seed)
    agent, parameters = make_agent(job.agent, world, agent_seed, **dict(job.agent_options))

    saved = _set_babbling(agent, True) if protocol.learning == "babble" else None
    key = (job.agent, job.seed)
    records, state = _run(world, agent, protocol.learning_iterations, state, key)
    learned_reaches = int(sum(int(r.reached.sum()) for r in records))
    if protocol.learning == "babble":
        _set_babbling(agent, False, saved)
    learning_seconds = time.perf_counter() - started

    goals = []
    for index, (name, kind, parameters_) in enumerate(NOVEL_GOALS):
        world.set_task([parameters_] if kind == "target" else bc.SUBTASK_A)
        goal = bc.Goal(goal_masks(world, kind, parameters_))
        _set_goal(agent, goal)
        state = world.reset(seed=episode_seed(job.seed, index, 0))
        agent.reset()
        chains_before = getattr(getattr(agent, "planner", None), "chains_started", 0)
        first, reaches = _goal_phase(world, agent, goal, state, protocol.goal_iterations,
                                     lambda episode: episode_seed(job.seed, index, episode), key)
        goals.append({"goal": name, "kind": kind, "masks": int(goal.masks.shape[0]),
                      "first_reach": first, "reaches": reaches,
                      "goals_per_1000": round(reaches * 1000.0 / protocol.goal_iterations, 3),
                      "chains_started": getattr(getattr(agent, "planner", None), "chains_started", 0) - chains_before})
    engine = getattr(agent, "engine", None)
    return {"agent": job.agent, "seed": job.seed, "agent_seed": agent_seed, "parameters": parameters,
            "learning_reaches": learned_reaches, "goals": goals,
            "library_size": len(engine.library) if engine is not None else None,
            "recorded": getattr(engine, "recorded", None) if engine is not None else None,
            "learning_seconds": round(learning_seconds, 3),
            "seconds": round(time.perf_counter() - started, 3)}


# Agent-side milliseconds per step, one seed of the default protocol (AgentSpec.cost_ms;
# docs/benchmarks.md, "Scheduling"; measured on a loaded machine, so only their ratios
# matter): _run starts the costliest agents first. Every job steps the same ArmWorld about as often.
_AGENT_MS = {s.name: s.cost_ms for s in registry.agents("goals")}


def _longest_first(jobs: List[GoalsJob]) -> List[GoalsJob]:
    """The jobs in the order to start them: longest first, so the last to start are short and
    no worker idles long at the end. A job's result depends on its agent and seed alone, so
    only the order of execution changes. Ties keep the given order."""
    return sorted(jobs, key=lambda j: _AGENT_MS.get(j.agent, 0.0), reverse=True)



def _first_reach_times(rows: Sequence[dict], cap: int):
    """(times, censored) of goal runs: a never-reached goal is censored at ``cap``."""
    times = [cap if g["first_reach"] is None else g["first_reach"] for g in rows]
    return times, [g["first_reach"] is None for g in rows]


def _median_first(rows: Sequence[dict], cap: int) -> Optional[float]:
    """Kaplan-Meier median iterations to the first reach; None: more than ``cap``."""
    return kaplan_meier_median(*_first_reach_times(rows, cap))


def _summary(records: List[dict], protocol: GoalsProtocol) -> dict:
    cap = protocol.goal_iterations
    runs = [g for r in records for g in r["goals"]]
    per_goal = {}
    for name, _, _ in NOVEL_GOALS:
        rows = [g for g in runs if g["goal"] == name]
        per_goal[name] = {
            "first_reach": [g["first_reach"] for g in rows],
            "median_first_reach": _median_first(rows, cap),
            "never_reached": int(sum(g["first_reach"] is None for g in rows)),
            "mean_goals_per_1000": round(float(np.mean([g["goals_per_1000"] for g in rows])), 3)}
    return {"label": AGENT_LABELS[records[0]["agent"]], "seeds": [r["seed"] for r in records],
            "parameters": records[0]["parameters"],
            "median_first_reach": _median_first(runs, cap),
            "never_reached": int(sum(g["first_reach"] is None for g in runs)), "goal_runs": len(runs),
            "mean_goals_per_1000": round(float(np.mean([g["goals_per_1000"] for g in runs])), 3),
            "learning_reaches": [r["learning_reaches"] for r in records],
            "library_size": [r["library_size"] for r in records],
            "recorded": [r["recorded"] for r in records],
            "chains_started": int(sum(g["chains_started"] for g in runs)),
            "per_goal": per_goal, "seconds_per_seed": [r["seconds"] for r in records]}


def faster_than(records: Sequence[dict], reference: Sequence[dict], cap: int) -> dict:
    """Paired comparison of first-reach times against a reference agent on the same seeds.

    A pair is one (seed, goal): the same world, goal and start postures. The agent wins a
    pair when it reaches the goal first (sooner, or the reference never does), loses in the
    reverse case, and ties on equal times or when neither reaches it. The order of a pair is
    known even under censoring, so a one-sided sign test is exact here
    (:func:`.statistics.sign_test`); a rank test would need the censored times' sizes."""
    mine = {(r["seed"], g["goal"]): g["first_reach"] for r in records for g in r["goals"]}
    theirs = {(r["seed"], g["goal"]): g["first_reach"] for r in reference for g in r["goals"]}
    wins = losses = ties = 0
    for key in sorted(set(mine) & set(theirs)):
        a = cap + 1 if mine[key] is None else mine[key]      # never reached: after the cap
        b = cap + 1 if theirs[key] is None else theirs[key]
        wins += a < b
        losses += a > b
        ties += a == b
    entry = sign_test(wins, losses)
    entry["ties"] = int(ties)
    entry["pairs"] = int(wins + losses + ties)
    return entry


def _csv(records: Sequence[dict], cap: int) -> str:
    """novel_goals.csv: one row per (agent, seed, goal). ``first_reach`` is the iteration of
    the first reach, or ``cap`` with ``censored`` 1 when the goal was never reached within its
    ``cap`` iterations (then the true time is more than ``cap``)."""
    out = io.StringIO()
    writer = csv.writer(out, lineterminator="\n")
    writer.writerow(["agent", "seed", "goal", "kind", "masks", "first_reach", "censored", "goal_iterations",
                     "reaches", "goals_per_1000", "chains_started"])
    for r in records:
        for g in r["goals"]:
            censored = g["first_reach"] is None
            writer.writerow([r["agent"], r["seed"], g["goal"], g["kind"], g["masks"],
                             cap if censored else g["first_reach"], int(censored), cap, g["reaches"],
                             g["goals_per_1000"], g["chains_started"]])
    return out.getvalue()


def run_goals_experiment(agents: Sequence[str], seeds: Sequence[int], out, protocol: GoalsProtocol,
                         workers: int = 1, figures: bool = True,
                         command_line: Optional[List[str]] = None, progress: bool = False,
                         force: bool = False) -> dict:
    """Runs every (agent, seed) job and writes results.csv (the long table of ``becca sweep``,
    one row per agent, seed and novel goal), novel_goals.csv (a view of it), summary.json and
    the figure.

    ``out`` is handled as in :func:`.reach.run_experiment`: missing or empty (with ``force``
    an earlier becca output, replaced), written under a hidden name and renamed at the end.
    ``progress`` shows a tqdm bar (iterations of all jobs, with an ETA) on stderr."""
    for a in agents:
        if a not in AGENTS:
            raise ValueError(f"unknown agent {a!r}; choose from {', '.join(AGENTS)}")
    if workers < 1:
        raise ValueError(f"workers must be >= 1, got {workers}")
    final = Path(out)
    with staged_output_folder(final, force=force) as staging:
        return _run_goals_experiment(agents, seeds, staging, final, protocol, workers, figures,
                                     command_line, progress)


def _run_goals_experiment(agents, seeds, out: Path, final: Path, protocol: GoalsProtocol, workers: int,
                          figures: bool, command_line, progress: bool) -> dict:
    agents = [a for a in AGENTS if a in agents]
    jobs = [GoalsJob(a, int(s), protocol) for a in agents for s in seeds]
    per_job = protocol.learning_iterations + len(NOVEL_GOALS) * protocol.goal_iterations
    started = time.perf_counter()
    records = run_jobs(run_goals_job, _longest_first(jobs), workers, per_job * len(jobs), "becca goals", progress)
    by_agent = {a: sorted((r for r in records if r["agent"] == a), key=lambda r: r["seed"]) for a in agents}
    import becca_cpp
    cap = protocol.goal_iterations
    summary = {
        "experiment": "goals", "command": command_line, "protocol": protocol.to_dict(),
        "seeds": [int(s) for s in seeds], "agents": agents, "workers": workers,
        "versions": {"becca_cpp": getattr(becca_cpp, "__version__", "unknown"), "numpy": np.__version__,
                     "python": platform.python_version()},
        "wall_seconds": round(time.perf_counter() - started, 2),
        "censoring": f"a goal not reached within its {cap} iterations is censored at {cap} (novel_goals.csv: "
                     "censored = 1, first_reach = the cap); medians are Kaplan-Meier medians, null when half or "
                     f"more of the runs are censored (the median is then more than {cap})",
        "test": {"faster_than_random": "one-sided sign test over paired (seed, goal) runs: the agent reaches "
                                       "the goal first vs random does; ties (equal, or neither reaches) left out",
                 "alpha": ALPHA, "min_pairs": MIN_SEEDS},
        "results": {a: _summary(rs, protocol) for a, rs in by_agent.items()},
        "out": str(final), "files": {"table": "results.csv", "goals": "novel_goals.csv", "summary": "summary.json"},
    }
    results = summary["results"]
    if "random" in results:
        for a in agents:
            if a == "random":
                continue
            mine, theirs = results[a]["median_first_reach"], results["random"]["median_first_reach"]
            results[a]["random_over_agent_median_first_reach"] = (
                round(theirs / mine, 3) if mine and theirs else None)
            results[a]["faster_than_random"] = faster_than(by_agent[a], by_agent["random"], cap)
    from ..sweep.runner import run_table, write_table
    ordered = [r for a in agents for r in by_agent[a]]
    write_table(run_table("goals", ordered, protocol), out, format="csv")  # the long table, as becca sweep's
    atomic_write_text(out / "novel_goals.csv", _csv(ordered, cap))
    if figures:
        from becca_cpp import figures as figs
        figs.plot_novel_goals(summary, out / "fig_novel_goals.png")
        summary["files"]["figure"] = "fig_novel_goals.png"
    atomic_write_text(out / "summary.json", json.dumps(summary, indent=1) + "\n")
    return summary


def _median_text(median: Optional[float], cap: int) -> str:
    return f"> {cap}" if median is None else f"{median:g}"


def report(summary: dict) -> str:
    """A short plain-text account of a ``becca goals`` summary."""
    p = summary["protocol"]
    cap = p["goal_iterations"]
    lines = [f"becca goals: {len(summary['seeds'])} seed(s), learning {p['learning_iterations']} iterations "
             f"({p['learning']}), {len(p['novel_goals'])} novel goals x up to {cap} iterations; "
             f"{summary['wall_seconds']:.1f} s wall"]
    for agent, r in summary["results"].items():
        ratio = r.get("random_over_agent_median_first_reach")
        line = (f"  {r['label']} ({agent}): median iterations to first reach "
                f"{_median_text(r['median_first_reach'], cap)} (Kaplan-Meier; {r['never_reached']}/{r['goal_runs']} "
                f"never reached, censored at {cap}), {r['mean_goals_per_1000']:.1f} goals per 1000 iterations"
                + (f", random/this = {ratio}" if ratio else ""))
        test = r.get("faster_than_random")
        if test is not None:
            line += (f"; faster than random in {test['wins']}/{test['pairs']} paired runs ("
                     + (f"not tested: {test['n']} untied pairs" if test["holds"] is None
                        else f"sign test p {test['p']:.3g}: {test['verdict']}") + ")")
        lines.append(line)
    lines.append(f"Files in {summary['out']}: " + ", ".join(summary["files"].values()))
    return "\n".join(lines)
