"""bc.Planner runs the C++ rule (``_core.Planner``); a subclass that overrides the rule, a
callable exploration, or an engine-like object runs the Python rule (``PythonPlanner``), with
the same state and the same decisions."""

import copy
import pickle

import numpy as np
import pytest

import becca_cpp as bc
from becca_cpp import worlds
from becca_cpp._planner_py import PythonPlanner


class PythonRule(bc.Planner):
    """Overriding a rule method (with the base's body) moves a Planner to the Python rule."""

    def explore(self, commands, rng):
        return super().explore(commands, rng)


class OwnChoose(bc.Planner):
    def choose(self, engine, state, goal, commands, rng):
        return super().choose(engine, state, goal, commands, rng)


def test_which_planners_run_the_cpp_rule():
    assert bc.Planner()._native is not None
    assert OwnChoose()._native is not None  # choose overridden, the rule kept
    assert PythonRule()._native is None
    assert bc.Planner(exploration=lambda step: 0.1)._native is None
    assert isinstance(bc.Planner(), PythonPlanner)


def trace(planner, world_name, steps, draw_between=False):
    world = worlds.make(world_name, seed=3)
    agent = bc.Agent.for_world(world, seed=3, planner=planner, preset="learned")
    state = world.reset(seed=3)
    out = []
    for t in range(steps):
        command = agent.step(state)
        # the user's own draws from agent.rng interleave with the Planner's
        extra = agent.rng.random() if draw_between and t % 7 == 0 else None
        out.append((np.asarray(command, dtype=bool).tobytes(), agent.last_decision,
                    agent.planner.last_plan_id, extra))
        state = world.step(command)
    return out, agent.planner.get_state()


@pytest.mark.parametrize("world_name", ["grid_delayed", "corridor"])
def test_the_cpp_and_python_rules_decide_the_same_with_user_draws_between(world_name):
    cpp, cpp_state = trace(bc.Planner, world_name, 2500, draw_between=True)
    python, python_state = trace(PythonRule, world_name, 2500, draw_between=True)
    assert cpp == python
    assert {kind for _, kind, _, _ in cpp} >= {"follow", "continue", "explore_unfamiliar"}
    for key in cpp_state:
        if key == "subgoal":
            assert (cpp_state[key] is None) == (python_state[key] is None)
            if cpp_state[key] is not None:
                assert np.array_equal(cpp_state[key], python_state[key])
        else:
            assert cpp_state[key] == python_state[key], key


def test_a_callable_exploration_moves_the_state_to_the_python_rule():
    world = worlds.make("grid", seed=10)
    agent = bc.Agent.for_world(world, seed=10, preset="learned")
    bc.run(world, agent, 1500, seed=10)
    before = agent.planner.get_state()
    schedule = agent.planner.exploration
    agent.planner.exploration = lambda step: schedule(step)
    assert agent.planner._native is None
    after = agent.planner.get_state()
    assert after["steps"] == before["steps"] and after["chain_rest"] == before["chain_rest"]
    bc.run(world, agent, 100, reset=False)
    assert agent.planner.steps == before["steps"] + 100


def test_pickle_and_deepcopy_keep_the_state():
    world = worlds.make("grid", seed=10)
    agent = bc.Agent.for_world(world, seed=10, preset="learned")
    bc.run(world, agent, 1200, seed=10)
    planner = agent.planner
    for copied in (copy.deepcopy(planner), pickle.loads(pickle.dumps(planner))):
        assert copied._native is not None and repr(copied.get_config()) == repr(planner.get_config())
        a, b = copied.get_state(), planner.get_state()
        assert a.keys() == b.keys()
        for key in a:
            assert np.array_equal(a[key], b[key]) if key == "subgoal" and a[key] is not None else a[key] == b[key]


def test_the_cpp_rule_refuses_a_bad_state_and_keeps_its_own():
    planner = bc.Planner(chain_backoff=2)
    good = planner.get_state()
    with pytest.raises(ValueError, match="skip_searches"):
        planner.set_state({**good, "skip_searches": 3})
    with pytest.raises(ValueError, match="last_decision"):
        planner.set_state({**good, "last_decision": "wander"})
    assert planner.get_state() == good
    planner.set_state({**good, "steps": 7, "last_decision": "follow", "last_plan_id": 4})
    assert (planner.steps, planner.last_decision, planner.last_plan_id) == (7, "follow", 4)


def test_a_parameter_assigned_after_the_cpp_rule_is_made_is_refused():
    planner = bc.Planner(min_score=0.0)
    with pytest.raises(AttributeError, match=r"Planner\.min_score is read when the Planner is made"):
        planner.min_score = 5.0
    assert planner.min_score == 0.0 and planner.get_config()["min_score"] == 0.0
    python_rule = PythonRule()  # the Python rule reads its attributes every step: still settable
    python_rule.min_score = 5.0
    assert python_rule.min_score == 5.0


class FixedDraw:
    """A stand-in for numpy's Generator whose random() returns one value."""

    def __init__(self, value):
        self.value = value

    def random(self):
        return self.value


@pytest.mark.parametrize("value", [1.0, 2.0, -0.5, float("nan")])
def test_a_random_source_outside_the_unit_interval_is_a_value_error_not_a_stray_command(value):
    n = 8
    engine = bc.Engine(n)
    state = np.zeros(n, dtype=bool)
    engine.observe(state, bc.Goal([np.eye(n, dtype=bool)[7]]))
    commands = np.eye(n, dtype=bool)[:4]
    with pytest.raises(ValueError, match=r"outside \[0, 1\)"):
        bc.Planner().choose(engine, state, bc.Goal([np.eye(n, dtype=bool)[7]]), commands, FixedDraw(value))
    decision = bc.Planner().choose(engine, state, bc.Goal([np.eye(n, dtype=bool)[7]]), commands, FixedDraw(0.99))
    assert decision.command.tolist() == commands[3].tolist()  # the last row, as int(0.99 * 4) = 3
