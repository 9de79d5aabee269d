"""The S-Learning rules (paper II.B; exact form in docs/algorithm.md), one behaviour per test.

States are small (8 bits) and written as the set of their on bits, so each test reads as the
story it checks: what was observed, which plan was followed, what the library holds after.
"""

import numpy as np

import becca_cpp as bc

N = 8
GOAL_BIT = 7


def s(*on):
    state = np.zeros(N, dtype=bool)
    state[list(on)] = True
    return state


def rows(*states):
    return np.stack(states)


GOAL = bc.Goal([s(GOAL_BIT)])


def observe_all(eng, states, goal=GOAL):
    return [eng.observe(state, goal) for state in states]


# ---------------------------------------------------------------------------------------------
# Storing: the goal reached without a plan
# ---------------------------------------------------------------------------------------------


def test_no_goal_and_no_plan_is_event_none_and_stores_nothing():
    eng = bc.Engine(N)
    assert observe_all(eng, [s(0), s(1), s(2)]) == ["none", "none", "none"]
    assert len(eng.library) == 0


def test_goal_reached_without_plan_stores_the_history():
    eng = bc.Engine(N)
    assert observe_all(eng, [s(0), s(1), s(GOAL_BIT)]) == ["none", "none", "stored"]
    (sid,) = eng.library.ids()
    np.testing.assert_array_equal(eng.library.sequence(sid), rows(s(0), s(1), s(GOAL_BIT)))
    assert eng.library.weight(sid) == 1.0


def test_stored_sequence_is_the_last_max_length_states():
    eng = bc.Engine(N, max_length=3)
    observe_all(eng, [s(0), s(1), s(2), s(3), s(GOAL_BIT)])
    np.testing.assert_array_equal(eng.library.sequence(0), rows(s(2), s(3), s(GOAL_BIT)))


def test_goal_on_the_first_observation_stores_nothing():
    eng = bc.Engine(N)
    assert eng.observe(s(GOAL_BIT), GOAL) == "none"
    assert len(eng.library) == 0


def test_goal_reached_after_reset_history_needs_two_new_states():
    eng = bc.Engine(N)
    eng.observe(s(0), GOAL)
    eng.reset_history()
    assert eng.observe(s(GOAL_BIT), GOAL) == "none"
    assert eng.observe(s(GOAL_BIT, 1), GOAL) == "stored"
    np.testing.assert_array_equal(eng.library.sequence(0), rows(s(GOAL_BIT), s(GOAL_BIT, 1)))


def test_goal_with_several_masks_is_reached_by_any_of_them():
    eng = bc.Engine(N)
    goal = bc.Goal([s(5, 6), s(GOAL_BIT)])
    assert observe_all(eng, [s(0), s(5), s(5, 6)], goal) == ["none", "none", "stored"]


def test_repeated_experience_reinforces_instead_of_duplicating():
    eng = bc.Engine(N)
    observe_all(eng, [s(0), s(GOAL_BIT)])
    eng.reset_history()
    observe_all(eng, [s(0), s(GOAL_BIT)])
    assert len(eng.library) == 1
    assert eng.library.weight(0) == 2.0


# ---------------------------------------------------------------------------------------------
# Prediction: matching and plans
# ---------------------------------------------------------------------------------------------


def test_matching_tests_first_element_is_a_subset_of_the_state():
    lib = bc.SequenceLibrary(N)
    lib.add([s(0, 1), s(2)])  # id 0: needs bits 0 and 1
    lib.add([s(0), s(2)])  # id 1: needs bit 0
    lib.add([s(), s(2)])  # id 2: empty first element matches every state
    lib.add([s(3), s(2)])  # id 3
    assert lib.matching(s(0, 1, 4)).tolist() == [0, 1, 2]
    assert lib.matching(s(0)).tolist() == [1, 2]
    assert lib.matching(s()).tolist() == [2]


def test_plan_steps_to_goal_is_the_first_goal_element_after_the_start():
    lib = bc.SequenceLibrary(N)
    lib.add([s(0), s(1), s(GOAL_BIT), s(GOAL_BIT, 2)])
    (plan,) = lib.plans(s(0), GOAL)
    assert plan.steps_to_goal == 2


def test_goal_in_the_first_element_alone_is_not_a_plan():
    lib = bc.SequenceLibrary(N)
    lib.add([s(0, GOAL_BIT), s(1)])
    assert lib.plans(s(0, GOAL_BIT), GOAL) == []


def test_include_failures_reports_sequences_predicting_no_goal_over_their_horizon():
    lib = bc.SequenceLibrary(N)
    lib.add([s(0), s(1), s(2), s(3)])
    lib.add([s(0), s(GOAL_BIT)])
    plans = lib.plans(s(0), GOAL, include_failures=True)
    assert [(p.id, p.reaches_goal, p.steps_to_goal) for p in plans] == [(0, False, 3), (1, True, 1)]


def test_plans_only_from_matching_sequences():
    lib = bc.SequenceLibrary(N)
    lib.add([s(3), s(GOAL_BIT)])
    assert lib.plans(s(0), GOAL, include_failures=True) == []


# ---------------------------------------------------------------------------------------------
# Following a plan: success
# ---------------------------------------------------------------------------------------------


def follow_first_plan(eng, goal=GOAL):
    (plan,) = eng.plans(goal)
    eng.follow(plan)
    return plan


def test_following_counts_a_use():
    eng = bc.Engine(N)
    sid = eng.library.add([s(0), s(1), s(GOAL_BIT)])
    eng.observe(s(0), GOAL)
    follow_first_plan(eng)
    assert eng.library.info(sid).uses == 1


def test_before_the_expected_step_the_event_is_following():
    eng = bc.Engine(N)
    eng.library.add([s(0), s(1), s(GOAL_BIT)])
    eng.observe(s(0), GOAL)
    follow_first_plan(eng)
    assert eng.observe(s(1), GOAL) == "following"
    assert eng.steps_followed == 1


def test_success_reinforces_the_followed_sequence():
    eng = bc.Engine(N)
    sid = eng.library.add([s(0), s(1), s(GOAL_BIT)])
    eng.observe(s(0), GOAL)
    follow_first_plan(eng)
    assert observe_all(eng, [s(1), s(GOAL_BIT)]) == ["following", "success"]
    info = eng.library.info(sid)
    assert (info.weight, info.successes, info.failures, info.uses) == (2.0, 1, 0, 1)
    assert eng.following is None


def test_success_adds_the_intersection_of_plan_and_observation():
    eng = bc.Engine(N)
    eng.library.add([s(0, 1), s(2, 3), s(GOAL_BIT, 4)])
    eng.observe(s(0, 1, 5), GOAL)
    follow_first_plan(eng)
    observe_all(eng, [s(2, 6), s(GOAL_BIT, 6)])
    assert eng.library.ids().tolist() == [0, 1]
    np.testing.assert_array_equal(eng.library.sequence(1), rows(s(0, 1), s(2), s(GOAL_BIT)))
    assert eng.library.weight(1) == 1.0


def test_success_matching_the_plan_exactly_adds_nothing():
    eng = bc.Engine(N)
    eng.library.add([s(0), s(1), s(GOAL_BIT)])
    eng.observe(s(0), GOAL)
    follow_first_plan(eng)
    observe_all(eng, [s(1), s(GOAL_BIT)])
    assert len(eng.library) == 1


def test_success_with_extra_bits_but_same_intersection_adds_nothing():
    eng = bc.Engine(N)
    eng.library.add([s(0), s(1), s(GOAL_BIT)])
    eng.observe(s(0, 5), GOAL)
    follow_first_plan(eng)
    observe_all(eng, [s(1, 5), s(GOAL_BIT, 5)])
    assert len(eng.library) == 1


def test_intersection_equal_to_another_sequence_reinforces_that_one():
    eng = bc.Engine(N)
    eng.library.add([s(0, 1), s(2, 3), s(GOAL_BIT)])
    other = eng.library.add([s(0, 1), s(2), s(GOAL_BIT)])
    eng.observe(s(0, 1), GOAL)
    (plan, _) = eng.plans(GOAL)
    eng.follow(plan)
    observe_all(eng, [s(2), s(GOAL_BIT)])
    assert len(eng.library) == 2
    assert eng.library.weight(other) == 2.0


def test_intersection_with_empty_first_element_is_not_added():
    # The first element is the start state test of the new sequence; an empty one would match
    # every state, so it carries no information and is not stored.
    eng = bc.Engine(N)
    lib = eng.library
    lib.add([s(), s(1), s(GOAL_BIT)])
    eng.observe(s(0), GOAL)
    follow_first_plan(eng)
    assert observe_all(eng, [s(2), s(GOAL_BIT)]) == ["following", "success"]
    assert len(lib) == 1


def test_early_success_counts_as_success():
    eng = bc.Engine(N)
    sid = eng.library.add([s(0), s(1), s(2), s(GOAL_BIT)])
    eng.observe(s(0), GOAL)
    plan = follow_first_plan(eng)
    assert plan.steps_to_goal == 3
    assert eng.observe(s(GOAL_BIT), GOAL) == "success"
    assert eng.library.info(sid).successes == 1


def test_early_success_intersection_is_as_long_as_the_steps_taken():
    eng = bc.Engine(N)
    eng.library.add([s(0, 3), s(1, 3), s(2), s(GOAL_BIT)])  # expects the goal after 3 steps
    eng.observe(s(0, 3), GOAL)
    follow_first_plan(eng)
    assert eng.observe(s(3, GOAL_BIT), GOAL) == "success"
    new = eng.library.ids()[-1]
    np.testing.assert_array_equal(eng.library.sequence(new), rows(s(0, 3), s(3)))


def test_success_on_the_expected_step():
    eng = bc.Engine(N)
    eng.library.add([s(0), s(1), s(GOAL_BIT)])
    eng.observe(s(0), GOAL)
    follow_first_plan(eng)
    assert observe_all(eng, [s(4), s(GOAL_BIT)]) == ["following", "success"]


def test_success_of_a_plan_removed_meanwhile_still_adds_the_intersection():
    eng = bc.Engine(N)
    sid = eng.library.add([s(0, 1), s(GOAL_BIT, 2)])
    eng.observe(s(0, 1), GOAL)
    follow_first_plan(eng)
    eng.library.remove(sid)
    assert eng.observe(s(GOAL_BIT), GOAL) == "success"
    (new,) = eng.library.ids()
    np.testing.assert_array_equal(eng.library.sequence(new), rows(s(0, 1), s(GOAL_BIT)))


def test_success_uses_the_goal_given_at_observe_time():
    eng = bc.Engine(N)
    eng.library.add([s(0), s(1), s(GOAL_BIT)])
    eng.observe(s(0), GOAL)
    follow_first_plan(eng)
    assert eng.observe(s(1), bc.Goal([s(1)])) == "success"


def test_after_success_reaching_the_goal_again_stores_history():
    eng = bc.Engine(N)
    eng.library.add([s(0), s(GOAL_BIT)])
    eng.observe(s(0), GOAL)
    follow_first_plan(eng)
    assert eng.observe(s(GOAL_BIT), GOAL) == "success"
    assert eng.observe(s(GOAL_BIT, 1), GOAL) == "stored"


# ---------------------------------------------------------------------------------------------
# Following a plan: failure
# ---------------------------------------------------------------------------------------------


def test_failure_weakens_the_followed_sequence():
    eng = bc.Engine(N)
    sid = eng.library.add([s(0), s(1), s(GOAL_BIT)])
    eng.observe(s(0), GOAL)
    follow_first_plan(eng)
    assert observe_all(eng, [s(1), s(2)]) == ["following", "failure"]
    info = eng.library.info(sid)
    assert (info.weight, info.failures, info.successes) == (0.5, 1, 0)
    assert eng.following is None


def test_failure_stores_the_observed_sequence():
    eng = bc.Engine(N)
    eng.library.add([s(0), s(1), s(GOAL_BIT)])
    eng.observe(s(0, 4), GOAL)
    follow_first_plan(eng)
    observe_all(eng, [s(1), s(2)])
    np.testing.assert_array_equal(eng.library.sequence(1), rows(s(0, 4), s(1), s(2)))


def test_failure_is_predicted_next_time():
    eng = bc.Engine(N)
    eng.library.add([s(0), s(1), s(GOAL_BIT)])
    eng.observe(s(0), GOAL)
    follow_first_plan(eng)
    observe_all(eng, [s(1), s(2)])
    eng.observe(s(0), GOAL)
    plans = eng.plans(GOAL, include_failures=True)
    assert [(p.id, p.reaches_goal) for p in plans] == [(0, True), (1, False)]


def test_sequence_dropped_on_its_third_failure_with_default_parameters():
    eng = bc.Engine(N)
    sid = eng.library.add([s(0), s(GOAL_BIT)])
    for failure in range(3):
        assert sid in eng.library
        eng.observe(s(0), GOAL)
        eng.follow(sid, 1)
        assert eng.observe(s(2), GOAL) == "failure"
    assert sid not in eng.library


def test_weaken_removes_below_drop_threshold_and_reports_it():
    lib = bc.SequenceLibrary(N, weaken_factor=0.5, drop_threshold=0.2)
    sid = lib.add([s(0), s(1)])
    assert [lib.weaken(sid) for _ in range(3)] == [True, True, False]
    assert sid not in lib


def test_weaken_keeps_a_sequence_exactly_at_the_drop_threshold():
    lib = bc.SequenceLibrary(N, weaken_factor=0.5, drop_threshold=0.5)
    sid = lib.add([s(0), s(1)])
    assert lib.weaken(sid) is True
    assert lib.weight(sid) == 0.5


def test_drop_threshold_zero_never_drops():
    lib = bc.SequenceLibrary(N, drop_threshold=0.0)
    sid = lib.add([s(0), s(1)])
    for _ in range(50):
        assert lib.weaken(sid) is True
    assert lib.info(sid).failures == 50


def test_reinforcement_delays_dropping():
    lib = bc.SequenceLibrary(N)
    sid = lib.add([s(0), s(1)])
    lib.reinforce(sid)  # 2.0
    assert [lib.weaken(sid) for _ in range(4)] == [True, True, True, False]  # 1, .5, .25, .125


def test_failure_of_a_removed_plan_still_stores_the_observed_sequence():
    eng = bc.Engine(N)
    sid = eng.library.add([s(0), s(GOAL_BIT)])
    eng.observe(s(0), GOAL)
    follow_first_plan(eng)
    eng.library.remove(sid)
    assert eng.observe(s(3), GOAL) == "failure"
    (new,) = eng.library.ids()
    np.testing.assert_array_equal(eng.library.sequence(new), rows(s(0), s(3)))


def test_failure_deadline_is_the_steps_given_to_follow():
    eng = bc.Engine(N)
    sid = eng.library.add([s(0), s(1), s(2), s(GOAL_BIT)])
    eng.observe(s(0), GOAL)
    eng.follow(sid, 1)  # the caller's own deadline, tighter than the sequence's 3
    assert eng.observe(s(1), GOAL) == "failure"


# ---------------------------------------------------------------------------------------------
# The library's own rules: duplicates, capacity, ids
# ---------------------------------------------------------------------------------------------


def test_duplicate_add_reinforces_and_returns_the_same_id():
    lib = bc.SequenceLibrary(N, reinforce_amount=0.25)
    sid = lib.add([s(0), s(1)])
    assert lib.add([s(0), s(1)]) == sid
    assert len(lib) == 1
    assert lib.weight(sid) == 1.25
    assert lib.info(sid).successes == 0  # a repeat sighting is not a confirmed prediction


def test_add_differing_in_one_element_is_a_new_sequence():
    lib = bc.SequenceLibrary(N)
    a = lib.add([s(0), s(1), s(2)])
    b = lib.add([s(0), s(1), s(3)])
    c = lib.add([s(0), s(1)])  # a prefix is not a duplicate
    assert len({a, b, c}) == 3
    assert [lib.weight(i) for i in (a, b, c)] == [1.0, 1.0, 1.0]


def test_reinforce_adds_reinforce_amount_and_counts_a_success():
    lib = bc.SequenceLibrary(N, reinforce_amount=0.5)
    sid = lib.add([s(0), s(1)])
    lib.reinforce(sid)
    assert lib.weight(sid) == 1.5
    assert lib.info(sid).successes == 1


def test_initial_weight_and_weaken_factor_are_used():
    lib = bc.SequenceLibrary(N, initial_weight=3.0, weaken_factor=0.25)
    sid = lib.add([s(0), s(1)])
    assert lib.weight(sid) == 3.0
    lib.weaken(sid)
    assert lib.weight(sid) == 0.75


def test_capacity_evicts_the_weakest_sequence():
    lib = bc.SequenceLibrary(N, capacity=3)
    a = lib.add([s(0), s(1)])
    b = lib.add([s(0), s(2)])
    c = lib.add([s(0), s(3)])
    lib.reinforce(a)
    lib.weaken(c)
    d = lib.add([s(0), s(4)])
    assert lib.ids().tolist() == [a, b, d]


def test_capacity_tie_evicts_the_lowest_id():
    lib = bc.SequenceLibrary(N, capacity=2)
    a = lib.add([s(0), s(1)])
    b = lib.add([s(0), s(2)])
    c = lib.add([s(0), s(3)])
    assert a not in lib
    assert lib.ids().tolist() == [b, c]


def test_duplicate_add_into_a_full_library_evicts_nothing():
    lib = bc.SequenceLibrary(N, capacity=2)
    a = lib.add([s(0), s(1)])
    b = lib.add([s(0), s(2)])
    assert lib.add([s(0), s(1)]) == a
    assert lib.ids().tolist() == [a, b]


def test_capacity_zero_is_unlimited():
    lib = bc.SequenceLibrary(N, capacity=0)
    for i in range(300):
        lib.add([s(i % N), s((i // N) % N), s((i // 64) % N)])
    assert len(lib) == 300


def test_ids_are_never_reused():
    lib = bc.SequenceLibrary(N)
    a = lib.add([s(0), s(1)])
    b = lib.add([s(0), s(2)])
    lib.remove(b)
    lib.remove(a)
    assert lib.add([s(0), s(1)]) == 2
    lib.clear()
    assert lib.add([s(0), s(1)]) == 3


# ---------------------------------------------------------------------------------------------
# Abandoning a plan
# ---------------------------------------------------------------------------------------------


def test_following_another_plan_abandons_the_first_unscored():
    eng = bc.Engine(N)
    first = eng.library.add([s(0), s(GOAL_BIT)])
    second = eng.library.add([s(0), s(1), s(GOAL_BIT)])
    eng.observe(s(0), GOAL)
    eng.follow(first, 1)
    eng.follow(second, 2)
    assert eng.following == second
    assert eng.observe(s(1), GOAL) == "following"  # first would have failed here
    assert observe_all(eng, [s(GOAL_BIT)]) == ["success"]
    a, b = eng.library.info(first), eng.library.info(second)
    assert (a.weight, a.successes, a.failures, a.uses) == (1.0, 0, 0, 1)
    assert (b.weight, b.successes, b.failures, b.uses) == (2.0, 1, 0, 1)


def test_cancelled_plan_is_not_scored():
    eng = bc.Engine(N)
    sid = eng.library.add([s(0), s(GOAL_BIT)])
    eng.observe(s(0), GOAL)
    follow_first_plan(eng)
    eng.cancel()
    assert eng.observe(s(3), GOAL) == "none"
    info = eng.library.info(sid)
    assert (info.weight, info.successes, info.failures) == (1.0, 0, 0)


def test_goal_after_cancel_is_stored_not_a_success():
    eng = bc.Engine(N)
    sid = eng.library.add([s(0), s(GOAL_BIT)])
    eng.observe(s(0), GOAL)
    follow_first_plan(eng)
    eng.cancel()
    assert eng.observe(s(GOAL_BIT, 1), GOAL) == "stored"
    assert eng.library.info(sid).successes == 0


def test_reset_history_abandons_the_plan_and_keeps_the_library():
    eng = bc.Engine(N)
    sid = eng.library.add([s(0), s(GOAL_BIT)])
    eng.observe(s(0), GOAL)
    follow_first_plan(eng)
    eng.reset_history()
    assert eng.following is None
    assert sid in eng.library
    assert eng.observe(s(3), GOAL) == "none"
    assert eng.library.info(sid).failures == 0


def test_history_keeps_states_observed_while_following():
    eng = bc.Engine(N, max_length=4)
    eng.library.add([s(0), s(1), s(GOAL_BIT)])
    observe_all(eng, [s(5), s(0)])
    follow_first_plan(eng)
    observe_all(eng, [s(1), s(2)])  # failure
    np.testing.assert_array_equal(eng.history(), rows(s(5), s(0), s(1), s(2)))
