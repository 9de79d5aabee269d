"""Time the BECCA loop on the paper's protocol and split it into world, engine, Planner and
Python overhead.

    python3 benchmarks/bench_agent_loop.py                 # one seed per agent, then 10 seeds of paper
    python3 benchmarks/bench_agent_loop.py --agents paper --parallel-seeds 0

Prints, per agent: the wall time of one seed of the full protocol (10,000 A + 5,000 B +
5,000 A), the time inside ``world.step`` and ``agent.step`` as measured by ``bc.run``, and,
from a second run under cProfile, the split of the agent's time into the C++ engine calls
(observe, plan_table, sequence, follow) and the Python around them. Then the wall time of
``becca reach --agent paper --seeds 10`` (parallel worker processes). Targets (issue #4): one
seed <= 30 s, 10 seeds <= 3 minutes on 2 cores. The per-iteration cost outside the world
(median, p99; paper agent, oracle vs random) is bench_loop_overhead.py's.
"""

from __future__ import annotations

import argparse
import cProfile
import os
import pstats
import subprocess
import sys
import tempfile
import time

import becca_cpp as bc
from becca_cpp.experiments.reach import Job, Protocol, run_job

ENGINE_CALLS = ("observe", "plan_table", "sequence", "follow", "cancel", "add")


def run_protocol(agent_name: str, seed: int):
    """One seed of the paper's protocol, as `becca reach` runs it; returns its record."""
    return run_job(Job(agent_name, seed, Protocol.paper(), engine_dir=None, record_paths=False))


def engine_share(agent_name: str, seed: int):
    """Seconds spent in the engine's C++ calls and in agent.step overall, under cProfile."""
    profiler = cProfile.Profile()
    profiler.enable()
    run_protocol(agent_name, seed)
    profiler.disable()
    stats = pstats.Stats(profiler)
    engine = 0.0
    agent_total = 0.0
    for (filename, _line, name), (_cc, _nc, tottime, cumtime, _callers) in stats.stats.items():
        # pybind11 methods show up as "<built-in method becca_cpp._core.NAME>".
        if filename == "~" and any(name == f"<built-in method becca_cpp._core.{call}>" for call in ENGINE_CALLS):
            engine += tottime
        if name == "step" and filename.endswith(os.path.join("becca_cpp", "agent.py")):
            agent_total += cumtime
    return engine, agent_total


def main() -> int:
    parser = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    parser.add_argument("--agents", default="paper,slc,random,qlearning,oracle",
                        help="comma-separated agent names of `becca reach` (default: %(default)s)")
    parser.add_argument("--seed", type=int, default=0)
    parser.add_argument("--parallel-seeds", type=int, default=10,
                        help="seeds for the parallel `becca reach --agent paper` timing (0 skips it)")
    args = parser.parse_args()

    print("command:", " ".join([os.path.basename(sys.executable)] + sys.argv))
    print(f"becca_cpp {bc.__version__}, python {sys.version.split()[0]}, {os.cpu_count()} CPUs")
    print()
    print(f"{'agent':<10} {'wall s':>7} {'world s':>8} {'agent s':>8} {'engine s':>9} "
          f"{'planner+py s':>12} {'loop s':>7} {'goals':>6}")
    for name in [a for a in args.agents.split(",") if a]:
        try:
            record = run_protocol(name, args.seed)
        except ValueError as error:  # an agent this version does not have
            print(f"{name:<10} skipped: {error}")
            continue
        wall, world_s, agent_s = record["seconds"], record["world_seconds"], record["agent_seconds"]
        goals = sum(record["goals_per_block"])
        engine_s, profiled_agent_s = engine_share(name, args.seed)
        # cProfile slows Python code more than C++ calls; scale the engine share to the
        # unprofiled agent time so the split adds up.
        engine_unprofiled = agent_s * (engine_s / profiled_agent_s) if profiled_agent_s else 0.0
        print(f"{name:<10} {wall:7.2f} {world_s:8.2f} {agent_s:8.2f} {engine_unprofiled:9.2f} "
              f"{agent_s - engine_unprofiled:12.2f} {wall - world_s - agent_s:7.2f} {goals:6d}")

    if args.parallel_seeds > 0:
        with tempfile.TemporaryDirectory() as out:
            cmd = [sys.executable, "-m", "becca_cpp", "reach", "--agent", "paper", "--seeds",
                   str(args.parallel_seeds), "--out", out, "--no-figures", "--quiet"]
            start = time.perf_counter()
            subprocess.run(cmd, check=True)
            wall = time.perf_counter() - start
        print()
        print(f"{' '.join(['becca'] + cmd[3:-4] + ['--no-figures', '--quiet'])}: {wall:.1f} s wall "
              f"({args.parallel_seeds} seeds, {os.cpu_count()} CPUs)")
    return 0


if __name__ == "__main__":
    sys.exit(main())
