"""The agent file (docs/file-formats.md, "Agent file"): a whole Agent in one file.

A loaded agent must continue exactly where the saved one stopped: the same commands, step for
step, from the same world state. The same holds for pickle and copy.deepcopy, which go through
the same bytes. A damaged agent file raises ValueError.
"""

import copy
import json
import pickle

import numpy as np
import pytest

import becca_cpp as bc
from becca_cpp import _agent_config
from becca_cpp.agent import ReferenceAgent
from file_layout import with_crc
from grid import Grid


def drive(world, agent, state, steps):
    """(last state, (steps, n_bits) commands) of ``steps`` agent steps on ``world``."""
    commands = []
    for _ in range(steps):
        command = agent.step(state)
        commands.append(np.array(command))
        state = world.step(command)
    return state, np.array(commands)


# The default agent (preset "learned": its bit statistics and re-planning state travel in the
# file), the paper's agent, and one with recording, chains and a capacity (the Planner then
# has a chain in its state).
CONFIGS = {
    "default": {},
    "paper": {"preset": "paper"},
    "recording_chains": {"record": True, "chains": True, "capacity": 400},
}


@pytest.mark.parametrize("config", CONFIGS)
def test_a_loaded_agent_issues_the_same_commands_as_the_original(tmp_path, config):
    world = Grid(size=4)
    agent = bc.Agent.for_world(world, seed=3, **CONFIGS[config])
    state, _ = drive(world, agent, world.reset(), 2000)
    agent.save(tmp_path / "agent.becca")
    loaded = bc.Agent.load(tmp_path / "agent.becca")
    twin = copy.deepcopy(world)
    _, original = drive(world, agent, state, 1000)
    _, restored = drive(twin, loaded, state, 1000)
    np.testing.assert_array_equal(original, restored)
    assert loaded.steps == agent.steps and loaded.preset == agent.preset
    if agent.bit_statistics is not None:
        assert loaded.bit_statistics.states == agent.bit_statistics.states > 0


def test_the_agent_file_keeps_the_configuration(tmp_path):
    world = Grid(size=3)
    context = np.zeros(world.n_bits, dtype=bool)
    context[: world.n_cells] = True
    agent = bc.Agent.for_world(world, seed=1, context_mask=context, record=True, chains=True, max_length=7,
                               exploration=bc.ExplorationSchedule(0.2, 0.01, 500.0), discount=0.7)
    agent.save(tmp_path / "agent.becca")
    loaded = bc.Agent.load(tmp_path / "agent.becca")
    np.testing.assert_array_equal(loaded.context_mask, agent.context_mask)
    assert loaded.engine.params == agent.engine.params and loaded.engine.recording == agent.engine.recording
    assert repr(loaded.planner) == repr(agent.planner)
    np.testing.assert_array_equal(loaded.commands, agent.commands)
    np.testing.assert_array_equal(loaded.goal.masks, agent.goal.masks)


def test_the_agent_file_holds_the_learned_rules_themselves_not_their_name(tmp_path, monkeypatch):
    # The default preset names its rules "default"; the file must hold the rules, so a later
    # version with other defaults still loads the agent that was saved.
    world = Grid(size=4)
    agent = bc.Agent.for_world(world, seed=3)
    saved_view, saved_context = dict(agent.coarse_record_view), dict(agent.learned_context)
    agent.save(tmp_path / "agent.becca")
    # (the defaults are read where the keywords are checked, becca_cpp._agent_config)
    monkeypatch.setattr(_agent_config, "COARSE_RECORD_VIEW", {**bc.agent.COARSE_RECORD_VIEW, "min_support": 7})
    monkeypatch.setattr(_agent_config, "LEARNED_CONTEXT", {**bc.agent.LEARNED_CONTEXT, "min_frequency": 0.5})
    loaded = bc.Agent.load(tmp_path / "agent.becca")
    assert loaded.coarse_record_view == saved_view and loaded.learned_context == saved_context
    assert bc.Agent.for_world(world, seed=3).coarse_record_view["min_support"] == 7  # the patch is in effect


@pytest.mark.parametrize("copier", [copy.deepcopy, lambda a: pickle.loads(pickle.dumps(a))])
def test_a_copied_agent_continues_like_the_original(copier):
    world = Grid(size=4)
    agent = bc.Agent.for_world(world, seed=5, record=True, chains=True)
    state, _ = drive(world, agent, world.reset(), 500)
    clone, twin = copier(agent), copy.deepcopy(world)
    _, original = drive(world, agent, state, 300)
    _, copied = drive(twin, clone, state, 300)
    np.testing.assert_array_equal(original, copied)
    assert clone.engine is not agent.engine


def test_a_goal_callback_travels_with_pickle_and_must_be_passed_to_load(tmp_path):
    world = Grid(size=3)
    agent = bc.Agent.for_world(world, seed=0, goal_callback=_corner_goal)
    assert pickle.loads(pickle.dumps(agent)).goal_callback is _corner_goal
    agent.save(tmp_path / "agent.becca")
    with pytest.raises(ValueError, match="goal_callback"):
        bc.Agent.load(tmp_path / "agent.becca")
    assert bc.Agent.load(tmp_path / "agent.becca", goal_callback=_corner_goal).goal_callback is _corner_goal


def _corner_goal(agent, state):
    return None


def test_load_still_reads_an_engine_file_with_its_arguments(tmp_path):
    world = Grid(size=3)
    agent = bc.Agent.for_world(world, seed=0)
    drive(world, agent, world.reset(), 200)
    agent.engine.save(tmp_path / "engine.bin")
    loaded = bc.Agent.load(tmp_path / "engine.bin", world.command_mask, world.goal_mask(), seed=0)
    np.testing.assert_array_equal(loaded.engine.library.ids(), agent.engine.library.ids())
    with pytest.raises(ValueError, match="command_mask and goal"):
        bc.Agent.load(tmp_path / "engine.bin")


def test_arguments_given_to_load_must_agree_with_the_agent_file(tmp_path):
    world = Grid(size=3)
    bc.Agent.for_world(world, seed=0).save(tmp_path / "agent.becca")
    other_mask = np.zeros(world.n_bits, dtype=bool)
    other_mask[-1] = True
    with pytest.raises(ValueError, match="command_mask"):
        bc.Agent.load(tmp_path / "agent.becca", other_mask)
    with pytest.raises(ValueError, match="seed"):
        bc.Agent.load(tmp_path / "agent.becca", seed=1)
    with pytest.raises(ValueError, match="max_length"):
        bc.Agent.load(tmp_path / "agent.becca", max_length=3)
    corner = world.cell_mask(0, 2)
    np.testing.assert_array_equal(bc.Agent.load(tmp_path / "agent.becca", goal=corner).goal.masks[0], corner)


def test_every_changed_byte_of_an_agent_file_raises_value_error(tmp_path):
    world = Grid(size=2)
    agent = bc.Agent.for_world(world, seed=0)
    drive(world, agent, world.reset(), 50)
    data = agent.to_bytes()
    for offset in range(0, len(data), 7):
        damaged = bytearray(data)
        damaged[offset] ^= 0x20
        with pytest.raises(ValueError):
            bc.Agent.from_bytes(bytes(damaged))


def test_a_truncated_or_padded_agent_file_is_refused_by_its_size(tmp_path):
    world = Grid(size=2)
    data = bc.Agent.for_world(world, seed=0).to_bytes()
    path = tmp_path / "agent.becca"
    for bad in (data[:-1], data + b"\0", data[:30]):
        path.write_bytes(bad)
        with pytest.raises(ValueError, match="truncated|header"):
            bc.Agent.load(path)


def test_an_agent_file_naming_a_module_not_imported_is_refused():
    # Loading never imports a module named by a file (a file must not choose code to run).
    world = Grid(size=2)
    data = bc.Agent.for_world(world, seed=0, planner=bc.Planner).to_bytes()
    forged = data.replace(b"becca_cpp.planner:Planner", b"zzzzzzzzz.planner:Planner")  # same length
    assert forged != data
    with pytest.raises(ValueError, match="not imported"):
        bc.Agent.from_bytes(with_crc(forged[:-4]))


class CountingPart:
    """A stand-in for a new stateful component: joins the file through STATE_PARTS."""

    def __init__(self):
        self.count = 0

    def get_state(self):
        return {"count": self.count}

    def set_state(self, state):
        self.count = state["count"]


class AgentWithAPart(bc.Agent):
    STATE_PARTS = bc.Agent.STATE_PARTS + ("counter",)

    def __init__(self, *args, **kwargs):
        self.counter = CountingPart()
        super().__init__(*args, **kwargs)

    def step(self, state):
        self.counter.count += 1
        return super().step(state)


def test_a_new_stateful_part_joins_the_file_through_its_hook(tmp_path):
    world = Grid(size=3)
    agent = AgentWithAPart.for_world(world, seed=0)
    drive(world, agent, world.reset(), 40)
    agent.save(tmp_path / "agent.becca")
    loaded = AgentWithAPart.load(tmp_path / "agent.becca")
    assert isinstance(loaded, AgentWithAPart) and loaded.counter.count == 40


def test_an_agent_is_not_loaded_from_a_pipe_or_saved_over_a_symlink(tmp_path):
    import os

    os.mkfifo(tmp_path / "pipe")
    with pytest.raises(OSError, match="not a regular file"):
        bc.Agent.load(tmp_path / "pipe")
    world = Grid(size=2)
    agent = bc.Agent.for_world(world, seed=0)
    agent.save(tmp_path / "agent.becca")
    (tmp_path / "link.becca").symlink_to(tmp_path / "agent.becca")
    with pytest.raises(OSError, match="symbolic link"):
        agent.save(tmp_path / "link.becca")


def test_engine_load_reads_the_engine_of_an_agent_file_of_version_1(tmp_path):
    # Files written by Agent.save before agent files existed were engine files; readers that
    # load them with bc.Engine.load keep working on agent files of version 1 (what the reference
    # path writes, and earlier builds).
    world = Grid(size=3)
    agent = ReferenceAgent.for_world(world, seed=0)
    drive(world, agent, world.reset(), 200)
    agent.save(tmp_path / "agent.becca")
    assert bc.Engine.load(tmp_path / "agent.becca").to_bytes() == agent.engine.to_bytes()
    data = (tmp_path / "agent.becca").read_bytes()
    (tmp_path / "cut.becca").write_bytes(data[:-1])
    with pytest.raises(ValueError, match="size"):
        bc.Engine.load(tmp_path / "cut.becca")


def test_engine_load_reads_the_engine_of_an_agent_file_of_version_2(tmp_path):
    # The native path's file (version 2, the C++ agent's): bc.Engine.load reads the whole file
    # (checked as Agent.load checks it) and gives its engine.
    world = Grid(size=3)
    agent = bc.Agent.for_world(world, seed=0)
    drive(world, agent, world.reset(), 200)
    agent.save(tmp_path / "agent.becca")
    assert (tmp_path / "agent.becca").read_bytes()[8] == 2
    assert bc.Engine.load(tmp_path / "agent.becca").to_bytes() == agent.engine.to_bytes()
    data = (tmp_path / "agent.becca").read_bytes()
    (tmp_path / "cut.becca").write_bytes(data[:-1])
    with pytest.raises(ValueError):
        bc.Engine.load(tmp_path / "cut.becca")


def test_a_random_generator_state_out_of_range_is_a_value_error():
    # Found by the agent-file fuzzer: numpy raises OverflowError for a PCG64 state above 2**128.
    from becca_cpp import _agent_file

    agent = ReferenceAgent.for_world(Grid(size=2), seed=0, preset="paper")
    description, engine = _agent_file.unpack(agent.to_bytes())
    description["state"]["__dict__"]["rng"]["__dict__"]["state"]["__dict__"]["state"] = 2 ** 200
    with pytest.raises(ValueError, match="not a valid PCG64 state"):
        bc.Agent.from_bytes(_agent_file.pack(description, engine))


def forged(agent, change):
    """An agent file with a valid checksum whose description ``change(description)`` rewrote."""
    from becca_cpp import _agent_file

    description, engine = _agent_file.unpack(agent.to_bytes())
    change(description)
    return _agent_file.pack(description, engine)


@pytest.mark.parametrize("tag,name", [("__object__", "io:FileIO"), ("__class__", "io:FileIO"),
                                      ("__object__", "becca_cpp:Goal"), ("__class__", "builtins:dict")])
def test_an_agent_file_makes_no_object_but_a_planner(tmp_path, tag, name):
    # A file that named any class of an imported module could run its constructor with
    # arguments of its choosing (io.FileIO would empty a file) before the load failed.
    victim = tmp_path / "precious.txt"
    victim.write_bytes(b"precious data\n")
    agent = ReferenceAgent.for_world(Grid(size=2), seed=0)

    def to_file_io(description):
        body = {"class": name, "config": {"__dict__": {"file": str(victim), "mode": "w"}}}
        description["config"]["__dict__"]["planner"] = {tag: body if tag == "__object__" else name}

    with pytest.raises(ValueError, match="not a planner"):
        bc.Agent.from_bytes(forged(agent, to_file_io))
    assert victim.read_bytes() == b"precious data\n"


def test_a_planner_object_or_class_still_loads_from_its_file():
    world = Grid(size=2)
    for planner in (bc.Planner(discount=0.7), bc.Planner):
        agent = bc.Agent.for_world(world, seed=0, planner=planner)
        loaded = bc.Agent.from_bytes(agent.to_bytes())
        assert type(loaded.planner) is bc.Planner and repr(loaded.planner) == repr(agent.planner)


def test_a_description_nested_too_deeply_is_a_value_error():
    from becca_cpp import _agent_file

    data = ReferenceAgent.for_world(Grid(size=2), seed=0).to_bytes()
    description, engine = _agent_file.unpack(data)
    text = json.dumps(description).replace('"steps":', '"deep": ' + "[" * 100_000 + "]" * 100_000 + ', "steps":', 1)
    raw = text.encode()
    head = _agent_file._HEADER.pack(_agent_file.AGENT_FILE_MAGIC, _agent_file.AGENT_FILE_VERSION, len(raw), len(engine))
    body = head + raw + engine
    with pytest.raises(ValueError, match="nested too deeply"):
        bc.Agent.from_bytes(with_crc(body))


def test_an_agent_file_whose_engine_has_other_bits_is_refused():
    from becca_cpp import _agent_file

    agent = ReferenceAgent.for_world(Grid(size=2), seed=0)
    description, _ = _agent_file.unpack(agent.to_bytes())
    other = bc.Engine(agent.n_bits + 3).to_bytes()
    with pytest.raises(ValueError, match="bits per state"):
        bc.Agent.from_bytes(_agent_file.pack(description, other))
