"""The statistics behind the experiments' verdicts (``becca reach``, ``becca goals``).

- :func:`one_sided_paired_test`: is the mean of per-seed differences above zero? A one-sided
  one-sample t-test on the differences (a paired t-test), scipy's ``ttest_1samp`` with
  ``alternative="greater"``. It gives a verdict only from :data:`MIN_SEEDS` seeds on.
- :func:`sign_test`: a one-sided sign test on paired comparisons whose order is known even
  when a value is censored (the ``becca goals`` first-reach times).
- :func:`kaplan_meier` and :func:`kaplan_meier_median`: survival curve and median of times
  with right-censoring (a goal never reached within its phase).

All levels and bounds are fixed here, before any result, and stored with every verdict.
"""

from __future__ import annotations

import math
import warnings
from typing import Optional, Sequence, Tuple, Union

import numpy as np

from .._optional import lab_import

__all__ = ["ALPHA", "MIN_SEEDS", "one_sided_paired_test", "sign_test", "kaplan_meier",
           "kaplan_meier_median"]

#: Significance level of every one-sided test (the conventional 5%).
ALPHA = 0.05

#: Fewest seeds for a verdict. With 4 seeds even a sign or rank test cannot reach p < 0.05
#: (its smallest one-sided p is 1/16), so a t-test's verdict there would rest on the normality
#: assumption alone; from 5 seeds (smallest rank-test p 1/32) the data can speak for themselves.
MIN_SEEDS = 5

T_TEST = "one-sided paired t-test (H1: mean difference > 0), scipy.stats.ttest_1samp"


def one_sided_paired_test(differences: Union[Sequence[float], np.ndarray], alpha: float = ALPHA,
                          min_seeds: int = MIN_SEEDS) -> dict:
    """Test H1 "the mean per-seed difference is above 0" against H0 "it is 0".

    Returns the mean, the SD (ddof 1), the standard error, ``n``, how many seeds are
    positive, the t statistic, the one-sided p-value and ``holds``: True if p < alpha, False
    if not, and None (no verdict) when n < ``min_seeds``; ``verdict`` says which in words.
    Differences with no spread at all (every seed the same) give p = 0 if they are positive,
    else 1: the t statistic is infinite or undefined there, the data are not.
    """
    stats = lab_import("scipy.stats", "the experiments' statistics")

    x = np.asarray(differences, dtype=float).ravel()
    if x.size == 0:
        raise ValueError("one_sided_paired_test needs at least one difference")
    if not np.isfinite(x).all():
        raise ValueError("one_sided_paired_test: the differences must be finite numbers")
    n = int(x.size)
    mean = float(x.mean())
    sd = float(x.std(ddof=1)) if n > 1 else 0.0
    se = sd / math.sqrt(n) if n > 1 else 0.0
    t: Optional[float] = None
    p: Optional[float] = None
    if n >= 2:
        if sd == 0.0:
            p = 0.0 if mean > 0 else 1.0
        else:
            # Differences equal but for rounding (sd tiny next to the mean) make scipy warn of
            # precision loss; t is then huge and p ~ 0 (mean > 0) or ~ 1 (mean < 0): the verdict
            # of the no-spread rule above, so the warning says nothing the result does not.
            with warnings.catch_warnings():
                warnings.filterwarnings("ignore", message="Precision loss occurred", category=RuntimeWarning)
                result = stats.ttest_1samp(x, 0.0, alternative="greater")
            t, p = float(result.statistic), float(result.pvalue)
    entry = {"mean": round(mean, 3), "sd": round(sd, 3), "se": round(se, 3), "n": n,
             "seeds_positive": int((x > 0).sum()), "test": T_TEST, "alpha": alpha,
             "t": None if t is None else round(t, 3), "p": None if p is None else _round_p(p)}
    return _with_verdict(entry, p, alpha, n, min_seeds, "seed(s)")


def _with_verdict(entry: dict, p, alpha: float, n: int, min_n: int, unit: str) -> dict:
    """``entry`` with ``holds`` and ``verdict``: None / "not tested" below ``min_n``."""
    if n < min_n:
        entry["holds"] = None
        entry["verdict"] = f"not tested: {n} {unit}, a verdict needs at least {min_n}"
    else:
        assert p is not None
        entry["holds"] = bool(p < alpha)
        entry["verdict"] = "holds" if entry["holds"] else "does not hold"
    return entry


def sign_test(wins: int, losses: int, alpha: float = ALPHA, min_pairs: int = MIN_SEEDS) -> dict:
    """One-sided sign test of H1 "a win is more likely than a loss" (ties left out).

    Valid for censored pairs as long as the order of each pair is known: a value reached
    beats one never reached, two never reached are a tie. ``holds`` as in
    :func:`one_sided_paired_test` (None below ``min_pairs`` untied pairs)."""
    stats = lab_import("scipy.stats", "the experiments' statistics")

    if wins < 0 or losses < 0:
        raise ValueError("sign_test: wins and losses must be >= 0")
    n = int(wins + losses)
    p = float(stats.binomtest(int(wins), n, 0.5, alternative="greater").pvalue) if n else None
    entry = {"wins": int(wins), "losses": int(losses), "n": n, "alpha": alpha,
             "test": "one-sided sign test (H1: wins more likely than losses), scipy.stats.binomtest",
             "p": None if p is None else _round_p(p)}
    return _with_verdict(entry, p, alpha, n, min_pairs, "untied pair(s)")


def _round_p(p: float) -> float:
    """p to 4 significant digits (small p-values keep their magnitude)."""
    return float(f"{p:.4g}")


def kaplan_meier(times: Union[Sequence[float], np.ndarray], censored: Union[Sequence[bool], np.ndarray]) -> Tuple[np.ndarray, np.ndarray]:
    """The Kaplan-Meier estimate of the survival function S(t) = P(time > t).

    ``times`` are event times, or for ``censored`` entries the last time seen without the
    event (here: a goal not reached within its phase). Returns the distinct event times and
    S just after each one (the product over event times u <= t of 1 - d(u) / n(u), with d the
    events at u and n those still at risk at u; censored times at u count as at risk at u).
    """
    t = np.asarray(times, dtype=float).ravel()
    c = np.asarray(censored, dtype=bool).ravel()
    if t.shape != c.shape:
        raise ValueError(f"kaplan_meier: {t.size} times but {c.size} censoring flags")
    if not np.isfinite(t).all():
        raise ValueError("kaplan_meier: times must be finite")
    event_times = np.unique(t[~c])
    survival = np.empty(event_times.size)
    s = 1.0
    for k, u in enumerate(event_times):
        at_risk = int((t >= u).sum())
        events = int(((t == u) & ~c).sum())
        s *= 1.0 - events / at_risk
        survival[k] = s
    return event_times, survival


def kaplan_meier_median(times: Union[Sequence[float], np.ndarray],
                        censored: Union[Sequence[bool], np.ndarray]) -> Optional[float]:
    """The median time: the first event time at which the Kaplan-Meier S(t) is <= 0.5.

    None when S never falls to 0.5 (half or more of the times censored before the event):
    the median is then beyond the longest time seen. Unlike ``numpy.median`` this never
    averages two values (it is the usual survival-analysis convention, as in lifelines)."""
    event_times, survival = kaplan_meier(times, censored)
    below = np.flatnonzero(survival <= 0.5 + 1e-12)  # products of fractions round
    return float(event_times[below[0]]) if below.size else None
