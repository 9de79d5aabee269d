"""The learned projection (bc.BitStatistics, Agent(learned_context=...)), loop erasure and the
Planner's closed-loop option: beyond the paper, docs/agent.md "The default agent"."""

import numpy as np
import pytest

import becca_cpp as bc
from becca_cpp import worlds
from becca_cpp.baselines import QLearningAgent

N_BITS = 8
COMMANDS = np.array([1, 1, 0, 0, 0, 0, 0, 0], dtype=bool)
GOAL = np.eye(N_BITS, dtype=bool)[7]


def bits(*on, n=N_BITS):
    state = np.zeros(n, dtype=bool)
    state[list(on)] = True
    return state


class StillPlanner:
    """Never follows a plan and always issues the no-op, so the test drives the engine."""

    def choose(self, engine, state, goal, commands, rng):
        return np.zeros(N_BITS, dtype=bool)


# --- bc.BitStatistics -----------------------------------------------------------------------

def test_bit_statistics_counts_frequencies_over_observed_states():
    stats = bc.BitStatistics(4)
    for state in (bits(0, 1, n=4), bits(0, n=4), bits(0, 2, n=4), bits(0, 1, n=4)):
        stats.observe(state)
    assert stats.states == 4
    np.testing.assert_allclose(stats.frequencies(), [1.0, 0.5, 0.25, 0.0])


def test_bit_statistics_projection_keeps_frequent_bits_while_recurrence_stays_above_the_rate():
    stats = bc.BitStatistics(4)
    for i in range(8):
        stats.observe(bits(*([0] + ([1] if i % 2 == 0 else []) + ([2] if i % 4 == 0 else [])), n=4))
    # frequencies 1, 0.5, 0.25: 1 * 0.5 = 0.5 >= 0.3, * 0.25 < 0.3
    assert np.flatnonzero(stats.project(bits(0, 1, 2, n=4), min_recurrence=0.3)).tolist() == [0, 1]


def test_bit_statistics_max_frequency_drops_a_bit_that_is_always_on():
    stats = bc.BitStatistics(4)
    for i in range(8):
        stats.observe(bits(0, 1 if i % 2 else 2, n=4))  # bit 0 always on; bits 1 and 2 half the time
    assert np.flatnonzero(stats.project(bits(0, 1, n=4))).tolist() == [0, 1]
    assert np.flatnonzero(stats.project(bits(0, 1, n=4), max_frequency=0.9)).tolist() == [1]
    tails = stats.projected_tails(np.array([bits(0, 1, n=4), bits(0, 2, n=4), bits(0, 3, n=4)]), max_frequency=0.9)
    assert [np.flatnonzero(t[0]).tolist() for t in tails] == [[1], [2]]
    with pytest.raises(ValueError, match="max_frequency"):
        stats.project(bits(0, n=4), max_frequency=1.5)


def test_bit_statistics_min_lift_drops_a_bit_as_common_before_the_goal_as_anywhere():
    stats = bc.BitStatistics(8)
    for i in range(40):
        stats.observe(bits(1 if i % 8 == 0 else 2, *([4] if i % 2 == 0 else [])))
    stats.observe_goal_history(np.array([bits(1), bits(1, 4), bits(2), bits(7)]))
    assert stats.goal_states == 3
    assert np.flatnonzero(stats.project(bits(1, 4), min_lift=1.5)).tolist() == [1]


def test_bit_statistics_projected_tails_end_at_the_goal_and_exclude_command_bits():
    stats = bc.BitStatistics(N_BITS)
    history = np.array([bits(0, 2, 3), bits(1, 4), bits(0, 7)])
    for state in history:
        stats.observe(state)
    tails = stats.projected_tails(history, exclude=COMMANDS)
    assert [t.shape[0] for t in tails] == [3, 2]
    assert np.flatnonzero(tails[0][0]).tolist() == [2, 3]
    assert np.array_equal(tails[0][1:], history[1:])


def test_bit_statistics_erase_loops_cuts_a_detour():
    stats = bc.BitStatistics(N_BITS)
    # cells as bits 2..5, commands bits 0 (left) and 1 (right)
    history = np.array([bits(2), bits(3, 1), bits(2, 0), bits(3, 1), bits(4, 1), bits(7, 1)])
    kept = stats.erase_loops(history, exclude=COMMANDS)
    assert [np.flatnonzero(s).tolist() for s in kept] == [[2], [1, 3], [1, 4], [1, 7]]


def _learn_in_steps(stats, engine, add_tails, erase, **rule):
    """The learned projection's step as the separate calls it was before learn_from_goal_history."""
    history = np.array(engine.history(), dtype=bool)
    if history.shape[0] < 2:
        return 0
    stats.observe_goal_history(history)
    if not add_tails:
        return 0
    if erase:
        history = stats.erase_loops(history, **rule)
        if history.shape[0] < 2:
            return 0
    tails = stats.projected_tails(history, **rule)
    for tail in tails:
        engine.library.add(tail)
    return len(tails)


@pytest.mark.parametrize("add_tails,erase", [(True, True), (True, False), (False, False)])
def test_learn_from_goal_history_is_the_separate_calls_in_one(add_tails, erase):
    # Two engines see the same random stream (a small world with recurring cells, so loops and
    # duplicates happen); after each observe one learns in one call, the other in the separate
    # calls. Their libraries (ids, contents, weights) and counts stay equal.
    n, commands = 12, np.zeros(12, dtype=bool)
    commands[:2] = True
    rule = dict(min_frequency=0.05, min_recurrence=0.01, min_lift=0.0, exclude=commands, by_lift=True,
                max_frequency=0.9)
    engines = [bc.Engine(n, max_length=6, capacity=30) for _ in range(2)]
    stats = [bc.BitStatistics(n) for _ in range(2)]
    rng = np.random.default_rng(3)
    added = [0, 0]
    for t in range(400):
        state = np.zeros(n, dtype=bool)
        state[rng.integers(0, 2)] = True
        state[2 + rng.integers(0, 6)] = True
        state[8 + rng.integers(0, 4)] = rng.random() < 0.7
        for k in range(2):
            stats[k].observe(state)
            engines[k].observe(state, bc.Goal(np.eye(n, dtype=bool)[7]))
        added[0] += stats[0].learn_from_goal_history(engines[0], add_tails, erase, **rule)
        added[1] += _learn_in_steps(stats[1], engines[1], add_tails, erase, **rule)
    assert added[0] == added[1] and (added[0] > 0) == add_tails
    a, b = engines[0].library, engines[1].library
    assert np.array_equal(a.ids(), b.ids()) and len(a) > 0
    for i in a.ids():
        assert np.array_equal(a.sequence(i), b.sequence(i)) and a.weight(i) == b.weight(i)
    assert stats[0].get_state()["goal_states"] == stats[1].get_state()["goal_states"] > 0
    assert np.array_equal(stats[0].get_state()["goal_counts"], stats[1].get_state()["goal_counts"])


def test_learn_from_goal_history_ignores_a_short_history_and_checks_its_arguments():
    engine, stats = bc.Engine(4), bc.BitStatistics(4)
    engine.observe(bits(0, n=4), bc.Goal(bits(3, n=4)))
    assert stats.learn_from_goal_history(engine) == 0  # one state: nothing counted
    assert stats.goal_states == 0
    with pytest.raises(ValueError, match="n_bits"):
        bc.BitStatistics(5).learn_from_goal_history(engine)
    with pytest.raises(ValueError, match="min_recurrence"):
        stats.learn_from_goal_history(engine, min_recurrence=2.0)
    with pytest.raises(ValueError):
        stats.learn_from_goal_history(engine, exclude=np.zeros(3, dtype=bool))
    with pytest.raises(TypeError):
        stats.learn_from_goal_history(engine.library)


def test_bit_statistics_state_round_trips_and_bad_input_raises():
    stats = bc.BitStatistics(4)
    stats.observe(bits(0, 3, n=4))
    copy = bc.BitStatistics(4)
    copy.set_state(stats.get_state())
    np.testing.assert_allclose(copy.frequencies(), stats.frequencies())
    with pytest.raises(ValueError):
        bc.BitStatistics(0)
    with pytest.raises(ValueError):
        stats.observe(np.zeros(5, dtype=bool))
    with pytest.raises(ValueError):
        stats.project(bits(0, n=4), min_recurrence=2.0)
    with pytest.raises(ValueError):
        bc.BitStatistics(3).set_state(stats.get_state())
    for key, value in (("states", "1"), ("goal_states", 1.5), ("n_bits", 2 ** 80)):
        with pytest.raises(ValueError, match=key):
            copy.set_state({**stats.get_state(), key: value})
    with pytest.raises(ValueError, match="integer counts"):
        copy.set_state({**stats.get_state(), "counts": np.array([1.0, 0.0, 0.0, 1.0])})


# --- Agent(learned_context=...) --------------------------------------------------------------

def test_learned_context_adds_projected_tails_when_a_history_is_stored():
    agent = bc.Agent(N_BITS, COMMANDS, GOAL, seed=0, planner=StillPlanner(), learned_context={},
                     max_length=4)
    for state in (bits(0, 2, 3), bits(1, 4), bits(0, 7)):
        agent.step(state)
    assert agent.last_event == "stored"
    assert agent.projections_added == 2
    firsts = sorted(tuple(np.flatnonzero(agent.engine.library.sequence(i)[0])) for i in agent.engine.library.ids())
    # the engine's own stored history (first element whole) and the two tails (command bits dropped)
    assert firsts == [(0, 2, 3), (2, 3), (4,)]


def test_learned_context_off_is_the_paper_agent():
    paper = bc.Agent(N_BITS, COMMANDS, GOAL, seed=0, planner=StillPlanner())
    assert paper.bit_statistics is None and paper.learned_context is None


def test_learned_context_rejects_unknown_keys_and_bad_values():
    with pytest.raises(ValueError, match="unknown key"):
        bc.Agent(N_BITS, COMMANDS, GOAL, learned_context={"rate": 0.1})
    with pytest.raises(ValueError, match="min_recurrence"):
        bc.Agent(N_BITS, COMMANDS, GOAL, learned_context={"min_recurrence": 1.5})
    with pytest.raises(ValueError, match="max_frequency"):
        bc.Agent(N_BITS, COMMANDS, GOAL, learned_context={"max_frequency": -0.5})


@pytest.mark.parametrize("rule,match", [
    ({"tails_on_success": "no"}, "tails_on_success"),  # a str is not a switch (it used to be read as True)
    ({"erase_loops": 1}, "erase_loops"),
    ({"by_lift": None}, "by_lift"),
    ({1: 2}, "unknown key"),  # a key that is not a str is named, not a TypeError of the message
    ({"narrow_after": 2 ** 70}, "narrow_after"),  # beyond the C++ counter: refused here, not by pybind11
    ({"min_lift": 10 ** 400}, "min_lift"),  # beyond a float: a ValueError, not an OverflowError
    ({"min_lift": float("inf")}, "min_lift"),
])
def test_learned_context_values_of_the_wrong_kind_or_size_are_value_errors(rule, match):
    with pytest.raises(ValueError, match=match):
        bc.Agent(N_BITS, COMMANDS, GOAL, learned_context=rule)


@pytest.mark.parametrize("keyword,rule,match", [
    ("goal_replay", {"history": 2 ** 70}, "history"),  # the states kept are allocated at once
    ("goal_replay", {"history": (1 << 20) + 1}, "history"),
    ("goal_replay", {"node_budget": 2 ** 70}, "node_budget"),
    ("goal_replay", {1: 2}, "unknown key"),
    ("coarse_record_view", {"min_support": 2 ** 64}, "min_support"),
])
def test_rules_with_counts_out_of_range_are_value_errors(keyword, rule, match):
    with pytest.raises(ValueError, match=match):
        bc.Agent(N_BITS, COMMANDS, GOAL, **{keyword: rule})


def test_learned_context_max_frequency_leaves_an_always_on_bit_out_of_the_tails():
    # Bit 6 is on in every state (like a target's position within one task): with
    # max_frequency it is not part of any stored tail's first element, without it it is.
    firsts = {}
    for rule in ({}, {"max_frequency": 0.9}):
        agent = bc.Agent(N_BITS, COMMANDS, GOAL, seed=0, planner=StillPlanner(), learned_context=rule, max_length=4)
        for state in (bits(2, 3, 6), bits(1, 4, 6), bits(0, 6, 7)):
            agent.step(state)
        assert agent.last_event == "stored" and agent.projections_added == 2
        library = agent.engine.library
        firsts[len(rule)] = sorted(tuple(np.flatnonzero(library.sequence(i)[0]).tolist()) for i in library.ids())
    # the engine's own stored history (first element whole) and the tails; without the cap the
    # longest tail equals the stored history (reinforced, not added again)
    assert firsts[0] == [(2, 3, 6), (4, 6)]
    assert firsts[1] == [(2, 3), (2, 3, 6), (4,)]
    assert bc.Agent(N_BITS, COMMANDS, GOAL, learned_context={"max_frequency": 0.9}).learned_context["max_frequency"] == 0.9
    # the default rule sets it (fourth round); a rule that does not name it is kept without it
    assert bc.Agent(N_BITS, COMMANDS, GOAL, learned_context="default").learned_context["max_frequency"] == 0.8
    assert "max_frequency" not in bc.Agent(N_BITS, COMMANDS, GOAL, learned_context={"min_recurrence": 0.001}).learned_context


def test_learned_context_within_keeps_the_contexts_inside_the_mask():
    # The same history as test_learned_context_adds_projected_tails_when_a_history_is_stored:
    # with within = bits 3 and 4 the tails' first elements keep only those bits.
    within = bits(3, 4)
    agent = bc.Agent(N_BITS, COMMANDS, GOAL, seed=0, planner=StillPlanner(), learned_context={"within": within},
                     max_length=4)
    for state in (bits(0, 2, 3), bits(1, 4), bits(0, 7)):
        agent.step(state)
    assert agent.last_event == "stored" and agent.projections_added == 2
    firsts = sorted(tuple(np.flatnonzero(agent.engine.library.sequence(i)[0])) for i in agent.engine.library.ids())
    assert firsts == [(0, 2, 3), (3,), (4,)]
    rule = agent.learned_context
    assert rule["within"].dtype == bool and not rule["within"].flags.writeable
    assert np.array_equal(rule["within"], within)
    # a tail whose first state has no bit inside the mask is left out
    agent = bc.Agent(N_BITS, COMMANDS, GOAL, seed=0, planner=StillPlanner(), learned_context={"within": bits(5)},
                     max_length=4)
    for state in (bits(0, 2, 3), bits(1, 4), bits(0, 7)):
        agent.step(state)
    assert agent.last_event == "stored" and agent.projections_added == 0


def test_learned_context_within_is_checked_and_round_trips_through_an_agent_file():
    for bad, message in ((np.ones(5, dtype=bool), "8 bits"), (np.full(N_BITS, 2), "bool"),
                         (np.zeros(N_BITS, dtype=bool), "no bit set"), (COMMANDS, "outside the command bits"),
                         ("relative", "bool")):
        with pytest.raises(ValueError, match=message):
            bc.Agent(N_BITS, COMMANDS, GOAL, learned_context={"within": bad})
    agent = bc.Agent(N_BITS, COMMANDS, GOAL, seed=0, planner=bc.Planner, learned_context={"within": bits(3, 4)},
                     max_length=4)
    for state in (bits(0, 2, 3), bits(1, 4), bits(0, 7)):
        agent.step(state)
    copy = bc.Agent.from_bytes(agent.to_bytes())
    assert np.array_equal(copy.learned_context["within"], bits(3, 4))
    assert sorted(copy.engine.library.ids()) == sorted(agent.engine.library.ids())


def test_for_world_resolves_group_names_in_within():
    world = bc.ArmWorld(0)
    agent = bc.Agent.for_world(world, seed=0, learned_context={**bc.agent.LEARNED_CONTEXT, "within": "relative_fine"})
    assert np.array_equal(agent.learned_context["within"], bc.Agent.context_mask_for(world, "relative_fine"))
    agent = bc.Agent.for_world(world, seed=0, learned_context={"within": ["target_radial_error"]})
    group = world.group("target_radial_error")
    assert agent.learned_context["within"].sum() == group.stop - group.start
    with pytest.raises(ValueError, match="no group"):
        bc.Agent.for_world(world, learned_context={"within": ["hand_x"]})
    # the default agent names no group
    assert bc.Agent.for_world(world).learned_context.get("within") is None


# --- learned_context per_goal: goal-history counts per goal --------------------------------

def per_goal_agent(planner=None, **rule):
    return bc.Agent(N_BITS, COMMANDS, GOAL, seed=0, planner=planner or StillPlanner(), max_length=4,
                    learned_context={"per_goal": True, **rule})


def reach(agent, *states):
    """Observe ``states`` from an empty history; the last one satisfies the agent's goal, so the
    engine stores the history (``states``)."""
    agent.reset()
    for state in states:
        agent.step(state)
    assert agent.last_event == "stored"


def goal_counts(agent):
    state = agent.bit_statistics.get_state()
    return int(state["goal_states"]), state["goal_counts"].tolist()


def test_per_goal_sets_a_goals_counts_aside_and_takes_them_up_again():
    agent = per_goal_agent()
    reach(agent, bits(2), bits(3), bits(7))
    first = goal_counts(agent)
    assert first == (2, [0, 0, 1, 1, 0, 0, 0, 0])
    other = bits(6)
    agent.goal = other
    assert goal_counts(agent) == (0, [0] * N_BITS)   # a goal never set before: no goal histories
    assert agent.bit_statistics.states == 3           # the counts of every state stay shared
    reach(agent, bits(4), bits(6))
    second = goal_counts(agent)
    assert second == (1, [0, 0, 0, 0, 1, 0, 0, 0])
    agent.goal = GOAL
    assert goal_counts(agent) == first
    agent.goal = other
    assert goal_counts(agent) == second
    # The same masks in another order are the same goal: nothing is set aside or taken up.
    agent.goal = np.array([bits(6), bits(5)])
    reach(agent, bits(1), bits(5))
    aside = len(agent.learned_projection.get_state()["goals"])
    agent.goal = np.array([bits(5), bits(6)])
    assert len(agent.learned_projection.get_state()["goals"]) == aside


def test_without_per_goal_every_goals_histories_count_together():
    agent = per_goal_agent(per_goal=False)
    reach(agent, bits(2), bits(3), bits(7))
    agent.goal = bits(6)
    reach(agent, bits(4), bits(6))
    assert goal_counts(agent) == (3, [0, 0, 1, 1, 1, 0, 0, 0])
    assert agent.learned_projection.get_state() == {"goals": []}
    assert bc.Agent.for_world(worlds.GridWorld()).learned_context["per_goal"] is True  # the default does
    with pytest.raises(ValueError, match="per_goal"):
        per_goal_agent(per_goal="yes")


def test_per_goal_changes_nothing_while_the_goal_stays():
    world = worlds.GridWorld(seed=3)
    a = bc.Agent.for_world(world, seed=5)
    b = bc.Agent.for_world(world, seed=5, learned_context={**a.learned_context, "per_goal": False})
    state = world.reset(seed=3)
    for _ in range(1500):
        command = a.step(state)
        np.testing.assert_array_equal(b.step(state), command)
        state = world.step(command)
    assert a.bit_statistics.goal_states == b.bit_statistics.goal_states > 0


def test_per_goal_keeps_at_most_max_goals_forgetting_the_one_left_longest_ago():
    agent = per_goal_agent()
    agent.learned_projection.MAX_GOALS = 2
    for goal in (1, 2, 3, 4):  # each reached once, then left for the next
        agent.goal = bits(goal)
        reach(agent, bits(5), bits(goal))
    kept = agent.learned_projection.get_state()["goals"]
    kept_goals = [np.flatnonzero(np.unpackbits(g["masks"], axis=1)[0, :N_BITS]).tolist() for g in kept]
    assert kept_goals == [[2], [3]]  # goal 7 (the first) and goal 1 are forgotten; 4 is current
    agent.goal = bits(1)
    assert goal_counts(agent) == (0, [0] * N_BITS)
    agent.goal = bits(3)
    assert goal_counts(agent) == (1, [0, 0, 0, 0, 0, 1, 0, 0])


def test_per_goal_counts_round_trip_through_an_agent_file_and_hostile_states_raise():
    agent = per_goal_agent(planner=bc.Planner)  # a Planner has a state; the test's StillPlanner none
    reach(agent, bits(2), bits(3), bits(7))
    agent.goal = bits(6)
    reach(agent, bits(4), bits(6))
    copy = bc.Agent.from_bytes(agent.to_bytes())
    assert goal_counts(copy) == goal_counts(agent)
    for goal in (GOAL, bits(6)):
        agent.goal, copy.goal = goal, goal
        assert goal_counts(copy) == goal_counts(agent)
    good = agent.learned_projection.get_state()
    one = good["goals"][0]
    wide = np.packbits(np.ones((1, 16), dtype=bool), axis=1)   # 16 bits for an 8-bit agent
    for bad in ({"goals": "none"}, {"goals": [one] * 300}, {"goals": [1]},
                {"goals": [{**one, "masks": one["masks"].astype(int)}]}, {"goals": [{**one, "masks": wide}]},
                {"goals": [{**one, "goal_states": -1}]}, {"goals": [{**one, "goal_states": True}]},
                {"goals": [{**one, "goal_counts": one["goal_counts"][:3]}]},
                {"goals": [{**one, "goal_counts": one["goal_counts"] + np.uint64(10)}]}):
        with pytest.raises(ValueError, match="learned_projection"):
            agent.learned_projection.set_state(bad)
    after = agent.learned_projection.get_state()["goals"]  # a refused state changes nothing
    assert len(after) == len(good["goals"]) and all(
        np.array_equal(a["goal_counts"], b["goal_counts"]) for a, b in zip(after, good["goals"]))


# --- learned_context narrow_after: a failed plan's narrowed copy ----------------------------

def narrowing_setup(narrow_after=3):
    """A LearnedProjection and an engine holding one plan P: bits(2) -> command bit 0 -> the goal."""
    rule = bc.Agent(N_BITS, COMMANDS, GOAL, learned_context={"narrow_after": narrow_after}).learned_context
    projection = bc.agent.LearnedProjection(rule, N_BITS, COMMANDS)
    engine = bc.Engine(N_BITS, max_length=4)
    plan = engine.library.add(np.array([bits(2), bits(0, 3), bits(7)]))
    return projection, engine, plan


def follow_once(projection, engine, plan, start, reached):
    """Follow ``plan`` from ``start`` as the Agent would (decision, then the engine's judgement two
    states later); return the engine's event."""
    from becca_cpp.planner import CONTINUE, FOLLOW, Decision
    noop = np.zeros(N_BITS, dtype=bool)
    engine.reset_history()
    engine.observe(start, GOAL)
    engine.follow(plan, 2)
    projection.after_decision(engine, Decision(noop, FOLLOW, plan, 2), FOLLOW)
    event = None
    for state in (bits(0, 3), bits(0, 7) if reached else bits(0, 5)):
        event = engine.observe(state, GOAL)
        projection.after_decision(engine, Decision(noop, CONTINUE, plan), CONTINUE)
    return event


def firsts(engine):
    return {tuple(np.flatnonzero(engine.library.sequence(i)[0])): engine.library.weight(i)
            for i in engine.library.ids()}


def test_narrowing_adds_a_copy_requiring_the_bits_every_success_started_with():
    projection, engine, plan = narrowing_setup()
    for start in (bits(2, 4, 5), bits(2, 4, 6), bits(2, 4)):  # common to every start: bits 2 and 4
        assert follow_once(projection, engine, plan, start, reached=True) == "success"
    weight = engine.library.weight(plan)
    assert follow_once(projection, engine, plan, bits(2, 5), reached=False) == "failure"  # bit 4 missing
    assert projection.narrowed == 1
    found = firsts(engine)
    assert found[(2, 4)] == weight            # the narrowed copy, at the weight the plan had when followed
    assert found[(2,)] < weight               # the plan itself, weakened by the engine
    narrowed = [i for i in engine.library.ids() if np.flatnonzero(engine.library.sequence(i)[0]).tolist() == [2, 4]]
    np.testing.assert_array_equal(engine.library.sequence(narrowed[0])[1:], engine.library.sequence(plan)[1:])


def test_narrowing_needs_enough_successes_and_a_missing_bit():
    projection, engine, plan = narrowing_setup()
    for start in (bits(2, 4), bits(2, 4)):  # two successes: fewer than 3
        follow_once(projection, engine, plan, start, reached=True)
    follow_once(projection, engine, plan, bits(2, 5), reached=False)
    assert projection.narrowed == 0
    follow_once(projection, engine, plan, bits(2, 4), reached=True)
    follow_once(projection, engine, plan, bits(2, 4, 6), reached=False)  # has every common bit
    assert projection.narrowed == 0 and (2, 4) not in firsts(engine)  # (the engine's own failure records aside)
    off, engine, plan = narrowing_setup(narrow_after=0)
    assert bc.Agent(N_BITS, COMMANDS, GOAL, learned_context={})._narrowing is None
    for start in (bits(2, 4), bits(2, 4), bits(2, 4), bits(2, 4)):
        follow_once(off, engine, plan, start, reached=True)
    assert off.get_state() == {"goals": []}  # off: nothing counted, nothing saved


def test_narrowing_state_round_trips_and_hostile_states_raise():
    projection, engine, plan = narrowing_setup()
    for start in (bits(2, 4, 5), bits(2, 4, 6), bits(2, 4)):
        follow_once(projection, engine, plan, start, reached=True)
    good = projection.get_state()
    part = good["narrowing"]
    assert part["plans"].tolist() == [plan] and part["successes"].tolist() == [3]
    copy, _, _ = narrowing_setup()
    copy.set_state(good)
    again = copy.get_state()["narrowing"]
    for key in ("plans", "successes", "starts"):
        np.testing.assert_array_equal(again[key], part[key])
    byte = np.packbits(np.ones(N_BITS, dtype=bool))  # a valid packed state of the 8 bits
    for bad in ({**part, "plans": part["plans"].astype(float)}, {**part, "successes": np.array([0], np.int64)},
                {**part, "starts": part["starts"][:, :0]}, {**part, "plans": np.array([-1], np.int64)},
                {**part, "followed": {"plan": 1, "weight": float("nan"), "state": byte}},
                {**part, "followed": {"plan": True, "weight": 1.0, "state": byte}},
                {**part, "narrowed": -2}, "none"):
        with pytest.raises(ValueError, match="learned_projection"):
            copy.set_state({"goals": [], "narrowing": bad})
    np.testing.assert_array_equal(copy.get_state()["narrowing"]["starts"], part["starts"])  # unchanged
    for value in (-1, True, 1.5):
        with pytest.raises(ValueError, match="narrow_after"):
            bc.Agent(N_BITS, COMMANDS, GOAL, learned_context={"narrow_after": value})
    rule = bc.Agent.for_world(worlds.GridWorld()).learned_context
    assert rule["narrow_after"] == 3 and rule["narrow_slow"] is True  # the default: on slow bits
    for value in (1, "yes", None):
        with pytest.raises(ValueError, match="narrow_slow"):
            bc.Agent(N_BITS, COMMANDS, GOAL, learned_context={"narrow_after": 3, "narrow_slow": value})


def test_strided_and_reversed_arrays_are_read_as_their_copies():
    """Masks, saved goal counts and a saved followed state given as non-contiguous views."""
    def strided(a):
        wide = np.zeros(a.shape[:-1] + (2 * a.shape[-1],), dtype=a.dtype)
        wide[..., ::2] = a
        return wide[..., ::2]

    def reversed_view(a):
        return np.ascontiguousarray(a[..., ::-1])[..., ::-1]

    rule = {**bc.agent.LearnedProjection.default_rule(), "per_goal": True, "narrow_after": 3}
    masks = np.array([bits(2, 3), bits(6)])
    expected = None
    for view in (masks, strided(masks), reversed_view(masks), masks[::-1].copy()[::-1]):
        projection = bc.agent.LearnedProjection(rule, N_BITS, COMMANDS)
        projection.before_observe(bits(2))
        projection.on_goal(view, np.array([bits(7)]))
        goals = projection.get_state()["goals"]
        if expected is None:
            expected = goals
            assert sorted(goals[0]["masks"].tolist()) == sorted(np.packbits(masks, axis=1).tolist())  # key form
        np.testing.assert_array_equal(goals[0]["masks"], expected[0]["masks"])
    n = 16  # two bytes a packed state, so that a view of one can be non-contiguous
    counts, packed = np.arange(n, dtype=np.uint64), np.packbits(bits(2, 9, 15, n=n))
    for goal_counts, state in ((strided(counts), strided(packed)), (reversed_view(counts), reversed_view(packed))):
        assert not goal_counts.flags.c_contiguous and not state.flags.c_contiguous
        projection = bc.agent.LearnedProjection(rule, n, bits(0, 1, n=n))
        narrowing = {"plans": np.zeros(0, np.int64), "successes": np.zeros(0, np.int64),
                     "starts": np.zeros((0, 2), np.uint8), "followed": {"plan": 0, "weight": 1.0, "state": state},
                     "narrowed": 0}
        projection.set_state({"goals": [{"masks": np.packbits(bits(6, n=n)[None], axis=1), "goal_states": 20,
                                         "goal_counts": goal_counts}], "narrowing": narrowing})
        got = projection.get_state()
        np.testing.assert_array_equal(got["goals"][0]["goal_counts"], counts)
        np.testing.assert_array_equal(got["narrowing"]["followed"]["state"], packed)


def slow_narrowing_setup():
    rule = bc.Agent(N_BITS, COMMANDS, GOAL, learned_context={"narrow_after": 3, "narrow_slow": True}).learned_context
    projection = bc.agent.LearnedProjection(rule, N_BITS, COMMANDS)
    engine = bc.Engine(N_BITS, max_length=4)
    plan = engine.library.add(np.array([bits(2), bits(0, 3), bits(7)]))
    return projection, engine, plan


def make_slow(statistics, *slow):
    """Count 20 goal intervals in which the bits ``slow`` stay on throughout (and bit 5 comes and
    goes), so they are the statistics' slow bits."""
    for _ in range(bc.agent.LearnedProjection.SLOW_MIN_INTERVALS):
        statistics.observe(bits(*slow, 5))
        statistics.observe(bits(*slow))
        statistics.end_interval()


def test_slow_narrowing_requires_only_the_missing_bits_that_are_slow():
    projection, engine, plan = slow_narrowing_setup()
    for start in (bits(2, 4, 6), bits(2, 4, 6), bits(2, 4, 6)):
        follow_once(projection, engine, plan, start, reached=True)
    follow_once(projection, engine, plan, bits(2), reached=False)  # bits 4 and 6 missing, neither slow yet
    assert projection.narrowed == 0
    make_slow(projection.statistics, 4)
    np.testing.assert_array_equal(np.flatnonzero(projection.statistics.slow_bits()), [4])
    follow_once(projection, engine, plan, bits(2), reached=False)
    assert projection.narrowed == 1
    assert (2, 4) in firsts(engine) and (2, 4, 6) not in firsts(engine)  # only the slow bit is required


def test_an_agent_saved_mid_run_narrows_and_goes_on_as_the_original():
    world = worlds.GridWorld(seed=1)
    agent = bc.Agent.for_world(world, seed=2, learned_context={**bc.agent.LEARNED_CONTEXT, "narrow_after": 3})
    state = world.reset(seed=1)
    for _ in range(2000):
        state = world.step(agent.step(state))
    part = agent.learned_projection.get_state()["narrowing"]
    assert part["plans"].size > 0  # followed plans with successes are being kept
    copy = bc.Agent.from_bytes(agent.to_bytes())
    for key in ("plans", "successes", "starts"):
        np.testing.assert_array_equal(copy.learned_projection.get_state()["narrowing"][key], part[key])
    for _ in range(300):
        command = agent.step(state)
        np.testing.assert_array_equal(copy.step(state), command)
        state = world.step(command)
    assert copy.learned_projection.narrowed == agent.learned_projection.narrowed


def test_default_agent_uses_no_layout_and_no_hand_picked_mask():
    world = bc.ArmWorld(seed=0)
    agent = bc.Agent.for_world(world, seed=0)
    assert agent.preset == "learned"
    assert agent.context_mask is None and agent.record_view is None and agent.observation_mask is None
    assert agent.bit_statistics is not None
    # the fourth round's choices (docs/agent.md): failures cost a plan nine tenths of its weight
    assert agent.engine.params["weaken_factor"] == 0.1 and agent.learned_context["max_frequency"] == 0.8
    assert bc.Agent.for_world(world, seed=0, preset="paper").engine.params["weaken_factor"] == 0.5
    # the fifth round's: the recorded windows leave out bits that only refine a coarser one
    assert agent.coarse_record_view == bc.agent.COARSE_RECORD_VIEW
    assert agent.coarse_record_view["require_cover"] is False and agent.coarse_record_view["only_if_refined"]
    assert bc.Agent.for_world(world, seed=0, preset="paper").coarse_record_view is None
    # the tenth round's: a chain search stops after 20,000 work units (the Planner's own default: none)
    assert agent.planner.work_budget == 20_000 and bc.Planner().work_budget == 0
    assert bc.Agent.for_world(world, seed=0, work_budget=0).planner.work_budget == 0
    # a recording view given by the caller replaces it
    named = bc.Agent.for_world(world, seed=0, record_view="joints")
    assert named.coarse_record_view is None and named.record_view is not None


def test_paper_preset_is_unchanged():
    agent = bc.Agent.for_world(bc.ArmWorld(seed=0), seed=0, preset="paper")
    assert agent.bit_statistics is None and agent.engine.library.max_length == 5
    assert not agent.planner.replan and not agent.planner.chains


# --- Planner(replan=True) --------------------------------------------------------------------

def test_replan_switches_to_a_shorter_plan_from_the_current_state():
    # Corridor of 4 cells (bits 2..5), right = bit 1, goal bit 7 with cell 5.
    engine_states = {"long": [bits(2), bits(1, 3), bits(1, 4), bits(1, 3), bits(1, 4), bits(1, 5, 7)],
                     "short": [bits(3), bits(1, 4), bits(1, 5, 7)]}
    agent = bc.Agent(N_BITS, COMMANDS, GOAL, seed=0, max_length=8, replan=True, exploration=0.0)
    library = agent.engine.library
    long_id = library.add(np.array(engine_states["long"]))
    short_id = library.add(np.array(engine_states["short"]))
    agent.step(bits(2))
    assert agent.engine.following == long_id
    agent.step(bits(1, 3))  # from cell 3 the short plan needs 2 steps, the long one 4 more
    assert agent.engine.following == short_id
    assert agent.planner.replans == 1


def test_without_replan_the_followed_plan_is_kept():
    agent = bc.Agent(N_BITS, COMMANDS, GOAL, seed=0, max_length=8, exploration=0.0)
    library = agent.engine.library
    long_id = library.add(np.array([bits(2), bits(1, 3), bits(1, 4), bits(1, 3), bits(1, 4), bits(1, 5, 7)]))
    library.add(np.array([bits(3), bits(1, 4), bits(1, 5, 7)]))
    agent.step(bits(2))
    agent.step(bits(1, 3))
    assert agent.engine.following == long_id


class _ChainSearchSpy:
    """The agent's engine, with every chains() call noted (the Planner's decision count)."""

    def __init__(self, agent):
        self._agent, self.calls = agent, []

    def __getattr__(self, name):
        return getattr(self._agent.engine, name)

    def chains(self, *args, **kwargs):
        self.calls.append(self._agent.planner.steps)
        return self._agent.engine.chains(*args, **kwargs)


def _no_direct_plan(planner):
    """An agent with ``planner`` whose engine has observed bits(2), where the only stored sequence
    is a failure-only plan: every choose() is an occasion to search for a chain. Returns (agent,
    chain-search spy, state)."""
    agent = bc.Agent(N_BITS, COMMANDS, GOAL, seed=0, planner=planner)
    spy = _ChainSearchSpy(agent)
    state = bits(2)
    agent.engine.observe(state, agent.goal)
    agent.engine.library.add(np.array([bits(2), bits(1, 6)]))  # a failure-only table: no direct plan
    return agent, spy, state


def test_chain_cache_skips_a_search_that_found_nothing_until_the_library_changes():
    planner = bc.Planner(chains=True, chain_cache=True)
    agent = bc.Agent(N_BITS, COMMANDS, GOAL, seed=0, planner=planner)
    spy = _ChainSearchSpy(agent)
    calls = spy.calls
    agent.engine.library.add(np.array([bits(4), bits(1, 5)]))  # matches nothing reached below
    state = bits(2)
    agent.engine.observe(state, agent.goal)
    agent.engine.library.add(np.array([bits(2), bits(1, 6)]))  # a failure-only table: no direct plan
    for _ in range(3):
        planner.choose(spy, state, agent.goal, agent.commands, agent.rng)
    assert len(calls) == 1
    agent.engine.library.add(np.array([bits(3), bits(1, 6)]))
    planner.choose(spy, state, agent.goal, agent.commands, agent.rng)
    assert len(calls) == 2


def test_chain_backoff_skips_searches_exponentially_after_empty_ones_and_resets_on_a_new_goal():
    planner = bc.Planner(chains=True, chain_backoff=4)
    agent, spy, state = _no_direct_plan(planner)
    calls = spy.calls
    for _ in range(16):
        decision = planner.choose(spy, state, agent.goal, agent.commands, agent.rng)
        assert decision.kind == "explore_no_plan"
    # searches at decisions 1, 3 (1 skipped), 6 (2 skipped), 11 and 16 (4 skipped: the cap)
    assert calls == [1, 3, 6, 11, 16], calls
    state_ = planner.get_state()
    assert state_["empty_searches"] == 5 and state_["skip_searches"] == 4
    planner.drop_chain()  # a new goal: the run of empty searches ends
    planner.choose(spy, state, agent.goal, agent.commands, agent.rng)
    assert calls[-1] == 17
    with pytest.raises(ValueError, match="chain_backoff"):
        bc.Planner(chains=True, chain_backoff=-1)


def test_chain_interval_allows_one_search_per_interval_and_clears_on_a_new_goal():
    planner = bc.Planner(chains=True, chain_interval=5)
    agent, spy, state = _no_direct_plan(planner)
    calls = spy.calls
    for _ in range(12):
        decision = planner.choose(spy, state, agent.goal, agent.commands, agent.rng)
        assert decision.kind == "explore_no_plan"
    assert calls == [1, 6, 11], calls  # spy records the clock after choose() advanced it
    assert planner.get_state()["next_search"] == 15
    restored = bc.Planner(**planner.get_config())
    restored.set_state(planner.get_state())
    assert restored.chain_interval == 5 and restored.get_state()["next_search"] == 15
    planner.drop_chain()  # a new goal: no wait
    planner.choose(spy, state, agent.goal, agent.commands, agent.rng)
    assert calls[-1] == 13
    assert "chain_interval=5" in repr(planner)
    for bad in (-1, 2.5, True):
        with pytest.raises(ValueError, match="chain_interval"):
            bc.Planner(chains=True, chain_interval=bad)


# --- Seeded behaviour on small worlds ---------------------------------------------------------

def _reward(world, agent, steps, seed):
    state = world.reset(seed=seed)
    reached = 0
    for _ in range(steps):
        state = world.step(agent.step(state))
        reached += world.info["reached"]
    return reached


def test_default_agent_beats_q_learning_on_a_grid_with_distractor_bits():
    seed = 3
    world = worlds.GridWorld(4, 4, distractors=4, seed=seed)
    default = _reward(world, bc.Agent.for_world(world, seed=seed), 3000, seed)
    world = worlds.GridWorld(4, 4, distractors=4, seed=seed)
    q = _reward(world, QLearningAgent(world.n_bits, world.command_mask, world.goal_mask(), seed=seed), 3000, seed)
    assert default > 1.5 * q, (default, q)


def test_default_agent_reaches_a_never_rewarded_cell_sooner_than_random():
    from becca_cpp.baselines import RandomAgent

    def first_reach(agent, world, goal_mask):
        state = world.reset(seed=5)
        if hasattr(agent, "goal"):
            agent.goal = goal_mask
            agent.reset()
        goal = bc.Goal([goal_mask])
        for t in range(1, 3001):
            state = world.step(agent.step(state))
            if goal.satisfied(state):
                return t
        return 3001

    world = worlds.Corridor(20, seed=5)
    agent = bc.Agent.for_world(world, seed=5)
    _reward(world, agent, 3000, 5)
    novel = world.cell_mask(0, 13)
    learned = first_reach(agent, world, novel)
    random = first_reach(RandomAgent(world.command_mask, seed=5), worlds.Corridor(20, seed=5), novel)
    assert learned * 2 <= random, (learned, random)


def test_default_agent_chains_its_way_to_a_never_rewarded_cell():
    """After 3,000 steps toward the corridor's far end, a cell 13 moves from the start that was
    never a goal: the default agent (recording, chains) plans a chain of recorded windows to it
    and walks there in the shortest number of moves, at least 5x sooner than random, on each
    of three seeds."""
    from becca_cpp.baselines import RandomAgent

    for seed in (5, 6, 7):
        world = worlds.Corridor(20, seed=seed)
        agent = bc.Agent.for_world(world, seed=seed)
        _reward(world, agent, 3000, seed)
        novel = world.cell_mask(0, 13)
        state = world.reset(seed=seed)
        agent.goal = novel
        agent.reset()
        chains_before, chain_steps = agent.planner.chains_started, 0
        goal = bc.Goal([novel])
        for moves in range(1, 3001):
            state = world.step(agent.step(state))
            chain_steps += agent.last_decision == "follow_chain"
            if goal.satisfied(state):
                break
        assert agent.planner.chains_started > chains_before and chain_steps >= 1
        assert moves == 13, moves  # the start is cell 0: the shortest way
        random_world = worlds.Corridor(20, seed=seed)
        state = random_world.reset(seed=seed)
        walker = RandomAgent(random_world.command_mask, seed=seed)
        for random_moves in range(1, 3001):
            state = random_world.step(walker.step(state))
            if goal.satisfied(state):
                break
        assert random_moves >= 5 * moves, (seed, random_moves)
