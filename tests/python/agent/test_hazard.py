"""Hazards: bc.Agent(..., hazard=...), agent.hazard, Agent.for_world with world.hazard_mask(),
the agent file, and the C++ rule against the Python reference (docs/algorithm.md, "Hazards")."""

import pickle

import numpy as np
import pytest

import becca_cpp as bc
from becca_cpp._planner_py import PythonPlanner

N = 10
COMMAND = np.zeros(N, dtype=bool)
COMMAND[8:] = True
GOAL = np.zeros(N, dtype=bool)
GOAL[0] = True
HAZARD = np.zeros(N, dtype=bool)
HAZARD[1] = True


class Corridor:
    """Positions 2..6 (bits 2-6); command bit 8 moves left, 9 right. Position 2 is the hazard
    (bit 1 set with it, and a restart at 4), position 6 the goal (bit 0, restart at 4)."""

    n_bits = N
    command_mask = COMMAND

    def __init__(self):
        self.position = 4

    def commands(self):
        rows = np.zeros((2, N), dtype=bool)
        rows[0, 8] = rows[1, 9] = True
        return rows

    def goal_mask(self):
        return GOAL

    def hazard_mask(self):
        return HAZARD

    def _state(self, command=None):
        s = np.zeros(N, dtype=bool)
        s[self.position] = True
        if command is not None:
            s |= command
        if self.position == 2:
            s[1] = True
            self.position = 4
        elif self.position == 6:
            s[0] = True
            self.position = 4
        return s

    def reset(self):
        self.position = 4
        return self._state()

    def step(self, command):
        self.position += 1 if command[9] else -1
        return self._state(command)


class NoGoalCorridor(Corridor):
    def goal_mask(self):
        return None


def run_commands(agent, world, steps):
    state = world.reset()
    out = []
    for _ in range(steps):
        command = agent.step(state)
        out.append((command.tobytes(), agent.last_decision, agent.last_event))
        state = world.step(command)
    return out


def test_the_hazard_is_a_goal_like_argument_property_and_setter():
    agent = bc.Agent(N, COMMAND, GOAL, hazard=bc.Goal(HAZARD), seed=0)
    assert np.array_equal(agent.hazard.masks, HAZARD[np.newaxis])
    agent.hazard = [HAZARD, GOAL]  # masks, as a goal takes them
    assert agent.hazard.masks.shape == (2, N)
    agent.hazard = None
    assert agent.hazard is None
    assert bc.Agent(N, COMMAND, GOAL, seed=0).hazard is None


@pytest.mark.parametrize("bad", [np.zeros(N, dtype=bool), np.zeros(N + 1, dtype=bool), np.zeros((2, 3))])
def test_a_bad_hazard_is_a_value_error_naming_it(bad):
    with pytest.raises(ValueError, match="hazard"):
        bc.Agent(N, COMMAND, GOAL, hazard=bad)
    agent = bc.Agent(N, COMMAND, GOAL)
    with pytest.raises(ValueError, match="hazard"):
        agent.hazard = bad


def test_an_agent_needs_a_goal_or_a_hazard():
    with pytest.raises(ValueError, match="goal"):
        bc.Agent(N, COMMAND, None)
    agent = bc.Agent(N, COMMAND, None, hazard=HAZARD)
    assert agent.goal is None
    with pytest.raises(ValueError, match="hazard"):
        agent.hazard = None
    agent.goal = GOAL
    agent.hazard = None
    with pytest.raises(ValueError, match="goal"):
        agent.goal = None


def test_for_world_takes_the_hazard_and_a_missing_goal_from_the_world():
    agent = bc.Agent.for_world(Corridor(), seed=0)
    assert np.array_equal(agent.hazard.masks[0], HAZARD)
    assert np.array_equal(agent.goal.masks[0], GOAL)
    alone = bc.Agent.for_world(NoGoalCorridor(), seed=0)
    assert alone.goal is None and alone.hazard is not None
    record = bc.run(NoGoalCorridor(), alone, 200)
    assert not record.reached.any()
    assert "hazard" in set(record.events)


def test_a_hazard_alone_is_avoided_on_the_corridor():
    # With no goal the agent only explores; the known precursor of the hazard (position 3,
    # moving left) is avoided once it has been seen, so the hazard becomes rare.
    world = NoGoalCorridor()
    agent = bc.Agent.for_world(world, seed=1, preset="paper")
    record = bc.run(world, agent, 2000)
    hits = np.array([e == "hazard" for e in record.events])
    random = bc.run(NoGoalCorridor(), bc.baselines.RandomAgent(COMMAND, seed=1, commands=world.commands()), 2000,
                    goal=bc.Goal(HAZARD))
    assert hits[1000:].sum() < 0.2 * random.reached[1000:].sum()


def test_without_a_hazard_the_file_is_as_before(tmp_path):
    agent = bc.Agent(N, COMMAND, GOAL, seed=0)
    run_commands(agent, Corridor(), 50)
    assert "hazard" not in agent._init_arguments
    assert "hazard" not in agent.get_state()


@pytest.mark.parametrize("preset", ["paper", "auto"])
@pytest.mark.parametrize("world_type", [Corridor, NoGoalCorridor])
def test_the_agent_file_and_pickle_carry_the_hazard(tmp_path, preset, world_type):
    world = world_type()
    agent = bc.Agent.for_world(world, seed=3, preset=preset)
    run_commands(agent, world, 300)
    path = tmp_path / "agent.bca"
    agent.save(path)
    loaded = bc.Agent.load(path)
    copied = pickle.loads(pickle.dumps(agent))
    assert np.array_equal(loaded.hazard.masks, agent.hazard.masks)
    assert (loaded.goal is None) == (agent.goal is None)
    a, b, c = (run_commands(x, w, 300) for x, w in ((agent, world), (loaded, _copy_world(world)),
                                                      (copied, _copy_world(world))))
    assert a == b == c


def test_a_hazard_set_after_construction_is_saved(tmp_path):
    agent = bc.Agent(N, COMMAND, GOAL, seed=0)
    agent.hazard = HAZARD
    loaded = bc.Agent.from_bytes(agent.to_bytes())
    assert np.array_equal(loaded.hazard.masks[0], HAZARD)
    agent2 = bc.Agent(N, COMMAND, GOAL, seed=0, hazard=HAZARD)
    agent2.hazard = None
    assert bc.Agent.from_bytes(agent2.to_bytes()).hazard is None


def test_load_replaces_the_hazard_as_it_replaces_the_goal(tmp_path):
    agent = bc.Agent(N, COMMAND, GOAL, seed=0, hazard=HAZARD)
    agent.save(tmp_path / "a.bca")
    other = np.zeros(N, dtype=bool)
    other[2] = True
    loaded = bc.Agent.load(tmp_path / "a.bca", hazard=other)
    assert np.array_equal(loaded.hazard.masks[0], other)


def _copy_world(world):
    clone = type(world)()
    clone.position = world.position
    return clone


class PythonRule(bc.Planner):
    """bc.Planner on the Python reference rule (a rule method overridden with itself)."""

    def _fast_query(self):
        return PythonPlanner._fast_query(self)


@pytest.mark.parametrize("world_type", [Corridor, NoGoalCorridor])
@pytest.mark.parametrize("preset", ["paper", "auto"])
def test_the_cpp_rule_and_the_python_reference_decide_the_same(world_type, preset):
    runs = []
    for planner in (bc.Planner, PythonRule):
        world = world_type()
        agent = bc.Agent.for_world(world, seed=5, preset=preset, planner=planner)
        assert (agent.planner._native is None) == (planner is PythonRule)
        runs.append(run_commands(agent, world, 1500))
    assert runs[0] == runs[1]
    kinds = {d for _, d, _ in runs[0]}
    assert kinds & {"explore_no_plan", "explore_unfamiliar"}


def test_engine_observe_with_hazard_and_hazard_danger():
    engine = bc.Engine(N)
    view = ~COMMAND
    a, b, h = (np.zeros(N, dtype=bool) for _ in range(3))
    a[3] = True
    b[4] = b[8] = True
    h[2] = h[1] = h[8] = True
    assert engine.observe_with_hazard(a, None, HAZARD, view) == "none"
    assert engine.observe_with_hazard(b, GOAL, HAZARD, view) == "none"
    assert engine.observe_with_hazard(h, GOAL, HAZARD, view) == "hazard"
    assert len(engine.library) == 2
    engine.reset_history()
    c = np.zeros(N, dtype=bool)
    c[4] = c[9] = True  # b's position, reached by the other command
    assert engine.observe_with_hazard(c, GOAL, HAZARD, view) == "none"
    danger = engine.hazard_danger(HAZARD, COMMAND, 0.8 ** (np.arange(17) - 1.0))
    assert len(danger) == 1 and danger[0][0][8] and danger[0][1] == 1.0
    with pytest.raises(ValueError):
        engine.observe_with_hazard(a, GOAL, None, view)


@pytest.mark.parametrize("explore_with_goal", [True, False])
def test_the_rules_agree_with_either_exploration_with_a_goal(explore_with_goal):
    runs = []
    for planner in (bc.Planner, PythonRule):
        world = Corridor()
        agent = bc.Agent.for_world(world, seed=7, preset="paper", planner=planner,
                                   hazard_explore_with_goal=explore_with_goal)
        runs.append(run_commands(agent, world, 1500))
    assert runs[0] == runs[1]


@pytest.mark.parametrize("horizon", [1, 3])
def test_the_rules_agree_with_a_horizon(horizon):
    runs = []
    for planner in (bc.Planner, PythonRule):
        world = Corridor()
        agent = bc.Agent.for_world(world, seed=7, preset="paper", planner=planner,
                                   hazard_goal_explore_horizon=horizon)
        runs.append(run_commands(agent, world, 1500))
    assert runs[0] == runs[1]


def _left_share(horizon, position, planner=bc.Planner):
    """Share of explorations at ``position`` (after step 1000) that move left."""
    world = Corridor()
    agent = bc.Agent.for_world(world, seed=2, preset="paper", exploration=1.0, planner=planner,
                               hazard_goal_explore_horizon=horizon)
    state = world.reset()
    moves = []
    for _ in range(3000):
        command = agent.step(state)
        if state[position] and agent.last_decision.startswith("explore") and agent.steps > 1000:
            moves.append(bool(command[8]))
        state = world.step(command)
    return np.mean(moves)


@pytest.mark.parametrize("planner", [bc.Planner, PythonRule])
def test_a_horizon_of_one_avoids_only_the_commands_one_step_before_the_hazard(planner):
    # From position 4 moving left reaches the hazard (position 2) in 2 steps: with no horizon
    # (the first rule) exploring there avoids left; with a horizon of 1 both are drawn. From
    # position 3 left reaches it in 1 step: avoided with either.
    assert _left_share(0, 4, planner) < 0.2
    assert _left_share(1, 4, planner) > 0.35
    assert _left_share(1, 3, planner) < 0.2


def test_planner_hazard_goal_explore_horizon_is_validated_and_kept():
    for bad in (-1, 17, 1.0, True, None):
        with pytest.raises(ValueError, match="hazard_goal_explore_horizon"):
            bc.Planner(hazard_goal_explore_horizon=bad)
        with pytest.raises(ValueError, match="hazard_goal_explore_horizon"):
            PythonPlanner(hazard_goal_explore_horizon=bad)
    assert "hazard_goal_explore_horizon" not in bc.Planner().get_config()
    assert bc.Planner(hazard_goal_explore_horizon=2).get_config()["hazard_goal_explore_horizon"] == 2
    # through the agent and its file (the Python agent's file keeps the config)
    world = Corridor()
    agent = bc.Agent.for_world(world, seed=1, hazard_goal_explore_horizon=1)
    data = agent.to_bytes()
    # version 2 (the C++ agent's file) has no field for it: such an agent takes the reference
    # path, whose file (version 1) keeps it
    assert data[8] == 1
    again = bc.Agent.from_bytes(data)
    assert again.planner.get_config()["hazard_goal_explore_horizon"] == 1
    assert run_commands(again, Corridor(), 300) == run_commands(agent, Corridor(), 300)


def test_native_agent_hazard_goal_explore_horizon_bounds_and_file():
    from becca_cpp import _core
    world = Corridor()
    for bad in (-1, 17, 1.5):
        with pytest.raises(ValueError, match="hazard_goal_explore_horizon"):
            _core.NativeAgent(N, COMMAND, bc.Goal(GOAL), seed=0, hazard=bc.Goal(HAZARD),
                              planner={"hazard_goal_explore_horizon": bad})
    native = _core.NativeAgent(N, COMMAND, bc.Goal(GOAL), seed=0, commands=world.commands(),
                               hazard=bc.Goal(HAZARD), planner={"hazard_goal_explore_horizon": 1})
    assert native.config["planner"]["hazard_goal_explore_horizon"] == 1
    # version 2 of the agent file has no field for it: refused, not saved without it
    with pytest.raises(ValueError, match="hazard_goal_explore_horizon"):
        native.to_bytes()


def test_uniform_exploration_with_a_goal_draws_the_dangerous_command_too():
    # Position 3 moving left leads to the hazard. With the goal and hazard_explore_with_goal
    # False, exploring there still draws both commands; with True (the default) only right.
    left = {}
    for explore_with_goal in (True, False):
        world = Corridor()
        agent = bc.Agent.for_world(world, seed=2, preset="paper", exploration=1.0,
                                   hazard_explore_with_goal=explore_with_goal)
        state = world.reset()
        moves = []
        for _ in range(3000):
            command = agent.step(state)
            if state[3] and agent.last_decision.startswith("explore") and agent.steps > 1000:
                moves.append(bool(command[8]))
            state = world.step(command)
        left[explore_with_goal] = np.mean(moves)
    assert left[False] > 0.35  # uniform: about half
    assert left[True] < 0.5 * left[False]


def test_planner_hazard_weight_is_validated_and_kept():
    with pytest.raises(ValueError, match="hazard_weight"):
        bc.Planner(hazard_weight=-1.0)
    assert "hazard_weight" not in bc.Planner().get_config()
    assert bc.Planner(hazard_weight=2.0).get_config()["hazard_weight"] == 2.0
    with pytest.raises(ValueError, match="hazard_explore_with_goal"):
        bc.Planner(hazard_explore_with_goal=1)
    assert "hazard_explore_with_goal" not in bc.Planner().get_config()
    assert bc.Planner(hazard_explore_with_goal=False).get_config()["hazard_explore_with_goal"] is False
