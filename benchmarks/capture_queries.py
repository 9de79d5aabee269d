"""Record a default agent's chain searches and plan queries, for ``bench_chain_replay``.

    python3 benchmarks/capture_queries.py pendulum --skip 20000 --steps 3000 --out /tmp/pendulum
    build/rec/benchmarks/bench_chain_replay /tmp/pendulum.lib /tmp/pendulum.queries

Runs the default agent of ``python -m becca_cpp.experiments.worlds`` (or ``--agent NAME``) on a
suite world, seed ``--seed``, for ``--skip`` steps, saves its sequence library to ``OUT.lib``,
then runs ``--steps`` more steps and writes every ``engine.chains`` and ``engine.plan_choice``
call the Planner makes, with its state (the engine's last observed state) and goal, to
``OUT.queries`` in the replay format (bench_chain_replay.cpp's header). Only the states and
goals are kept: the replay asks them of the library as it was at ``--skip`` (it changes during
the recorded steps), with its own limits (``--max-hops`` 3, ``--node-budget`` 2000,
``--max-chains`` 8 by default: the default Planner's) and its own plan weighing, so a plan
query's choice can differ from the agent's; the times are what the replay compares.
"""

from __future__ import annotations

import argparse
import sys

import numpy as np

from becca_cpp import worlds
from becca_cpp.agent import ReferenceAgent
from becca_cpp.experiments.worlds import agent_seed, make_agent


def bits(row) -> str:
    return " ".join(str(int(i)) for i in np.flatnonzero(np.asarray(row, dtype=bool)))


class RecordingEngine:
    """Delegates to an Engine, writing the inputs of its chain and plan queries to a list."""

    def __init__(self, engine, lines):
        self._engine = engine
        self._lines = lines

    def __getattr__(self, name):
        return getattr(self._engine, name)

    def _record(self, kind, goal):  # the Planner passes the Agent's bc.Goal
        state = self._engine.history()[-1]
        self._lines.append(f"{kind} {bits(state)} ; " + " | ".join(bits(m) for m in goal.masks))

    def chains(self, goal, **limits):
        self._record("C", goal)
        return self._engine.chains(goal, **limits)

    def plan_choice(self, goal, *args, **kwargs):
        self._record("P", goal)
        return self._engine.plan_choice(goal, *args, **kwargs)


def main(argv=None) -> int:
    parser = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    parser.add_argument("world", choices=sorted(worlds.CASES))
    parser.add_argument("--seed", type=int, default=10)
    parser.add_argument("--agent", default="default")
    parser.add_argument("--skip", type=int, default=20000, help="steps run before the library is saved")
    parser.add_argument("--steps", type=int, default=3000, help="steps whose queries are recorded")
    parser.add_argument("--out", required=True, help="path prefix: writes OUT.lib and OUT.queries")
    args = parser.parse_args(argv)
    if args.skip < 0 or args.steps < 1:
        parser.error("--skip must be >= 0 and --steps >= 1")
    world = worlds.CASES[args.world].make(args.seed)
    agent = make_agent(args.agent, world, agent_seed(args.seed, args.agent))
    # The queries are captured on bc.Agent's Python reference path, which calls planner.choose
    # with the engine (the native path's step is one C++ call): the same agent, as a ReferenceAgent.
    agent = ReferenceAgent.from_bytes(agent.to_bytes())
    state = world.reset(seed=args.seed)
    for _ in range(args.skip):
        state = world.step(agent.step(state))
    agent.engine.library.save(args.out + ".lib")
    saved = len(agent.engine.library)
    lines = [f"N {agent.n_bits}", "M " + bits(world.command_mask)]
    # One wrapper for the whole run: the Planner rebinds its caches when the engine it is
    # given changes identity.
    recording = RecordingEngine(agent.engine, lines)
    choose = agent.planner.choose
    agent.planner.choose = lambda engine, *rest: choose(recording, *rest)
    for _ in range(args.steps):
        state = world.step(agent.step(state))
    with open(args.out + ".queries", "w") as f:
        f.write("\n".join(lines) + "\n")
    n_chain = sum(line.startswith("C ") for line in lines)
    n_plan = sum(line.startswith("P ") for line in lines)
    print(f"{args.world} seed {args.seed}: library {saved} sequences at step {args.skip}"
          f" -> {args.out}.lib; {n_chain} chain searches and {n_plan} plan queries -> {args.out}.queries")
    return 0


if __name__ == "__main__":
    sys.exit(main())
