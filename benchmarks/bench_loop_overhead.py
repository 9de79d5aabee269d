"""Time everything of the BECCA loop outside the world, per iteration (issue #12).

    python3 benchmarks/bench_loop_overhead.py                  # 20,000 iterations, seed 0
    python3 benchmarks/bench_loop_overhead.py --iterations 5000

Two measurements, each a median and a 99th percentile over the iterations of one run:

1. **Paper agent + bc.run, outside the world.** ``bc.run`` drives the paper's agent
   (``bc.Agent.for_world(world, preset="paper")``) on an *instant replay world*: the states and
   ``info`` dicts of a real ArmWorld run (random commands, same seed), replayed in order with
   the command bits set to the command issued. Its ``step`` costs about a microsecond, so the
   figure is the Python and engine work of one iteration: the agent's step, ``bc.run``'s
   records and info logging, and the loop itself. A timing wrapper notes when each
   ``world.step`` starts and ends; an iteration's time outside the world is the gap from the end
   of one step to the start of the next. The same gap is also measured on the real ArmWorld
   (where reading ``world.info``, a dict built by the C++ world, is part of it). Target: median
   <= 20 us on the replay world.
2. **Oracle vs random, agent side.** ``OracleAgent`` and ``RandomAgent`` on the real ArmWorld
   (subtask A, then B), each ``agent.step`` timed. Target: oracle median <= 2x random.

Prints the command, then one row per measurement.
"""

from __future__ import annotations

import argparse
import os
import sys
import time

import numpy as np

import becca_cpp as bc
from becca_cpp import baselines


class ReplayWorld:
    """A real ArmWorld run played back: the same states and info, at almost no cost per step.

    The recorded run used random commands; on replay each state's command bits are replaced by
    the command the agent issued (as a World must report it), everything else is as recorded.
    Layout, groups, goal mask and action set are the recorded world's.
    """

    def __init__(self, seed: int, iterations: int, task=bc.SUBTASK_A):
        world = bc.ArmWorld(seed=seed)
        world.set_task(task)
        self._initial = world.reset(seed=seed)
        self.n_bits = int(world.n_bits)
        self.command_mask = np.asarray(world.command_mask, dtype=bool)
        self._command_bits = np.flatnonzero(self.command_mask)
        self._layout = world.layout()
        self._groups = {g["name"]: world.group(g["name"]) for g in self._layout}
        self._goal_mask = world.goal_mask()
        self._commands = bc.single_bit_commands(self.command_mask)
        rng = np.random.default_rng(seed)
        self._states = np.empty((iterations, self.n_bits), dtype=bool)
        self._infos = []
        for t in range(iterations):
            self._states[t] = world.step(self._commands[rng.integers(len(self._commands))])
            self._infos.append(world.info)
        self._t = -1
        self.info = {}

    def layout(self):
        return self._layout

    def group(self, name):
        return self._groups[name]

    def goal_mask(self):
        return self._goal_mask.copy()

    def reset(self, seed=None):
        self._t = -1
        self.info = {}
        return self._initial.copy()

    def step(self, command):
        self._t = (self._t + 1) % len(self._infos)
        state = self._states[self._t].copy()
        state[self._command_bits] = np.asarray(command, dtype=bool)[self._command_bits]
        self.info = self._infos[self._t]
        return state


class TimedWorld:
    """Wraps a world; notes the clock when each step starts and ends."""

    def __init__(self, world, iterations: int):
        self._world = world
        self.starts = np.zeros(iterations + 1)
        self.ends = np.zeros(iterations + 1)
        self._t = 0

    def __getattr__(self, name):
        return getattr(self._world, name)

    @property
    def info(self):
        return self._world.info

    def reset(self, seed=None):
        return self._world.reset(seed=seed)

    def step(self, command):
        clock = time.perf_counter
        t = self._t
        self.starts[t] = clock()
        state = self._world.step(command)
        self.ends[t] = clock()
        self._t = t + 1
        return state

    def outside(self) -> np.ndarray:
        """Seconds between the end of each step and the start of the next."""
        n = self._t
        return self.starts[1:n] - self.ends[: n - 1]


class TimedAgent:
    """Wraps a controller; notes the duration of each step."""

    def __init__(self, agent, iterations: int):
        self._agent = agent
        self.durations = np.zeros(iterations)
        self._t = 0

    def step(self, state):
        clock = time.perf_counter
        start = clock()
        command = self._agent.step(state)
        self.durations[self._t] = clock() - start
        self._t += 1
        return command

    def reset(self):
        self._agent.reset()


def _us(seconds: np.ndarray):
    return float(np.median(seconds) * 1e6), float(np.percentile(seconds, 99) * 1e6)


def paper_agent_outside(world, iterations: int, seed: int) -> np.ndarray:
    """Per-iteration seconds outside world.step for the paper agent under bc.run."""
    timed = TimedWorld(world, iterations)
    agent = bc.Agent.for_world(world, seed=seed, preset="paper")
    bc.run(timed, agent, iterations, seed=seed)
    return timed.outside()


def agent_side(name: str, iterations: int, seed: int) -> np.ndarray:
    """Per-step seconds inside agent.step on the real ArmWorld (half subtask A, half B)."""
    world = bc.ArmWorld(seed=seed)
    world.set_task(bc.SUBTASK_A)
    if name == "oracle":
        agent = baselines.OracleAgent(world)
    else:
        agent = baselines.RandomAgent(world.command_mask, seed=seed)
    timed = TimedAgent(agent, iterations)
    record = bc.run(world, timed, iterations // 2, seed=seed)
    world.set_task(bc.SUBTASK_B)
    bc.run(world, timed, iterations - iterations // 2, reset=False, state=record.final_state)
    return timed.durations


def main() -> int:
    parser = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    parser.add_argument("--iterations", type=int, default=20_000,
                        help="iterations per run (default %(default)s: the paper's protocol length)")
    parser.add_argument("--seed", type=int, default=0)
    args = parser.parse_args()
    if args.iterations < 100:
        parser.error("--iterations: at least 100")

    print("command:", " ".join([os.path.basename(sys.executable)] + sys.argv))
    print(f"becca_cpp {bc.__version__}, numpy {np.__version__}, python {sys.version.split()[0]}, "
          f"{os.cpu_count()} CPUs, load average {os.getloadavg()[0]:.1f}")
    print()
    print(f"{'measurement':<52} {'median us':>10} {'p99 us':>8}")

    started = time.perf_counter()
    replay = ReplayWorld(args.seed, args.iterations)
    recorded = time.perf_counter() - started
    outside = paper_agent_outside(replay, args.iterations, args.seed)
    median, p99 = _us(outside)
    print(f"{'paper agent + bc.run, outside the world (replay)':<52} {median:10.2f} {p99:8.2f}   "
          f"(target median <= 20 us: {'met' if median <= 20.0 else 'MISSED'})")
    real = bc.ArmWorld(seed=args.seed)
    real.set_task(bc.SUBTASK_A)
    median_real, p99_real = _us(paper_agent_outside(real, args.iterations, args.seed))
    print(f"{'paper agent + bc.run, outside the world (ArmWorld)':<52} {median_real:10.2f} {p99_real:8.2f}")

    oracle = _us(agent_side("oracle", args.iterations, args.seed))
    random = _us(agent_side("random", args.iterations, args.seed))
    print(f"{'oracle, agent.step (ArmWorld)':<52} {oracle[0]:10.2f} {oracle[1]:8.2f}")
    print(f"{'random, agent.step (ArmWorld)':<52} {random[0]:10.2f} {random[1]:8.2f}")
    ratio = oracle[0] / random[0]
    print(f"oracle / random (medians): {ratio:.2f}x   (target <= 2x: {'met' if ratio <= 2.0 else 'MISSED'})")
    print(f"({args.iterations} iterations per run; recording the replay took {recorded:.1f} s)")
    return 0


if __name__ == "__main__":
    sys.exit(main())
