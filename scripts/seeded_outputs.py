"""Save and compare what seeded runs do, to check that a speed-up changed no behaviour.

    python3 scripts/seeded_outputs.py save before.npz      # with the code before the change
    python3 scripts/seeded_outputs.py save after.npz       # with the code after it
    python3 scripts/seeded_outputs.py compare before.npz after.npz

``save`` runs bc.run on ArmWorld seeds 0 and 1 (half the iterations on subtask A, half on B)
with the paper agent, the context-projection agent of ``becca reach`` (slc), the "named_views"
preset (half as many iterations), the oracle and the random agent, and stores every command,
goal reached, engine event, Planner decision and hand position, and the library sizes.
``compare`` exits with status 1 unless both files hold the same arrays, bit for bit.
"""

from __future__ import annotations

import argparse
import sys

import numpy as np


def _agent(name: str, world, seed: int):
    import becca_cpp as bc
    from becca_cpp import baselines

    if name == "paper":
        return bc.Agent.for_world(world, seed=seed, preset="paper")
    if name == "slc":
        return bc.Agent.for_world(world, seed=seed, preset="paper", context="relative_fine", max_length=16)
    if name == "named_views":
        return bc.Agent.for_world(world, seed=seed, preset="named_views")
    if name == "oracle":
        return baselines.OracleAgent(world)
    return baselines.RandomAgent(world.command_mask, seed=seed)


def save(path: str, iterations: int) -> None:
    import becca_cpp as bc

    arrays = {}
    for name in ("paper", "slc", "named_views", "oracle", "random"):
        for seed in (0, 1):
            world = bc.ArmWorld(seed=seed)
            world.set_task(bc.SUBTASK_A)
            agent = _agent(name, world, 100 + seed)
            n = iterations // 2 if name == "named_views" else iterations
            first = bc.run(world, agent, n // 2, seed=seed)
            world.set_task(bc.SUBTASK_B)
            second = bc.run(world, agent, n - n // 2, reset=False, state=first.final_state)
            key = f"{name}-{seed}"
            arrays[key + "-commands"] = np.concatenate([first.commands, second.commands])
            arrays[key + "-reached"] = np.concatenate([first.reached, second.reached])
            arrays[key + "-hand"] = np.concatenate([first.info["hand"], second.info["hand"]])
            if first.events is not None:
                arrays[key + "-events"] = np.concatenate([first.events, second.events])
                arrays[key + "-decisions"] = np.concatenate([first.decisions, second.decisions])
            if hasattr(agent, "engine"):
                arrays[key + "-library"] = np.array([len(agent.engine.library)])
            print(f"{key}: {int(arrays[key + '-reached'].sum())} goals in {n} iterations", flush=True)
    np.savez_compressed(path, **arrays)


def compare(first: str, second: str) -> int:
    a, b = np.load(first), np.load(second)
    only = sorted(set(a.files) ^ set(b.files))
    differing = [k for k in sorted(set(a.files) & set(b.files))
                 if a[k].dtype != b[k].dtype or not np.array_equal(a[k], b[k])]
    print(f"{len(set(a.files) & set(b.files))} arrays compared; in one file only: {only or 'none'}; "
          f"differing: {differing or 'none'}")
    return 1 if only or differing else 0


def main() -> int:
    parser = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    sub = parser.add_subparsers(dest="what", required=True)
    p = sub.add_parser("save", help="run the seeded agents and save what they did")
    p.add_argument("path")
    p.add_argument("--iterations", type=int, default=3000, help="per run (default %(default)s)")
    p = sub.add_parser("compare", help="exit 1 unless two saved files are identical")
    p.add_argument("first")
    p.add_argument("second")
    args = parser.parse_args()
    if args.what == "save":
        if args.iterations < 4:
            parser.error("--iterations: at least 4")
        save(args.path, args.iterations)
        return 0
    return compare(args.first, args.second)


if __name__ == "__main__":
    sys.exit(main())
