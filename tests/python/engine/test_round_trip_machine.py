"""Hypothesis state machine: save/load round trips lose nothing, at all three widths.

Two engines get the same calls: ``twin`` is never saved, ``engine`` is replaced now and then
by a copy read back from its bytes, its file, a pickle or a deep copy. Recording (with and
without a view), followed plans, chained plans and capacity evictions are all in play. Every
result must be identical between the two, and their bytes equal, at every step: a round trip
at any moment gives an engine that behaves exactly like the original from then on.
"""

import copy
import pickle
import tempfile
from pathlib import Path

import numpy as np
from hypothesis import HealthCheck, event, settings
from hypothesis import strategies as st
from hypothesis.stateful import RuleBasedStateMachine, initialize, invariant, rule

import becca_cpp as bc

# One n_bits per width (64, 256, 1024) and the edges of the widths.
N_BITS = st.sampled_from([9, 64, 65, 200, 256, 257, 1000])


class RoundTripMachine(RuleBasedStateMachine):
    @initialize(n_bits=N_BITS, record=st.booleans(), view=st.booleans(),
                capacity=st.sampled_from([0, 6, 40]), max_length=st.integers(2, 6),
                max_window=st.sampled_from([0, 2, 3]), threshold=st.integers(1, 3),
                forget_after=st.sampled_from([0, 5]), seed=st.integers(0, 2**16))
    def create(self, n_bits, record, view, capacity, max_length, max_window, threshold, forget_after, seed):
        rng = np.random.default_rng(seed)
        self.n_bits = n_bits
        # A few base states so that windows recur (recording) and plans match.
        self.pool = [rng.random(n_bits) < 3.0 / n_bits for _ in range(5)]
        for state in self.pool:
            state[rng.integers(n_bits)] = True  # no empty state (a goal needs a bit)
        self.goals = [bc.Goal(self.pool[1]), bc.Goal(np.eye(n_bits, dtype=bool)[[0, n_bits - 1]])]
        params = dict(max_length=max_length, capacity=capacity, record=record,
                      recurrence_threshold=threshold, forget_after=forget_after,
                      max_window=min(max_window, max_length) if max_window != 1 else 0)
        if record and view:
            mask = np.zeros(n_bits, dtype=bool)
            mask[: max(1, n_bits // 2)] = True
            params["record_view"] = mask
        self.twin = bc.Engine(n_bits, **params)
        self.engine = bc.Engine(n_bits, **params)
        self.tmp = Path(tempfile.mkdtemp())

    def both(self, call):
        a, b = call(self.twin), call(self.engine)
        return a, b

    @rule(state=st.integers(0, 4), noise=st.integers(0, 10**6), goal=st.integers(0, 1))
    def observe(self, state, noise, goal):
        s = self.pool[state].copy()
        s[noise % self.n_bits] ^= noise % 3 == 0
        a, b = self.both(lambda e: e.observe(s, self.goals[goal]))
        event(f"observe -> {a}")
        if self.twin.recorded:
            event("recording added sequences")
        assert a == b

    @rule(goal=st.integers(0, 1), pick=st.integers(0, 100))
    def follow_a_plan(self, goal, pick):
        if self.twin.history().shape[0] == 0:
            return
        plans_a, plans_b = self.both(lambda e: e.plans(self.goals[goal]))
        assert [(p.id, p.steps_to_goal, p.weight) for p in plans_a] == \
               [(p.id, p.steps_to_goal, p.weight) for p in plans_b]
        if plans_a:
            chosen = plans_a[pick % len(plans_a)]
            self.both(lambda e: e.follow(chosen.id, chosen.steps_to_goal))

    @rule(state=st.integers(0, 4), noise=st.integers(0, 10**6), goal=st.integers(0, 1), pick=st.integers(0, 100))
    def observe_and_follow(self, state, noise, goal, pick):
        # The Planner's loop: observe, then follow a plan if one is offered.
        self.observe(state, noise, goal)
        if self.twin.following is None:
            self.follow_a_plan(goal, pick)

    @rule(goal=st.integers(0, 1))
    def chains(self, goal):
        if self.twin.history().shape[0] == 0:
            return
        a, b = self.both(lambda e: e.chains(self.goals[goal], node_budget=100))
        if any(c.hops > 1 for c in a):
            event("a chain of 2+ hops")
        assert [(c.ids, c.steps_to_goal, c.reliability) for c in a] == \
               [(c.ids, c.steps_to_goal, c.reliability) for c in b]

    @rule()
    def cancel(self):
        self.both(lambda e: e.cancel())

    @rule(how=st.sampled_from(["bytes", "file", "pickle", "deepcopy", "library"]))
    def round_trip(self, how):
        if how == "bytes":
            self.engine = bc.Engine.from_bytes(self.engine.to_bytes())
        elif how == "file":
            self.engine.save(self.tmp / "engine.bin")
            self.engine = bc.Engine.load(self.tmp / "engine.bin")
        elif how == "pickle":
            self.engine = pickle.loads(pickle.dumps(self.engine))
        elif how == "deepcopy":
            self.engine = copy.deepcopy(self.engine)
        else:  # the library alone round-trips too
            library = self.engine.library
            self.engine.library.save(self.tmp / "lib.bin")
            assert bc.SequenceLibrary.load(self.tmp / "lib.bin").to_bytes() == library.to_bytes()

    @invariant()
    def identical(self):
        if not hasattr(self, "twin"):
            return
        assert self.engine.to_bytes() == self.twin.to_bytes()
        library = self.engine.library
        capacity = self.engine.params["capacity"]
        assert capacity == 0 or len(library) <= capacity
        assert all(np.isfinite(library.weight(i)) for i in library.ids())


TestRoundTripsLoseNothing = RoundTripMachine.TestCase
TestRoundTripsLoseNothing.settings = settings(max_examples=60, stateful_step_count=40, deadline=None,
                                              suppress_health_check=[HealthCheck.too_slow])
