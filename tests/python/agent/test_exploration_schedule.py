"""The C++ ExplorationSchedule (becca::agent, _core.ExplorationSchedule) gives the Python one's
numbers (planner.py's bc.ExplorationSchedule, what the Planner uses today) bit for bit."""

import pickle

import numpy as np
import pytest
from hypothesis import given, settings
from hypothesis import strategies as st

import becca_cpp as bc
from becca_cpp import _core
from becca_cpp.agent import PRESETS

# The schedules the agents use: the Planner's default, the "learned" preset's, the corridor's.
SCHEDULES = [(0.3, 0.05, 2000.0), (PRESETS["learned"]["exploration"].start, PRESETS["learned"]["exploration"].end,
                                   PRESETS["learned"]["exploration"].half_life), (0.1, 0.1, 1.0), (1.0, 0.0, 1.0)]


@pytest.mark.parametrize("start, end, half_life", SCHEDULES)
def test_every_step_of_a_long_run_equals_python(start, end, half_life):
    ours, theirs = _core.ExplorationSchedule(start, end, half_life), bc.ExplorationSchedule(start, end, half_life)
    steps = list(range(100_000)) + [10**6, 10**9, 2**53 + 1, 2**63]
    assert [ours(t) for t in steps] == [theirs(t) for t in steps]


@settings(max_examples=300, deadline=None)
@given(start=st.floats(0.0, 1.0), end=st.floats(0.0, 1.0),
       half_life=st.floats(1e-300, 1e300), steps=st.lists(st.integers(0, 2**64 - 1), min_size=1, max_size=20))
def test_any_schedule_equals_python_and_reads_the_same(start, end, half_life, steps):
    ours, theirs = _core.ExplorationSchedule(start, end, half_life), bc.ExplorationSchedule(start, end, half_life)
    assert [ours(t) for t in steps] == [theirs(t) for t in steps]
    assert repr(ours) == repr(theirs)


def test_the_defaults_are_pythons():
    ours, theirs = _core.ExplorationSchedule(), bc.ExplorationSchedule()
    assert (ours.start, ours.end, ours.half_life) == (theirs.start, theirs.end, theirs.half_life)
    assert repr(_core.ExplorationSchedule.constant(0.2)) == repr(bc.ExplorationSchedule.constant(0.2))


@pytest.mark.parametrize("kwargs, name", [({"start": 1.5}, "start"), ({"start": -0.0001}, "start"),
                                          ({"end": float("nan")}, "end"), ({"half_life": 0.0}, "half_life"),
                                          ({"half_life": float("inf")}, "half_life"), ({"half_life": -5}, "half_life")])
def test_invalid_parameters_are_value_errors_naming_them_as_python_does(kwargs, name):
    with pytest.raises(ValueError, match=f"ExplorationSchedule.{name}:") as ours:
        _core.ExplorationSchedule(**kwargs)
    with pytest.raises(ValueError) as theirs:
        bc.ExplorationSchedule(**kwargs)
    assert str(ours.value).split(", got")[0] == str(theirs.value).split(", got")[0]


def test_pickles_and_refuses_a_bad_state():
    schedule = _core.ExplorationSchedule(0.4, 0.01, 123.0)
    copy = pickle.loads(pickle.dumps(schedule))
    assert repr(copy) == repr(schedule) and copy(77) == schedule(77)
    with pytest.raises(ValueError, match="half_life"):
        _core.ExplorationSchedule.__new__(_core.ExplorationSchedule).__setstate__((0.3, 0.05, -1.0))


def test_a_step_must_be_a_non_negative_int():
    with pytest.raises(TypeError):
        _core.ExplorationSchedule()(-1)
    assert _core.ExplorationSchedule()(np.int64(5)) == bc.ExplorationSchedule()(5)
