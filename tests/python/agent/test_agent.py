"""The Agent: observes, lets the engine learn, plans, and returns command bits.

Uses the corridor World of tests/python/helpers/corridor.py (cells one-hot, then left/right bits).
"""

import numpy as np
import pytest

import becca_cpp as bc
from becca_cpp.agent import ReferenceAgent
from corridor import LEFT, RIGHT, Corridor, UniformRandomController


@pytest.fixture
def world():
    return Corridor(n_cells=5)


def drive(world, agent, steps, seed=None):
    """Run the agent on the world; return the list of commands and of goals reached."""
    state = world.reset(seed)
    commands, reached = [], []
    for _ in range(steps):
        command = agent.step(state)
        commands.append(np.array(command))
        state = world.step(command)
        reached.append(world.info["reached"])
    return commands, np.array(reached)


def test_returns_only_command_bits(world):
    agent = bc.Agent.for_world(world, seed=0)
    commands, _ = drive(world, agent, 500)
    for command in commands:
        assert command.dtype == bool and command.shape == (world.n_bits,)
        assert not (command & ~world.command_mask).any()


def test_explores_when_it_has_no_plan(world):
    agent = bc.Agent.for_world(world, seed=0)
    command = agent.step(world.reset())
    assert agent.last_decision == "explore_unfamiliar"
    assert len(agent.engine.library) == 0
    assert any(np.array_equal(command, row) for row in agent.commands)


def test_follows_a_plan_it_has(world):
    agent = bc.Agent.for_world(world, seed=0, exploration=0.0)
    plan = agent.engine.library.add(np.array([world.state_at(3), world.state_at(4, RIGHT)]))
    command = agent.step(world.state_at(3, LEFT))
    np.testing.assert_array_equal(command, world.command(RIGHT))
    assert agent.engine.following == plan
    assert agent.last_decision == "follow"
    agent.step(world.state_at(4, RIGHT))
    assert agent.last_event == "success"
    assert agent.engine.library.info(plan).successes == 1


def test_library_grows_with_experience(world):
    agent = bc.Agent.for_world(world, seed=0)
    drive(world, agent, 300)
    assert len(agent.engine.library) >= 1
    library = agent.engine.library
    assert max(library.info(int(i)).uses for i in library.ids()) >= 1


def test_learning_beats_a_uniform_random_policy(world):
    steps, block = 6000, 1000
    _, reached = drive(world, bc.Agent.for_world(world, seed=3), steps)
    _, reached_random = drive(world, UniformRandomController(world, seed=3), steps)
    late = bc.goals_per_block(reached, block)[-2:].mean()
    late_random = bc.goals_per_block(reached_random, block)[-2:].mean()
    # A random walk needs ~1.5 * 4**2 moves to cross 4 cells (about 35 goals per block), the
    # best policy 5 (200 per block, see corridor.py); learning must at least double random.
    assert late > 2 * late_random, (late, late_random)
    assert late <= 1000 / world.n_cells  # sanity: never better than the best policy


def test_learning_improves_over_the_run(world):
    _, reached = drive(world, bc.Agent.for_world(world, seed=4), 6000)
    blocks = bc.goals_per_block(reached, 500)
    assert blocks[-2:].mean() > blocks[0]


def test_goal_can_be_changed_between_steps(world):
    agent = bc.Agent.for_world(world, seed=0)
    state = world.reset()
    state = world.step(agent.step(state))
    agent.goal = world.cell_mask(0)  # now cell 0 is the goal: a plain mask is accepted
    assert isinstance(agent.goal, bc.Goal)
    np.testing.assert_array_equal(agent.goal.masks, world.cell_mask(0)[np.newaxis, :])
    # The engine now judges states by the new goal: a state at cell 0 is stored as a success.
    agent.step(world.state_at(1, RIGHT))
    agent.step(world.state_at(0, LEFT))
    assert agent.last_event == "stored"


def test_changing_the_goal_cancels_the_plan_being_followed(world):
    agent = bc.Agent.for_world(world, seed=0, exploration=0.0)
    plan = agent.engine.library.add(np.array([world.state_at(2), world.state_at(3, RIGHT),
                                              world.state_at(4, RIGHT)]))
    agent.step(world.state_at(2))
    assert agent.engine.following == plan
    agent.goal = bc.Goal([world.goal_mask()])  # same goal: the plan is kept
    assert agent.engine.following == plan
    agent.goal = world.cell_mask(0)
    assert agent.engine.following is None
    assert agent.engine.library.info(plan).failures == 0  # abandoned, not judged


def test_set_goal_for_hook_in_a_subclass_sets_goals_from_the_state(world):
    class ReturnHome(bc.Agent):
        """Goal: the far end, then (once there) cell 0, and so on."""

        def set_goal_for(self, state):
            if state[world.n_cells - 1]:
                return world.cell_mask(0)
            if state[0]:
                return world.goal_mask()
            return None

    agent = ReturnHome.for_world(world, seed=0)
    agent.step(world.state_at(4, RIGHT))
    np.testing.assert_array_equal(agent.goal.masks[0], world.cell_mask(0))
    agent.step(world.state_at(3, LEFT))
    np.testing.assert_array_equal(agent.goal.masks[0], world.cell_mask(0))
    agent.step(world.state_at(0, LEFT))
    np.testing.assert_array_equal(agent.goal.masks[0], world.goal_mask())


def test_goal_callback_is_called_with_agent_and_state(world):
    seen = []

    def callback(agent, state):
        seen.append((agent, state[0]))
        return None

    agent = bc.Agent.for_world(world, seed=0, goal_callback=callback)
    agent.step(world.state_at(0))
    assert seen == [(agent, True)]
    np.testing.assert_array_equal(agent.goal.masks[0], world.goal_mask())


def test_a_planner_subclass_can_be_swapped_in(world):
    class AlwaysRight(bc.Planner):
        def choose(self, engine, state, goal, commands, rng):
            return commands[2]  # single_bit_commands order: no-op, left, right

    agent = bc.Agent.for_world(world, seed=0, planner=AlwaysRight)
    commands, reached = drive(world, agent, 20)
    assert isinstance(agent.planner, AlwaysRight)
    assert all(np.array_equal(c, world.command(RIGHT)) for c in commands)
    assert reached.sum() == 4  # right, right, right, right -> goal, back to 0, ...
    assert len(agent.engine.library) > 0  # the engine still learned from what it saw


def test_a_planner_returning_non_command_bits_is_refused(world):
    class Broken(bc.Planner):
        def choose(self, engine, state, goal, commands, rng):
            return np.ones(len(state), dtype=bool)

    agent = bc.Agent.for_world(world, seed=0, planner=Broken())
    with pytest.raises(ValueError):
        agent.step(world.reset())


def test_a_planner_turning_bad_after_good_commands_is_refused(world):
    # Checked commands are remembered by content; a new one is checked again.
    class Turning(bc.Planner):
        def __init__(self):
            super().__init__()
            self.calls = 0

        def choose(self, engine, state, goal, commands, rng):
            self.calls += 1
            if self.calls <= 3:
                return commands[2]
            bad = np.array(commands[2])
            bad[0] = True  # a cell bit
            return bad if self.calls == 4 else bad.astype(np.int8)

    agent = bc.Agent.for_world(world, seed=0, planner=Turning())
    for _ in range(3):
        agent.step(world.reset())
    with pytest.raises(ValueError, match="outside the command mask"):
        agent.step(world.reset())
    with pytest.raises(ValueError, match="outside the command mask"):
        agent.step(world.reset())  # an int array takes the unremembered path


def test_the_command_check_is_skipped_only_for_the_planners_own_commands(world):
    # bc.Planner's commands are rows of the validated action set (or plan commands masked to
    # them), so step() does not check them; a subclass's, or those drawn from an action set
    # put in place of the validated one, are checked.
    class Exploring(bc.Planner):
        def explore(self, commands, rng):
            bad = np.array(commands[0])
            bad[0] = True  # a cell bit
            return bad

    agent = bc.Agent.for_world(world, seed=0, planner=Exploring())
    with pytest.raises(ValueError, match="outside the command mask"):
        agent.step(world.reset())  # nothing stored yet: the first step explores
    # the native path (bc.Agent with its built-in Planner) checks a new action set when it is set
    agent = bc.Agent.for_world(world, seed=0)
    bad = np.array(agent.commands)
    bad[:, 0] = True
    with pytest.raises(ValueError, match="commands: row 0 sets bit 0, which is not a command bit"):
        agent.commands = bad
    # the Python reference path checks the commands drawn from it at each step
    agent = ReferenceAgent.for_world(world, seed=0)
    agent.commands = bad
    with pytest.raises(ValueError, match="outside the command mask"):
        agent.step(world.reset())
    agent = bc.Agent.for_world(world, seed=0)
    drive(world, agent, 200)  # the validated action set: no check, no error
    assert agent.steps == 200


def test_same_seed_same_commands(world):
    first, _ = drive(world, bc.Agent.for_world(world, seed=7), 400)
    second, _ = drive(Corridor(5), bc.Agent.for_world(Corridor(5), seed=7), 400)
    third, _ = drive(Corridor(5), bc.Agent.for_world(Corridor(5), seed=8), 400)
    assert all(np.array_equal(a, b) for a, b in zip(first, second))
    assert not all(np.array_equal(a, c) for a, c in zip(first, third))


def test_reset_forgets_history_but_keeps_the_library(world):
    agent = bc.Agent.for_world(world, seed=0)
    drive(world, agent, 300)
    size = len(agent.engine.library)
    agent.reset()
    assert agent.engine.history().shape[0] == 0
    assert agent.engine.following is None
    assert len(agent.engine.library) == size


def test_engine_and_planner_parameters_reach_their_owners(world):
    agent = bc.Agent.for_world(world, seed=0, max_length=3, weaken_factor=0.25, discount=0.5,
                               exploration=bc.ExplorationSchedule.constant(0.0))
    assert agent.engine.library.max_length == 3
    assert agent.engine.library.params["weaken_factor"] == 0.25
    assert agent.planner.discount == 0.5
    assert agent.planner.exploration(100) == 0.0


def test_for_world_uses_the_worlds_own_commands(world):
    class WithCommands(Corridor):
        def commands(self):
            return np.array([self.command(RIGHT)])

    agent = bc.Agent.for_world(WithCommands(5), seed=0)
    assert agent.commands.shape == (1, world.n_bits)
    np.testing.assert_array_equal(agent.step(world.reset()), world.command(RIGHT))


def test_save_and_load_keep_the_library(world, tmp_path):
    agent = bc.Agent.for_world(world, seed=0)
    drive(world, agent, 300)
    path = tmp_path / "agent.becca"
    agent.save(str(path))
    loaded = bc.Agent.load(str(path), world.command_mask, world.goal_mask(), seed=0)
    np.testing.assert_array_equal(loaded.engine.library.ids(), agent.engine.library.ids())


@pytest.mark.parametrize("change", [
    {"n_bits": 0},
    {"command_mask": np.zeros(7, dtype=bool)},        # no command bit
    {"command_mask": np.ones(6, dtype=bool)},         # wrong length
    {"goal": np.zeros(6, dtype=bool)},                # wrong length
    {"goal": np.zeros(7, dtype=bool)},                # no bit set
    {"commands": np.ones((1, 7), dtype=bool)},        # sets non-command bits
    {"commands": np.zeros((0, 7), dtype=bool)},       # empty action set
    {"seed": "zero"},
    {"no_such_parameter": 1},
    {"max_length": 1},                                # the engine's own check
    {"discount": 2.0},                                # the planner's own check
    {"planner": bc.Planner(), "discount": 0.5},       # params with a Planner instance
    {"goal_callback": 3},
])
def test_bad_arguments_raise_value_error(world, change):
    kwargs = dict(n_bits=world.n_bits, command_mask=world.command_mask, goal=world.goal_mask(), seed=0)
    kwargs.update(change)
    with pytest.raises(ValueError):
        bc.Agent(**kwargs)


def test_for_world_without_goal_mask_needs_a_goal(world):
    class NoGoal:
        n_bits = world.n_bits
        command_mask = world.command_mask

        def reset(self, seed=None):
            return world.reset()

        def step(self, command):
            return world.step(command)

    with pytest.raises(ValueError):
        bc.Agent.for_world(NoGoal())
    assert bc.Agent.for_world(NoGoal(), goal=world.goal_mask()).n_bits == world.n_bits


# --- Parameter groups (docs/agent.md, "Parameters") --------------------------------------

def test_grouped_parameters_make_the_same_agent_as_flat_keywords(world):
    flat = bc.Agent(world.n_bits, world.command_mask, world.goal_mask(), seed=4, max_length=3,
                    exploration=0.1, discount=0.9)
    grouped = bc.Agent(world.n_bits, world.command_mask, world.goal_mask(), seed=4,
                       engine={"max_length": 3}, planner={"exploration": 0.1, "discount": 0.9})
    assert grouped.engine.params == flat.engine.params and grouped.engine.params["max_length"] == 3
    assert repr(grouped.planner) == repr(flat.planner)
    first, _ = drive(world, flat, 300)
    second, _ = drive(Corridor(5), grouped, 300)
    assert all(np.array_equal(a, b) for a, b in zip(first, second))


def test_for_world_merges_a_preset_into_the_given_groups(world):
    agent = bc.Agent.for_world(world, seed=0, engine={"capacity": 7}, planner={"discount": 0.7})
    assert agent.preset == "learned"
    assert agent.engine.params["capacity"] == 7 and agent.engine.params["max_length"] == 16
    assert agent.planner.replan and agent.planner.discount == 0.7


@pytest.mark.parametrize("change", [
    {"engine": {"no_such_parameter": 1}},
    {"engine": {"discount": 0.5}},                      # a planner parameter in the engine's group
    {"engine": [("max_length", 3)]},
    {"engine": {"max_length": 3}, "max_length": 4},     # both flat and in its group
    {"planner": {"discount": 0.5}, "discount": 0.6},
    {"planner": {"no_such_parameter": 1}},
])
def test_bad_parameter_groups_raise_value_error(world, change):
    with pytest.raises(ValueError):
        bc.Agent(world.n_bits, world.command_mask, world.goal_mask(), seed=0, **change)


def test_a_bare_controller_is_issued_and_never_followed(world):
    class Controller:
        def __init__(self):
            self.resets = 0

        def choose(self, engine, state, goal, commands, rng):
            return commands[2]

        def reset(self):
            self.resets += 1

    controller = Controller()
    agent = bc.Agent(world.n_bits, world.command_mask, world.goal_mask(), seed=0, planner=controller)
    commands, _ = drive(world, agent, 30)
    assert all(np.array_equal(c, world.command(RIGHT)) for c in commands)
    assert agent.last_decision is None and agent.engine.following is None
    agent.reset()
    assert controller.resets == 1
