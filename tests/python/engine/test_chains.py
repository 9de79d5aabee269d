"""Chained plans (docs/algorithm.md, "Chained plans") on small hand-built libraries.

A chain joins stored sequences end to start: the first begins with (is a subset of) the state,
each next one begins with a subset of the previous one's last element (a junction, the
sub-goal), and the last reaches the goal. These tests build libraries by hand and check the
chains found against what the rules say they must be, and against a brute-force enumeration.
"""


import numpy as np
import pytest

import becca_cpp as bc

N_BITS = 16
GOAL_BIT = 15


def state(*bits):
    s = np.zeros(N_BITS, dtype=bool)
    s[list(bits)] = True
    return s


GOAL = bc.Goal(state(GOAL_BIT))


def evidence(weight):
    return weight / (weight + 1.0)


def two_hop_library():
    lib = bc.SequenceLibrary(N_BITS)
    a = lib.add([state(1), state(2), state(3, 9)])     # ends in {3, 9}
    b = lib.add([state(3), state(4), state(GOAL_BIT)])  # begins with {3} ⊆ {3, 9}
    return lib, a, b


def three_hop_library():
    lib = bc.SequenceLibrary(N_BITS)
    a = lib.add([state(1), state(2, 10)])
    b = lib.add([state(2), state(5), state(6, 11)])
    c = lib.add([state(6), state(GOAL_BIT, 7)])
    return lib, a, b, c


def test_a_two_hop_chain_is_found_with_its_steps_junction_and_reliability():
    lib, a, b = two_hop_library()
    lib.reinforce(b)  # weight 2
    chains = lib.chains(state(1, 8), GOAL, max_hops=2)
    assert len(chains) == 1
    chain = chains[0]
    assert chain.ids == [a, b]
    assert chain.hops == 2
    assert chain.steps_to_goal == 2 + 2
    assert chain.hop_steps == [2, 2]
    assert chain.reliability == pytest.approx(evidence(1.0) * evidence(2.0))
    np.testing.assert_array_equal(chain.junctions, [state(3, 9)])
    np.testing.assert_array_equal(chain.next_state, state(2))
    assert "Chain(ids=[" in repr(chain)


def test_a_three_hop_chain_is_found_with_its_junctions():
    lib, a, b, c = three_hop_library()
    chains = lib.chains(state(1), GOAL, max_hops=3)
    assert [ch.ids for ch in chains] == [[a, b, c]]
    chain = chains[0]
    assert chain.steps_to_goal == 1 + 2 + 1
    assert chain.junctions.shape == (2, N_BITS)
    np.testing.assert_array_equal(chain.junctions, [state(2, 10), state(6, 11)])
    assert chain.reliability == pytest.approx(evidence(1.0) ** 3)


def test_max_hops_bounds_the_chain_length():
    lib, *_ = three_hop_library()
    assert lib.chains(state(1), GOAL, max_hops=2) == []
    assert len(lib.chains(state(1), GOAL, max_hops=3)) == 1


def test_a_missing_link_means_no_chain():
    lib, a, b, c = three_hop_library()
    lib.remove(b)
    assert lib.chains(state(1), GOAL, max_hops=5) == []


def test_a_first_element_not_contained_in_the_junction_does_not_link():
    lib = bc.SequenceLibrary(N_BITS)
    lib.add([state(1), state(3)])
    lib.add([state(3, 4), state(GOAL_BIT)])  # {3, 4} is not a subset of {3}
    assert lib.chains(state(1), GOAL) == []


def test_node_budget_is_respected():
    lib, *_ = three_hop_library()
    # Three expansions are needed: the state and the two junctions.
    assert lib.chains(state(1), GOAL, max_hops=3, node_budget=2) == []
    assert len(lib.chains(state(1), GOAL, max_hops=3, node_budget=3)) == 1


def test_work_budget_cuts_the_search_like_a_node_budget():
    lib, *_ = three_hop_library()
    direct = lib.add([state(1), state(12), state(GOAL_BIT)])
    # Any expansion spends at least 16 units: a bound of 1 stops after the state's own.
    assert [c.ids for c in lib.chains(state(1), GOAL, max_hops=3, work_budget=1)] == [[direct]]
    whole = [c.ids for c in lib.chains(state(1), GOAL, max_hops=3)]
    assert len(whole) == 2
    assert [c.ids for c in lib.chains(state(1), GOAL, max_hops=3, work_budget=0)] == whole
    assert [c.ids for c in lib.chains(state(1), GOAL, max_hops=3, work_budget=10**6)] == whole
    assert bc.ChainLimits().work_budget == 0


def test_a_budget_of_one_gives_the_direct_plans():
    lib, *_ = three_hop_library()
    direct = lib.add([state(1), state(12), state(GOAL_BIT)])
    chains = lib.chains(state(1), GOAL, node_budget=1)
    assert [c.ids for c in chains] == [[direct]]
    plans = lib.plans(state(1), GOAL)
    assert [(p.id, p.steps_to_goal) for p in plans] == [(c.ids[0], c.steps_to_goal) for c in chains]


def test_no_sequence_is_repeated_in_a_chain():
    lib = bc.SequenceLibrary(N_BITS)
    lib.add([state(1), state(2)])
    lib.add([state(2), state(1)])  # a loop
    lib.add([state(2), state(GOAL_BIT)])
    chains = lib.chains(state(1), GOAL, max_hops=8, max_chains=50)
    assert chains
    for chain in chains:
        assert len(set(chain.ids)) == len(chain.ids)


def test_chains_are_ordered_by_steps_then_reliability_and_capped_by_max_chains():
    lib = bc.SequenceLibrary(N_BITS)
    long_ = lib.add([state(1), state(2), state(3), state(GOAL_BIT)])
    weak = lib.add([state(1), state(GOAL_BIT, 4)])
    strong = lib.add([state(1), state(GOAL_BIT, 5)])
    lib.reinforce(strong)
    chains = lib.chains(state(1), GOAL)
    assert [c.ids for c in chains] == [[strong], [weak], [long_]]
    assert [c.ids for c in lib.chains(state(1), GOAL, max_chains=2)] == [[strong], [weak]]


def brute_force(lib, start, max_hops):
    """(steps, reliability) of every chain within max_hops, best first."""
    out = []

    def walk(current, path, steps, rel):
        if len(path) == max_hops:
            return
        for sid in lib.matching(current):
            sid = int(sid)
            if sid in path:
                continue
            seq = lib.sequence(sid)
            r = rel * evidence(lib.weight(sid))
            k = next((i for i in range(1, len(seq)) if GOAL.satisfied(seq[i])), 0)
            if k:
                out.append((steps + k, r))
            else:
                walk(seq[-1], path + [sid], steps + len(seq) - 1, r)

    walk(start, [], 0, 1.0)
    return sorted(out, key=lambda t: (t[0], -t[1]))


@pytest.mark.parametrize("seed", range(12))
def test_best_chains_agree_with_brute_force(seed):
    rng = np.random.default_rng(seed)
    lib = bc.SequenceLibrary(N_BITS)
    for _ in range(25):
        length = int(rng.integers(2, 5))
        seq = []
        for k in range(length):
            s = state(*rng.integers(0, 8, size=int(rng.integers(1, 3))))
            if k > 0 and rng.random() < 0.15:
                s[GOAL_BIT] = True
            seq.append(s)
        sid = lib.add(seq)
        if rng.random() < 0.5:
            lib.reinforce(sid)
    start = state(*rng.integers(0, 8, size=3))
    expected = brute_force(lib, start, 3)[:6]
    found = lib.chains(start, GOAL, max_hops=3, node_budget=10**6, max_chains=6)
    assert [c.steps_to_goal for c in found] == [e[0] for e in expected]
    assert [c.reliability for c in found] == pytest.approx([e[1] for e in expected])
    for c in found:  # each one is a valid chain
        assert c.steps_to_goal == sum(c.hop_steps)
        current = start
        for sid in c.ids:
            seq = lib.sequence(sid)
            assert np.all(seq[0] <= current)
            current = seq[-1]


def test_engine_chains_start_from_the_last_observed_state():
    eng = bc.Engine(N_BITS)
    with pytest.raises(RuntimeError):
        eng.chains(GOAL)
    eng.library.add([state(1), state(2)])
    eng.library.add([state(2), state(GOAL_BIT)])
    eng.observe(state(1, 3), None)
    assert [c.steps_to_goal for c in eng.chains(GOAL, max_hops=2)] == [2]
    assert eng.chains(GOAL, max_hops=1) == []


@pytest.mark.parametrize("kwargs", [{"max_hops": 0}, {"node_budget": 0}, {"max_chains": 0}, {"max_hops": -1},
                                    {"work_budget": -1}])
def test_bad_limits_raise_value_error_naming_them(kwargs):
    lib, *_ = two_hop_library()
    with pytest.raises(ValueError, match=next(iter(kwargs))):
        lib.chains(state(1), GOAL, **kwargs)


def test_chains_take_goal_masks_directly_and_check_the_state():
    lib, a, b = two_hop_library()
    assert [c.ids for c in lib.chains(state(1), [state(GOAL_BIT)])] == [[a, b]]
    with pytest.raises(ValueError):
        lib.chains(np.zeros(N_BITS + 1, dtype=bool), GOAL)
