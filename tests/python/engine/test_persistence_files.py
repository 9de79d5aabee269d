"""Saving and loading the library and the engine (docs/file-formats.md).

A loaded object must be indistinguishable from the saved one (contents, parameters, the next
id, the engine's history and the plan it was following). A damaged file - truncated anywhere,
any byte changed, a wrong magic, version or width - must raise ValueError or OSError with a
message, never crash and never half-load. Saving is atomic: a failed save leaves the old file
as it was and no temporary file behind.
"""

import os
import pathlib
import shutil
import stat
import struct
import tempfile
import zlib

import numpy as np
import pytest

import becca_cpp as bc

LOAD_ERRORS = (ValueError, OSError)


def bits(n_bits, *on):
    state = np.zeros(n_bits, dtype=bool)
    state[list(on)] = True
    return state


def small_library(n_bits=8, **params):
    lib = bc.SequenceLibrary(n_bits, **params)
    a = lib.add([bits(n_bits, 0), bits(n_bits, 1), bits(n_bits, n_bits - 1)])
    b = lib.add([bits(n_bits, 0, 2), bits(n_bits, 3)])
    lib.add([bits(n_bits, 4), bits(n_bits, 5), bits(n_bits, 6)])
    lib.reinforce(a)
    lib.weaken(b)
    lib.remove(2)  # the next id (3) must survive the round trip
    return lib


def engine_mid_plan(n_bits=8):
    """An engine with a history, a library, and a plan being followed one step in."""
    eng = bc.Engine(n_bits, max_length=4, reinforce_amount=0.5)
    goal = bc.Goal([bits(n_bits, n_bits - 1)])
    for state in (bits(n_bits, 2), bits(n_bits, 0), bits(n_bits, n_bits - 1)):
        eng.observe(state, goal)  # stores [2, 0, goal]
    eng.library.add([bits(n_bits, 0), bits(n_bits, 1), bits(n_bits, 3), bits(n_bits, n_bits - 1)])
    eng.observe(bits(n_bits, 0, 5), goal)
    eng.follow(1, 3)
    eng.observe(bits(n_bits, 1), goal)
    return eng, goal


def library_contents(lib):
    out = []
    for sid in lib.ids().tolist():
        info = lib.info(sid)
        out.append((sid, lib.sequence(sid).tolist(), info.weight, info.length, info.uses,
                    info.successes, info.failures))
    return out


def assert_same_library(a, b):
    assert a.n_bits == b.n_bits
    assert a.max_length == b.max_length
    assert a.params == b.params
    assert library_contents(a) == library_contents(b)


def assert_same_engine(a, b):
    assert_same_library(a.library, b.library)
    np.testing.assert_array_equal(a.history(), b.history())
    assert a.following == b.following
    assert a.steps_followed == b.steps_followed


def load_must_fail(loader, path):
    """Loading must raise a clear error; returns the exception for further checks."""
    with pytest.raises(LOAD_ERRORS) as caught:
        loader(str(path))
    assert str(caught.value), "error without a message"
    return caught.value


# ---------------------------------------------------------------------------------------------
# Round trips
# ---------------------------------------------------------------------------------------------


@pytest.mark.parametrize("n_bits", [1, 8, 64, 65, 246, 256, 257, 1024])
def test_library_round_trip_keeps_contents_at_every_width(tmp_path, n_bits):
    lib = bc.SequenceLibrary(n_bits)
    lib.add([bits(n_bits, n_bits - 1), bits(n_bits, 0, n_bits - 1)])
    lib.add([np.ones(n_bits, dtype=bool), np.ones(n_bits, dtype=bool), bits(n_bits, 0)])
    lib.weaken(1)
    path = tmp_path / "lib.bin"
    lib.save(str(path))
    loaded = bc.SequenceLibrary.load(str(path))
    assert_same_library(lib, loaded)


def test_library_round_trip_keeps_params(tmp_path):
    params = {"max_length": 9, "initial_weight": 2.5, "reinforce_amount": 0.125,
              "weaken_factor": 0.3, "drop_threshold": 0.7, "capacity": 17}
    lib = bc.SequenceLibrary(12, **params)
    path = tmp_path / "lib.bin"
    lib.save(str(path))
    loaded = bc.SequenceLibrary.load(str(path))
    for name, value in params.items():
        assert loaded.params[name] == value, name
    assert loaded.max_length == 9


def test_library_round_trip_of_an_empty_library(tmp_path):
    lib = bc.SequenceLibrary(5)
    path = tmp_path / "lib.bin"
    lib.save(str(path))
    loaded = bc.SequenceLibrary.load(str(path))
    assert len(loaded) == 0 and loaded.n_bits == 5


def test_library_round_trip_keeps_weights_exactly(tmp_path):
    lib = bc.SequenceLibrary(8, weaken_factor=0.3)
    sid = lib.add([bits(8, 0), bits(8, 1)])
    for _ in range(3):
        lib.weaken(sid)
        lib.reinforce(sid)
    path = tmp_path / "lib.bin"
    lib.save(str(path))
    assert bc.SequenceLibrary.load(str(path)).weight(sid) == lib.weight(sid)


def test_ids_continue_after_load(tmp_path):
    lib = small_library()
    path = tmp_path / "lib.bin"
    lib.save(str(path))
    loaded = bc.SequenceLibrary.load(str(path))
    new_state = [bits(8, 6), bits(8, 7)]
    assert loaded.add(new_state) == lib.add(new_state) == 3


def test_loaded_library_behaves_like_the_original(tmp_path):
    lib = small_library()
    path = tmp_path / "lib.bin"
    lib.save(str(path))
    loaded = bc.SequenceLibrary.load(str(path))
    goal = bc.Goal([bits(8, 7)])
    for state in (bits(8, 0), bits(8, 0, 2), bits(8, 4)):
        assert loaded.matching(state).tolist() == lib.matching(state).tolist()
        assert ([(p.id, p.steps_to_goal) for p in loaded.plans(state, goal, include_failures=True)]
                == [(p.id, p.steps_to_goal) for p in lib.plans(state, goal, include_failures=True)])
    # Duplicates are still found after load (the duplicate index is rebuilt).
    assert loaded.add([bits(8, 0, 2), bits(8, 3)]) == 1
    assert len(loaded) == 2


def test_engine_round_trip_keeps_history_and_expectation(tmp_path):
    eng, _ = engine_mid_plan()
    assert eng.following == 1 and eng.steps_followed == 1
    path = tmp_path / "engine.bin"
    eng.save(str(path))
    loaded = bc.Engine.load(str(path))
    assert_same_engine(eng, loaded)


def test_loaded_engine_continues_the_followed_plan(tmp_path):
    eng, goal = engine_mid_plan()
    path = tmp_path / "engine.bin"
    eng.save(str(path))
    loaded = bc.Engine.load(str(path))
    rest = [bits(8, 3), bits(8, 7)]  # -> following, success
    assert [loaded.observe(s, goal) for s in rest] == [eng.observe(s, goal) for s in rest]
    assert_same_engine(eng, loaded)


def test_loaded_engine_fails_the_plan_like_the_original(tmp_path):
    eng, goal = engine_mid_plan()
    path = tmp_path / "engine.bin"
    eng.save(str(path))
    loaded = bc.Engine.load(str(path))
    rest = [bits(8, 4), bits(8, 5)]  # -> following, failure
    assert [loaded.observe(s, goal) for s in rest] == [eng.observe(s, goal) for s in rest]
    assert_same_engine(eng, loaded)


def test_engine_round_trip_without_history(tmp_path):
    eng = bc.Engine(300, capacity=5)
    path = tmp_path / "engine.bin"
    eng.save(str(path))
    loaded = bc.Engine.load(str(path))
    assert loaded.history().shape == (0, 300)
    assert loaded.following is None
    assert loaded.library.params["capacity"] == 5


def test_save_overwrites_an_existing_file(tmp_path):
    path = tmp_path / "lib.bin"
    small_library().save(str(path))
    bigger = small_library()
    bigger.add([bits(8, 1), bits(8, 2)])
    bigger.save(str(path))
    assert len(bc.SequenceLibrary.load(str(path))) == len(bigger)


def test_save_accepts_a_pathlib_path(tmp_path):
    lib = small_library()
    lib.save(tmp_path / "lib.bin")
    assert_same_library(lib, bc.SequenceLibrary.load(tmp_path / "lib.bin"))


def test_save_leaves_no_temporary_file(tmp_path):
    small_library().save(str(tmp_path / "lib.bin"))
    engine_mid_plan()[0].save(str(tmp_path / "engine.bin"))
    assert sorted(os.listdir(tmp_path)) == ["engine.bin", "lib.bin"]


def test_library_file_and_engine_file_are_not_interchangeable(tmp_path):
    small_library().save(str(tmp_path / "lib.bin"))
    engine_mid_plan()[0].save(str(tmp_path / "engine.bin"))
    load_must_fail(bc.Engine.load, tmp_path / "lib.bin")
    load_must_fail(bc.SequenceLibrary.load, tmp_path / "engine.bin")


# ---------------------------------------------------------------------------------------------
# Damaged files
# ---------------------------------------------------------------------------------------------


def saved_bytes(tmp_path, obj, name):
    path = tmp_path / name
    obj.save(str(path))
    return path.read_bytes()


LOADERS = {
    "library": (bc.SequenceLibrary.load, lambda: small_library()),
    "engine": (bc.Engine.load, lambda: engine_mid_plan()[0]),
}


@pytest.mark.parametrize("kind", LOADERS)
def test_truncated_at_every_byte_raises(tmp_path, kind):
    loader, make = LOADERS[kind]
    data = saved_bytes(tmp_path, make(), "good.bin")
    bad = tmp_path / "bad.bin"
    for cut in range(len(data)):
        bad.write_bytes(data[:cut])
        load_must_fail(loader, bad)


@pytest.mark.parametrize("kind", LOADERS)
def test_trailing_garbage_raises(tmp_path, kind):
    loader, make = LOADERS[kind]
    data = saved_bytes(tmp_path, make(), "good.bin")
    bad = tmp_path / "bad.bin"
    bad.write_bytes(data + b"\x00")
    load_must_fail(loader, bad)


@pytest.mark.parametrize("kind", LOADERS)
@pytest.mark.parametrize("flip", [0xFF, 0x01, 0x80])
def test_every_changed_byte_raises(tmp_path, kind, flip):
    # A CRC-32 trailer detects every error confined to one byte, so no flip may load.
    loader, make = LOADERS[kind]
    data = saved_bytes(tmp_path, make(), "good.bin")
    bad = tmp_path / "bad.bin"
    for offset in range(len(data)):
        damaged = bytearray(data)
        damaged[offset] ^= flip
        bad.write_bytes(bytes(damaged))
        load_must_fail(loader, bad)


def test_changed_bytes_in_a_big_file_raise(tmp_path):
    lib = bc.SequenceLibrary(1024)
    rng = np.random.default_rng(0)
    for _ in range(40):
        lib.add(rng.random((5, 1024)) < 0.1)
    data = saved_bytes(tmp_path, lib, "big.bin")
    bad = tmp_path / "bad.bin"
    for offset in sorted(set(rng.integers(0, len(data), 300).tolist()) | {0, len(data) - 1}):
        damaged = bytearray(data)
        damaged[offset] ^= 0x10
        bad.write_bytes(bytes(damaged))
        load_must_fail(bc.SequenceLibrary.load, bad)


def test_empty_file_raises(tmp_path):
    bad = tmp_path / "empty.bin"
    bad.write_bytes(b"")
    load_must_fail(bc.SequenceLibrary.load, bad)
    load_must_fail(bc.Engine.load, bad)


def test_random_bytes_raise(tmp_path):
    rng = np.random.default_rng(1)
    bad = tmp_path / "noise.bin"
    for size in (3, 64, 1000):
        bad.write_bytes(rng.integers(0, 256, size, dtype=np.uint8).tobytes())
        load_must_fail(bc.SequenceLibrary.load, bad)
        load_must_fail(bc.Engine.load, bad)


def test_nonexistent_path_raises_os_error(tmp_path):
    with pytest.raises(OSError):
        bc.SequenceLibrary.load(str(tmp_path / "missing.bin"))
    with pytest.raises(OSError):
        bc.Engine.load(str(tmp_path / "missing.bin"))


def test_nonexistent_path_error_names_the_path(tmp_path):
    missing = tmp_path / "missing.bin"
    with pytest.raises(OSError) as caught:
        bc.SequenceLibrary.load(str(missing))
    assert "missing.bin" in str(caught.value)


def test_directory_path_raises_on_load(tmp_path):
    load_must_fail(bc.SequenceLibrary.load, tmp_path)
    load_must_fail(bc.Engine.load, tmp_path)


# ---------------------------------------------------------------------------------------------
# Well-formed files with a wrong field (docs/file-formats.md). The CRC-32 trailer is recomputed
# after each edit, so these reach the field checks behind the checksum.
# ---------------------------------------------------------------------------------------------

HEADER = struct.Struct("<8sIII")  # magic, format version, width W, n_bits
LIBRARY_PARAMS = struct.Struct("<IddddQQQ")  # max_length, 4 weights, capacity, next_id, count
RECORD = struct.Struct("<QIdQQQ")  # id, length, weight, uses, successes, failures


def with_crc(body):
    return body + struct.pack("<I", zlib.crc32(body))


def edit(data, offset, fmt, value):
    """`data` with the field at `offset` replaced and the CRC trailer recomputed."""
    body = bytearray(data[:-4])
    struct.pack_into(fmt, body, offset, value)
    return with_crc(bytes(body))


def parse_library_file(data):
    """The documented layout, read back: header, params and records with their state words."""
    assert zlib.crc32(data[:-4]) == struct.unpack("<I", data[-4:])[0]
    magic, version, width, n_bits = HEADER.unpack_from(data, 0)
    offset = HEADER.size
    params = LIBRARY_PARAMS.unpack_from(data, offset)
    offset += LIBRARY_PARAMS.size
    words = width // 64
    records = []
    for _ in range(params[-1]):
        sid, length, weight, _uses, _successes, _failures = RECORD.unpack_from(data, offset)
        offset += RECORD.size
        states = struct.unpack_from(f"<{length * words}Q", data, offset)
        offset += 8 * length * words
        records.append((sid, length, weight, [states[i * words:(i + 1) * words] for i in range(length)]))
    assert offset == len(data) - 4
    return {"magic": magic, "version": version, "width": width, "n_bits": n_bits,
            "params": params, "records": records, "records_at": HEADER.size + LIBRARY_PARAMS.size}


def test_library_file_has_the_documented_layout(tmp_path):
    lib = small_library()
    parsed = parse_library_file(saved_bytes(tmp_path, lib, "lib.bin"))
    assert parsed["magic"] == b"BECCALIB"
    assert parsed["version"] == 1
    assert (parsed["width"], parsed["n_bits"]) == (64, 8)
    max_length, initial, reinforce, weaken, drop, capacity, next_id, count = parsed["params"]
    assert (max_length, initial, reinforce, weaken, drop, capacity) == (5, 1.0, 1.0, 0.5, 0.2, 0)
    assert (next_id, count) == (3, 2)
    assert [(r[0], r[1], r[2]) for r in parsed["records"]] == [(0, 3, 2.0), (1, 2, 0.5)]
    assert parsed["records"][0][3] == [(1 << 0,), (1 << 1,), (1 << 7,)]


@pytest.mark.parametrize("n_bits,width", [(1, 64), (64, 64), (65, 256), (246, 256), (256, 256),
                                          (257, 1024), (1024, 1024)])
def test_file_width_is_the_smallest_carrying_n_bits_and_no_bit_above_n_bits_is_set(
        tmp_path, n_bits, width):
    ones = np.ones(n_bits, dtype=bool)
    lib = bc.SequenceLibrary(n_bits)
    lib.add([ones, ones, ones])
    parsed = parse_library_file(saved_bytes(tmp_path, lib, "lib.bin"))
    assert (parsed["width"], parsed["n_bits"]) == (width, n_bits)
    value = 0
    for j, word in enumerate(parsed["records"][0][3][0]):
        value |= word << (64 * j)
    assert value == (1 << n_bits) - 1


def test_wrong_magic_raises_value_error(tmp_path):
    data = saved_bytes(tmp_path, small_library(), "lib.bin")
    bad = tmp_path / "bad.bin"
    bad.write_bytes(edit(data, 0, "<8s", b"BECCAXYZ"))
    error = load_must_fail(bc.SequenceLibrary.load, bad)
    assert isinstance(error, ValueError)
    assert "magic" in str(error)


@pytest.mark.parametrize("version", [0, 2, 0xFFFFFFFF])
def test_wrong_version_raises_value_error(tmp_path, version):
    data = saved_bytes(tmp_path, small_library(), "lib.bin")
    bad = tmp_path / "bad.bin"
    bad.write_bytes(edit(data, 8, "<I", version))
    for loader in (bc.SequenceLibrary.load, bc.Engine.load):
        error = load_must_fail(loader, bad)
        assert isinstance(error, ValueError)
        assert "version" in str(error)


@pytest.mark.parametrize("width", [0, 32, 128, 512, 2048])
def test_unsupported_width_raises_value_error(tmp_path, width):
    data = saved_bytes(tmp_path, small_library(), "lib.bin")
    bad = tmp_path / "bad.bin"
    bad.write_bytes(edit(data, 12, "<I", width))
    assert isinstance(load_must_fail(bc.SequenceLibrary.load, bad), ValueError)


@pytest.mark.parametrize("n_bits", [0, 65, 1000])
def test_n_bits_disagreeing_with_header_width_raises_value_error(tmp_path, n_bits):
    data = saved_bytes(tmp_path, small_library(), "lib.bin")  # width 64
    bad = tmp_path / "bad.bin"
    bad.write_bytes(edit(data, 16, "<I", n_bits))
    assert isinstance(load_must_fail(bc.SequenceLibrary.load, bad), ValueError)


def test_states_of_another_width_raise_value_error(tmp_path):
    # A 64-bit file relabelled as 256-bit: the records no longer parse.
    data = saved_bytes(tmp_path, small_library(), "lib.bin")
    bad = tmp_path / "bad.bin"
    bad.write_bytes(edit(data, 12, "<I", 256))
    assert isinstance(load_must_fail(bc.SequenceLibrary.load, bad), ValueError)
    # And a 256-bit engine file relabelled as 64-bit.
    eng = bc.Engine(200)
    eng.library.add([bits(200, 0), bits(200, 199)])
    eng.observe(bits(200, 0), bc.Goal([bits(200, 199)]))
    data = saved_bytes(tmp_path, eng, "eng.bin")
    bad.write_bytes(edit(edit(data, 12, "<I", 64), 16, "<I", 60))
    assert isinstance(load_must_fail(bc.Engine.load, bad), ValueError)


def test_bit_above_n_bits_in_a_file_raises_value_error(tmp_path):
    data = saved_bytes(tmp_path, small_library(), "lib.bin")
    records_at = parse_library_file(data)["records_at"]
    first_state_word = records_at + RECORD.size
    word = struct.unpack_from("<Q", data, first_state_word)[0]
    bad = tmp_path / "bad.bin"
    bad.write_bytes(edit(data, first_state_word, "<Q", word | (1 << 8)))  # n_bits = 8
    error = load_must_fail(bc.SequenceLibrary.load, bad)
    assert isinstance(error, ValueError)
    assert "n_bits" in str(error)


@pytest.mark.parametrize("count", [3, 1000, 2 ** 62, 2 ** 64 - 1])
def test_sequence_count_beyond_the_file_raises_value_error(tmp_path, count):
    data = saved_bytes(tmp_path, small_library(), "lib.bin")
    bad = tmp_path / "bad.bin"
    bad.write_bytes(edit(data, HEADER.size + LIBRARY_PARAMS.size - 8, "<Q", count))
    assert isinstance(load_must_fail(bc.SequenceLibrary.load, bad), ValueError)


@pytest.mark.parametrize("field,offset,value", [
    ("max_length", 0, ("<I", 1)), ("initial_weight", 4, ("<d", -1.0)),
    ("weaken_factor", 20, ("<d", 1.5)), ("drop_threshold", 28, ("<d", float("nan")))])
def test_invalid_parameters_in_a_file_raise_value_error_naming_them(tmp_path, field, offset, value):
    data = saved_bytes(tmp_path, small_library(), "lib.bin")
    bad = tmp_path / "bad.bin"
    bad.write_bytes(edit(data, HEADER.size + offset, *value))
    error = load_must_fail(bc.SequenceLibrary.load, bad)
    assert isinstance(error, ValueError)
    assert field in str(error)


def test_next_id_not_above_stored_ids_raises_value_error(tmp_path):
    data = saved_bytes(tmp_path, small_library(), "lib.bin")  # ids 0, 1; next id 3
    bad = tmp_path / "bad.bin"
    bad.write_bytes(edit(data, HEADER.size + LIBRARY_PARAMS.size - 16, "<Q", 1))
    assert isinstance(load_must_fail(bc.SequenceLibrary.load, bad), ValueError)


def test_duplicate_sequences_in_a_file_raise_value_error(tmp_path):
    lib = bc.SequenceLibrary(8)
    lib.add([bits(8, 0), bits(8, 1)])
    lib.add([bits(8, 0), bits(8, 2)])
    data = saved_bytes(tmp_path, lib, "lib.bin")
    second_state_of_second = len(data) - 4 - 8
    bad = tmp_path / "bad.bin"
    bad.write_bytes(edit(data, second_state_of_second, "<Q", 1 << 1))
    assert isinstance(load_must_fail(bc.SequenceLibrary.load, bad), ValueError)


# ---------------------------------------------------------------------------------------------
# Atomic writes
# ---------------------------------------------------------------------------------------------


def test_save_to_a_directory_path_raises_and_leaves_it_alone(tmp_path):
    target = tmp_path / "adir"
    target.mkdir()
    (target / "inside.txt").write_text("keep")
    with pytest.raises(LOAD_ERRORS):
        small_library().save(str(target))
    assert target.is_dir() and (target / "inside.txt").read_text() == "keep"
    assert sorted(os.listdir(tmp_path)) == ["adir"]


def test_save_into_a_missing_directory_raises_os_error(tmp_path):
    with pytest.raises(OSError):
        small_library().save(str(tmp_path / "no" / "such" / "dir" / "lib.bin"))
    assert os.listdir(tmp_path) == []


OS_ERROR_NAMES = {cls.__name__ for cls in (OSError, PermissionError, FileNotFoundError)}


def _save_without_write_permission(obj, path):
    """Saves `obj` to `path` without permission to write in its directory. Returns the name
    and message of the exception raised, or None if the save succeeded. As root (who may
    write anywhere) the save runs in a forked child that drops to the 'nobody' user."""
    directory = os.path.dirname(path)
    os.chmod(directory, stat.S_IRUSR | stat.S_IXUSR | stat.S_IRGRP | stat.S_IXGRP
             | stat.S_IROTH | stat.S_IXOTH)
    try:
        if os.geteuid() != 0:
            try:
                obj.save(path)
            except Exception as error:  # noqa: BLE001 - reported to the caller
                return type(error).__name__, str(error)
            return None
        read_end, write_end = os.pipe()
        pid = os.fork()
        if pid == 0:  # child: must never return into pytest
            os.close(read_end)
            code = 0
            try:
                os.setgid(65534)
                os.setuid(65534)
                try:
                    obj.save(path)
                    message = "saved"
                except Exception as error:  # noqa: BLE001
                    message = f"{type(error).__name__}\n{error}"
                os.write(write_end, message.encode())
            except BaseException:  # noqa: BLE001
                code = 3
            os._exit(code)
        os.close(write_end)
        message = b""
        while chunk := os.read(read_end, 4096):
            message += chunk
        os.close(read_end)
        _, status = os.waitpid(pid, 0)
        assert os.WIFEXITED(status) and os.WEXITSTATUS(status) == 0, f"child crashed: {status}"
        text = message.decode()
        return None if text == "saved" else tuple(text.split("\n", 1))
    finally:
        os.chmod(directory, stat.S_IRWXU)


@pytest.fixture
def readonly_dir(tmp_path):
    """A directory the save will be denied writing to. As root the save runs as 'nobody', who
    must be able to reach the directory, so it is made under /tmp rather than under pytest's
    private (mode 0700) tmp_path."""
    if os.geteuid() != 0:
        directory = tmp_path / "readonly"
        directory.mkdir()
        yield directory
        return
    parent = tempfile.mkdtemp(prefix="becca-readonly-")
    os.chmod(parent, 0o755)
    directory = os.path.join(parent, "readonly")
    os.mkdir(directory)
    try:
        yield pathlib.Path(directory)
    finally:
        os.chmod(directory, stat.S_IRWXU)
        shutil.rmtree(parent)


@pytest.mark.parametrize("kind", ["library", "engine"])
def test_failed_save_leaves_the_old_file_intact(readonly_dir, kind):
    directory = readonly_dir
    path = directory / "data.bin"
    LOADERS[kind][1]().save(str(path))
    before = path.read_bytes()
    new = small_library(n_bits=20) if kind == "library" else bc.Engine(20)
    error = _save_without_write_permission(new, str(path))
    assert error is not None, "save into a read-only directory succeeded"
    assert error[0] in OS_ERROR_NAMES, f"expected an OSError, got {error}"
    assert error[1], "error without a message"
    assert path.read_bytes() == before
    assert os.listdir(directory) == ["data.bin"]


# ---------------------------------------------------------------------------------------------
# In memory: to_bytes / from_bytes, pickle, copy (issue 15)
# ---------------------------------------------------------------------------------------------


def test_to_bytes_are_the_saved_file(tmp_path):
    lib = small_library()
    lib.save(tmp_path / "lib.bin")
    assert lib.to_bytes() == (tmp_path / "lib.bin").read_bytes()
    assert bc.SequenceLibrary.from_bytes(lib.to_bytes()).to_bytes() == lib.to_bytes()


@pytest.mark.parametrize("copier", ["pickle", "deepcopy", "copy"])
def test_library_engine_and_goal_copy_through_their_bytes(copier):
    import copy
    import pickle

    make = {"pickle": lambda x: pickle.loads(pickle.dumps(x)), "deepcopy": copy.deepcopy, "copy": copy.copy}[copier]
    lib = small_library(n_bits=300)
    assert make(lib).to_bytes() == lib.to_bytes()
    engine, _ = engine_mid_plan()
    clone = make(engine)
    assert clone.to_bytes() == engine.to_bytes() and clone.following == engine.following
    goal = bc.Goal(np.eye(100, dtype=bool)[[3, 7]])
    np.testing.assert_array_equal(make(goal).masks, goal.masks)
    view = engine.library  # a view of the engine's library copies as a library of its own
    assert make(view).to_bytes() == view.to_bytes()


def test_from_bytes_refuses_the_other_kind_and_junk():
    engine_bytes = engine_mid_plan()[0].to_bytes()
    with pytest.raises(ValueError, match="engine"):
        bc.SequenceLibrary.from_bytes(engine_bytes)
    with pytest.raises(ValueError, match="library"):
        bc.Engine.from_bytes(small_library().to_bytes())
    with pytest.raises(ValueError):
        bc.Engine.from_bytes(b"junk")
