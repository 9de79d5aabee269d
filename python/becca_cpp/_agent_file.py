"""The agent file: one versioned, checksummed file holding a whole Agent (docs/file-formats.md).

Layout (little-endian)::

    magic        8 bytes  b"BECCAAGT"
    version      u32      AGENT_FILE_VERSION
    json_length  u64      bytes of the description below
    engine_length u64     bytes of the engine
    description  UTF-8 JSON: {"agent_class", "config", "state"}
    engine       an engine file (Engine.to_bytes; itself versioned and checksummed)
    crc32        u32      CRC-32 (zlib) of everything before it

``config`` holds the Agent's constructor arguments and ``state`` what changed since (the
goal, the step counters, the random generator's state, and ``parts``: the state of each
stateful part, e.g. the Planner, through its ``get_state()`` / ``set_state(dict)`` hook).
Values that JSON cannot carry are tagged objects (:func:`encode`): arrays (bool arrays
packed 8 bits a byte, base64), goals,
exploration schedules, classes, and parts given as objects (their class and ``get_config()``).
A callable (e.g. ``goal_callback``) cannot be stored in a file: it is recorded by name and
must be passed again to ``Agent.load``; pickling an Agent carries it along instead.

Loading checks the magic, the version and the file's size against the two lengths before
reading anything else, then the checksum, so a damaged or foreign file raises ValueError and
a huge one is refused without being read.
"""

from __future__ import annotations

import base64
import json
import math
import numbers
import struct
import sys
import zlib
from typing import Any, Dict, Optional, Tuple

import numpy as np

from ._core import Goal

AGENT_FILE_MAGIC = b"BECCAAGT"
AGENT_FILE_VERSION = 1
_HEADER = struct.Struct("<8sIQQ")  # magic, version, json length, engine length
ENGINE_FILE_MAGIC = b"BECCAENG"


class Callables(dict):
    """Collects, while encoding, the values that a file cannot hold (name -> object)."""


def encode(value, name: str, callables: Optional[Callables]):
    """A JSON-able form of a constructor argument or state value (see the module docstring).

    ``name`` says where the value sits, for error messages and for the callables record.
    """
    from .planner import ExplorationSchedule  # local: planner imports nothing from here

    if value is None or isinstance(value, (bool, str)):
        return value
    if isinstance(value, np.bool_):
        return bool(value)
    if isinstance(value, numbers.Integral):
        return int(value)
    if isinstance(value, numbers.Real):
        return float(value)
    if isinstance(value, np.ndarray):
        if value.dtype == bool:  # masks and action sets: packed, 8 bits a byte, base64
            packed = base64.b64encode(np.packbits(value.ravel()).tobytes()).decode("ascii")
            return {"__array__": {"dtype": "|b1", "shape": list(value.shape), "bits": packed}}
        return {"__array__": {"dtype": value.dtype.str, "shape": list(value.shape),
                              "data": value.ravel().tolist()}}
    if isinstance(value, Goal):
        return {"__goal__": encode(np.asarray(value.masks), name, callables)}
    if isinstance(value, ExplorationSchedule):
        schedule: Any = value  # (its attributes are typed in planner.py, which mypy skips)
        return {"__schedule__": {"start": schedule.start, "end": schedule.end, "half_life": schedule.half_life}}
    if isinstance(value, type):
        return {"__class__": f"{value.__module__}:{value.__qualname__}"}
    if isinstance(value, tuple):
        return {"__tuple__": [encode(v, f"{name}[{i}]", callables) for i, v in enumerate(value)]}
    if isinstance(value, list):
        return [encode(v, f"{name}[{i}]", callables) for i, v in enumerate(value)]
    if isinstance(value, dict) and all(isinstance(k, str) for k in value):
        return {"__dict__": {k: encode(v, f"{name}.{k}", callables) for k, v in value.items()}}
    get_config = getattr(value, "get_config", None)
    if callable(get_config):  # a part given as an object: its class and its constructor arguments
        cls = type(value)
        return {"__object__": {"class": f"{cls.__module__}:{cls.__qualname__}",
                               "config": encode(get_config(), f"{name}.config", callables)}}
    if callable(value) or callables is not None:
        if callables is not None:
            callables[name] = value
        return {"__callable__": name}
    raise ValueError(f"{name}: {type(value).__name__} values cannot be stored in an agent file")


def resolve_class(path: str, config: bool = False):
    """The planner class named ``module:qualname``, from a module that is already imported.

    Loading a file never imports a module, and it makes only planners (a hostile file must not
    choose code to run): the class must be a bc.Planner or have a ``choose`` method, the
    controller protocol, and with ``config`` (an object given by its constructor arguments)
    also a ``get_config`` method. A custom class's module must have been imported by the
    caller. ValueError otherwise.
    """
    if not isinstance(path, str):
        raise ValueError(f"agent file: a class is named by a str, got {type(path).__name__}")
    module_name, _, qualname = path.partition(":")
    module = sys.modules.get(module_name)
    if module is None:
        raise ValueError(f"the agent file names the class {path}, whose module is not imported; "
                         f"import {module_name} first")
    obj: Any = module
    for part in qualname.split("."):
        obj = getattr(obj, part, None)
        if obj is None:
            raise ValueError(f"the agent file names the class {path}, which does not exist")
    if not isinstance(obj, type):
        raise ValueError(f"the agent file names {path}, which is not a class")
    from .planner import Planner  # local: planner imports nothing from here

    needed = ("choose", "get_config") if config else ("choose",)
    if not issubclass(obj, Planner) and not all(callable(getattr(obj, name, None)) for name in needed):
        raise ValueError(f"the agent file names the class {path}, which is not a planner (a bc.Planner, or a "
                         f"class with {' and '.join(needed)}); an agent file makes no other objects")
    return obj


def decode(value, callables: Dict[str, Any], missing: list):
    """Inverse of :func:`encode`; a recorded callable comes from ``callables`` or is listed in
    ``missing`` (and decoded as None)."""
    from .planner import ExplorationSchedule

    if isinstance(value, list):
        return [decode(v, callables, missing) for v in value]
    if not isinstance(value, dict):
        return value
    if len(value) != 1:
        raise ValueError("agent file: malformed description (an untagged object)")
    (tag, body), = value.items()
    if tag == "__array__":
        shape = body["shape"]
        if not isinstance(shape, list) or not all(type(n) is int and n >= 0 for n in shape):
            raise ValueError(f"agent file: an array's shape must be a list of ints >= 0, got {shape!r}")
        count = math.prod(shape)
        if "bits" in body:
            if body.get("dtype") != "|b1":
                raise ValueError("agent file: only bool arrays are stored packed (dtype |b1)")
            packed = np.frombuffer(base64.b64decode(body["bits"], validate=True), dtype=np.uint8)
            if packed.size != (count + 7) // 8:
                raise ValueError("agent file: a packed array does not match its shape")
            return np.unpackbits(packed, count=count).astype(bool).reshape(shape)
        dtype = np.dtype(body["dtype"])
        if dtype.kind not in "biuf":
            raise ValueError(f"agent file: arrays of dtype {dtype} are not stored in agent files")
        data = body["data"]
        if not isinstance(data, list) or len(data) != count:
            raise ValueError(f"agent file: an array's data does not match its shape {shape}")
        types = set(map(type, data))  # (type, min and max run in C: arrays of 60,000 numbers are common)
        if dtype.kind in "iu":  # ints only, each within the dtype (a float would be cut silently)
            info = np.iinfo(dtype)
            if types - {int} or (data and not info.min <= min(data) <= max(data) <= info.max):
                raise ValueError(f"agent file: an array of dtype {dtype} holds a value that is not an int "
                                 f"from {info.min} to {info.max}")
        elif dtype.kind == "b":
            if types - {bool}:
                raise ValueError("agent file: a bool array holds a value that is not true or false")
        elif types - {int, float}:
            raise ValueError(f"agent file: an array of dtype {dtype} holds a value that is not a number")
        return np.array(data, dtype=dtype).reshape(shape)
    if tag == "__goal__":
        return Goal(decode(body, callables, missing))
    if tag == "__schedule__":
        return ExplorationSchedule(**body)
    if tag == "__class__":
        return resolve_class(body)
    if tag == "__tuple__":
        return tuple(decode(v, callables, missing) for v in body)
    if tag == "__dict__":
        return {k: decode(v, callables, missing) for k, v in body.items()}
    if tag == "__object__":
        cls = resolve_class(body["class"], config=True)
        return cls(**decode(body["config"], callables, missing))
    if tag == "__callable__":
        if body in callables:
            return callables[body]
        missing.append(body)
        return None
    raise ValueError(f"agent file: unknown tag {tag!r} in the description")


def pack(description: dict, engine_bytes: bytes) -> bytes:
    """The bytes of an agent file."""
    text = json.dumps(description, separators=(",", ":")).encode("utf-8")
    head = _HEADER.pack(AGENT_FILE_MAGIC, AGENT_FILE_VERSION, len(text), len(engine_bytes))
    body = head + text + engine_bytes
    return body + struct.pack("<I", zlib.crc32(body))


def is_agent_file(head: bytes) -> bool:
    return head[:8] == AGENT_FILE_MAGIC


def check_header(head: bytes, size: int) -> Tuple[int, int]:
    """(json length, engine length) of an agent file of ``size`` bytes starting with ``head``.

    Raises ValueError unless the magic, the version and the size agree.
    """
    if len(head) < _HEADER.size:
        raise ValueError(f"agent file truncated: {size} bytes, the header alone needs {_HEADER.size}")
    magic, version, json_length, engine_length = _HEADER.unpack(head[:_HEADER.size])
    if magic != AGENT_FILE_MAGIC:
        raise ValueError("not a becca agent file (bad magic bytes)")
    if version != AGENT_FILE_VERSION:
        raise ValueError(f"unsupported agent file version {version} (this build reads version "
                         f"{AGENT_FILE_VERSION})")
    expected = _HEADER.size + json_length + engine_length + 4
    if expected != size:
        raise ValueError(f"agent file has {size} bytes, its header says {expected}: truncated or damaged")
    return json_length, engine_length


def unpack(data: bytes) -> Tuple[dict, bytes]:
    """(description, engine bytes) of an agent file held in ``data``; ValueError if invalid."""
    json_length, engine_length = check_header(data[:_HEADER.size], len(data))
    (stored,) = struct.unpack("<I", data[-4:])
    if zlib.crc32(data[:-4]) != stored:
        raise ValueError("agent file checksum mismatch: the file is corrupted or truncated")
    start = _HEADER.size
    try:
        description = json.loads(data[start:start + json_length].decode("utf-8"))
    except (UnicodeDecodeError, json.JSONDecodeError) as error:
        raise ValueError(f"agent file: the description is not valid JSON ({error})") from None
    except RecursionError:  # nested deeper than the parser's stack allows: no agent is that deep
        raise ValueError("agent file: the description is nested too deeply") from None
    if not isinstance(description, dict) or not {"config", "state"} <= set(description):
        raise ValueError("agent file: the description lacks its config or state")
    return description, data[start + json_length:start + json_length + engine_length]


def read(path) -> bytes:
    """The bytes of the agent file at ``path`` (version 1 or 2), its size checked against its
    header first."""
    from . import _agent_file2

    with open(path, "rb") as f:
        head = f.read(max(_HEADER.size, _agent_file2.HEADER_SIZE))
        size = f.seek(0, 2)
        if len(head) >= 12 and head[:8] == AGENT_FILE_MAGIC and _agent_file2.version_of(head) == _agent_file2.VERSION:
            expected = _agent_file2.expected_size(head)
            if expected != size:
                raise ValueError(f"agent file has {size} bytes, its header says {expected}: truncated or damaged")
        else:
            check_header(head, size)
        f.seek(0)
        return f.read()
