"""PCG64Random (becca::agent::PCG64, numpy's generator written anew in C++) draws numpy's numbers.

The C++ learner of issue 34 must draw the Python Agent's stream: np.random.default_rng(seed)
and Generator.random(). These tests compare long runs of draws against numpy itself, for int,
huge-int and list seeds and after importing a numpy state (the Agent's saved rng).
"""

import copy
import pickle

import numpy as np
import pytest

from becca_cpp._core import PCG64Random

SEEDS = [0, 1, 10, 11, 12, 2**32 - 1, 2**32, 2**63 + 5, 2**64 - 1, 2**100 + 3, [1, 2**40, 7], (5, 0), [],
         np.int64(123), np.array([3, 4], dtype=np.uint32)]


def seed_id(seed):
    return repr(seed)[:30]


@pytest.mark.parametrize("seed", SEEDS, ids=seed_id)
def test_random_equals_numpys_generator_for_10000_draws(seed):
    ours = PCG64Random(seed)
    numpy_rng = np.random.default_rng(seed)
    assert ours.state == numpy_rng.bit_generator.state
    expected = numpy_rng.random(10_000)
    got = np.array([ours.random() for _ in range(5_000)] + list(ours.random(5_000)))
    assert np.array_equal(got, expected)  # bit for bit, not approximately
    assert ours.state == numpy_rng.bit_generator.state


@pytest.mark.parametrize("seed", [0, 10, 2**63 + 5], ids=seed_id)
def test_raw_draws_equal_numpys_pcg64(seed):
    assert np.array_equal(PCG64Random(seed).random_raw(10_000), np.random.PCG64(seed).random_raw(10_000))


@pytest.mark.parametrize("seed", [10, 11, 12])
def test_a_numpy_state_continues_here_and_back(seed):
    numpy_rng = np.random.default_rng(seed)
    numpy_rng.random(777)
    numpy_rng.integers(0, 2**32, dtype=np.uint32)  # leaves a buffered 32-bit half in the state
    state = numpy_rng.bit_generator.state
    assert state["has_uint32"] == 1
    ours = PCG64Random.from_state(state)
    assert ours.state == state
    assert np.array_equal(ours.random(10_000), numpy_rng.random(10_000))
    # ... and back: numpy continues from our state
    ours.random(123)
    back = np.random.Generator(np.random.PCG64())
    back.bit_generator.state = ours.state
    assert np.array_equal(back.random(1_000), ours.random(1_000))


def test_setting_the_state_continues_from_it():
    ours = PCG64Random(1)
    ours.state = np.random.PCG64(99).state
    assert np.array_equal(ours.random(100), np.random.default_rng(99).random(100))


def test_advance_and_jumped_equal_numpys():
    for delta in (0, 1, 12345, 2**70 + 1, -1, -(2**80)):
        ours, theirs = PCG64Random(10), np.random.PCG64(10)
        ours.advance(delta)
        theirs.advance(delta)
        assert ours.state == theirs.state, delta
    for jumps in (1, 3, 2**64 - 1):
        assert PCG64Random(10).jumped(jumps).state == np.random.PCG64(10).jumped(jumps).state, jumps
    with pytest.raises(ValueError, match="jumps"):
        PCG64Random(10).jumped(2**64)


def test_pickle_and_copies_continue_the_stream():
    ours = PCG64Random(5)
    ours.random(10)
    for clone in (pickle.loads(pickle.dumps(ours)), copy.deepcopy(ours), copy.copy(ours)):
        assert clone.state == ours.state
        assert clone.random() == PCG64Random.from_state(ours.state).random()
    clone = copy.deepcopy(ours)
    clone.random()
    assert clone.state != ours.state  # a copy, not the same generator


def test_without_a_seed_two_generators_differ():
    assert PCG64Random().state != PCG64Random().state


@pytest.mark.parametrize("seed, error", [(-1, ValueError), ([1, -2], ValueError), (True, TypeError),
                                         (1.5, TypeError), ("10", TypeError), ([1.5], TypeError),
                                         ({1: 2}, TypeError)], ids=seed_id)
def test_a_bad_seed_is_a_python_error_naming_it(seed, error):
    with pytest.raises(error, match="seed"):
        PCG64Random(seed)


@pytest.mark.parametrize("state, match", [
    (None, "state"),
    ({}, "bit_generator"),
    ({"bit_generator": "MT19937"}, "bit_generator"),
    ({"bit_generator": "PCG64", "state": {"state": -1, "inc": 1}, "has_uint32": 0, "uinteger": 0}, r"\['state'\]"),
    ({"bit_generator": "PCG64", "state": {"state": 1, "inc": 2**128}, "has_uint32": 0, "uinteger": 0}, "inc"),
    ({"bit_generator": "PCG64", "state": {"state": 1.0, "inc": 1}, "has_uint32": 0, "uinteger": 0}, r"\['state'\]"),
    ({"bit_generator": "PCG64", "state": {"state": 1, "inc": 1}, "has_uint32": 2, "uinteger": 0}, "has_uint32"),
    ({"bit_generator": "PCG64", "state": {"state": 1, "inc": 1}, "has_uint32": 0, "uinteger": 2**32}, "uinteger"),
    ({"bit_generator": "PCG64", "state": {"state": 1}, "has_uint32": 0, "uinteger": 0}, "inc"),
])
def test_a_bad_state_is_refused_naming_the_field_and_leaves_the_generator(state, match):
    ours = PCG64Random(3)
    before = ours.state
    with pytest.raises((ValueError, TypeError), match=match):
        ours.state = state
    with pytest.raises((ValueError, TypeError), match=match):
        PCG64Random.from_state(state)
    assert ours.state == before


def test_sizes_are_checked():
    ours = PCG64Random(0)
    assert ours.random(0).shape == (0,) and ours.random_raw(3).dtype == np.uint64
    for size in (-1, 2**40):
        with pytest.raises(ValueError, match="size"):
            ours.random(size)
    with pytest.raises(TypeError, match="size"):
        ours.random(1.0)


def test_an_object_made_with_new_alone_raises_type_error():
    with pytest.raises(TypeError, match="never initialised"):
        PCG64Random.__new__(PCG64Random).random()
