"""Record the golden hashes of the agent's behaviour: the safety net of the C++ port (issue 34).

    python scripts/record_goldens.py                 # rewrites tests/python/goldens/agent_goldens.json
    python scripts/record_goldens.py --check         # recomputes every entry and compares (exit 1 on a change)
    python scripts/record_goldens.py --check --set quick

Every preset of ``bc.agent.PRESETS`` that applies to a world runs on that world: ``paper`` and
``learned`` on the 14 suite worlds (``becca_cpp.worlds.SUITE``), ``two_rooms`` and the arm
(``bc.ArmWorld``, subtask A); ``named_views`` only on the arm (it needs the Table I groups of
ArmWorld's layout). Each run is ``bc.run(world, agent, steps, seed=seed)`` -- the loop of the
experiments -- on a world made with seed ``seed`` and an agent ``Agent.for_world(world,
seed=seed, preset=preset)``.

One more world, ``arm_goals``, covers what a fixed goal never runs (the goal setter, the goal
replay, the per-goal counts of the learned projection): the arm as above, but the agent's goal
becomes the novel goal ``joints_15_125`` of ``becca goals`` (shoulder 15, elbow 125 degrees)
from step 1,000 and the world's reach goal again from step 5,000 (set between two steps of the
same bc.run, through its on_step).

A run's hash is the sha256 of, per step, the command (packed bits), the engine's event
(``agent.last_event``), the Planner's decision (``agent.last_decision``), the plan id it started
or continued (``agent.planner.last_plan_id``, -1 for none) and whether the goal was reached.
``prefix`` holds the digest of the first 1000, 2000, ... steps, so a changed run tells where it
first differs. Two sets are recorded: ``full`` (seeds 10-12, 8,000 steps) and ``quick`` (seed
10, 2,000 steps; tests/python/agent/test_goldens.py checks it by default, the full set with
BECCA_FULL_GOLDENS=1). A quick run is recorded on its own and must equal the 2,000-step prefix
of the full run of seed 10: two separate runs of one case agree, or the recording stops.
"""

from __future__ import annotations

import argparse
import hashlib
import json
import pathlib
import platform
import sys
import time
from typing import Dict, Iterator, List, Optional, Tuple

import numpy as np

ROOT = pathlib.Path(__file__).resolve().parent.parent
GOLDENS = ROOT / "tests" / "python" / "goldens" / "agent_goldens.json"

SETS = {"full": {"seeds": (10, 11, 12), "steps": 8000}, "quick": {"seeds": (10,), "steps": 2000}}
PREFIX_EVERY = 1000
VERSION = 1


# arm_goals: (step from which the goal applies, goal) -- "novel": becca goals' joints_15_125,
# "reach": the world's own goal_mask()
GOAL_SWITCHES = ((1000, "novel"), (5000, "reach"))
NOVEL_GOAL = ("joints", (15.0, 125.0))


def worlds() -> Tuple[str, ...]:
    """The worlds the goldens run: the suite, the held-out world, the arm and the arm with goal changes."""
    from becca_cpp import worlds as suite
    return tuple(suite.SUITE) + tuple(suite.HELD_OUT) + ("arm", "arm_goals")


def presets_for(world_name: str) -> Tuple[str, ...]:
    """The presets of PRESETS that apply to ``world_name`` ("named_views" needs the arm's layout)."""
    from becca_cpp.agent import PRESETS
    return tuple(p for p in PRESETS if p != "named_views" or world_name in ("arm", "arm_goals"))


def cases(set_name: str) -> Iterator[Tuple[str, str, int, int]]:
    """(world, preset, seed, steps) of every run of the set ``set_name``."""
    spec = SETS[set_name]
    for world_name in worlds():
        for preset in presets_for(world_name):
            for seed in spec["seeds"]:
                yield world_name, preset, seed, spec["steps"]


def make_world(world_name: str, seed: int):
    """The world ``world_name`` of world seed ``seed``."""
    import becca_cpp as bc
    if world_name in ("arm", "arm_goals"):
        world = bc.ArmWorld(seed=seed)
        world.set_task(bc.SUBTASK_A)
        return world
    from becca_cpp import worlds as suite
    return suite.make(world_name, seed)


def run_case(world_name: str, preset: str, seed: int, steps: int) -> dict:
    """Run one case through bc.run and return its entry (hash, prefix digests, counts)."""
    return timed_case(world_name, preset, seed, steps)[0]


def timed_case(world_name: str, preset: str, seed: int, steps: int) -> Tuple[dict, float]:
    """run_case's entry and the seconds bc.run took."""
    import becca_cpp as bc

    world = make_world(world_name, seed)
    agent = bc.Agent.for_world(world, seed=seed, preset=preset)
    digest = hashlib.sha256()
    prefix: List[str] = []
    plan_ids: List[int] = []

    switches = {}
    if world_name == "arm_goals":
        from becca_cpp.experiments.goals import goal_masks
        goals = {"novel": bc.Goal(goal_masks(world, *NOVEL_GOAL)), "reach": bc.Goal(world.goal_mask())}
        switches = {step: goals[name] for step, name in GOAL_SWITCHES}

    def on_step(t, state, command):
        plan = agent.planner.last_plan_id
        plan_ids.append(-1 if plan is None else int(plan))
        if t + 1 in switches:  # the agent's step t + 1 sees the new goal
            agent.goal = switches[t + 1]

    started = time.perf_counter()
    record = bc.run(world, agent, steps, seed=seed, on_step=on_step)
    seconds = time.perf_counter() - started
    close = getattr(world, "close", None)
    if callable(close):
        close()
    if len(record) != steps or len(plan_ids) != steps:
        raise RuntimeError(f"{world_name}/{preset}/{seed}: the run stopped after {len(record)} of {steps} steps")
    commands = np.packbits(np.asarray(record.commands, dtype=bool), axis=1)
    for t in range(steps):
        digest.update(commands[t].tobytes())
        digest.update(f"|{record.events[t]}|{record.decisions[t]}|{plan_ids[t]}|{int(record.reached[t])}\n"
                      .encode())
        if (t + 1) % PREFIX_EVERY == 0:
            prefix.append(digest.copy().hexdigest())
    kinds, counts = np.unique(record.decisions, return_counts=True)
    return {"world": world_name, "preset": preset, "seed": seed, "steps": steps, "hash": digest.hexdigest(),
            "prefix": prefix, "reached": int(record.reached.sum()),
            "decisions": {str(k): int(c) for k, c in zip(kinds, counts)},
            "library": len(agent.engine.library)}, seconds


def key(entry: dict) -> Tuple[str, str, int, int]:
    return entry["world"], entry["preset"], int(entry["seed"]), int(entry["steps"])


def load(path: pathlib.Path = GOLDENS) -> dict:
    return json.loads(path.read_text())


def compare(expected: dict, got: dict) -> Optional[str]:
    """None when ``got`` matches the recorded ``expected`` entry, else what differs."""
    if got["hash"] == expected["hash"]:
        return None
    first = next((i for i, (a, b) in enumerate(zip(expected["prefix"], got["prefix"])) if a != b), None)
    where = (f"first differs within steps {first * PREFIX_EVERY}-{(first + 1) * PREFIX_EVERY}"
             if first is not None else "differs after the last whole block")
    return (f"{got['world']}/{got['preset']} seed {got['seed']}, {got['steps']} steps: {where}; "
            f"reached {expected['reached']} -> {got['reached']}, decisions {expected['decisions']} -> "
            f"{got['decisions']}")


def record(out: pathlib.Path) -> None:
    started = time.perf_counter()
    full: Dict[tuple, dict] = {}
    entries: Dict[str, List[dict]] = {"full": [], "quick": []}
    for case in cases("full"):
        entry, run_seconds = timed_case(*case)
        full[key(entry)] = entry
        entries["full"].append(entry)
        print(f"full  {case[0]:20s} {case[1]:8s} {case[2]}: {entry['reached']:5d} reached, {run_seconds:6.1f} s",
              file=sys.stderr, flush=True)
    for case in cases("quick"):
        entry = run_case(*case)
        long_run = full[(case[0], case[1], case[2], SETS["full"]["steps"])]
        index = case[3] // PREFIX_EVERY - 1
        if entry["prefix"] != long_run["prefix"][: index + 1]:
            raise RuntimeError(f"{case}: a {case[3]}-step run is not the prefix of the "
                               f"{SETS['full']['steps']}-step run (the run is not deterministic)")
        entries["quick"].append(entry)
        print(f"quick {case[0]:20s} {case[1]:8s} {case[2]}: agrees with the full run's prefix", file=sys.stderr,
              flush=True)
    seconds = time.perf_counter() - started
    import becca_cpp as bc
    try:
        import gymnasium
        gymnasium_version = gymnasium.__version__
    except ImportError:  # the gym worlds need it: record() stops before here without it
        gymnasium_version = None
    data = {"version": VERSION,
            "what": "sha256 of the commands, events, decisions, plan ids and reaches of bc.run "
                    "(scripts/record_goldens.py)",
            "recorded_with": {"becca_cpp": bc.__version__, "numpy": np.__version__,
                              "gymnasium": gymnasium_version, "python": platform.python_version(),
                              "seconds": round(seconds, 1)},
            "sets": {name: {"seeds": list(SETS[name]["seeds"]), "steps": SETS[name]["steps"]} for name in SETS},
            "quick": entries["quick"], "full": entries["full"]}
    out.parent.mkdir(parents=True, exist_ok=True)
    out.write_text(json.dumps(data, indent=1) + "\n")
    print(f"wrote {out}: {len(entries['full'])} full and {len(entries['quick'])} quick runs in {seconds:.0f} s",
          file=sys.stderr)


def check(path: pathlib.Path, set_name: str) -> int:
    data = load(path)
    failures = []
    for expected in data[set_name]:
        got = run_case(*key(expected))
        problem = compare(expected, got)
        print(f"{'ok  ' if problem is None else 'FAIL'} {expected['world']} {expected['preset']} {expected['seed']}",
              file=sys.stderr, flush=True)
        if problem:
            failures.append(problem)
    for problem in failures:
        print(problem, file=sys.stderr)
    return 1 if failures else 0


def main(argv=None) -> int:
    parser = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    parser.add_argument("--out", type=pathlib.Path, default=GOLDENS)
    parser.add_argument("--check", action="store_true", help="recompute and compare instead of recording")
    parser.add_argument("--set", choices=tuple(SETS), default="full", help="the set --check recomputes")
    args = parser.parse_args(argv)
    if args.check:
        return check(args.out, args.set)
    record(args.out)
    return 0


if __name__ == "__main__":
    sys.exit(main())
