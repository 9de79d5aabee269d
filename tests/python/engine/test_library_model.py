"""Property tests: the C++ SequenceLibrary and Engine against a plain Python model of the rules.

The model below is written straight from the engine rules in docs/algorithm.md (and
docs/algorithm.md); it favours being obviously right over being fast. States are Python ints
used as bit sets (bit i = state element i), so "a is a subset of b" is ``a & ~b == 0``.
Hypothesis drives both sides with the same random operations on small states (6..12 bits,
drawn mostly from a pool of earlier states and their subsets and supersets, so that subset
matches, duplicates, intersections and evictions happen often) and checks after every step
that ids, weights, counters, stored elements, matches, plans, events and the expectation agree.
"""

import numpy as np
import pytest
from hypothesis import HealthCheck, event, settings
from hypothesis import strategies as st
from hypothesis.stateful import (
    RuleBasedStateMachine,
    initialize,
    invariant,
    precondition,
    rule,
)

import becca_cpp as bc

WEIGHT_TOLERANCE = 1e-12  # weights follow the same float operations in the same order


# ---------------------------------------------------------------------------------------------
# The model
# ---------------------------------------------------------------------------------------------


def is_subset(a, b):
    return a & ~b == 0


class ModelGoal:
    def __init__(self, masks):
        assert masks and all(m != 0 for m in masks)
        self.masks = list(masks)

    def satisfied(self, state):
        return any(is_subset(m, state) for m in self.masks)


class ModelSequence:
    def __init__(self, elements, weight):
        self.elements = tuple(elements)
        self.weight = weight
        self.uses = 0
        self.successes = 0
        self.failures = 0


class ModelLibrary:
    def __init__(self, n_bits, max_length=5, initial_weight=1.0, reinforce_amount=1.0,
                 weaken_factor=0.5, drop_threshold=0.2, capacity=0):
        self.n_bits = n_bits
        self.max_length = max_length
        self.initial_weight = initial_weight
        self.reinforce_amount = reinforce_amount
        self.weaken_factor = weaken_factor
        self.drop_threshold = drop_threshold
        self.capacity = capacity
        self.sequences = {}  # id -> ModelSequence
        self.next_id = 0

    def ids(self):
        return sorted(self.sequences)

    def add(self, elements):
        elements = tuple(elements)
        if not 2 <= len(elements) <= self.max_length:
            raise ValueError("length")
        for sid in self.ids():
            if self.sequences[sid].elements == elements:
                self.sequences[sid].weight += self.reinforce_amount
                return sid
        if self.capacity and len(self.sequences) >= self.capacity:
            weakest = min(self.ids(), key=lambda i: (self.sequences[i].weight, i))
            del self.sequences[weakest]
        sid = self.next_id
        self.next_id += 1
        self.sequences[sid] = ModelSequence(elements, self.initial_weight)
        return sid

    def matching(self, state):
        return [i for i in self.ids() if is_subset(self.sequences[i].elements[0], state)]

    def plans(self, state, goal, include_failures=False):
        out = []
        for sid in self.matching(state):
            seq = self.sequences[sid]
            steps = next((k for k in range(1, len(seq.elements)) if goal.satisfied(seq.elements[k])), None)
            if steps is None and not include_failures:
                continue
            out.append({"id": sid,
                        "steps_to_goal": steps if steps is not None else len(seq.elements) - 1,
                        "reaches_goal": steps is not None, "weight": seq.weight,
                        "length": len(seq.elements), "uses": seq.uses,
                        "successes": seq.successes, "failures": seq.failures,
                        "next_state": seq.elements[1]})
        return out

    def reinforce(self, sid):
        seq = self.sequences[sid]  # KeyError for an unknown id
        seq.weight += self.reinforce_amount
        seq.successes += 1

    def weaken(self, sid):
        seq = self.sequences[sid]
        seq.weight *= self.weaken_factor
        seq.failures += 1
        if seq.weight < self.drop_threshold:
            del self.sequences[sid]
            return False
        return True

    def remove(self, sid):
        del self.sequences[sid]


class ModelEngine:
    def __init__(self, n_bits, **params):
        self.library = ModelLibrary(n_bits, **params)
        self.history = []
        self.expectation = None  # dict(id, elements, steps_to_goal, observed)

    def observe(self, state, goal):
        self.history.append(state)
        del self.history[:-self.library.max_length]
        if self.expectation is not None:
            exp = self.expectation
            exp["observed"].append(state)
            elapsed = len(exp["observed"]) - 1
            if goal.satisfied(state) and elapsed <= exp["steps_to_goal"]:
                if exp["id"] in self.library.sequences:
                    self.library.reinforce(exp["id"])
                length = elapsed + 1
                intersection = tuple(exp["elements"][i] & exp["observed"][i] for i in range(length))
                if length >= 2 and intersection[0] != 0 and intersection != exp["elements"]:
                    self.library.add(intersection)
                self.expectation = None
                return "success"
            if elapsed >= exp["steps_to_goal"]:
                if exp["id"] in self.library.sequences:
                    self.library.weaken(exp["id"])
                self.library.add(exp["observed"])
                self.expectation = None
                return "failure"
            return "following"
        if goal.satisfied(state) and len(self.history) >= 2:
            self.library.add(self.history)
            return "stored"
        return "none"

    def plans(self, goal, include_failures=False):
        if not self.history:
            raise RuntimeError("nothing observed yet")
        return self.library.plans(self.history[-1], goal, include_failures)

    def follow(self, sid, steps_to_goal):
        if not self.history:
            raise RuntimeError("nothing observed yet")
        seq = self.library.sequences[sid]  # KeyError for an unknown id
        if not is_subset(seq.elements[0], self.history[-1]):
            raise ValueError("plan does not match the current state")
        seq.uses += 1
        self.expectation = {"id": sid, "elements": seq.elements, "steps_to_goal": steps_to_goal,
                            "observed": [self.history[-1]]}

    def cancel(self):
        self.expectation = None

    def reset_history(self):
        self.history = []
        self.expectation = None


# ---------------------------------------------------------------------------------------------
# Conversions and comparisons
# ---------------------------------------------------------------------------------------------


def to_array(state, n_bits):
    return np.array([(state >> i) & 1 for i in range(n_bits)], dtype=bool)


def to_int(bits):
    bits = np.asarray(bits, dtype=bool)
    assert bits.ndim == 1
    return sum(1 << i for i in np.flatnonzero(bits))


def to_goal(model_goal, n_bits):
    return bc.Goal([to_array(m, n_bits) for m in model_goal.masks])


def assert_libraries_agree(lib, model):
    assert len(lib) == len(model.sequences)
    assert lib.ids().tolist() == model.ids()
    for sid in model.ids():
        expected = model.sequences[sid]
        assert sid in lib
        elements = lib.sequence(sid)
        assert elements.shape == (len(expected.elements), model.n_bits)
        assert tuple(to_int(row) for row in elements) == expected.elements
        info = lib.info(sid)
        assert info.id == sid
        assert info.length == len(expected.elements)
        assert info.weight == pytest.approx(expected.weight, abs=WEIGHT_TOLERANCE)
        assert lib.weight(sid) == pytest.approx(expected.weight, abs=WEIGHT_TOLERANCE)
        assert (info.uses, info.successes, info.failures) == (
            expected.uses, expected.successes, expected.failures)
    # An id the model has dropped, or never issued, is unknown to the C++ library too.
    assert model.next_id not in lib


def assert_plans_agree(plans, expected, n_bits):
    assert [p.id for p in plans] == [e["id"] for e in expected]
    for plan, exp in zip(plans, expected):
        assert plan.steps_to_goal == exp["steps_to_goal"]
        assert plan.reaches_goal == exp["reaches_goal"]
        assert plan.weight == pytest.approx(exp["weight"], abs=WEIGHT_TOLERANCE)
        assert plan.length == exp["length"]
        assert (plan.uses, plan.successes, plan.failures) == (
            exp["uses"], exp["successes"], exp["failures"])
        assert plan.next_state.shape == (n_bits,)
        assert to_int(plan.next_state) == exp["next_state"]


def assert_plan_table_agrees(table, expected):
    assert table["id"].tolist() == [e["id"] for e in expected]
    for key in ("steps_to_goal", "reaches_goal", "length", "uses", "successes", "failures"):
        assert table[key].tolist() == [e[key] for e in expected], key
    np.testing.assert_allclose(table["weight"], [e["weight"] for e in expected], rtol=0,
                               atol=WEIGHT_TOLERANCE)


# ---------------------------------------------------------------------------------------------
# Random states: small widths, drawn so that subsets and duplicates are common
# ---------------------------------------------------------------------------------------------


def draw_state(data, n_bits, pool):
    full = (1 << n_bits) - 1
    # About a quarter of the bits set, like the sparse states of the arm world.
    random_state = st.tuples(st.integers(0, full), st.integers(0, full)).map(lambda ab: ab[0] & ab[1])
    if not pool:
        return data.draw(random_state)
    kind = data.draw(st.sampled_from(["random", "seen", "subset", "superset"]))
    if kind == "random":
        return data.draw(random_state)
    seen = data.draw(st.sampled_from(pool))
    if kind == "seen":
        return seen
    if kind == "subset":
        return seen & data.draw(random_state)
    return seen | (1 << data.draw(st.integers(0, n_bits - 1)))


def draw_sequence(data, n_bits, max_length, pool):
    length = data.draw(st.integers(2, max_length))
    return [draw_state(data, n_bits, pool) for _ in range(length)]


def draw_goal(data, n_bits):
    masks = data.draw(st.lists(st.integers(1, n_bits).flatmap(
        lambda count: st.lists(st.integers(0, n_bits - 1), min_size=1, max_size=min(count, 2))),
        min_size=1, max_size=2))
    return ModelGoal([sum(1 << b for b in set(bits)) for bits in masks])


params_strategy = st.fixed_dictionaries({
    "max_length": st.integers(2, 5),
    "initial_weight": st.sampled_from([1.0, 0.7]),
    "reinforce_amount": st.sampled_from([1.0, 0.0, 0.25]),
    "weaken_factor": st.sampled_from([0.5, 0.3, 0.9]),
    "drop_threshold": st.sampled_from([0.2, 0.0, 0.6]),
    "capacity": st.sampled_from([0, 0, 3, 6]),
})

MACHINE_SETTINGS = settings(max_examples=200, stateful_step_count=50, deadline=None,
                            suppress_health_check=[HealthCheck.too_slow,
                                                   HealthCheck.filter_too_much])


# ---------------------------------------------------------------------------------------------
# SequenceLibrary machine
# ---------------------------------------------------------------------------------------------


class LibraryMachine(RuleBasedStateMachine):
    @initialize(n_bits=st.integers(6, 12), params=params_strategy)
    def create(self, n_bits, params):
        self.n_bits = n_bits
        self.lib = bc.SequenceLibrary(n_bits, **params)
        self.model = ModelLibrary(n_bits, **params)
        self.pool = []

    def remember(self, states):
        self.pool.extend(states)
        del self.pool[:-30]

    def some_id(self, data):
        # Mostly a present id; sometimes one that was dropped or never issued.
        present = self.model.ids()
        choices = st.integers(0, self.model.next_id + 1)
        if present:
            choices = st.one_of(st.sampled_from(present), choices)
        return data.draw(choices)

    @rule(data=st.data())
    def add(self, data):
        elements = draw_sequence(data, self.n_bits, self.model.max_length, self.pool)
        self.remember(elements)
        expected = self.model.add(elements)
        event("add: duplicate" if expected < self.model.next_id - 1 else "add: new")
        assert self.lib.add([to_array(s, self.n_bits) for s in elements]) == expected

    @rule(data=st.data())
    def add_duplicate(self, data):
        if not self.model.sequences:
            return
        sid = data.draw(st.sampled_from(self.model.ids()))
        elements = self.model.sequences[sid].elements
        assert self.model.add(elements) == sid
        assert self.lib.add(np.array([to_array(s, self.n_bits) for s in elements])) == sid

    @rule(data=st.data())
    def add_bad_length(self, data):
        length = data.draw(st.sampled_from([0, 1, self.model.max_length + 1]))
        elements = [to_array(0, self.n_bits)] * length
        with pytest.raises(ValueError):
            self.lib.add(elements)

    @rule(data=st.data())
    def reinforce(self, data):
        sid = self.some_id(data)
        if sid in self.model.sequences:
            self.model.reinforce(sid)
            self.lib.reinforce(sid)
        else:
            with pytest.raises(KeyError):
                self.lib.reinforce(sid)

    @rule(data=st.data())
    def weaken(self, data):
        sid = self.some_id(data)
        if sid in self.model.sequences:
            assert self.lib.weaken(sid) == self.model.weaken(sid)
        else:
            with pytest.raises(KeyError):
                self.lib.weaken(sid)

    @rule(data=st.data())
    def remove(self, data):
        sid = self.some_id(data)
        if sid in self.model.sequences:
            self.model.remove(sid)
            self.lib.remove(sid)
        else:
            with pytest.raises(KeyError):
                self.lib.remove(sid)

    @rule(data=st.data())
    def matching(self, data):
        state = draw_state(data, self.n_bits, self.pool)
        got = self.lib.matching(to_array(state, self.n_bits))
        assert got.dtype == np.int64
        assert got.tolist() == self.model.matching(state)

    @rule(data=st.data(), include_failures=st.booleans())
    def plans(self, data, include_failures):
        state = draw_state(data, self.n_bits, self.pool)
        goal = draw_goal(data, self.n_bits)
        expected = self.model.plans(state, goal, include_failures)
        event(f"library plans: {'some' if expected else 'none'}")
        got = self.lib.plans(to_array(state, self.n_bits), to_goal(goal, self.n_bits),
                             include_failures=include_failures)
        assert_plans_agree(got, expected, self.n_bits)
        table = self.lib.plan_table(to_array(state, self.n_bits), to_goal(goal, self.n_bits),
                                    include_failures=include_failures)
        assert_plan_table_agrees(table, expected)

    @precondition(lambda self: len(self.model.sequences) > 8)
    @rule()
    def clear(self):
        # ids keep counting after clear(): they are never reused.
        self.model.sequences.clear()
        self.lib.clear()

    @invariant()
    def agree(self):
        if hasattr(self, "model"):
            assert_libraries_agree(self.lib, self.model)


# ---------------------------------------------------------------------------------------------
# Engine machine
# ---------------------------------------------------------------------------------------------


class EngineMachine(RuleBasedStateMachine):
    @initialize(n_bits=st.integers(6, 10), params=params_strategy, data=st.data())
    def create(self, n_bits, params, data):
        self.n_bits = n_bits
        self.eng = bc.Engine(n_bits, **params)
        self.model = ModelEngine(n_bits, **params)
        self.pool = []
        # A few goals, reused, so that the same goal is reached again and plans get followed.
        self.goals = [draw_goal(data, n_bits) for _ in range(2)]

    def draw_goal(self, data):
        return data.draw(st.sampled_from(self.goals))

    def draw_observation(self, data, goal):
        state = draw_state(data, self.n_bits, self.pool)
        if data.draw(st.integers(0, 2)) == 0:
            state |= data.draw(st.sampled_from(goal.masks))  # reach the goal often
        self.pool.append(state)
        del self.pool[:-30]
        return state

    @rule(data=st.data())
    def observe(self, data):
        goal = self.draw_goal(data)
        state = self.draw_observation(data, goal)
        expected = self.model.observe(state, goal)
        event(f"observe -> {expected}")
        assert self.eng.observe(to_array(state, self.n_bits), to_goal(goal, self.n_bits)) == expected

    @rule(data=st.data(), include_failures=st.booleans())
    def observe_and_follow(self, data, include_failures):
        # The Planner's loop: observe, and if the library offers a plan, follow one.
        self.observe(data)
        self.follow_a_plan(data, include_failures, by_object=True)

    @rule(data=st.data(), include_failures=st.booleans())
    def plans(self, data, include_failures):
        goal = self.draw_goal(data)
        if not self.model.history:
            with pytest.raises((RuntimeError, ValueError)):
                self.eng.plans(to_goal(goal, self.n_bits), include_failures=include_failures)
            return
        expected = self.model.plans(goal, include_failures)
        got = self.eng.plans(to_goal(goal, self.n_bits), include_failures=include_failures)
        assert_plans_agree(got, expected, self.n_bits)
        assert_plan_table_agrees(
            self.eng.plan_table(to_goal(goal, self.n_bits), include_failures=include_failures),
            expected)

    @rule(data=st.data(), include_failures=st.booleans(), by_object=st.booleans())
    def follow_a_plan(self, data, include_failures, by_object):
        if not self.model.history:
            return
        goal = self.draw_goal(data)
        got = self.eng.plans(to_goal(goal, self.n_bits), include_failures=include_failures)
        if not got:
            return
        plan = data.draw(st.sampled_from(got))
        event("follow a plan")
        self.model.follow(plan.id, plan.steps_to_goal)
        if by_object:
            self.eng.follow(plan)
        else:
            self.eng.follow(plan.id, plan.steps_to_goal)

    @rule(data=st.data())
    def follow_a_non_matching_sequence(self, data):
        if not self.model.history:
            return
        current = self.model.history[-1]
        others = [i for i, s in self.model.library.sequences.items()
                  if not is_subset(s.elements[0], current)]
        if not others:
            return
        sid = data.draw(st.sampled_from(others))
        with pytest.raises(ValueError):
            self.eng.follow(sid, 1)

    @rule()
    def cancel(self):
        self.model.cancel()
        self.eng.cancel()

    @rule()
    def reset_history(self):
        self.model.reset_history()
        self.eng.reset_history()

    @rule(data=st.data())
    def weaken_in_library(self, data):
        # The live library view can be changed under a followed plan; the engine copes.
        ids = self.model.library.ids()
        if ids:
            sid = data.draw(st.sampled_from(ids))
            assert self.eng.library.weaken(sid) == self.model.library.weaken(sid)

    @invariant()
    def agree(self):
        if not hasattr(self, "model"):
            return
        assert_libraries_agree(self.eng.library, self.model.library)
        history = self.eng.history()
        assert history.shape == (len(self.model.history), self.n_bits)
        assert [to_int(row) for row in history] == self.model.history
        exp = self.model.expectation
        if exp is None:
            assert self.eng.following is None
        else:
            assert self.eng.following == exp["id"]
            assert self.eng.steps_followed == len(exp["observed"]) - 1


TestLibraryAgreesWithModel = LibraryMachine.TestCase
TestLibraryAgreesWithModel.settings = MACHINE_SETTINGS
TestEngineAgreesWithModel = EngineMachine.TestCase
TestEngineAgreesWithModel.settings = MACHINE_SETTINGS


# ---------------------------------------------------------------------------------------------
# The model itself: a few fixed checks, so that a wrong model cannot silently agree with a
# wrong engine on the rules the paper states.
# ---------------------------------------------------------------------------------------------


def test_model_stores_history_when_goal_reached_without_plan():
    eng = ModelEngine(4)
    goal = ModelGoal([0b1000])
    assert eng.observe(0b0001, goal) == "none"
    assert eng.observe(0b1001, goal) == "stored"
    assert eng.library.sequences[0].elements == (0b0001, 0b1001)


def test_model_success_adds_intersection_and_failure_stores_observed():
    eng = ModelEngine(4)
    goal = ModelGoal([0b1000])
    eng.library.add([0b0011, 0b1110])
    eng.observe(0b0011, goal)
    eng.follow(0, 1)
    assert eng.observe(0b1100, goal) == "success"
    assert eng.library.sequences[0].successes == 1
    assert eng.library.sequences[1].elements == (0b0011, 0b1100)
    assert eng.observe(0b0011, goal) == "none"
    eng.follow(1, 1)
    assert eng.observe(0b0100, goal) == "failure"
    assert eng.library.sequences[1].failures == 1
    assert eng.library.sequences[2].elements == (0b0011, 0b0100)
