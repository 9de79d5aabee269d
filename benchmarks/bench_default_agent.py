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
"""

from __future__ import annotations

import argparse
import sys

from becca_cpp import worlds
from becca_cpp.experiments.worlds import run_arm, run_one


def main(argv=None) -> int:
    parser = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    parser.add_argument("--worlds", default="suite", help="comma-separated names, or 'suite'")
    parser.add_argument("--seed", type=int, default=10)
    parser.add_argument("--arm-scale", type=float, default=1.0, help="arm protocol length (1 = 20,000 iterations)")
    parser.add_argument("--no-arm", action="store_true")
    args = parser.parse_args(argv)
    names = list(worlds.SUITE) if args.worlds == "suite" else [n for n in args.worlds.split(",") if n]
    print("| world | steps | median step CPU (us) | p99 step CPU (us) | median wall (us) | p99 wall (us) | library |")
    print("|---|---|---|---|---|---|---|")
    rows = [run_one((name, "default", args.seed, None)) for name in names]
    if not args.no_arm:
        arm = run_arm(("default", args.seed, args.arm_scale))
        arm["steps"] = int(round(20000 * args.arm_scale))
        rows.append(arm)
    for r in rows:
        print(f"| {r['world']} | {r['steps']} | {r['cpu_us_median']:.0f} | {r['cpu_us_p99']:.0f} | "
              f"{r['step_us_median']:.0f} | {r['step_us_p99']:.0f} | {r['library']} |")
    print("command: python3 benchmarks/bench_default_agent.py " + " ".join(argv if argv is not None else sys.argv[1:]))
    return 0


if __name__ == "__main__":
    sys.exit(main())
