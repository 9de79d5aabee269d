"""Round 18's screen (issue 36): the default and one-change variants, against the ceiling.

Usage (from the worktree, PYTHONPATH=python):
    python docs/lab/runs/ceiling-targets/screen.py ceiling SEEDS PROTOCOLS
    python docs/lab/runs/ceiling-targets/screen.py variants NAMES SEEDS PROTOCOLS
SEEDS like 0-4 or 10-19, PROTOCOLS like paper,changes, NAMES like default,disc06 or all.
Appends one JSON line per (agent, variant, seed, protocol) to ceiling.jsonl / runs.jsonl here,
skipping the lines already there. The rule and the results: README.md beside this file.
"""

from __future__ import annotations

import json
import sys
import time
from pathlib import Path

import becca_cpp as bc
from becca_cpp.agent import GOAL_REPLAY, LEARNED_CONTEXT
from becca_cpp.experiments import reach

HERE = Path(__file__).resolve().parent

# name -> (overrides of make_agent("reach", "default", ...), the same as JSON for the record)
VARIANTS = {
    "default": {},
    "disc06": {"discount": 0.6},
    "disc09": {"discount": 0.9},
    "hl1000": {"exploration": {"start": 0.3, "end": 0.0, "half_life": 1000.0}},
    "hl4000": {"exploration": {"start": 0.3, "end": 0.0, "half_life": 4000.0}},
    "len12": {"max_length": 12},
    "win8": {"max_window": 8},
    "hops4": {"max_hops": 4},
    "wf03": {"weaken_factor": 0.3},
    "fw05": {"failure_weight": 0.5},
    "rec0005": {"learned_context": {**LEARNED_CONTEXT, "min_recurrence": 0.0005}},
    "maxf09": {"learned_context": {**LEARNED_CONTEXT, "max_frequency": 0.9}},
    "narrow0": {"learned_context": {**LEARNED_CONTEXT, "narrow_after": 0}},
    "replay2k": {"goal_replay": {**GOAL_REPLAY, "history": 2048}},
    # addendum 1 (README.md): the rule's second stage, and one combination for information only
    "hops4_hl1000": {"max_hops": 4, "exploration": {"start": 0.3, "end": 0.0, "half_life": 1000.0}},
    "win8_hops4": {"max_window": 8, "max_hops": 4},
}


def overrides(spec: dict) -> dict:
    out = dict(spec)
    if isinstance(out.get("exploration"), dict):
        out["exploration"] = bc.ExplorationSchedule(**out["exploration"])
    return out


def seeds(text: str):
    a, _, b = text.partition("-")
    return list(range(int(a), int(b or a) + 1))


def done(path: Path):
    if not path.exists():
        return set()
    return {(r["variant"], r["seed"], r["protocol"]) for r in map(json.loads, path.read_text().splitlines())}


def run(agent: str, variant: str, seed: int, protocol: str, path: Path, options: dict) -> None:
    started = time.perf_counter()
    job = reach.Job(agent, seed, reach.Protocol.named(protocol), record_paths=False,
                    agent_options=tuple(overrides(options).items()))
    record = reach.run_job(job)
    line = {"agent": agent, "variant": variant, "seed": seed, "protocol": protocol, "overrides": options,
            "goals_per_block": record["goals_per_block"], "agent_seconds": round(record["agent_seconds"], 3),
            "seconds": round(time.perf_counter() - started, 2)}
    with path.open("a") as f:
        f.write(json.dumps(line) + "\n")
    print(variant, seed, protocol, line["seconds"], "s", flush=True)


def main(argv):
    if argv[0] == "ceiling":
        path = HERE / "ceiling.jsonl"
        jobs = [("ceiling", "ceiling", {}, s, p) for p in argv[2].split(",") for s in seeds(argv[1])]
    else:
        path = HERE / "runs.jsonl"
        names = list(VARIANTS) if argv[1] == "all" else argv[1].split(",")
        jobs = [("default", n, VARIANTS[n], s, p) for n in names for p in argv[3].split(",") for s in seeds(argv[2])]
    finished = done(path)
    for agent, variant, options, seed, protocol in jobs:
        if (variant, seed, protocol) not in finished:
            run(agent, variant, seed, protocol, path, options)


if __name__ == "__main__":
    main(sys.argv[1:])
