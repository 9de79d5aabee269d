"""The ceiling (issue 36): the search agent, its bound, the comparisons against it, the protocols."""

import math
import subprocess
import sys
import warnings

import numpy as np
import pytest

import becca_cpp as bc
from becca_cpp.arm.kinematics import arm_kinematics
from becca_cpp.baselines.ceiling import CeilingAgent, elbow_gap, reach_movement_bound
from becca_cpp.experiments import protocols, reach, vs_ceiling


def _run(world, agent, n):
    state = world.state
    reached = []
    for _ in range(n):
        state = world.step(agent.step(state)[:16])
        reached.append(bool(world.info["reached"]))
    return np.array(reached)


def test_bad_parameters_are_value_errors():
    world = bc.ArmWorld(seed=0)
    for kwargs in ({"max_depth": 0}, {"max_depth": 2.5}, {"margin": -0.1}, {"margin": 0.04},
                   {"residual_bound": -1.0}, {"residual_bound": math.inf}, {"memo_resolution": 0.0}):
        with pytest.raises(ValueError):
            CeilingAgent(world, **kwargs)


@pytest.mark.parametrize("task", ["A", "B"])
def test_pruned_search_finds_what_the_exhaustive_search_finds(task):
    # From two states the ceiling starts reaches from, the pruned search (the default residual
    # bound) and the search without pruning return sequences of the same length.
    world = bc.ArmWorld(seed=11)
    world.set_task(reach.task_targets(task))
    world.reset(seed=11)
    agent = CeilingAgent(world)
    exhaustive = CeilingAgent(world, residual_bound=None, max_depth=4 if task == "A" else 4)
    reached = _run(world, agent, 40)
    assert reached.sum() >= 6
    for _ in range(2):
        _run(world, agent, 1)
        while not world.info["reached"]:
            _run(world, agent, 1)
        node = agent._real_state()
        target, following = agent._targets()
        pruned = agent.search(node, target, following)
        full_agent = exhaustive if task == "A" else CeilingAgent(world, residual_bound=None, max_depth=3)
        full = full_agent.search(node, target, following)
        if task == "A":
            assert pruned is not None and full is not None and len(pruned) == len(full) == 3
        else:
            # B: no 3-movement sequence exists from these states (exhaustive); the pruned search
            # needs 4.
            assert full is None and pruned is not None and len(pruned) == 4


def test_ceiling_reaches_every_third_movement_in_A_and_replans_rarely():
    world = bc.ArmWorld(seed=10)
    world.reset(seed=10)
    agent = CeilingAgent(world)
    reached = _run(world, agent, 600)
    ends = np.flatnonzero(reached)
    assert np.all(np.diff(ends[2:]) == 3)
    assert agent.stats["mispredicted"] == 0 and agent.stats["fallbacks"] == 0
    assert agent.stats["searches"] < 20 and agent.stats["memo_hits"] > 150


def test_a_failed_search_is_kept_in_the_memo():
    # max_depth 1 cannot reach A's first target from the start posture: the first step searches
    # and falls back to the equilibrium planner; asked again from the same state, the agent looks
    # the failure up instead of searching again, and issues the same command.
    world = bc.ArmWorld(seed=10)
    world.reset(seed=10)
    agent = CeilingAgent(world, max_depth=1)
    first = agent.step(world.state)
    assert agent.stats == {**agent.stats, "searches": 1, "fallbacks": 1, "memo_hits": 0}
    second = agent.step(world.state)
    assert agent.stats["searches"] == 1 and agent.stats["fallbacks"] == 2 and agent.stats["memo_hits"] == 1
    np.testing.assert_array_equal(first, second)


def test_elbow_gap_and_the_bound():
    world = bc.ArmWorld()
    gap_a = math.degrees(elbow_gap(world, *bc.SUBTASK_A))
    gap_b = math.degrees(elbow_gap(world, *bc.SUBTASK_B))
    assert 39.5 < gap_a < 40.0 and 43.5 < gap_b < 44.0
    # Hand-computed: r(e)^2 = l1^2 + l2^2 + 2 l1 l2 cos e at the two ends of the gap of A.
    k = arm_kinematics(world)
    d_near = float(np.hypot(*(np.array(bc.SUBTASK_A[0]) - k.shoulder)))
    e = math.acos(((d_near + 0.04) ** 2 - 0.33 ** 2 - 0.34 ** 2) / (2 * 0.33 * 0.34))
    assert math.isclose(math.degrees(e), 126.3, abs_tol=0.1)
    assert elbow_gap(world, (0.0, 0.30), (0.0, 0.31)) == 0.0
    gap = math.radians(39.8)
    assert reach_movement_bound(gap, [math.radians(21), math.radians(39)]) == \
        {"min_movements_per_reach": 3, "max_goals_per_block": 334}
    assert reach_movement_bound(gap, [math.radians(21), math.radians(41)])["min_movements_per_reach"] == 2


def test_ratios_excesses_and_kept_fractions():
    goals = np.array([[10, 20, 30, 12], [5, 10, 20, 10]], float)
    ceiling = np.array([[20, 20, 30, 20], [10, 10, 20, 10]], float)
    ratio = vs_ceiling.ratios(goals, ceiling)
    assert ratio.tolist() == [[0.5, 1.0, 1.0, 0.6], [0.5, 1.0, 1.0, 1.0]]
    with pytest.raises(ValueError):
        vs_ceiling.ratios(goals, ceiling[:, :3])
    with pytest.raises(ValueError):
        vs_ceiling.ratios(goals, np.zeros_like(ceiling))
    kept = vs_ceiling.kept_fractions(ratio, [("A1", slice(0, 2)), ("B", slice(2, 3)), ("A2", slice(3, 4))])
    assert [c["kept_per_seed"] for c in kept["changes"]] == [[1.0, 1.0], [0.6, 1.0]]
    assert kept["rising_last_minus_first"]["mean"] == -0.2
    excess = vs_ceiling.ceiling_excesses({"x": {0: [21, 22, 30, 20]}}, {0: [20, 20, 30, 20]}, ["A1", "A1", "B", "A2"])
    assert [(e["block"], e["beyond_phase"]) for e in excess] == [(1, False), (2, True)]
    text = vs_ceiling.excess_text(excess)
    assert "1 block(s)" in text and "block 2" in text and "block 1 " not in text
    assert vs_ceiling.excess_text(excess[:1]) is None


def test_protocols():
    assert reach.Protocol.named("paper") == reach.Protocol.paper()
    assert reach.Protocol.named("paper", 0.1) == reach.Protocol.paper(0.1)
    changes = reach.Protocol.named("changes", scale=0.1)
    assert changes.block == 100 and changes.name == "changes"
    assert [e.task for e in changes.epochs] == ["A", "B", "L10", "R20", "N5", "A"]
    assert all(e.iterations // changes.block >= 3 for e in changes.epochs)
    with pytest.raises(ValueError, match="unknown protocol"):
        reach.Protocol.named("nope")
    with pytest.raises(ValueError, match="task must be one of"):
        reach.Protocol((reach.Epoch("X", "Z", 1000),))
    assert tuple(map(tuple, bc.SUBTASK_A)) == protocols.TASKS["A"]
    assert tuple(map(tuple, bc.SUBTASK_B)) == protocols.TASKS["B"]
    k = arm_kinematics(bc.ArmWorld())
    for name, targets in protocols.TASKS.items():
        assert all(k.inverse(t) for t in targets), name  # every target inside the joint ranges


def test_cli_refuses_an_unknown_protocol(tmp_path):
    result = subprocess.run([sys.executable, "-m", "becca_cpp", "reach", "--protocol", "nope", "--out",
                             str(tmp_path / "x")], capture_output=True, text=True)
    assert result.returncode == 2 and "--protocol" in result.stderr


def test_no_agent_exceeds_the_ceiling_on_a_few_seeds(tmp_path):
    # Small scale (blocks of 100 movements), three seeds: the oracle (in the ceiling's 3- and
    # 4-movement cycles), the default agent and random. No block more than the phase allowance
    # above the ceiling's on the same seed; the strict count is reported in summary.json.
    protocol = reach.Protocol.paper(scale=0.1)
    with warnings.catch_warnings():
        warnings.simplefilter("error", reach.CeilingExceeded)
        summary = reach.run_experiment(["ceiling", "oracle", "default", "random"], [10, 11, 12], tmp_path / "out",
                                       protocol, workers=1, progress=False, figures=False)
    assert summary["ceiling_in_run"]
    assert not [e for e in summary["ceiling_exceeded"] if e["beyond_phase"]]
    ceiling = np.array(summary["results"]["ceiling"]["goals_per_block_mean"])
    assert ceiling.min() >= 24  # at least one reach every 4 movements in every block
    for name, entry in summary["results"].items():
        assert "claims_vs_ceiling" in entry and entry["claims_vs_ceiling"]["evaluated"]
        assert "kept_vs_ceiling" in entry
    assert summary["results"]["ceiling"]["goals_per_block_vs_ceiling_mean"] == [1.0] * 20
    assert "claims vs ceiling" in reach.report(summary)


def test_sweeps_take_the_protocol_option():
    from becca_cpp.sweep.kinds import get_kind
    from becca_cpp.sweep.spec import SpecError
    reach_options = reach.protocol_options
    kind = get_kind("reach")
    assert kind.resolve_options({}) == {"scale": 1.0}  # the paper's: no protocol key, keys unchanged
    assert kind.resolve_options({"protocol": "changes"})["protocol"] == "changes"
    with pytest.raises(SpecError):
        kind.resolve_options({"protocol": "nope"})
    assert reach_options(reach.Protocol.named("changes", 0.1)) == {"scale": 0.1, "protocol": "changes"}
    assert reach_options(reach.Protocol.paper(0.1)) == {"scale": 0.1}


def test_the_model_copy_predicts_the_real_arm_within_the_margin():
    # The ceiling's model is put at the real arm's angles, rates and equilibrium; the bodies'
    # micrometre drift is not copied. Over 300 random movements its hand ends well within the
    # 0.2 mm margin of the real world's (docs/results.md measured 14 um over 5,000).
    world = bc.ArmWorld(seed=3)
    world.reset(seed=3)
    agent = CeilingAgent(world)
    rng = np.random.default_rng(0)
    worst = 0.0
    for _ in range(300):
        c = int(rng.integers(len(agent.commands)))
        (q, dq, eq), _, _ = agent._simulate(agent._real_state(), c)
        predicted = np.asarray(agent._model.info["hand"], dtype=float)
        world.step(agent._bits[c])
        worst = max(worst, float(np.abs(predicted - world.info["hand"]).max()))
        assert np.allclose(q, world.info["joint_angles"], atol=1e-3)
    assert 0.0 < worst < agent.margin / 2  # not exact (the drift), but far inside the margin
