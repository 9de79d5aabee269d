"""Speed of the default agent (``bc.Agent.for_world(world)``): per-step time on the worlds suite
and on the arm protocol seen as bits only.

    python3 benchmarks/bench_default_agent.py                      # every suite world, seed 10, + the arm
    python3 benchmarks/bench_default_agent.py --worlds grid,taxi --arm-scale 0.5

For each world the default agent runs its whole budget (becca_cpp.experiments.worlds, the suite's
protocol) and every ``agent.step`` is timed twice: wall clock (``time.perf_counter``) and the
thread's CPU time (``time.thread_time``). On a shared machine the wall-clock p99 mostly measures
the scheduler (a step descheduled for a time slice of several ms); the CPU time is what the step
costs. Printed: median and p99 of both, in microseconds, and the library size at the end.
Targets (issue 13): median <= 50 us and p99 <= 1 ms.

``--node-budget N`` runs the default agent with the Planner's chain-search budget N instead of
its default (2000): a different agent (its chains, and so its decisions, can differ), to measure
what a smaller budget buys; the table then also gives the goals reached per 1000 steps.
``--work-budget N`` does the same for the chain search's work budget (the default's 20,000 units;
0 = no bound, the default before the ninth round: docs/benchmarks.md, "The chain search's work
budget").
``--native`` times the C++ Agent instead (``_core.NativeAgent``, becca::agent::Agent: the whole
step in one call, the GIL released) built with the default agent's preset, action set, goal,
hazard and seed, so that it decides as ``bc.Agent`` does (tests/python/agent/test_native_agent.py):
what a ``bc.Agent`` running on it would cost per step from Python (issue 34's speed target).
``bench_compare_builds.py`` runs this C++ Agent beside an older checkout's ``bc.Agent`` in one
sitting and prints the ratios.
"""

from __future__ import annotations

import argparse
import sys

from becca_cpp import worlds
from becca_cpp.experiments.worlds import run_arm, run_one


def goals(record) -> str:
    """Goals reached per 1000 steps of a record (suite world or arm), or '-'."""
    if "reward_per_step" in record:
        return f"{1000 * record['reward_per_step']:.1f}"
    if record.get("goals_per_block"):  # the arm: goals per block of 1000 movements
        return f"{sum(record['goals_per_block']) / len(record['goals_per_block']):.1f}"
    return "-"


class _NativeDefault:
    """The C++ Agent in the place of the default agent: step, reset, the goal and ``engine.library``'s
    size (the table's library column)."""

    def __init__(self, python):
        from becca_cpp import _core
        world_bits = int(python.n_bits)
        self._native = _core.NativeAgent(world_bits, python.command_mask, python.goal, seed=python.seed,
                                         preset="learned", commands=python.commands, hazard=python.hazard)
        self.step = self._native.step
        self.reset = self._native.reset

    @property
    def goal(self):
        return self._native.goal

    @goal.setter
    def goal(self, goal):
        self._native.goal = goal

    @property
    def engine(self):
        return self  # only ``engine.library`` (its len) is read

    @property
    def library(self):
        return range(self._native.library_size)


def _use_native_agent() -> None:
    """Make the experiments build the C++ Agent where they build the default agent."""
    from becca_cpp.experiments import worlds as experiments_worlds
    build = experiments_worlds.make_agent
    experiments_worlds.make_agent = lambda name, world, seed: _NativeDefault(build(name, world, seed))


def main(argv=None) -> int:
    parser = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    parser.add_argument("--worlds", default="suite", help="comma-separated names, or 'suite'")
    parser.add_argument("--seed", type=int, default=10)
    parser.add_argument("--arm-scale", type=float, default=1.0, help="arm protocol length (1 = 20,000 iterations)")
    parser.add_argument("--no-arm", action="store_true")
    parser.add_argument("--agent", default="default",
                        help="an agent of `python -m becca_cpp.experiments.worlds` (a tuning variant); default: the default")
    parser.add_argument("--node-budget", type=int, default=None,
                        help="the Planner's node_budget (default: the default agent's, 2000); changes the agent")
    parser.add_argument("--work-budget", type=int, default=None,
                        help="the Planner's work_budget (default: the default agent's, 20000; 0 = no bound, the "
                             "default before the ninth round); changes the agent")
    parser.add_argument("--native", action="store_true",
                        help="time the C++ Agent (_core.NativeAgent) built as the default agent (preset learned)")
    args = parser.parse_args(argv)
    if args.native:
        if args.agent != "default":
            parser.error("--native times the default agent only (--agent default)")
        _use_native_agent()
    planner = {}
    if args.node_budget is not None:
        if args.node_budget < 1:
            parser.error("--node-budget must be >= 1")
        planner["node_budget"] = args.node_budget
    if args.work_budget is not None:
        if args.work_budget < 0:
            parser.error("--work-budget must be >= 0")
        planner["work_budget"] = args.work_budget
    if planner and args.native:
        parser.error("--native takes no --node-budget / --work-budget")
    if planner:
        from becca_cpp.experiments import agents as registry
        from becca_cpp.experiments import worlds as experiments_worlds

        # run_one / run_arm build their agent through this module-level function.
        experiments_worlds.make_agent = lambda name, world, seed: registry.make_agent(
            "worlds", name, world, seed, planner=dict(planner))[0]
    names = list(worlds.SUITE) if args.worlds == "suite" else [n for n in args.worlds.split(",") if n]
    print("| world | steps | median step CPU (us) | p99 step CPU (us) | median wall (us) | p99 wall (us) | library "
          "| goals / 1000 |")
    print("|---|---|---|---|---|---|---|---|")
    rows = [run_one((name, args.agent, args.seed, None)) for name in names]
    if not args.no_arm:
        arm = run_arm((args.agent, args.seed, args.arm_scale))
        arm["steps"] = int(round(20000 * args.arm_scale))
        rows.append(arm)
    for r in rows:
        print(f"| {r['world']} | {r['steps']} | {r['cpu_us_median']:.0f} | {r['cpu_us_p99']:.0f} | "
              f"{r['step_us_median']:.0f} | {r['step_us_p99']:.0f} | {r['library']} | {goals(r)} |")
    print("command: python3 benchmarks/bench_default_agent.py " + " ".join(argv if argv is not None else sys.argv[1:]))
    return 0


if __name__ == "__main__":
    sys.exit(main())
