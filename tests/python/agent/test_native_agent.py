"""The C++ Agent (``_core.NativeAgent``, becca::agent::Agent) beside the Python Agent: the proof
that the port is exact (issue 34). The Python side is bc.Agent's reference path (``ReferenceAgent``:
the orchestration in Python); bc.Agent itself runs on the C++ Agent (its native path), and the
tests at the end compare the two paths of bc.Agent, its files and its views.

Both agents get the same states of one world (the world steps with the Python agent's command);
every step, the C++ agent's command, engine event, decision and plan id must equal the Python
agent's. Worlds: several of the suite (tests/python/goldens: ``becca_cpp.worlds.make``), and the
arm (subtask A), also with its goal changed twice (the goal setter, the per-goal counts and the
goal replay), for the default preset ("learned", ``Agent.for_world``'s) and "paper". With hazards
(issue 37): CartPole with the fall as the hazard and no goal, with a goal region and the fall,
FrozenLake's holes beside its goal, and the goal and the hazard changed during a run.
"""

from __future__ import annotations

import json
import pickle

import numpy as np
import pytest

import becca_cpp as bc
from becca_cpp import _core
from becca_cpp.agent import ReferenceAgent

# (world, steps, planning): suite worlds of the goldens of each kind, and the arm. "planning": the
# presets under which the world's run follows plans (the goldens' decision counts say so), for
# which the test also asserts that the run is not all exploration; on the others the two agents
# agree on the exploration draws and on what the engine learns.
BOTH, LEARNED, NONE = ("learned", "paper"), ("learned",), ()
CASES = [("corridor", 3000, BOTH), ("grid_noisy", 3000, BOTH), ("grid_delayed", 3000, BOTH),
         ("grid_moving", 3000, BOTH), ("frozenlake", 3000, BOTH), ("frozenlake_slippery", 2000, NONE),
         ("cliffwalking", 3000, LEARNED), ("taxi", 2000, NONE), ("mountaincar", 2000, NONE),
         ("pendulum", 3000, BOTH), ("two_rooms", 3000, BOTH), ("arm", 4000, LEARNED)]

def _world(name: str, seed: int):
    if name in ("arm", "arm_goals"):
        world = bc.ArmWorld(seed=seed)
        world.set_task(bc.SUBTASK_A)
        return world
    from becca_cpp import worlds as suite
    return suite.make(name, seed)


def _pair(world, seed: int, preset: str, **params):
    python = ReferenceAgent.for_world(world, seed=seed, preset=preset, **params)
    native = _core.NativeAgent(int(world.n_bits), world.command_mask, python.goal, seed=seed, preset=preset,
                               commands=python.commands, hazard=python.hazard)
    return python, native


def _run_side_by_side(world, python, native, steps: int, seed: int, switches=None, return_events=False):
    """Steps both agents on the same states; returns the Python agent's decisions (and, with
    ``events=True``, also its engine events). ``switches``: step -> a new goal, or a dict of
    attribute ("goal", "hazard") -> value set in that order."""
    switches = switches or {}
    state = world.reset(seed=seed)
    python.reset()
    native.reset()
    decisions, events = [], []
    for t in range(steps):
        if t in switches:
            change = switches[t] if isinstance(switches[t], dict) else {"goal": switches[t]}
            for attribute, value in change.items():
                setattr(python, attribute, value)
                setattr(native, attribute, value)
        command = python.step(state)
        got = native.step(state)
        where = f"step {t}: python {python.last_decision}/{python.last_event}, C++ {native.last_decision}/" \
                f"{native.last_event}"
        assert np.array_equal(got, command), "commands differ at " + where
        assert native.last_decision == python.last_decision, "decisions differ at " + where
        assert native.last_event == python.last_event, "events differ at " + where
        assert native.last_plan_id == python.planner.last_plan_id, "plan ids differ at " + where
        decisions.append(python.last_decision)
        events.append(python.last_event)
        state = world.step(command)
    assert native.steps == python.steps == steps
    assert native.library_size == len(python.engine.library)
    assert native.projections_added == python.projections_added
    close = getattr(world, "close", None)
    if callable(close):
        close()
    return (decisions, events) if return_events else decisions


@pytest.mark.parametrize("preset", ["learned", "paper"])
@pytest.mark.parametrize("name,steps,planning", CASES)
def test_same_commands_and_decisions(name, steps, planning, preset):
    seed = 10
    world = _world(name, seed)
    python, native = _pair(world, seed, preset)
    decisions = _run_side_by_side(world, python, native, steps, seed)
    # the runs exercise the Planner's rules, not only exploration
    kinds = set(decisions)
    if preset in planning:
        assert "follow" in kinds or "follow_chain" in kinds, kinds


@pytest.mark.parametrize("seed", [11, 12])
def test_arm_default_other_seeds(seed):
    world = _world("arm", seed)
    python, native = _pair(world, seed, "learned")
    _run_side_by_side(world, python, native, 3000, seed)


@pytest.mark.parametrize("preset", ["learned", "paper"])
def test_arm_with_goal_changes(preset):
    # the goldens' arm_goals: the novel goal joints_15_125 of becca goals, then the reach goal again
    from becca_cpp.experiments.goals import goal_masks
    seed = 10
    world = _world("arm_goals", seed)
    python, native = _pair(world, seed, preset)
    novel, reach = bc.Goal(goal_masks(world, "joints", (15.0, 125.0))), bc.Goal(world.goal_mask())
    decisions = _run_side_by_side(world, python, native, 4000, seed, switches={1000: novel, 2500: reach})
    assert "follow_chain" in decisions or preset == "paper"
    assert np.array_equal(np.asarray(native.goal.masks), np.asarray(reach.masks))


def test_presets_are_pythons():
    """AgentConfig::learned() / paper() hold what bc.Agent.for_world's presets configure."""
    world = _world("arm", 0)
    for preset in ("learned", "paper"):
        python = ReferenceAgent.for_world(world, seed=0, preset=preset)
        config = _core.NativeAgent.preset_config(preset)
        assert config["engine"] == python.engine.params, preset
        assert config["recording"] == python.engine.recording, preset
        planner = dict(python.planner.get_config())
        schedule = planner.pop("exploration")
        native_planner = dict(config["planner"])
        table = native_planner.pop("discount_power")
        assert native_planner.pop("exploration") == (schedule.start, schedule.end, schedule.half_life), preset
        assert native_planner == planner, preset
        # the Python Planner's table is NumPy's, which the presets carry (agent.hpp)
        assert table == python.planner._discount_power.tolist(), (
            "numpy's discount table on this machine differs from the one AgentConfig's presets carry "
            "(numpy_discount_power_0_8, recorded on an AVX-512 machine): pass discount_power=")
        assert config["learned_context"] == python.learned_context, preset
        assert config["coarse_record_view"] == python.coarse_record_view, preset
        assert config["goal_replay"] == (None if python.goal_replay is None else python.goal_replay.rule), preset


def test_bad_input_is_a_value_error():
    world = _world("corridor", 0)
    mask, goal = world.command_mask, world.goal_mask()
    with pytest.raises(ValueError, match="preset"):
        _core.NativeAgent(int(world.n_bits), mask, goal, seed=1, preset="named_views")
    with pytest.raises(ValueError, match="seed"):
        _core.NativeAgent(int(world.n_bits), mask, goal, seed=-1)
    with pytest.raises(ValueError, match="commands"):
        _core.NativeAgent(int(world.n_bits), mask, goal, seed=1, commands=np.ones((2, 3), dtype=bool))
    with pytest.raises(ValueError, match="commands"):
        _core.NativeAgent(int(world.n_bits), mask, goal, seed=1, commands=np.ones((2, int(world.n_bits)), dtype=bool))
    with pytest.raises(ValueError, match="n_bits"):
        _core.NativeAgent(0, mask, goal, seed=1)
    with pytest.raises(ValueError, match="discount_power"):
        _core.NativeAgent(int(world.n_bits), mask, goal, seed=1, discount_power=[1.0] * 3)
    agent = _core.NativeAgent(int(world.n_bits), mask, goal, seed=1)
    with pytest.raises(ValueError):
        agent.step(np.zeros(int(world.n_bits) + 1, dtype=bool))
    assert agent.steps == 0 and agent.last_decision is None and agent.last_event is None


def test_long_run_where_the_discount_table_matters():
    # grid_delayed, seed 10, default preset: with std::pow's discount table instead of NumPy's the
    # C++ agent first decides otherwise at step 4972 (measured; docs/cpp.md, "The discount
    # table"); with the preset's table the two agents agree throughout.
    seed = 10
    world = _world("grid_delayed", seed)
    python, native = _pair(world, seed, "learned")
    _run_side_by_side(world, python, native, 6000, seed)


def test_uninitialised_object_and_threads():
    world = _world("corridor", 0)
    blank = _core.NativeAgent.__new__(_core.NativeAgent)
    with pytest.raises(TypeError, match="NativeAgent"):
        blank.step(world.reset(seed=0))
    # two threads stepping one agent: the calls are serialised (no crash, every step counted)
    import threading
    agent = _core.NativeAgent(int(world.n_bits), world.command_mask, world.goal_mask(), seed=1)
    state = world.reset(seed=0)

    errors = []

    def work():
        try:
            for _ in range(500):
                command = agent.step(state)
                assert command.shape == (world.n_bits,) and not (command & ~world.command_mask).any()
        except Exception as error:  # raised in the test's thread below, not only printed
            errors.append(error)

    threads = [threading.Thread(target=work) for _ in range(2)]
    for thread in threads:
        thread.start()
    for thread in threads:
        thread.join()
    assert not errors, errors
    assert agent.steps == 1000


def test_arm_named_views_preset_through_the_config():
    # Python's "named_views" preset (context projection over relative_fine, recording over the joints'
    # view, chains) has no C++ preset; its parts are AgentConfig fields, given here over "paper".
    seed = 10
    world = _world("arm", seed)
    python = ReferenceAgent.for_world(world, seed=seed, preset="named_views")
    native = _core.NativeAgent(int(world.n_bits), world.command_mask, python.goal, seed=seed, preset="paper",
                               commands=python.commands, context_mask=python.context_mask,
                               record_view=python.record_view,
                               engine={"max_length": 16, "max_window": 5, "capacity": 10_000, "record": True},
                               planner={"chains": True})
    assert native.config["engine"] == python.engine.params
    assert native.config["recording"] == python.engine.recording
    decisions = _run_side_by_side(world, python, native, 3000, seed)
    assert "follow_chain" in decisions or "follow" in decisions


@pytest.mark.parametrize("name", ["grid_noisy", "two_rooms"])
def test_observation_and_context_masks(name):
    # the default agent with an observation mask (every third non-goal, non-command bit left out)
    # and a context mask (the observed bits): both transforms beside the learned ones
    seed = 11
    world = _world(name, seed)
    goal_bits = np.asarray(world.goal_mask(), dtype=bool).reshape(-1, int(world.n_bits)).any(axis=0)
    sensors = np.flatnonzero(~np.asarray(world.command_mask, dtype=bool) & ~goal_bits)
    observed = ~np.asarray(world.command_mask, dtype=bool)
    observed[sensors[::3]] = False
    python = ReferenceAgent.for_world(world, seed=seed, observation_mask=observed, context_mask=observed)
    native = _core.NativeAgent(int(world.n_bits), world.command_mask, python.goal, seed=seed,
                               commands=python.commands, observation_mask=observed, context_mask=observed)
    _run_side_by_side(world, python, native, 3000, seed)
    assert native.projections_added > 0


def test_group_overrides_are_checked():
    world = _world("corridor", 0)
    n, mask, goal = int(world.n_bits), world.command_mask, world.goal_mask()
    with pytest.raises(ValueError, match="engine: unknown key"):
        _core.NativeAgent(n, mask, goal, seed=1, engine={"max_lenght": 8})
    with pytest.raises(ValueError, match="max_length"):
        _core.NativeAgent(n, mask, goal, seed=1, engine={"max_length": 1})
    with pytest.raises(ValueError, match="planner\\['chains'\\]"):
        _core.NativeAgent(n, mask, goal, seed=1, planner={"chains": "yes"})
    with pytest.raises(ValueError, match="Planner.discount"):
        _core.NativeAgent(n, mask, goal, seed=1, planner={"discount": 1.5})
    with pytest.raises(ValueError, match="record_view"):
        _core.NativeAgent(n, mask, goal, seed=1, preset="paper", record_view=~np.asarray(mask, dtype=bool))
    with pytest.raises(ValueError, match="context_mask"):
        _core.NativeAgent(n, mask, goal, seed=1, context_mask=np.zeros(n + 1, dtype=bool))
    agent = _core.NativeAgent(n, mask, goal, seed=1, planner={"discount": 0.5})
    assert agent.config["planner"]["discount"] == 0.5 and agent.config["planner"]["discount_power"] == []


# Hazards (issue 37). GymWorld's CartPole as scripts/hazard_runs.py poses it: the fall as the hazard
# with no goal, or with the goal region "upright and still" (the two central angle bins and the two
# central angular-velocity bins); FrozenLake (slippery) with its holes as the hazard.
CARTPOLE = dict(bins=10, low=[-2.4, -3.0, -0.21, -3.0], high=[2.4, 3.0, 0.21, 3.0])


def _upright(world):
    angle, velocity = world.group("observation[2]"), world.group("observation[3]")
    masks = []
    for i in (4, 5):
        for j in (4, 5):
            mask = np.zeros(int(world.n_bits), dtype=bool)
            mask[angle.start + i] = mask[velocity.start + j] = True
            masks.append(mask)
    return bc.Goal(np.array(masks))


def _hazard_world(name: str, seed: int):
    gymnasium = pytest.importorskip("gymnasium")
    from becca_cpp.gym import GymWorld
    if name == "frozenlake_holes":
        return GymWorld(gymnasium.make("FrozenLake-v1", is_slippery=True), hazards=("terminated",), seed=seed)
    return GymWorld("CartPole-v1", **CARTPOLE, goal=None, hazards=("terminated",), seed=seed)


@pytest.mark.parametrize("preset", ["learned", "paper"])
@pytest.mark.parametrize("name", ["cartpole", "cartpole_upright", "frozenlake_holes"])
def test_hazards_same_commands_and_decisions(name, preset):
    seed = 10
    world = _hazard_world(name, seed)
    params = {"goal": _upright(world)} if name == "cartpole_upright" else {}
    python, native = _pair(world, seed, preset, **params)
    assert python.hazard is not None and native.hazard is not None
    assert (python.goal is None) == (native.goal is None) == (name == "cartpole")
    decisions, events = _run_side_by_side(world, python, native, 3000, seed, return_events=True)
    # the runs reach the hazard (hazard events with no plan followed, failures of followed plans)
    assert "hazard" in events, set(events)
    if name == "cartpole_upright" or (name == "frozenlake_holes" and preset == "learned"):
        # (the paper's agent reaches no plan on the slippery lake in this budget)
        assert "follow" in decisions or "follow_chain" in decisions, set(decisions)


@pytest.mark.parametrize("preset", ["learned", "paper"])
def test_hazard_and_goal_changes(preset):
    # CartPole with the fall as the hazard: a goal region comes (per-goal counts, replay), goes
    # (no goal), comes again; then the hazard is dropped (the goal alone) and given back.
    seed = 11
    world = _hazard_world("cartpole", seed)
    python, native = _pair(world, seed, preset)
    upright, hazard = _upright(world), python.hazard
    switches = {500: upright, 1200: {"goal": None}, 1700: upright, 2200: {"hazard": None}, 2600: {"hazard": hazard}}
    decisions, events = _run_side_by_side(world, python, native, 3000, seed, switches=switches, return_events=True)
    assert "hazard" in events[:500] and "hazard" not in events[2200:2600]
    assert np.array_equal(np.asarray(native.hazard.masks), np.asarray(hazard.masks))


def test_hazard_bad_input():
    world = _hazard_world("cartpole", 0)
    n, mask, hazard = int(world.n_bits), world.command_mask, world.hazard_mask()
    with pytest.raises(ValueError, match="goal"):
        _core.NativeAgent(n, mask, None, seed=1)
    with pytest.raises(ValueError, match="hazard"):
        _core.NativeAgent(n, mask, None, seed=1, hazard=np.ones((1, n + 1), dtype=bool))
    agent = _core.NativeAgent(n, mask, None, seed=1, hazard=hazard)
    assert agent.goal is None
    with pytest.raises(ValueError, match="hazard"):
        agent.hazard = None  # no goal: the agent would have neither
    with pytest.raises(ValueError, match="hazard"):
        agent.hazard = np.ones((1, n + 1), dtype=bool)
    agent.goal = _upright(world)
    agent.hazard = None
    assert agent.hazard is None
    with pytest.raises(ValueError, match="goal"):
        agent.goal = None  # no hazard any more
    assert agent.goal is not None


def test_rng_state_is_numpys_both_ways():
    # The C++ Agent's PCG64 state in numpy's terms: after the same steps it equals the Python
    # Agent's rng state; a C++ Agent of another seed given the Python Agent's state at the start
    # then makes the same run; bad dicts are refused naming the key.
    seed = 12
    world = _world("grid_noisy", seed)
    python, native = _pair(world, seed, "learned")
    assert native.rng_state == python.rng.bit_generator.state
    _run_side_by_side(world, python, native, 1500, seed)
    assert native.rng_state == python.rng.bit_generator.state
    world = _world("grid_noisy", seed)
    python = ReferenceAgent.for_world(world, seed=seed)
    other = _core.NativeAgent(int(world.n_bits), world.command_mask, python.goal, seed=seed + 1,
                              commands=python.commands)
    assert other.rng_state != python.rng.bit_generator.state
    other.rng_state = python.rng.bit_generator.state
    _run_side_by_side(world, python, other, 1500, seed)
    assert other.rng_state == python.rng.bit_generator.state
    state = dict(python.rng.bit_generator.state)
    with pytest.raises(ValueError, match="bit_generator"):
        other.rng_state = {**state, "bit_generator": "MT19937"}
    with pytest.raises(ValueError, match="uinteger"):
        other.rng_state = {**state, "uinteger": -1}
    with pytest.raises(TypeError, match="state"):
        other.rng_state = 5
    assert other.rng_state == python.rng.bit_generator.state  # unchanged by the refused ones


@pytest.mark.parametrize("name,preset", [("two_rooms", "learned"), ("corridor", "paper"), ("cartpole_upright", "learned")])
def test_engine_bytes_equal_the_python_agents(name, preset):
    # After the same run the C++ Agent's engine is the Python Agent's byte for byte (the engine
    # part of the agent file), and Engine.from_bytes reads it.
    seed = 10
    world = _hazard_world("cartpole", seed) if name == "cartpole_upright" else _world(name, seed)
    params = {"goal": _upright(world)} if name == "cartpole_upright" else {}
    python, native = _pair(world, seed, preset, **params)
    _run_side_by_side(world, python, native, 2000, seed)
    data = native.engine_bytes()
    assert data == python.engine.to_bytes()
    engine = _core.Engine.from_bytes(data)
    assert engine.n_bits == python.n_bits and len(engine.library) == native.library_size > 0


@pytest.mark.parametrize("planner", [{"hazard_weight": 3.0}, {"hazard_explore_with_goal": False},
                                     {"hazard_goal_explore_horizon": 1}])
def test_hazard_planner_keys(planner):
    # the Planner's hazard parameters through the planner group, beside the default's: the same run
    seed = 10
    world = _hazard_world("frozenlake_holes", seed)
    python = ReferenceAgent.for_world(world, seed=seed, planner=dict(planner))
    assert {k: python.planner.get_config()[k] for k in planner} == planner
    native = _core.NativeAgent(int(world.n_bits), world.command_mask, python.goal, seed=seed,
                               commands=python.commands, hazard=python.hazard, planner=dict(planner))
    assert {k: native.config["planner"][k] for k in planner} == planner
    decisions, events = _run_side_by_side(world, python, native, 3000, seed, return_events=True)
    assert "hazard" in events or "failure" in events
    with pytest.raises(ValueError, match="hazard_weight"):
        _core.NativeAgent(int(world.n_bits), world.command_mask, python.goal, seed=seed, planner={"hazard_weight": -1.0})


# ---- bc.Agent's two paths: the native one (the C++ Agent) against the Python reference ----

def _lockstep(world, reference, agent, steps: int, seed: int, switches=None):
    """Steps bc.Agent's native path and the reference path on the same states; everything the
    agent reports must agree every step."""
    switches = switches or {}
    state = world.reset(seed=seed)
    for t in range(steps):
        for attribute, value in switches.get(t, {}).items():
            setattr(reference, attribute, value)
            setattr(agent, attribute, value)
        command = reference.step(state)
        got = agent.step(state)
        where = f"step {t}: reference {reference.last_decision}/{reference.last_event}"
        assert np.array_equal(got, command), "commands differ at " + where
        assert (agent.last_decision, agent.last_event) == (reference.last_decision, reference.last_event), where
        assert agent.planner.last_plan_id == reference.planner.last_plan_id, where
        state = world.step(command)
    return state


@pytest.mark.parametrize("name,preset", [("grid_delayed", "learned"), ("two_rooms", "learned"), ("corridor", "paper"),
                                         ("arm", "learned"), ("arm", "named_views")])
def test_the_native_path_is_the_reference_path_and_writes_the_same_file(name, preset):
    seed = 10
    world = _world(name, seed)
    reference = ReferenceAgent.for_world(world, seed=seed, preset=preset)
    agent = bc.Agent.for_world(world, seed=seed, preset=preset)
    assert agent._native is not None and reference._native is None
    state = _lockstep(world, reference, agent, 2500, seed)
    assert agent.steps == reference.steps and agent.projections_added == reference.projections_added
    assert agent.engine.to_bytes() == reference.engine.to_bytes()
    # the same configuration and state: what the reference path's file (version 1) holds
    data, reference_data = agent.to_bytes(), reference.to_bytes()
    assert data[8] == 2 and reference_data[8] == 1
    assert _description(agent) == _description(reference)
    # a copy (through the native path's file, version 2) continues as the original does, and so
    # does the reference path's file loaded on the native path
    copy = pickle.loads(pickle.dumps(agent))
    assert copy._native is not None and copy.to_bytes() == data
    from_v1 = bc.Agent.from_bytes(reference_data)
    assert from_v1._native is not None and _description(from_v1) == _description(agent)
    for _ in range(300):
        command = agent.step(state)
        assert np.array_equal(copy.step(state), command)
        assert np.array_equal(reference.step(state), command)
        assert np.array_equal(from_v1.step(state), command)
        state = world.step(command)
    assert copy.to_bytes() == agent.to_bytes()
    assert _description(from_v1) == _description(agent) == _description(reference)


def _description(agent) -> str:
    """An agent's configuration and state as the version 1 file describes them (the JSON text)."""
    from becca_cpp import _agent_file

    collector = _agent_file.Callables()
    return json.dumps({"config": _agent_file.encode(agent._init_arguments, "config", collector),
                       "state": _agent_file.encode(agent.get_state(), "state", collector)})


def test_the_native_path_with_goal_and_hazard_changes():
    from becca_cpp.experiments.goals import goal_masks
    seed = 11
    world = _world("arm_goals", seed)
    reference = ReferenceAgent.for_world(world, seed=seed)
    agent = bc.Agent.for_world(world, seed=seed)
    novel, reach = bc.Goal(goal_masks(world, "joints", (15.0, 125.0))), bc.Goal(world.goal_mask())
    _lockstep(world, reference, agent, 3000, seed, switches={800: {"goal": novel}, 2000: {"goal": reach}})
    assert agent.goal is reach
    assert _description(bc.Agent.from_bytes(reference.to_bytes())) == _description(agent)
    assert _description(bc.Agent.from_bytes(agent.to_bytes())) == _description(agent)
    world = _hazard_world("frozenlake_holes", seed)
    reference = ReferenceAgent.for_world(world, seed=seed)
    agent = bc.Agent.for_world(world, seed=seed)
    hazard = reference.hazard
    _lockstep(world, reference, agent, 2000, seed, switches={700: {"hazard": None}, 1400: {"hazard": hazard}})
    assert _description(bc.Agent.from_bytes(reference.to_bytes())) == _description(agent)
    assert _description(bc.Agent.from_bytes(agent.to_bytes())) == _description(agent)


def test_the_native_paths_views_are_live():
    seed = 10
    world = _world("two_rooms", seed)
    agent = bc.Agent.for_world(world, seed=seed)
    reference = ReferenceAgent.for_world(world, seed=seed)
    engine = agent.engine
    _lockstep(world, reference, agent, 1500, seed)
    # the engine is the C++ agent's (live), and so are the Planner's state and the parts
    assert len(engine.library) == len(reference.engine.library) > 0
    assert agent.planner.get_state() == reference.planner.get_state() or \
        agent.planner.get_state()["subgoal"] is not None
    for name in ("bit_statistics", "learned_projection", "co_activation", "goal_replay"):
        got, want = getattr(agent, name).get_state(), getattr(reference, name).get_state()
        assert pickle.dumps(got) == pickle.dumps(want), name
    assert agent.bit_statistics.states == reference.bit_statistics.states == 1500
    # the rng: a Generator on the agent's stream until the next step, whose draws it counts
    assert agent.rng.bit_generator.state == reference.rng.bit_generator.state
    assert agent.rng.random() == reference.rng.random()
    state = world.reset(seed=seed)
    assert np.array_equal(agent.step(state), reference.step(state))
    assert agent.rng.bit_generator.state == reference.rng.bit_generator.state
    # set_state of a part goes to the C++ agent's part
    fresh = bc.Agent.for_world(world, seed=seed)
    fresh.bit_statistics.set_state(agent.bit_statistics.get_state())
    assert fresh.bit_statistics.states == 1501
    with pytest.raises(ValueError):
        fresh.bit_statistics.set_state({**agent.bit_statistics.get_state(), "n_bits": 3})
    # an engine given to the agent becomes its engine
    other = bc.Engine.from_bytes(fresh.engine.to_bytes())  # (an engine of the agent's parameters)
    fresh.engine = other
    assert fresh.engine is other and len(other.library) == 0
    other.library.add(np.array([state, world.step(fresh.step(state))]))
    assert fresh._native.library_size == 1  # the C++ agent's engine is the one the test changed


def test_a_python_planner_runs_the_reference_path():
    class Weighing(bc.Planner):
        def plan_values(self, *args, **kwargs):
            return super().plan_values(*args, **kwargs)

    world = _world("grid_delayed", 10)
    agent = bc.Agent.for_world(world, seed=10, planner=Weighing)
    assert agent._native is None
    reference = ReferenceAgent.for_world(world, seed=10)
    _lockstep(world, reference, agent, 800, 10)


def test_native_agent_wrong_types_name_the_parameter():
    world = _world("corridor", 0)
    make = _core.NativeAgent
    args = (int(world.n_bits), world.command_mask, world.goal_mask())
    with pytest.raises(TypeError, match="discount_power"):
        make(*args, seed=0, discount_power="fast")
    with pytest.raises(ValueError, match=r"planner\['exploration'\]"):
        make(*args, seed=0, planner={"exploration": "high"})
    with pytest.raises(ValueError, match="seed"):
        make(*args, seed=2 ** 64)
    agent = bc.Agent.for_world(world, seed=2 ** 70)  # beyond C++'s uint64: numpy's stream all the same
    reference = ReferenceAgent.for_world(world, seed=2 ** 70)
    assert agent.rng.bit_generator.state == reference.rng.bit_generator.state


def test_a_saved_stream_other_than_pcg64_moves_the_agent_to_the_python_path():
    # A bc.Agent's stream may be any numpy bit generator (agent.rng is settable on the Python
    # path); the C++ agent draws from PCG64, so such a saved agent continues on the Python path.
    seed = 10
    world = _world("grid_delayed", seed)
    reference = ReferenceAgent.for_world(world, seed=seed)
    reference.rng = np.random.Generator(np.random.MT19937(5))
    state = world.reset(seed=seed)
    for _ in range(600):
        state = world.step(reference.step(state))
    agent = bc.Agent.from_bytes(reference.to_bytes())
    assert agent._native is None and type(agent.rng.bit_generator).__name__ == "MT19937"
    assert agent.planner._native is not None  # the Planner keeps the C++ rule, a rule of its own
    for _ in range(600):
        command = reference.step(state)
        assert np.array_equal(agent.step(state), command)
        assert agent.last_decision == reference.last_decision
        state = world.step(command)
    assert bc.Agent.from_bytes(reference.to_bytes()).to_bytes() == agent.to_bytes()
    with pytest.raises(ValueError, match="PCG64"):
        bc.Agent.for_world(world, seed=seed).rng = np.random.Generator(np.random.MT19937(5))



def _commands_of(agent, world, steps: int):
    state, out = world.reset(), []
    for _ in range(steps):
        command = agent.step(state)
        out.append((command.tobytes(), agent.last_decision))
        state = world.step(command)
    return out


@pytest.mark.parametrize("agent_class", [bc.Agent, ReferenceAgent])
def test_an_action_set_changed_after_construction_survives_the_file(agent_class):
    # Found by review: the file held the constructor's action set, so a copy explored with
    # commands the original no longer had.
    agent = agent_class.for_world(_world("corridor", 2), seed=2)
    agent.commands = agent.commands[:2]
    again = agent_class.from_bytes(agent.to_bytes())
    assert np.array_equal(again.commands, agent.commands)
    assert _commands_of(again, _world("corridor", 2), 400) == _commands_of(agent, _world("corridor", 2), 400)


def test_a_subclass_overriding_carry_out_takes_the_reference_path():
    # The C++ step would not call a Python override: such an agent runs the Python step.
    calls = []

    class Counting(bc.Agent):
        @staticmethod
        def carry_out(engine, decision):
            calls.append(decision.kind)
            return bc.Agent.carry_out(engine, decision)

    counting = Counting.for_world(_world("corridor", 0), seed=0)
    plain = bc.Agent.for_world(_world("corridor", 0), seed=0)
    assert _commands_of(counting, _world("corridor", 0), 50) == _commands_of(plain, _world("corridor", 0), 50)
    assert len(calls) == 50
