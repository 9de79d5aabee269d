"""Pictures of the arm World like the paper's Fig. 2: the simulated human seen from above (head,
torso, right arm), the target and, optionally, the path the hand took.

The geometry (forward kinematics) comes from the C++ world; this module only draws. Head and
torso are for the picture only: the simulation has no body but the arm (docs/world.md).
"""

from __future__ import annotations

import os
from typing import Optional, Sequence, Union

import numpy as np

from .._core import ArmParams, ArmWorld, arm_forward_kinematics
from .._files import atomic_path
from .._optional import lab_import

__all__ = ["draw_arm", "save_arm_figure", "draw_arm_outline"]

# Picture-only proportions of an adult seen from above, m (rough, for looks): shoulder-to-shoulder
# width about 0.40, chest depth about 0.24, head about 0.15 wide and 0.18 long.
_TORSO_WIDTH = 0.40
_TORSO_DEPTH = 0.24
_HEAD_WIDTH = 0.15
_HEAD_LENGTH = 0.18

_SKIN = "#e8c4a0"
_SHIRT = "#9db4c8"
_OUTLINE = "#404040"


def _params_of(world_or_params: Union[ArmWorld, ArmParams]) -> ArmParams:
    if isinstance(world_or_params, ArmWorld):
        return world_or_params.params
    if isinstance(world_or_params, ArmParams):
        return world_or_params
    raise ValueError(f"world_or_params: expected an ArmWorld or ArmParams, got {type(world_or_params).__name__}")


def draw_arm(world_or_params: Union[ArmWorld, ArmParams], joint_angles: Union[Sequence[float], np.ndarray, None] = None,
             target: Optional[Sequence[float]] = None, path: Optional[np.ndarray] = None, ax=None,
             title: Optional[str] = None):
    """Draw the simulated human from above on a matplotlib Axes and return the Axes.

    Parameters
    ----------
    world_or_params : ArmWorld or ArmParams
        Geometry (segment lengths, shoulder position, reach tolerance).
    joint_angles : (shoulder, elbow) in rad, optional
        The posture; defaults to the world's current one when a world is given.
    target : (x, y) in m, optional
        Drawn as a cross with the reach-tolerance circle around it.
    path : array (n, 2), optional
        Hand positions (e.g. ``record.hand`` of a run), drawn as a line.
    ax : matplotlib Axes, optional
        A new figure is made (without pyplot) when omitted.
    """
    Figure = lab_import("matplotlib.figure", "drawing the arm").Figure
    from matplotlib.patches import Circle, Ellipse

    params = _params_of(world_or_params)
    if joint_angles is None:
        if not isinstance(world_or_params, ArmWorld):
            raise ValueError("joint_angles: required when drawing from ArmParams")
        joint_angles = world_or_params.joint_angles
    angles = np.asarray(joint_angles, dtype=float)
    if angles.shape != (2,) or not np.all(np.isfinite(angles)):
        raise ValueError(f"joint_angles: expected 2 finite numbers (rad), got {angles!r}")
    if ax is None:
        ax = Figure(figsize=(5.0, 5.5)).add_subplot()

    shoulder = np.asarray(params.shoulder_position, dtype=float)
    torso_centre = np.array([0.0, shoulder[1] - 0.03])

    # Torso and left shoulder/arm stub first, then the head over them.
    # (the stubs of matplotlib type a patch's centre as a tuple; any (x, y) pair works)
    ax.add_patch(Ellipse(torso_centre, _TORSO_WIDTH + 0.04, _TORSO_DEPTH, facecolor=_SHIRT,  # type: ignore[arg-type]
                         edgecolor=_OUTLINE, lw=1.2, zorder=1))
    for side in (-1.0, 1.0):
        ax.add_patch(Circle((side * shoulder[0], shoulder[1]), 0.045, facecolor=_SHIRT, edgecolor=_OUTLINE,
                            lw=1.0, zorder=1.5))
    head = torso_centre + np.array([0.0, 0.01])
    ax.add_patch(Ellipse(head, _HEAD_WIDTH, _HEAD_LENGTH, facecolor=_SKIN, edgecolor=_OUTLINE, lw=1.2, zorder=4))
    ax.add_patch(Ellipse(head + np.array([0.0, _HEAD_LENGTH / 2]), 0.03, 0.04, facecolor=_SKIN,
                         edgecolor=_OUTLINE, lw=1.0, zorder=3.9))  # nose: the way the subject faces
    for side in (-1.0, 1.0):  # ears
        ax.add_patch(Ellipse(head + np.array([side * _HEAD_WIDTH / 2, 0.0]), 0.025, 0.05, facecolor=_SKIN,
                             edgecolor=_OUTLINE, lw=1.0, zorder=3.9))

    # The right arm: upper arm and forearm as thick segments, joints as dots, hand as a disc.
    k = arm_forward_kinematics(params, angles)
    elbow, hand = k["elbow"], k["hand"]
    ax.plot(*np.c_[shoulder, elbow], color=_SHIRT, lw=14, solid_capstyle="round", zorder=5)
    ax.plot(*np.c_[elbow, hand], color=_SKIN, lw=10, solid_capstyle="round", zorder=6)
    ax.plot(*np.c_[shoulder, elbow], color=_OUTLINE, lw=1.0, zorder=7)
    ax.plot(*np.c_[elbow, hand], color=_OUTLINE, lw=1.0, zorder=7)
    ax.add_patch(Circle(hand, 0.025, facecolor=_SKIN, edgecolor=_OUTLINE, lw=1.2, zorder=8))
    ax.plot(*np.c_[shoulder, elbow, hand], "o", color=_OUTLINE, ms=3.5, zorder=9)

    if path is not None:
        hands = np.asarray(path, dtype=float)
        if hands.ndim != 2 or hands.shape[1] != 2:
            raise ValueError(f"path: expected an (n, 2) array of hand positions, got shape {hands.shape}")
        ax.plot(hands[:, 0], hands[:, 1], "-", color="#c04040", lw=1.2, alpha=0.8, zorder=10, label="hand path")
        ax.plot(hands[:1, 0], hands[:1, 1], "o", color="#c04040", ms=4, zorder=10)

    if target is not None:
        centre = np.asarray(target, dtype=float)
        if centre.shape != (2,):
            raise ValueError(f"target: expected (x, y) in m, got {centre!r}")
        # (the stubs of matplotlib type a patch's centre as a tuple; any (x, y) pair works)
        ax.add_patch(Circle(centre, params.reach_tolerance, facecolor="none", edgecolor="#208040",  # type: ignore[arg-type]
                            lw=1.0, ls="--", zorder=11))
        ax.plot(*centre, "x", color="#208040", ms=9, mew=2.2, zorder=11, label="target")

    ax.set_aspect("equal")
    reach = params.upper_arm_length + params.forearm_length
    ax.set_xlim(-0.45, max(0.55, shoulder[0] + 0.2))
    ax.set_ylim(shoulder[1] - 0.25, shoulder[1] + reach + 0.05)
    ax.set_xlabel("x (m), subject's right")
    ax.set_ylabel("y (m), ahead")
    ax.grid(True, lw=0.3, alpha=0.5)
    if title:
        ax.set_title(title)
    return ax


def save_arm_figure(path: Union[str, os.PathLike], world_or_params: Union[ArmWorld, ArmParams],
                    joint_angles: Optional[Sequence[float]] = None, target: Optional[Sequence[float]] = None,
                    hand_path: Optional[np.ndarray] = None, title: Optional[str] = None, dpi: int = 150) -> str:
    """Draw (as :func:`draw_arm`) and save to ``path`` (format from its suffix, e.g. .png).

    The file is written to a temporary name beside it and renamed into place, so a reader never
    sees half a picture. Returns the path.
    """
    Figure = lab_import("matplotlib.figure", "drawing the arm").Figure

    path = os.fspath(path)
    fmt = os.path.splitext(path)[1].lstrip(".").lower() or "png"
    figure = Figure(figsize=(5.0, 5.5))
    ax = figure.add_subplot()
    draw_arm(world_or_params, joint_angles, target=target, path=hand_path, ax=ax, title=title)
    figure.tight_layout()
    with atomic_path(path, suffix="." + fmt) as tmp:
        figure.savefig(tmp, format=fmt, dpi=dpi)
    return path


def draw_arm_outline(ax, world_or_params: Union[ArmWorld, ArmParams], joint_angles: Sequence[float],
                     alpha: float = 1.0, color: str = "0.25", width: float = 3):
    """The arm at ``joint_angles`` (rad) as two line segments, shoulder-elbow-hand, from the
    world's forward kinematics (e.g. a light second posture over a drawn subject)."""
    k = arm_forward_kinematics(_params_of(world_or_params), np.asarray(joint_angles, dtype=float))
    xs, ys = zip(k["shoulder"], k["elbow"], k["hand"])
    ax.plot(xs, ys, color=color, linewidth=width, solid_capstyle="round", alpha=alpha, zorder=4.5)
    ax.plot(xs, ys, "o", color=color, markersize=4, alpha=alpha, zorder=4.6)
