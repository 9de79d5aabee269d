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
with recording, with and without chains; ``slchain_view`` / ``sl_view``: ``preset="named_views"``,
recording windows over the coarse joint angles (``record_view="joints"``) with ``becca reach``'s
context projection, with and without chains (beyond the paper; the best measured). The agents
are entries of the registry :mod:`.agents` (experiment ``"goals"``).
"""

from __future__ import annotations

import csv
import io
import json
import platform
import time
from pathlib import Path
from typing import List, Optional, Sequence

import numpy as np

import becca_cpp as bc

from .. import figures as figs
from .._files import atomic_write_text
from .._optional import require_lab
from ..loop import run
from ..results.folders import staged_output_folder
from ..results.kinds import ExperimentKind, agent_options, one_of, positive_number
from ..results.pool import report_progress, run_jobs
from ..results.table import run_table, write_table
from . import agents as registry
from .agents import COARSE_VIEW, agent_names, episode_seed  # noqa: F401 (public names)
from .her_dqn import run_her_dqn_job
from .novel_goals import LEARNING, NOVEL_GOALS, PROGRESS_EVERY, GoalsJob, GoalsProtocol, goal_masks
from .statistics import ALPHA, MIN_SEEDS, kaplan_meier_median, sign_test

__all__ = ["AGENTS", "AGENT_LABELS", "NOVEL_GOALS", "GoalsProtocol", "GoalsJob", "goal_masks",
           "run_goals_job", "run_goals_experiment", "report"]

# The agents (labels, factories, seed streams) are entries of the registry (.agents,
# experiment "goals"); the names below are views of it. The *_view agents (beyond the paper)
# are Agent.for_world(preset="named_views"): they see the whole state, record windows of up to 5
# states over the coarse joint angles (record_view "joints") and use the context projection
# of `becca reach`'s slc agent; sl_view has chains turned off.
AGENTS = agent_names("goals")
AGENT_LABELS = {s.name: s.label for s in registry.agents("goals")}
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
    if registry.get("goals", job.agent).family == "rl":  # stable-baselines3 runs its own loop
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
    # the sign test (scipy), the figure (matplotlib), the bar (tqdm): the lab extra
    require_lab("becca goals", ("scipy",) + (("matplotlib",) if figures else ()) + (("tqdm",) if progress else ()))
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
    cap = protocol.goal_iterations
    summary = {
        "experiment": "goals", "command": command_line, "protocol": protocol.to_dict(),
        "seeds": [int(s) for s in seeds], "agents": agents, "workers": workers,
        "versions": {"becca_cpp": getattr(bc, "__version__", "unknown"), "numpy": np.__version__,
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
    ordered = [r for a in agents for r in by_agent[a]]
    table = run_table("goals", KIND.version, ordered, lambda r: job_rows(r, protocol), protocol_options(protocol))
    write_table(table, out, format="csv")  # the long table, as becca sweep's
    atomic_write_text(out / "novel_goals.csv", _csv(ordered, cap))
    if figures:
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


# --------------------------------------------------------------------------------------------
# The sweep's kind "goals" (becca_cpp.results.kinds): one (agent, seed) job, one row per goal


def sweep_job(config: dict, seed: int) -> List[dict]:
    """One (agent, seed) job of ``becca goals``; block k is the k-th novel goal's phase."""
    options = config["options"]
    protocol = GoalsProtocol.scaled(options["scale"], options["learning"])
    record = run_goals_job(GoalsJob(config["agent"], int(seed), protocol, agent_options=agent_options(config)))
    return job_rows(record, protocol)


def job_rows(record: dict, protocol: GoalsProtocol) -> List[dict]:
    """The rows of one job record (:func:`run_goals_job`), one per novel goal."""
    return [{"block": i + 1, "goal": g["goal"], "goal_kind": g["kind"], "goals": int(g["reaches"]),
             "goals_per_1000": g["goals_per_1000"],
             # never reached: censored at the phase length (a lower bound), flagged by reached_once
             "first_reach": g["first_reach"] if g["first_reach"] is not None else protocol.goal_iterations,
             "reached_once": g["first_reach"] is not None,
             "learning_reaches": record["learning_reaches"], "library_size": record["library_size"]}
            for i, g in enumerate(record["goals"])]


def protocol_options(protocol: GoalsProtocol) -> Optional[dict]:
    """The kind's options that give ``protocol`` (``GoalsProtocol.scaled``), or None."""
    for scale in (protocol.goal_iterations / 2000, protocol.learning_iterations / 5000):
        try:
            if GoalsProtocol.scaled(scale, protocol.learning) == protocol:
                return {"scale": scale, "learning": protocol.learning}
        except ValueError:
            pass
    return None


def check_config(config: dict) -> None:
    """Refuse bad agent parameters before a sweep runs (builds the agent once)."""
    make_agent(config["agent"], bc.ArmWorld(seed=0), 0, **dict(config["parameters"]))


def sweep_blocks(options) -> int:
    """The blocks one sweep job writes: one per novel goal."""
    return len(NOVEL_GOALS)


KIND = ExperimentKind(
    "goals", sweep_job, tuple(AGENTS),
    metrics=("goals", "goals_per_1000", "first_reach"),
    # scale 1.0: 5,000 learning iterations and 2,000 per goal, as `becca goals`
    options={"scale": (1.0, positive_number), "learning": ("reach", one_of(*LEARNING))},
    check=check_config, blocks=sweep_blocks,
    description="novel goals after a learning period, one row per novel goal")
