"""The agent's behaviour against its golden hashes (scripts/record_goldens.py; issue 34's safety net).

By default the quick set runs (seed 10, 2,000 steps of every world and preset: 36 runs, about
5 s); the full set (seeds 10-12, 8,000 steps: 108 runs, about 45 s of CPU) runs with

    BECCA_FULL_GOLDENS=1 PYTHONPATH=python python -m pytest -q tests/python/agent/test_goldens.py

A failure names the run, the block of 1,000 steps where it first differs and how the counts
changed. A change that is meant to change behaviour re-records the goldens
(``python scripts/record_goldens.py``) and says so in its commit.
"""

from __future__ import annotations

import importlib.util
import os
import pathlib

import pytest

ROOT = pathlib.Path(__file__).resolve().parents[3]
_spec = importlib.util.spec_from_file_location("record_goldens", ROOT / "scripts" / "record_goldens.py")
goldens = importlib.util.module_from_spec(_spec)
_spec.loader.exec_module(goldens)

DATA = goldens.load()
FULL = os.environ.get("BECCA_FULL_GOLDENS", "") not in ("", "0")
SET = "full" if FULL else "quick"
GYM_WORLDS = {"frozenlake", "frozenlake_slippery", "frozenlake8", "cliffwalking", "taxi", "mountaincar", "acrobot",
              "pendulum"}


def test_the_goldens_cover_every_case():
    """Every (world, preset, seed, steps) the script defines today is recorded, and nothing else:
    a new preset or world must be recorded before it can be ported."""
    for name in ("quick", "full"):
        recorded = sorted(goldens.key(e) for e in DATA[name])
        assert recorded == sorted(goldens.cases(name)), name
    assert len(DATA["full"]) == 108 and len(DATA["quick"]) == 36


def test_the_hashes_tell_the_runs_apart():
    """No two runs share a hash (a hash of nothing would be the same for all)."""
    assert len({e["hash"] for e in DATA["full"]}) == len(DATA["full"])
    assert all(e["hash"] == e["prefix"][-1] for e in DATA["full"])  # 8,000 steps are 8 whole blocks


def test_a_changed_run_is_reported_with_its_block():
    """compare() finds a run that differs (here: another seed's run) and names where."""
    expected = next(e for e in DATA["quick"] if e["world"] == "grid" and e["preset"] == "learned")
    other = goldens.run_case("grid", "learned", 11, 2000)
    problem = goldens.compare(expected, other)
    assert problem is not None and "first differs within steps 0-1000" in problem


@pytest.mark.parametrize("expected", DATA[SET], ids=lambda e: f"{e['world']}-{e['preset']}-{e['seed']}-{e['steps']}")
def test_behaviour_equals_the_golden(expected):
    if expected["world"] in GYM_WORLDS:
        pytest.importorskip("gymnasium")
    got = goldens.run_case(*goldens.key(expected))
    problem = goldens.compare(expected, got)
    assert problem is None, problem
