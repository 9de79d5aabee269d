"""Cost of the goal-group replay (docs/algorithm.md, "Goal-group replay") on the arm seen as bits.

    python3 benchmarks/bench_goal_replay.py             # world seed 10, 8,192 learning steps
    python3 benchmarks/bench_goal_replay.py --steps 4000 --repeats 9

The default agent (``bc.Agent.for_world``) runs ``--steps`` steps of subtask A on the bits-only
arm. Then, for the joint-configuration novel goals of ``becca_cpp.experiments.goals``, it times:

- the group search (``CoActivation.one_hot_group``) for every goal bit;
- the replay of the kept states over those groups (``SequenceLibrary.replay_windows``) into a
  copy of the agent's library (a fresh copy each repeat, so each replay starts alike);
- the goal change as the agent makes it (``agent.goal = ...``: the search, the replay, the view);
- the change back to the first goal (reached before): the replay's windows dropped
  (``SequenceLibrary.remove_within``), the coarse view set again, no replay;
- the learned projection's part of a goal change (``per_goal``, ``LearnedProjection.on_goal``:
  the goal-history counts set aside and the other goal's taken up; 2,000 changes);
- the per-step part: ``GoalReplay.before_observe`` (copying a state into the kept stream).

Printed: median and max over ``--repeats`` (per-step: median over 10,000 calls), in
milliseconds or microseconds, with the number of windows added and the library sizes.
"""

from __future__ import annotations

import argparse
import copy
import statistics
import sys
import time

import numpy as np

import becca_cpp as bc
from becca_cpp import worlds
from becca_cpp.experiments import goals as arm_goals


def main(argv=None) -> int:
    parser = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    parser.add_argument("--seed", type=int, default=10)
    parser.add_argument("--steps", type=int, default=8192)
    parser.add_argument("--repeats", type=int, default=5)
    args = parser.parse_args(argv)

    world = worlds.BitsOnlyArm(seed=args.seed)
    world.set_task(bc.SUBTASK_A)
    agent = bc.Agent.for_world(world, seed=args.seed)
    state = world.reset(seed=args.seed)
    started = time.perf_counter()
    for _ in range(args.steps):
        state = world.step(agent.step(state))
    print(f"bits-only arm, seed {args.seed}: {args.steps} steps in {time.perf_counter() - started:.1f} s, "
          f"library {len(agent.engine.library)} sequences")

    full = bc.ArmWorld(seed=args.seed)  # the experimenter's side: the goal masks
    masks = np.vstack([arm_goals.goal_masks(full, kind, p) for name, kind, p in arm_goals.NOVEL_GOALS
                       if kind == "joints"])
    replay = agent.goal_replay
    cm = agent.command_mask
    bits = np.flatnonzero(masks.any(axis=0))
    search = []
    for bit in bits:
        t0 = time.perf_counter()
        group = agent.co_activation.one_hot_group(int(bit), cm)
        search.append(time.perf_counter() - t0)
    view = replay.groups(masks)
    print(f"group search: {len(bits)} goal bits, median {1e3 * statistics.median(search):.2f} ms, "
          f"max {1e3 * max(search):.2f} ms; G = {int(view.sum())} bits (last group {int(group.sum())} bits)")

    states, starts = replay.recent()
    times, adds = [], 0
    for _ in range(args.repeats):
        library = copy.deepcopy(agent.engine.library)
        t0 = time.perf_counter()
        adds = library.replay_windows(states, view, view | cm, 5, 2, starts)
        times.append(time.perf_counter() - t0)
    print(f"replay of {len(states)} states: median {1e3 * statistics.median(times):.1f} ms, "
          f"max {1e3 * max(times):.1f} ms; {adds} windows added, library {len(agent.engine.library)} -> "
          f"{len(library)}")

    changes = []
    for _ in range(args.repeats):
        other = copy.deepcopy(agent)
        t0 = time.perf_counter()
        other.goal = bc.Goal(masks)
        changes.append(time.perf_counter() - t0)
    print(f"goal change (search, replay, view): median {1e3 * statistics.median(changes):.1f} ms, "
          f"max {1e3 * max(changes):.1f} ms")

    home = agent.goal
    agent.goal = bc.Goal(masks)
    leaving = []
    for _ in range(args.repeats):
        other = copy.deepcopy(agent)
        before = len(other.engine.library)
        t0 = time.perf_counter()
        other.goal = home  # reached before: the replay's windows dropped, the coarse view back, no replay
        leaving.append(time.perf_counter() - t0)
    print(f"back to the first goal (drop the view's windows, coarse view): median "
          f"{1e3 * statistics.median(leaving):.1f} ms, max {1e3 * max(leaving):.1f} ms; library {before} -> "
          f"{len(other.engine.library)}")

    # The learned projection's part of a goal change (per_goal): set the goal-history counts
    # aside and take up the other goal's, back and forth between the two goals.
    projection = copy.deepcopy(agent).learned_projection
    goals = (np.asarray(home.masks), np.asarray(masks))
    swaps = []
    for i in range(2_000):
        t0 = time.perf_counter()
        projection.on_goal(goals[i % 2], goals[1 - i % 2])
        swaps.append(time.perf_counter() - t0)
    print(f"goal-history counts per goal (LearnedProjection.on_goal): median {1e6 * statistics.median(swaps):.1f} us, "
          f"max {1e6 * max(swaps):.1f} us")

    probe = bc.agent.GoalReplay(replay.rule, agent.n_bits, cm, counts=agent.co_activation)
    s = np.asarray(state, dtype=bool)
    per_step = []
    for _ in range(10_000):
        t0 = time.perf_counter()
        probe.before_observe(s)
        per_step.append(time.perf_counter() - t0)
    print(f"per step (keeping the state): median {1e6 * statistics.median(per_step):.2f} us")
    return 0


if __name__ == "__main__":
    sys.exit(main())
