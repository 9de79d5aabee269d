"""Every field of an agent file is checked on load against the agent it belongs to, so a file
that loads always steps (issue 38; docs/file-formats.md, "What loading checks").

Each test forges one field of a real agent's file (the checksum recomputed) and expects a
ValueError naming the field, where the field used to load and then fail at a later step, or
load with a pybind11 cast error.
"""

import numpy as np
import pytest

import agent_file_mutations as mutations
import becca_cpp as bc
from becca_cpp import _agent_file


def forged(name, change):
    """The agent file ``name`` of the mutation suite's base files, with ``change(state dict)``
    applied to its (tagged) description's state."""
    description, engine = _agent_file.unpack(mutations.base_files()[name])
    change(description["state"]["__dict__"])
    return _agent_file.pack(description, engine)


def planner(state):
    return state["parts"]["__dict__"]["planner"]["__dict__"]


def narrowing(state):
    return state["parts"]["__dict__"]["learned_projection"]["__dict__"]["narrowing"]["__dict__"]


def test_the_base_files_load_and_step():
    for name, data in mutations.base_files().items():
        assert mutations.check(data, name.split("_")[0]) == "ran"


def test_a_sub_goal_of_the_wrong_width_is_refused_on_load():
    # Was: it loaded, then every step raised "goal has 29-bit masks but states have 30 bits".
    def narrower(state):
        subgoal = planner(state)["subgoal"]["__array__"]
        assert subgoal["shape"] == [1, 30]
        subgoal["shape"] = [1, 29]

    with pytest.raises(ValueError, match="subgoal"):
        bc.Agent.from_bytes(forged("grid_auto", narrower))


@pytest.mark.parametrize("field,value", [("steps", -10 ** 7), ("steps", -1), ("follow_steps", -10 ** 9),
                                         ("skip_searches", -5), ("chain_final_steps", -3),
                                         ("next_search", 2 ** 70), ("replans", 1.5), ("junctions_reached", "3"),
                                         ("chains_started", True), ("empty_searches", None)])
def test_a_planner_counter_out_of_range_or_not_an_int_is_refused_naming_it(field, value):
    # Was: steps = -10**7 loaded, and at step 17 the exploration schedule raised OverflowError.
    def change(state):
        planner(state)[field] = value

    with pytest.raises(ValueError, match=field):
        bc.Agent.from_bytes(forged("grid_paper", change))


@pytest.mark.parametrize("field,value", [("chain_rest", [2 ** 64]), ("chain_rest", [-1]), ("chain_rest", [0.5]),
                                         ("chain_rest", [1, 2, 3, 4, 5, 6, 7, 8]), ("last_plan_id", 2 ** 70),
                                         ("last_plan_id", -2), ("last_decision", "bogus"), ("last_decision", 3)])
def test_a_planner_id_or_decision_that_cannot_be_is_refused_naming_it(field, value):
    def change(state):
        planner(state)[field] = value

    with pytest.raises(ValueError, match=field):
        bc.Agent.from_bytes(forged("grid_auto", change))


@pytest.mark.parametrize("field,value", [("follow_steps", 17), ("skip_searches", 17), ("next_search", 10 ** 6)])
def test_a_planner_counter_beyond_what_its_rule_can_set_is_refused(field, value):
    # follow_steps: a plan's steps (at most 16); skip_searches: at most chain_backoff (16 in the
    # default preset); next_search: at most chain_interval steps ahead of the clock.
    def change(state):
        planner(state)[field] = value

    with pytest.raises(ValueError, match=field):
        bc.Agent.from_bytes(forged("grid_auto", change))


def test_a_chain_whose_final_steps_do_not_fit_its_last_sequence_is_refused():
    # The last sequence of the chain is stored; the engine would refuse to follow it with 0
    # steps (or more steps than it has) when the chain gets there.
    for steps in (0, mutations.bc.MAX_SEQUENCE_LENGTH):
        def change(state, steps=steps):
            assert planner(state)["chain_rest"]
            planner(state)["chain_final_steps"] = steps

        with pytest.raises(ValueError, match="chain_final_steps"):
            bc.Agent.from_bytes(forged("grid_auto", change))


def test_a_huge_narrowing_plan_id_is_a_value_error_not_a_cast_error():
    # Was: RuntimeError "Unable to cast Python instance of type <class 'int'> to C++ type '?'".
    n_bits = bc.ArmWorld(seed=0).n_bits
    for plan in (2 ** 63, 2 ** 64, -1):
        def change(state, plan=plan):
            narrowing(state)["followed"] = {"__dict__": {
                "plan": plan, "weight": 1.0,
                "state": _agent_file.encode(np.zeros((n_bits + 7) // 8, dtype=np.uint8), "state", None)}}

        with pytest.raises(ValueError, match="followed"):
            bc.Agent.from_bytes(forged("arm_auto", change))


@pytest.mark.parametrize("value", [0.5, 1e30, "7", None, True])
def test_a_float_or_string_inside_an_int_array_is_refused(value):
    # Was: 0.5 in an int64 array became 0 without a word; "7" became 7.
    def change(state):
        plans = narrowing(state)["plans"]["__array__"]
        assert plans["dtype"] == "<i8"
        plans["data"][0] = value

    with pytest.raises(ValueError, match="not an int"):
        bc.Agent.from_bytes(forged("grid_auto", change))


def test_an_uint64_array_holding_a_negative_or_too_large_number_is_refused():
    def change(state):
        counts = state["parts"]["__dict__"]["bit_statistics"]["__dict__"]["counts"]["__array__"]
        assert counts["dtype"] == "<u8"
        counts["data"][0] = 2 ** 64

    with pytest.raises(ValueError, match="not an int from 0 to"):
        bc.Agent.from_bytes(forged("grid_auto", change))


def test_an_array_whose_shape_is_not_ints_is_refused():
    def change(state):
        state["goal"]["__array__"]["shape"] = [1, 30.0]

    with pytest.raises(ValueError, match="shape"):
        bc.Agent.from_bytes(forged("grid_auto", change))


@pytest.mark.parametrize("field,value", [("steps", -1), ("steps", 2 ** 63), ("projections_added", 1.0),
                                         ("last_event", "bogus"), ("preset", "fastest"), ("parts", [])])
def test_an_agent_field_out_of_range_or_of_the_wrong_kind_is_refused_naming_it(field, value):
    def change(state):
        state[field] = value

    with pytest.raises(ValueError, match=field):
        bc.Agent.from_bytes(forged("corridor_auto", change))


def test_counters_at_the_limit_are_refused_so_that_what_loads_saves_and_loads_again():
    # A count of 2**63 - 1 loaded, grew with the next step, and the agent's own file was then
    # refused. Counters are bounded at 2**62 (2**62 steps of headroom).
    def change(state):
        state["parts"]["__dict__"]["bit_statistics"]["__dict__"]["states"] = 2 ** 63 - 1

    with pytest.raises(ValueError, match="bit_statistics: 'states'"):
        bc.Agent.from_bytes(forged("grid_auto", change))


def test_a_part_whose_state_is_of_the_wrong_kind_is_refused_naming_the_part():
    def change(state):
        state["parts"]["__dict__"]["goal_replay"] = 7

    with pytest.raises(ValueError, match="goal_replay"):
        bc.Agent.from_bytes(forged("grid_auto", change))


@pytest.mark.parametrize("plan", [2 ** 63, 2 ** 64, -1, 1.5, "3", True])
def test_plan_narrowing_refuses_a_followed_plan_that_is_no_int64_id_with_a_value_error(plan):
    # bc.PlanNarrowing.set_state called directly (not through an agent file): was a pybind11
    # cast error (RuntimeError) for an int beyond int64, a float or a str.
    narrowing = bc.PlanNarrowing(8, 2)
    with pytest.raises(ValueError, match="followed plan needs an id"):
        narrowing.set_state(np.zeros(0, np.int64), np.zeros(0, np.int64), np.zeros((0, 8), bool), plan, 1.0,
                            np.zeros(8, bool), 0)


def test_plan_narrowing_still_takes_a_numpy_int_as_the_followed_plan():
    narrowing = bc.PlanNarrowing(8, 2)
    narrowing.set_state(np.zeros(0, np.int64), np.zeros(0, np.int64), np.zeros((0, 8), bool), np.int64(5), 1.0,
                        np.zeros(8, bool), 0)
    assert narrowing.get_state()["followed"]["plan"] == 5
