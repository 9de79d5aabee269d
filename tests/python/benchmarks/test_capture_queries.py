"""benchmarks/capture_queries.py writes a library and query file bench_chain_replay can read."""

from pathlib import Path

import numpy as np

import becca_cpp as bc
import benchmark_scripts


def load_script():
    return benchmark_scripts.load("capture_queries")


def test_capture_writes_the_library_and_every_query_of_the_recorded_steps(tmp_path):
    out = str(tmp_path / "corridor")
    assert load_script().main(["corridor", "--skip", "300", "--steps", "200", "--out", out]) == 0
    library = bc.SequenceLibrary.load(out + ".lib")
    assert len(library) > 0
    lines = Path(out + ".queries").read_text().splitlines()
    n_bits = int(lines[0].split()[1])
    assert lines[0].startswith("N ") and n_bits == library.n_bits
    assert lines[1].startswith("M ")
    queries = lines[2:]
    # At most one plan query per step (the closed-loop step's while a plan is followed), chain
    # searches on some steps.
    assert 0 < sum(q.startswith("P ") for q in queries) <= 200
    assert all(q[0] in "CP" for q in queries)
    for q in queries:
        state, goal = q[2:].split(";")
        bits = [int(b) for b in state.split()] + [int(b) for part in goal.split("|") for b in part.split()]
        assert all(0 <= b < n_bits for b in bits)
        assert all(part.split() for part in goal.split("|"))  # every goal mask has a bit


def test_recording_leaves_the_run_unchanged(tmp_path):
    # The recording wrapper only reads: the agent's commands are the same as without it.
    from becca_cpp import worlds
    from becca_cpp.experiments.worlds import agent_seed, make_agent

    def commands(record):
        world = worlds.CASES["corridor"].make(10)
        agent = make_agent("default", world, agent_seed(10, "default"))
        lines = []
        if record:  # on bc.Agent's Python reference path, as capture_queries.py records
            from becca_cpp.agent import ReferenceAgent
            agent = ReferenceAgent.from_bytes(agent.to_bytes())
            choose = agent.planner.choose
            recording = load_script().RecordingEngine(agent.engine, lines)
            agent.planner.choose = lambda engine, *rest: choose(recording, *rest)
        state = world.reset(seed=10)
        out = []
        for _ in range(400):
            command = agent.step(state)
            out.append(np.asarray(command, dtype=bool).copy())
            state = world.step(command)
        return np.array(out), lines

    plain, _ = commands(False)
    recorded, lines = commands(True)
    assert any(line.startswith("P ") for line in lines)
    np.testing.assert_array_equal(plain, recorded)
