"""The novel goals of ``becca goals`` and its protocol: what a job of it is, for every agent.

The goals are masks over what the arm's agent senses (:data:`NOVEL_GOALS`, described in
:mod:`.goals`); :class:`GoalsProtocol` holds the lengths of the learning period and of each
goal's phase, :class:`GoalsJob` one agent and one seed through it. Both the S-Learning and
baseline jobs (:func:`.goals.run_goals_job`) and the DQN + HER peer (:mod:`.her_dqn`) read
them from here.
"""

from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np

from ..arm import arm_kinematics

__all__ = ["LEARNING", "NOVEL_GOALS", "PROGRESS_EVERY", "GoalsProtocol", "GoalsJob", "goal_masks"]

LEARNING = ("reach", "babble")

# (name, kind, parameters). Joint angles in degrees (the centres of 10-degree coarse bins,
# away from rest (45, 90) deg by 30-60 deg of shoulder and/or elbow); hand discs (centre x, y,
# radius) and targets (x, y) in metres, body frame (docs/world.md), all inside the arm's reach
# and away from subtask A's targets (0, 0.15) and (0, 0.45).
NOVEL_GOALS = (
    ("joints_15_125", "joints", (15.0, 125.0)),
    ("joints_75_55", "joints", (75.0, 55.0)),
    ("joints_5_85", "joints", (5.0, 85.0)),
    ("hand_left", "hand", (-0.15, 0.30, 0.05)),
    ("hand_right", "hand", (0.25, 0.30, 0.05)),
    ("hand_far", "hand", (0.05, 0.55, 0.05)),
    ("target_left", "target", (-0.10, 0.30)),
    ("target_right", "target", (0.20, 0.25)),
)

# Seeds: the world of seed k is ArmWorld(seed=k); the agent's own seed and the episode resets
# of the goal phases are derived from k by the experiments' one rule (.agents.derive_seed), so
# every agent meets the same start postures.

# Iterations between two progress reports of a job (a report is a queue message to the parent).
PROGRESS_EVERY = 500


@dataclass(frozen=True)
class GoalsProtocol:
    """Lengths of the learning period and of each novel-goal phase (iterations), and the
    kind of learning period ("reach": subtask A; "babble": exploration forced to 1)."""

    learning_iterations: int = 5000   # the suggestion: long enough for slc to learn A
    goal_iterations: int = 2000       # per novel goal
    learning: str = "reach"

    def __post_init__(self):
        if self.learning_iterations < 0 or self.goal_iterations < 1:
            raise ValueError("learning_iterations must be >= 0 and goal_iterations >= 1")
        if self.learning not in LEARNING:
            raise ValueError(f"learning must be one of {', '.join(LEARNING)}, got {self.learning!r}")

    @classmethod
    def scaled(cls, scale: float = 1.0, learning: str = "reach") -> "GoalsProtocol":
        """The default protocol (5,000 learning iterations, 2,000 per goal) times ``scale``."""
        if not (scale > 0 and math.isfinite(scale)):
            raise ValueError(f"scale must be a positive number, got {scale}")
        return cls(max(0, round(5000 * scale)), max(1, round(2000 * scale)), learning)

    def to_dict(self) -> dict:
        """The protocol and the novel goals as a JSON-ready dict."""
        return {"learning_iterations": self.learning_iterations, "goal_iterations": self.goal_iterations,
                "learning": self.learning, "novel_goals": [list(g[:2]) + [list(g[2])] for g in NOVEL_GOALS]}


@dataclass(frozen=True)
class GoalsJob:
    """One agent and one seed through the whole protocol (picklable, for worker processes)."""

    agent: str
    seed: int
    protocol: GoalsProtocol
    agent_options: tuple = ()  # (name, value) pairs for make_agent's overrides (becca sweep)


def goal_masks(world, kind: str, parameters) -> np.ndarray:
    """The goal masks (n_masks, n_bits) of a novel goal on ``world`` (see :mod:`.goals`)."""
    shoulder, elbow = world.group("shoulder_coarse"), world.group("elbow_coarse")
    edges = {g["name"]: np.asarray(g["edges"], dtype=float) for g in world.layout()}
    s_edges, e_edges = edges["shoulder_coarse"], edges["elbow_coarse"]
    s_centres, e_centres = (s_edges[:-1] + s_edges[1:]) / 2, (e_edges[:-1] + e_edges[1:]) / 2

    def pair(i, j):
        mask = np.zeros(world.n_bits, dtype=bool)
        mask[shoulder.start + i] = True
        mask[elbow.start + j] = True
        return mask

    if kind == "joints":
        # The layout's edges are in rad (docs/world.md); np.digitize picks the bin holding the angle.
        i = int(np.clip(np.digitize(math.radians(parameters[0]), s_edges) - 1, 0, len(s_centres) - 1))
        j = int(np.clip(np.digitize(math.radians(parameters[1]), e_edges) - 1, 0, len(e_centres) - 1))
        return pair(i, j)[np.newaxis, :]
    if kind == "hand":
        x, y, radius = parameters
        kin = arm_kinematics(world)
        s_grid, e_grid = np.meshgrid(s_centres, e_centres, indexing="ij")
        hand = kin.hand(s_grid, e_grid)
        inside = np.argwhere(np.hypot(hand[0] - x, hand[1] - y) <= radius)
        if not len(inside):
            raise ValueError(f"hand region ({x}, {y}, r {radius}) holds no coarse joint bin centre")
        return np.array([pair(int(i), int(j)) for i, j in inside])
    if kind == "target":
        return np.asarray(world.goal_mask(), dtype=bool)[np.newaxis, :]
    raise ValueError(f"unknown goal kind {kind!r}")
