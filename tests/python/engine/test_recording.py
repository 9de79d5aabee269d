"""Continual recording (docs/algorithm.md, "Continual recording"): windows of the observed
stream (2..max_length states) that recur recurrence_threshold times are stored, the candidate
table is bounded by candidate_capacity and forget_after, and with recording off the engine
behaves exactly as before.
"""

import numpy as np
import pytest

import becca_cpp as bc

N_BITS = 16
GOAL = bc.Goal(np.eye(N_BITS, dtype=bool)[15])


def state(*bits):
    s = np.zeros(N_BITS, dtype=bool)
    s[list(bits)] = True
    return s


def stored(lib):
    return [lib.sequence(int(i)).tolist() for i in lib.ids()]


def feed(eng, bits, goal=None):
    return [eng.observe(state(b), goal) for b in bits]


def test_recording_is_off_by_default():
    eng = bc.Engine(N_BITS)
    assert eng.recording == {"record": False, "recurrence_threshold": 2, "candidate_capacity": 4096,
                             "forget_after": 0, "max_window": 0}
    feed(eng, [1, 2, 1, 2, 1, 2])
    assert len(eng.library) == 0 and eng.recorded == 0 and eng.candidate_count == 0


@pytest.mark.parametrize("threshold", [2, 3, 4])
def test_a_window_is_stored_after_it_recurs_threshold_times_not_before(threshold):
    eng = bc.Engine(N_BITS, max_length=2, record=True, recurrence_threshold=threshold)
    for sighting in range(1, threshold + 1):
        feed(eng, [1, 2, 3])  # (1, 2) once per round; (2, 3), (3, 1) too
        if sighting < threshold:
            assert len(eng.library) == 0, sighting
    assert [state(1).tolist(), state(2).tolist()] in stored(eng.library)
    assert [state(2).tolist(), state(3).tolist()] in stored(eng.library)
    assert eng.recorded == len(eng.library) == 2  # (3, 1) has one sighting fewer


def test_windows_of_every_length_up_to_max_length_are_recorded():
    eng = bc.Engine(N_BITS, max_length=3, record=True, recurrence_threshold=2)
    feed(eng, [1, 2, 3, 4, 1, 2, 3])
    lengths = sorted(len(s) for s in stored(eng.library))
    assert lengths == [2, 2, 3]  # (1,2), (2,3), (1,2,3)


def test_capacity_bounds_the_candidate_table():
    eng = bc.Engine(N_BITS, max_length=4, record=True, recurrence_threshold=50, candidate_capacity=7)
    rng = np.random.default_rng(0)
    for _ in range(200):
        eng.observe(rng.random(N_BITS) < 0.3, None)
        assert eng.candidate_count <= 7
    assert eng.candidate_count == 7


def test_a_full_table_forgets_the_least_recently_seen_window():
    # With room for one candidate, (1, 2) is pushed out before it recurs.
    small = bc.Engine(N_BITS, max_length=2, record=True, candidate_capacity=1)
    feed(small, [1, 2, 3, 1, 2])
    assert len(small.library) == 0
    roomy = bc.Engine(N_BITS, max_length=2, record=True, candidate_capacity=3)
    feed(roomy, [1, 2, 3, 1, 2])
    assert len(roomy.library) == 1


def test_forget_after_drops_windows_not_seen_for_longer():
    stream = [1, 2, 10, 11, 12, 13, 1, 2]  # (1, 2) recurs 6 steps later
    forgetful = bc.Engine(N_BITS, max_length=2, record=True, forget_after=5)
    feed(forgetful, stream)
    assert len(forgetful.library) == 0
    patient = bc.Engine(N_BITS, max_length=2, record=True, forget_after=6)
    feed(patient, stream)
    assert len(patient.library) == 1


def test_forget_after_bounds_the_table_by_the_steps_it_covers():
    eng = bc.Engine(N_BITS, max_length=2, record=True, recurrence_threshold=100, forget_after=3)
    feed(eng, list(range(15)) * 2)
    assert eng.candidate_count == 4  # one new window per step, the last 4 steps kept


def test_recording_off_gives_identical_behaviour():
    rng = np.random.default_rng(5)
    stream = [rng.random(N_BITS) < 0.25 for _ in range(300)]
    for s in stream[::7]:
        s[15] = True  # goal now and then
    plain = bc.Engine(N_BITS)
    off = bc.Engine(N_BITS, record=False, recurrence_threshold=1, candidate_capacity=3, forget_after=2)
    for s in stream:
        assert plain.observe(s, GOAL) == off.observe(s, GOAL)
        plans = plain.plans(GOAL)
        if plans:
            plain.follow(plans[0])
            off.follow(off.plans(GOAL)[0])
    assert stored(plain.library) == stored(off.library)
    assert [plain.library.weight(int(i)) for i in plain.library.ids()] == \
        [off.library.weight(int(i)) for i in off.library.ids()]
    assert off.recorded == 0


def test_recording_does_not_change_the_events():
    rng = np.random.default_rng(2)
    stream = [rng.random(N_BITS) < 0.25 for _ in range(100)]
    plain, recording = bc.Engine(N_BITS), bc.Engine(N_BITS, record=True)
    events = [(plain.observe(s, GOAL), recording.observe(s, GOAL)) for s in stream]
    assert all(a == b for a, b in events)


def test_recorded_windows_make_chains_through_routine_transitions():
    # A route 1 -> 2 -> 3 -> goal walked twice is recorded; a chain from 1 then exists.
    eng = bc.Engine(N_BITS, max_length=2, record=True)
    for _ in range(2):
        feed(eng, [1, 2, 3, 15, 9], GOAL)
    eng.observe(state(1), GOAL)
    chains = eng.chains(GOAL, max_hops=3)
    assert chains and chains[0].steps_to_goal == 3


def test_engine_file_keeps_the_recording_state(tmp_path):
    eng = bc.Engine(N_BITS, max_length=3, record=True, recurrence_threshold=3, candidate_capacity=20,
                    forget_after=9)
    feed(eng, [1, 2, 1, 2, 1, 2, 4])
    path = tmp_path / "engine.bin"
    eng.save(path)
    loaded = bc.Engine.load(path)
    assert loaded.recording == eng.recording
    assert (loaded.recorded, loaded.candidate_count) == (eng.recorded, eng.candidate_count)
    for b in [1, 2, 4, 1]:
        eng.observe(state(b), None)
        loaded.observe(state(b), None)
    assert stored(loaded.library) == stored(eng.library)
    assert loaded.recorded == eng.recorded


def test_an_engine_without_recording_still_writes_format_version_1(tmp_path):
    eng = bc.Engine(N_BITS)
    feed(eng, [1, 2])
    path = tmp_path / "engine.bin"
    eng.save(path)
    assert int.from_bytes(path.read_bytes()[8:12], "little") == 1


@pytest.mark.parametrize("kwargs", [{"recurrence_threshold": 0}, {"candidate_capacity": 0},
                                    {"candidate_capacity": 2**31 + 1}, {"forget_after": -1}])
def test_bad_recording_parameters_raise_value_error_naming_them(kwargs):
    with pytest.raises(ValueError, match=next(iter(kwargs))):
        bc.Engine(N_BITS, record=True, **kwargs)
