"""Soak test of a long-lived agent: memory must stay flat once the library is full.

    nice python3 benchmarks/soak_agent.py                        # 10^6 iterations, the default bound
    nice python3 benchmarks/soak_agent.py --preset learned       # the learned default agent
    nice python3 benchmarks/soak_agent.py --iterations 200000 --capacity 0   # unbounded, for contrast

The world is a fast pure-Python one built to behave like the arm for memory: a 5x5 grid
whose states also carry 12 noise bits drawn afresh at every step, so whole states never recur
(as on the arm, where 5,000 random movements give 4,759 distinct states, docs/agent.md) and
the library keeps meeting new sequences. The goal moves to the next corner every 500
iterations (the novel-goals setting of ``becca goals``). The agent has the configuration of
``Agent.for_world``'s "named_views" preset, translated to this world: the cell bits as context and
recording view, max_length 16, max_window 5, chains, and the preset's library capacity
(``PRESETS["named_views"]["capacity"]``; docs/agent.md, "Memory bound"). ``--preset learned`` runs
the learned default instead (``Agent.for_world(world)``: it reads only the bits, the command
mask and the goal) with its own bound (``PRESETS["learned"]["capacity"]``).

Prints, every ``--sample-every`` iterations: the resident set size (RSS, from
/proc/self/statm), the library size, the Planner's cached sequences, the recorder's candidate
count, "goals": the iterations of the block whose state satisfied the goal (the walker stays
on a reached corner until the goal moves), and the time per iteration. The target: RSS flat
after warm-up.
"""

from __future__ import annotations

import argparse
import os
import time

import numpy as np

import becca_cpp as bc
from becca_cpp.agent import PRESETS

CELLS = 5
NOISE_BITS = 12
COMMANDS = 4  # up, down, left, right
MOVES = ((-1, 0), (1, 0), (0, -1), (0, 1))


class NoisyGrid:
    """Cells one-hot (row-major), then NOISE_BITS random bits, then the four command bits."""

    def __init__(self, seed: int):
        self.n_cells = CELLS * CELLS
        self.n_bits = self.n_cells + NOISE_BITS + COMMANDS
        self.command_mask = np.zeros(self.n_bits, dtype=bool)
        self.command_mask[-COMMANDS:] = True
        self.rng = np.random.default_rng(seed)
        self.position = (0, 0)
        self.info = {}

    def cell_mask(self, row: int, col: int) -> np.ndarray:
        mask = np.zeros(self.n_bits, dtype=bool)
        mask[row * CELLS + col] = True
        return mask

    def goal_mask(self) -> np.ndarray:
        return self.cell_mask(CELLS - 1, CELLS - 1)

    def _state(self, command=None) -> np.ndarray:
        state = self.cell_mask(*self.position)
        state[self.n_cells:self.n_cells + NOISE_BITS] = self.rng.random(NOISE_BITS) < 0.5
        if command is not None:
            state[-COMMANDS:] = command[-COMMANDS:]
        return state

    def reset(self, seed=None) -> np.ndarray:
        self.position = (0, 0)
        return self._state()

    def step(self, command) -> np.ndarray:
        command = np.asarray(command, dtype=bool)
        row, col = self.position
        for move, (d_row, d_col) in enumerate(MOVES):
            if command[self.n_cells + NOISE_BITS + move]:
                row = min(max(row + d_row, 0), CELLS - 1)
                col = min(max(col + d_col, 0), CELLS - 1)
        self.position = (row, col)
        return self._state(command)


def rss_mib() -> float:
    with open("/proc/self/statm") as f:
        pages = int(f.read().split()[1])
    return pages * os.sysconf("SC_PAGE_SIZE") / 2**20


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    parser.add_argument("--iterations", type=int, default=1_000_000)
    parser.add_argument("--sample-every", type=int, default=50_000)
    parser.add_argument("--preset", choices=("named_views", "learned"), default="named_views",
                        help="the agent: 'named_views' translated to this world (default), or the learned default")
    parser.add_argument("--capacity", type=int, default=None,
                        help="library capacity (default: the preset's; 0 = unbounded)")
    parser.add_argument("--seed", type=int, default=0)
    args = parser.parse_args()
    if args.capacity is None:
        args.capacity = PRESETS[args.preset]["capacity"]

    world = NoisyGrid(args.seed)
    cells = np.zeros(world.n_bits, dtype=bool)
    cells[: world.n_cells] = True
    corners = [world.cell_mask(r, c) for r, c in ((CELLS - 1, CELLS - 1), (0, CELLS - 1), (CELLS - 1, 0), (0, 0))]
    if args.preset == "learned":
        agent = bc.Agent.for_world(world, goal=corners[0], seed=args.seed, capacity=args.capacity)
    else:
        agent = bc.Agent(world.n_bits, world.command_mask, corners[0], seed=args.seed, context_mask=cells,
                         record_view=cells, max_length=16, max_window=5, chains=True, capacity=args.capacity)
    print(f"# soak: {args.iterations} iterations, preset {args.preset}, capacity {args.capacity}, seed {args.seed}")
    print(f"# {'iteration':>10} {'RSS MiB':>8} {'library':>8} {'cached':>7} {'candidates':>10} "
          f"{'goals':>6} {'us/iter':>8}")
    state = world.reset()
    goals = 0
    start = block_start = time.perf_counter()
    for t in range(1, args.iterations + 1):
        if t % 500 == 0:
            agent.goal = corners[(t // 500) % len(corners)]
        command = agent.step(state)
        state = world.step(command)
        goals += bool(agent.goal.satisfied(state))
        if t % args.sample_every == 0:
            now = time.perf_counter()
            print(f"  {t:>10} {rss_mib():>8.1f} {len(agent.engine.library):>8} "
                  f"{agent.planner.cached_sequences:>7} {agent.engine.candidate_count:>10} {goals:>6} "
                  f"{(now - block_start) / args.sample_every * 1e6:>8.1f}", flush=True)
            goals = 0
            block_start = now
    print(f"# total {time.perf_counter() - start:.0f} s")


if __name__ == "__main__":
    main()
