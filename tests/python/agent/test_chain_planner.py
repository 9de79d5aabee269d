"""Chained plans in the Planner and the Agent (docs/agent.md, "Chained plans").

Unit tests build a library by hand on the grid's state layout (tests/python/helpers/grid.py); the last
test lets an agent babble on the grid with continual recording and then gives it a goal it
was never rewarded for, which only chaining recorded sequences can reach quickly.
"""

import numpy as np
import pytest

import becca_cpp as bc
from grid import DOWN, RIGHT, Grid


@pytest.fixture
def world():
    return Grid(size=3)


def at(world, row, col, *moves):
    state = world.cell_mask(row, col)
    for move in moves:
        state[world.n_cells + move] = True
    return state


def two_hop_library(world):
    """(0,0) -right-> (0,1) -right-> (0,2), then (0,2) -down-> (1,2) -down-> (2,2)."""
    engine = bc.Engine(world.n_bits, max_length=3)
    first = engine.library.add(np.array([at(world, 0, 0), at(world, 0, 1, RIGHT), at(world, 0, 2, RIGHT)]))
    second = engine.library.add(np.array([at(world, 0, 2, RIGHT), at(world, 1, 2, DOWN), at(world, 2, 2, DOWN)]))
    return engine, first, second


def corner_goal(world):
    return bc.Goal([world.cell_mask(2, 2)])


def test_without_chains_the_planner_explores_when_no_direct_plan_reaches_the_goal(world):
    engine, _, _ = two_hop_library(world)
    planner = bc.Planner(exploration=0.0, chains=False)
    engine.observe(at(world, 0, 0), corner_goal(world))
    planner.choose(engine, at(world, 0, 0), corner_goal(world), bc.single_bit_commands(world.command_mask),
                   np.random.default_rng(0))
    assert planner.last_decision == "explore_no_plan"
    assert planner.subgoal is None


def test_with_chains_the_planner_follows_the_first_sequence_toward_the_junction(world):
    engine, first, second = two_hop_library(world)
    planner = bc.Planner(exploration=0.0, chains=True)
    goal = corner_goal(world)
    engine.observe(at(world, 0, 0), goal)
    decision = planner.choose(engine, at(world, 0, 0), goal, bc.single_bit_commands(world.command_mask),
                              np.random.default_rng(0))
    assert planner.last_decision == decision.kind == "follow_chain"
    np.testing.assert_array_equal(decision.command, at(world, 0, 0, RIGHT) & world.command_mask)
    assert (decision.plan, decision.steps_to_goal, decision.chain) == (first, 2, (second,))
    assert planner.chain_rest == (second,)
    assert engine.following is None  # the Planner only reads the engine
    bc.Agent.carry_out(engine, decision)
    assert engine.following == first
    # The sub-goal is the next sequence's first element (contained in the junction).
    np.testing.assert_array_equal(planner.subgoal.masks[0], engine.library.sequence(second)[0])
    assert decision.subgoal is planner.subgoal


@pytest.mark.parametrize("work_budget, kind", [(0, "follow_chain"), (10**6, "follow_chain"), (1, "explore_no_plan")])
def test_the_planner_passes_its_work_budget_to_the_chain_search(world, work_budget, kind):
    # The chain needs two expansions; a work budget of 1 unit stops the search after the first.
    engine, _, _ = two_hop_library(world)
    planner = bc.Planner(exploration=0.0, chains=True, work_budget=work_budget)
    assert planner.get_config()["work_budget"] == work_budget
    assert bc.Planner(**planner.get_config()).work_budget == work_budget
    engine.observe(at(world, 0, 0), corner_goal(world))
    planner.choose(engine, at(world, 0, 0), corner_goal(world), bc.single_bit_commands(world.command_mask),
                   np.random.default_rng(0))
    assert planner.last_decision == kind


def test_agent_reaches_the_corner_through_the_chain_and_reinforces_both_sequences(world):
    engine, first, second = two_hop_library(world)
    agent = bc.Agent(world.n_bits, world.command_mask, corner_goal(world), seed=0,
                     exploration=0.0, chains=True, max_length=3)
    agent.engine = engine
    state = world.reset()
    events = []
    for _ in range(4):
        state = world.step(agent.step(state))
        events.append(agent.last_event)
    agent.step(state)
    events.append(agent.last_event)
    assert world.position == (2, 2)
    # Segment 1 judged against the sub-goal (success at the junction), segment 2 against the goal.
    assert events.count("success") == 2
    assert engine.library.info(first).successes == 1
    assert engine.library.info(second).successes == 1
    assert agent.planner.junctions_reached == 1


def test_a_surprise_on_the_way_to_the_junction_weakens_the_segment_and_drops_the_chain(world):
    engine, first, _ = two_hop_library(world)
    agent = bc.Agent(world.n_bits, world.command_mask, corner_goal(world), seed=0,
                     exploration=0.0, chains=True, max_length=3)
    agent.engine = engine
    agent.step(at(world, 0, 0))                   # starts the chain: right
    agent.step(at(world, 1, 0, DOWN))             # the world did something else
    agent.step(at(world, 2, 0, DOWN))             # two steps, no junction: failure
    assert agent.last_event == "failure"
    assert engine.library.info(first).failures == 1
    assert agent.planner.subgoal is None                 # re-planned from (2, 0): nothing matches
    assert agent.last_decision == "explore_unfamiliar"


def test_a_chain_whose_later_sequence_was_evicted_is_dropped_at_the_junction(world):
    # (0,0) -> (0,1) -> (0,2) -> (1,2) -> (2,2) as three sequences; the third is removed (as a
    # bounded library evicts) while the first is followed: at the junction the chain no longer
    # exists, and the Planner searches again instead of reading the missing sequence.
    engine = bc.Engine(world.n_bits, max_length=3)
    engine.library.add(np.array([at(world, 0, 0), at(world, 0, 1, RIGHT)]))
    second = engine.library.add(np.array([at(world, 0, 1, RIGHT), at(world, 0, 2, RIGHT)]))
    third = engine.library.add(np.array([at(world, 0, 2, RIGHT), at(world, 1, 2, DOWN), at(world, 2, 2, DOWN)]))
    agent = bc.Agent(world.n_bits, world.command_mask, corner_goal(world), seed=0,
                     exploration=0.0, chains=True, max_length=3)
    agent.engine = engine
    agent.step(at(world, 0, 0))
    assert agent.last_decision == "follow_chain" and agent.planner.chain_rest == (second, third)
    engine.library.remove(third)
    agent.step(at(world, 0, 1, RIGHT))   # the junction: the rest of the chain is gone
    assert agent.planner.chain_rest == ()
    assert agent.last_decision == "explore_no_plan"  # no chain reaches the goal any more
    assert third not in engine.library and agent.planner.subgoal is None


def test_changing_the_goal_drops_the_chain(world):
    engine, _, _ = two_hop_library(world)
    agent = bc.Agent(world.n_bits, world.command_mask, corner_goal(world), seed=0,
                     exploration=0.0, chains=True, max_length=3)
    agent.engine = engine
    agent.step(at(world, 0, 0))
    assert agent.planner.subgoal is not None
    agent.goal = world.cell_mask(1, 1)
    assert agent.planner.subgoal is None and agent.engine.following is None


@pytest.mark.parametrize("name, value", [("max_hops", 0), ("node_budget", 0), ("max_chains", 0), ("chains", 1),
                                         ("work_budget", -1), ("work_budget", True), ("work_budget", 2.5)])
def test_bad_chain_parameters_are_rejected(name, value):
    with pytest.raises(ValueError, match=name):
        bc.Planner(**{name: value})


def first_reach(world, agent, state, goal, limit):
    agent.goal = goal
    for t in range(1, limit + 1):
        state = world.step(agent.step(state))
        if goal.satisfied(state):
            return t
    return limit + 1


def novel_goal_run(seed, chains):
    """Babble 1500 moves on a 5x5 grid with recording, then aim for the cell opposite the
    walker; returns (moves to reach it, shortest distance, chains started)."""
    world = Grid(size=5)
    # the chain mechanism itself: a search at every occasion (no back-off, no cache), no work
    # bound (5-hop searches over a library of many near-equal windows run long) and recorded
    # windows up to max_length, whatever the default preset sets
    agent = bc.Agent.for_world(world, seed=seed, max_length=3, record=True, chains=chains, max_hops=5,
                               exploration=1.0, chain_backoff=0, chain_cache=False, max_window=0,
                               work_budget=0)
    state = world.reset()
    for _ in range(1500):
        state = world.step(agent.step(state))
    assert agent.engine.recorded > 100
    agent.planner.exploration = bc.ExplorationSchedule.constant(0.0)
    row, col = world.position
    goal = bc.Goal([world.cell_mask(4 - row, 4 - col)])
    return (first_reach(world, agent, state, goal, 400), abs(4 - 2 * row) + abs(4 - 2 * col),
            agent.planner.chains_started)


def test_a_goal_never_rewarded_is_reached_by_chaining_recorded_sequences():
    """Sequences hold at most 2 moves (max_length 3), so only a chain can plan the way to a
    cell 4-8 moves off (seeded: 8 seeds, those ending within 2 moves of the target left out).
    With chains every run gets there in at most twice the shortest number of moves; the same
    agents without chains (the same babbling and library) need more than twice as many in total."""
    with_chains, without = [], []
    for seed in range(8):
        moves, distance, started = novel_goal_run(seed, chains=True)
        if distance <= 2:
            continue
        assert started >= 1
        assert moves <= 2 * distance
        with_chains.append(moves)
        without.append(novel_goal_run(seed, chains=False)[0])
    assert len(with_chains) >= 4
    assert sum(without) > 2 * sum(with_chains)


def test_observation_mask_makes_the_engine_see_only_those_bits_and_the_commands(world):
    view = world.cell_mask(0, 0) | world.cell_mask(0, 1)
    agent = bc.Agent.for_world(world, seed=0, observation_mask=view)
    agent.step(at(world, 1, 1, RIGHT))
    seen = agent.engine.history()[-1]
    np.testing.assert_array_equal(seen, world.command_mask & at(world, 1, 1, RIGHT))
    with pytest.raises(ValueError, match="observation_mask"):
        bc.Agent.for_world(world, observation_mask=np.zeros(world.n_bits, dtype=bool))


def test_the_planner_takes_the_engines_chain_limits():
    # One definition of the limits (bc.ChainLimits, checked in C++): max_hops=1 (direct plans
    # only) is valid for the Engine, so for the Planner too.
    planner = bc.Planner(chains=True, max_hops=1)
    assert planner.max_hops == 1
    with pytest.raises(ValueError, match="max_hops"):
        bc.ChainLimits(max_hops=0)
