"""The arm's geometry for Python: forward kinematics and command increments from the C++ world.

Both come from the compiled module (``_core.arm_hand_positions``: the world's forward
kinematics over arrays; ``_core.arm_command_increments``: ``ArmWorld::command_increment`` for
each command bit), so there is one definition of each, in C++. Inverse kinematics (which the
world does not need) is here.

Conventions (arm_params.hpp, docs/world.md): body frame with the origin at the sternum, x to the
subject's right, y ahead, metres. Shoulder angle: upper arm from +x, counter-clockwise
(horizontal flexion) positive. Elbow angle: forearm relative to the upper arm, flexion
positive. The equilibrium is clamped to the joint ranges.
"""

from __future__ import annotations

import math

import numpy as np

from .._core import arm_command_increments, arm_hand_positions

__all__ = ["ArmKinematics", "arm_kinematics"]


def arm_kinematics(world) -> "ArmKinematics":
    """The forward kinematics, joint ranges and command increments of an arm world."""
    return ArmKinematics(world)


class ArmKinematics:
    """The geometry of ``world`` (its ``params`` and command bits): hand positions, joint
    limits, goal radius, and the equilibrium increment of any command."""

    def __init__(self, world):
        params = world.params
        self.params = params
        self.shoulder = np.asarray(params.shoulder_position, dtype=float).reshape(2)
        self.upper_arm = float(params.upper_arm_length)
        self.forearm = float(params.forearm_length)
        self.goal_radius = float(params.reach_tolerance)
        ranges = (params.shoulder_range, params.elbow_range)
        self.limits = [self._range(r) for r in ranges]
        if not getattr(params, "joint_limits_enabled", True):
            self.limits = [(-np.inf, np.inf), (-np.inf, np.inf)]
        # Per state bit: (shoulder, elbow) increment in rad; zero for every bit but the command
        # bits, which are the state's first bits (world.command_mask).
        increments = np.asarray(arm_command_increments(params), dtype=float)
        command_bits = np.flatnonzero(np.asarray(world.command_mask, dtype=bool))
        if len(command_bits) != len(increments):
            raise ValueError(f"world: {len(command_bits)} command bits, but the arm has {len(increments)}")
        self.bit_increment = np.zeros((world.n_bits, 2))
        self.bit_increment[command_bits] = increments

    @staticmethod
    def _range(r):
        if hasattr(r, "lower"):
            return float(r.lower), float(r.upper)
        lower, upper = r
        return float(lower), float(upper)

    def command_delta(self, command: np.ndarray) -> np.ndarray:
        """Equilibrium increment (shoulder, elbow) in rad that a command asks for."""
        return np.asarray(command, dtype=bool) @ self.bit_increment

    def hand(self, shoulder_angle, elbow_angle) -> np.ndarray:
        """Hand centre (x, y) in m for joint angles in rad (broadcasts); shape (2, ...)."""
        shoulder_angle, elbow_angle = np.broadcast_arrays(np.asarray(shoulder_angle, dtype=float),
                                                          np.asarray(elbow_angle, dtype=float))
        shape = shoulder_angle.shape
        hand = arm_hand_positions(self.params, shoulder_angle.ravel(), elbow_angle.ravel())
        return np.asarray(hand).reshape((2,) + shape)

    def inverse(self, target) -> list:
        """Joint angles (shoulder, elbow) in rad that put the hand on ``target``, within range.

        Up to two solutions (elbow flexed either way); an empty list if out of reach."""
        dx, dy = np.asarray(target, dtype=float) - self.shoulder
        r2 = dx * dx + dy * dy
        cos_elbow = (r2 - self.upper_arm ** 2 - self.forearm ** 2) / (2 * self.upper_arm * self.forearm)
        if abs(cos_elbow) > 1.0:
            return []
        solutions = []
        for elbow in (math.acos(cos_elbow), -math.acos(cos_elbow)):
            shoulder = math.atan2(dy, dx) - math.atan2(self.forearm * math.sin(elbow),
                                                       self.upper_arm + self.forearm * math.cos(elbow))
            shoulder = (shoulder + math.pi) % (2 * math.pi) - math.pi
            (s_lo, s_hi), (e_lo, e_hi) = self.limits
            if s_lo <= shoulder <= s_hi and e_lo <= elbow <= e_hi:
                solutions.append((shoulder, elbow))
        return solutions
