"""Narrowing failed plans in C++ (bc.PlanNarrowing), the engine's last judgement and the bit
statistics' goal intervals (slow bits): docs/algorithm.md, "Narrowing failed plans" and
"Slow bits"."""

import threading

import numpy as np
import pytest

import becca_cpp as bc

N_BITS = 8
COMMANDS = np.array([1, 1, 0, 0, 0, 0, 0, 0], dtype=bool)
GOAL = bc.Goal(np.eye(N_BITS, dtype=bool)[7])


def bits(*on):
    state = np.zeros(N_BITS, dtype=bool)
    state[list(on)] = True
    return state


# --- goal intervals and slow bits -----------------------------------------------------------

def test_goal_intervals_count_the_bits_set_in_any_and_in_every_state():
    stats = bc.BitStatistics(N_BITS)
    stats.observe(bits(1, 2))
    stats.observe(bits(1, 3))
    stats.end_interval()
    stats.end_interval()  # no state since: not an interval
    stats.observe(bits(1))
    stats.end_interval()
    state = stats.get_state()
    assert stats.intervals == 2
    assert state["interval_counts"].tolist() == [0, 2, 1, 1, 0, 0, 0, 0]
    assert state["throughout_counts"].tolist() == [0, 2, 0, 0, 0, 0, 0, 0]
    assert state["interval_states"] == 0 and not state["interval_any"].any()


def test_slow_bits_need_enough_intervals_and_a_share_throughout():
    stats = bc.BitStatistics(N_BITS)
    for i in range(20):
        stats.observe(bits(1, 2, 4))
        stats.observe(bits(1, 3) if i else bits(1, 2))  # bit 2 throughout 1 interval in 20
        stats.end_interval()
    assert np.flatnonzero(stats.slow_bits()).tolist() == [1]
    assert np.flatnonzero(stats.slow_bits(min_intervals=21)).tolist() == []
    assert np.flatnonzero(stats.slow_bits(min_intervals=1, min_share=0.05)).tolist() == [1, 2]
    assert np.flatnonzero(stats.slow_bits(min_intervals=1, min_share=0.0)).tolist() == [1, 2, 3, 4]
    for bad in ({"min_share": 1.5}, {"min_share": float("nan")}, {"min_intervals": -1}):
        with pytest.raises(ValueError):
            stats.slow_bits(**bad)


def test_learn_from_goal_history_ends_the_goal_interval():
    engine, stats = bc.Engine(N_BITS, max_length=4), bc.BitStatistics(N_BITS)
    for state in (bits(2), bits(2, 3), bits(2, 7)):
        stats.observe(state)
        if engine.observe(state, GOAL) == "stored":
            stats.learn_from_goal_history(engine)
    assert stats.intervals == 1  # the three states, the goal state among them
    assert stats.get_state()["throughout_counts"].tolist() == [0, 0, 1, 0, 0, 0, 0, 0]


def test_goal_intervals_round_trip_and_hostile_states_change_nothing():
    stats = bc.BitStatistics(N_BITS)
    for state in (bits(1, 2), bits(1), None, bits(3)):
        if state is None:
            stats.end_interval()
        else:
            stats.observe(state)
    good = stats.get_state()
    copy = bc.BitStatistics(N_BITS)
    copy.set_state(good)
    for key, value in copy.get_state().items():
        np.testing.assert_array_equal(value, good[key])
    old = {k: good[k] for k in ("n_bits", "states", "goal_states", "counts", "goal_counts")}
    fresh = bc.BitStatistics(N_BITS)
    fresh.set_state(old)  # a state written before the intervals were counted: none yet
    assert fresh.intervals == 0 and fresh.states == good["states"]
    over = good["interval_counts"].copy()
    over[1] = good["intervals"] + 1
    above = good["throughout_counts"].copy()
    above[3] = 1  # bit 3 throughout an interval it was never set in
    for bad in ({k: v for k, v in good.items() if k != "interval_all"},      # some of the keys only
                {**good, "interval_counts": over}, {**good, "throughout_counts": above},
                {**good, "interval_any": good["interval_any"].astype(np.uint8)},
                {**good, "interval_all": np.ones(N_BITS, dtype=bool)},      # all but not any
                {**good, "interval_states": 0},                              # bits without a state
                {**good, "interval_any": np.zeros(N_BITS + 1, dtype=bool)},
                {**good, "intervals": -1}):
        with pytest.raises(ValueError, match="BitStatistics|interval"):
            copy.set_state(bad)
        for key, value in copy.get_state().items():
            np.testing.assert_array_equal(value, good[key])


# --- the engine's last judgement ------------------------------------------------------------

def test_engine_last_judgement_names_the_plan_judged_by_the_last_observe():
    engine = bc.Engine(N_BITS, max_length=4)
    plan = engine.library.add(np.array([bits(2), bits(3), bits(7)]))
    assert engine.last_judgement is None
    engine.observe(bits(2), GOAL)
    engine.follow(plan, 2)
    assert engine.observe(bits(3), GOAL) == "following" and engine.last_judgement is None
    assert engine.observe(bits(7), GOAL) == "success" and engine.last_judgement == (plan, True)
    assert engine.observe(bits(2), GOAL) == "none" and engine.last_judgement is None
    engine.follow(plan, 1)
    assert engine.observe(bits(4), GOAL) == "failure" and engine.last_judgement == (plan, False)
    engine.reset_history()
    assert engine.last_judgement is None


# --- bc.PlanNarrowing -----------------------------------------------------------------------

def follow(narrowing, engine, plan, start, reached, statistics=None):
    """Follow ``plan`` from ``start`` as the Agent does; return the engine's event."""
    engine.reset_history()
    engine.observe(start, GOAL)
    engine.follow(plan, 2)
    narrowing.after_step(engine, statistics, follow=plan)
    event = None
    for state in (bits(0, 3), bits(0, 7) if reached else bits(0, 5)):
        event = engine.observe(state, GOAL)
        narrowing.after_step(engine, statistics)
    return event


def setup():
    engine = bc.Engine(N_BITS, max_length=4)
    plan = engine.library.add(np.array([bits(2), bits(0, 3), bits(7)]))
    return bc.PlanNarrowing(N_BITS, 2, COMMANDS), engine, plan


def test_plan_narrowing_adds_the_narrowed_copy_at_the_weight_when_followed():
    narrowing, engine, plan = setup()
    for start in (bits(1, 2, 4), bits(2, 4, 6)):  # common: 2 and 4 (command bit 1 never required)
        assert follow(narrowing, engine, plan, start, reached=True) == "success"
    assert not narrowing.tracking
    weight = engine.library.weight(plan)
    assert follow(narrowing, engine, plan, bits(2), reached=False) == "failure"
    assert narrowing.narrowed == 1
    copies = [i for i in engine.library.ids() if np.flatnonzero(engine.library.sequence(i)[0]).tolist() == [2, 4]]
    assert len(copies) == 1 and engine.library.weight(copies[0]) == weight
    state = narrowing.get_state()
    assert state["plans"].tolist() == [plan] and state["successes"].tolist() == [2]
    assert np.flatnonzero(state["starts"][0]).tolist() == [2, 4] and state["followed"] is None


def test_plan_narrowing_ignores_judgements_of_plans_it_does_not_follow():
    narrowing, engine, plan = setup()
    engine.observe(bits(2), GOAL)
    engine.follow(plan, 2)
    narrowing.after_step(engine, chain=True)  # a chain segment: not narrowed
    for state in (bits(0, 3), bits(0, 7)):
        engine.observe(state, GOAL)
        narrowing.after_step(engine)
    assert narrowing.get_state()["plans"].size == 0


def test_plan_narrowing_state_round_trips_and_bad_arguments_raise():
    narrowing, engine, plan = setup()
    follow(narrowing, engine, plan, bits(2, 4), reached=True)
    engine.observe(bits(2, 5), GOAL)
    engine.follow(plan, 2)
    narrowing.after_step(engine, follow=plan)
    state = narrowing.get_state()
    assert state["followed"]["plan"] == plan and np.flatnonzero(state["followed"]["state"]).tolist() == [2, 5]
    copy = bc.PlanNarrowing(N_BITS, 2, COMMANDS)
    followed = state["followed"]
    copy.set_state(state["plans"], state["successes"], state["starts"], followed["plan"], followed["weight"],
                   followed["state"], state["narrowed"])
    again = copy.get_state()
    for key in ("plans", "successes", "starts", "narrowed"):
        np.testing.assert_array_equal(again[key], state[key])
    assert again["followed"]["plan"] == plan and again["followed"]["weight"] == followed["weight"]
    with pytest.raises(ValueError, match="distinct"):
        copy.set_state(np.array([1, 1]), np.array([1, 1]), np.zeros((2, N_BITS), bool))
    with pytest.raises(ValueError, match="successes"):
        copy.set_state(np.array([1]), np.array([0]), np.zeros((1, N_BITS), bool))
    with pytest.raises(ValueError, match="fit"):
        copy.set_state(np.array([1]), np.array([1]), np.zeros((1, N_BITS + 1), bool))
    with pytest.raises(ValueError, match="finite"):
        copy.set_state(np.array([1]), np.array([1]), np.zeros((1, N_BITS), bool), 1, float("inf"), bits(2))
    assert copy.get_state()["plans"].tolist() == state["plans"].tolist()  # refused: unchanged
    for bad in ({"after": 0}, {"n_bits": 0}, {"min_share": 2.0}, {"min_intervals": -1}):
        kwargs = {"n_bits": N_BITS, "after": 2, **bad}
        with pytest.raises(ValueError):
            bc.PlanNarrowing(**kwargs)
    with pytest.raises(ValueError, match="bit statistics"):
        bc.PlanNarrowing(N_BITS, 2, COMMANDS, slow=True).after_step(engine)
    with pytest.raises(ValueError, match="n_bits"):
        narrowing.after_step(bc.Engine(N_BITS + 1))
    with pytest.raises(ValueError, match="n_bits"):
        narrowing.after_step(engine, bc.BitStatistics(N_BITS + 1))
    with pytest.raises(KeyError, match="no plan 12345"):
        narrowing.after_step(engine, follow=12345)
    with pytest.raises(ValueError):
        narrowing.after_step(engine, follow=-1)


def test_plan_narrowing_shared_by_threads_stays_whole():
    # after_step takes the narrowing's, the engine's and the statistics' locks together with
    # the GIL released: threads stepping one narrowing at once must not deadlock or corrupt it.
    narrowing = bc.PlanNarrowing(N_BITS, 1, COMMANDS, slow=True, min_intervals=1)
    engine, stats = bc.Engine(N_BITS, max_length=4), bc.BitStatistics(N_BITS)
    plan = engine.library.add(np.array([bits(2), bits(0, 3), bits(7)]))
    errors = []

    def stepper(seed):
        rng = np.random.default_rng(seed)
        try:
            for _ in range(300):
                state = rng.random(N_BITS) < 0.4
                stats.observe(state)
                engine.observe(state, GOAL)
                started = None
                if rng.random() < 0.3:
                    try:
                        engine.follow(plan, 2)
                        started = plan
                    except (KeyError, ValueError):
                        pass  # the plan was weakened out of the library, or does not match the state
                try:
                    narrowing.after_step(engine, stats, follow=started)
                except KeyError:
                    assert plan not in engine.library  # dropped by another thread meanwhile
                narrowing.get_state()
        except Exception as error:  # noqa: BLE001
            errors.append(error)

    threads = [threading.Thread(target=stepper, args=(seed,)) for seed in range(4)]
    for t in threads:
        t.start()
    for t in threads:
        t.join()
    assert errors == []
    state = narrowing.get_state()
    assert state["plans"].size == state["successes"].size == state["starts"].shape[0]
    assert stats.states == 1200
