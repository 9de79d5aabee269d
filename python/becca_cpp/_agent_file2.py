"""bc.Agent's side of the agent file version 2 (docs/file-formats.md, "Agent file, version 2").

C++ writes and reads version 2 (becca/agent/agent_file.hpp, bound as ``NativeAgent.to_bytes`` /
``from_bytes``). bc.Agent on its native path saves the C++ agent's file and puts what only Python
holds into the file's extras, under ``"python"``: a small JSON object ::

    {"format": 1, "agent_class": "module:qualname", "preset": null or a preset name,
     "config": the constructor's arguments, encoded as in version 1 (_agent_file.encode),
     "parts": the get_state() of the stateful parts only Python holds (a subclass's own)}

A file without that entry (written by a C++ program) loads too: the constructor's arguments are
then rebuilt from the C++ configuration (``NativeAgent.config``) and from the masks at the head of
the file's body, which :func:`masks` reads (the C++ reader has checked the whole file first).
"""

from __future__ import annotations

import json
import struct
from typing import Any, Dict, Optional

import numpy as np

VERSION = 2
HEADER_SIZE = 28  # magic, u32 version, u32 width, u32 n_bits, u64 body length
PYTHON_EXTRA = "python"
EXTRAS_FORMAT = 1


def version_of(data: bytes) -> int:
    """The version field of an agent file's bytes (ValueError if too short to hold one)."""
    if len(data) < 12:
        raise ValueError(f"agent file truncated: {len(data)} bytes, the magic and version alone need 12")
    return struct.unpack_from("<I", data, 8)[0]


def expected_size(head: bytes) -> int:
    """The size a version 2 file must have, from its first HEADER_SIZE bytes."""
    if len(head) < HEADER_SIZE:
        raise ValueError(f"agent file truncated: {len(head)} bytes, the version 2 header needs {HEADER_SIZE}")
    return HEADER_SIZE + struct.unpack_from("<Q", head, 20)[0] + 4


def python_extra(agent_class: str, preset: Optional[str], config: Any, parts: Any) -> bytes:
    """The bytes of extras["python"]."""
    return json.dumps({"format": EXTRAS_FORMAT, "agent_class": agent_class, "preset": preset, "config": config,
                       "parts": parts}, separators=(",", ":")).encode("utf-8")


def parse_python_extra(raw: bytes) -> Dict[str, Any]:
    """extras["python"] checked field by field (ValueError naming the field)."""
    try:
        value = json.loads(raw.decode("utf-8"))
    except (UnicodeDecodeError, json.JSONDecodeError) as error:
        raise ValueError(f"agent file: extras['python'] is not valid JSON ({error})") from None
    except RecursionError:
        raise ValueError("agent file: extras['python'] is nested too deeply") from None
    if not isinstance(value, dict):
        raise ValueError(f"agent file: extras['python'] must be a JSON object, got {type(value).__name__}")
    if value.get("format") != EXTRAS_FORMAT:
        raise ValueError(f"agent file: extras['python']['format'] must be {EXTRAS_FORMAT}, got {value.get('format')!r}")
    if not isinstance(value.get("agent_class"), str):
        raise ValueError("agent file: extras['python']['agent_class'] must be a str (module:qualname)")
    preset = value.get("preset")
    if preset is not None and not isinstance(preset, str):
        raise ValueError(f"agent file: extras['python']['preset'] must be null or a str, got {preset!r}")
    if not isinstance(value.get("config"), dict) or "__dict__" not in value["config"]:
        raise ValueError("agent file: extras['python']['config'] must be the encoded constructor arguments "
                         "(an object tagged __dict__)")
    if not isinstance(value.get("parts"), dict) or "__dict__" not in value["parts"]:
        raise ValueError("agent file: extras['python']['parts'] must be the encoded states of Python's own parts "
                         "(an object tagged __dict__)")
    return value


class _Reader:
    def __init__(self, data: bytes, n_bits: int):
        self.data, self.at, self.n_bits = data, HEADER_SIZE, n_bits
        self.mask_bytes = (n_bits + 7) // 8

    def take(self, fmt: str):
        values = struct.unpack_from("<" + fmt, self.data, self.at)
        self.at += struct.calcsize("<" + fmt)
        return values

    def skip(self, n: int) -> None:
        self.at += n

    def flag(self) -> bool:
        return bool(self.take("B")[0])

    def count(self) -> int:
        return self.take("Q")[0]

    def bits(self) -> np.ndarray:
        raw = np.frombuffer(self.data, np.uint8, self.mask_bytes, self.at)
        self.at += self.mask_bytes
        return np.unpackbits(raw, bitorder="little")[:self.n_bits].astype(bool)

    def rows(self, minimum: int) -> np.ndarray:
        n = self.count()
        if n < minimum or n * self.mask_bytes > len(self.data) - self.at:
            raise ValueError("agent file: a list of masks does not fit the file")
        return np.array([self.bits() for _ in range(n)], dtype=bool).reshape(n, self.n_bits)

    def opt_bits(self) -> Optional[np.ndarray]:
        return self.bits() if self.flag() else None


def masks(data: bytes, n_bits: int) -> Dict[str, Any]:
    """The constructor's arguments a version 2 file holds beyond NativeAgent.config (the command
    mask, the seed, the goal, the hazard, the masks and the action set), read from the body's
    sections 1 and 2 in the order docs/file-formats.md lists them."""
    reader = _Reader(data, n_bits)
    try:
        out: Dict[str, Any] = {"command_mask": reader.bits()}
        out["seed"] = reader.take("Q")[0] if reader.flag() else None
        out["goal"] = reader.rows(1) if reader.flag() else None
        out["hazard"] = reader.rows(1) if reader.flag() else None
        reader.skip(8 + 4 * 8 + 8)  # the engine
        reader.skip(1 + 4 * 8)  # the recording
        reader.skip(5 * 8)  # the Planner: exploration (3), discount, failure_weight
        reader.skip(8 * reader.count())  # discount_power
        reader.skip(8 + 1 + 4 * 8 + 2 + 2 * 8 + 8 + 1)
        if reader.flag():
            reader.skip(3 * 8 + 3 + 8 + 1 + 8 + 1)  # learned_context
        out["learned_within"] = reader.opt_bits()
        if reader.flag():
            reader.skip(8 + 8 + 8 + 2)  # coarse_record_view
        if reader.flag():
            reader.skip(8 + 8 + 3)  # goal_replay
        for name in ("context_mask", "record_view", "observation_mask"):
            out[name] = reader.opt_bits()
        commands = reader.rows(0)
        out["commands"] = commands if len(commands) else None
    except (struct.error, ValueError) as error:
        raise ValueError(f"agent file: the arguments at the head of the body cannot be read ({error})") from None
    return out


def arguments_from_native(native, data: bytes) -> Dict[str, Any]:
    """bc.Agent's constructor arguments for a version 2 file without extras['python'] (a file a
    C++ program wrote): the C++ configuration in bc.Agent's keywords."""
    from .planner import ExplorationSchedule

    config = native.config
    head = masks(data, native.n_bits)
    planner = {k: v for k, v in config["planner"].items() if k != "discount_power"}
    start, end, half_life = planner["exploration"]
    planner["exploration"] = ExplorationSchedule(start=start, end=end, half_life=half_life)
    learned = config["learned_context"]
    if learned is not None:
        learned = dict(learned)
        if head["learned_within"] is not None:
            learned["within"] = head["learned_within"]
    arguments = {"n_bits": native.n_bits, "command_mask": head["command_mask"], "goal": head["goal"],
                 "seed": head["seed"], "commands": head["commands"], "context_mask": head["context_mask"],
                 "record_view": head["record_view"], "observation_mask": head["observation_mask"],
                 "engine": {**config["engine"], **config["recording"]}, "planner": planner,
                 "learned_context": learned, "coarse_record_view": config["coarse_record_view"],
                 "goal_replay": config["goal_replay"]}
    if head["hazard"] is not None:
        arguments["hazard"] = head["hazard"]
    return arguments
