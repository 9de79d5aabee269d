"""S-Learning, random actions and tabular Q-learning on standard Gymnasium environments.

    python3 benchmarks/bench_gym.py                         # 6 environments x 3 agents x 5 seeds
    python3 benchmarks/bench_gym.py --steps 5000 --seeds 2 --envs FrozenLake-v1,Taxi-v4

Every agent runs on :class:`becca_cpp.gym.GymWorld` (observation, reward and episode end as
bits, actions as command bits) with :func:`becca_cpp.run`, for the same number of steps, on
the same seeds, from one reset: episodes follow each other inside the run (GymWorld resets the
environment on the step after an episode ends; that step counts against the budget). The
agents:

- ``sl``: the S-Learning Agent, ``bc.Agent.for_world(world, goal=...)`` with the engine's and
  Planner's defaults (as ``becca reach``'s ``sl``);
- ``random``: a uniformly random action every step;
- ``qlearning``: :class:`becca_cpp.baselines.QLearningAgent` on the same bits and the same goal
  (reward 1 when the goal bit is set, alpha 0.5, gamma 0.9, the Planner's epsilon schedule), as
  ``becca reach``'s ``qlearning``.

S-Learning and Q-learning are both given the same goal, one bit of the state (GOAL below): the
reward-positive bit where the environment rewards success with a positive reward, the
terminated bit where reaching the goal is what ends the episode, and for CartPole the
truncated bit (the pole stayed up to the 200-step time limit). Neither learner sees the
environment's own reward otherwise, so Q-learning here is "Q-learning with S-Learning's goal",
not the best tabular Q-learning one could write for each environment (docs/results.md).

Success, counted per step from ``world.info`` (SUCCESS below): FrozenLake reward > 0 (the
goal tile); CliffWalking terminated (reaching the goal; stepping into the cliff sends the
agent back to the start without ending the episode); Taxi reward 20 (a correct drop-off, the
only positive reward); MountainCar terminated (the flag); CartPole an episode that reaches its
195th step (CartPole-v0's "solved" length, the pole run under a 200-step limit).

Printed per environment and agent (over seeds): seeds with at least one success, steps to the
first success (median over the seeds that had one), successes per 1000 steps over the whole
run and over its last quarter, the mean environment return per completed episode, and wall
seconds per seed. The last line is the command.
"""

from __future__ import annotations

import argparse
import json
import sys
import time
from dataclasses import dataclass, field
from typing import Callable, Dict, List, Optional

import numpy as np

import becca_cpp as bc
from becca_cpp import baselines

AGENTS = ("sl", "random", "qlearning")
AGENT_LABELS = {"sl": "S-Learning", "random": "random", "qlearning": "Q-learning"}


@dataclass(frozen=True)
class EnvCase:
    """One environment of the benchmark: how to make it, encode it and judge it."""

    name: str                 # row label
    env_id: str
    make_kwargs: Dict = field(default_factory=dict)
    world_kwargs: Dict = field(default_factory=dict)   # GymWorld bins / low / high
    goal: str = "positive"    # GymWorld.goal_mask(...) bit given to S-Learning and Q-learning
    success: str = "reward_positive"  # see SUCCESS
    why: str = ""


# The set: the toy-text tasks with a discrete state (where a tabular learner and S-Learning's
# exact-subset matching can work at all) in a deterministic and a stochastic version, one with
# a long horizon and a penalty (CliffWalking), one with a larger state and a composite goal
# (Taxi), and two classic-control tasks with continuous state, binned (CartPole: a goal that is
# "nothing happened for 200 steps"; MountainCar: a goal random actions almost never reach).
ENVS = (
    EnvCase("FrozenLake 4x4, not slippery", "FrozenLake-v1", {"is_slippery": False},
            why="16 states, deterministic; the easiest sparse-goal task"),
    EnvCase("FrozenLake 4x4, slippery", "FrozenLake-v1", {"is_slippery": True},
            why="the same map, each move goes sideways with probability 2/3"),
    EnvCase("CliffWalking", "CliffWalking-v1", goal="terminated", success="terminated",
            why="48 states, goal 13 moves away along a cliff that sends the agent back"),
    EnvCase("Taxi", "Taxi-v4",
            why="500 states, pick-up then drop-off: a two-stage goal"),
    # Bins: cart position and velocity matter little within 200 steps (3 bins each); pole angle
    # and angular velocity decide the push (6 each): 324 cells, the size of the usual tabular
    # CartPole discretizations. Bounds: the termination limits (2.4 m, 12 deg = 0.2095 rad);
    # velocities, unbounded in the space, at +-3 m/s and +-3.5 rad/s (values seen in random play
    # stay inside; outside values fall in the end bins).
    EnvCase("CartPole (200-step limit)", "CartPole-v1", {"max_episode_steps": 200},
            {"bins": (3, 3, 6, 6), "low": (-2.4, -3.0, -0.2095, -3.5), "high": (2.4, 3.0, 0.2095, 3.5)},
            goal="truncated", success="episode_195",
            why="dense survival task; as a goal bit it is 'still up after 200 steps'"),
    # Bins: 10 x 10 over the space's bounds (GymWorld's default bin count).
    EnvCase("MountainCar", "MountainCar-v0", world_kwargs={"bins": 10},
            goal="terminated", success="terminated",
            why="the flag needs a long swing-up; random actions rarely get there"),
)

SUCCESS: Dict[str, Callable[[dict], bool]] = {
    "reward_positive": lambda info: (not info["reset"]) and info["reward"] > 0,
    "terminated": lambda info: bool(info["terminated"]),
    "episode_195": lambda info: (not info["reset"]) and info["episode_step"] == 195,
}


def agent_seed(seed: int, agent: str) -> int:
    """The agent's own seed, derived from the world seed as becca reach does."""
    return int(np.random.SeedSequence([int(seed), AGENTS.index(agent) + 1]).generate_state(1)[0])


def make_agent(name: str, world, goal_mask: np.ndarray, seed: int):
    if name == "sl":
        return bc.Agent.for_world(world, goal=goal_mask, seed=seed)
    if name == "random":
        return baselines.RandomAgent(world.command_mask, seed=seed, commands=world.commands())
    if name == "qlearning":
        return baselines.QLearningAgent(world.n_bits, world.command_mask, goal_mask, seed=seed,
                                        commands=world.commands())
    raise ValueError(f"unknown agent {name!r}; choose from {', '.join(AGENTS)}")


def run_case(case: EnvCase, agent_name: str, seed: int, steps: int) -> dict:
    """One agent on one environment for ``steps`` steps from world seed ``seed``."""
    import gymnasium

    from becca_cpp.gym import GymWorld

    world = GymWorld(gymnasium.make(case.env_id, **case.make_kwargs), seed=seed, **case.world_kwargs)
    goal_mask = world.goal_mask(case.goal)
    agent = make_agent(agent_name, world, goal_mask, agent_seed(seed, agent_name))
    is_success = SUCCESS[case.success]
    success = np.zeros(steps, dtype=bool)
    returns: List[float] = []
    episode_return = [0.0]

    def on_step(t, state, command):
        info = world.info
        success[t] = is_success(info)
        if not info["reset"]:
            episode_return[0] += info["reward"]
            if info["terminated"] or info["truncated"]:
                returns.append(episode_return[0])
                episode_return[0] = 0.0
        return None

    started = time.perf_counter()
    bc.run(world, agent, steps, seed=seed, on_step=on_step, goal=bc.Goal([goal_mask]))
    seconds = time.perf_counter() - started
    world.close()
    hits = np.flatnonzero(success)
    quarter = steps // 4
    return {"env": case.name, "agent": agent_name, "seed": seed, "steps": steps,
            "successes": int(hits.size),
            "first_success_step": int(hits[0]) + 1 if hits.size else None,
            "successes_per_1000": 1000.0 * hits.size / steps,
            "last_quarter_successes_per_1000": 1000.0 * success[steps - quarter:].sum() / quarter,
            "episodes": len(returns),
            "mean_episode_return": float(np.mean(returns)) if returns else None,
            "seconds": seconds,
            "memory": int(len(agent.engine.library)) if agent_name == "sl" else
                      (int(len(agent.table)) if agent_name == "qlearning" else None),
            "n_bits": int(world.n_bits)}


def summarize(records: List[dict]) -> dict:
    firsts = [r["first_success_step"] for r in records if r["first_success_step"] is not None]
    returns = [r["mean_episode_return"] for r in records if r["mean_episode_return"] is not None]
    return {"seeds": len(records), "seeds_with_success": len(firsts),
            "first_success_median": float(np.median(firsts)) if firsts else None,
            "per_1000_mean": float(np.mean([r["successes_per_1000"] for r in records])),
            "per_1000_sd": float(np.std([r["successes_per_1000"] for r in records], ddof=1)) if len(records) > 1 else 0.0,
            "last_quarter_per_1000_mean": float(np.mean([r["last_quarter_successes_per_1000"] for r in records])),
            "episodes_mean": float(np.mean([r["episodes"] for r in records])),
            "mean_episode_return": float(np.mean(returns)) if returns else None,
            "seconds_per_seed": float(np.mean([r["seconds"] for r in records])),
            "memory_mean": (float(np.mean([r["memory"] for r in records]))
                            if records[0]["memory"] is not None else None)}


def _fmt(value, digits=1, none="-"):
    return none if value is None else f"{value:.{digits}f}"


def table(summaries: Dict[str, Dict[str, dict]], cases, agents) -> str:
    lines = ["| environment | agent | seeds with a success | steps to first success (median) | "
             "successes / 1000 steps (mean, SD) | same, last quarter | episodes | "
             "mean return / episode | memory | s / seed |",
             "|---|---|---|---|---|---|---|---|---|---|"]
    for case in cases:
        for agent in agents:
            s = summaries[case.name][agent]
            memory = "-" if s["memory_mean"] is None else (
                f"{s['memory_mean']:.0f} seq." if agent == "sl" else f"{s['memory_mean']:.0f} states")
            lines.append(f"| {case.name} | {AGENT_LABELS[agent]} | {s['seeds_with_success']}/{s['seeds']} | "
                         f"{_fmt(s['first_success_median'], 0)} | {s['per_1000_mean']:.1f} ({s['per_1000_sd']:.1f}) | "
                         f"{s['last_quarter_per_1000_mean']:.1f} | {s['episodes_mean']:.0f} | "
                         f"{_fmt(s['mean_episode_return'], 2)} | {memory} | {s['seconds_per_seed']:.1f} |")
    return "\n".join(lines)


def main(argv: Optional[List[str]] = None) -> int:
    parser = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    parser.add_argument("--steps", type=int, default=20_000,
                        help="steps per run, the same for every agent (default %(default)s: the "
                             "length of the paper's arm protocol)")
    parser.add_argument("--seeds", type=int, default=5, help="seeds 0..N-1 (default %(default)s)")
    parser.add_argument("--envs", default=None,
                        help="comma-separated Gymnasium ids to keep (default: all of "
                             + ", ".join(sorted({c.env_id for c in ENVS})) + ")")
    parser.add_argument("--agents", default=",".join(AGENTS), help="default: %(default)s")
    parser.add_argument("--json", default=None, metavar="FILE", help="also write all records as JSON")
    args = parser.parse_args(argv)
    if args.steps < 4 or args.seeds < 1:
        parser.error("--steps must be >= 4 and --seeds >= 1")
    try:
        import gymnasium
    except ImportError:
        parser.error('this benchmark needs gymnasium: pip install ".[gym]"')
    cases = [c for c in ENVS if args.envs is None or c.env_id in args.envs.split(",")]
    agents = [a for a in args.agents.split(",") if a]
    for a in agents:
        if a not in AGENTS:
            parser.error(f"unknown agent {a!r}; choose from {', '.join(AGENTS)}")
    if not cases:
        parser.error(f"no environment left; ids: {', '.join(sorted({c.env_id for c in ENVS}))}")

    started = time.perf_counter()
    records, summaries = [], {}
    for case in cases:
        summaries[case.name] = {}
        for agent in agents:
            runs = [run_case(case, agent, seed, args.steps) for seed in range(args.seeds)]
            records += runs
            summaries[case.name][agent] = summarize(runs)
            s = summaries[case.name][agent]
            print(f"{case.name:28s} {AGENT_LABELS[agent]:11s} {s['per_1000_mean']:7.1f} successes/1000 "
                  f"({s['seconds_per_seed']:.1f} s/seed)", file=sys.stderr, flush=True)
    wall = time.perf_counter() - started

    print(table(summaries, cases, agents))
    print(f"\n{args.steps} steps per run, seeds 0-{args.seeds - 1}, {wall:.0f} s wall; gymnasium "
          f"{gymnasium.__version__}, becca_cpp {bc.__version__}")
    command = "python3 benchmarks/bench_gym.py" + (" " + " ".join(sys.argv[1:] if argv is None else argv)
                                                  if (sys.argv[1:] if argv is None else argv) else "")
    print(f"command: {command}")
    if args.json:
        with open(args.json, "w") as f:
            json.dump({"command": command, "steps": args.steps, "seeds": args.seeds, "wall_seconds": wall,
                       "records": records, "summaries": summaries}, f, indent=1)
    return 0


if __name__ == "__main__":
    sys.exit(main())
