"""Context projection (Agent(context_mask=...), Agent.for_world(context=...)): an interpretation
beyond the paper, docs/agent.md. Goal-reaching histories the engine stores are also added as
tails whose first element keeps only the context bits."""

import numpy as np
import pytest

import becca_cpp as bc
from becca_cpp.agent import CONTEXTS
from corridor import Corridor

# A small hand-made world of 8 bits: 0-1 command bits, 2-4 "context" bits, 5-6 other sensor
# bits, 7 the goal bit.
N_BITS = 8
COMMANDS = np.array([1, 1, 0, 0, 0, 0, 0, 0], dtype=bool)
CONTEXT = np.array([0, 0, 1, 1, 1, 0, 0, 0], dtype=bool)
GOAL = np.eye(N_BITS, dtype=bool)[7]


def bits(*on):
    state = np.zeros(N_BITS, dtype=bool)
    state[list(on)] = True
    return state


class StillPlanner:
    """Never follows a plan and always issues the no-op, so the test drives the engine."""

    def choose(self, engine, state, goal, commands, rng):
        return np.zeros(N_BITS, dtype=bool)


def agent(context_mask=CONTEXT, **params):
    return bc.Agent(N_BITS, COMMANDS, GOAL, seed=0, planner=StillPlanner(), context_mask=context_mask,
                    **params)


def sequences(library):
    return {tuple(map(tuple, library.sequence(i).astype(int))): i for i in library.ids()}


def key(*states):
    return tuple(tuple(s.astype(int)) for s in states)


# s0: context bits 2, 3 and other bit 5, command 0; s1: context bit 4, other bit 6, command 1;
# s2: the goal state (goal bit 7, context bit 2, command 0).
S0, S1, S2 = bits(0, 2, 3, 5), bits(1, 4, 6), bits(0, 2, 7)


def test_tails_with_masked_first_elements_are_added_when_a_history_is_stored():
    a = agent()
    for state in (S0, S1):
        a.step(state)
        assert a.last_event == "none"
        assert len(a.engine.library) == 0 and a.projections_added == 0
    a.step(S2)
    assert a.last_event == "stored"
    seqs = sequences(a.engine.library)
    # The engine's own full history, plus every tail with its first element ANDed with the mask;
    # the later elements (commands and goal bit included) unchanged.
    assert set(seqs) == {key(S0, S1, S2), key(S0 & CONTEXT, S1, S2), key(S1 & CONTEXT, S2)}
    assert a.projections_added == 2
    assert key(S0 & CONTEXT, S1, S2) == key(bits(2, 3), S1, S2)


def test_no_projection_on_none_following_success_or_failure_events():
    a = agent()
    for state in (S0, S1, S2):
        a.step(state)
    size = len(a.engine.library)
    added = a.projections_added
    a.reset()
    a.step(S0)                       # matches the stored full history
    plan = [p for p in a.engine.plans(a.goal) if p.length == 3 and np.array_equal(a.engine.library.sequence(p.id)[0], S0)][0]
    a.engine.follow(plan)
    a.step(S1)
    assert a.last_event == "following"
    a.step(S2)
    assert a.last_event == "success"
    assert a.projections_added == added   # success adds nothing through the projection
    assert len(a.engine.library) == size  # (intersection with the plan equals the plan: no add)

    a.reset()
    a.step(S0)
    a.engine.follow(plan)
    a.step(bits(5))
    a.step(bits(6))
    assert a.last_event == "failure"
    assert a.projections_added == added


def test_a_recurring_context_is_reinforced_not_duplicated():
    a = agent()
    for state in (S0, S1, S2):
        a.step(state)
    a.reset()
    other_s0 = S0.copy()
    other_s0[5] = False
    other_s0[6] = True               # differs from S0 only outside the context
    for state in (other_s0, S1, S2):
        a.step(state)
    assert a.last_event == "stored"
    seqs = sequences(a.engine.library)
    lib = a.engine.library
    # Two full histories (they differ), but one projected sequence per tail, now weight 2.
    assert key(S0, S1, S2) in seqs and key(other_s0, S1, S2) in seqs
    assert len(seqs) == 4
    reinforce = lib.params["reinforce_amount"]
    initial = lib.params["initial_weight"]
    assert lib.weight(seqs[key(S0 & CONTEXT, S1, S2)]) == pytest.approx(initial + reinforce)
    assert lib.weight(seqs[key(S1 & CONTEXT, S2)]) == pytest.approx(initial + reinforce)
    assert lib.weight(seqs[key(S0, S1, S2)]) == pytest.approx(initial)


def test_a_tail_whose_context_part_is_empty_is_skipped():
    a = agent()
    no_context = bits(1, 6)
    for state in (S0, no_context, S2):
        a.step(state)
    assert set(sequences(a.engine.library)) == {key(S0, no_context, S2), key(S0 & CONTEXT, no_context, S2)}
    assert a.projections_added == 1


def test_the_history_length_follows_max_length():
    a = agent(max_length=2)
    for state in (S0, S1, S2):
        a.step(state)
    # history is the last 2 states: only the tail (S1 & mask, S2)
    assert set(sequences(a.engine.library)) == {key(S1, S2), key(S1 & CONTEXT, S2)}


def test_the_default_agent_is_paper_literal():
    a = agent(context_mask=None)
    assert a.context_mask is None
    for state in (S0, S1, S2):
        a.step(state)
    assert set(sequences(a.engine.library)) == {key(S0, S1, S2)}
    assert a.projections_added == 0


@pytest.mark.parametrize("mask, message", [
    (np.ones(N_BITS - 1, dtype=bool), "8 bits"),
    (np.zeros(N_BITS, dtype=bool), "no bit set"),
    (np.full(N_BITS, 0.5), "bool"),
    (np.array([0, 0, 2, 0, 0, 0, 0, 0]), "bool"),
    (np.ones((2, N_BITS), dtype=bool), "8 bits"),
])
def test_bad_context_masks_raise(mask, message):
    with pytest.raises(ValueError, match=message):
        agent(context_mask=mask)


def test_a_0_1_integer_mask_is_accepted_and_read_only():
    a = agent(context_mask=CONTEXT.astype(int))
    assert a.context_mask.dtype == bool and np.array_equal(a.context_mask, CONTEXT)
    with pytest.raises(ValueError):
        a.context_mask[0] = True


@pytest.fixture(scope="module")
def arm():
    return bc.ArmWorld(seed=0)


def group_mask(world, names):
    mask = np.zeros(world.n_bits, dtype=bool)
    for name in names:
        mask[world.group(name)] = True
    return mask


@pytest.mark.parametrize("name", sorted(CONTEXTS))
def test_for_world_builds_named_contexts_from_the_layout(arm, name):
    a = bc.Agent.for_world(arm, seed=0, context=name)
    assert np.array_equal(a.context_mask, group_mask(arm, CONTEXTS[name]))
    assert not (a.context_mask & np.asarray(arm.command_mask)).any()
    assert not a.context_mask[arm.group("shoulder_fine")].any()


def test_for_world_context_names_and_masks(arm):
    names = ("target_radial_error", "target_angular_error", "target_angular_error_fine")
    a = bc.Agent.for_world(arm, seed=0, context=list(names), max_length=8)
    assert np.array_equal(a.context_mask, group_mask(arm, names))
    assert a.engine.library.max_length == 8
    mask = group_mask(arm, ["elbow_coarse"])
    assert np.array_equal(bc.Agent.for_world(arm, context=mask).context_mask, mask)
    assert bc.Agent.for_world(arm, preset="paper").context_mask is None


def test_for_world_rejects_unknown_or_unavailable_contexts(arm):
    with pytest.raises(ValueError, match="unknown name 'audio'"):
        bc.Agent.for_world(arm, context="audio")
    with pytest.raises(ValueError, match="no group"):
        bc.Agent.for_world(arm, context=["target_x", "hand_colour"])
    with pytest.raises(ValueError, match="no layout"):
        bc.Agent.for_world(Corridor(), context="vision")
    with pytest.raises(ValueError, match="not both"):
        bc.Agent.for_world(arm, context="vision", context_mask=group_mask(arm, ["target_x"]))
