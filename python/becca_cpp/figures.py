"""Figures of the reaching experiment, after the paper's Figs. 2-4 (matplotlib, PNG).

- :func:`plot_arm` (Fig. 2): the simulated subject seen from above, the arm reaching, and the
  targets of subtasks A and B with their 4 cm goal circles.
- :func:`plot_hand_paths` (Fig. 3): typical hand paths to the goal early, midway and late in
  learning.
- :func:`plot_goals_per_block` (Fig. 4): goals reached per block, mean over seeds with a band
  of one standard error (the statistic of the claim tests), per agent, with the epochs A1, B,
  A2 marked; a log y-axis, so the near-random agents (about 3 per block) and the ceiling
  (about 250-334) are both readable; the legend outside the plot.
- :func:`plot_novel_goals` (``becca goals``): iterations to the first reach of each novel goal,
  one point per seed, the median marked, never-reached runs marked at the cap.

Every figure is written atomically (temporary file + os.replace). The Agg backend is used, so
no display is needed.
"""

from __future__ import annotations

from pathlib import Path
from typing import Any, Dict, List, Optional, Sequence

import numpy as np

import becca_cpp as bc

from ._files import atomic_path
from ._optional import lab_import
from .arm import arm_kinematics, drawing
from .arm.drawing import draw_arm_outline
from .experiments.statistics import kaplan_meier_median

__all__ = ["plot_goals_per_block", "plot_hand_paths", "plot_arm", "reach_figures", "save_figure",
           "plot_novel_goals"]

# One colour per agent, stable across figures; S-Learning black with a grey band as in Fig. 4.
AGENT_STYLE: Dict[str, Dict[str, Any]] = {
    "sl": {"color": "black", "band": "0.6", "label": "S-Learning", "linestyle": "-", "marker": "o"},
    "paper": {"color": "black", "band": "0.6", "label": "S-Learning as in the paper", "linestyle": "-", "marker": "o"},
    "default": {"color": "tab:cyan", "band": "tab:cyan", "label": "S-Learning, the default agent",
                "linestyle": "-", "marker": "P"},
    "default_rel": {"color": "tab:olive", "band": "tab:olive", "label": "S-Learning, the default with a relative context",
                    "linestyle": "-", "marker": "h"},
    "slc": {"color": "tab:green", "band": "tab:green", "label": "S-Learning with context projection",
            "linestyle": "-", "marker": "D"},
    "qlearning": {"color": "tab:orange", "band": "tab:orange", "label": "Q-learning", "linestyle": "-", "marker": "s"},
    "qcoarse": {"color": "tab:red", "band": "tab:red", "label": "Q-learning, coarse state", "linestyle": "-.", "marker": "^"},
    "random": {"color": "tab:gray", "band": "tab:gray", "label": "random exploration", "linestyle": ":", "marker": "."},
    "ceiling": {"color": "black", "band": "0.3", "label": "ceiling (search on the simulation)", "linestyle": "--",
                "marker": None},
    "oracle": {"color": "tab:blue", "band": "tab:blue", "label": "oracle (equilibrium planner)", "linestyle": "--",
               "marker": None},
    # Deep RL (stable-baselines3, `becca reach --agent dqn,ppo`): dashed, so they read as
    # "what one would pick instead" next to S-Learning's solid line.
    "dqn": {"color": "tab:purple", "band": "tab:purple", "label": "DQN (stable-baselines3)", "linestyle": "--",
            "marker": "v"},
    # becca goals: S-Learning with chained plans and continual recording.
    "slchain": {"color": "tab:purple", "band": "tab:purple", "label": "S-Learning with chains and recording",
                "linestyle": "-", "marker": "D"},
    "slchain_coarse": {"color": "tab:blue", "band": "tab:blue", "label": "S-Learning, coarse view, chains",
                       "linestyle": "-", "marker": "D"},
    "sl_coarse": {"color": "tab:cyan", "band": "tab:cyan", "label": "S-Learning, coarse view, no chains",
                  "linestyle": "-", "marker": "o"},
    "slchain_view": {"color": "tab:green", "band": "tab:green", "label": "S-Learning, joints recording view, chains",
                     "linestyle": "-", "marker": "*"},
    "sl_view": {"color": "tab:pink", "band": "tab:pink", "label": "S-Learning, joints recording view, no chains",
                "linestyle": "-", "marker": "x"},
    "ppo": {"color": "tab:brown", "band": "tab:brown", "label": "PPO (stable-baselines3)", "linestyle": "--",
            "marker": "X"},
    "her_dqn": {"color": "tab:olive", "band": "tab:olive", "label": "DQN + HER (stable-baselines3)",
                "linestyle": "--", "marker": "v"},
}
EPOCH_SHADE = {"A": "#eef3fb", "B": "#fbf1e6"}


def _pyplot():
    matplotlib = lab_import("matplotlib", "the figures (without them: figures=False, --no-figures)")
    matplotlib.use("Agg", force=False)
    import matplotlib.pyplot as plt
    return plt


def save_figure(fig, path) -> str:
    """Save ``fig`` as PNG at ``path`` via a temporary file and os.replace; returns the path."""
    path = Path(path)
    try:
        with atomic_path(path, suffix=".png.tmp") as tmp:
            fig.savefig(tmp, format="png", dpi=150, bbox_inches="tight")
    finally:
        _pyplot().close(fig)
    return str(path)


# --------------------------------------------------------------------------------------------
# Fig. 4


def plot_goals_per_block(goals: Dict[str, np.ndarray], epochs: Sequence[dict], block: int, path,
                         title: Optional[str] = None) -> str:
    """Goals per block: mean over seeds (line) and +-1 standard error (band) per agent.

    ``goals`` maps agent name -> (seeds, blocks) counts; ``epochs`` is a list of dicts with
    ``name``, ``task`` and ``iterations`` (Protocol.to_dict()["epochs"]). The y-axis is
    logarithmic above 1 goal per block and linear below (matplotlib's "symlog"), so a block
    mean of 0 still has a place; the band is the standard error of the mean (SD / sqrt(n)),
    the quantity the claim tests of :func:`becca_cpp.experiments.reach.claim_checks` use."""
    plt = _pyplot()
    fig, ax = plt.subplots(figsize=(9.6, 4.8))
    start = 0
    for e in epochs:
        n = e["iterations"] // block
        ax.axvspan(start + 0.5, start + n + 0.5, color=EPOCH_SHADE.get(e["task"], "white"), zorder=0)
        if start > 0:
            ax.axvline(start + 0.5, color="0.5", linewidth=0.8, zorder=1)
        # The paper's subtasks by name; the other tasks (becca reach --protocol changes) are
        # named by their epoch alone, which says where the targets moved.
        text = f"{e['name']} (subtask {e['task']})" if e["task"] in ("A", "B") else e["name"]
        ax.text(start + 0.5 + n / 2, 1.01, text, transform=ax.get_xaxis_transform(),
                ha="center", va="bottom", fontsize=9)
        start += n
    order: List[str] = [a for a in ("ceiling", "oracle", "default", "default_rel", "slc", "paper", "sl", "dqn", "ppo", "qcoarse", "qlearning", "random") if a in goals]
    order += [a for a in goals if a not in order]  # any other agent, in the default style
    top = 1.0
    for agent in order:
        g = np.asarray(goals[agent], dtype=float)
        x = np.arange(1, g.shape[1] + 1)
        mean = g.mean(axis=0)
        se = g.std(axis=0, ddof=1) / np.sqrt(g.shape[0]) if g.shape[0] > 1 else np.zeros_like(mean)
        top = max(top, float((mean + se).max()))
        style = AGENT_STYLE.get(agent, {"color": None, "band": None, "label": agent, "linestyle": "-", "marker": None})
        ax.fill_between(x, np.maximum(mean - se, 0.0), mean + se, color=style["band"], alpha=0.25, linewidth=0,
                        zorder=2)
        ax.plot(x, mean, color=style["color"], linestyle=style["linestyle"], marker=style["marker"],
                markersize=4, linewidth=1.6, label=f"{style['label']} (n={g.shape[0]})", zorder=3)
    ax.set_xlim(0.5, start + 0.5)
    ax.set_yscale("symlog", linthresh=1.0, linscale=0.4)
    ax.set_ylim(0.0, top * 1.6)
    ticks = [t for t in (0, 1, 2, 5, 10, 20, 50, 100, 200, 500, 1000, 2000, 5000) if t <= top * 1.6]
    ax.set_yticks(ticks)
    ax.set_yticklabels([str(t) for t in ticks])
    ax.minorticks_off()
    ax.set_xticks(np.arange(1, start + 1))
    ax.set_xlabel(f"block ({block} iterations each)")
    ax.set_ylabel(f"goals reached per {block}-iteration block\n(log scale above 1)")
    ax.legend(loc="upper left", bbox_to_anchor=(1.01, 1.0), fontsize=8, framealpha=0.9, borderaxespad=0.0)
    ax.set_title(title or "Goals reached per block (mean \u00b11 standard error over seeds)", pad=18, fontsize=11)
    ax.grid(axis="y", which="both", color="0.88", linewidth=0.6, zorder=1)
    return save_figure(fig, path)


# --------------------------------------------------------------------------------------------
# Body and arm drawing (Figs. 2 and 3)


def _draw_subject(ax, world, kinematics, angles):
    """Top view of the subject (head, torso) with the right arm at ``angles`` (rad).

    Uses :func:`becca_cpp.arm.drawing.draw_arm` (the world's picture of Fig. 2) when it is there;
    else a plain outline built from the arm geometry."""
    drawing = _drawing_module()
    if drawing is not None:
        drawing.draw_arm(world, joint_angles=np.asarray(angles, dtype=float), ax=ax)
        return
    from matplotlib.patches import Circle, Ellipse
    shoulder = kinematics.shoulder
    half_width = abs(shoulder[0])
    ax.add_patch(Ellipse((0.0, shoulder[1] - 0.03), 2 * half_width + 0.06, 0.22, facecolor="0.93",
                         edgecolor="0.4", linewidth=1.0, zorder=1))  # torso
    ax.add_patch(Circle((0.0, shoulder[1] - 0.01), 0.08, facecolor="0.85", edgecolor="0.4",
                        linewidth=1.0, zorder=2))  # head, seen from above
    _draw_arm_outline(ax, kinematics, angles, color="0.25", width=5)


def _draw_arm_outline(ax, kinematics, angles, alpha=1.0, color="0.25", width=3):
    """The arm as two line segments (a light second posture over the drawn subject)."""
    draw_arm_outline(ax, kinematics.params, angles, alpha=alpha, color=color, width=width)


def _drawing_module():
    return drawing if hasattr(drawing, "draw_arm") else None


def _draw_targets(ax, targets, radius, color, label=None):
    from matplotlib.patches import Circle
    for i, (x, y) in enumerate(targets):
        ax.add_patch(Circle((x, y), radius, facecolor="none", edgecolor=color, linewidth=1.2,
                            linestyle="--", zorder=3, label=label if i == 0 else None))
        ax.plot([x], [y], "x", color=color, markersize=6, zorder=3)


def _frame(ax):
    ax.set_aspect("equal")
    ax.set_xlim(-0.3, 0.75)
    ax.set_ylim(-0.2, 0.65)
    ax.set_xlabel("x (m, to the subject's right)")
    ax.set_ylabel("y (m, straight ahead)")
    ax.grid(color="0.9", linewidth=0.5)


def plot_arm(path, world=None, targets_a=None, targets_b=None) -> str:
    """Fig. 2: the subject from above, the arm at rest and reaching to the far target of A."""
    plt = _pyplot()
    world = bc.ArmWorld(seed=0) if world is None else world
    kin = arm_kinematics(world)
    targets_a = bc.SUBTASK_A if targets_a is None else targets_a
    targets_b = bc.SUBTASK_B if targets_b is None else targets_b
    fig, ax = plt.subplots(figsize=(5.5, 5.2))
    rest = np.asarray(world.params.rest_posture, dtype=float)
    reach = kin.inverse(targets_a[-1])
    _draw_subject(ax, world, kin, reach[0] if reach else rest)
    _draw_arm_outline(ax, kin, rest, alpha=0.35, color="0.3", width=4)
    _draw_targets(ax, targets_a, kin.goal_radius, "tab:blue", "subtask A targets (4 cm)")
    _draw_targets(ax, targets_b, kin.goal_radius, "tab:orange", "subtask B targets (4 cm)")
    _frame(ax)
    ax.legend(loc="upper right", fontsize=8)
    ax.set_title("Simulated subject and arm, seen from above\n(arm reaching the far A target; grey line: rest posture)",
                 fontsize=10)
    return save_figure(fig, path)


def plot_hand_paths(paths: Dict[str, list], path, world=None, title: Optional[str] = None) -> str:
    """Fig. 3: hand paths to the goal early, midway and late in learning (one panel each).

    ``paths`` maps stage ("early", "mid", "late") -> list of path dicts as written by
    :func:`becca_cpp.experiments.reach.hand_paths` (hand points, target, joint angles)."""
    plt = _pyplot()
    world = bc.ArmWorld(seed=0) if world is None else world
    kin = arm_kinematics(world)
    stages = [s for s in ("early", "mid", "late") if s in paths]
    fig, axes = plt.subplots(1, len(stages), figsize=(4.6 * len(stages), 4.8), squeeze=False,
                             constrained_layout=True)
    colors = ["tab:red", "tab:green", "tab:purple"]
    for ax, stage in zip(axes[0], stages):
        items = paths[stage]
        _draw_subject(ax, world, kin, items[0]["start_joint_angles"] if items
                      else np.asarray(world.params.rest_posture, dtype=float))
        for i, p in enumerate(items):
            h = np.asarray(p["hand"])
            c = colors[i % len(colors)]
            ax.plot(h[:, 0], h[:, 1], "-", color=c, linewidth=1.2, zorder=6,
                    label=f"iter. {p['start_iteration']}-{p['end_iteration']} ({p['movements']} moves)")
            ax.plot(h[:, 0], h[:, 1], ".", color=c, markersize=4, zorder=6)
            ax.plot(h[0, 0], h[0, 1], "o", color=c, markerfacecolor="white", markersize=6, zorder=7)
            _draw_targets(ax, [p["target"]], kin.goal_radius, c)
        _frame(ax)
        ax.set_title(f"{stage} (arm at the start of the first path)", fontsize=10)
        if items:
            ax.legend(loc="lower right", fontsize=7)
        else:
            ax.text(0.5, 0.5, "no reach in this block", transform=ax.transAxes, ha="center")
    fig.suptitle(title or "Typical hand paths to the goal (open circle: start; dots: end of each movement)",
                 fontsize=11)
    return save_figure(fig, path)


# --------------------------------------------------------------------------------------------


def reach_figures(summary: dict, paths: Dict[str, Dict[str, dict]], protocol, out, goals) -> Dict[str, str]:
    """The three figures of ``becca reach`` into ``out``; returns {figure: file name}."""
    out = Path(out)
    files = {}
    block = protocol.block
    seeds = summary["seeds"]
    plot_goals_per_block(goals, protocol.to_dict()["epochs"], block, out / "fig4_goals_per_block.png",
                         title=f"Goals reached per {block}-iteration block: mean \u00b11 standard error over "
                               f"{len(seeds)} seed{'s' if len(seeds) != 1 else ''}")
    files["fig4"] = "fig4_goals_per_block.png"
    # The paths of the default S-Learning agent, else the one with context projection, else the
    # paper-literal one, else whatever was run.
    agent = next((a for a in ("default", "slc", "paper", "sl") if a in paths), next(iter(paths)))
    first_seed = str(min(int(s) for s in paths[agent]))
    blocks = summary["results"][agent].get("hand_paths", {})
    stage_blocks = ", ".join(f"{k} = block {v['block']}" for k, v in blocks.items())
    plot_hand_paths(paths[agent][first_seed], out / "fig3_hand_paths.png",
                    title=f"{summary['results'][agent]['label']}, seed {first_seed}: typical hand paths to the "
                          f"goal in epoch A1 ({stage_blocks})")
    files["fig3"] = "fig3_hand_paths.png"
    plot_arm(out / "fig2_arm.png")
    files["fig2"] = "fig2_arm.png"
    return files


# --------------------------------------------------------------------------------------------
# becca goals


def plot_novel_goals(summary: dict, path) -> str:
    """``becca goals``: iterations to the first reach of each novel goal, per agent and seed.

    One column of points per (goal, agent), one point per seed, on a log axis; a short
    horizontal bar marks the Kaplan-Meier median over the seeds (none when half or more never
    reached the goal). A run that never reached its goal is drawn as an open triangle at the
    goal phase's length (the dashed line): its true time is longer. The first group, "all
    goals", pools every goal."""
    plt = _pyplot()

    results = summary["results"]
    goal_names = list(next(iter(results.values()))["per_goal"])
    groups = ["all goals"] + goal_names
    cap = summary["protocol"]["goal_iterations"]
    agents = list(results)
    fig, ax = plt.subplots(figsize=(11.0, 4.8))
    width = 0.8 / len(agents)
    rng = np.random.default_rng(0)  # jitter only, so overlapping points stay visible
    for n, agent in enumerate(agents):
        r = results[agent]
        style = AGENT_STYLE.get(agent, {"color": None, "label": agent})
        color = style["color"]
        for k, group in enumerate(groups):
            if group == "all goals":
                firsts = [f for g in goal_names for f in r["per_goal"][g]["first_reach"]]
            else:
                firsts = r["per_goal"][group]["first_reach"]
            times = np.array([cap if f is None else f for f in firsts], dtype=float)
            censored = np.array([f is None for f in firsts], dtype=bool)
            x0 = k + (n - (len(agents) - 1) / 2) * width
            x = x0 + rng.uniform(-0.3, 0.3, size=times.size) * width
            ax.scatter(x[~censored], times[~censored], s=10, color=color, alpha=0.75, linewidths=0, zorder=3)
            if censored.any():
                ax.scatter(x[censored], times[censored], s=22, marker="^", facecolors="none", edgecolors=color,
                           linewidths=0.9, zorder=3)
            median = kaplan_meier_median(times, censored) if times.size else None
            if median is not None:
                ax.plot([x0 - 0.45 * width, x0 + 0.45 * width], [median, median], color=color, linewidth=2.2,
                        solid_capstyle="butt", zorder=4)
        median = r["median_first_reach"]
        ax.scatter([], [], s=14, color=color,
                   label=f"{style['label']} (median {'> %d' % cap if median is None else '%g' % median})")
    ax.axhline(cap, color="0.4", linestyle="--", linewidth=0.8, zorder=2)
    ax.scatter([], [], s=22, marker="^", facecolors="none", edgecolors="0.3", label=f"never reached (> {cap})")
    ax.plot([], [], color="0.3", linewidth=2.2, label="median over seeds (Kaplan-Meier)")
    ax.set_yscale("log")
    ax.set_ylim(0.8, cap * 1.8)
    ticks = [t for t in (1, 2, 5, 10, 20, 50, 100, 200, 500, 1000, 2000, 5000, 10000, 20000) if t <= cap * 1.8]
    ax.set_yticks(ticks)
    ax.set_yticklabels([str(t) for t in ticks])
    ax.minorticks_off()
    for k in range(1, len(groups)):
        ax.axvline(k - 0.5, color="0.85", linewidth=0.6, zorder=1)
    ax.set_xlim(-0.5, len(groups) - 0.5)
    ax.set_xticks(np.arange(len(groups)))
    ax.set_xticklabels(groups, rotation=30, ha="right", fontsize=8)
    ax.set_ylabel("iterations to first reach (one point per seed)")
    ax.legend(fontsize=8, loc="upper left", bbox_to_anchor=(1.01, 1.0), framealpha=0.9, borderaxespad=0.0)
    ax.set_title(f"Novel goals after {summary['protocol']['learning_iterations']} learning iterations "
                 f"({summary['protocol']['learning']}), {len(summary['seeds'])} seed(s); dashed: the goal phase's "
                 f"length ({cap})", fontsize=10)
    return save_figure(fig, path)
