"""The coarse recording view (docs/agent.md, "Coarse recording view"): bc.CoActivation and the
Agent's ``coarse_record_view`` keyword."""
import threading

import numpy as np
import pytest

import becca_cpp as bc


def mask(n, *on):
    m = np.zeros(n, dtype=bool)
    m[list(on)] = True
    return m


def two_resolution_states(repeats=10):
    """Bits 0-1: coarse bins of one quantity, 2-5 its fine bins (2, 3 in coarse 0; 4, 5 in coarse
    1); bits 6-7 an unrelated one-hot pair; bit 8 the command bit."""
    for r in range(repeats):
        for fine in range(2, 6):
            yield mask(9, 0 if fine < 4 else 1, fine, 6 + (r + fine) % 2, 8)


def test_co_activation_counts_pairs_and_leaves_out_finer_bins():
    counts = bc.CoActivation(9)
    for state in two_resolution_states():
        counts.observe(state)
    assert counts.states == 40
    pairs = counts.pairs()
    assert pairs.shape == (9, 9) and pairs[0, 0] == 20 and pairs[0, 2] == 10 and pairs[2, 4] == 0
    np.testing.assert_array_equal(counts.coarse_view(exclude=mask(9, 8), min_support=10), mask(9, 0, 1, 6, 7))
    # Below the support, nothing counts as a refinement.
    np.testing.assert_array_equal(counts.coarse_view(exclude=mask(9, 8), min_support=11),
                                  mask(9, 0, 1, 2, 3, 4, 5, 6, 7))


def test_co_activation_state_round_trips_and_bad_input_raises():
    counts = bc.CoActivation(9)
    for state in two_resolution_states(3):
        counts.observe(state)
    restored = bc.CoActivation(9)
    restored.set_state(counts.get_state())
    np.testing.assert_array_equal(restored.pairs(), counts.pairs())
    assert restored.states == counts.states
    bad = counts.get_state()
    bad["pairs"] = bad["pairs"].astype(np.int64)
    bad["pairs"][0, 2] += 1  # no longer symmetric: counting cannot produce it
    with pytest.raises(ValueError, match="inconsistent"):
        restored.set_state(bad)
    with pytest.raises(ValueError, match="n_bits"):
        bc.CoActivation(8).set_state(counts.get_state())
    with pytest.raises(ValueError, match="missing key"):
        restored.set_state({"n_bits": 9})
    for key, value in (("n_bits", "9"), ("n_bits", 9.0), ("states", 2 ** 70), ("states", True)):
        with pytest.raises(ValueError, match=key):
            restored.set_state({**counts.get_state(), key: value})
    with pytest.raises(ValueError, match="integer counts"):
        restored.set_state({**counts.get_state(), "pairs": counts.get_state()["pairs"] + 0.7})
    restored.set_state({**counts.get_state(), "states": np.int64(counts.states)})  # a numpy int is an int
    with pytest.raises(ValueError):
        bc.CoActivation(0)
    with pytest.raises(ValueError):
        counts.observe(np.ones(10, dtype=bool))
    with pytest.raises(ValueError, match="min_support"):
        counts.coarse_view(min_support=0)
    with pytest.raises(ValueError, match="max_frequency"):
        counts.coarse_view(max_frequency=1.5)
    np.testing.assert_array_equal(restored.pairs(), counts.pairs())  # refused restores changed nothing


def test_co_activation_shared_between_threads_stays_consistent():
    # A smoke test: the bound methods hold the GIL (and the object's mutex), so the calls of the
    # four threads are serialized; what is checked is that nothing is lost or torn.
    counts = bc.CoActivation(9)
    states = list(two_resolution_states(25))

    def work():
        for state in states:
            counts.observe(state)
            counts.coarse_view(exclude=mask(9, 8))

    threads = [threading.Thread(target=work) for _ in range(4)]
    for t in threads:
        t.start()
    for t in threads:
        t.join()
    assert counts.states == 4 * len(states)
    assert counts.pairs()[0, 0] == 4 * 50
    state = counts.get_state()
    assert state["pairs"][0, 0] <= state["states"]


class TwoResolutionWorld:
    """A ring of 8 cells sensed twice: 4 coarse bins (bits 0-3, two cells each) and 8 fine ones
    (bits 4-11); commands left / right (bits 12, 13). The goal (cells 0 and 7 at once) is never
    reached, so the agent keeps exploring and visits every cell."""

    n_bits = 14
    command_mask = mask(14, 12, 13)

    def __init__(self, seed=0):
        self.cell = 0

    def state(self, command=None):
        s = mask(14, self.cell // 2, 4 + self.cell)
        if command is not None:
            s |= command & self.command_mask
        return s

    def reset(self, seed=None):
        self.cell = 0
        return self.state()

    def step(self, command):
        self.cell = (self.cell + (1 if command[13] else -1)) % 8
        return self.state(command)

    def goal_mask(self):
        return mask(14, 4, 11)


def run(agent, world, steps):
    state = world.reset()
    for _ in range(steps):
        state = world.step(agent.step(state))
    return state


def test_agent_sets_the_coarse_view_at_the_update_steps():
    world = TwoResolutionWorld()
    agent = bc.Agent.for_world(world, seed=1, preset="paper", record=True,
                               coarse_record_view={"min_support": 5, "first_update": 300, "require_cover": True,
                                                   "only_if_refined": False})
    assert agent.engine.recording["record"]
    run(agent, world, 300)
    assert agent.engine.recording_view is None  # windows of whole states until the first update
    assert agent.co_activation.states == 300
    run(agent, world, 1)  # step 300: the first update
    view = agent.engine.recording_view
    np.testing.assert_array_equal(view["first"], mask(14, 0, 1, 2, 3))
    np.testing.assert_array_equal(view["rest"], mask(14, 0, 1, 2, 3, 12, 13))
    assert agent.coarse_record_view == {"min_support": 5, "max_frequency": 0.8, "first_update": 300,
                                        "require_cover": True, "only_if_refined": False}
    default = bc.Agent.for_world(world, seed=1)  # the default agent's rule
    assert default.coarse_record_view == bc.agent.COARSE_RECORD_VIEW
    due = [s for s in range(1, 5000) if agent._coarse.due(s)]
    assert due == [300, 600, 1200, 2400, 4800]


def test_saved_agent_with_the_coarse_view_continues_exactly(tmp_path):
    world = TwoResolutionWorld()
    agent = bc.Agent.for_world(world, seed=3, coarse_record_view={"min_support": 5, "first_update": 50})
    state = run(agent, world, 120)
    path = tmp_path / "agent.becca"
    agent.save(path)
    loaded = bc.Agent.load(path)
    np.testing.assert_array_equal(loaded.co_activation.pairs(), agent.co_activation.pairs())
    copy_world = TwoResolutionWorld()
    copy_world.cell = world.cell
    a, b = state, state.copy()
    for _ in range(300):  # across the update at step 200
        ca, cb = agent.step(a), loaded.step(b)
        np.testing.assert_array_equal(ca, cb)
        a, b = world.step(ca), copy_world.step(cb)
    np.testing.assert_array_equal(loaded.engine.recording_view["first"], agent.engine.recording_view["first"])
    assert len(loaded.engine.library) == len(agent.engine.library)


def test_coarse_record_view_rejects_bad_values_and_conflicts():
    world = TwoResolutionWorld()
    for bad in ({"min_support": 0}, {"first_update": 2.5}, {"max_frequency": 2}, {"spam": 1}, "coarse",
                {"require_cover": 1}, {"only_if_refined": "yes"}):
        with pytest.raises(ValueError, match="coarse_record_view"):
            bc.Agent.for_world(world, coarse_record_view=bad)
    with pytest.raises(ValueError, match="not both"):
        bc.Agent.for_world(world, coarse_record_view="default", record_view=mask(14, 0, 1))
    with pytest.raises(ValueError, match="record=True"):
        bc.Agent.for_world(world, preset="paper", coarse_record_view="default", record=False)
    assert bc.Agent.for_world(world, preset="paper").coarse_record_view is None  # off in the paper's agent
    assert bc.Agent(world.n_bits, world.command_mask, world.goal_mask()).coarse_record_view is None


def test_without_cover_every_bit_only_on_with_a_coarser_one_is_left_out():
    # A thermometer code: "x > 0" (bit 0) is on whenever "x > 1" (bit 1) is, but bit 1 does not
    # cover it. The partition rule keeps both; without the cover condition bit 1 goes.
    counts = bc.CoActivation(3)
    for r in range(60):
        x = r % 3
        counts.observe(mask(3, *([0] if x > 0 else []), *([1] if x > 1 else []), 2))
    exclude = mask(3, 2)
    np.testing.assert_array_equal(counts.coarse_view(exclude, min_support=5), mask(3, 0, 1))
    np.testing.assert_array_equal(counts.coarse_view(exclude, min_support=5, require_cover=False), mask(3, 0))


class OneResolutionWorld(TwoResolutionWorld):
    """The ring sensed once (the fine bins only): nothing refines anything."""

    def state(self, command=None):
        s = mask(14, 4 + self.cell)
        if command is not None:
            s |= command & self.command_mask
        return s


def test_only_if_refined_keeps_whole_states_where_nothing_is_refined():
    rule = {"min_support": 5, "first_update": 100, "only_if_refined": True}
    flat = bc.Agent.for_world(OneResolutionWorld(), seed=2, coarse_record_view=rule)
    run(flat, OneResolutionWorld(), 401)
    assert flat.engine.recording_view is None  # three updates, nothing left out: whole states
    nested = bc.Agent.for_world(TwoResolutionWorld(), seed=2, coarse_record_view=rule)
    run(nested, TwoResolutionWorld(), 401)
    np.testing.assert_array_equal(nested.engine.recording_view["first"], mask(14, 0, 1, 2, 3))


def test_default_agent_without_recording_has_no_recording_view():
    world = TwoResolutionWorld()
    for agent in (bc.Agent.for_world(world, record=False), bc.Agent.for_world(world, engine={"record": False})):
        assert agent.coarse_record_view is None and not agent.engine.recording["record"]
