"""Nothing crashes, nothing is lost (issue 15): hostile files, paths and arguments.

One test per finding: uninitialised objects, weights that overflow, files written at a wider
width, crafted ids and counters, save paths that are not regular files, temporary files of
killed saves, inputs checked before they are converted, and a waiting thread that must not
hold the GIL.
"""

import os
import resource
import stat
import threading
import time

import numpy as np
import pytest

import becca_cpp as bc
from becca_cpp import _core
from file_layout import COUNT, FIRST_RECORD, NEXT_ID, Layout, put_u64, recrc, widen

N = 8


def bits(*on, n_bits=N):
    state = np.zeros(n_bits, dtype=bool)
    state[list(on)] = True
    return state


# --- Objects made with __new__ (item 3) --------------------------------------------------------


@pytest.mark.parametrize("cls, call", [
    (bc.SequenceLibrary, lambda x: len(x)),
    (bc.SequenceLibrary, lambda x: x.add([bits(0), bits(1)])),
    (bc.SequenceLibrary, lambda x: 3 in x),
    (bc.SequenceLibrary, lambda x: x.to_bytes()),
    (bc.Engine, lambda x: x.observe(bits(0), None)),
    (bc.Engine, lambda x: x.library),
    (bc.Engine, lambda x: repr(x)),
    (bc.Goal, lambda x: x.n_bits),
    (bc.Goal, lambda x: x.masks),
    (bc.Plan, lambda x: x.next_state),
    (bc.SequenceInfo, lambda x: x.weight),
    # the Agent's transforms (held by value: checked() in cpp/bindings/checked.hpp)
    (_core.GoalReplay, lambda x: x.get_state()),
    (_core.GoalReplay, lambda x: x.n_bits),
    (_core.GoalReplay, lambda x: x.groups(bits(0)[None])),
    (_core.GoalReplay, lambda x: x.before_observe(bits(0))),
    (_core.GoalReplay, lambda x: setattr(x, "base_view", None)),
    (_core.GoalReplay, lambda x: repr(x)),
    (_core.LearnedProjection, lambda x: x.get_state()),
    (_core.LearnedProjection, lambda x: x.MAX_GOALS),
    (_core.LearnedProjection, lambda x: setattr(x, "MAX_GOALS", 3)),
    (_core.LearnedProjection, lambda x: x.before_observe(bits(0))),
    (_core.LearnedProjection, lambda x: x.after_observe(bc.Engine(N), "stored")),
    (_core.LearnedProjection, lambda x: repr(x)),
    (_core.CoarseRecordingView, lambda x: x.held),
    (_core.CoarseRecordingView, lambda x: setattr(x, "held", True)),
    (_core.CoarseRecordingView, lambda x: x.before_observe(bits(0), bc.Engine(N), 1)),
    (_core.CoarseRecordingView, lambda x: x.due(1)),
    (_core.CoarseRecordingView, lambda x: repr(x)),
    (_core.ContextProjection, lambda x: x.mask),
    (_core.ContextProjection, lambda x: x.after_observe(bc.Engine(N), "stored")),
    (_core.ContextProjection, lambda x: repr(x)),
    # the bit statistics, pair counts and narrowing (held by value too)
    (bc.BitStatistics, lambda x: x.n_bits),
    (bc.BitStatistics, lambda x: x.observe(bits(0))),
    (bc.BitStatistics, lambda x: x.get_state()),
    (bc.BitStatistics, lambda x: repr(x)),
    (bc.CoActivation, lambda x: x.n_bits),
    (bc.CoActivation, lambda x: x.observe(bits(0))),
    (bc.CoActivation, lambda x: x.pairs()),
    (bc.CoActivation, lambda x: repr(x)),
    (bc.PlanNarrowing, lambda x: x.n_bits),
    (bc.PlanNarrowing, lambda x: x.get_state()),
    (bc.PlanNarrowing, lambda x: repr(x)),
])
def test_an_object_made_with_new_alone_raises_type_error(cls, call):
    with pytest.raises(TypeError, match="never initialised"):
        call(cls.__new__(cls))


def test_an_uninitialised_view_counts_or_statistics_is_refused_as_an_argument():
    commands = bits(N - 1)
    with pytest.raises(TypeError, match="CoarseRecordingView was never initialised"):
        _core.GoalReplay(_core.GoalReplay.default_rule(), N, commands,
                         _core.CoarseRecordingView.__new__(_core.CoarseRecordingView))
    with pytest.raises(TypeError, match="CoActivation was never initialised"):
        _core.CoarseRecordingView(_core.CoarseRecordingView.default_rule(), N, commands,
                                  bc.CoActivation.__new__(bc.CoActivation))
    with pytest.raises(TypeError, match="BitStatistics was never initialised"):
        _core.LearnedProjection(_core.LearnedProjection.default_rule(), N, commands,
                                bc.BitStatistics.__new__(bc.BitStatistics))


def test_an_uninitialised_goal_is_refused_as_an_argument():
    engine = bc.Engine(N)
    with pytest.raises(TypeError, match="never initialised"):
        engine.observe(bits(0), bc.Goal.__new__(bc.Goal))


# --- Weights (item 4) --------------------------------------------------------------------------


def test_weights_saturate_so_a_saved_library_loads_again(tmp_path):
    lib = bc.SequenceLibrary(N, initial_weight=1e308, reinforce_amount=1e308)
    i = lib.add([bits(0), bits(1)])
    lib.reinforce(i)
    lib.add([bits(0), bits(1)])  # a duplicate reinforces as well
    assert np.isfinite(lib.weight(i)) and lib.weight(i) == np.finfo(float).max
    lib.save(tmp_path / "lib.bin")
    assert bc.SequenceLibrary.load(tmp_path / "lib.bin").weight(i) == lib.weight(i)


def test_an_engine_whose_duplicates_overflow_still_saves_a_loadable_file(tmp_path):
    engine = bc.Engine(N, initial_weight=1e308, reinforce_amount=1e308)
    goal = bc.Goal(bits(1))
    for _ in range(3):
        engine.observe(bits(0), goal)
        engine.observe(bits(1), goal)  # stores [0, 1] (then duplicates reinforce it)
    engine.save(tmp_path / "engine.bin")
    loaded = bc.Engine.load(tmp_path / "engine.bin")
    assert all(np.isfinite(loaded.library.weight(i)) for i in loaded.library.ids())


# --- A file written at a wider width (item 5) ---------------------------------------------------


@pytest.mark.parametrize("wider", [256, 1024])
def test_a_file_written_at_a_wider_width_loads_and_plans(tmp_path, wider):
    lib = bc.SequenceLibrary(N)
    lib.add([bits(0), bits(1), bits(2)])
    path = tmp_path / "wide.bin"
    path.write_bytes(widen(lib.to_bytes(), wider))
    loaded = bc.SequenceLibrary.load(path)
    goal = bc.Goal(bits(2))
    assert [p.steps_to_goal for p in loaded.plans(bits(0), goal)] == [2]
    assert loaded.plan_table(bits(0), goal)["steps_to_goal"].tolist() == [2]
    assert loaded.chains(bits(0), goal)[0].steps_to_goal == 2
    assert bc.SequenceLibrary.from_bytes(widen(lib.to_bytes(), wider)).to_bytes() == lib.to_bytes()


# --- Crafted ids and counters (item 6) ----------------------------------------------------------


def library_with(next_id=None, first_id=None, uses=None):
    lib = bc.SequenceLibrary(N)
    lib.add([bits(0), bits(1)])
    data = bytearray(lib.to_bytes())
    if next_id is not None:
        put_u64(data, NEXT_ID, next_id)
    if first_id is not None:
        put_u64(data, FIRST_RECORD, first_id)
    if uses is not None:
        put_u64(data, Layout(bytes(data)).uses(0), uses)
    return recrc(data)


def test_a_huge_sequence_id_does_not_make_the_planner_allocate_by_id(tmp_path):
    # The repro: id 2^33 once made the first agent.step allocate 64 GiB.
    engine = bc.Engine(N)
    engine.library.add([bits(0), bits(1, 7)])
    data = bytearray(engine.to_bytes())
    put_u64(data, NEXT_ID, 2**33 + 1)
    put_u64(data, FIRST_RECORD, 2**33)
    path = tmp_path / "engine.bin"
    path.write_bytes(recrc(data))
    command_mask = bits(6, 7)
    agent = bc.Agent.load(path, command_mask, bits(1), seed=0, exploration=0.0)
    before = resource.getrusage(resource.RUSAGE_SELF).ru_maxrss
    agent.step(bits(0))
    assert agent.engine.following == 2**33
    grown_kib = resource.getrusage(resource.RUSAGE_SELF).ru_maxrss - before
    assert grown_kib < 100_000


@pytest.mark.parametrize("next_id", [2**63, 2**64 - 1])
def test_next_id_beyond_the_int64_range_is_refused(next_id):
    with pytest.raises(ValueError, match="next_id"):
        bc.SequenceLibrary.from_bytes(library_with(next_id=next_id, first_id=next_id - 1))


def test_the_largest_id_comes_back_positive():
    lib = bc.SequenceLibrary.from_bytes(library_with(next_id=2**63 - 1, first_id=2**63 - 2))
    assert lib.ids().tolist() == [2**63 - 2]
    assert (2**63 - 2) in lib


def test_when_every_id_is_used_add_raises_instead_of_wrapping():
    lib = bc.SequenceLibrary.from_bytes(library_with(next_id=2**63 - 1, first_id=2**63 - 2))
    with pytest.raises(OverflowError):
        lib.add([bits(2), bits(3)])
    assert len(lib) == 1


def test_a_counter_beyond_the_int64_range_is_refused():
    with pytest.raises(ValueError, match="counter"):
        bc.SequenceLibrary.from_bytes(library_with(uses=2**64 - 1))
    assert bc.SequenceLibrary.from_bytes(library_with(uses=2**63 - 1)).info(0).uses == 2**63 - 1


def test_a_recording_step_at_its_bound_stays_loadable_after_observing():
    engine = bc.Engine(N, record=True)
    engine.observe(bits(0), None)
    data = bytearray(engine.to_bytes())
    layout = Layout(bytes(data))
    put_u64(data, layout.recording_step, 2**63 - 1)
    engine = bc.Engine.from_bytes(recrc(data))
    engine.observe(bits(1), None)
    engine.observe(bits(0), None)
    assert bc.Engine.from_bytes(engine.to_bytes()).to_bytes() == engine.to_bytes()
    put_u64(data, layout.recording_step, 2**63)
    with pytest.raises(ValueError, match="recording step"):
        bc.Engine.from_bytes(recrc(data))


# --- Save paths (item 7) -----------------------------------------------------------------------


def test_a_nul_byte_in_a_save_path_is_refused(tmp_path):
    with pytest.raises(ValueError, match="NUL"):
        bc.SequenceLibrary(N).save(str(tmp_path / "zz\x00evil"))
    assert os.listdir(tmp_path) == []
    with pytest.raises(ValueError, match="NUL"):
        bc.Engine.load(str(tmp_path / "zz\x00evil"))


def test_saving_over_a_symlink_is_refused_and_keeps_the_link(tmp_path):
    target = tmp_path / "real.bin"
    bc.SequenceLibrary(N).save(target)
    (tmp_path / "link.bin").symlink_to(target)
    with pytest.raises(OSError, match="symbolic link"):
        bc.Engine(N).save(tmp_path / "link.bin")
    assert (tmp_path / "link.bin").is_symlink()


def test_saving_over_a_device_or_a_directory_is_refused(tmp_path):
    with pytest.raises(OSError, match="character device"):
        bc.SequenceLibrary(N).save("/dev/null")
    assert stat.S_ISCHR(os.stat("/dev/null").st_mode)
    (tmp_path / "dir.bin").mkdir()
    with pytest.raises(OSError, match="directory"):
        bc.SequenceLibrary(N).save(tmp_path / "dir.bin")


def test_loading_a_device_is_refused():
    with pytest.raises(OSError, match="not a regular file"):
        bc.SequenceLibrary.load("/dev/zero")


def test_the_next_save_removes_the_temporary_file_of_a_killed_save(tmp_path):
    stale = tmp_path / ".lib.bin.becca-tmp-99999999-7"  # no such process (pid_max <= 2^22)
    stale.write_bytes(b"half a file")
    live = tmp_path / f".lib.bin.becca-tmp-{os.getpid()}-7"  # a save still running
    live.write_bytes(b"in progress")
    bc.SequenceLibrary(N).save(tmp_path / "lib.bin")
    assert not stale.exists() and live.exists()


def test_a_killed_save_leaves_the_old_file_intact(tmp_path):
    # A child process saves a big library again and again and is killed mid-way.
    import multiprocessing as mp

    path = tmp_path / "lib.bin"
    small = bc.SequenceLibrary(N)
    small.add([bits(0), bits(1)])
    small.save(path)
    context = mp.get_context("fork")
    child = context.Process(target=_save_forever, args=(str(path),))
    child.start()
    time.sleep(0.5)
    child.kill()
    child.join()
    loaded = bc.SequenceLibrary.load(path)  # the old or a complete new file, never half of one
    assert len(loaded) in (1, 2000)
    bc.SequenceLibrary(N).save(path)
    assert [p.name for p in tmp_path.iterdir()] == ["lib.bin"]


def _save_forever(path):
    lib = bc.SequenceLibrary(1024)
    rng = np.random.default_rng(0)
    for _ in range(2000):
        lib.add(rng.random((5, 1024)) < 0.05)
    while True:
        lib.save(path)


# --- Inputs checked before they are converted (item 8) ----------------------------------------


def test_a_huge_broadcast_sequence_is_refused_before_it_is_converted():
    lib = bc.SequenceLibrary(1024)
    huge = np.broadcast_to(np.zeros(1024, dtype=bool), (5_000_000, 1024))
    start = time.perf_counter()
    with pytest.raises(ValueError, match="2 to 5 states"):
        lib.add(huge)
    assert time.perf_counter() - start < 0.5
    with pytest.raises(ValueError, match="2 to 5 states"):
        lib.add([bits(0)] * 6)


def test_a_file_bigger_than_its_counts_is_refused_without_reading_it_whole(tmp_path):
    # A valid header and counts followed by 200 MB of zeros: refused as it is streamed, without
    # holding the file in memory.
    lib = bc.SequenceLibrary(N)
    lib.add([bits(0), bits(1)])
    path = tmp_path / "big.bin"
    with open(path, "wb") as f:
        f.write(lib.to_bytes())
        f.truncate(200_000_000)
    before = resource.getrusage(resource.RUSAGE_SELF).ru_maxrss
    with pytest.raises(ValueError):
        bc.SequenceLibrary.load(path)
    assert resource.getrusage(resource.RUSAGE_SELF).ru_maxrss - before < 50_000  # KiB


def test_a_count_larger_than_the_file_is_refused_before_any_allocation():
    data = bytearray(library_with())
    put_u64(data, COUNT, 2**60)
    with pytest.raises(ValueError, match="does not fit"):
        bc.SequenceLibrary.from_bytes(recrc(data))


# --- Threads: waiting for a busy object (item 9) ------------------------------------------------


def test_a_thread_waiting_for_a_busy_library_does_not_hold_the_gil(tmp_path):
    # One thread saves a big library over and over (the mutex held, the GIL released); another
    # calls add() on it and has to wait for the mutex. It must wait without the GIL: a
    # pure-Python thread keeps ticking, with gaps well below the length of one save (holding
    # the GIL while waiting would stall it for most of a save).
    lib = bc.SequenceLibrary(1024)
    rng = np.random.default_rng(0)
    for _ in range(8000):
        lib.add(rng.random((5, 1024)) < 0.05)
    save_seconds = []
    for _ in range(3):
        start = time.perf_counter()
        lib.save(tmp_path / "lib.bin")
        save_seconds.append(time.perf_counter() - start)
    done = threading.Event()
    ticks = []

    def ticker():
        while not done.is_set():
            ticks.append(time.perf_counter())
            time.sleep(0.001)

    def saver():
        while not done.is_set():
            lib.save(tmp_path / "lib.bin")

    def adder():
        while not done.is_set():
            lib.add(rng.random((2, 1024)) < 0.05)

    threads = [threading.Thread(target=f) for f in (ticker, saver, adder)]
    for t in threads:
        t.start()
    time.sleep(1.0)
    done.set()
    for t in threads:
        t.join()
    assert np.diff(ticks).max() < 0.6 * float(np.median(save_seconds))
