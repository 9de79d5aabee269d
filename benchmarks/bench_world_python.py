"""Movements per second of the arm World seen from Python: one ArmWorld.step call per movement
(eigen and ode), one ArmBatch.step call per n movements, and ArmReachVectorEnv.step (Gymnasium).
Side by side in one run; prints its figures (docs/benchmarks.md, "World").

    python benchmarks/bench_world_python.py [--repeats 5]
"""

import argparse
import statistics
import sys
import time

import numpy as np

import becca_cpp as bc


def per_second(work, movements, repeats):
    rates = []
    for _ in range(repeats):
        started = time.process_time()
        work()
        rates.append(movements / (time.process_time() - started))
    return statistics.median(rates)


def main():
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--repeats", type=int, default=5)
    args = parser.parse_args()
    print(f"command: {' '.join([sys.executable] + sys.argv)}")
    commands = bc.single_bit_commands(bc.ArmWorld().command_mask)[:, :16]
    rng = np.random.default_rng(0)
    picks = rng.integers(0, 17, size=4000)

    for physics, n in (("ode", 400), ("eigen", 4000)):
        world = bc.ArmWorld(seed=0, physics=physics)
        rate = per_second(lambda: [world.step(commands[k]) for k in picks[:n]], n, args.repeats)
        print(f"ArmWorld.step from Python, {physics:5s}: {rate:9.0f} movements/s (cpu)")
    for n_arms in (16, 256):
        batch = bc.ArmBatch(n_arms)
        batch_commands = commands[rng.integers(0, 17, size=(50, n_arms))]
        rate = per_second(lambda: [batch.step(c) for c in batch_commands], 50 * n_arms, args.repeats)
        print(f"ArmBatch.step, {n_arms:4d} arms:        {rate:9.0f} movements/s (cpu)")
    try:
        from becca_cpp.gym import ArmReachEnv, ArmReachVectorEnv
    except ImportError:
        print("(gymnasium missing: no environment figures)")
        return
    env = ArmReachEnv()
    env.reset(seed=0)
    rate = per_second(lambda: [env.step(int(k)) for k in picks[:2000]], 2000, args.repeats)
    print(f"ArmReachEnv.step:                {rate:9.0f} movements/s (cpu)")
    for n_arms in (16, 256):
        vector = ArmReachVectorEnv(n_arms)
        vector.reset(seed=0)
        actions = rng.integers(0, 17, size=(50, n_arms))
        rate = per_second(lambda: [vector.step(a) for a in actions], 50 * n_arms, args.repeats)
        print(f"ArmReachVectorEnv.step, {n_arms:4d} arms: {rate:9.0f} movements/s (cpu)")


if __name__ == "__main__":
    main()
