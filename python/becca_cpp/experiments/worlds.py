"""The worlds suite: the default agent against tabular Q-learning (docs/results.md, "The worlds suite").

    python -m becca_cpp.experiments.worlds --seeds 10-19                 # final table
    python -m becca_cpp.experiments.worlds --seeds 0-4 --agents default,qlearning --worlds grid,corridor

Protocol (fixed before any tuning run; docs/results.md): every world of
:data:`becca_cpp.worlds.SUITE` for its budget (10^4 steps for the grids and toy-text tasks,
3 * 10^4 for the classic-control tasks), one reset at the start, episodes back to back. The
metric is the mean reward per step: goal reaches (``world.info["reached"]``) divided by the
budget. Every agent meets the same world seeds; its own seed is derived from the world seed and
its name (with ``--paired NAME``, from NAME's: every agent then draws the random numbers NAME
would, so two variants of one agent differ by their parameters only). The selection criterion:
the geometric mean over the suite's worlds of ``(R_agent + 1/T) / (R_qlearning + 1/T)``
(``T`` the budget: one reach per run, so a world where both score nothing counts 1), ties
broken by the number of worlds won (R_agent > R_qlearning).
The held-out world (:data:`becca_cpp.worlds.HELD_OUT`) is run and reported apart.

Agents (:data:`AGENTS`): ``default`` (``bc.Agent.for_world(world)``, nothing else), ``paper``
(``preset="paper"``), ``qlearning`` (:class:`becca_cpp.baselines.QLearningAgent` on the same
bits, goal and action set), ``random``, and the tuning variants of :data:`.agents.VARIANTS` (each
``bc.Agent.for_world(world, preset="paper", **params)``).
"""

from __future__ import annotations

import argparse
import json
import math
import sys
import time
from typing import Any, Dict, List, Optional, Sequence

import numpy as np

import becca_cpp as bc

from .. import worlds
from ..results.pool import run_jobs
from . import agents as registry
from . import goals as arm_goals
from .agents import VARIANTS, episode_seed

__all__ = ["AGENTS", "VARIANTS", "make_agent", "run_one", "run_suite", "criterion", "table", "run_arm",
           "run_arm_protocol", "arm_table", "run_novel", "run_novel_goals", "novel_table", "main"]

AGENTS = ("default", "paper", "qlearning", "random") + tuple(VARIANTS)  # the registry's "worlds" entries


def agent_seed(seed: int, agent: str) -> int:
    """The agent's own seed: from the world seed and the agent's name (.agents.name_stream)."""
    return registry.agent_seed("worlds", agent, seed)


def make_agent(name: str, world, seed: int):
    """The controller ``name`` for ``world`` with its own seed ``seed``."""
    return registry.make_agent("worlds", name, world, seed)[0]


def _seeded_as(job, index: int, agent_name: str) -> str:
    """The name whose agent seed a job uses: its element ``index`` if given (``--paired``), else
    the agent's own name."""
    return job[index] if len(job) > index and job[index] is not None else agent_name


def run_one(job) -> dict:
    """One agent on one world for its budget: ``job`` = (world, agent, seed, budget or None[,
    seeded_as]); ``seeded_as`` (default: the agent's name) is the name whose agent seed it uses."""
    world_name, agent_name, seed, budget = job[:4]
    seeded_as = _seeded_as(job, 4, agent_name)
    case = worlds.CASES[world_name]
    steps = int(budget or case.budget)
    world = case.make(seed)
    agent = make_agent(agent_name, world, agent_seed(seed, seeded_as))
    state = world.reset(seed=seed)
    reset = getattr(agent, "reset", None)
    if callable(reset):
        reset()
    reached = 0
    times = np.empty(steps)
    cpu = np.empty(steps)
    started = time.perf_counter()
    clock, cpu_clock = time.perf_counter, time.thread_time
    for t in range(steps):
        t0, c0 = clock(), cpu_clock()
        command = agent.step(state)
        cpu[t] = cpu_clock() - c0
        times[t] = clock() - t0
        state = world.step(command)
        reached += bool(world.info.get("reached", False))
    seconds = time.perf_counter() - started
    close = getattr(world, "close", None)
    if callable(close):
        close()
    engine = getattr(agent, "engine", None)
    return {"world": world_name, "agent": agent_name, "seed": int(seed), "seeded_as": seeded_as, "steps": steps,
            "reached": int(reached),
            "reward_per_step": reached / steps, "seconds": seconds,
            "step_us_median": float(np.median(times) * 1e6), "step_us_p99": float(np.percentile(times, 99) * 1e6),
            "cpu_us_median": float(np.median(cpu) * 1e6), "cpu_us_p99": float(np.percentile(cpu, 99) * 1e6),
            "library": int(len(engine.library)) if engine is not None else None}


def _check_paired(paired: Optional[str]) -> None:
    """ValueError unless ``paired`` is None or the name of an agent of this experiment."""
    if paired is not None:
        registry.get("worlds", paired)  # ValueError naming the agents for an unknown name


def run_suite(world_names: Sequence[str], agents: Sequence[str], seeds: Sequence[int], workers: int = 2,
              budget: Optional[int] = None, progress: bool = True, paired: Optional[str] = None) -> List[dict]:
    """Every (world, agent, seed) job, over ``workers`` processes (niced). With ``paired`` (an
    agent's name) every agent uses that agent's seed instead of its own."""
    _check_paired(paired)
    jobs = [(w, a, int(s), budget, paired) for w in world_names for a in agents for s in seeds]
    # Longest first, so the two workers finish together.
    jobs.sort(key=lambda j: -(j[3] or worlds.CASES[j[0]].budget))
    return _run_jobs(run_one, jobs, workers, progress,
                     lambda r: f"{r['world']} {r['agent']} {r['seed']}: {r['reward_per_step']:.4f} "
                               f"({r['seconds']:.1f} s)")


def _run_jobs(function, jobs, workers: int, progress: bool, line=None) -> List[dict]:
    """The experiments' job runner (._jobs.run_jobs) in niced workers; ``line(record)`` is
    printed to stderr for every finished job when ``progress``."""
    return run_jobs(function, jobs, max(1, workers), len(jobs), "worlds", progress=False, nice=10,
                    on_result=(lambda r: print("  " + line(r), file=sys.stderr)) if progress and line else None)


# The paper's protocol on the arm (becca reach): 10,000 iterations of subtask A, 5,000 of B,
# 5,000 of A again, the agent never reset; goals counted per 1000-iteration block.
ARM_EPOCHS = (("A1", "A", 10_000), ("B", "B", 5_000), ("A2", "A", 5_000))
ARM_BLOCK = 1000


def run_arm(job) -> dict:
    """One agent through the arm protocol on :class:`becca_cpp.worlds.BitsOnlyArm`:
    ``job`` = (agent, seed, scale[, seeded_as]), ``seeded_as`` as in :func:`run_one`. Returns
    goals per block and the step times."""
    agent_name, seed, scale = job[:3]
    seeded_as = _seeded_as(job, 3, agent_name)
    world = worlds.BitsOnlyArm(seed=seed)
    world.set_task(bc.SUBTASK_A)
    state = world.reset(seed=seed)
    agent = make_agent(agent_name, world, agent_seed(seed, seeded_as))
    block = max(1, int(round(ARM_BLOCK * scale)))
    goals: List[int] = []
    times: Any = []  # lists of seconds, then their arrays
    cpu: Any = []
    clock, cpu_clock = time.perf_counter, time.thread_time
    started = clock()
    for _, task, iterations in ARM_EPOCHS:
        world.set_task(bc.SUBTASK_A if task == "A" else bc.SUBTASK_B)
        for _ in range(int(round(iterations * scale)) // block):
            count = 0
            for _ in range(block):
                t0, c0 = clock(), cpu_clock()
                command = agent.step(state)
                cpu.append(cpu_clock() - c0)
                times.append(clock() - t0)
                state = world.step(command)
                count += world.info["reached"]
            goals.append(int(count))
    times, cpu = np.asarray(times), np.asarray(cpu)
    engine = getattr(agent, "engine", None)
    return {"world": "arm", "agent": agent_name, "seed": int(seed), "seeded_as": seeded_as, "goals_per_block": goals,
            "seconds": clock() - started, "step_us_median": float(np.median(times) * 1e6),
            "step_us_p99": float(np.percentile(times, 99) * 1e6),
            "cpu_us_median": float(np.median(cpu) * 1e6), "cpu_us_p99": float(np.percentile(cpu, 99) * 1e6),
            "library": int(len(engine.library)) if engine is not None else None}


def run_arm_protocol(agents: Sequence[str], seeds: Sequence[int], workers: int = 2, scale: float = 1.0,
                     progress: bool = True, paired: Optional[str] = None) -> List[dict]:
    """The arm protocol for every (agent, seed), over ``workers`` processes; ``paired`` as in
    :func:`run_suite`."""
    _check_paired(paired)
    jobs = [(a, int(s), scale, paired) for a in agents for s in seeds]
    return _run_jobs(run_arm, jobs, workers, progress,
                     lambda r: f"arm {r['agent']} {r['seed']}: {r['goals_per_block']} mean "
                               f"{np.mean(r['goals_per_block']):.1f} ({r['seconds']:.0f} s)")


def arm_table(records: List[dict], agents: Sequence[str]) -> str:
    """Markdown: mean goals per block over seeds, A1 / B / A2 means, the 20-block mean, the
    lowest block of the seed means."""
    lines = ["| agent | seeds | A1 | B | A2 | mean of blocks | lowest block (seed mean) | first B block | "
             "median step CPU (us) | p99 step CPU (us) |", "|---|---|---|---|---|---|---|---|---|---|"]
    for a in agents:
        rs = [r for r in records if r["agent"] == a]
        if not rs:
            continue
        g = np.array([r["goals_per_block"] for r in rs], dtype=float)  # seeds x blocks
        m = g.mean(axis=0)
        n1 = len(m) * 10 // 20
        n2 = n1 + len(m) * 5 // 20
        lines.append(f"| {a} | {len(rs)} | {m[:n1].mean():.1f} | {m[n1:n2].mean():.1f} | {m[n2:].mean():.1f} | "
                     f"{m.mean():.1f} | {m.min():.1f} | {m[n1]:.1f} | "
                     f"{np.median([r.get('cpu_us_median', np.nan) for r in rs]):.0f} | "
                     f"{np.median([r.get('cpu_us_p99', np.nan) for r in rs]):.0f} |")
    return "\n".join(lines)


# Novel goals (issue 13, goal 2): after a learning period on the world's own goal, goals
# never rewarded before, one after the other on the same agent; per goal, the iterations to
# the first reach (a goal never reached counts as the phase length, a lower bound).
NOVEL_LEARNING = 5000
NOVEL_PHASE = 2000


def _novel_setup(world_name: str, seed: int):
    """(world, goal masks by name) for a novel-goals run."""
    world: Any
    if world_name == "corridor20":
        world = worlds.Corridor(20, seed=seed)
        return world, {f"cell_{c}": world.cell_mask(0, c)[np.newaxis] for c in (7, 13, 17)}
    if world_name == "grid":
        world = worlds.GridWorld(5, 5, seed=seed)
        return world, {f"cell_{r}_{c}": world.cell_mask(r, c)[np.newaxis] for r, c in ((0, 4), (4, 0), (2, 2), (1, 3))}
    if world_name == "arm":
        world = worlds.BitsOnlyArm(seed=seed)
        full = bc.ArmWorld(seed=seed)  # the experimenter's side: masks from the layout
        masks = {}
        for name, kind, parameters in arm_goals.NOVEL_GOALS:
            if kind == "target":
                continue  # a target never used changes the world's task, not a mask of the state
            masks[name] = arm_goals.goal_masks(full, kind, parameters)
        return world, masks
    raise ValueError(f"unknown novel-goals world {world_name!r}; choose from corridor20, grid, arm")


def novel_agent_seed(seed: int, agent: str, repeat: int = 0) -> int:
    """The own seed of ``agent`` (the name an agent is seeded as) in repeat ``repeat`` of a
    novel-goals run on world seed ``seed``: :func:`agent_seed` for repeat 0 (so one repeat is
    the run as it always was), else derived from the world seed, the agent's seed stream and the
    repeat."""
    if repeat == 0:
        return agent_seed(seed, agent)
    return registry.derive_seed(seed, registry.get("worlds", agent).seed_stream, repeat)


def run_novel(job) -> dict:
    """``job`` = (world name, agent, seed[, repeat[, seeded_as]]): the learning period, then
    every novel goal. The world (its seeds, its resets) is the same in every repeat; the agent's
    own seed is :func:`novel_agent_seed` of ``seeded_as`` (as in :func:`run_one`)."""
    world_name, agent_name, seed = job[:3]
    repeat = int(job[3]) if len(job) > 3 else 0
    seeded_as = _seeded_as(job, 4, agent_name)
    world, goal_masks = _novel_setup(world_name, seed)
    if world_name == "arm":
        world.set_task(bc.SUBTASK_A)
    state = world.reset(seed=seed)
    agent = make_agent(agent_name, world, novel_agent_seed(seed, seeded_as, repeat))
    for _ in range(NOVEL_LEARNING):
        state = world.step(agent.step(state))
    out = []
    for index, (name, masks) in enumerate(goal_masks.items()):
        goal = bc.Goal(masks)
        if hasattr(agent, "engine"):
            agent.goal = goal
        episode = 0
        state = world.reset(seed=episode_seed(seed, index, episode))
        if hasattr(agent, "reset"):
            agent.reset()
        first, reaches = None, 0
        for t in range(1, NOVEL_PHASE + 1):
            state = world.step(agent.step(state))
            if goal.satisfied(state):
                reaches += 1
                first = t if first is None else first
                agent.step(state)  # observe the goal state; the command is not issued
                episode += 1
                state = world.reset(seed=episode_seed(seed, index, episode))
                if hasattr(agent, "reset"):
                    agent.reset()
        out.append({"goal": name, "first_reach": first, "reaches": reaches})
    return {"world": world_name, "agent": agent_name, "seed": int(seed), "repeat": repeat, "seeded_as": seeded_as,
            "goals": out}


def run_novel_goals(world_names: Sequence[str], agents: Sequence[str], seeds: Sequence[int],
                    workers: int = 2, repeats: int = 1, paired: Optional[str] = None) -> List[dict]:
    """Every (world, agent, seed, repeat) novel-goals job, over ``workers`` processes. With
    ``repeats`` > 1 every agent meets the same worlds with ``repeats`` seeds of its own, so
    agents are compared on the same worlds over several draws of their own randomness;
    ``paired`` as in :func:`run_suite`."""
    if not isinstance(repeats, int) or isinstance(repeats, bool) or repeats < 1:
        raise ValueError(f"repeats: expected an int >= 1, got {repeats!r}")
    _check_paired(paired)
    jobs = [(w, a, int(s), k, paired) for w in world_names for a in agents for s in seeds for k in range(repeats)]
    return _run_jobs(run_novel, jobs, workers, False)


def novel_table(records: List[dict], agents: Sequence[str], world_names: Sequence[str]) -> str:
    """Markdown: median first reach per world and agent, never reached, ratio random / agent."""
    lines = ["| world | agent | goals x runs | median first reach | never reached | goals per 1000 | "
             "random / agent median |", "|---|---|---|---|---|---|---|"]
    for w in world_names:
        medians = {}
        for a in agents:
            firsts = [g["first_reach"] if g["first_reach"] is not None else NOVEL_PHASE
                      for r in records if r["world"] == w and r["agent"] == a for g in r["goals"]]
            if firsts:
                medians[a] = float(np.median(firsts))
        for a in agents:
            rs = [g for r in records if r["world"] == w and r["agent"] == a for g in r["goals"]]
            if not rs:
                continue
            never = sum(g["first_reach"] is None for g in rs)
            rate = 1000.0 * np.mean([g["reaches"] for g in rs]) / NOVEL_PHASE
            ratio = medians.get("random", float("nan")) / medians[a] if medians[a] > 0 else float("inf")
            lines.append(f"| {w} | {a} | {len(rs)} | {medians[a]:.1f} | {never} | {rate:.1f} | {ratio:.1f} |")
    return "\n".join(lines)


def _means(records: List[dict]) -> Dict[str, Dict[str, float]]:
    by: Dict[str, Dict[str, List[float]]] = {}
    for r in records:
        by.setdefault(r["world"], {}).setdefault(r["agent"], []).append(r["reward_per_step"])
    return {w: {a: float(np.mean(v)) for a, v in d.items()} for w, d in by.items()}


def criterion(records: List[dict], agent: str, reference: str = "qlearning",
              world_names: Optional[Sequence[str]] = None) -> dict:
    """The selection criterion: geometric mean over worlds of (R + 1/T) / (R_ref + 1/T), and wins."""
    means = _means(records)
    names = [w for w in (world_names or means) if agent in means.get(w, {}) and reference in means.get(w, {})]
    logs, wins, losses = [], 0, 0
    for w in names:
        eps = 1.0 / worlds.CASES[w].budget
        a, q = means[w][agent], means[w][reference]
        logs.append(math.log((a + eps) / (q + eps)))
        wins += a > q
        losses += a < q
    return {"agent": agent, "reference": reference, "worlds": len(names),
            "geometric_mean_ratio": float(math.exp(np.mean(logs))) if logs else float("nan"),
            "wins": int(wins), "losses": int(losses)}


def table(records: List[dict], agents: Sequence[str], world_names: Sequence[str]) -> str:
    """Markdown: mean reward per step (x 1000) per world and agent, SD over seeds, ratio to Q-learning."""
    by: Dict[tuple, List[float]] = {}
    for r in records:
        by.setdefault((r["world"], r["agent"]), []).append(r["reward_per_step"])
    header = "| world | " + " | ".join(agents) + (" | ratio default / Q |" if "default" in agents and "qlearning" in agents else " |")
    lines = [header, "|" + "---|" * (len(agents) + 1 + ("default" in agents and "qlearning" in agents))]
    for w in world_names:
        cells = []
        for a in agents:
            v = by.get((w, a))
            cells.append("-" if not v else f"{1000 * np.mean(v):.1f} ({1000 * np.std(v):.1f})")
        line = f"| {w} | " + " | ".join(cells) + " |"
        if "default" in agents and "qlearning" in agents and by.get((w, "default")) and by.get((w, "qlearning")):
            eps = 1.0 / worlds.CASES[w].budget
            ratio = (np.mean(by[(w, "default")]) + eps) / (np.mean(by[(w, "qlearning")]) + eps)
            line += f" {ratio:.2f} |"
        lines.append(line)
    return "\n".join(lines)


def _seeds(text: str) -> List[int]:
    out: List[int] = []
    for part in text.split(","):
        if "-" in part:
            lo, hi = part.split("-")
            out.extend(range(int(lo), int(hi) + 1))
        elif part:
            out.append(int(part))
    return out


def main(argv: Optional[List[str]] = None) -> int:
    """The command line: the suite (default), ``--arm`` or ``--novel``; prints markdown tables."""
    parser = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    parser.add_argument("--seeds", default="0-4", help="world seeds, e.g. 0-4 or 10-19 (default 0-4: tuning)")
    parser.add_argument("--agents", default="default,qlearning,random,paper")
    parser.add_argument("--worlds", default="suite", help="comma-separated names, 'suite', 'held_out' or 'all'")
    parser.add_argument("--workers", type=int, default=2)
    parser.add_argument("--budget", type=int, default=None, help="override every world's budget (steps)")
    parser.add_argument("--json", default=None, help="write the records here")
    parser.add_argument("--arm", action="store_true",
                        help="run the arm protocol on the bits-only arm instead of the suite")
    parser.add_argument("--arm-scale", type=float, default=1.0, help="arm protocol length factor (1 = full)")
    parser.add_argument("--novel", default=None,
                        help="novel goals instead of the suite on these worlds (corridor20,grid,arm)")
    parser.add_argument("--agent-seeds", type=int, default=1,
                        help="novel goals: seeds of its own per agent and world seed (default 1)")
    parser.add_argument("--paired", default=None, metavar="AGENT",
                        help="give every agent the agent seed AGENT gets (e.g. --paired default), so variants "
                             "of one agent differ by their parameters only; default: each its own")
    args = parser.parse_args(argv)
    try:
        _check_paired(args.paired)
    except ValueError as error:
        parser.error(f"--paired: {error}")
    for name in (a for a in args.agents.split(",") if a):
        try:
            registry.get("worlds", name)
        except ValueError as error:
            parser.error(f"--agents: {error}")
    if args.novel:
        agents = [a for a in args.agents.split(",") if a]
        names = [n for n in args.novel.split(",") if n]
        started = time.perf_counter()
        records = run_novel_goals(names, agents, _seeds(args.seeds), workers=args.workers, repeats=args.agent_seeds,
                                  paired=args.paired)
        print(f"Novel goals after {NOVEL_LEARNING} learning steps, {NOVEL_PHASE} per goal (seeds {args.seeds}, "
              f"{args.agent_seeds} agent seed(s) each)")
        print(novel_table(records, agents, names))
        print(f"wall {time.perf_counter() - started:.0f} s")
        if args.json:
            with open(args.json, "w") as f:
                json.dump(records, f, indent=1)
        return 0
    if args.arm:
        agents = [a for a in args.agents.split(",") if a]
        started = time.perf_counter()
        records = run_arm_protocol(agents, _seeds(args.seeds), workers=args.workers, scale=args.arm_scale,
                                   paired=args.paired)
        print(f"Bits-only arm, protocol x {args.arm_scale}: goals per block (seeds {args.seeds})")
        print(arm_table(records, agents))
        print(f"wall {time.perf_counter() - started:.0f} s")
        if args.json:
            with open(args.json, "w") as f:
                json.dump(records, f, indent=1)
        return 0
    if args.worlds == "suite":
        names = list(worlds.SUITE)
    elif args.worlds == "held_out":
        names = list(worlds.HELD_OUT)
    elif args.worlds == "all":
        names = list(worlds.SUITE) + list(worlds.HELD_OUT)
    else:
        names = [n for n in args.worlds.split(",") if n]
    agents = [a for a in args.agents.split(",") if a]
    seeds = _seeds(args.seeds)
    started = time.perf_counter()
    records = run_suite(names, agents, seeds, workers=args.workers, budget=args.budget, paired=args.paired)
    print(f"Mean reward per step x 1000 (SD over seeds {args.seeds}); budgets: "
          + ", ".join(f"{n} {worlds.CASES[n].budget if args.budget is None else args.budget}" for n in names))
    print(table(records, agents, names))
    suite_names = [n for n in names if n in worlds.SUITE]
    for a in agents:
        if a not in ("qlearning",):
            c = criterion(records, a, world_names=suite_names)
            if c["worlds"]:
                print(f"criterion {a}: geometric mean ratio to Q-learning {c['geometric_mean_ratio']:.3f} over "
                      f"{c['worlds']} suite worlds; wins {c['wins']}, losses {c['losses']}")
    print(f"wall {time.perf_counter() - started:.0f} s; command: python -m becca_cpp.experiments.worlds "
          + " ".join(argv if argv is not None else sys.argv[1:]))
    if args.json:
        with open(args.json, "w") as f:
            json.dump(records, f, indent=1)
    return 0


if __name__ == "__main__":
    sys.exit(main())
