"""The default agent's step time, an older build beside this one, in one sitting (issue 34).

    python3 benchmarks/bench_compare_builds.py --old /work/wt/old243
    python3 benchmarks/bench_compare_builds.py --old /work/wt/old243 --worlds pendulum --no-arm --repeat 3

``--old`` is a checkout of an earlier commit (issue 34 names 243916b) with its Python module built
in it (``python/becca_cpp/_core*.so`` present; the cmake line of the README). Each world is run in
two fresh processes, one per build, one after the other (the order alternates from one world or
repeat to the next, so neither build always runs first on a machine whose load drifts):

- old: that checkout's ``bc.Agent.for_world(world)`` (the default agent of its
  ``python -m becca_cpp.experiments.worlds``), timed by that checkout's own harness
  (``experiments.worlds.run_one`` / ``run_arm``);
- new: this checkout's C++ Agent, ``_core.NativeAgent`` built as the default agent (what
  ``bench_default_agent.py --native`` times: preset learned, the default agent's action set,
  goal, hazard and seed; the agent ``bc.Agent`` hands its step to), timed by this checkout's
  harness. The two harnesses are the same code (time.thread_time and time.perf_counter around
  each ``agent.step`` call, the world's step outside). With ``--new bc`` the new side is this
  checkout's ``bc.Agent.for_world(world)`` instead (once ``bc.Agent`` runs on the C++ Agent, the
  step a user calls).

Printed per world: the median and p99 of the step's CPU time (time.thread_time) for each build,
the ratio old / new of the medians and of the p99s, the new build's wall-clock median and p99,
and the goals per 1000 steps of each (the agents are 190-odd commits apart, so their decisions
may differ; the new agent's are those of today's bc.Agent, tests/python/agent/test_native_agent.py).
With ``--repeat N`` each world is run N times per build and the median of the N medians (and of
the N p99s) is printed. Nothing else runs in those processes; the machine's other load is not
controlled, so say how loaded it was when quoting the figures.
"""

from __future__ import annotations

import argparse
import json
import os
import statistics
import subprocess
import sys
from pathlib import Path

HERE = Path(__file__).resolve().parent
ROOT = HERE.parent

# Run in the child: one world (or the arm) with one build's agent; prints the record as JSON.
_CHILD = r"""
import json, sys
which, world, seed, arm_scale, bench_dir = sys.argv[1], sys.argv[2], int(sys.argv[3]), float(sys.argv[4]), sys.argv[5]
if which == "new-native":
    sys.path.insert(0, bench_dir)
    import bench_default_agent
    bench_default_agent._use_native_agent()
from becca_cpp.experiments.worlds import run_arm, run_one
if world == "arm":
    record = run_arm(("default", seed, arm_scale))
else:
    record = run_one((world, "default", seed, None))
keep = ("world", "cpu_us_median", "cpu_us_p99", "step_us_median", "step_us_p99", "library", "reward_per_step",
        "goals_per_block", "seconds")
print(json.dumps({k: record[k] for k in keep if k in record}))
"""


def run(tree: Path, which: str, world: str, seed: int, arm_scale: float, python: str) -> dict:
    """One world in a fresh process: ``which`` is "old", "new-native" or "new-bc"."""
    env = dict(os.environ, PYTHONPATH=str(tree / "python"))
    out = subprocess.run([python, "-c", _CHILD, which, world, str(seed), str(arm_scale), str(HERE)], env=env,
                         cwd=str(tree), check=True, capture_output=True, text=True)
    return json.loads(out.stdout.strip().splitlines()[-1])


def goals(record: dict) -> float:
    if "reward_per_step" in record:
        return 1000 * record["reward_per_step"]
    blocks = record.get("goals_per_block") or [0]
    return sum(blocks) / len(blocks)


def main(argv=None) -> int:
    parser = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    parser.add_argument("--old", required=True, help="checkout of the older commit, its _core module built in it")
    parser.add_argument("--worlds", default="suite", help="comma-separated names, or 'suite'")
    parser.add_argument("--seed", type=int, default=10)
    parser.add_argument("--arm-scale", type=float, default=1.0, help="arm protocol length (1 = 20,000 iterations)")
    parser.add_argument("--no-arm", action="store_true")
    parser.add_argument("--repeat", type=int, default=1, help="runs per world and build (medians of them printed)")
    parser.add_argument("--python", default=sys.executable, help="interpreter for both builds")
    parser.add_argument("--new", choices=("native", "bc"), default="native",
                        help="the new side: _core.NativeAgent (default) or this checkout's bc.Agent")
    args = parser.parse_args(argv)
    old = Path(args.old).resolve()
    if not list((old / "python" / "becca_cpp").glob("_core*.so")):
        parser.error(f"--old: no built module in {old}/python/becca_cpp (build that checkout first)")
    if args.repeat < 1:
        parser.error("--repeat must be >= 1")
    sys.path.insert(0, str(ROOT / "python"))
    from becca_cpp import worlds

    names = list(worlds.SUITE) if args.worlds == "suite" else [n for n in args.worlds.split(",") if n]
    if not args.no_arm:
        names.append("arm")
    new_agent = "_core.NativeAgent" if args.new == "native" else "bc.Agent"
    print(f"old: {old} ({_head(old)}), its bc.Agent; new: {ROOT} ({_head(ROOT)}), {new_agent}")
    print("| world | old median CPU (us) | new median CPU (us) | ratio | old p99 CPU (us) | new p99 CPU (us) "
          "| ratio p99 | new median wall (us) | new p99 wall (us) | goals / 1000 old, new |")
    print("|---|---|---|---|---|---|---|---|---|---|")
    turn = 0
    for name in names:
        runs = {"old": [], "new": []}
        for _ in range(args.repeat):
            order = ("old", "new") if turn % 2 == 0 else ("new", "old")
            turn += 1
            for which in order:
                tree = old if which == "old" else ROOT
                mode = "old" if which == "old" else "new-" + args.new
                runs[which].append(run(tree, mode, name, args.seed, args.arm_scale, args.python))

        def med(which, key):
            return statistics.median(r[key] for r in runs[which])

        om, nm, op, np_ = med("old", "cpu_us_median"), med("new", "cpu_us_median"), med("old", "cpu_us_p99"), \
            med("new", "cpu_us_p99")
        print(f"| {name} | {om:.1f} | {nm:.1f} | {om / nm:.1f}x | {op:.0f} | {np_:.0f} | {op / np_:.1f}x | "
              f"{med('new', 'step_us_median'):.1f} | {med('new', 'step_us_p99'):.0f} | "
              f"{goals(runs['old'][0]):.1f}, {goals(runs['new'][0]):.1f} |", flush=True)
    print("command: python3 benchmarks/bench_compare_builds.py " + " ".join(argv if argv is not None else sys.argv[1:]))
    return 0


def _head(tree: Path) -> str:
    try:
        return subprocess.run(["git", "-C", str(tree), "rev-parse", "--short", "HEAD"], check=True,
                              capture_output=True, text=True).stdout.strip()
    except (OSError, subprocess.CalledProcessError):
        return "?"


if __name__ == "__main__":
    sys.exit(main())
