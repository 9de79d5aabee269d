"""The Python API of the S-Learning Engine: Goal, SequenceLibrary, Engine, Plan.

Every name of the engine's Python API (README, docs/algorithm.md), every state width
class the module carries, and every way a caller can pass something wrong. Wrong input must
raise a Python exception a user can act on (ValueError, or KeyError for an unknown id) and must
leave the object unchanged; it must never crash the interpreter.
"""

import math

import numpy as np
import pytest

import becca_cpp as bc

PARAM_NAMES = ("max_length", "initial_weight", "reinforce_amount", "weaken_factor",
               "drop_threshold", "capacity")
DEFAULTS = {"max_length": 5, "initial_weight": 1.0, "reinforce_amount": 1.0,
            "weaken_factor": 0.5, "drop_threshold": 0.2, "capacity": 0}
EVENTS = {"none", "stored", "following", "success", "failure"}
WORKING_WIDTHS = [1, 64, 65, 246, 256, 257, 1024]


def bits(n_bits, *on):
    state = np.zeros(n_bits, dtype=bool)
    state[list(on)] = True
    return state


def goal_on(n_bits, *on):
    return bc.Goal([bits(n_bits, *on)])


# ---------------------------------------------------------------------------------------------
# Names of the contract
# ---------------------------------------------------------------------------------------------


@pytest.mark.parametrize("name", ["Goal", "SequenceLibrary", "Engine", "Plan", "SequenceInfo"])
def test_package_exports_engine_names(name):
    assert hasattr(bc, name)


def test_library_has_contract_methods():
    lib = bc.SequenceLibrary(8)
    for name in ("add", "ids", "sequence", "weight", "info", "matching", "plans", "plan_table",
                 "reinforce", "weaken", "remove", "clear", "save", "load", "n_bits",
                 "max_length", "params"):
        assert hasattr(lib, name), name
    assert callable(bc.SequenceLibrary.load)


def test_engine_has_contract_methods():
    eng = bc.Engine(8)
    for name in ("observe", "plans", "plan_table", "follow", "cancel", "following",
                 "steps_followed", "history", "reset_history", "library", "save", "load"):
        assert hasattr(eng, name), name
    assert callable(bc.Engine.load)


def test_library_defaults_are_the_documented_ones():
    lib = bc.SequenceLibrary(8)
    assert lib.n_bits == 8
    assert lib.max_length == 5
    for name, value in DEFAULTS.items():
        assert lib.params[name] == value, name


def test_library_params_report_what_was_given():
    given = {"max_length": 7, "initial_weight": 2.0, "reinforce_amount": 0.5,
             "weaken_factor": 0.25, "drop_threshold": 0.1, "capacity": 11}
    lib = bc.SequenceLibrary(8, **given)
    assert lib.max_length == 7
    for name, value in given.items():
        assert lib.params[name] == value, name


def test_engine_takes_the_same_params_and_shares_them_with_its_library():
    eng = bc.Engine(8, max_length=3, initial_weight=2.0, capacity=4)
    assert eng.library.n_bits == 8
    assert eng.library.max_length == 3
    assert eng.library.params["initial_weight"] == 2.0
    assert eng.library.params["capacity"] == 4


def test_add_returns_int_ids_counting_from_zero():
    lib = bc.SequenceLibrary(8)
    first = lib.add([bits(8, 0), bits(8, 1)])
    second = lib.add([bits(8, 2), bits(8, 3), bits(8, 4)])
    assert (first, second) == (0, 1)
    assert isinstance(first, int)


def test_add_accepts_a_2d_array():
    lib = bc.SequenceLibrary(8)
    sid = lib.add(np.stack([bits(8, 0), bits(8, 1), bits(8, 2)]))
    np.testing.assert_array_equal(lib.sequence(sid), np.stack([bits(8, 0), bits(8, 1), bits(8, 2)]))


def test_add_accepts_integer_and_float_zero_one_arrays():
    lib = bc.SequenceLibrary(4)
    sid = lib.add([np.array([1, 0, 0, 1], dtype=np.int32), np.array([0.0, 1.0, 0.0, 0.0])])
    np.testing.assert_array_equal(lib.sequence(sid), [[1, 0, 0, 1], [0, 1, 0, 0]])


def test_len_contains_ids():
    lib = bc.SequenceLibrary(8)
    assert len(lib) == 0
    a = lib.add([bits(8, 0), bits(8, 1)])
    b = lib.add([bits(8, 2), bits(8, 3)])
    assert len(lib) == 2
    assert a in lib and b in lib and 99 not in lib
    ids = lib.ids()
    assert isinstance(ids, np.ndarray) and ids.dtype == np.int64
    assert ids.tolist() == [a, b]


def test_sequence_returns_bool_array_of_length_by_n_bits():
    lib = bc.SequenceLibrary(10)
    states = [bits(10, 0, 9), bits(10, 5), bits(10, 1, 2)]
    seq = lib.sequence(lib.add(states))
    assert seq.dtype == np.bool_
    assert seq.shape == (3, 10)
    np.testing.assert_array_equal(seq, np.stack(states))


def test_sequence_is_a_copy_not_a_view_into_the_library():
    lib = bc.SequenceLibrary(8)
    sid = lib.add([bits(8, 0), bits(8, 1)])
    seq = lib.sequence(sid)
    seq[:] = True
    np.testing.assert_array_equal(lib.sequence(sid), np.stack([bits(8, 0), bits(8, 1)]))


def test_info_fields():
    lib = bc.SequenceLibrary(8)
    sid = lib.add([bits(8, 0), bits(8, 1), bits(8, 2)])
    info = lib.info(sid)
    assert (info.id, info.length, info.weight, info.uses, info.successes, info.failures) == (
        sid, 3, 1.0, 0, 0, 0)
    assert lib.weight(sid) == 1.0


def test_matching_returns_int64_ids_ascending():
    lib = bc.SequenceLibrary(8)
    lib.add([bits(8, 0), bits(8, 5)])
    lib.add([bits(8, 3), bits(8, 5)])
    lib.add([bits(8, 0, 1), bits(8, 5)])
    got = lib.matching(bits(8, 0, 1))
    assert got.dtype == np.int64
    assert got.tolist() == [0, 2]


def test_plan_fields():
    lib = bc.SequenceLibrary(8)
    sid = lib.add([bits(8, 0), bits(8, 1), bits(8, 7)])
    (plan,) = lib.plans(bits(8, 0), goal_on(8, 7))
    assert isinstance(plan, bc.Plan)
    assert (plan.id, plan.steps_to_goal, plan.reaches_goal, plan.weight, plan.length) == (
        sid, 2, True, 1.0, 3)
    assert (plan.uses, plan.successes, plan.failures) == (0, 0, 0)
    assert plan.next_state.dtype == np.bool_
    np.testing.assert_array_equal(plan.next_state, bits(8, 1))


def test_plans_default_excludes_failures_and_include_failures_adds_them():
    lib = bc.SequenceLibrary(8)
    lib.add([bits(8, 0), bits(8, 1), bits(8, 2)])
    assert lib.plans(bits(8, 0), goal_on(8, 7)) == []
    (plan,) = lib.plans(bits(8, 0), goal_on(8, 7), include_failures=True)
    assert plan.reaches_goal is False
    assert plan.steps_to_goal == 2


def test_plan_table_keys_dtypes_and_default_includes_failures():
    lib = bc.SequenceLibrary(8)
    lib.add([bits(8, 0), bits(8, 7)])
    lib.add([bits(8, 0), bits(8, 1), bits(8, 2)])
    table = lib.plan_table(bits(8, 0), goal_on(8, 7))
    assert set(table) == {"id", "steps_to_goal", "reaches_goal", "weight", "length", "uses",
                          "successes", "failures"}
    assert all(isinstance(v, np.ndarray) and v.shape == (2,) for v in table.values())
    assert table["id"].tolist() == [0, 1]
    assert table["reaches_goal"].tolist() == [True, False]
    assert table["steps_to_goal"].tolist() == [1, 2]
    assert table["weight"].dtype == np.float64
    only_goal = lib.plan_table(bits(8, 0), goal_on(8, 7), include_failures=False)
    assert only_goal["id"].tolist() == [0]


def test_plan_table_is_empty_arrays_when_nothing_matches():
    lib = bc.SequenceLibrary(8)
    lib.add([bits(8, 0), bits(8, 7)])
    table = lib.plan_table(bits(8, 3), goal_on(8, 7))
    assert all(len(v) == 0 for v in table.values())


def test_reinforce_weaken_remove_clear():
    lib = bc.SequenceLibrary(8)
    sid = lib.add([bits(8, 0), bits(8, 1)])
    lib.reinforce(sid)
    assert lib.weight(sid) == 2.0
    assert lib.weaken(sid) is True
    assert lib.weight(sid) == 1.0
    lib.remove(sid)
    assert sid not in lib
    lib.add([bits(8, 0), bits(8, 1)])
    lib.clear()
    assert len(lib) == 0


def test_goal_from_list_and_from_2d_array():
    masks = np.stack([bits(6, 0), bits(6, 2, 3)])
    for goal in (bc.Goal(list(masks)), bc.Goal(masks)):
        assert goal.n_bits == 6
        assert goal.masks.dtype == np.bool_
        np.testing.assert_array_equal(goal.masks, masks)


def test_goal_satisfied_when_any_mask_is_a_subset():
    goal = bc.Goal([bits(6, 0), bits(6, 2, 3)])
    assert goal.satisfied(bits(6, 0, 5))
    assert goal.satisfied(bits(6, 2, 3))
    assert not goal.satisfied(bits(6, 2))
    assert not goal.satisfied(bits(6, 1, 4, 5))


def test_engine_observe_returns_event_strings():
    eng = bc.Engine(4)
    goal = goal_on(4, 3)
    events = [eng.observe(bits(4, 0), goal), eng.observe(bits(4, 3), goal)]
    assert events == ["none", "stored"]
    assert set(events) <= EVENTS


def test_engine_history_shape_and_reset():
    eng = bc.Engine(6, max_length=3)
    assert eng.history().shape == (0, 6)
    goal = goal_on(6, 5)
    for i in range(4):
        eng.observe(bits(6, i), goal)
    history = eng.history()
    assert history.dtype == np.bool_
    np.testing.assert_array_equal(history, np.stack([bits(6, 1), bits(6, 2), bits(6, 3)]))
    eng.reset_history()
    assert eng.history().shape == (0, 6)


def test_engine_following_and_steps_followed():
    eng = bc.Engine(6)
    eng.library.add([bits(6, 0), bits(6, 1), bits(6, 5)])
    goal = goal_on(6, 5)
    eng.observe(bits(6, 0), goal)
    assert eng.following is None
    assert eng.steps_followed == 0
    (plan,) = eng.plans(goal)
    eng.follow(plan)
    assert eng.following == plan.id
    assert eng.steps_followed == 0
    assert eng.observe(bits(6, 1), goal) == "following"
    assert eng.steps_followed == 1
    eng.cancel()
    assert eng.following is None


def test_engine_follow_by_id_and_steps():
    eng = bc.Engine(6)
    sid = eng.library.add([bits(6, 0), bits(6, 1), bits(6, 5)])
    eng.observe(bits(6, 0), goal_on(6, 5))
    eng.follow(sid, 2)
    assert eng.following == sid
    assert eng.library.info(sid).uses == 1


def test_engine_plan_table_matches_plans():
    eng = bc.Engine(6)
    eng.library.add([bits(6, 0), bits(6, 5)])
    eng.library.add([bits(6, 0), bits(6, 1)])
    eng.observe(bits(6, 0), goal_on(6, 5))
    table = eng.plan_table(goal_on(6, 5))
    assert table["id"].tolist() == [0, 1]
    assert table["reaches_goal"].tolist() == [True, False]
    assert [p.id for p in eng.plans(goal_on(6, 5))] == [0]


def test_engine_library_is_a_live_view():
    eng = bc.Engine(4)
    lib = eng.library
    goal = goal_on(4, 3)
    eng.observe(bits(4, 0), goal)
    eng.observe(bits(4, 3), goal)
    assert len(lib) == 1
    lib.remove(0)
    assert len(eng.library) == 0


def test_engine_library_outlives_the_engine_reference():
    # The view must keep the engine's library alive; dropping the engine may not dangle it.
    eng = bc.Engine(4)
    eng.library.add([bits(4, 0), bits(4, 1)])
    lib = eng.library
    del eng
    import gc
    gc.collect()
    assert len(lib) == 1
    np.testing.assert_array_equal(lib.sequence(0), np.stack([bits(4, 0), bits(4, 1)]))


# ---------------------------------------------------------------------------------------------
# Widths
# ---------------------------------------------------------------------------------------------


@pytest.mark.parametrize("n_bits", WORKING_WIDTHS)
def test_widths_store_match_and_plan_including_the_top_bit(n_bits):
    lib = bc.SequenceLibrary(n_bits)
    top = n_bits - 1
    first = bits(n_bits, top)
    sid = lib.add([first, bits(n_bits, 0, top)])
    assert lib.n_bits == n_bits
    assert lib.sequence(sid).shape == (2, n_bits)
    np.testing.assert_array_equal(lib.sequence(sid)[1], bits(n_bits, 0, top))
    assert lib.matching(bits(n_bits, top)).tolist() == [sid]
    assert lib.matching(np.zeros(n_bits, dtype=bool)).tolist() == []
    (plan,) = lib.plans(first, goal_on(n_bits, 0))
    assert plan.steps_to_goal == 1
    assert plan.next_state.shape == (n_bits,)


@pytest.mark.parametrize("n_bits", WORKING_WIDTHS)
def test_widths_engine_and_goal(n_bits):
    eng = bc.Engine(n_bits)
    goal = goal_on(n_bits, n_bits - 1)
    assert goal.n_bits == n_bits
    assert goal.masks.shape == (1, n_bits)
    assert eng.observe(np.zeros(n_bits, dtype=bool), goal) == "none"
    assert eng.observe(bits(n_bits, n_bits - 1), goal) == "stored"
    assert eng.history().shape == (2, n_bits)


@pytest.mark.parametrize("n_bits", [1, 64, 65, 246, 256, 257, 1024])
def test_all_ones_state_matches_all_ones_first_element(n_bits):
    # Bits above n_bits never appear: an all-ones first element is a subset of the all-ones
    # state of the same width, and an all-ones intersection stays exactly n_bits wide.
    ones = np.ones(n_bits, dtype=bool)
    eng = bc.Engine(n_bits)
    sid = eng.library.add([ones, ones])
    eng.observe(ones, bc.Goal([ones]))
    assert eng.library.matching(ones).tolist() == [sid]
    assert eng.library.sequence(sid).all()
    assert eng.library.sequence(sid).shape == (2, n_bits)


@pytest.mark.parametrize("n_bits", [0, 1025, -1])
def test_width_out_of_range_raises_value_error_naming_n_bits(n_bits):
    with pytest.raises(ValueError, match="n_bits"):
        bc.SequenceLibrary(n_bits)
    with pytest.raises(ValueError, match="n_bits"):
        bc.Engine(n_bits)


def test_goal_wider_than_1024_raises():
    with pytest.raises(ValueError):
        bc.Goal([np.ones(1025, dtype=bool)])


# ---------------------------------------------------------------------------------------------
# Bad parameters
# ---------------------------------------------------------------------------------------------

BAD_PARAMS = [
    ("max_length", 1), ("max_length", 17), ("max_length", 0),
    ("initial_weight", 0.0), ("initial_weight", -1.0), ("initial_weight", math.nan),
    ("reinforce_amount", -0.1), ("reinforce_amount", math.nan),
    ("weaken_factor", 0.0), ("weaken_factor", 1.0), ("weaken_factor", 1.5),
    ("weaken_factor", math.nan),
    ("drop_threshold", -0.1), ("drop_threshold", 1.0), ("drop_threshold", 2.0),
    ("drop_threshold", math.nan),
]


@pytest.mark.parametrize("name,value", BAD_PARAMS)
def test_bad_parameter_raises_value_error_naming_it(name, value):
    with pytest.raises(ValueError, match=name):
        bc.SequenceLibrary(8, **{name: value})
    with pytest.raises(ValueError, match=name):
        bc.Engine(8, **{name: value})


def test_drop_threshold_must_be_below_initial_weight():
    bc.SequenceLibrary(8, initial_weight=3.0, drop_threshold=2.0)  # fine
    with pytest.raises(ValueError, match="drop_threshold"):
        bc.SequenceLibrary(8, initial_weight=0.5, drop_threshold=0.5)


def test_negative_capacity_raises_value_error_naming_it():
    with pytest.raises(ValueError, match="capacity"):
        bc.SequenceLibrary(8, capacity=-1)


@pytest.mark.parametrize("max_length", [2, 16])
def test_max_length_bounds_are_allowed(max_length):
    lib = bc.SequenceLibrary(4, max_length=max_length)
    sid = lib.add([bits(4, i % 4) for i in range(max_length)])
    assert lib.info(sid).length == max_length


def test_unknown_keyword_is_rejected():
    with pytest.raises(TypeError):
        bc.SequenceLibrary(8, max_lenght=5)


# ---------------------------------------------------------------------------------------------
# Bad states
# ---------------------------------------------------------------------------------------------


def bad_states(n_bits):
    return {
        "too short": np.zeros(n_bits - 1, dtype=bool),
        "too long": np.zeros(n_bits + 1, dtype=bool),
        "2-D": np.zeros((1, n_bits), dtype=bool),
        "0-D": np.array(True),
        "value 2": np.full(n_bits, 2, dtype=np.int64),
        "value -1": np.full(n_bits, -1, dtype=np.int64),
        "value 0.5": np.full(n_bits, 0.5),
        "nan": np.full(n_bits, np.nan),
        "strings": np.array(["1"] * n_bits),
        "objects": np.array([object()] * n_bits, dtype=object),
        "complex": np.ones(n_bits, dtype=complex),
        "not an array": "not a state",
    }


BAD_STATE_KINDS = list(bad_states(8))


@pytest.mark.parametrize("kind", BAD_STATE_KINDS)
def test_matching_with_bad_state_raises_value_error(kind):
    lib = bc.SequenceLibrary(8)
    lib.add([bits(8, 0), bits(8, 1)])
    with pytest.raises(ValueError):
        lib.matching(bad_states(8)[kind])


@pytest.mark.parametrize("kind", BAD_STATE_KINDS)
def test_add_with_bad_element_raises_value_error_and_adds_nothing(kind):
    lib = bc.SequenceLibrary(8)
    with pytest.raises(ValueError):
        lib.add([bits(8, 0), bad_states(8)[kind]])
    assert len(lib) == 0


@pytest.mark.parametrize("kind", BAD_STATE_KINDS)
def test_plans_with_bad_state_raises_value_error(kind):
    lib = bc.SequenceLibrary(8)
    with pytest.raises(ValueError):
        lib.plans(bad_states(8)[kind], goal_on(8, 1))
    with pytest.raises(ValueError):
        lib.plan_table(bad_states(8)[kind], goal_on(8, 1))


@pytest.mark.parametrize("kind", BAD_STATE_KINDS)
def test_observe_with_bad_state_raises_and_leaves_engine_unchanged(kind):
    eng = bc.Engine(8)
    goal = goal_on(8, 7)
    eng.observe(bits(8, 0), goal)
    with pytest.raises(ValueError):
        eng.observe(bad_states(8)[kind], goal)
    np.testing.assert_array_equal(eng.history(), bits(8, 0)[None, :])
    assert len(eng.library) == 0


@pytest.mark.parametrize("kind", BAD_STATE_KINDS)
def test_goal_with_bad_mask_raises_value_error(kind):
    with pytest.raises(ValueError):
        bc.Goal([bits(8, 0), bad_states(8)[kind]])


@pytest.mark.parametrize("kind", BAD_STATE_KINDS)
def test_goal_satisfied_with_bad_state_raises_value_error(kind):
    with pytest.raises(ValueError):
        goal_on(8, 0).satisfied(bad_states(8)[kind])


def test_state_error_message_names_the_expected_length():
    lib = bc.SequenceLibrary(8)
    with pytest.raises(ValueError, match="8"):
        lib.matching(np.zeros(5, dtype=bool))


# ---------------------------------------------------------------------------------------------
# Bad sequences
# ---------------------------------------------------------------------------------------------


@pytest.mark.parametrize("length", [0, 1, 6, 20])
def test_add_with_bad_sequence_length_raises_value_error(length):
    lib = bc.SequenceLibrary(8, max_length=5)
    with pytest.raises(ValueError):
        lib.add([bits(8, 0)] * length)
    assert len(lib) == 0


def test_add_empty_2d_array_raises_value_error():
    with pytest.raises(ValueError):
        bc.SequenceLibrary(8).add(np.zeros((0, 8), dtype=bool))


def test_add_2d_array_of_wrong_width_raises_value_error():
    with pytest.raises(ValueError):
        bc.SequenceLibrary(8).add(np.zeros((3, 7), dtype=bool))


def test_add_3d_array_raises_value_error():
    with pytest.raises(ValueError):
        bc.SequenceLibrary(8).add(np.zeros((2, 2, 8), dtype=bool))


def test_add_non_sequence_raises():
    with pytest.raises((ValueError, TypeError)):
        bc.SequenceLibrary(8).add(42)


def test_failed_add_does_not_consume_an_id():
    lib = bc.SequenceLibrary(8)
    with pytest.raises(ValueError):
        lib.add([bits(8, 0)])
    assert lib.add([bits(8, 0), bits(8, 1)]) == 0


# ---------------------------------------------------------------------------------------------
# Unknown ids
# ---------------------------------------------------------------------------------------------


@pytest.mark.parametrize("method", ["sequence", "weight", "info", "reinforce", "weaken", "remove"])
def test_unknown_id_raises_key_error(method):
    lib = bc.SequenceLibrary(8)
    lib.add([bits(8, 0), bits(8, 1)])
    with pytest.raises(KeyError):
        getattr(lib, method)(7)


@pytest.mark.parametrize("method", ["sequence", "weight", "info", "reinforce", "weaken", "remove"])
def test_removed_id_raises_key_error(method):
    lib = bc.SequenceLibrary(8)
    sid = lib.add([bits(8, 0), bits(8, 1)])
    lib.remove(sid)
    with pytest.raises(KeyError):
        getattr(lib, method)(sid)


def test_follow_unknown_id_raises_key_error():
    eng = bc.Engine(8)
    eng.observe(bits(8, 0), goal_on(8, 7))
    with pytest.raises(KeyError):
        eng.follow(3, 1)
    assert eng.following is None


def test_follow_stale_plan_raises_key_error():
    eng = bc.Engine(8)
    eng.library.add([bits(8, 0), bits(8, 7)])
    eng.observe(bits(8, 0), goal_on(8, 7))
    (plan,) = eng.plans(goal_on(8, 7))
    eng.library.remove(plan.id)
    with pytest.raises(KeyError):
        eng.follow(plan)


# ---------------------------------------------------------------------------------------------
# Bad goals
# ---------------------------------------------------------------------------------------------


def test_goal_without_masks_raises_value_error():
    with pytest.raises(ValueError):
        bc.Goal([])
    with pytest.raises(ValueError):
        bc.Goal(np.zeros((0, 8), dtype=bool))


def test_goal_with_all_zero_mask_raises_value_error():
    with pytest.raises(ValueError):
        bc.Goal([np.zeros(8, dtype=bool)])
    with pytest.raises(ValueError):
        bc.Goal([bits(8, 1), np.zeros(8, dtype=bool)])


def test_goal_with_masks_of_different_lengths_raises_value_error():
    with pytest.raises(ValueError):
        bc.Goal([bits(8, 1), bits(9, 1)])


def test_goal_of_wrong_width_raises_value_error_everywhere():
    lib = bc.SequenceLibrary(8)
    lib.add([bits(8, 0), bits(8, 1)])
    wrong = goal_on(9, 1)
    with pytest.raises(ValueError):
        lib.plans(bits(8, 0), wrong)
    with pytest.raises(ValueError):
        lib.plan_table(bits(8, 0), wrong)
    eng = bc.Engine(8)
    with pytest.raises(ValueError):
        eng.observe(bits(8, 0), wrong)
    assert eng.history().shape == (0, 8)
    eng.observe(bits(8, 0), goal_on(8, 1))
    with pytest.raises(ValueError):
        eng.plans(wrong)
    with pytest.raises(ValueError):
        eng.plan_table(wrong)


def test_goal_of_same_width_class_but_other_n_bits_is_rejected():
    # 8 and 9 bits share the 64-bit word; the width check must use n_bits, not W.
    eng = bc.Engine(9)
    with pytest.raises(ValueError):
        eng.observe(bits(9, 0), goal_on(8, 1))


# ---------------------------------------------------------------------------------------------
# Engine misuse
# ---------------------------------------------------------------------------------------------


def test_plans_before_any_observe_raises():
    eng = bc.Engine(8)
    with pytest.raises((RuntimeError, ValueError)):
        eng.plans(goal_on(8, 1))
    with pytest.raises((RuntimeError, ValueError)):
        eng.plan_table(goal_on(8, 1))


def test_plans_after_reset_history_raises():
    eng = bc.Engine(8)
    eng.observe(bits(8, 0), goal_on(8, 1))
    eng.reset_history()
    with pytest.raises((RuntimeError, ValueError)):
        eng.plans(goal_on(8, 1))


def test_follow_before_any_observe_raises():
    eng = bc.Engine(8)
    sid = eng.library.add([bits(8, 0), bits(8, 1)])
    with pytest.raises((RuntimeError, ValueError)):
        eng.follow(sid, 1)
    assert eng.following is None


def test_follow_of_plan_that_does_not_match_current_state_raises_value_error():
    eng = bc.Engine(8)
    sid = eng.library.add([bits(8, 0, 1), bits(8, 7)])
    eng.observe(bits(8, 0), goal_on(8, 7))  # first element {0,1} is not a subset of {0}
    with pytest.raises(ValueError):
        eng.follow(sid, 1)
    assert eng.following is None
    assert eng.library.info(sid).uses == 0


def test_follow_of_plan_from_an_earlier_state_raises_value_error():
    eng = bc.Engine(8)
    eng.library.add([bits(8, 0), bits(8, 7)])
    goal = goal_on(8, 7)
    eng.observe(bits(8, 0), goal)
    (plan,) = eng.plans(goal)
    eng.observe(bits(8, 3), goal)
    with pytest.raises(ValueError):
        eng.follow(plan)


@pytest.mark.parametrize("steps", [0, 3])
def test_follow_with_steps_outside_the_sequence_raises_value_error(steps):
    eng = bc.Engine(8)
    sid = eng.library.add([bits(8, 0), bits(8, 1), bits(8, 7)])
    eng.observe(bits(8, 0), goal_on(8, 7))
    with pytest.raises(ValueError):
        eng.follow(sid, steps)
    assert eng.following is None


def test_failed_follow_keeps_the_current_expectation():
    eng = bc.Engine(8)
    good = eng.library.add([bits(8, 0), bits(8, 1), bits(8, 7)])
    bad = eng.library.add([bits(8, 5), bits(8, 7)])
    eng.observe(bits(8, 0), goal_on(8, 7))
    eng.follow(good, 2)
    with pytest.raises(ValueError):
        eng.follow(bad, 1)
    assert eng.following == good


def test_cancel_without_a_plan_is_harmless():
    eng = bc.Engine(8)
    eng.cancel()
    assert eng.following is None
