"""The reaching experiment (``becca reach``): a short seeded run, its files, the claim checks."""

import csv
import json

import numpy as np
import pytest

import becca_cpp as bc
from becca_cpp.experiments import reach
from becca_cpp.experiments.reach import Protocol, claim_checks, run_experiment

PNG_MAGIC = b"\x89PNG\r\n\x1a\n"


@pytest.fixture(scope="module")
def short_run(tmp_path_factory):
    """S-Learning (paper-literal and with context projection) and random exploration, 2 seeds,
    600 iterations each (scale 0.03: 20 blocks of 30), in this process, with figures."""
    out = tmp_path_factory.mktemp("reach")
    protocol = Protocol.paper(scale=0.03)
    summary = run_experiment(["paper", "slc", "random"], [0, 1], out, protocol, workers=1, progress=False,
                             figures=True, command_line=["test"])
    return out, protocol, summary


def _csv_rows(path):
    with open(path, newline="") as f:
        return list(csv.DictReader(f))


def test_scaled_protocol_keeps_the_papers_blocks():
    protocol = Protocol.paper(scale=0.03)
    assert protocol.block == 30
    assert [(e.name, e.task, e.iterations) for e in protocol.epochs] == [("A1", "A", 300), ("B", "B", 150),
                                                                          ("A2", "A", 150)]
    assert protocol.block_epochs() == ["A1"] * 10 + ["B"] * 5 + ["A2"] * 5
    full = Protocol.paper()
    assert full.iterations == 20_000 and full.block == 1000 and full.n_blocks == 20


def test_protocol_rejects_epochs_that_are_not_whole_blocks():
    with pytest.raises(ValueError, match="multiple of the block length"):
        Protocol.paper(scale=1.0, block=3000)
    with pytest.raises(ValueError, match="scale"):
        Protocol.paper(scale=0.0)


def test_output_folder_holds_every_file(short_run):
    out, _, summary = short_run
    for name in ("results.csv", "goals_per_block.csv", "summary.json", "hand_paths.json", "fig2_arm.png",
                 "fig3_hand_paths.png", "fig4_goals_per_block.png", "engines/paper-seed0.becca",
                 "engines/paper-seed1.becca", "engines/slc-seed0.becca", "engines/slc-seed1.becca"):
        assert (out / name).is_file(), name
    for name in ("fig2_arm.png", "fig3_hand_paths.png", "fig4_goals_per_block.png"):
        assert (out / name).read_bytes()[:8] == PNG_MAGIC
    assert not list(out.glob("*.tmp")) and not list(out.glob(".*"))  # no temporary files left
    assert not list(out.parent.glob(f".{out.name}.*"))  # the staging folder became the output


def test_goals_per_block_csv_is_the_long_table_pivoted_to_agent_seed_and_block(short_run):
    out, protocol, summary = short_run
    table = _csv_rows(out / "results.csv")
    assert {r["experiment"] for r in table} == {"reach"} and {r["phase"] for r in table} == {"run"}
    assert len(table) == 3 * 2 * protocol.n_blocks  # one row per (agent, seed, block)
    view = {(r["agent"], r["seed"], r["block"]): (r["epoch"], r["first_iteration"], r["goals"]) for r in table}
    assert len(view) == len(table)
    goals_csv = {(r["agent"], r["seed"], r["block"]): (r["epoch"], r["first_iteration"], r["goals"])
                 for r in _csv_rows(out / "goals_per_block.csv")}
    assert view == goals_csv
    assert summary["files"]["table"] == "results.csv"


def test_csv_counts_agree_with_the_summary(short_run):
    out, protocol, summary = short_run
    rows = _csv_rows(out / "goals_per_block.csv")
    assert len(rows) == 3 * 2 * protocol.n_blocks  # agents x seeds x blocks
    for agent in ("paper", "slc", "random"):
        per_seed = {s: [int(r["goals"]) for r in rows if r["agent"] == agent and int(r["seed"]) == s] for s in (0, 1)}
        mean = np.mean([per_seed[0], per_seed[1]], axis=0)
        np.testing.assert_allclose(summary["results"][agent]["goals_per_block_mean"], mean.round(3))
        for counts in per_seed.values():
            assert len(counts) == protocol.n_blocks
            assert all(0 <= c <= protocol.block for c in counts)
    epochs = [r["epoch"] for r in rows if r["agent"] == "paper" and r["seed"] == "0"]
    assert epochs == protocol.block_epochs()


def test_summary_records_parameters_versions_seeds_and_claims(short_run):
    out, protocol, _ = short_run
    summary = json.loads((out / "summary.json").read_text())
    assert summary["protocol"] == protocol.to_dict()
    assert summary["seeds"] == [0, 1]
    assert summary["versions"]["becca_cpp"] == bc.__version__
    assert summary["targets_m"]["B"] == [list(t) for t in bc.SUBTASK_B]
    sl = summary["results"]["paper"]
    assert "engine" in sl["parameters"] and sl["parameters"]["engine"]["max_length"] == 5
    claims = sl["claims"]
    assert claims["evaluated"] is True
    for key in ("1_quick_rise_in_A1", "2_B_drops_then_learns_faster_and_higher",
                "3_A2_starts_above_end_of_A1", "4_single_instance_learns_both"):
        # Two seeds are too few for a verdict; the summary says so and still stores n and p.
        assert claims[key]["holds"] is None
        assert claims[key]["n"] == 2
        assert "not tested" in claims[key]["verdict"]
    assert claims["4_single_instance_learns_both"]["reference"] == "baseline"  # random ran too
    assert sl["engine_files"] == ["engines/paper-seed0.becca", "engines/paper-seed1.becca"]


def test_s_learning_learns_during_the_run(short_run):
    out, protocol, summary = short_run
    sl = summary["results"]["paper"]
    rows = _csv_rows(out / "goals_per_block.csv")
    for i, seed in enumerate(sl["seeds"]):
        goals = sum(int(r["goals"]) for r in rows if r["agent"] == "paper" and int(r["seed"]) == seed)
        library_sizes = sl["memory_per_block"][i]
        # A goal reached without a plan stores the sequence that led to it: no goal, no memory.
        assert (library_sizes[-1] > 0) == (goals > 0)
        # The saved engine is the one that learned.
        engine = bc.Engine.load(str(out / "engines" / f"paper-seed{seed}.becca"))
        assert len(engine.library) == library_sizes[-1]
    # Over both seeds something was learned: the library grew from empty.
    assert max(sizes[-1] for sizes in sl["memory_per_block"]) > 0


def test_slc_is_context_projection_and_sl_stays_paper_literal(short_run):
    out, _, summary = short_run
    sl, slc = summary["results"]["paper"], summary["results"]["slc"]
    assert "context" not in sl["parameters"]
    assert slc["parameters"]["engine"]["max_length"] == reach.SLC_MAX_LENGTH
    world = bc.ArmWorld(seed=0)
    mask = bc.Agent.context_mask_for(world, reach.SLC_CONTEXT)
    assert slc["parameters"]["context"]["bits"] == int(mask.sum())
    assert slc["engine_files"] == ["engines/slc-seed0.becca", "engines/slc-seed1.becca"]
    assert slc["claims"]["evaluated"] is True
    projected = {"paper": 0, "slc": 0}
    for agent in projected:
        for i, seed in enumerate(summary["results"][agent]["seeds"]):
            engine = bc.Engine.load(str(out / "engines" / f"{agent}-seed{seed}.becca"))
            assert len(engine.library) == summary["results"][agent]["memory_per_block"][i][-1]
            firsts = np.array([engine.library.sequence(k)[0] for k in engine.library.ids()],
                              dtype=bool).reshape(-1, world.n_bits)
            projected[agent] += int((~(firsts & ~mask).any(axis=1)).sum())  # first element inside the mask
    # Only slc stores sequences whose first element holds nothing but context bits.
    assert projected["paper"] == 0 and projected["slc"] > 0


def test_hand_paths_are_reaches_that_end_on_the_target(short_run):
    out, _, _ = short_run
    paths = json.loads((out / "hand_paths.json").read_text())
    found = 0
    for agent in paths.values():
        for stages in agent.values():
            for items in stages.values():
                for p in items:
                    hand = np.array(p["hand"])
                    assert hand.shape == (p["movements"] + 1, 2)
                    assert np.hypot(*(hand[-1] - p["target"])) < 0.04  # the reach ends within 4 cm
                    found += 1
    assert found > 0


def test_worker_processes_give_the_same_counts_as_one_process(tmp_path):
    protocol = Protocol.paper(scale=0.01)
    one = run_experiment(["random"], [3, 4], tmp_path / "one", protocol, workers=1, progress=False, figures=False)
    two = run_experiment(["random"], [3, 4], tmp_path / "two", protocol, workers=2, progress=False, figures=False)
    assert ((tmp_path / "one" / "goals_per_block.csv").read_text()
            == (tmp_path / "two" / "goals_per_block.csv").read_text())
    assert one["results"]["random"]["goals_per_block_mean"] == two["results"]["random"]["goals_per_block_mean"]


# ---------------------------------------------------------------------------------------------
# Claim checks on made-up curves (seeds x 20 blocks of the paper's protocol)


def _curves(a1, b, a2, seeds=5, noise=0.0, seed=0):
    rng = np.random.default_rng(seed)
    base = np.concatenate([a1, b, a2]).astype(float)
    return base + rng.normal(0.0, noise, size=(seeds, base.size))


def test_claims_hold_for_a_curve_shaped_like_the_papers_fig4():
    a1 = [5, 20, 35, 50, 60, 66, 68, 70, 71, 72]   # quick rise over 6 blocks, then slower
    b = [40, 65, 80, 88, 92]                         # drop, then faster and higher than A1
    a2 = [85, 88, 90, 91, 92]                        # starts above A1's end
    claims = claim_checks(_curves(a1, b, a2, noise=2.0), Protocol.paper(),
                          baseline=_curves([3] * 10, [3] * 5, [3] * 5, noise=1.0, seed=1))
    for key in ("1_quick_rise_in_A1", "2_B_drops_then_learns_faster_and_higher",
                "3_A2_starts_above_end_of_A1", "4_single_instance_learns_both"):
        assert claims[key]["holds"], key


def test_claims_fail_for_a_learner_that_has_to_start_over():
    a1 = [5, 10, 15, 20, 25, 30, 35, 40, 45, 50]     # steady, no slowing
    b = [5, 10, 15, 20, 25]                          # relearns B from scratch, no faster
    a2 = [5, 10, 15, 20, 25]                         # forgot A
    claims = claim_checks(_curves(a1, b, a2, noise=1.0), Protocol.paper())
    assert not claims["1_quick_rise_in_A1"]["holds"]
    assert not claims["2_B_drops_then_learns_faster_and_higher"]["holds"]
    assert not claims["3_A2_starts_above_end_of_A1"]["holds"]


def test_a_difference_within_the_seed_to_seed_spread_does_not_count():
    rng = np.random.default_rng(7)
    goals = rng.normal(50.0, 10.0, size=(6, 20))  # pure noise, no learning at all
    goals[:, 15] = goals[:, 9] + np.array([8.0, -7.0, 6.0, -5.0, 2.0, -1.0])  # A2 vs A1: mean +0.5
    claims = claim_checks(goals, Protocol.paper())
    entry = claims["3_A2_starts_above_end_of_A1"]["first_A2_minus_last_A1"]
    assert entry["mean"] > 0 and entry["holds"] is False
    assert entry["p"] > 0.3


def test_every_claim_part_stores_a_one_sided_t_test_with_its_p_value_and_n():
    from scipy import stats
    rng = np.random.default_rng(3)
    goals = rng.poisson(3.0, size=(10, 20)).astype(float)
    claims = claim_checks(goals, Protocol.paper())
    part = claims["3_A2_starts_above_end_of_A1"]["first_A2_minus_last_A1"]
    difference = goals[:, 15] - goals[:, 9]
    expected = stats.ttest_1samp(difference, 0.0, alternative="greater").pvalue
    assert part["n"] == 10 and part["p"] == pytest.approx(expected, rel=1e-3)
    assert part["holds"] is bool(expected < 0.05)
    claim = claims["2_B_drops_then_learns_faster_and_higher"]
    parts = [v for v in claim.values() if isinstance(v, dict)]
    assert claim["p"] == max(v["p"] for v in parts)  # all parts must hold: the largest p decides
    assert claim["n"] == 10


def test_fewer_than_five_seeds_give_no_verdict():
    a1 = [5, 20, 35, 50, 60, 66, 68, 70, 71, 72]
    claims = claim_checks(_curves(a1, [40, 65, 80, 88, 92], [85, 88, 90, 91, 92], seeds=4, noise=2.0),
                          Protocol.paper())
    claim = claims["1_quick_rise_in_A1"]
    assert claim["holds"] is None and claim["n"] == 4
    assert "at least 5" in claim["verdict"]


def test_the_random_agent_gets_no_verdict_with_two_seeds_in_the_report(short_run):
    _, _, summary = short_run
    text = reach.report(summary)
    assert "holds" not in text.replace("does not hold", "")  # no verdict at all with 2 seeds
    assert "claims: none tested (2 seed(s))" in text
    assert "a claim needs at least 5 seeds" in text


def test_the_report_of_a_short_run_says_it_is_too_short_and_names_the_claims_in_words(short_run):
    _, _, summary = short_run
    text = reach.report(summary)
    assert "Too short to show learning: this run has 600 iterations, the paper's protocol 20,000" in text
    for statement, _ in reach.CLAIMS.values():
        assert statement in text


def test_the_report_of_a_full_length_run_gives_each_claim_in_words_with_its_verdict():
    protocol = Protocol.paper()
    summary = {"protocol": protocol.to_dict(), "seeds": list(range(5)), "wall_seconds": 1.0, "files": {},
               "results": {"paper": {"label": "S-Learning", "seconds_per_seed": [1.0], "goals_per_block_mean": [0.0],
                                     "epoch_mean_goals_per_block": {"A1": 0.0},
                                     "claims": claim_checks(_curves([5, 20, 35, 50, 60, 66, 68, 70, 71, 72],
                                                                    [40, 65, 80, 88, 92], [85, 88, 90, 91, 92],
                                                                    seeds=5, noise=2.0), protocol)}}}
    text = reach.report(summary)
    assert "Too short" not in text and "No claim verdicts" not in text
    claims = summary["results"]["paper"]["claims"]
    for key, (statement, _) in reach.CLAIMS.items():
        number = key.split("_")[0]
        assert f"    {number}. {statement}: {claims[key]['verdict']} (p " in text


def test_the_summary_defines_the_claims_in_words(short_run):
    _, _, summary = short_run
    definition = summary["claims_definition"]
    assert set(definition) == {"source", *reach.CLAIMS}
    for key, (statement, measured) in reach.CLAIMS.items():
        assert definition[key] == {"statement": statement, "measured": measured}
        assert summary["results"]["paper"]["claims"][key]["statement"] == statement


def test_agent_seeds_differ_between_agents_and_seeds():
    # default_rel shares the default's stream on purpose (the two differ only by the prior);
    # every other agent has a seed of its own.
    own = [a for a in reach.AGENTS if a != "default_rel"]
    seeds = {reach.agent_seed(s, a) for s in range(3) for a in own}
    assert len(seeds) == 3 * len(own)
    assert all(reach.agent_seed(s, "default_rel") == reach.agent_seed(s, "default") for s in range(3))


def test_jobs_start_longest_first_and_keep_the_seed_order_within_an_agent():
    protocol = Protocol.paper(scale=0.01)
    jobs = [reach.Job(a, s, protocol) for a in ("random", "paper", "oracle", "slc") for s in (0, 1)]
    order = [(j.agent, j.seed) for j in reach._longest_first(jobs)]
    assert order == [("slc", 0), ("slc", 1), ("paper", 0), ("paper", 1), ("oracle", 0), ("oracle", 1),
                     ("random", 0), ("random", 1)]
    # a longer protocol outweighs a costlier agent
    long_random = reach.Job("random", 5, Protocol.paper(scale=0.1))
    assert reach._longest_first(jobs + [long_random])[0] is long_random


def test_a_jobs_result_does_not_depend_on_the_jobs_run_before_it():
    protocol = Protocol.paper(scale=0.01)
    jobs = [reach.Job(a, 2, protocol, record_paths=False) for a in ("paper", "oracle", "qlearning")]
    fields = ("goals_per_block", "memory_per_block", "explore_fraction_per_block")

    def results(order):
        return {j.agent: [reach.run_job(j)[f] for f in fields] for j in order}

    forward = results(jobs)
    assert sum(forward["oracle"][0]) > 0
    assert forward == results(reversed(jobs))


def test_every_agent_has_a_cost_estimate():
    assert set(reach._AGENT_MS) == set(reach.AGENTS)
