"""Structure-aware mutations of agent files, shared by the bounded test
(tests/python/agent/test_agent_file_structure_fuzz.py) and the atheris target
(tests/fuzz/fuzz_agent_structure.py).

An agent file is decoded into its JSON description (the tagged tree of
python/becca_cpp/_agent_file.py) and its engine; a mutation changes the tree where it has
meaning (a number made extreme, negative or huge, a value of another type, an array's dtype,
shape or elements, a key dropped, added or copied from another key, an enum string made
wrong), and the file is packed again with correct lengths and checksum, so every mutated file
passes the container's checks and reaches the agent's own.

The property (:func:`check`): the file is refused with ValueError, or it loads, runs 50 steps
and survives a save/load round trip, all without any other exception.
"""

from __future__ import annotations

import copy
import functools
import json
import math

import numpy as np

import becca_cpp as bc
from becca_cpp import _agent_file
from becca_cpp.worlds import Corridor, GridWorld

STEPS_AFTER_LOAD = 50

# Numbers a hostile file might hold: extremes, negatives, beyond int64 and uint64, non-finite.
EXTREME_NUMBERS = (-1, 0, 1, -3, -10 ** 7, -10 ** 9, 2 ** 31, 2 ** 32, 2 ** 53 + 1, 2 ** 63 - 1, 2 ** 63,
                   2 ** 64 - 1, 2 ** 64, 2 ** 70, -2 ** 63, -2 ** 63 - 1, -2 ** 70, 10 ** 30, 0.5, -0.5,
                   1e308, -1e308, 1e-320, math.nan, math.inf, -math.inf)
OTHER_VALUES = (None, True, False, "", "bogus", "follow", "continue", [], [1], [None], {"__dict__": {}},
                {"__tuple__": []}, {"__dict__": {"x": 1}})
DTYPES = ("|b1", "|u1", "<i8", "<u8", "<f8", "<i4", "<f4", "<U3", "|S2", "<c16", "O")
ENUM_STRINGS = ("bogus", "", "follow", "continue", "follow_chain", "explore_unfamiliar", "explore_no_plan",
                "explore_epsilon", "stored", "success", "following", "failure", "learned", "paper", "PCG64",
                "MT19937", "Generator", "FOLLOW")


def _world(name: str):
    if name == "grid":
        return GridWorld(seed=0)
    if name == "corridor":
        return Corridor(seed=0)
    if name == "arm":
        return bc.ArmWorld(seed=0)
    raise ValueError(name)


@functools.lru_cache(maxsize=None)
def base_files(steps: int = 300) -> dict:
    """{"<world>_<preset>": agent-file bytes}: agents on the grid, the corridor and the arm,
    with the default ("auto") and the "paper" preset, after ``steps`` steps, so that the
    planner, the narrowing and the recording parts hold non-trivial state.

    The files are version 1 (the JSON description these mutations change): written by the
    reference path (ReferenceAgent), which still writes it; bc.Agent reads them as a file of an
    earlier build. (bc.Agent's native path writes version 2, the C++ agent's binary file, whose
    hostile input the C++ reader checks: tests/cpp/test_agent_file.cpp.)"""
    from becca_cpp.agent import ReferenceAgent

    files = {}
    for world_name in ("grid", "corridor", "arm"):
        for preset in ("auto", "paper"):
            world = _world(world_name)
            agent = ReferenceAgent.for_world(world, seed=0, preset=preset)
            state = world.reset(seed=0)
            for _ in range(steps):
                state = world.step(agent.step(state))
            files[f"{world_name}_{preset}"] = agent.to_bytes()
    return files


def decode(data: bytes):
    """(description tree, engine bytes) of an agent file."""
    return _agent_file.unpack(data)


def encode(description, engine: bytes) -> bytes:
    """The bytes of an agent file holding ``description`` and ``engine`` (valid lengths and
    checksum). NaN and infinities are written as JSON's extensions (Python's json reads them)."""
    return _agent_file.pack(description, engine)


def _places(tree, path=()):
    """The (path, value) places a mutation may hit, the root excepted; a path is a tuple of
    keys/indices. An array is one place (its body is changed by :func:`_mutate_array`), and
    of a long list only its first, second and last items are, so that every field of the
    description is about as likely to be hit, however large the arrays beside it."""
    out = []
    if isinstance(tree, dict):
        if "__array__" in tree:
            return out
        for key, value in tree.items():
            out.append((path + (key,), value))
            out += _places(value, path + (key,))
    elif isinstance(tree, list):
        for i in sorted({0, 1, len(tree) - 1} & set(range(len(tree)))):
            out.append((path + (i,), tree[i]))
            out += _places(tree[i], path + (i,))
    return out


def _section(path) -> str:
    """The section of the description a place belongs to: "config", "state" (the agent's own
    fields) or "parts.<name>" (a part's state)."""
    keys = [k for k in path if k != "__dict__"]
    if keys[0] == "state" and len(keys) >= 3 and keys[1] == "parts":
        return f"parts.{keys[2]}"
    return str(keys[0])


def _get(tree, path):
    for key in path:
        tree = tree[key]
    return tree


def _set(tree, path, value):
    _get(tree, path[:-1])[path[-1]] = value


def _pick(rng, values):
    return values[int(rng.integers(len(values)))]


def _mutate_array(body: dict, rng) -> str:
    """Changes one thing of an ``__array__`` body in place; returns what it did."""
    choice = int(rng.integers(6))
    if choice == 0:
        body["dtype"] = _pick(rng, DTYPES)
        if "bits" in body and body["dtype"] != "|b1":  # a packed array read as numbers
            body["data"] = [1] * int(np.prod(body["shape"] or [1]))
            del body["bits"]
        return f"dtype -> {body['dtype']}"
    if choice == 1 and body["shape"]:
        axis = int(rng.integers(len(body["shape"])))
        body["shape"][axis] = max(0, body["shape"][axis] + int(_pick(rng, (-1, 1, -2, 8))))
        return f"shape -> {body['shape']}"
    if choice == 2:
        body["shape"] = [int(np.prod(body["shape"] or [1]))] if len(body["shape"]) > 1 else body["shape"] + [1]
        return f"rank -> {body['shape']}"
    if "data" in body and body["data"]:
        i = int(rng.integers(len(body["data"])))
        body["data"][i] = _pick(rng, EXTREME_NUMBERS + ("x", None, True, [1, 2]))
        return f"data[{i}] -> {body['data'][i]!r}"
    if "bits" in body:
        body["bits"] = _pick(rng, ("", "AA==", "/w==", "////////", "not base64!"))
        return f"bits -> {body['bits']}"
    body["shape"] = [0] * len(body["shape"])
    body["data"] = []
    return "emptied"


def mutate(description: dict, rng, count: int = 0) -> tuple:
    """(a mutated deep copy of ``description``, a list of what was changed): ``count``
    mutations (1-3 when 0), each at a place drawn with ``rng`` (a numpy Generator)."""
    tree = copy.deepcopy(description)
    done = []
    for _ in range(count or int(rng.integers(1, 4))):
        # Each section equally likely (the config, the agent's own state, each part's state),
        # then a place within it: a part with few fields is hit as often as one with many.
        sections = {}
        for place in _places(tree):
            sections.setdefault(_section(place[0]), []).append(place)
        names = sorted(sections)
        places = sections[names[int(rng.integers(len(names)))]]
        path, value = places[int(rng.integers(len(places)))]
        where = "/".join(str(p) for p in path if p not in ("__dict__",))
        parent = _get(tree, path[:-1])
        body = value.get("__array__") if isinstance(value, dict) else None
        if (isinstance(body, dict) and isinstance(body.get("shape"), list)
                and all(isinstance(n, int) and not isinstance(n, bool) for n in body["shape"])
                and rng.random() < 0.8):
            done.append(f"{where}: {_mutate_array(value['__array__'], rng)}")
            continue
        if isinstance(parent, dict) and not path[-1].startswith("__") and rng.random() < 0.2:
            kind = int(rng.integers(3))
            if kind == 0:
                del parent[path[-1]]
                done.append(f"{where}: dropped")
            elif kind == 1:
                parent[path[-1] + "_extra"] = copy.deepcopy(value)
                done.append(f"{where}: duplicated under a new key")
            else:
                other = _pick(rng, list(parent))
                parent[path[-1]] = copy.deepcopy(parent[other])
                done.append(f"{where}: value of {other}")
            continue
        if isinstance(parent, list) and rng.random() < 0.3:
            if rng.random() < 0.5:
                del parent[path[-1]]
                done.append(f"{where}: list item dropped")
            else:
                parent.insert(path[-1], copy.deepcopy(value))
                done.append(f"{where}: list item duplicated")
            continue
        if isinstance(value, bool) or value is None:
            new = _pick(rng, OTHER_VALUES + EXTREME_NUMBERS[:6])
        elif isinstance(value, int) and rng.random() < 0.4:  # a plausible value: near the saved one
            new = _pick(rng, (value + 1, value - 1, value * 2, value // 2, value + 7, 0, 1, 2))
        elif isinstance(value, (int, float)):
            new = _pick(rng, EXTREME_NUMBERS) if rng.random() < 0.8 else _pick(rng, OTHER_VALUES)
        elif isinstance(value, str):
            new = _pick(rng, ENUM_STRINGS) if rng.random() < 0.8 else _pick(rng, OTHER_VALUES + EXTREME_NUMBERS[:4])
        else:
            new = _pick(rng, OTHER_VALUES + EXTREME_NUMBERS[:8])
        _set(tree, path, copy.deepcopy(new))
        done.append(f"{where}: {value!r:.40} -> {new!r}")
    return tree, done


def _states(agent, world_name: str):
    """The states to step a loaded agent with (a generator: send the command, get the next
    state): its world's when the agent still fits it, else random states of its width."""
    world = _world(world_name)
    if agent.n_bits == world.n_bits and np.array_equal(agent.command_mask, world.command_mask):
        state = world.reset(seed=1)
        while True:
            state = world.step((yield state))
    rng = np.random.default_rng(1)
    while True:
        yield rng.random(agent.n_bits) < 0.3


def check(data: bytes, world_name: str) -> str:
    """The property for one file: "refused" (ValueError on load) or "ran" (loaded, stepped
    :data:`STEPS_AFTER_LOAD` times, saved and loaded again to the same bytes, stepped once
    more). Any other exception propagates: the property is violated."""
    try:
        agent = bc.Agent.from_bytes(data)
    except ValueError:
        return "refused"
    states = _states(agent, world_name)
    state = next(states)
    for _ in range(STEPS_AFTER_LOAD):
        state = states.send(agent.step(state))
    again = agent.to_bytes()
    reloaded = bc.Agent.from_bytes(again)
    if reloaded.to_bytes() != again:
        raise AssertionError("a loaded agent does not round-trip to the same bytes")
    reloaded.step(state)
    return "ran"


def describe_case(name: str, changes) -> str:
    return f"{name}: " + "; ".join(changes)


def dump(description) -> str:
    return json.dumps(description)[:2000]
