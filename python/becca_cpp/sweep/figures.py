"""The sweep's figures, drawn from the long table's rows: one learning curve per phase.

- ``fig_tune.png``: per tuned agent, the criterion's metric per block (mean over the tuning
  seeds) of every configuration tried; the chosen one drawn bold.
- ``fig_test.png``: per agent of the test phase, the mean over the test seeds with a band of
  one standard error.
"""

from __future__ import annotations

import math
from pathlib import Path
from typing import Dict, List

import numpy as np

from ..figures import _pyplot, save_figure

__all__ = ["sweep_figures"]


def _curve(rows: List[dict], metric: str):
    """Blocks, mean, standard error and seed count of ``metric`` over the rows' seeds."""
    by_block: Dict[int, List[float]] = {}
    for r in rows:
        v = r.get(metric)
        if isinstance(v, (int, float)) and not isinstance(v, bool) and not math.isnan(v):
            by_block.setdefault(r["block"], []).append(float(v))
    blocks = sorted(by_block)
    mean = np.array([np.mean(by_block[b]) for b in blocks])
    se = np.array([np.std(by_block[b], ddof=1) / math.sqrt(len(by_block[b])) if len(by_block[b]) > 1 else 0.0
                   for b in blocks])
    return np.array(blocks), mean, se


def sweep_figures(rows: List[dict], spec, tuning: dict, out: Path) -> Dict[str, str]:
    """Writes the figures into ``out``; returns {name: file name} of those written."""
    plt = _pyplot()
    from matplotlib.ticker import MaxNLocator
    metric = spec.criterion.metric
    files = {}
    if tuning:
        fig, axes = plt.subplots(1, len(tuning), figsize=(5.5 * len(tuning), 3.6), squeeze=False)
        for ax, (label, t) in zip(axes[0], tuning.items()):
            chosen = t["chosen"]["config"]
            for c in t["configurations"]:
                mine = [r for r in rows if r["phase"] == "tune" and r["label"] == label and r["config"] == c["config"]]
                blocks, mean, _ = _curve(mine, metric)
                text = ", ".join(f"{k}={v}" for k, v in c["parameters"].items())
                best = c["config"] == chosen
                ax.plot(blocks, mean, lw=2.4 if best else 0.9, alpha=1.0 if best else 0.6,
                        label=(text + " (chosen)") if best else text, zorder=3 if best else 2)
            ax.set_title(f"tuning: {label} ({len(t['configurations'])} configurations, "
                         f"{len(spec.tune_seeds)} seeds)", fontsize=9)
            ax.set_xlabel("block")
            ax.xaxis.set_major_locator(MaxNLocator(integer=True))
            ax.set_ylabel(f"{metric} (mean over seeds)")
            if len(t["configurations"]) <= 12:
                ax.legend(fontsize=6)
        files["figure_tune"] = Path(save_figure(fig, Path(out) / "fig_tune.png")).name
    fig, ax = plt.subplots(figsize=(6.5, 3.8))
    for label in spec.labels():
        mine = [r for r in rows if r["phase"] == "test" and r["label"] == label]
        blocks, mean, se = _curve(mine, metric)
        line, = ax.plot(blocks, mean, marker="o", ms=3, label=label + (" (tuned)" if label in tuning else ""))
        ax.fill_between(blocks, mean - se, mean + se, color=line.get_color(), alpha=0.2, lw=0)
    ax.set_title(f"test phase: {len(spec.test_seeds)} held-out seeds, mean +- 1 SE", fontsize=9)
    ax.set_xlabel("block")
    ax.xaxis.set_major_locator(MaxNLocator(integer=True))
    ax.set_ylabel(metric)
    ax.legend(fontsize=7)
    files["figure_test"] = Path(save_figure(fig, Path(out) / "fig_test.png")).name
    return files
