"""Writes the seed corpora of the fuzz targets (tests/fuzz/corpus/, tests/fuzz/corpus_agent/).

    python3 tests/fuzz/make_corpus.py

One small file of each kind and version at each width: libraries at 8, 100 and 300 bits
(widths 64, 256, 1024), a library written at a wider width than it needs, and engines of
version 1 (mid-plan), 2 (recording, with candidates) and 3 (a recording view, max_window).
"""

import pathlib
import sys

import numpy as np

import becca_cpp as bc

sys.path.insert(0, str(pathlib.Path(__file__).resolve().parents[1] / "python" / "helpers"))
from file_layout import widen  # noqa: E402

OUT = pathlib.Path(__file__).resolve().parent / "corpus"


def library(n_bits, seed):
    rng = np.random.default_rng(seed)
    lib = bc.SequenceLibrary(n_bits, capacity=20)
    for length in (2, 3, 5):
        lib.add(rng.random((length, n_bits)) < 0.2)
    ids = lib.ids()
    lib.reinforce(int(ids[0]))
    lib.weaken(int(ids[1]))
    return lib


def engine(n_bits, seed, **params):
    rng = np.random.default_rng(seed)
    e = bc.Engine(n_bits, max_length=4, **params)
    goal = bc.Goal(np.eye(n_bits, dtype=bool)[0])
    for _ in range(40):
        e.observe(rng.random(n_bits) < 0.3, goal)
        if e.following is None:
            plans = e.plans(goal)
            if plans:
                e.follow(plans[0])
    return e


def main():
    OUT.mkdir(exist_ok=True)
    files = {}
    for n_bits in (8, 100, 300):
        files[f"library_{n_bits}.bin"] = library(n_bits, n_bits).to_bytes()
        files[f"engine_v1_{n_bits}.bin"] = engine(n_bits, 1).to_bytes()
        files[f"engine_v2_{n_bits}.bin"] = engine(n_bits, 2, record=True, forget_after=20).to_bytes()
    view = np.zeros(100, dtype=bool)
    view[:50] = True
    files["engine_v3_100.bin"] = engine(100, 3, record=True, max_window=3, record_view=view).to_bytes()
    files["library_8_at_1024.bin"] = widen(library(8, 8).to_bytes(), 1024)
    for name, data in files.items():
        (OUT / name).write_bytes(data)
        print(f"{name}: {len(data)} bytes")
    # The agent file target's corpus (tests/fuzz/fuzz_agent_file.py): a few small agents, as
    # version 1 files (the target's mutator splits that layout; the reference path writes it;
    # version 2, the native path's, is fuzzed by fuzz_native_agent_file.cpp and corpus_native_agent).
    from becca_cpp.agent import ReferenceAgent

    agents = OUT.parent / "corpus_agent"
    agents.mkdir(exist_ok=True)
    for name, params in {"paper": {}, "chains": {"record": True, "chains": True, "capacity": 30}}.items():
        command_mask = np.zeros(12, dtype=bool)
        command_mask[8:] = True
        goal = np.zeros(12, dtype=bool)
        goal[3] = True
        agent = ReferenceAgent(12, command_mask, goal, seed=0, **params)
        rng = np.random.default_rng(0)
        state = np.zeros(12, dtype=bool)
        for _ in range(60):
            command = agent.step(state)
            state = (rng.random(12) < 0.3) & ~command_mask | command
        data = agent.to_bytes()
        (agents / f"agent_{name}.becca").write_bytes(data)
        print(f"corpus_agent/agent_{name}.becca: {len(data)} bytes")


if __name__ == "__main__":
    main()
