"""The Planner's paths against each other: the C++ rule (``bc.Planner``, ``becca::agent::Planner``),
the Python rule's fast path (``_planner_py.PythonPlanner``: ``engine.plan_choice``) and its
reference path (NumPy).

A Planner whose ``plan_values`` is the base class's asks the Engine for its choice in one
query; a subclass that overrides ``plan_values`` takes the NumPy path (``plan_table``,
``plan_values``, ``_best_plan``). The two must decide the same, bit for bit: here the
reference is a subclass whose ``plan_values`` is the base formula, run on random libraries
(many ties: weights and discounts are chosen so that values coincide), on tables with
failures only, on empty tables, and with the re-planning restriction.
"""

import numpy as np
import pytest

import becca_cpp as bc
from becca_cpp._planner_py import PythonPlanner
from becca_cpp.planner import Planner

N_BITS = 12
STATE_BITS = 8           # bits 0..7 describe the state, bit 7 is the goal
COMMAND_BITS = [8, 9, 10, 11]
GOAL_BIT = 7


class ReferencePlanner(Planner):
    """The NumPy path with the base formula (overriding plan_values turns the fast path off)."""

    def plan_values(self, table):
        return super().plan_values(table)


def random_state(rng, p=0.3, commands=True):
    state = np.zeros(N_BITS, dtype=bool)
    state[:STATE_BITS] = rng.random(STATE_BITS) < p
    if commands and rng.random() < 0.8:
        state[rng.choice(COMMAND_BITS)] = True
        if rng.random() < 0.2:  # a two-bit command now and then
            state[rng.choice(COMMAND_BITS)] = True
    return state


def random_engine(rng, n_sequences, current, vary_weights=True):
    """An engine whose library holds random sequences, most of them starting inside ``current``."""
    engine = bc.Engine(N_BITS, max_length=6, drop_threshold=0.01)
    lib = engine.library
    for _ in range(n_sequences):
        length = int(rng.integers(2, 7))
        first = current & (rng.random(N_BITS) < 0.5) if rng.random() < 0.85 else random_state(rng)
        elements = [first] + [random_state(rng) for _ in range(length - 1)]
        sequence_id = lib.add(elements)
        for _ in range(int(rng.integers(0, 3)) if vary_weights else 0):  # weights 1, 2, 3, 0.5, 1.5, ...: many ties
            if rng.random() < 0.6:
                lib.reinforce(sequence_id)
            elif not lib.weaken(sequence_id):
                break
    engine.observe(current, None)
    return engine


def decide(planner, engine, goal, commands, seed):
    state = np.asarray(engine.history()[-1], dtype=bool)
    return planner.choose(engine, state, goal, commands, np.random.default_rng(seed))


def assert_same(fast, reference):
    assert fast.kind == reference.kind
    assert fast.plan == reference.plan
    assert fast.steps_to_goal == reference.steps_to_goal
    assert fast.cancel == reference.cancel
    np.testing.assert_array_equal(fast.command, reference.command)


def planners(discount, failure_weight, min_score, **kwargs):
    params = dict(exploration=0.0, discount=discount, failure_weight=failure_weight, min_score=min_score, **kwargs)
    return Planner(**params), ReferencePlanner(**params)


def python_planners(discount, failure_weight, min_score, **kwargs):
    """The Python rule's fast path and its reference path."""
    params = dict(exploration=0.0, discount=discount, failure_weight=failure_weight, min_score=min_score, **kwargs)
    return PythonPlanner(**params), ReferencePlanner(**params)


PARAMS = [(0.8, 1.0, 0.0), (1.0, 1.0, 0.0), (0.5, 0.0, 0.0), (1.0, 2.0, -0.5), (0.8, 0.5, 0.3)]


def test_the_fast_path_is_taken_only_without_an_override():
    calls = []
    engine = random_engine(np.random.default_rng(0), 30, random_state(np.random.default_rng(1), commands=False))
    goal = bc.Goal(np.eye(N_BITS, dtype=bool)[GOAL_BIT])
    commands = bc.single_bit_commands(np.isin(np.arange(N_BITS), COMMAND_BITS))

    class Spy:
        def __init__(self, engine):
            self._engine = engine

        def __getattr__(self, name):
            if name in ("plan_table", "plan_choice"):
                calls.append(name)
            return getattr(self._engine, name)

    spy = Spy(engine)
    decide(Planner(exploration=0.0), spy, goal, commands, 0)
    decide(ReferencePlanner(exploration=0.0), spy, goal, commands, 0)
    assert calls == ["plan_choice", "plan_table"]


def test_a_subclass_overriding_a_helper_of_the_rule_gets_the_numpy_path():
    # The fast query reproduces _best_plan and _first_commands too: a subclass that changes
    # either must see its method called, not bypassed by the Engine query.
    engine = random_engine(np.random.default_rng(0), 30, random_state(np.random.default_rng(1), commands=False))
    goal = bc.Goal(np.eye(N_BITS, dtype=bool)[GOAL_BIT])
    commands = bc.single_bit_commands(np.isin(np.arange(N_BITS), COMMAND_BITS))
    called = []

    class OwnBest(Planner):
        def _best_plan(self, first_command, values, eligible):
            called.append("_best_plan")
            return super()._best_plan(first_command, values, eligible)

    class OwnFirst(Planner):
        def _first_commands(self, engine, ids):
            called.append("_first_commands")
            return super()._first_commands(engine, ids)

    assert Planner()._fast_query() and not OwnBest()._fast_query() and not OwnFirst()._fast_query()
    for cls in (OwnBest, OwnFirst):
        assert_same(decide(Planner(exploration=0.0), engine, goal, commands, 0),
                    decide(cls(exploration=0.0), engine, goal, commands, 0))
    assert called.count("_best_plan") >= 1 and called.count("_first_commands") >= 1


@pytest.mark.parametrize("discount,failure_weight,min_score", PARAMS)
def test_fast_and_reference_paths_decide_the_same_on_random_libraries(discount, failure_weight, min_score):
    rng = np.random.default_rng(int(discount * 100 + failure_weight * 10))
    commands = bc.single_bit_commands(np.isin(np.arange(N_BITS), COMMAND_BITS))
    kinds = set()
    for trial in range(150):
        current = random_state(rng, p=0.5, commands=bool(rng.random() < 0.5))
        n_sequences = 0 if rng.random() < 0.1 else int(rng.integers(1, 60))
        engine = random_engine(rng, n_sequences, current, vary_weights=trial % 3 != 0)
        mask = np.zeros(N_BITS, dtype=bool)
        draw = rng.random()
        if draw < 0.7:
            mask[GOAL_BIT] = True
        else:  # another bit, or three bits (rarely all in one element: failure-only tables)
            mask[rng.choice(STATE_BITS, size=1 if draw < 0.85 else 3, replace=False)] = True
        goal = bc.Goal(mask)
        native, reference = planners(discount, failure_weight, min_score)
        fast, _ = python_planners(discount, failure_weight, min_score)
        assert native._native is not None and fast._fast_query() and not reference._fast_query()
        a = decide(native, engine, goal, commands, trial)
        f = decide(fast, engine, goal, commands, trial)
        b = decide(reference, engine, goal, commands, trial)
        assert_same(a, b)
        assert_same(f, b)
        kinds.add(a.kind)
        assert not a.command.flags.writeable
        if f.plan is not None:
            # the command returned is the Planner's registered row for those bits
            assert f.command is fast._rows[fast._register(f.command)]
    assert {"follow", "explore_unfamiliar", "explore_no_plan"} <= kinds


def test_plan_choice_scores_equal_numpy_bincount_bit_for_bit():
    rng = np.random.default_rng(5)
    mask = np.isin(np.arange(N_BITS), COMMAND_BITS)
    checked = command_ties = plan_ties = uncounted = 0
    for trial in range(200):
        current = random_state(rng, p=0.5, commands=False)
        if trial % 3 == 0:  # few sequences of weight 1, every value 1 or 0: tied commands
            engine = random_engine(rng, int(rng.integers(2, 8)), current, vary_weights=False)
            planner = Planner(discount=1.0, failure_weight=0.0)
        else:
            engine = random_engine(rng, int(rng.integers(0, 80)), current)
            planner = Planner(discount=float(rng.choice([0.3, 0.8, 0.9, 1.0])), failure_weight=float(rng.random() * 2))
        goal = bc.Goal(np.eye(N_BITS, dtype=bool)[GOAL_BIT])
        max_steps = None if rng.random() < 0.5 else int(rng.integers(0, 6))
        matches, reaching, chosen = engine.plan_choice(goal, mask, planner._discount_power,
                                                       planner.failure_weight, max_steps)
        # counts=False (re-planning): the same choice; reaching is None only when nothing is eligible.
        only = engine.plan_choice(goal, mask, planner._discount_power, planner.failure_weight, max_steps, False)
        assert only[0] == matches and repr(only[2]) == repr(chosen)
        table = engine.plan_table(goal, include_failures=True)
        assert matches == table["id"].size
        assert reaching == int(table["reaches_goal"].sum())
        eligible = table["reaches_goal"] & (table["steps_to_goal"] < (max_steps if max_steps is not None else 99))
        if only[1] is None:
            assert max_steps is not None and not eligible.any()
        else:
            assert only[1] == reaching
        uncounted += only[1] is None
        if not eligible.any():
            assert chosen is None
            continue
        firsts = [np.asarray(engine.library.sequence(int(i))[1], dtype=bool)[COMMAND_BITS].tobytes()
                  for i in table["id"]]
        index = {key: n for n, key in enumerate(dict.fromkeys(firsts))}
        first = np.array([index[key] for key in firsts])
        values = planner.plan_values(table)
        scores = np.bincount(first, weights=values)
        candidates = first[eligible]
        best = candidates[np.argmax(scores[candidates])]
        among = np.flatnonzero(eligible & (first == best))
        row = among[np.argmax(values[among])]
        command_ties += len(set(candidates[scores[candidates] == scores[best]].tolist())) > 1
        plan_ties += int((values[among] == values[row]).sum()) > 1
        command, plan, steps, score, value = chosen
        assert command[COMMAND_BITS].tobytes() == firsts[row] and not command[~mask].any()
        assert (plan, steps) == (int(table["id"][row]), int(table["steps_to_goal"][row]))
        assert score.hex() == float(scores[best]).hex() and value.hex() == float(values[row]).hex()
        checked += 1
    assert checked > 50 and command_ties > 5 and plan_ties > 5 and uncounted > 5, (checked, command_ties, plan_ties,
                                                                                     uncounted)


def test_failure_only_and_empty_tables():
    commands = bc.single_bit_commands(np.isin(np.arange(N_BITS), COMMAND_BITS))
    rng = np.random.default_rng(9)
    current = random_state(rng, p=0.6, commands=False)
    engine = random_engine(rng, 40, current)
    never = bc.Goal(np.eye(N_BITS, dtype=bool)[GOAL_BIT] | np.eye(N_BITS, dtype=bool)[0])  # never with no goal
    no_goal = bc.Goal(np.ones(N_BITS, dtype=bool))  # all bits: no stored element has them all
    for goal in (never, no_goal):
        table = engine.plan_table(goal, include_failures=True)
        if table["reaches_goal"].any():
            continue
        matches, reaching, chosen = engine.plan_choice(goal, commands.any(axis=0), Planner()._discount_power, 1.0)
        assert (matches, reaching, chosen) == (table["id"].size, 0, None) and matches > 0
        fast, reference = planners(0.8, 1.0, 0.0)
        assert_same(decide(fast, engine, goal, commands, 0), decide(reference, engine, goal, commands, 0))
        assert fast.last_decision == "explore_no_plan"
    empty = bc.Engine(N_BITS)
    empty.observe(current, None)
    goal = bc.Goal(np.eye(N_BITS, dtype=bool)[GOAL_BIT])
    assert empty.plan_choice(goal, commands.any(axis=0), Planner()._discount_power) == (0, 0, None)
    fast, reference = planners(0.8, 1.0, 0.0)
    assert_same(decide(fast, empty, goal, commands, 0), decide(reference, empty, goal, commands, 0))
    assert fast.last_decision == "explore_unfamiliar"


@pytest.mark.parametrize("discount,failure_weight,min_score", PARAMS)
def test_replanning_restriction_agrees(discount, failure_weight, min_score):
    rng = np.random.default_rng(int(discount * 1000 + failure_weight * 7) + 1)
    commands = bc.single_bit_commands(np.isin(np.arange(N_BITS), COMMAND_BITS))
    goal = bc.Goal(np.eye(N_BITS, dtype=bool)[GOAL_BIT])
    replaced = kept = 0
    for trial in range(150):
        current = random_state(rng, p=0.5, commands=False)
        engine = random_engine(rng, int(rng.integers(1, 60)), current)
        fast, reference = python_planners(discount, failure_weight, min_score, replan=True)
        for planner in (fast, reference):
            planner._bind(engine, commands)
        remaining = int(rng.integers(0, 7))
        for planner in (fast, reference):
            planner._follow_steps = remaining  # engine.steps_followed is 0: `remaining` steps to go
        a = fast._replan(engine, goal)
        b = reference._replan(engine, goal)
        assert (a is None) == (b is None)
        assert fast._follow_steps == reference._follow_steps and fast.replans == reference.replans
        if a is None:
            kept += 1
            continue
        replaced += 1
        assert_same(a, b)
        assert a.cancel and a.steps_to_goal < remaining
    assert replaced > 20 and kept > 20


@pytest.mark.parametrize("world_name", ["corridor", "grid_noisy", "taxi"])
def test_agents_with_either_path_run_the_same(world_name):
    from becca_cpp import worlds

    if world_name == "taxi":  # a Gymnasium world
        pytest.importorskip("gymnasium")

    traces = []
    for planner in (Planner, ReferencePlanner):
        world = worlds.make(world_name, seed=4)
        agent = bc.Agent.for_world(world, seed=4, planner=planner)
        state = world.reset(seed=4)
        trace = []
        for _ in range(1500):
            command = agent.step(state)
            trace.append((np.asarray(command, dtype=bool).tobytes(), agent.last_decision, agent.planner.last_plan_id))
            state = world.step(command)
        traces.append((trace, agent.engine.to_bytes()))
    assert traces[0] == traces[1]
    assert any(kind == "follow" for _, kind, _ in traces[0][0])


def test_plan_choice_bad_arguments():
    engine = bc.Engine(N_BITS)
    goal = bc.Goal(np.eye(N_BITS, dtype=bool)[GOAL_BIT])
    mask = np.isin(np.arange(N_BITS), COMMAND_BITS)
    powers = Planner()._discount_power
    with pytest.raises(RuntimeError):
        engine.plan_choice(goal, mask, powers)  # nothing observed yet
    engine.library.add([np.zeros(N_BITS, dtype=bool), np.eye(N_BITS, dtype=bool)[GOAL_BIT]])
    engine.observe(np.zeros(N_BITS, dtype=bool), None)
    with pytest.raises(ValueError, match="discount_power"):
        engine.plan_choice(goal, mask, powers[:1])  # the plan needs index 1
    with pytest.raises(ValueError, match="discount_power"):
        engine.plan_choice(goal, mask, np.ones((2, 17)))
    with pytest.raises(ValueError, match="max_steps"):
        engine.plan_choice(goal, mask, powers, 1.0, -1)
    with pytest.raises(TypeError, match="max_steps"):
        engine.plan_choice(goal, mask, powers, 1.0, 2.5)
    with pytest.raises(ValueError, match="max_steps"):
        engine.plan_choice(goal, mask, powers, 1.0, 2 ** 70)
    assert engine.plan_choice(goal, mask, powers, 1.0, np.int64(1))[2] is None  # 1 step is not < 1
    with pytest.raises(ValueError, match="command_mask"):
        engine.plan_choice(goal, mask[:-1], powers)
    matches, reaching, chosen = engine.plan_choice(goal, mask, powers)
    assert (matches, reaching) == (1, 1) and chosen[1:3] == (0, 1) and chosen[3] == 1.0


@pytest.mark.parametrize("command_bits", [[8, 9, 10, 11], [1, 4, 9, 11]])
def test_loaded_plans_register_each_elements_command(command_bits):
    # _load_plan cuts every element's command bits from one copy of the sequence (from the rows
    # when the command bits are one run): the same indices as registering element by element,
    # and the first element cached as a copy.
    rng = np.random.default_rng(11)
    engine = bc.Engine(N_BITS)
    mask = np.isin(np.arange(N_BITS), command_bits)
    ids = [engine.library.add(rng.random((int(rng.integers(2, 6)), N_BITS)) < 0.5) for _ in range(40)]
    engine.observe(np.zeros(N_BITS, dtype=bool), None)
    planner = PythonPlanner()
    planner._bind(engine, bc.single_bit_commands(mask))
    assert (planner._command_span is not None) == (command_bits == [8, 9, 10, 11])
    reference = PythonPlanner()
    reference._bind(engine, bc.single_bit_commands(mask))
    for sequence_id in ids:
        elements = engine.library.sequence(sequence_id)
        loaded = planner._load_plan(sequence_id)
        expected = tuple(reference._register(element) for element in elements)
        assert [planner._rows[i].tobytes() for i in loaded] == [reference._rows[i].tobytes() for i in expected]
        first = planner._first_of(sequence_id)
        assert np.array_equal(first, elements[0]) and first.base is None
    assert len(planner._rows) > 4  # commands beyond the action set's were registered
    with pytest.raises(KeyError):
        planner._first_of(10 ** 9)


@pytest.mark.parametrize("power,failure_weight,match", [
    (float("nan"), 1.0, "discount_power"), (float("inf"), 1.0, "discount_power"),
    (0.8, float("nan"), "failure_weight"), (0.8, float("inf"), "failure_weight"), (0.8, -1.0, "failure_weight"),
])
def test_plan_choice_refuses_values_that_would_make_every_score_nan(power, failure_weight, match):
    commands = bc.single_bit_commands(np.isin(np.arange(N_BITS), COMMAND_BITS))
    rng = np.random.default_rng(9)
    engine = random_engine(rng, 40, random_state(rng, p=0.6, commands=False))
    goal = bc.Goal(np.eye(N_BITS, dtype=bool)[GOAL_BIT])
    powers = np.array(Planner()._discount_power)
    powers[1] = power
    with pytest.raises(ValueError, match=match):
        engine.plan_choice(goal, commands.any(axis=0), powers, failure_weight)


@pytest.mark.parametrize("discount", [0.8, 0.5, 0.95, 1.0, 0.3, 0.123456789])
def test_the_cpp_rule_weighs_with_numpys_discount_table(discount):
    # NumPy's power may differ from the C library's pow in the last bit (SIMD code): bc.Planner
    # hands its NumPy table to the C++ rule, which otherwise computes std::pow.
    planner = Planner(discount=discount)
    assert planner._native.discount_power == planner._discount_power.tolist()
    assert bc._core.Planner(bc.Decision, discount=discount).discount_power == [discount ** (k - 1.0) for k in range(17)]
