"""The agent file version 2 (becca/agent/agent_file.hpp) through the binding: NativeAgent.to_bytes,
from_bytes, save and load, and the cross-language check of issue 34 ("save in Python and continue
in C++, and the other way round, with identical commands").

The cross-language tests run the C++ example ``agent_file_arm`` (examples/cpp) when
``BECCA_EXAMPLES_DIR`` names the folder it was built in (.ci/run sets it to its consumer build);
without it they are skipped. Both sides run the arm (``bc.ArmWorld`` is becca::arm::ArmWorld) from
the same seed with the default agent, so the run up to the save is the same on both sides. The
Python side is the NativeAgent itself and bc.Agent (whose native path writes and reads the same
version 2 file, its own configuration in the extras).
"""

from __future__ import annotations

import os
import pathlib
import struct
import subprocess
import zlib

import numpy as np
import pytest

import becca_cpp as bc
from becca_cpp import _core
from becca_cpp.agent import ReferenceAgent

SEED, K, N = 10, 700, 300  # seed, steps before the save, steps after


def _arm(seed: int = SEED):
    world = bc.ArmWorld(seed=seed)
    world.set_task(bc.SUBTASK_A)
    state = world.reset(seed=seed)
    return world, state


def _arm_agent(world, seed: int = SEED, preset: str = "learned", **keywords):
    return _core.NativeAgent(int(world.n_bits), world.command_mask, bc.Goal(world.goal_mask()), seed=seed,
                             preset=preset, **keywords)


def _steps(agent, world, state, n: int):
    """n steps; returns (the commands as '0'/'1' lines, the last state)."""
    lines = []
    for _ in range(n):
        command = agent.step(state)
        lines.append("".join("1" if b else "0" for b in command))
        state = world.step(command)
    return lines, state


def _corridor_agent(preset: str, hazard: bool = False):
    n_bits = 9  # bits 0-1 the commands, 2-8 the position
    mask = np.zeros(n_bits, bool)
    mask[:2] = True
    goal = np.zeros(n_bits, bool)
    goal[8] = True
    danger = None
    if hazard:
        danger = np.zeros(n_bits, bool)
        danger[2] = True
    return _core.NativeAgent(n_bits, mask, goal, seed=3, preset=preset, hazard=danger)


def _corridor_run(agent, steps: int, position: int = 4):
    commands = []
    for t in range(steps):
        state = np.zeros(9, bool)
        state[position] = True
        command = agent.step(state)
        commands.append(command.tobytes())
        if position in (2, 8):  # the goal (8) or the far end (2, the hazard) was observed: start again
            position = 3 + t % 5
        elif command[0] and not command[1]:
            position -= 1
        elif command[1] and not command[0]:
            position += 1
    return commands, position


@pytest.mark.parametrize("preset,hazard", [("paper", False), ("learned", False), ("learned", True)])
def test_saved_and_loaded_agent_continues_exactly(preset, hazard):
    reference, saved = _corridor_agent(preset, hazard), _corridor_agent(preset, hazard)
    first, position = _corridor_run(reference, 1200)
    assert _corridor_run(saved, 1200)[0] == first
    loaded = _core.NativeAgent.from_bytes(saved.to_bytes())
    assert loaded.steps == 1200 and loaded.n_bits == 9
    after_reference, _ = _corridor_run(reference, 800, position)
    after_loaded, _ = _corridor_run(loaded, 800, position)
    assert after_loaded == after_reference
    assert loaded.to_bytes() == reference.to_bytes()
    assert loaded.library_size == reference.library_size > 0


def test_extras_and_paths(tmp_path):
    agent = _corridor_agent("learned")
    _corridor_run(agent, 200)
    assert agent.file_extras == {}
    path = tmp_path / "agent.becca"
    agent.save(str(path), extras={"planner": b"\x00\x01", "callables": b"goal_fn"})
    loaded = _core.NativeAgent.load(str(path))
    assert loaded.file_extras == {"planner": b"\x00\x01", "callables": b"goal_fn"}
    assert loaded.to_bytes() == agent.to_bytes()
    assert [p.name for p in tmp_path.iterdir()] == ["agent.becca"]  # (the temporary file was renamed)
    with pytest.raises(ValueError, match="extras"):
        agent.to_bytes(extras={"k": "not bytes"})
    with pytest.raises(ValueError, match="extras"):
        agent.to_bytes(extras={"": b""})
    with pytest.raises(OSError):
        _core.NativeAgent.load(str(tmp_path / "missing"))
    # os.PathLike paths, as open() takes
    agent.save(path, extras={"x": b"1"})
    assert _core.NativeAgent.load(path).file_extras == {"x": b"1"}
    with pytest.raises(TypeError, match="path"):
        agent.save(b"bytes-path")


def _with_key(data: bytes, old: bytes, new: bytes) -> bytes:
    """The file `data` with the extras key `old` replaced by `new` (same length), its CRC fixed."""
    assert len(old) == len(new) and data.count(old) == 1
    body = data[:-4].replace(old, new)
    return body + zlib.crc32(body).to_bytes(4, "little")


def test_extras_keys_read_must_be_utf8_and_distinct():
    data = _corridor_agent("paper").to_bytes(extras={"extras-key-Q": b"1", "extras-key-Z": b"2"})
    renamed = _core.NativeAgent.from_bytes(_with_key(data, b"extras-key-Q", b"extras-key-Y"))
    assert renamed.file_extras == {"extras-key-Y": b"1", "extras-key-Z": b"2"}
    with pytest.raises(ValueError, match="UTF-8"):
        _core.NativeAgent.from_bytes(_with_key(data, b"extras-key-Q", b"extras-key\xff\xfe"))
    with pytest.raises(ValueError, match="a key appears twice"):
        _core.NativeAgent.from_bytes(_with_key(data, b"extras-key-Q", b"extras-key-Z"))


def test_bad_files_are_value_errors(tmp_path):
    data = _corridor_agent("learned").to_bytes()
    for cut in (0, 5, 12, 27, 28, len(data) // 2, len(data) - 1):
        with pytest.raises(ValueError, match="agent file"):
            _core.NativeAgent.from_bytes(data[:cut])
    flipped = bytearray(data)
    flipped[len(data) // 2] ^= 0x10
    with pytest.raises(ValueError, match="checksum"):
        _core.NativeAgent.from_bytes(bytes(flipped))
    newer = bytearray(data)
    newer[8] = 9
    with pytest.raises(ValueError, match="version 9"):
        _core.NativeAgent.from_bytes(bytes(newer))
    # A version 1 file: Python's JSON agent file (magic, u32 version 1, u64 JSON and engine
    # lengths, ...), as a header alone and as bc.Agent.save writes it while it writes version 1.
    header = b"BECCAAGT" + struct.pack("<IQQ", 1, 2, 0) + b"{}" + zlib.crc32(b"").to_bytes(4, "little")
    with pytest.raises(ValueError, match="version 1.*save it again"):
        _core.NativeAgent.from_bytes(header)
    world, _ = _arm()
    old = tmp_path / "v1.becca"
    ReferenceAgent.for_world(world, seed=1, preset="paper").save(old)  # (the reference path writes version 1)
    assert old.read_bytes()[8] == 1
    with pytest.raises(ValueError, match="version 1"):
        _core.NativeAgent.load(str(old))
    new = tmp_path / "v2.becca"
    bc.Agent.for_world(world, seed=1, preset="paper").save(new)  # (the native path writes version 2)
    assert new.read_bytes()[8] == 2
    _core.NativeAgent.load(new)  # (a path-like object)
    with pytest.raises(ValueError, match="engine file"):
        _core.NativeAgent.from_bytes(_corridor_agent("paper").engine_bytes())


# --- Across the languages ----------------------------------------------------------------

def _example():
    folder = os.environ.get("BECCA_EXAMPLES_DIR")
    if not folder:
        pytest.skip("BECCA_EXAMPLES_DIR is not set (the built examples/cpp; .ci/run sets it)")
    program = pathlib.Path(folder) / "agent_file_arm"
    if not program.exists():
        pytest.fail(f"BECCA_EXAMPLES_DIR={folder} has no agent_file_arm")
    return str(program)


def _cpp(*args: str):
    out = subprocess.run([_example(), "--seed", str(SEED), "--steps", str(K), "--then", str(N), *args],
                         check=True, capture_output=True, text=True).stdout
    return out.split()


def test_saved_in_cpp_continues_in_python(tmp_path):
    path = tmp_path / "from_cpp.becca"
    cpp_after = _cpp("--save", str(path))
    assert len(cpp_after) == N
    world, state = _arm()
    unsaved = _arm_agent(world)
    _, state = _steps(unsaved, world, state, K)  # the world as it was at the save
    loaded = _core.NativeAgent.load(str(path))
    assert loaded.file_extras == {"written_by": b"agent_file_arm"}
    assert loaded.steps == K
    python_after, _ = _steps(loaded, world, state, N)
    assert python_after == cpp_after
    assert len(set(cpp_after)) > 1  # (the agent issues several commands, not one)


def test_saved_in_python_continues_in_cpp(tmp_path):
    path = tmp_path / "from_python.becca"
    world, state = _arm()
    agent = _arm_agent(world)
    _, state = _steps(agent, world, state, K)
    agent.save(str(path), extras={"written_by": b"python"})
    python_after, _ = _steps(agent, world, state, N)
    assert _cpp("--load", str(path)) == python_after
    assert _cpp() == python_after  # and the C++ agent that was never saved


def _bc_agent(world, seed: int = SEED):
    # bc.Agent's default ("auto", i.e. "learned") agent: the configuration agent_file_arm's
    # NativeAgent(preset="learned") has (the C++ reader compares nothing; the commands must agree).
    return bc.Agent.for_world(world, seed=seed)


def test_bc_agent_and_native_agent_agree_before_any_save():
    world, state = _arm()
    twin, twin_state = _arm()
    assert _steps(_bc_agent(world), world, state, 200)[0] == _steps(_arm_agent(twin), twin, twin_state, 200)[0]


def test_saved_in_cpp_continues_in_bc_agent(tmp_path):
    path = tmp_path / "from_cpp.becca"
    cpp_after = _cpp("--save", str(path))
    world, state = _arm()
    _, state = _steps(_arm_agent(world), world, state, K)  # the world as it was at the save
    loaded = bc.Agent.load(path)
    assert type(loaded) is bc.Agent and loaded.steps == K and loaded.seed == SEED
    python_after, _ = _steps(loaded, world, state, N)
    assert python_after == cpp_after
    assert _core.NativeAgent.from_bytes(loaded.to_bytes()).file_extras["written_by"] == b"agent_file_arm"


def test_bc_agent_saved_continues_in_cpp(tmp_path):
    path = tmp_path / "from_bc_agent.becca"
    world, state = _arm()
    agent = _bc_agent(world)
    _, state = _steps(agent, world, state, K)
    agent.save(path)
    assert path.read_bytes()[8] == 2
    python_after, _ = _steps(agent, world, state, N)
    assert _cpp("--load", str(path)) == python_after
    again = bc.Agent.load(path)  # and back in Python: the same bc.Agent
    assert again.preset == agent.preset == "learned" and again.steps == K
