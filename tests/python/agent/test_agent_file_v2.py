"""bc.Agent and the agent file version 2 (docs/file-formats.md, "Agent file, version 2"; issue 34
item 3): the native path writes the C++ agent's file with Python's part in its extras, and
bc.Agent reads version 2 (its own and a C++ program's) and version 1.

A loaded agent must be the saved one: the same constructor arguments and attributes, and the same
commands step for step from the same world state; after the same steps it saves the same bytes.
"""

import copy
import json
import pickle
import struct
import zlib

import numpy as np
import pytest

import becca_cpp as bc
from becca_cpp import _agent_file, _agent_file2, _core
from becca_cpp.agent import ReferenceAgent
from grid import Grid


def drive(world, agent, state, steps):
    commands = []
    for _ in range(steps):
        command = agent.step(state)
        commands.append(np.array(command))
        state = world.step(command)
    return state, np.array(commands)


def _encoded_arguments(agent):
    return json.dumps(_agent_file.encode(agent._init_arguments, "config", _agent_file.Callables()))


def _attributes(agent):
    return {"steps": agent.steps, "projections_added": agent.projections_added, "last_event": agent.last_event,
            "last_decision": agent.last_decision, "preset": agent.preset, "seed": agent.seed,
            "goal": None if agent.goal is None else np.asarray(agent.goal.masks).tobytes(),
            "hazard": None if agent.hazard is None else np.asarray(agent.hazard.masks).tobytes(),
            "commands": agent.commands.tobytes(), "rng": repr(agent.rng.bit_generator.state),
            "planner": repr(agent.planner), "planner_state": repr(agent.planner.get_state()),
            "library": len(agent.engine.library),
            "bit_statistics": None if agent.bit_statistics is None else agent.bit_statistics.states,
            "co_activation": None if agent.co_activation is None else repr(agent.co_activation.get_state())}


CONFIGS = {"default": {}, "paper": {"preset": "paper"},
           "hazard": {"hazard": "a corner"},
           "recording_chains": {"record": True, "chains": True, "capacity": 400}}


@pytest.mark.parametrize("config", CONFIGS)
@pytest.mark.parametrize("how", ["file", "pickle", "deepcopy"])
def test_a_round_trip_writes_version_2_and_continues_exactly(tmp_path, config, how):
    world = Grid(size=4)
    keywords = dict(CONFIGS[config])
    if "hazard" in keywords:  # a state bit that is neither a command nor the goal
        free = np.flatnonzero(~world.command_mask & ~np.asarray(world.goal_mask()))
        keywords["hazard"] = np.eye(1, world.n_bits, free[-1], dtype=bool)[0]
    agent = bc.Agent.for_world(world, seed=3, **keywords)
    state, _ = drive(world, agent, world.reset(), 1500)
    data = agent.to_bytes()
    assert data[:8] == b"BECCAAGT" and _agent_file2.version_of(data) == 2
    if how == "file":
        agent.save(tmp_path / "agent.becca")
        assert (tmp_path / "agent.becca").read_bytes() == data
        loaded = bc.Agent.load(tmp_path / "agent.becca")
    elif how == "pickle":
        loaded = pickle.loads(pickle.dumps(agent))
    else:
        loaded = copy.deepcopy(agent)
    assert type(loaded) is bc.Agent and loaded._native is not None
    assert _encoded_arguments(loaded) == _encoded_arguments(agent)
    assert _attributes(loaded) == _attributes(agent)
    assert loaded.to_bytes() == data
    twin = copy.deepcopy(world)
    _, original = drive(world, agent, state, 800)
    _, restored = drive(twin, loaded, state, 800)
    np.testing.assert_array_equal(original, restored)
    assert _attributes(loaded) == _attributes(agent)
    assert loaded.to_bytes() == agent.to_bytes()


def test_draws_from_agent_rng_before_a_save_are_in_the_file():
    world = Grid(size=3)
    agent = bc.Agent.for_world(world, seed=1)
    state, _ = drive(world, agent, world.reset(), 300)
    agent.rng.random(5)  # the user's draws, taken into account at the next step
    loaded = bc.Agent.from_bytes(agent.to_bytes())
    assert loaded.rng.bit_generator.state == agent.rng.bit_generator.state
    twin = copy.deepcopy(world)
    np.testing.assert_array_equal(drive(world, agent, state, 300)[1], drive(twin, loaded, state, 300)[1])


def test_a_file_a_cpp_program_wrote_loads_as_a_bc_agent():
    # NativeAgent.to_bytes without extras is what a C++ program writes (becca::agent::to_bytes).
    world = Grid(size=4)
    native = _core.NativeAgent(world.n_bits, world.command_mask, bc.Goal(world.goal_mask()), seed=5,
                               preset="learned")
    state, _ = drive(world, native, world.reset(), 1200)
    data = native.to_bytes(extras={"written_by": b"c++"})
    agent = bc.Agent.from_bytes(data)
    assert type(agent) is bc.Agent and agent._native is not None
    assert agent.steps == 1200 and agent.seed == 5 and agent.preset is None
    assert agent.n_bits == world.n_bits and np.array_equal(agent.command_mask, world.command_mask)
    assert agent.bit_statistics.states == 1200
    twin = copy.deepcopy(world)
    np.testing.assert_array_equal(drive(world, native, state, 600)[1], drive(twin, agent, state, 600)[1])
    again = agent.to_bytes()
    assert _core.NativeAgent.from_bytes(again).file_extras["written_by"] == b"c++"  # (kept)
    assert bc.Agent.from_bytes(again).to_bytes() == again


def test_a_version_1_file_still_loads_and_continues():
    # The reference path writes version 1 (docs/agent.md, "Saving an agent"); bc.Agent reads it.
    world = Grid(size=4)
    reference = ReferenceAgent.for_world(world, seed=2)
    state, _ = drive(world, reference, world.reset(), 800)
    data = reference.to_bytes()
    assert _agent_file2.version_of(data) == 1
    loaded = bc.Agent.from_bytes(data)
    assert loaded._native is not None and loaded.steps == 800
    assert _agent_file2.version_of(loaded.to_bytes()) == 2
    twin = copy.deepcopy(world)
    np.testing.assert_array_equal(drive(world, reference, state, 500)[1], drive(twin, loaded, state, 500)[1])


class Eager(bc.Planner):
    def explore(self, *args, **kwargs):  # a rule of its own: the Python path
        return super().explore(*args, **kwargs)


def test_a_python_planner_keeps_version_1():
    world = Grid(size=3)
    agent = bc.Agent.for_world(world, seed=0, planner=Eager)
    assert agent._native is None
    state, _ = drive(world, agent, world.reset(), 200)
    data = agent.to_bytes()
    assert _agent_file2.version_of(data) == 1
    loaded = bc.Agent.from_bytes(data)
    assert type(loaded.planner) is Eager and loaded._native is None
    twin = copy.deepcopy(world)
    np.testing.assert_array_equal(drive(world, agent, state, 200)[1], drive(twin, loaded, state, 200)[1])


@pytest.mark.parametrize("version", [0, 3, 7, 2 ** 32 - 1])
def test_an_unknown_version_is_refused_naming_it(tmp_path, version):
    data = bytearray(bc.Agent.for_world(Grid(size=2), seed=0).to_bytes())
    data[8:12] = struct.pack("<I", version)
    data[-4:] = struct.pack("<I", zlib.crc32(bytes(data[:-4])))
    with pytest.raises(ValueError, match=f"version {version}"):
        bc.Agent.from_bytes(bytes(data))
    (tmp_path / "agent.becca").write_bytes(bytes(data))
    with pytest.raises(ValueError, match=f"version {version}"):
        bc.Agent.load(tmp_path / "agent.becca")


def test_a_damaged_version_2_file_is_a_value_error(tmp_path):
    data = bc.Agent.for_world(Grid(size=2), seed=0).to_bytes()
    for cut in (0, 11, 27, len(data) // 2, len(data) - 1):
        with pytest.raises(ValueError, match="agent file"):
            bc.Agent.from_bytes(data[:cut])
        (tmp_path / "cut.becca").write_bytes(data[:cut])
        with pytest.raises(ValueError):
            bc.Agent.load(tmp_path / "cut.becca")


def _with_python_extra(raw):
    agent = bc.Agent.for_world(Grid(size=2), seed=0)
    return agent._native.to_bytes(extras={"python": raw})


def _extra(agent, **changes):
    value = json.loads(_core.NativeAgent.from_bytes(agent.to_bytes()).file_extras["python"])
    value.update(changes)
    return json.dumps(value).encode()


@pytest.mark.parametrize("field,raw", [
    ("not valid JSON", b"{not json"), ("not valid JSON", b"\xff\xfe"), ("JSON object", b"[1, 2]"),
    ("format", b'{"format": 9}'), ("agent_class", b'{"format": 1, "agent_class": 5}'),
    ("preset", b'{"format": 1, "agent_class": "a:B", "preset": 3}'),
    ("config", b'{"format": 1, "agent_class": "a:B", "preset": null, "config": []}'),
    ("parts", b'{"format": 1, "agent_class": "a:B", "preset": null, "config": {"__dict__": {}}, "parts": 1}'),
    ("nested too deeply", b"[" * 100_000 + b"]" * 100_000)])
def test_hostile_python_extras_are_value_errors_naming_the_field(field, raw):
    with pytest.raises(ValueError, match=field):
        bc.Agent.from_bytes(_with_python_extra(raw))


def test_hostile_python_extras_of_the_right_shape_are_value_errors_naming_the_field(tmp_path):
    world = Grid(size=2)
    agent = bc.Agent.for_world(world, seed=0)
    native = agent._native
    config = json.loads(_extra(agent))["config"]
    cases = {
        "preset": _extra(agent, preset="fastest"),
        "disagrees": _extra(agent, config={"__dict__": {**config["__dict__"], "max_length": 5}}),
        "not a planner": _extra(agent, config={"__dict__": {**config["__dict__"],
                                                            "planner": {"__class__": "builtins:dict"}}}),
        "parts": _extra(agent, parts={"__dict__": {"planner": {"__dict__": {}}}}),
        "malformed": _extra(agent, config={"__dict__": {**config["__dict__"], "n_bits": {"__tuple__": 3}}}),
    }
    for field, raw in cases.items():
        with pytest.raises(ValueError, match=field):
            bc.Agent.from_bytes(native.to_bytes(extras={"python": raw}))


def test_python_extras_whose_masks_or_seed_differ_from_the_cpp_agent_are_refused():
    # Found by review: only NativeAgent.config was compared, so extras with another seed or
    # context mask loaded and the agent reported values the C++ agent did not use.
    world = Grid(size=2)
    agent = bc.Agent.for_world(world, seed=3)
    native = agent._native
    config = json.loads(_extra(agent))["config"]
    mask = np.zeros(world.n_bits, dtype=bool)
    mask[0] = True
    other_mask = json.loads(_extra(bc.Agent.for_world(world, seed=3, context_mask=mask)))
    for key, value in (("seed", 99), ("context_mask", other_mask["config"]["__dict__"]["context_mask"])):
        raw = _extra(agent, config={"__dict__": {**config["__dict__"], key: value}})
        with pytest.raises(ValueError, match=f"disagrees with the C\\+\\+ agent's {key}"):
            bc.Agent.from_bytes(native.to_bytes(extras={"python": raw}))
    assert bc.Agent.from_bytes(native.to_bytes(extras={"python": _extra(agent)})).seed == 3


def test_an_agent_loaded_from_an_engine_file_saves_a_file_that_loads(tmp_path):
    # Agent.load of an engine file (bc.Engine.save, or Agent.save before agent files existed)
    # makes the agent with the engine's parameters, which its version 2 file holds beside it.
    world = Grid(size=3)
    engine = bc.Engine(world.n_bits, capacity=300, max_length=8, record=True, max_window=4)
    engine.save(tmp_path / "engine.becca")
    agent = bc.Agent.load(tmp_path / "engine.becca", command_mask=world.command_mask, goal=world.goal_mask(), seed=0)
    state, _ = drive(world, agent, world.reset(), 200)
    loaded = bc.Agent.from_bytes(agent.to_bytes())
    assert loaded.engine.params == agent.engine.params and loaded.engine.params["capacity"] == 300
    twin = copy.deepcopy(world)
    np.testing.assert_array_equal(drive(world, agent, state, 200)[1], drive(twin, loaded, state, 200)[1])


def test_an_engine_with_other_parameters_is_refused_naming_it():
    # The file holds the configuration's parameters beside the engine, and C++ refuses a file in
    # which they differ: the C++ agent refuses such an engine when it is given (found by review:
    # NativeAgent took it and then wrote a file its own reader refused).
    world = Grid(size=3)
    agent = bc.Agent.for_world(world, seed=0, preset="paper")
    with pytest.raises(ValueError, match="engine: its learning parameters"):
        agent.engine = bc.Engine(world.n_bits, capacity=300)
    native = _core.NativeAgent(world.n_bits, world.command_mask, bc.Goal(world.goal_mask()), seed=0, preset="paper")
    with pytest.raises(ValueError, match="engine: its recording parameters"):
        native.engine = bc.Engine(world.n_bits, record=True)
    native.engine = bc.Engine(world.n_bits)  # (the same parameters: taken)
    _core.NativeAgent.from_bytes(native.to_bytes())
    agent.to_bytes()  # (the refused engine left the agent as it was)


def test_the_reference_path_reads_a_version_2_file_and_a_python_planner_cannot():
    world = Grid(size=4)
    agent = bc.Agent.for_world(world, seed=4)
    state, _ = drive(world, agent, world.reset(), 700)
    reference = ReferenceAgent.from_bytes(agent.to_bytes())
    assert type(reference) is ReferenceAgent and reference._native is None and reference.steps == 700
    twin = copy.deepcopy(world)
    np.testing.assert_array_equal(drive(world, agent, state, 400)[1], drive(twin, reference, state, 400)[1])
    with pytest.raises(ValueError, match="version 2 file holds the C\\+\\+ agent"):
        bc.Agent.from_bytes(agent.to_bytes(), planner=Eager)
