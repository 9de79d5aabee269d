"""benchmarks/profile_default_step.py runs the default agent unchanged and prints its step's parts."""

import pytest

import benchmark_scripts
from becca_cpp.experiments.worlds import run_one


def load_script():
    return benchmark_scripts.load("profile_default_step")


def test_profile_prints_every_decision_with_its_parts(capsys):
    script = load_script()
    assert script.main(["corridor", "--seed", "0", "--steps", "400"]) == 0
    out = capsys.readouterr().out
    header = next(line for line in out.splitlines() if line.startswith("| decision |"))
    assert [c.strip() for c in header.strip("|").split("|")][3:] == list(script.PARTS)
    rows = [line for line in out.splitlines() if line.startswith("| ") and not line.startswith("| decision")]
    kinds = {line.split("|")[1].strip() for line in rows}
    assert "explore_unfamiliar" in kinds and len(kinds) >= 3
    shares = [float(line.split("|")[2].strip().rstrip("%")) for line in rows]
    assert sum(shares) == pytest.approx(100.0, abs=0.5)
    assert "The slowest 1%" in out and out.rstrip().endswith("--steps 400")


def test_profile_wrappers_leave_the_agent_unchanged(capsys):
    # The wrapped agent makes the decisions the suite's agent makes: same library at the end.
    load_script().main(["corridor", "--seed", "1", "--steps", "500"])
    first = capsys.readouterr().out.splitlines()[0]
    library = run_one(("corridor", "default", 1, 500))["library"]
    assert f"library {library}:" in first


def test_profile_rejects_an_unknown_world_and_bad_numbers():
    script = load_script()
    for argv in (["nowhere"], ["corridor", "--steps", "0"], ["corridor", "--work-budget", "-1"]):
        with pytest.raises(SystemExit):
            script.main(argv)
