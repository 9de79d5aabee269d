"""The Planner: how it chooses between following a stored plan and exploring.

Each test builds a small library by hand on the corridor's state layout
(tests/python/helpers/corridor.py: one-hot cells, then the left/right command bits), lets the
engine observe one state, and checks what Planner.choose does.
"""

import numpy as np
import pytest

import becca_cpp as bc
from corridor import LEFT, RIGHT, Corridor


@pytest.fixture
def world():
    return Corridor(n_cells=5)


def make_engine(world, *sequences):
    """An engine holding ``sequences`` (lists of states); returns (engine, ids)."""
    engine = bc.Engine(world.n_bits)
    ids = [engine.library.add(np.array(seq)) for seq in sequences]
    return engine, ids


def choose(planner, engine, world, state, rng=None):
    """Observe ``state``, let the Planner decide, carry the decision out as the Agent does;
    return the command."""
    goal = bc.Goal([world.goal_mask()])
    engine.observe(state, goal)
    commands = bc.single_bit_commands(world.command_mask)
    decision = planner.choose(engine, state, goal, commands, rng or np.random.default_rng(0))
    assert isinstance(decision, bc.Decision) and decision.kind == planner.last_decision
    return bc.Agent.carry_out(engine, decision)


def test_follows_the_plan_starting_with_the_current_state(world):
    engine, (plan,) = make_engine(world, [world.state_at(2), world.state_at(3, RIGHT), world.state_at(4, RIGHT)])
    planner = bc.Planner(exploration=0.0)
    command = choose(planner, engine, world, world.state_at(2, LEFT))
    np.testing.assert_array_equal(command, world.command(RIGHT))
    assert planner.last_decision == "follow"
    assert engine.following == plan  # the engine was told which plan is followed


def test_the_planner_only_reads_the_engine_and_returns_what_to_follow(world):
    # The decision names the plan and its horizon; the Engine follows it only once the
    # decision is carried out (the Agent's part).
    engine, (plan,) = make_engine(world, [world.state_at(2), world.state_at(3, RIGHT), world.state_at(4, RIGHT)])
    goal = bc.Goal([world.goal_mask()])
    engine.observe(world.state_at(2), goal)
    decision = bc.Planner(exploration=0.0).choose(engine, world.state_at(2), goal,
                                                  bc.single_bit_commands(world.command_mask),
                                                  np.random.default_rng(0))
    assert (decision.kind, decision.plan, decision.steps_to_goal, decision.cancel) == ("follow", plan, 2, False)
    assert decision.starts_plan and decision.subgoal is None and decision.chain == ()
    assert not decision.command.flags.writeable
    assert engine.following is None
    bc.Agent.carry_out(engine, decision)
    assert engine.following == plan


def test_a_plan_evicted_while_followed_is_cancelled_by_the_decision(world):
    engine, (plan,) = make_engine(world, [world.state_at(2), world.state_at(3, RIGHT), world.state_at(4, RIGHT)])
    planner = bc.Planner(exploration=0.0)
    choose(planner, engine, world, world.state_at(2))
    assert engine.following == plan
    engine.library.remove(plan)
    goal = bc.Goal([world.goal_mask()])
    engine.observe(world.state_at(3, RIGHT), goal)
    decision = planner.choose(engine, world.state_at(3, RIGHT), goal, bc.single_bit_commands(world.command_mask),
                              np.random.default_rng(0))
    assert decision.cancel and decision.kind == "explore_unfamiliar"
    assert engine.following == plan  # until the decision is carried out
    bc.Agent.carry_out(engine, decision)
    assert engine.following is None


def test_continues_a_plan_with_the_command_of_its_next_element(world):
    # A made-up plan whose second command differs from its first: right, then left.
    engine, (plan,) = make_engine(world, [world.state_at(2), world.state_at(3, RIGHT), world.state_at(2, LEFT),
                                          world.state_at(4, RIGHT)])
    planner = bc.Planner(exploration=0.0)
    choose(planner, engine, world, world.state_at(2))
    command = choose(planner, engine, world, world.state_at(3, RIGHT))
    np.testing.assert_array_equal(command, world.command(LEFT))
    assert planner.last_decision == "continue"
    assert engine.following == plan


def test_explores_when_no_sequence_matches_the_state(world):
    engine, _ = make_engine(world, [world.state_at(2), world.state_at(3, RIGHT), world.state_at(4, RIGHT)])
    planner = bc.Planner(exploration=0.0)
    command = choose(planner, engine, world, world.state_at(0))
    assert planner.last_decision == "explore_unfamiliar"
    assert any(np.array_equal(command, row) for row in bc.single_bit_commands(world.command_mask))
    assert engine.following is None


def test_explores_when_only_failures_are_predicted(world):
    engine, _ = make_engine(world, [world.state_at(2), world.state_at(1, LEFT), world.state_at(0, LEFT)])
    planner = bc.Planner(exploration=0.0)
    choose(planner, engine, world, world.state_at(2))
    assert planner.last_decision == "explore_no_plan"
    assert engine.following is None


def test_prefers_the_plan_with_fewer_steps_to_goal(world):
    engine, (_, short) = make_engine(
        world,
        [world.state_at(3), world.state_at(2, LEFT), world.state_at(3, RIGHT), world.state_at(4, RIGHT)],
        [world.state_at(3), world.state_at(4, RIGHT)])
    planner = bc.Planner(exploration=0.0)
    command = choose(planner, engine, world, world.state_at(3))
    np.testing.assert_array_equal(command, world.command(RIGHT))
    assert engine.following == short


def test_predicted_failures_count_against_a_command(world):
    # Right reaches the goal in one step, but right has also twice been seen to fail
    # (a duplicate adds weight), so the longer plan through left wins.
    failure = [world.state_at(3), world.state_at(3, RIGHT), world.state_at(3, RIGHT)]  # no goal in it
    engine, (_, _, via_left) = make_engine(
        world, [world.state_at(3), world.state_at(4, RIGHT)], failure,
        [world.state_at(3), world.state_at(2, LEFT), world.state_at(3, RIGHT), world.state_at(4, RIGHT)])
    goal = bc.Goal([world.goal_mask()])
    failure_id = engine.library.add(np.array(failure))
    assert engine.library.weight(failure_id) == 2.0
    planner = bc.Planner(exploration=0.0)
    command = choose(planner, engine, world, world.state_at(3))
    np.testing.assert_array_equal(command, world.command(LEFT))
    assert engine.following == via_left
    # Without counting failures the one-step plan through right would have been chosen.
    engine.cancel()
    lenient = bc.Planner(exploration=0.0, failure_weight=0.0)
    decision = lenient.choose(engine, world.state_at(3), goal, bc.single_bit_commands(world.command_mask),
                              np.random.default_rng(0))
    np.testing.assert_array_equal(decision.command, world.command(RIGHT))


def test_heavier_plan_wins_at_equal_length(world):
    # Both reach the goal next step, through different commands; the later one (higher id,
    # so not favoured by the tie-break) has been reinforced.
    engine, (light, heavy) = make_engine(
        world, [world.state_at(3), world.state_at(4, LEFT)], [world.state_at(3), world.state_at(4, RIGHT)])
    engine.library.reinforce(heavy)
    planner = bc.Planner(exploration=0.0)
    choose(planner, engine, world, world.state_at(3))
    assert engine.following == heavy


def test_plan_values_follow_the_documented_formula(world):
    engine, _ = make_engine(
        world, [world.state_at(1), world.state_at(2, RIGHT), world.state_at(3, RIGHT), world.state_at(4, RIGHT)],
        [world.state_at(1), world.state_at(0, LEFT), world.state_at(0)])
    goal = bc.Goal([world.goal_mask()])
    engine.observe(world.state_at(1), goal)
    table = engine.plan_table(goal, include_failures=True)
    planner = bc.Planner(discount=0.5, failure_weight=2.0)
    values = planner.plan_values(table)
    expected = np.where(table["reaches_goal"], table["weight"] * 0.5 ** (table["steps_to_goal"] - 1),
                        -2.0 * table["weight"])
    np.testing.assert_allclose(values, expected)
    assert values[0] == pytest.approx(0.25) and values[1] == pytest.approx(-2.0)


def test_exploration_probability_one_never_follows(world):
    engine, _ = make_engine(world, [world.state_at(3), world.state_at(4, RIGHT)])
    planner = bc.Planner(exploration=1.0)
    rng = np.random.default_rng(0)
    for _ in range(50):
        choose(planner, engine, world, world.state_at(3), rng)
        assert planner.last_decision == "explore_epsilon"
        assert engine.following is None


def test_exploration_rate_matches_a_constant_schedule(world):
    engine, _ = make_engine(world, [world.state_at(3), world.state_at(4, RIGHT)])
    planner = bc.Planner(exploration=0.3)
    rng = np.random.default_rng(1)
    explored = 0
    n = 4000
    for _ in range(n):
        choose(planner, engine, world, world.state_at(3), rng)
        explored += planner.last_decision == "explore_epsilon"
        engine.cancel()
    # Binomial(4000, 0.3): standard deviation 29, so +-0.03 is over four of them.
    assert abs(explored / n - 0.3) < 0.03


def test_exploration_follows_the_schedule_over_steps(world):
    # start 1, end 0, half-life 200: almost always exploring at first, rarely at the end.
    engine, _ = make_engine(world, [world.state_at(3), world.state_at(4, RIGHT)])
    planner = bc.Planner(exploration=bc.ExplorationSchedule(start=1.0, end=0.0, half_life=200))
    rng = np.random.default_rng(2)
    decisions = []
    for _ in range(2000):
        choose(planner, engine, world, world.state_at(3), rng)
        decisions.append(planner.last_decision == "explore_epsilon")
        engine.cancel()
    early, late = np.mean(decisions[:100]), np.mean(decisions[-500:])
    assert early > 0.7 and late < 0.05


def test_exploration_schedule_values():
    schedule = bc.ExplorationSchedule(start=0.5, end=0.1, half_life=10)
    assert schedule(0) == pytest.approx(0.5)
    assert schedule(10) == pytest.approx(0.3)
    assert schedule(20) == pytest.approx(0.2)
    assert schedule(10_000) == pytest.approx(0.1)
    assert bc.ExplorationSchedule.constant(0.25)(12345) == 0.25


def test_a_callable_exploration_schedule_gets_the_step_count(world):
    engine, _ = make_engine(world, [world.state_at(3), world.state_at(4, RIGHT)])
    seen = []
    planner = bc.Planner(exploration=lambda step: seen.append(step) or 0.0)
    for _ in range(3):
        choose(planner, engine, world, world.state_at(3))
        engine.cancel()
    assert seen == [0, 1, 2]


def test_exploring_draws_uniformly_from_the_action_set(world):
    engine = bc.Engine(world.n_bits)
    planner = bc.Planner()
    rng = np.random.default_rng(3)
    commands = bc.single_bit_commands(world.command_mask)
    counts = np.zeros(len(commands))
    for _ in range(3000):
        command = choose(planner, engine, world, world.state_at(0), rng)
        counts[[np.array_equal(command, row) for row in commands]] += 1
    assert counts.sum() == 3000
    np.testing.assert_allclose(counts / 3000, 1 / 3, atol=0.04)


def test_a_planner_subclass_changes_the_choice(world):
    class LongestPlanPlanner(bc.Planner):
        def plan_values(self, table):
            return np.where(table["reaches_goal"], table["steps_to_goal"].astype(float), -1.0)

    engine, (longer, _) = make_engine(
        world, [world.state_at(3), world.state_at(2, LEFT), world.state_at(3, RIGHT), world.state_at(4, RIGHT)],
        [world.state_at(3), world.state_at(4, RIGHT)])
    choose(LongestPlanPlanner(exploration=0.0), engine, world, world.state_at(3))
    assert engine.following == longer


@pytest.mark.parametrize("kwargs", [
    {"discount": 0.0}, {"discount": 1.5}, {"failure_weight": -1.0}, {"min_score": float("nan")},
    {"exploration": 1.5}, {"exploration": "often"},
])
def test_bad_planner_parameters_raise_value_error(kwargs):
    with pytest.raises(ValueError):
        bc.Planner(**kwargs)


@pytest.mark.parametrize("kwargs", [{"start": -0.1}, {"end": 2.0}, {"half_life": 0.0}])
def test_bad_schedule_parameters_raise_value_error(kwargs):
    with pytest.raises(ValueError):
        bc.ExplorationSchedule(**kwargs)


def test_the_planner_caches_stay_bounded_by_the_library():
    # Issue 15: 3,438 cached plans for a library of 300 after 120,000 steps. Here 3,000
    # sequences are stored, planned with and dropped one after the other: the caches must
    # follow the library (at most max(256, 2 x its size) entries), not every id ever seen.
    # The NumPy path (a plan_values override) caches every sequence it weighs; the default
    # Planner's C++ query caches only the plans it continues, so it is the stricter case.
    class NumpyPathPlanner(bc.Planner):
        def plan_values(self, table):
            return super().plan_values(table)

    command_mask = np.array([False, False, False, True, True])
    engine = bc.Engine(5)
    planner = NumpyPathPlanner(exploration=0.0)
    commands = bc.single_bit_commands(command_mask)
    goal = bc.Goal(np.array([False, False, True, False, False]))
    start = np.array([True, False, False, False, False])
    engine.observe(start, None)
    most = 0
    for n in range(3000):
        step = np.array([False, n % 2 == 0, True, n % 2 == 0, n % 2 == 1])
        sequence_id = engine.library.add([start | np.array([False] * 4 + [n % 3 == 0]), step])
        planner.choose(engine, start, goal, commands, np.random.default_rng(0))
        engine.cancel()
        engine.library.remove(sequence_id)
        most = max(most, planner.cached_sequences)
    assert sequence_id >= 2999
    assert 256 <= most <= 2 * 256  # the cache filled up, and was swept
