"""Baselines for the reaching experiment: what S-Learning is measured against.

Each baseline is a controller with ``step(state) -> command`` (like the Agent), so the loop and
``becca reach`` run all of them the same way, on the same world, with the same commands:

- :class:`RandomAgent`: exploration only (motor babbling that never learns). The floor.
- :class:`QLearningAgent`: tabular Q-learning on the same bit state, same commands, reward 1
  when the goal is reached. The paper's contrast (Sec. IV): a static TD learner has to relearn
  when the task changes, where S-Learning should transfer.
- :class:`OracleAgent`: a planner that cheats -- it reads the world's joint angles, the
  equilibrium and the target, and issues the shortest command sequence it can find to the
  target. The ceiling: how many goals per block the commands and movement times allow at all.
"""

from __future__ import annotations

import math
from typing import Optional, Sequence

import numpy as np

from .commands import single_bit_commands
from .planner import ExplorationSchedule

__all__ = ["RandomAgent", "QLearningAgent", "OracleAgent", "ArmKinematics", "arm_kinematics"]


def _command_set(command_mask: np.ndarray, commands: Optional[np.ndarray]) -> np.ndarray:
    """The action set: the given commands, or the shared default (no-op + one per command bit)."""
    command_mask = np.asarray(command_mask, dtype=bool)
    if commands is None:
        commands = single_bit_commands(command_mask)
    commands = np.asarray(commands, dtype=bool)
    if commands.ndim != 2 or commands.shape[1] != command_mask.shape[0] or commands.shape[0] < 1:
        raise ValueError(
            f"commands: expected a (n_commands, {command_mask.shape[0]}) array, got shape {commands.shape}")
    if np.any(commands & ~command_mask):
        raise ValueError("commands: every command may set command bits only (see command_mask)")
    return commands


class RandomAgent:
    """Picks one of the commands uniformly at random each step; learns nothing.

    With the default command set (the no-op plus each single command bit, as the S-Learning
    Planner explores) this is the S-Learning agent's exploration with learning switched off.
    """

    def __init__(self, command_mask: np.ndarray, seed: Optional[int] = None,
                 commands: Optional[np.ndarray] = None):
        self.commands = _command_set(command_mask, commands)
        self.rng = np.random.default_rng(seed)

    def step(self, state: np.ndarray) -> np.ndarray:
        """A command drawn uniformly from the action set (``state`` is ignored)."""
        return self.commands[self.rng.integers(len(self.commands))].copy()

    def reset(self) -> None:
        """Nothing to forget (kept so every controller can be reset the same way)."""


def _as_schedule(epsilon):
    """An exploration schedule (step -> probability) from a schedule, a number or None."""
    if epsilon is None:
        # The S-Learning Planner's default schedule, so both learners explore alike.
        return ExplorationSchedule()
    if isinstance(epsilon, (int, float)) and not isinstance(epsilon, bool):
        return ExplorationSchedule.constant(float(epsilon))
    if callable(epsilon):
        return epsilon
    raise ValueError(f"epsilon: expected an ExplorationSchedule, a probability or a callable "
                     f"step -> probability, got {epsilon!r}")


def _goal_test(goal):
    """A function state -> bool from a bc.Goal (anything with .satisfied) or a bit mask."""
    if hasattr(goal, "satisfied"):
        return goal.satisfied
    mask = np.asarray(goal, dtype=bool)
    if mask.ndim != 1 or not mask.any():
        raise ValueError("goal: expected an object with .satisfied(state) or a 1-D mask with a bit set")
    return lambda state: bool(np.all(np.asarray(state, dtype=bool)[mask]))


class QLearningAgent:
    """Tabular Q-learning (Watkins) on the bit state, epsilon-greedy, reward 1 at the goal.

    The table maps the packed bytes of the state (optionally without its command bits) to one
    value per command. Each step the agent receives the state produced by its last command:

        r = 1 if the goal is satisfied in the new state, else 0
        Q(s, a) += alpha * (r + gamma * max_a' Q(s', a') * [not goal] - Q(s, a))

    A goal state ends the episode for bootstrapping (the world then shows the next target), so
    values are discounted distances to any goal. Ties among the greedy commands are broken at
    random, so an untrained agent babbles like :class:`RandomAgent`. The table is kept across
    tasks: when subtask A switches to B, the entries visited in A describe wrong targets' states
    and the agent has to learn B's states from scratch (the state bits differ: target position
    and the arm's angles near the new targets), which is the contrast the paper draws.

    Exploration: with probability ``epsilon(step)`` a random command, else the greedy one.
    ``epsilon`` defaults to the S-Learning Planner's :class:`ExplorationSchedule` (0.3 falling
    to 0.05 with a half-life of 2000 steps); on top of it, a state never seen (or seen without
    any reward behind it) has all values tied at 0 and so gets a random command -- the same
    "explore when nothing is known" rule the Planner follows. ``step`` counts the agent's whole
    life, not reset between tasks (the agent is not told the task changed).
    """

    def __init__(self, n_bits: int, command_mask: np.ndarray, goal, seed: Optional[int] = None,
                 alpha: float = 0.5, gamma: float = 0.9, epsilon=None,
                 include_command_bits: bool = False, commands: Optional[np.ndarray] = None,
                 key_bits: Optional[np.ndarray] = None):
        # alpha 0.5: the arm's transitions are nearly deterministic given the bit state, so a
        # large step size learns fast without much averaging. gamma 0.9 per iteration: a reach
        # takes a handful of iterations, so a goal 10 steps away still carries 0.35 of its value.
        # On the arm's full state neither matters much (docs/results.md: alpha 1.0 or gamma 0.97
        # gave the same counts): almost every state is new, so values rarely get used.
        # include_command_bits False: the previous command's bits add little that the angle and
        # velocity bits do not already say, and multiply the number of states.
        # key_bits (overrides include_command_bits): key the table on these bits only, e.g. a
        # hand-picked coarse state (becca reach's "qcoarse" baseline).
        if not 0.0 < alpha <= 1.0:
            raise ValueError(f"alpha must be in (0, 1], got {alpha}")
        if not 0.0 <= gamma < 1.0:
            raise ValueError(f"gamma must be in [0, 1), got {gamma}")
        self.n_bits = int(n_bits)
        command_mask = np.asarray(command_mask, dtype=bool)
        if command_mask.shape != (self.n_bits,):
            raise ValueError(f"command_mask: expected shape ({self.n_bits},), got {command_mask.shape}")
        self.commands = _command_set(command_mask, commands)
        self.goal = goal  # the property below: also sets the reward test
        self.alpha = float(alpha)
        self.gamma = float(gamma)
        self.epsilon = _as_schedule(epsilon)
        self.include_command_bits = bool(include_command_bits)
        if key_bits is None:
            key_bits = np.ones(self.n_bits, bool) if include_command_bits else ~command_mask
        key_bits = np.asarray(key_bits, dtype=bool)
        if key_bits.shape != (self.n_bits,) or not key_bits.any():
            raise ValueError(f"key_bits: expected a bool mask of {self.n_bits} bits with a bit set")
        self._key_bits = key_bits
        self.rng = np.random.default_rng(seed)
        self.table: dict[bytes, np.ndarray] = {}
        self.steps = 0
        self._last_key: Optional[bytes] = None
        self._last_action: Optional[int] = None

    @property
    def goal(self):
        """The goal (a bc.Goal or a bit mask) whose satisfaction is the reward; assigning a
        new one switches the reward at once (the table is kept)."""
        return self._goal

    @goal.setter
    def goal(self, goal) -> None:
        satisfied = _goal_test(goal)
        self._goal, self._satisfied = goal, satisfied

    @property
    def exploration(self):
        """The exploration schedule (step -> probability of a random command), ``epsilon``
        under the name the S-Learning Planner uses; assign a schedule, a probability or a
        callable."""
        return self.epsilon

    @exploration.setter
    def exploration(self, schedule) -> None:
        self.epsilon = _as_schedule(schedule)

    def key(self, state: np.ndarray) -> bytes:
        """The table key of a state: its (non-command) bits, packed."""
        return np.packbits(np.asarray(state, dtype=bool)[self._key_bits]).tobytes()

    def values(self, state: np.ndarray) -> np.ndarray:
        """The action values of a state (zeros for a state never seen; not stored)."""
        return self.table.get(self.key(state), np.zeros(len(self.commands)))

    def _row(self, key: bytes) -> np.ndarray:
        row = self.table.get(key)
        if row is None:
            row = self.table[key] = np.zeros(len(self.commands))
        return row

    def update(self, key: bytes, action: int, reward: float, next_key: Optional[bytes]) -> None:
        """One Q-learning backup; ``next_key`` None means the episode ended (goal reached)."""
        future = 0.0
        if next_key is not None:
            next_row = self.table.get(next_key)
            if next_row is not None:
                future = float(next_row.max())
        row = self._row(key)
        row[action] += self.alpha * (reward + self.gamma * future - row[action])

    def step(self, state: np.ndarray) -> np.ndarray:
        """Learn from the transition into ``state`` (reward 1 if it satisfies the goal); return
        an epsilon-greedy command for it."""
        key = self.key(state)
        reached = bool(self._satisfied(state))
        if self._last_key is not None:
            self.update(self._last_key, self._last_action, 1.0 if reached else 0.0,
                        None if reached else key)
        if self.rng.random() < self.epsilon(self.steps):
            action = int(self.rng.integers(len(self.commands)))
        else:
            row = self.table.get(key)
            if row is None:
                action = int(self.rng.integers(len(self.commands)))
            else:
                best = np.flatnonzero(row == row.max())
                action = int(best[self.rng.integers(len(best))])
        self._last_key, self._last_action = key, action
        self.steps += 1
        return self.commands[action].copy()

    def reset(self) -> None:
        """Forget the pending transition (between episodes); the table is kept."""
        self._last_key = None
        self._last_action = None


class OracleAgent:
    """The ceiling: shortest command sequence to the target, planned on the world's internals.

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


def arm_kinematics(world) -> "ArmKinematics":
    """The forward kinematics, joint ranges and command increments of an arm world."""
    return ArmKinematics(world)


class ArmKinematics:
    """The arm's geometry as the oracle models it, read from ``world.params`` and its layout.

    Conventions (arm_params.hpp, docs/world.md): body frame with the origin at the sternum, x to
    the subject's right, y ahead, metres. Shoulder angle: upper arm from +x, counter-clockwise
    (horizontal flexion) positive. Elbow angle: forearm relative to the upper arm, flexion
    positive. A command bit in a ``*_flexion`` group adds its step size to that joint's
    equilibrium, one in ``*_extension`` subtracts it; the equilibrium is clamped to the joint
    range.
    """

    _GROUPS = {"command_shoulder_flexion": (0, +1.0), "command_shoulder_extension": (0, -1.0),
               "command_elbow_flexion": (1, +1.0), "command_elbow_extension": (1, -1.0)}

    def __init__(self, world):
        params = world.params
        self.shoulder = np.asarray(params.shoulder_position, dtype=float).reshape(2)
        self.upper_arm = float(params.upper_arm_length)
        self.forearm = float(params.forearm_length)
        self.goal_radius = float(params.reach_tolerance)
        ranges = (params.shoulder_range, params.elbow_range)
        self.limits = [self._range(r) for r in ranges]
        if not getattr(params, "joint_limits_enabled", True):
            self.limits = [(-np.inf, np.inf), (-np.inf, np.inf)]
        step_sizes = np.asarray(world.step_sizes, dtype=float)
        # Per command bit: (joint, signed increment in rad).
        self.bit_increment = np.zeros((world.n_bits, 2))
        for group in world.layout():
            if group["name"] in self._GROUPS:
                joint, sign = self._GROUPS[group["name"]]
                bits = range(group["start"], group["stop"])
                if len(bits) != len(step_sizes):
                    raise ValueError(f"{group['name']}: {len(bits)} bits but {len(step_sizes)} step sizes")
                for bit, size in zip(bits, step_sizes):
                    self.bit_increment[bit, joint] = sign * size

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
        shoulder_angle, elbow_angle = np.broadcast_arrays(shoulder_angle, elbow_angle)
        forearm_angle = shoulder_angle + elbow_angle
        x = self.shoulder[0] + self.upper_arm * np.cos(shoulder_angle) + self.forearm * np.cos(forearm_angle)
        y = self.shoulder[1] + self.upper_arm * np.sin(shoulder_angle) + self.forearm * np.sin(forearm_angle)
        return np.stack([x, y])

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
