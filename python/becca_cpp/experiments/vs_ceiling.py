"""An agent's blocks measured against the ceiling's on the same seeds (issue 36).

``becca reach`` runs these when the ``ceiling`` agent (:class:`becca_cpp.baselines.CeilingAgent`)
is in the run:

- :func:`ceiling_excesses`: every (agent, seed, block) whose goals exceed the ceiling's on the
  same seed and block. ``becca reach`` warns when one exceeds it by more than the one goal a
  block's phase in a movement cycle can add (PHASE_ALLOWANCE).
- :func:`ratios`: per seed, each block divided by the ceiling's block. The paper's claims 1-3
  run on these ratios with the same tests (``reach.claim_checks``), beside the literal claims:
  near the ceiling, "B ends higher than A1" becomes a statement about the ceiling's B and A1,
  the ratio takes that out.
- :func:`kept_fractions`: for each change of the task (each epoch boundary), the first block
  after it over the last block before it, both as ratios to the ceiling. Tests, fixed before
  any run: the kept fraction rises from the first change to the last (one-sided paired t-test
  over seeds of last minus first), and at the third change it exceeds 0.75 (one-sided t-test of
  kept - 0.75).
"""

from __future__ import annotations

from typing import Dict, List, Optional, Sequence

import numpy as np

from .statistics import one_sided_paired_test

__all__ = ["ratios", "ceiling_excesses", "kept_fractions", "KEPT_TARGET", "KEPT_TARGET_CHANGE"]

KEPT_TARGET = 0.75        # issue 36: "by the third change it reaches at least 75%"
KEPT_TARGET_CHANGE = 3    # 1-based index of that change


def ratios(goals, ceiling) -> np.ndarray:
    """``goals / ceiling`` per seed and block (both (seeds, blocks), the same seeds in the same
    order). ValueError if the shapes differ or a ceiling block holds no goal."""
    goals = np.asarray(goals, dtype=float)
    ceiling = np.asarray(ceiling, dtype=float)
    if goals.shape != ceiling.shape or goals.ndim != 2:
        raise ValueError(f"goals and ceiling: expected two (seeds, blocks) arrays of one shape, got "
                         f"{goals.shape} and {ceiling.shape}")
    if (ceiling <= 0).any():
        raise ValueError("ceiling: a block without a goal (the protocol's blocks are too short to compare)")
    return goals / ceiling


# A block of L movements holds floor(L / k) or ceil(L / k) reaches of a cycle of k movements
# per reach, depending on where in the cycle the block starts: two controllers in the same
# cycle differ by up to one goal per block from that alone (the ceiling 333 where another
# agent in the same 3-movement cycle has 334). A block more than this above the ceiling's is
# one the ceiling does not bound.
PHASE_ALLOWANCE = 1


def ceiling_excesses(goals_by_agent: Dict[str, Dict[int, Sequence[int]]],
                     ceiling: Dict[int, Sequence[int]], epochs: Sequence[str]) -> List[dict]:
    """Every block of every agent above the ceiling's on the same seed: dicts of agent, seed,
    block (1-based), epoch, goals, the ceiling's goals and ``beyond_phase`` (more than
    PHASE_ALLOWANCE above it). ``goals_by_agent`` maps agent -> seed -> goals per block;
    seeds the ceiling did not run are skipped."""
    out = []
    for agent, per_seed in goals_by_agent.items():
        for seed, goals in per_seed.items():
            if seed not in ceiling:
                continue
            for i, (g, c) in enumerate(zip(goals, ceiling[seed])):
                if g > c:
                    out.append({"agent": agent, "seed": int(seed), "block": i + 1, "epoch": epochs[i],
                                "goals": int(g), "ceiling": int(c),
                                "beyond_phase": bool(g > c + PHASE_ALLOWANCE)})
    return out


def kept_fractions(ratio: np.ndarray, epoch_slices: Sequence[tuple]) -> dict:
    """The kept fraction at every change of the task, and the two tests of issue 36.

    ``ratio`` is (seeds, blocks) of goals over the ceiling's; ``epoch_slices`` is a list of
    (epoch name, slice of its blocks) in protocol order. Change k (1-based) is the boundary
    between epochs k and k + 1; its kept fraction per seed is ratio[first block of epoch k+1]
    / ratio[last block of epoch k] (undefined, left out, where that last block holds no goal).
    """
    ratio = np.asarray(ratio, dtype=float)
    changes = []
    kept_rows = []
    for k in range(1, len(epoch_slices)):
        (before, s_before), (after, s_after) = epoch_slices[k - 1], epoch_slices[k]
        last = ratio[:, s_before.stop - 1]
        first = ratio[:, s_after.start]
        with np.errstate(divide="ignore", invalid="ignore"):
            kept = np.where(last > 0, first / np.where(last > 0, last, 1.0), np.nan)
        kept_rows.append(kept)
        defined = kept[np.isfinite(kept)]
        changes.append({"change": k, "from": before, "to": after,
                        "kept_per_seed": [None if not np.isfinite(v) else round(float(v), 4) for v in kept],
                        "kept_mean": round(float(defined.mean()), 4) if defined.size else None,
                        "last_before_vs_ceiling_mean": round(float(last.mean()), 4),
                        "first_after_vs_ceiling_mean": round(float(first.mean()), 4),
                        "seeds_defined": int(defined.size)})
    out: dict = {"changes": changes,
                 "definition": "kept fraction = (first block after the change / the ceiling's) over "
                               "(last block before it / the ceiling's), per seed"}
    if len(kept_rows) >= 2:
        both = np.isfinite(kept_rows[0]) & np.isfinite(kept_rows[-1])
        out["rising_last_minus_first"] = (one_sided_paired_test(kept_rows[-1][both] - kept_rows[0][both])
                                          if both.any() else None)
    if len(kept_rows) >= KEPT_TARGET_CHANGE:
        k3 = kept_rows[KEPT_TARGET_CHANGE - 1]
        k3 = k3[np.isfinite(k3)]
        out[f"change_{KEPT_TARGET_CHANGE}_above_{KEPT_TARGET}"] = (
            one_sided_paired_test(k3 - KEPT_TARGET) if k3.size else None)
    return out


def excess_text(excesses: List[dict], limit: int = 10) -> Optional[str]:
    """The warning ``becca reach`` prints for blocks more than PHASE_ALLOWANCE above the
    ceiling's (None if there are none)."""
    excesses = [e for e in excesses if e["beyond_phase"]]
    if not excesses:
        return None
    shown = "; ".join(f"{e['agent']} seed {e['seed']} block {e['block']} ({e['epoch']}): {e['goals']} > "
                      f"{e['ceiling']}" for e in excesses[:limit])
    more = f" and {len(excesses) - limit} more" if len(excesses) > limit else ""
    return (f"WARNING: {len(excesses)} block(s) more than {PHASE_ALLOWANCE} goal above the ceiling's on the "
            f"same seed: {shown}{more}. "
            "The ceiling is not one for these runs (docs/results.md, \"The ceiling\").")
