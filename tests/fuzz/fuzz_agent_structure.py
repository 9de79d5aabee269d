"""Structure-aware atheris fuzz target for agent files (issue 38).

    python3 tests/fuzz/fuzz_agent_structure.py -runs=2000

Where tests/fuzz/fuzz_agent_file.py mutates the bytes of a file, this target mutates what a
file means. The base files are six agents (grid, corridor and arm; the default and the paper
preset; 300 steps in, so the planner, the narrowing and the recording parts hold state),
made at start-up. atheris's input is read as a list of choices (tests/python/helpers/
agent_file_mutations.py, :func:`mutate`): which base file, and then which fields of its
decoded description to change and how (numbers made extreme, negative or huge, values of
another type, array dtypes, shapes and elements, keys dropped, added or copied, enum strings
made wrong). The file is packed again with correct lengths and checksum.

The property: the file is refused with ValueError, or it loads, runs 50 steps and a
save/load round trip to the same bytes; anything else (another exception, a crash) is a
finding. tests/fuzz/run.sh runs it in .ci/run's bounded fuzz run;
tests/python/agent/test_agent_file_structure_fuzz.py is its bounded, seeded test.
"""

import pathlib
import sys

import atheris

sys.path.insert(0, str(pathlib.Path(__file__).resolve().parents[1] / "python" / "helpers"))

with atheris.instrument_imports():
    import agent_file_mutations as mutations
    import becca_cpp  # noqa: F401  (instrumented: its code is what coverage guides)


class Choices:
    """The part of a numpy Generator's interface that :func:`mutations.mutate` uses, drawing
    from the fuzzer's input, so that a byte changed by atheris changes one choice."""

    def __init__(self, data: bytes):
        self.provider = atheris.FuzzedDataProvider(data)

    def integers(self, low, high=None):
        if high is None:
            low, high = 0, low
        return self.provider.ConsumeIntInRange(int(low), int(high) - 1)

    def random(self):
        return self.provider.ConsumeProbability()


FILES = mutations.base_files()
NAMES = sorted(FILES)
DECODED = {name: mutations.decode(data) for name, data in FILES.items()}


def test_one_input(data: bytes) -> None:
    choices = Choices(data)
    name = NAMES[choices.integers(len(NAMES))]
    description, engine = DECODED[name]
    tree, changes = mutations.mutate(description, choices)
    try:
        mutations.check(mutations.encode(tree, engine), name.split("_")[0])
    except Exception as error:
        print(f"finding: {mutations.describe_case(name, changes)}: {type(error).__name__}: {error}",
              file=sys.stderr)
        raise


def main():
    atheris.Setup(sys.argv, test_one_input)
    atheris.Fuzz()


if __name__ == "__main__":
    main()
