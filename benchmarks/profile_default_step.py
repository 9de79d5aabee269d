"""Where the default agent's step spends its time, by decision and by part of the step.

    python3 benchmarks/profile_default_step.py pendulum --seed 10
    python3 benchmarks/profile_default_step.py grid_delayed --seed 20 --work-budget 40000
    python3 benchmarks/profile_default_step.py arm --seed 0 --steps 5000

Runs the default agent (``bc.Agent.for_world(world)``, built and seeded as in
``python -m becca_cpp.experiments.worlds``) on one suite world for its budget (or ``--steps``),
or on the arm seen as bits only (subtask A), and times every ``agent.step`` and the parts of it
that are Python calls: the goal hook, the learned projection's counts and tails, the coarse
recording view's counts, the goal replay's buffer, the Planner's decision, the command check
and carrying the decision out. What is left of the step ("engine + rest") is the engine's
observe and the step's own glue. Times are wall clock (``time.perf_counter_ns``, about 0.1 us
per reading, which every part includes), so run it on an idle machine; the totals of
``bench_default_agent.py`` (CPU time, no wrappers) are the figures to compare with the targets.

Printed: the median and p99 of the step; per decision of the Planner (``Planner.last_decision``),
its share of the steps and the median of the step and of each part; and which decisions and
engine events make the slowest 1% of the steps.
"""

from __future__ import annotations

import argparse
import collections
import sys
import time

import numpy as np

PARTS = ("goal", "counts", "coarse", "replay_in", "engine + rest", "replay_out", "tails", "planner", "check",
         "carry_out")


def _timed(record, key, function):
    """``function`` wrapped so that each call adds its wall time (ns) to ``record[key]``."""
    clock = time.perf_counter_ns

    def wrapper(*args, **kwargs):
        start = clock()
        try:
            return function(*args, **kwargs)
        finally:
            record[key] = record.get(key, 0) + clock() - start

    return wrapper


class _Timed:
    """Stands in for one of the agent's parts: the methods named in ``keys`` are timed into
    ``record``, every other attribute is the part's own (the parts are C++ objects, whose
    methods cannot be replaced on the object itself)."""

    def __init__(self, part, record, keys):
        object.__setattr__(self, "_part", part)
        object.__setattr__(self, "_methods", {name: _timed(record, key, getattr(part, name))
                                              for name, key in keys.items()})

    def __getattr__(self, name):
        methods = object.__getattribute__(self, "_methods")
        return methods[name] if name in methods else getattr(object.__getattribute__(self, "_part"), name)

    def __setattr__(self, name, value):
        setattr(object.__getattribute__(self, "_part"), name, value)


def instrument(agent, record) -> None:
    """Wrap the agent's parts (the agent's references to them: the classes are left alone)."""
    agent.set_goal_for = _timed(record, "goal", agent.set_goal_for)
    agent._before_observe = tuple(_Timed(t, record, {"before_observe": "counts"}) for t in agent._before_observe)
    agent._after_observe = tuple(_Timed(t, record, {"after_observe": "tails"}) for t in agent._after_observe)
    if agent._coarse is not None:
        agent._coarse = _Timed(agent._coarse, record, {"before_observe": "coarse"})
    if agent._goal_replay is not None:
        agent._goal_replay = _Timed(agent._goal_replay, record,
                                    {"before_observe": "replay_in", "after_observe": "replay_out"})
    agent.planner.choose = _timed(record, "planner", agent.planner.choose)
    agent._is_command = _timed(record, "check", agent._is_command)
    agent.carry_out = _timed(record, "carry_out", agent.carry_out)


def main(argv=None) -> int:
    parser = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    parser.add_argument("world", help="a world of becca_cpp.worlds.CASES, or 'arm' (the bits-only arm)")
    parser.add_argument("--seed", type=int, default=10)
    parser.add_argument("--steps", type=int, default=None, help="default: the world's budget (the arm: 20,000)")
    parser.add_argument("--work-budget", type=int, default=None,
                        help="the Planner's work_budget (default: the default agent's); changes the agent")
    args = parser.parse_args(argv)
    import becca_cpp as bc
    from becca_cpp import worlds
    from becca_cpp.agent import ReferenceAgent
    from becca_cpp.experiments import agents as registry
    from becca_cpp.experiments.worlds import agent_seed

    if args.work_budget is not None and args.work_budget < 0:
        parser.error("--work-budget must be >= 0")
    if args.world == "arm":
        world = worlds.BitsOnlyArm(seed=args.seed)
        world.set_task(bc.SUBTASK_A)
        steps = 20000 if args.steps is None else args.steps
    elif args.world in worlds.CASES:
        world = worlds.CASES[args.world].make(args.seed)
        steps = worlds.CASES[args.world].budget if args.steps is None else args.steps
    else:
        parser.error(f"unknown world {args.world!r}; choose 'arm' or one of {', '.join(worlds.CASES)}")
    if steps < 1:
        parser.error("--steps must be >= 1")
    overrides = {} if args.work_budget is None else {"planner": {"work_budget": args.work_budget}}
    agent = registry.make_agent("worlds", "default", world, agent_seed(args.seed, "default"), **overrides)[0]
    # The parts are timed on bc.Agent's Python reference path (the native path's step is one C++
    # call): the same agent, rebuilt from its bytes as a ReferenceAgent.
    agent = ReferenceAgent.from_bytes(agent.to_bytes())
    record: dict = {}
    instrument(agent, record)
    state = world.reset(seed=args.seed)
    agent.reset()
    clock = time.perf_counter_ns
    totals = np.empty(steps)
    parts = {key: np.zeros(steps) for key in PARTS}
    decisions, events = [], []
    for t in range(steps):
        record.clear()
        start = clock()
        command = agent.step(state)
        total = clock() - start
        totals[t] = total / 1e3
        for key, value in record.items():
            parts[key][t] = value / 1e3
        parts["engine + rest"][t] = (total - sum(record.values())) / 1e3
        decisions.append(agent.planner.last_decision)
        events.append(agent.last_event)
        state = world.step(command)
    close = getattr(world, "close", None)
    if callable(close):
        close()

    decisions = np.array([str(d) for d in decisions])
    p99 = np.percentile(totals, 99)
    print(f"{args.world}, seed {args.seed}, {steps} steps, library {len(agent.engine.library)}: step median "
          f"{np.median(totals):.1f} us, p99 {p99:.0f} us (wall, with the wrappers)")
    print()
    print("| decision | steps | step | " + " | ".join(PARTS) + " |")
    print("|---|---:|---:|" + "---:|" * len(PARTS))
    for kind in sorted(set(decisions)):
        mask = decisions == kind
        cells = " | ".join(f"{np.median(parts[key][mask]):.1f}" for key in PARTS)
        print(f"| {kind} | {100 * mask.mean():.1f}% | {np.median(totals[mask]):.1f} | {cells} |")
    print("(medians in us over the steps of each decision; a part's median and the step's need not add up)")
    slow = np.flatnonzero(totals >= p99)
    print()
    print(f"The slowest 1% ({len(slow)} steps, >= {p99:.0f} us): decisions "
          + ", ".join(f"{k} {n}" for k, n in collections.Counter(decisions[slow]).most_common())
          + "; engine events " + ", ".join(f"{k} {n}" for k, n in collections.Counter(events[i] for i in slow).most_common())
          + f"; Planner median {np.median(parts['planner'][slow]):.0f} us, the rest {np.median(totals[slow] - parts['planner'][slow]):.0f} us; "
          f"median step index {np.median(slow):.0f}")
    print("command: python3 benchmarks/profile_default_step.py " + " ".join(argv if argv is not None else sys.argv[1:]))
    return 0


if __name__ == "__main__":
    sys.exit(main())
