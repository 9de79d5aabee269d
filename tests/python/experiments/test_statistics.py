"""The statistics behind the experiments' verdicts: one-sided tests and censored medians."""

import numpy as np
import pytest
from scipy import stats

from becca_cpp.experiments.statistics import (
    MIN_SEEDS,
    kaplan_meier,
    kaplan_meier_median,
    one_sided_paired_test,
    sign_test,
)


def test_paired_test_p_value_is_scipys_one_sided_t_test():
    x = [2.0, 1.0, 3.0, -0.5, 2.5, 1.5]
    entry = one_sided_paired_test(x)
    expected = stats.ttest_1samp(x, 0.0, alternative="greater")
    assert entry["p"] == pytest.approx(expected.pvalue, rel=1e-3)
    assert entry["t"] == pytest.approx(expected.statistic, abs=1e-3)
    assert entry["n"] == 6 and entry["seeds_positive"] == 5
    assert entry["holds"] is True and entry["verdict"] == "holds"


def test_paired_test_is_one_sided_a_clear_negative_difference_does_not_hold():
    entry = one_sided_paired_test([-3.0, -2.0, -4.0, -3.5, -2.5])
    assert entry["p"] > 0.99 and entry["holds"] is False


def test_paired_test_gives_no_verdict_below_the_minimum_number_of_seeds():
    entry = one_sided_paired_test([5.0, 6.0, 7.0, 8.0][:MIN_SEEDS - 1])
    assert entry["holds"] is None
    assert entry["p"] is not None  # still computed and stored, only not judged
    assert "not tested" in entry["verdict"]


def test_paired_test_with_one_seed_has_no_p_value():
    entry = one_sided_paired_test([4.0])
    assert entry["p"] is None and entry["holds"] is None and entry["sd"] == 0.0


def test_differences_without_spread_are_decided_by_their_sign():
    assert one_sided_paired_test([2.0] * 6)["p"] == 0.0
    assert one_sided_paired_test([0.0] * 6)["holds"] is False


def test_paired_test_refuses_nan():
    with pytest.raises(ValueError, match="finite"):
        one_sided_paired_test([1.0, float("nan"), 2.0])


def test_sign_test_is_the_one_sided_binomial_test_on_untied_pairs():
    entry = sign_test(31, 9)
    assert entry["p"] == pytest.approx(stats.binomtest(31, 40, 0.5, alternative="greater").pvalue, rel=1e-3)
    assert entry["holds"] is True and entry["n"] == 40
    assert sign_test(2, 1)["holds"] is None


def test_kaplan_meier_without_censoring_is_the_empirical_survival():
    times, survival = kaplan_meier([3, 1, 2, 2], [False] * 4)
    np.testing.assert_array_equal(times, [1, 2, 3])
    np.testing.assert_allclose(survival, [0.75, 0.25, 0.0])


def test_kaplan_meier_counts_a_censored_time_as_at_risk_until_then():
    # 5 runs: events at 1, 3, 4; runs censored at 2 and at 4.
    times, survival = kaplan_meier([1, 2, 3, 4, 4], [False, True, False, False, True])
    np.testing.assert_array_equal(times, [1, 3, 4])
    np.testing.assert_allclose(survival, [4 / 5, 4 / 5 * 2 / 3, 4 / 5 * 2 / 3 * 1 / 2])


def test_kaplan_meier_median_is_the_first_time_survival_reaches_one_half():
    assert kaplan_meier_median([1, 2, 3, 4], [False] * 4) == 2.0  # numpy's median would say 2.5
    assert kaplan_meier_median([10, 20, 2000, 2000], [False, False, True, True]) == 20.0


def test_kaplan_meier_median_is_undefined_when_half_or_more_never_reach():
    assert kaplan_meier_median([10, 2000, 2000], [False, True, True]) is None


def test_kaplan_meier_median_agrees_with_lifelines():
    lifelines = pytest.importorskip("lifelines")
    rng = np.random.default_rng(5)
    times = rng.integers(1, 300, size=40).astype(float)
    censored = rng.random(40) < 0.3
    times[censored] = 300.0
    fitter = lifelines.KaplanMeierFitter().fit(times, event_observed=~censored)
    assert kaplan_meier_median(times, censored) == pytest.approx(float(fitter.median_survival_time_))


def test_differences_equal_but_for_rounding_give_no_precision_warning():
    import warnings

    with warnings.catch_warnings():
        warnings.simplefilter("error")  # scipy's "Precision loss occurred" would raise here
        entry = one_sided_paired_test([1 / 3, 1 / 3 + 1e-16, 1 / 3, 1 / 3 + 1e-16, 1 / 3])
    assert entry["holds"] is True and entry["p"] < 1e-10  # the verdict of equal positive differences
