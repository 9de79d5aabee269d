"""The equilibrium planner (``oracle``): the fewest commands whose equilibrium puts the hand at the
target, planned on the world's internals. It was called the ceiling until learners beat it; the
ceiling is :mod:`.ceiling` (issue 36)."""

from __future__ import annotations

from typing import Optional, Sequence

import numpy as np

from ..arm.kinematics import arm_kinematics
from ._actions import _command_set

__all__ = ["OracleAgent"]


class OracleAgent:
    """The equilibrium planner: shortest command sequence to the target on a settled-arm model.

    Not a ceiling: the arm does not settle within a movement, and a controller that uses the
    transient and the whole goal radius needs fewer movements (:class:`.ceiling.CeilingAgent`).

    Model: after a command the arm settles near its new equilibrium (the movement is a
    minimum-jerk shift of the equilibrium and the joints are stiff), so the hand ends near the
    forward kinematics of the equilibrium angles. Each command moves one joint's equilibrium by
    one of the world's step sizes (clamped to the joint range); the oracle finds the fewest
    commands whose resulting equilibrium puts the hand within ``radius - margin`` of the current
    target, and issues the first of them. It replans every iteration from the world's actual
    equilibrium, so the model's errors (the arm not quite settled) are corrected as it goes.

    Search: commands on different joints commute and add up, so a command sequence is a pair of
    per-joint equilibrium offsets and its length is the sum of their step counts. The offsets
    one joint reaches with up to ``max_steps`` commands (breadth first over the command lattice)
    are tabulated once; a plan is one vectorised forward-kinematics pass over all offset pairs,
    which is an exhaustive breadth-first search to depth ``2 * max_steps``. Inverse kinematics
    tells whether a target is reachable at all (if not, the oracle rests).

    Memo: a plan depends only on (equilibrium, target), and the oracle meets few of them (it
    shuttles between a task's targets over the same lattice points: 10-17 distinct pairs in
    5,000 movements of subtask A or B). :meth:`step` therefore keeps each plan's first command
    under the exact bytes of the equilibrium and the target, so a repeat costs a dict look-up
    instead of a search, and the commands are the same as without it. At most
    ``memo_size`` entries (default 65,536: a few MB); when full it starts afresh. Change
    ``margin``, ``radius`` or the kinematics after construction only together with
    :meth:`clear_plans`.
    """

    memo_size = 65_536  # plans kept by step() (see "Memo" above); far above the 10-17 measured

    def __init__(self, world, max_steps: int = 4, margin: float = 0.01,
                 commands: Optional[np.ndarray] = None, targets: Optional[Sequence] = None):
        # max_steps 4 per joint: with the arm's step sizes (2.5..20 deg) four commands move a
        # joint by up to 80 deg in 2.5 deg increments, more than any reach in subtasks A and B
        # needs (the joints' whole ranges are 110 and 130 deg).
        # margin 0.01 m: aim 1 cm inside the 4 cm goal radius (paper II.D) so the residual
        # motion at the end of a movement does not leave the hand just outside it.
        if max_steps < 1:
            raise ValueError(f"max_steps must be >= 1, got {max_steps}")
        self.world = world
        self.commands = _command_set(world.command_mask, commands)
        self.max_steps = int(max_steps)
        self.kinematics = arm_kinematics(world)
        self.radius = self.kinematics.goal_radius
        if not 0.0 <= margin < self.radius:
            raise ValueError(f"margin must be in [0, {self.radius}) m, got {margin}")
        self.margin = float(margin)
        self.targets = None if targets is None else [tuple(map(float, t)) for t in targets]
        deltas = np.array([self.kinematics.command_delta(c) for c in self.commands])
        rests = np.flatnonzero(~self.commands.any(axis=1))
        self._rest = int(rests[0]) if rests.size else None
        self._offsets = [self._joint_offsets(deltas, joint) for joint in range(2)]
        self._plans: dict = {}  # (equilibrium bytes, target bytes) -> index of the first command

    def _joint_offsets(self, deltas: np.ndarray, joint: int):
        """Breadth-first search over one joint's offsets using the commands that move only it.

        Returns arrays (offsets in rad, fewest commands to reach each, index of the first
        command of such a sequence; -1 for the zero offset)."""
        moves = [(index, d[joint]) for index, d in enumerate(deltas)
                 if d[joint] != 0.0 and d[1 - joint] == 0.0]
        # Lattice points are keyed by the offset in micro-radians, so sums of the same steps in
        # different orders (equal up to float round-off) are one point.
        best = {0: (0, -1, 0.0)}  # key -> (fewest commands, first command, offset in rad)
        frontier = [0]
        for depth in range(1, self.max_steps + 1):
            next_frontier = []
            for key in frontier:
                _, first, offset = best[key]
                for index, delta in moves:
                    value = offset + delta
                    new_key = int(round(value * 1e6))
                    if new_key not in best:
                        best[new_key] = (depth, index if first < 0 else first, value)
                        next_frontier.append(new_key)
            frontier = next_frontier
        keys = sorted(best)
        return (np.array([best[k][2] for k in keys]), np.array([best[k][0] for k in keys]),
                np.array([best[k][1] for k in keys]))

    def current_target(self) -> np.ndarray:
        """The target the next movement is judged against (m, body frame).

        ArmWorld exposes its task (``task``, ``target_index``); for another world the oracle
        uses ``info["target"]`` and, after a reach, the next of ``targets`` (given or set with
        :meth:`set_task`)."""
        task, index = getattr(self.world, "task", None), getattr(self.world, "target_index", None)
        if task is not None and index is not None:
            return np.asarray(task[int(index)], dtype=float)
        info = self.world.info
        if not info["reached"]:
            return np.asarray(info["target"], dtype=float)
        # After a reach the task moves on to its next target, which the state does not show yet.
        if self.targets is None:
            raise ValueError("OracleAgent: this world does not expose task/target_index; pass targets= "
                             "(the task's target list) so the oracle knows which target follows a reach")
        return np.asarray(self.targets[(int(info["target_index"]) + 1) % len(self.targets)], dtype=float)

    def set_task(self, targets: Sequence) -> None:
        """Tell the oracle the task's targets (only needed for worlds without ``task``)."""
        self.targets = [tuple(map(float, t)) for t in targets]

    def plan(self, equilibrium, target):
        """The shortest plan from ``equilibrium`` (rad) to ``target`` (m).

        Returns (number of commands, index of its first command); (0, rest) if the hand is
        already there, (None, rest) if no plan within the search depth exists."""
        rest = self._rest if self._rest is not None else 0
        if not self.kinematics.inverse(target):
            return None, rest
        (off_s, count_s, first_s), (off_e, count_e, first_e) = self._offsets
        (s_lo, s_hi), (e_lo, e_hi) = self.kinematics.limits
        shoulder = np.clip(equilibrium[0] + off_s, s_lo, s_hi)
        elbow = np.clip(equilibrium[1] + off_e, e_lo, e_hi)
        hand = self.kinematics.hand(shoulder[:, None], elbow[None, :])
        distance = np.hypot(hand[0] - target[0], hand[1] - target[1])
        inside = distance <= self.radius - self.margin
        if not inside.any():
            inside = distance <= self.radius
            if not inside.any():
                return None, rest
        cost = count_s[:, None] + count_e[None, :]
        # Fewest commands first; among those, the end point closest to the target (the
        # distance term is < 1, so it only breaks ties).
        score = np.where(inside, cost + distance / (2.0 * self.radius), np.inf)
        i, j = np.unravel_index(int(np.argmin(score)), score.shape)
        n = int(cost[i, j])
        if n == 0:
            return 0, rest
        # Either joint's first command starts a shortest sequence; take the shoulder's.
        return n, int(first_s[i] if count_s[i] > 0 else first_e[j])

    def step(self, state: np.ndarray) -> np.ndarray:
        """The first command of the shortest plan to the current target (``state`` is not
        needed: the oracle reads the world)."""
        equilibrium = np.asarray(self.world.info["equilibrium"], dtype=float)
        target = self.current_target()
        key = (equilibrium.tobytes(), target.tobytes())
        index = self._plans.get(key)
        if index is None:
            _, index = self.plan(equilibrium, target)
            if len(self._plans) >= self.memo_size:
                self._plans.clear()
            self._plans[key] = index
        return self.commands[index].copy()

    def clear_plans(self) -> None:
        """Forget the memoised plans (needed only after changing the model, e.g. ``margin``)."""
        self._plans.clear()

    def reset(self) -> None:
        """Nothing to forget: the oracle replans from the world every step (the plan memo is
        kept: it depends only on the equilibrium and the target)."""
