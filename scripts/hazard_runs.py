"""Lab runs for hazards (docs/lab/decisions/hazards.md): the default agent on CartPole-v1,
FrozenLake 4x4 slippery and CliffWalking, with and without hazards.

One JSON line per (task, variant, seed) on stdout. Metrics over the last 10% of the budget:
``episode_length`` (mean length of the episodes that end there, CartPole's metric),
``episode_return`` (mean return of those episodes) and ``reward_per_step`` (the reward of every
step there, divided by the steps).

    PYTHONPATH=python nice python scripts/hazard_runs.py --task cartpole --seeds 0-4 --steps 30000
"""

from __future__ import annotations

import argparse
import json
import sys
import time

import gymnasium
import numpy as np

import becca_cpp as bc
from becca_cpp.gym import GymWorld

CARTPOLE = dict(bins=10, low=[-2.4, -3, -0.21, -3], high=[2.4, 3, 0.21, 3])


def upright_goal(world):
    """The issue's goal region: the two central angle bins and the two central angular-velocity
    bins (four masks, each one angle bin and one velocity bin)."""
    angle, velocity = world.group("observation[2]"), world.group("observation[3]")
    masks = []
    for i in (4, 5):
        for j in (4, 5):
            m = np.zeros(world.n_bits, dtype=bool)
            m[angle.start + i] = True
            m[velocity.start + j] = True
            masks.append(m)
    return np.array(masks)


def make(task, seed):
    """(world, agent keyword arguments) for a task name."""
    if task == "cartpole":                 # hazard alone (the fall), no goal
        return GymWorld("CartPole-v1", **CARTPOLE, goal=None, hazards=("terminated",), seed=seed), {}
    if task == "cartpole_goal_hazard":     # the goal region and the fall
        w = GymWorld("CartPole-v1", **CARTPOLE, goal=None, hazards=("terminated",), seed=seed)
        return w, {"goal": upright_goal(w)}
    if task == "cartpole_goal":            # today's default with the goal region, no hazard
        w = GymWorld("CartPole-v1", **CARTPOLE, goal=None, seed=seed)
        return w, {"goal": upright_goal(w)}
    if task == "cartpole_random":
        return GymWorld("CartPole-v1", **CARTPOLE, goal=None, hazards=("terminated",), seed=seed), {"random": True}
    if task == "frozenlake":               # today's default: goal reward > 0
        return GymWorld(gymnasium.make("FrozenLake-v1", is_slippery=True), seed=seed), {}
    if task == "frozenlake_hazard":        # and the hole (terminated without the goal)
        return GymWorld(gymnasium.make("FrozenLake-v1", is_slippery=True), hazards=("terminated",), seed=seed), {}
    if task == "cliff":                    # today's default: goal reward > 0 (never paid here)
        return GymWorld("CliffWalking-v1", seed=seed), {}
    if task == "cliff_goal":               # the goal: the episode's end (the goal cell)
        return GymWorld("CliffWalking-v1", goal=("terminated",), seed=seed), {}
    if task == "cliff_goal_hazard":        # and the cliff: a reward below -50
        return GymWorld("CliffWalking-v1", goal=("terminated",), hazards=(("below", -50),), seed=seed), {}
    raise SystemExit(f"unknown task {task}")


def metrics(info, steps):
    start = steps - steps // 10
    reward = np.asarray(info["reward"], dtype=float)
    ended = (np.asarray(info["terminated"], dtype=bool) | np.asarray(info["truncated"], dtype=bool))
    episode = np.asarray(info["episode"], dtype=np.int64)
    length = np.asarray(info["episode_step"], dtype=np.int64)
    ends = np.flatnonzero(ended[start:]) + start
    returns = [float(reward[(episode == episode[t])].sum()) for t in ends]
    return {"episodes": int(ends.size),
            "episode_length": float(length[ends].mean()) if ends.size else float("nan"),
            "episode_return": float(np.mean(returns)) if ends.size else float("nan"),
            "reward_per_step": float(reward[start:].mean())}


def main(argv=None):
    p = argparse.ArgumentParser()
    p.add_argument("--task", required=True)
    p.add_argument("--seeds", default="0-4")
    p.add_argument("--steps", type=int, default=100_000)
    p.add_argument("--variant", default="{}", help="JSON: extra Agent.for_world keywords")
    args = p.parse_args(argv)
    lo, _, hi = args.seeds.partition("-")
    seeds = range(int(lo), int(hi or lo) + 1)
    extra = json.loads(args.variant)
    for seed in seeds:
        world, kw = make(args.task, seed)
        t0 = time.time()
        if kw.pop("random", False):
            from becca_cpp.baselines import RandomAgent
            agent = RandomAgent(world.command_mask, seed=seed, commands=world.commands())
            record = bc.run(world, agent, args.steps, goal=bc.Goal(world.hazard_mask()))
        else:
            agent = bc.Agent.for_world(world, seed=seed, **kw, **extra)
            record = bc.run(world, agent, args.steps)
        out = {"task": args.task, "variant": extra, "seed": seed, "steps": args.steps,
               "seconds": round(time.time() - t0, 1),
               "agent_us_per_step": round(1e6 * float(record.agent_seconds) / args.steps, 1),
               **metrics(record.info, args.steps)}
        print(json.dumps(out), flush=True)


if __name__ == "__main__":
    sys.exit(main())
