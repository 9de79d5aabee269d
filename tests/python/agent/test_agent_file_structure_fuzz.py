"""A bounded, seeded run of the structure-aware agent-file fuzzer (tests/python/helpers/
agent_file_mutations.py; the atheris target tests/fuzz/fuzz_agent_structure.py runs longer
campaigns in .ci/run): files of six agents (grid, corridor and arm; default and paper
presets; 300 steps in) are decoded, their descriptions mutated where they have meaning, and
packed again with a valid checksum. Each must be refused with ValueError, or load, run 50
steps and survive a save/load round trip.
"""

import numpy as np
import pytest

import agent_file_mutations as mutations

CASES = 400  # per seed; about 6 s each


@pytest.mark.parametrize("seed", [0, 1])
def test_a_mutated_agent_file_is_refused_or_loads_and_runs(seed):
    files = mutations.base_files()
    names = sorted(files)
    rng = np.random.default_rng(seed)
    outcomes = {"refused": 0, "ran": 0}
    for case in range(CASES):
        name = names[case % len(names)]
        description, engine = mutations.decode(files[name])
        tree, changes = mutations.mutate(description, rng)
        try:
            outcomes[mutations.check(mutations.encode(tree, engine), name.split("_")[0])] += 1
        except Exception as error:
            raise AssertionError(f"case {case}, {mutations.describe_case(name, changes)}: "
                                 f"{type(error).__name__}: {error}") from error
    # The mutations reach both outcomes: files refused, and files that load and run.
    assert outcomes["refused"] > 0 and outcomes["ran"] > 0, outcomes
